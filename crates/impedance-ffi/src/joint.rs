//! `ImpJointPid`: joint PID with gravity compensation and anti-windup.

use crate::handle::LawHandle;
use crate::laws::CReference;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{check_len, deref, deref_mut, slice};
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

impl CReference for ImpJointReference {
    type Core = JointReference;
    unsafe fn to_core(&self) -> FfiResult<JointReference> {
        let q = slice(self.q, self.nv, "reference.q")?;
        if self.qd.is_null() {
            Ok(JointReference::position(q)?)
        } else {
            Ok(JointReference::new(
                q,
                slice(self.qd, self.nv, "reference.qd")?,
            )?)
        }
    }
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
