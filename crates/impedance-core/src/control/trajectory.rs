//! Reference trajectories: minimum-jerk time scaling and SE(3) pose interpolation.

use crate::error::{Error, Result};
use crate::spatial::{exp_so3, log_so3, pose_from_parts, rotation_matrix, Twist};
use nalgebra::{Isometry3, Vector3};

/// Minimum-jerk (quintic) time scaling on `τ ∈ [0, 1]`: `s = 10τ³ − 15τ⁴ + 6τ⁵`, with zero
/// velocity and acceleration at both ends. Returns `(s, ds/dτ, d²s/dτ²)`; clamped outside.
#[must_use]
pub fn min_jerk(tau: f64) -> (f64, f64, f64) {
    if tau <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if tau >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let t2 = tau * tau;
    let t3 = t2 * tau;
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * tau + t2),
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2),
    )
}

/// A pose, its twist and its acceleration at one instant (world axes; velocities of the
/// frame origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Pose `X_WD`.
    pub pose: Isometry3<f64>,
    /// Twist `[v; ω]` [m/s, rad/s].
    pub twist: Twist,
    /// Acceleration `[a; α]` [m/s², rad/s²] (classical acceleration of the origin).
    pub acceleration: Twist,
}

/// Interpolation between two poses over `[t_start, t_end]` with minimum-jerk time scaling,
/// as MATLAB's Transform Trajectory block used by paper S0 (`t_start = 0.5 s`, `t_end = 2 s`):
/// the position moves on the straight line, the orientation on the geodesic
/// `R(s) = R₀ exp(s log(R₀ᵀ R₁))`. Before `t_start` it holds the start pose, after `t_end`
/// the end pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransformTrajectory {
    start: Isometry3<f64>,
    end: Isometry3<f64>,
    t_start: f64,
    t_end: f64,
    rotation: Vector3<f64>,
}

impl TransformTrajectory {
    /// From `start` to `end` between `t_start` and `t_end` \[s\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `t_end > t_start`, both finite; a pose that is not
    /// valid ([`crate::valid::check_pose`]).
    pub fn new(
        start: Isometry3<f64>,
        end: Isometry3<f64>,
        t_start: f64,
        t_end: f64,
    ) -> Result<Self> {
        crate::valid::check_pose("trajectory start", &start)?;
        crate::valid::check_pose("trajectory end", &end)?;
        if !(t_start.is_finite() && t_end.is_finite() && t_end > t_start) {
            return Err(Error::InvalidParameter {
                what: "trajectory times",
                reason: "need t_end > t_start [s]",
            });
        }
        let rotation = log_so3(&(rotation_matrix(&start).transpose() * rotation_matrix(&end)));
        Ok(TransformTrajectory {
            start,
            end,
            t_start,
            t_end,
            rotation,
        })
    }

    /// The pose, twist and acceleration at time `t` \[s\] (held at the ends before
    /// `t_start` and after `t_end`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN `t`.
    pub fn sample(&self, t: f64) -> Result<TrajectoryPoint> {
        if t.is_nan() {
            return Err(Error::NonFinite { what: "t" });
        }
        let duration = self.t_end - self.t_start;
        let (s, ds, dds) = min_jerk((t - self.t_start) / duration);
        let (sd, sdd) = (ds / duration, dds / (duration * duration));
        let dp = self.end.translation.vector - self.start.translation.vector;
        let r0 = rotation_matrix(&self.start);
        let p = self.start.translation.vector + dp * s;
        let r = r0 * exp_so3(&(self.rotation * s));
        let w_world = r0 * self.rotation;
        Ok(TrajectoryPoint {
            pose: pose_from_parts(&r, &p),
            twist: Twist {
                linear: dp * sd,
                angular: w_world * sd,
            },
            acceleration: Twist {
                linear: dp * sdd,
                angular: w_world * sdd,
            },
        })
    }

    /// Start pose.
    #[must_use]
    pub fn start(&self) -> &Isometry3<f64> {
        &self.start
    }

    /// End pose.
    #[must_use]
    pub fn end(&self) -> &Isometry3<f64> {
        &self.end
    }
}
