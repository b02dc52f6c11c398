//! The reference S0 (and S1) follow: one sample of a streamed pose with its twist and
//! acceleration, and what the one input screen checks of it.

use crate::control::law::{pose_is_finite, Screen};
use crate::control::trajectory::TrajectoryPoint;
use crate::error::Result;
use crate::spatial::Twist;
use nalgebra::Isometry3;

/// The desired pose of the controlled frame and (optionally) its twist and acceleration: one
/// sample of a streamed reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseReference {
    /// `X_WD`.
    pub pose: Isometry3<f64>,
    /// `V_WD` (world axes, velocity of D's origin) [m/s, rad/s]; read by the Cartesian damping
    /// and, with the feed-forward, by the task acceleration.
    pub twist: Twist,
    /// `A_WD`, `d/dt V_WD` (world axes: the acceleration of D's origin and D's angular
    /// acceleration) [m/s², rad/s²]; read only with the feed-forward or in the operational-space
    /// mode ([`TaskDynamics`](super::TaskDynamics)).
    pub acceleration: Twist,
}

impl PoseReference {
    /// A pose with its twist and acceleration.
    #[must_use]
    pub fn new(pose: Isometry3<f64>, twist: Twist, acceleration: Twist) -> Self {
        PoseReference {
            pose,
            twist,
            acceleration,
        }
    }
}

impl From<Isometry3<f64>> for PoseReference {
    fn from(pose: Isometry3<f64>) -> Self {
        PoseReference::new(pose, Twist::default(), Twist::default())
    }
}

impl From<TrajectoryPoint> for PoseReference {
    fn from(p: TrajectoryPoint) -> Self {
        PoseReference::new(p.pose, p.twist, p.acceleration)
    }
}

impl PoseReference {
    /// The twist and the acceleration, the twelve numbers the screen checks beside the pose.
    #[inline]
    fn motion(&self) -> [f64; 12] {
        let (v, a) = (&self.twist, &self.acceleration);
        [
            v.linear.x,
            v.linear.y,
            v.linear.z,
            v.angular.x,
            v.angular.y,
            v.angular.z,
            a.linear.x,
            a.linear.y,
            a.linear.z,
            a.angular.x,
            a.angular.y,
            a.angular.z,
        ]
    }
}

impl Screen for PoseReference {
    fn is_finite(&self) -> bool {
        pose_is_finite(&self.pose) && crate::error::all_finite(&self.motion())
    }

    fn check_shape(&self) -> Result<()> {
        crate::valid::check_pose_shape("reference pose", &self.pose)?;
        crate::valid::check_magnitude("reference", &self.motion())
    }

    #[inline]
    fn check_shape_and_finite(&self) -> Result<bool> {
        crate::valid::check_pose_shape("reference pose", &self.pose)?;
        let motion = self.motion();
        // Every number within the bound is finite too (a NaN fails the comparison): one pass.
        let within = motion
            .iter()
            .fold(true, |ok, x| ok & (x.abs() <= crate::valid::MAX_REFERENCE));
        if !within {
            crate::valid::check_magnitude("reference", &motion)?;
            return Ok(pose_is_finite(&self.pose) && crate::error::all_finite(&motion));
        }
        Ok(pose_is_finite(&self.pose))
    }
}
