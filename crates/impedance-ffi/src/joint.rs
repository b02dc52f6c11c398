//! `ImpJointPid`: joint PID with gravity compensation and anti-windup.

use crate::handle::{self, LawHandle};
use crate::model::{free, give, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{
    check_len, deref, deref_mut, safety_limits, slice, ImpSafetyLimits, ImpState, ImpTorqueParts,
};
use impedance_core::control::{JointPid, JointPidGains, JointReference};
use impedance_core::Model;

/// PID gains per joint, `nv` entries each (all ≥ 0).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpJointPidGains {
    /// `K_P` [N·m/rad].
    pub kp: *const f64,
    /// `K_I` [N·m/(rad·s)].
    pub ki: *const f64,
    /// `K_D` [N·m·s/rad].
    pub kd: *const f64,
    /// Length of the arrays.
    pub nv: usize,
    /// Bound of the integral term per joint [N·m] (`INFINITY`: none).
    pub integral_limit: f64,
    /// Differentiate the measurement instead of the error.
    pub derivative_on_measurement: bool,
    /// Add `g(q)`.
    pub gravity_compensation: bool,
}

/// A joint-space reference: `q_d` [rad] and `q̇_d` [rad/s] (null: zero), `nv` each.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpJointReference {
    /// Desired positions.
    pub q: *const f64,
    /// Desired velocities, or null for zero.
    pub qd: *const f64,
    /// Length of the arrays.
    pub nv: usize,
}

/// The joint PID (opaque).
pub struct ImpJointPid(pub(crate) LawHandle<JointPid>);

impl handle::FfiLaw for ImpJointPid {
    type Law = JointPid;
    type CReference = ImpJointReference;
    fn handle(&mut self) -> &mut LawHandle<JointPid> {
        &mut self.0
    }
    fn reference(
        r: &ImpJointReference,
    ) -> FfiResult<<JointPid as impedance_core::control::ControlLaw>::Reference> {
        // SAFETY: the caller passes arrays of `r.nv`.
        unsafe { joint_reference(r) }
    }
}

unsafe fn gains(model: &Model, g: &ImpJointPidGains) -> FfiResult<JointPidGains> {
    let nv = model.nv();
    check_len("gains.nv", g.nv, nv)?;
    let mut out = JointPidGains::new(
        slice(g.kp, nv, "gains.kp")?,
        slice(g.ki, nv, "gains.ki")?,
        slice(g.kd, nv, "gains.kd")?,
    )?;
    if g.integral_limit != f64::INFINITY {
        out = out.with_integral_limit(g.integral_limit)?;
    }
    out.derivative_on_measurement = g.derivative_on_measurement;
    out.gravity_compensation = g.gravity_compensation;
    Ok(out)
}

unsafe fn joint_reference(r: &ImpJointReference) -> FfiResult<JointReference> {
    let q = slice(r.q, r.nv, "reference.q")?;
    if r.qd.is_null() {
        Ok(JointReference::position(q)?)
    } else {
        Ok(JointReference::new(q, slice(r.qd, r.nv, "reference.qd")?)?)
    }
}

/// Build a joint PID for `model` (copied) with `gains` and `limits` (null: the model's).
///
/// # Safety
/// `model`, `gains` and `out` valid; `limits` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_new(
    model: *const ImpModel,
    gains: *const ImpJointPidGains,
    limits: *const ImpSafetyLimits,
    out: *mut *mut ImpJointPid,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let m = &deref(model, "model")?.model;
        let g = self::gains(m, deref(gains, "gains")?)?;
        let law = JointPid::new(m, g)?.with_limits(safety_limits(m, limits)?);
        give(out, ImpJointPid(LawHandle::new(m, law)))
    })
}

/// Free a joint PID (null is a no-op).
///
/// # Safety
/// `law` null or from `imp_joint_pid_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_free(law: *mut ImpJointPid) {
    free(law);
}

/// One control period (see `imp_cartesian_update`).
///
/// # Safety
/// Pointers valid as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_update(
    law: *mut ImpJointPid,
    state: *const ImpState,
    reference: *const ImpJointReference,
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
pub unsafe extern "C" fn imp_joint_pid_set_reference(
    law: *mut ImpJointPid,
    reference: *const ImpJointReference,
) -> ImpStatus {
    handle::set_reference(law, reference)
}

/// Replace the gains (the stiffness `K_P` among them) from the next update on.
///
/// # Safety
/// `law` and `gains` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_set_gains(
    law: *mut ImpJointPid,
    gains: *const ImpJointPidGains,
) -> ImpStatus {
    ffi_call(|| {
        let h = &mut deref_mut(law, "law")?.0;
        let g = self::gains(&h.model, deref(gains, "gains")?)?;
        h.law.set_gains(g)?;
        Ok(())
    })
}

/// Attach a payload to the law's model (null: remove it).
///
/// # Safety
/// `law` valid, `payload` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_set_payload(
    law: *mut ImpJointPid,
    payload: *const ImpPayload,
) -> ImpStatus {
    handle::set_payload(law, payload)
}

/// Forget the integral and rate-limit history.
///
/// # Safety
/// `law` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_reset(law: *mut ImpJointPid) -> ImpStatus {
    handle::reset(law)
}
