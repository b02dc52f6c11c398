//! `ImpAdaptiveForce`: paper S4's adaptive force tracking over a Cartesian impedance.

use crate::handle::{self, LawHandle};
use crate::model::{free, give, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{
    deref, deref_mut, safety_limits, ImpPose, ImpSafetyLimits, ImpState, ImpTorqueParts,
};
use impedance_core::control::{AdaptiveForceParams, AdaptiveForceTracking, ForceReference};
use nalgebra::Vector3;

/// Parameters of S4's law (eqs. 4–6; see the core's `AdaptiveForceParams`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpAdaptiveForceConfig {
    /// Controlled frame (`IMP_EE_FRAME`: the end effector).
    pub frame: usize,
    /// Deformation gain `α` [m/(N²·s)].
    pub alpha: f64,
    /// Target additional damping `h₀`.
    pub h0: f64,
    /// Reference-filter bandwidth `ω_f` [rad/s].
    pub omega_f: f64,
    /// Translational stiffness `K_r` [N/m] (> 0).
    pub stiffness: [f64; 3],
    /// Apparent mass `M_r` [kg] (> 0).
    pub mass: [f64; 3],
    /// Impedance damping ratio `h_r`.
    pub damping_ratio: f64,
    /// Rotational stiffness of the held orientation [N·m/rad].
    pub rotational_stiffness: [f64; 3],
    /// Rotational damping [N·m·s/rad].
    pub rotational_damping: [f64; 3],
    /// Which translational axes (world) track force; the others hold their position.
    pub force_axes: [bool; 3],
    /// `|f_d|` below which eqs. 4–5 are guarded [N] (> 0).
    pub min_force: f64,
    /// Joint damping of the inner impedance [N·m·s/rad].
    pub joint_damping: f64,
    /// Safety limits, or null for the model's effort limits.
    pub limits: *const ImpSafetyLimits,
}

/// S4's reference: the force the tip should exert on the environment (world axes) [N], or
/// `hold` to hold the current set-point.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpForceReference {
    /// Desired force [N].
    pub force: [f64; 3],
    /// Hold the set-point instead of tracking `force`.
    pub hold: bool,
}

impl ImpForceReference {
    fn to_reference(self) -> ForceReference {
        if self.hold {
            ForceReference::held()
        } else {
            ForceReference::track(Vector3::from(self.force))
        }
    }
}

/// S4's adaptive force tracking (opaque).
pub struct ImpAdaptiveForce(pub(crate) LawHandle<AdaptiveForceTracking>);

impl handle::FfiLaw for ImpAdaptiveForce {
    type Law = AdaptiveForceTracking;
    type CReference = ImpForceReference;
    fn handle(&mut self) -> &mut LawHandle<AdaptiveForceTracking> {
        &mut self.0
    }
    fn reference(
        r: &ImpForceReference,
    ) -> FfiResult<<AdaptiveForceTracking as impedance_core::control::ControlLaw>::Reference> {
        Ok(r.to_reference())
    }
}

/// Build an S4 law for `model` (copied) from `config`.
///
/// # Safety
/// `model`, `config` and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_new(
    model: *const ImpModel,
    config: *const ImpAdaptiveForceConfig,
    out: *mut *mut ImpAdaptiveForce,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let m = &deref(model, "model")?.model;
        let c = deref(config, "config")?;
        let params = AdaptiveForceParams {
            alpha: c.alpha,
            h0: c.h0,
            omega_f: c.omega_f,
            stiffness: Vector3::from(c.stiffness),
            mass: Vector3::from(c.mass),
            damping_ratio: c.damping_ratio,
            rotational_stiffness: Vector3::from(c.rotational_stiffness),
            rotational_damping: Vector3::from(c.rotational_damping),
            force_axes: c.force_axes,
            min_force: c.min_force,
            joint_damping: c.joint_damping,
        };
        let frame = ImpModel::frame(m, c.frame)?;
        let law =
            AdaptiveForceTracking::new(m, frame, params)?.with_limits(safety_limits(m, c.limits)?);
        give(out, ImpAdaptiveForce(LawHandle::new(m, law)))
    })
}

/// Free an S4 law (null is a no-op).
///
/// # Safety
/// `law` null or from `imp_adaptive_force_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_free(law: *mut ImpAdaptiveForce) {
    free(law);
}

/// One control period (see `imp_cartesian_update`); `state.wrench` is the measured force.
///
/// # Safety
/// Pointers valid as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_update(
    law: *mut ImpAdaptiveForce,
    state: *const ImpState,
    reference: *const ImpForceReference,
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
pub unsafe extern "C" fn imp_adaptive_force_set_reference(
    law: *mut ImpAdaptiveForce,
    reference: *const ImpForceReference,
) -> ImpStatus {
    handle::set_reference(law, reference)
}

/// Hold this pose on the axes that do not track force (default: the pose at the first
/// update).
///
/// # Safety
/// `law` and `pose` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_set_hold_pose(
    law: *mut ImpAdaptiveForce,
    pose: *const ImpPose,
) -> ImpStatus {
    ffi_call(|| {
        let x = deref(pose, "pose")?.isometry()?;
        Ok(deref_mut(law, "law")?.0.law.set_hold_pose(x)?)
    })
}

/// Attach a payload to the law's model (null: remove it).
///
/// # Safety
/// `law` valid, `payload` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_set_payload(
    law: *mut ImpAdaptiveForce,
    payload: *const ImpPayload,
) -> ImpStatus {
    handle::set_payload(law, payload)
}

/// Forget the law's memory (filter, set-point, rate-limit history).
///
/// # Safety
/// `law` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_reset(law: *mut ImpAdaptiveForce) -> ImpStatus {
    handle::reset(law)
}
