//! `ImpHogan`: paper S1's Hogan impedance over inverse dynamics, with its optional tank on
//! the desired force.

use crate::handle::{self, LawHandle};
use crate::model::{free, give, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{
    deref, deref_mut, energy_tank, safety_limits, ImpPose, ImpSafetyLimits, ImpState, ImpTank,
    ImpTorqueParts, ImpTwist, ImpWrench, IMP_EE_FRAME,
};
use impedance_core::control::{HoganGains, HoganImpedance, HoganReference};
use impedance_core::Vector6;

/// How to build an `ImpHogan`. Fill it with `imp_hogan_config_default` first.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpHoganConfig {
    /// Controlled frame (`IMP_EE_FRAME`: the end effector).
    pub frame: usize,
    /// Desired inertia `M_d` per task axis (> 0), linear first [kg, kg·m²].
    pub mass: [f64; 6],
    /// Desired damping `B_d` (≥ 0) [N·s/m, N·m·s/rad].
    pub damping: [f64; 6],
    /// Desired stiffness `K_d` (≥ 0) [N/m, N·m/rad].
    pub stiffness: [f64; 6],
    /// Damped pseudo-inverse: singular value below which damping starts (default 0.02).
    pub threshold: f64,
    /// Largest damping of the pseudo-inverse (default 0.05).
    pub max_damping: f64,
    /// Joint damping of the null space [N·m·s/rad] (default 1).
    pub nullspace_damping: f64,
    /// Refuse gains whose sampled impedance is unstable at this period [s] (0: no check).
    pub check_dt: f64,
    /// Energy tank guarding the desired force and stiffness increases, or null.
    pub tank: *const ImpTank,
    /// Safety limits, or null for the model's effort limits.
    pub limits: *const ImpSafetyLimits,
}

/// S1's reference: pose, twist, acceleration and the wrench the tip should exert (world).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpHoganReference {
    /// `x_d` as `X_WD`.
    pub pose: ImpPose,
    /// `ẋ_d` [m/s, rad/s].
    pub twist: ImpTwist,
    /// `ẍ_d` [m/s², rad/s²].
    pub acceleration: ImpTwist,
    /// `f_d` [N, N·m].
    pub force: ImpWrench,
}

impl ImpHoganReference {
    fn to_reference(self) -> FfiResult<HoganReference> {
        Ok(HoganReference {
            pose: self.pose.isometry()?,
            twist: self.twist.to_twist(),
            acceleration: self.acceleration.to_twist(),
            force: self.force.to_wrench(),
        })
    }
}

/// S1's Hogan impedance law (opaque).
pub struct ImpHogan(pub(crate) LawHandle<HoganImpedance>);

impl handle::FfiLaw for ImpHogan {
    type Law = HoganImpedance;
    type CReference = ImpHoganReference;
    fn handle(&mut self) -> &mut LawHandle<HoganImpedance> {
        &mut self.0
    }
    fn reference(
        r: &ImpHoganReference,
    ) -> FfiResult<<HoganImpedance as impedance_core::control::ControlLaw>::Reference> {
        r.to_reference()
    }
}

/// Defaults: end effector, unit mass, zero damping and stiffness, the core's pseudo-inverse
/// damping, no check, no tank, the model's limits.
///
/// # Safety
/// `config` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_config_default(config: *mut ImpHoganConfig) -> ImpStatus {
    ffi_call(|| {
        *deref_mut(config, "config")? = ImpHoganConfig {
            frame: IMP_EE_FRAME,
            mass: [1.0; 6],
            damping: [0.0; 6],
            stiffness: [0.0; 6],
            threshold: 0.02,
            max_damping: 0.05,
            nullspace_damping: 1.0,
            check_dt: 0.0,
            tank: std::ptr::null(),
            limits: std::ptr::null(),
        };
        Ok(())
    })
}

/// Build an S1 law for `model` (copied) from `config`.
///
/// # Safety
/// `model`, `config` and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_new(
    model: *const ImpModel,
    config: *const ImpHoganConfig,
    out: *mut *mut ImpHogan,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let model = deref(model, "model")?;
        let c = deref(config, "config")?;
        let m = &model.model;
        let v = |a: [f64; 6]| Vector6::from(a);
        let gains = HoganGains::new(v(c.mass), v(c.damping), v(c.stiffness))?;
        let frame = ImpModel::frame(m, c.frame)?;
        // 0 means no check; anything else (NaN and negative too) is checked as a `dt`.
        let mut law = if c.check_dt != 0.0 {
            HoganImpedance::new_checked(m, frame, gains, c.check_dt)?
        } else {
            HoganImpedance::new(m, frame, gains)?
        }
        .with_inverse_damping(c.threshold, c.max_damping, c.nullspace_damping)?
        .with_limits(safety_limits(m, c.limits)?);
        if let Some(tank) = energy_tank(c.tank)? {
            law = law.with_tank(tank);
        }
        give(out, ImpHogan(LawHandle::new(m, law)))
    })
}

/// Free an S1 law (null is a no-op).
///
/// # Safety
/// `law` null or from `imp_hogan_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_free(law: *mut ImpHogan) {
    free(law);
}

/// One control period (see `imp_cartesian_update`).
///
/// # Safety
/// Pointers valid as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_update(
    law: *mut ImpHogan,
    state: *const ImpState,
    reference: *const ImpHoganReference,
    dt: f64,
    tau: *mut f64,
    tau_len: usize,
    parts: *mut ImpTorqueParts,
) -> ImpStatus {
    handle::update(law, state, reference, dt, tau, tau_len, parts)
}

/// Set the reference of the updates that are given none (a reference given to an update is
/// used for that update only).
///
/// # Safety
/// `law` and `reference` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_reference(
    law: *mut ImpHogan,
    reference: *const ImpHoganReference,
) -> ImpStatus {
    handle::set_reference(law, reference)
}

/// Request a new stiffness `K_d` (6 numbers, ≥ 0), from the next update on, paid by the tank
/// if the law has one.
///
/// # Safety
/// `law` valid, `stiffness` 6 numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_stiffness(
    law: *mut ImpHogan,
    stiffness: *const f64,
) -> ImpStatus {
    ffi_call(|| {
        let k = crate::types::slice(stiffness, 6, "stiffness")?;
        deref_mut(law, "law")?
            .0
            .law
            .set_stiffness(Vector6::from_column_slice(k))?;
        Ok(())
    })
}

/// Attach a payload to the law's model (null: remove it).
///
/// # Safety
/// `law` valid, `payload` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_payload(
    law: *mut ImpHogan,
    payload: *const ImpPayload,
) -> ImpStatus {
    handle::set_payload(law, payload)
}

/// Forget the law's memory (tank level, rate-limit history).
///
/// # Safety
/// `law` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_reset(law: *mut ImpHogan) -> ImpStatus {
    handle::reset(law)
}
