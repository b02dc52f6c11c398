//! `ImpJointPid`: joint PID with gravity compensation and anti-windup.

use crate::handle::{self, LawHandle};
use crate::model::{free, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{check_len, deref, deref_mut, slice, ImpState, ImpTorqueParts};
use impedance_core::control::{JointPid, JointPidGains, JointReference};
use impedance_core::Model;
use std::ffi::c_char;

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

handle::ffi_law!(
    ImpJointPid,
    JointPid,
    ImpJointReference,
    |r: &ImpJointReference| {
        // SAFETY: the caller passes arrays of `r.nv`.
        unsafe { joint_reference(r) }
    }
);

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

/// Build a joint PID for `model` (copied) from its parameters as a JSON object, e.g.
/// `{"kp": 100, "ki": 0, "kd": 10, "integral_limit": 5}` (the keys, units and defaults: the parameter list at the end of this header,
/// or `impedance describe joint_pid`); `*out` is freed with `imp_joint_pid_free`.
///
/// # Safety
/// `model`, `params_json` (NUL-terminated UTF-8) and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_new(
    model: *const ImpModel,
    params_json: *const c_char,
    out: *mut *mut ImpJointPid,
) -> ImpStatus {
    handle::new(model, params_json, out)
}

/// The law's parameters now as a JSON object `imp_joint_pid_new` takes back (see
/// `imp_cartesian_params`).
///
/// # Safety
/// `law`, `len` valid; `buf` null or `cap` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn imp_joint_pid_params(
    law: *const ImpJointPid,
    buf: *mut c_char,
    cap: usize,
    len: *mut usize,
) -> ImpStatus {
    handle::params(law, buf, cap, len)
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
