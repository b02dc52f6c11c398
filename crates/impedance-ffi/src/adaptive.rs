//! `ImpAdaptiveForce`: paper S4's adaptive force tracking over a Cartesian impedance.

use crate::handle::{self, LawHandle};
use crate::model::{free, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, ImpStatus};
use crate::types::{deref, deref_mut, ImpPose, ImpState, ImpTorqueParts};
use impedance_core::control::{AdaptiveForceTracking, ForceReference};
use nalgebra::Vector3;
use std::ffi::c_char;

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

handle::ffi_law!(
    ImpAdaptiveForce,
    AdaptiveForceTracking,
    ImpForceReference,
    |r: &ImpForceReference| Ok(r.to_reference())
);

/// Build an S4 law for `model` (copied) from its parameters as a JSON object, e.g.
/// `{"stiffness": 500, "mass": 2, "alpha": 1e-4, "h0": 0.25, "omega_f": 6.28}` (the keys, units and defaults: the parameter list at the end of this header,
/// or `impedance describe adaptive`); `*out` is freed with `imp_adaptive_force_free`.
///
/// # Safety
/// `model`, `params_json` (NUL-terminated UTF-8) and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_new(
    model: *const ImpModel,
    params_json: *const c_char,
    out: *mut *mut ImpAdaptiveForce,
) -> ImpStatus {
    handle::new(model, params_json, out)
}

/// The law's parameters now as a JSON object `imp_adaptive_force_new` takes back (see
/// `imp_cartesian_params`).
///
/// # Safety
/// `law`, `len` valid; `buf` null or `cap` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn imp_adaptive_force_params(
    law: *const ImpAdaptiveForce,
    buf: *mut c_char,
    cap: usize,
    len: *mut usize,
) -> ImpStatus {
    handle::params(law, buf, cap, len)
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
