//! `ImpAdaptiveForce`: paper S4's adaptive force tracking over a Cartesian impedance.

use crate::handle::LawHandle;
use crate::laws::CReference;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{deref, deref_mut, ImpPose};
use impedance_core::control::{AdaptiveForceTracking, ForceReference};
use nalgebra::Vector3;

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

impl CReference for ImpForceReference {
    type Core = ForceReference;
    unsafe fn to_core(&self) -> FfiResult<ForceReference> {
        Ok(if self.hold {
            ForceReference::held()
        } else {
            ForceReference::track(Vector3::from(self.force))
        })
    }
}

/// S4's adaptive force tracking (opaque).
pub struct ImpAdaptiveForce(pub(crate) LawHandle<AdaptiveForceTracking>);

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
