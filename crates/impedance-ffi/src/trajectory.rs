//! `ImpTrajectory`: a minimum-jerk pose trajectory (straight line, slerp), for references.

use crate::cartesian::ImpPoseReference;
use crate::model::{free, give};
use crate::status::{ffi_call, ImpStatus};
use crate::types::{deref, deref_mut, ImpPose, ImpTwist};
use impedance_core::control::TransformTrajectory;

/// A pose trajectory (opaque).
pub struct ImpTrajectory(TransformTrajectory);

/// From `start` at `t_start` to `goal` at `t_end` [s] (minimum jerk; at rest outside).
///
/// # Safety
/// `start`, `goal` and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_trajectory_new(
    start: *const ImpPose,
    goal: *const ImpPose,
    t_start: f64,
    t_end: f64,
    out: *mut *mut ImpTrajectory,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let a = deref(start, "start")?.isometry()?;
        let b = deref(goal, "goal")?.isometry()?;
        give(
            out,
            ImpTrajectory(TransformTrajectory::new(a, b, t_start, t_end)?),
        )
    })
}

/// Free a trajectory (null is a no-op).
///
/// # Safety
/// `trajectory` null or from `imp_trajectory_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_trajectory_free(trajectory: *mut ImpTrajectory) {
    free(trajectory);
}

/// The pose and twist at `t` [s] into `*reference`, the acceleration into `*acceleration`
/// (if not null).
///
/// # Safety
/// `trajectory` and `reference` valid; `acceleration` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_trajectory_sample(
    trajectory: *const ImpTrajectory,
    t: f64,
    reference: *mut ImpPoseReference,
    acceleration: *mut ImpTwist,
) -> ImpStatus {
    ffi_call(|| {
        let p = deref(trajectory, "trajectory")?.0.sample(t)?;
        *deref_mut(reference, "reference")? = ImpPoseReference {
            pose: ImpPose::from_isometry(&p.pose),
            twist: ImpTwist::from_twist(&p.twist),
            acceleration: ImpTwist::from_twist(&p.acceleration),
        };
        if let Some(a) = acceleration.as_mut() {
            *a = ImpTwist::from_twist(&p.acceleration);
        }
        Ok(())
    })
}
