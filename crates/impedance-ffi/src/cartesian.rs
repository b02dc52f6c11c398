//! `ImpCartesian`: paper S0's Cartesian impedance, with its optional null-space posture,
//! energy tank and set-point filter.

use crate::handle::{self, LawHandle};
use crate::model::{free, give, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiError, FfiResult, ImpStatus};
use crate::types::{
    check_len, deref, deref_mut, energy_tank, safety_limits, slice, ImpPose, ImpSafetyLimits,
    ImpState, ImpTank, ImpTorqueParts, ImpTwist,
};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, PoseFilter, PoseReference, StiffnessFrame,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::valid;
use impedance_core::Matrix6;
use nalgebra::Matrix3;

/// The stiffness is expressed in the desired (tip) frame's axes (paper S0).
pub const IMP_STIFFNESS_FRAME_TIP: i32 = 0;
/// The stiffness is expressed in the base (world) axes.
pub const IMP_STIFFNESS_FRAME_BASE: i32 = 1;
/// The stiffness is expressed in a user frame fixed in the base (`quaternion` = `R_BU`).
pub const IMP_STIFFNESS_FRAME_USER: i32 = 2;

/// Which axes a Cartesian stiffness is expressed in.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpStiffnessFrame {
    /// `IMP_STIFFNESS_FRAME_TIP`, `_BASE` or `_USER`.
    pub kind: i32,
    /// For `_USER`: the user frame's orientation in the base, unit quaternion x, y, z, w.
    pub quaternion: [f64; 4],
}

/// A spatial stiffness: 3 × 3 blocks, row-major, `K_t` [N/m], `K_o` [N·m/rad], `K_c` [N/rad].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpStiffness {
    /// Translational block `K_t` [N/m].
    pub translational: [f64; 9],
    /// Rotational block `K_o` [N·m/rad].
    pub rotational: [f64; 9],
    /// Coupling block `K_c` [N/rad] (zero for none).
    pub coupling: [f64; 9],
}

/// A null-space posture: stiffness [N·m/rad], damping [N·m·s/rad] and target [rad], `nv`
/// entries each.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpPosture {
    /// Posture stiffness per joint.
    pub stiffness: *const f64,
    /// Posture damping per joint.
    pub damping: *const f64,
    /// Posture target per joint.
    pub q: *const f64,
    /// Length of the three arrays.
    pub nv: usize,
}

/// How to build an `ImpCartesian`. Fill it with `imp_cartesian_config_default` first.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpCartesianConfig {
    /// Controlled frame (`IMP_EE_FRAME`: the model's end effector).
    pub frame: usize,
    /// The spring.
    pub stiffness: ImpStiffness,
    /// The axes `stiffness` is given in.
    pub stiffness_frame: ImpStiffnessFrame,
    /// Joint damping `D_n` per joint [N·m·s/rad] (`nv` entries), or null for none.
    pub joint_damping: *const f64,
    /// Length of `joint_damping`.
    pub nv: usize,
    /// Diagonal Cartesian damping, linear first [N·s/m, N·m·s/rad].
    pub cartesian_damping: [f64; 6],
    /// Add `g(q)` (turn off when the robot's firmware compensates gravity).
    pub gravity_compensation: bool,
    /// Time constant of the set-point filter [s] (0: no filter).
    pub setpoint_time_constant: f64,
    /// Energy tank guarding stiffness changes, or null.
    pub tank: *const ImpTank,
    /// Null-space posture, or null.
    pub posture: *const ImpPosture,
    /// Safety limits, or null for the model's effort limits.
    pub limits: *const ImpSafetyLimits,
}

/// The desired pose and twist of the controlled frame (world axes).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpPoseReference {
    /// `X_WD`.
    pub pose: ImpPose,
    /// `V_WD` (used by the Cartesian damping only).
    pub twist: ImpTwist,
}

impl ImpPoseReference {
    pub(crate) fn to_reference(self) -> FfiResult<PoseReference> {
        Ok(PoseReference {
            pose: self.pose.isometry()?,
            twist: self.twist.to_twist(),
        })
    }
}

/// S0's Cartesian impedance law (opaque).
pub struct ImpCartesian(pub(crate) LawHandle<CartesianImpedance>);

impl handle::FfiLaw for ImpCartesian {
    type Law = CartesianImpedance;
    type CReference = ImpPoseReference;
    fn handle(&mut self) -> &mut LawHandle<CartesianImpedance> {
        &mut self.0
    }
    fn reference(
        r: &ImpPoseReference,
    ) -> FfiResult<<CartesianImpedance as impedance_core::control::ControlLaw>::Reference> {
        r.to_reference()
    }
}

impl ImpStiffness {
    pub(crate) fn spring(&self) -> FfiResult<SpatialSpring> {
        let m = |a: &[f64; 9]| Matrix3::from_row_slice(a);
        Ok(SpatialSpring::new(
            m(&self.translational),
            m(&self.rotational),
            m(&self.coupling),
        )?)
    }
}

impl ImpStiffnessFrame {
    pub(crate) fn to_frame(self) -> FfiResult<StiffnessFrame> {
        match self.kind {
            IMP_STIFFNESS_FRAME_TIP => Ok(StiffnessFrame::Tip),
            IMP_STIFFNESS_FRAME_BASE => Ok(StiffnessFrame::Base),
            IMP_STIFFNESS_FRAME_USER => {
                let q = valid::unit_quaternion("stiffness frame quaternion", self.quaternion)?;
                Ok(StiffnessFrame::User(q))
            }
            other => Err(FfiError::invalid(format!(
                "stiffness frame kind {other}: expected IMP_STIFFNESS_FRAME_TIP (0), _BASE (1) or _USER (2)"
            ))),
        }
    }
}

/// Defaults: end-effector frame, zero stiffness in tip axes, no damping, gravity
/// compensation on, no filter, no tank, no posture, the model's limits.
///
/// # Safety
/// `config` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_config_default(
    config: *mut ImpCartesianConfig,
) -> ImpStatus {
    ffi_call(|| {
        *deref_mut(config, "config")? = ImpCartesianConfig {
            frame: crate::types::IMP_EE_FRAME,
            stiffness: ImpStiffness {
                translational: [0.0; 9],
                rotational: [0.0; 9],
                coupling: [0.0; 9],
            },
            stiffness_frame: ImpStiffnessFrame {
                kind: IMP_STIFFNESS_FRAME_TIP,
                quaternion: [0.0, 0.0, 0.0, 1.0],
            },
            joint_damping: std::ptr::null(),
            nv: 0,
            cartesian_damping: [0.0; 6],
            gravity_compensation: true,
            setpoint_time_constant: 0.0,
            tank: std::ptr::null(),
            posture: std::ptr::null(),
            limits: std::ptr::null(),
        };
        Ok(())
    })
}

unsafe fn build(model: &ImpModel, c: &ImpCartesianConfig) -> FfiResult<CartesianImpedance> {
    let m = &model.model;
    let nv = m.nv();
    let damping = if c.joint_damping.is_null() {
        &[0.0; impedance_core::MAX_NV][..nv]
    } else {
        check_len("config.joint_damping", c.nv, nv)?;
        slice(c.joint_damping, nv, "config.joint_damping")?
    };
    let dc = Matrix6::from_diagonal(&impedance_core::Vector6::from(c.cartesian_damping));
    let gains =
        CartesianImpedanceGains::new(c.stiffness.spring()?, damping)?.with_cartesian_damping(dc)?;
    let frame = ImpModel::frame(m, c.frame)?;
    let mut law = CartesianImpedance::new(m, frame, gains)?
        .with_limits(safety_limits(m, c.limits)?)
        .with_gravity_compensation(c.gravity_compensation)
        .with_stiffness_frame(c.stiffness_frame.to_frame()?);
    if let Some(tank) = energy_tank(c.tank)? {
        law = law.with_tank(tank);
    }
    if c.setpoint_time_constant != 0.0 {
        law = law.with_setpoint_filter(PoseFilter::new(c.setpoint_time_constant)?);
    }
    if let Some(p) = c.posture.as_ref() {
        check_len("config.posture", p.nv, nv)?;
        law = law.with_posture(
            m,
            slice(p.stiffness, nv, "posture.stiffness")?,
            slice(p.damping, nv, "posture.damping")?,
            slice(p.q, nv, "posture.q")?,
        )?;
    }
    Ok(law)
}

/// Build an S0 law for `model` (copied) from `config`; `*out` is freed with
/// `imp_cartesian_free`.
///
/// # Safety
/// `model`, `config` and `out` valid; `config`'s arrays as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_new(
    model: *const ImpModel,
    config: *const ImpCartesianConfig,
    out: *mut *mut ImpCartesian,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let model = deref(model, "model")?;
        let law = build(model, deref(config, "config")?)?;
        give(out, ImpCartesian(LawHandle::new(&model.model, law)))
    })
}

/// Free an S0 law (null is a no-op).
///
/// # Safety
/// `law` null or from `imp_cartesian_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_free(law: *mut ImpCartesian) {
    free(law);
}

/// One control period: `tau` (`tau_len` = nv) ← the commanded torque towards `reference`
/// (null: the one set by `imp_cartesian_set_reference`), `*parts` ← its parts (if `parts`
/// is not null). Allocation-free.
///
/// # Safety
/// Pointers valid as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_update(
    law: *mut ImpCartesian,
    state: *const ImpState,
    reference: *const ImpPoseReference,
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
pub unsafe extern "C" fn imp_cartesian_set_reference(
    law: *mut ImpCartesian,
    reference: *const ImpPoseReference,
) -> ImpStatus {
    handle::set_reference(law, reference)
}

/// Request a new stiffness (in the law's stiffness frame); it takes effect at the next
/// update, paid by the tank if the law has one (spread over steps while the tank is low).
///
/// # Safety
/// `law` and `stiffness` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_stiffness(
    law: *mut ImpCartesian,
    stiffness: *const ImpStiffness,
) -> ImpStatus {
    ffi_call(|| {
        let spring = deref(stiffness, "stiffness")?.spring()?;
        deref_mut(law, "law")?.0.law.set_spring(spring);
        Ok(())
    })
}

/// Express the stiffness in `frame`'s axes, blending over `duration` [s] (paid by the tank
/// if any) so the torque does not jump; 0 switches at the next step.
///
/// # Safety
/// `law` and `frame` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_stiffness_frame(
    law: *mut ImpCartesian,
    frame: *const ImpStiffnessFrame,
    duration: f64,
) -> ImpStatus {
    ffi_call(|| {
        let f = deref(frame, "frame")?.to_frame()?;
        deref_mut(law, "law")?
            .0
            .law
            .set_stiffness_frame(f, duration)?;
        Ok(())
    })
}

/// Replace the joint damping (`nv` entries) and the diagonal Cartesian damping (6, linear
/// first) at once (damping is passive).
///
/// # Safety
/// `law` valid, `joint_damping` `nv` numbers, `cartesian_damping` 6 numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_damping(
    law: *mut ImpCartesian,
    joint_damping: *const f64,
    nv: usize,
    cartesian_damping: *const f64,
) -> ImpStatus {
    ffi_call(|| {
        let h = &mut deref_mut(law, "law")?.0;
        check_len("joint_damping", nv, h.model.nv())?;
        let d = slice(joint_damping, nv, "joint_damping")?;
        let c = slice(cartesian_damping, 6, "cartesian_damping")?;
        let gains = CartesianImpedanceGains::new(h.law.gains().spring, d)?.with_cartesian_damping(
            Matrix6::from_diagonal(&impedance_core::Vector6::from_column_slice(c)),
        )?;
        h.law
            .set_damping(gains.joint_damping, gains.cartesian_damping)?;
        Ok(())
    })
}

/// Move the null-space posture target to `q` (`nv` numbers); the law must have a posture.
///
/// # Safety
/// `law` valid, `q` `nv` numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_posture(
    law: *mut ImpCartesian,
    q: *const f64,
    nv: usize,
) -> ImpStatus {
    ffi_call(|| {
        let q = slice(q, nv, "q")?;
        deref_mut(law, "law")?.0.law.set_posture(q)?;
        Ok(())
    })
}

/// Attach a payload to the law's model (null: remove it); included in gravity
/// compensation unless `firmware_compensates_gravity`.
///
/// # Safety
/// `law` valid, `payload` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_payload(
    law: *mut ImpCartesian,
    payload: *const ImpPayload,
) -> ImpStatus {
    handle::set_payload(law, payload)
}

/// Forget the law's memory (filter, tank level, rate-limit history).
///
/// # Safety
/// `law` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_reset(law: *mut ImpCartesian) -> ImpStatus {
    handle::reset(law)
}

/// Energy in the tank after the last update [J], or `NAN` without a tank.
///
/// # Safety
/// `law` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_tank_energy(law: *const ImpCartesian) -> f64 {
    law.as_ref()
        .and_then(|l| l.0.output().tank)
        .map_or(f64::NAN, |t| t.energy)
}
