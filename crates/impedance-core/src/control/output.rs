//! What every control law reads (joint state, measured wrench) and writes (torque parts).

use super::safety::SafetyFlags;
use crate::spatial::Wrench;
use crate::JointVector;

/// Joint state of the robot at one control step, plus the measured wrench.
#[derive(Debug, Clone, Copy)]
pub struct RobotState<'a> {
    /// Joint positions, `nv` [rad or m].
    pub q: &'a [f64],
    /// Joint velocities, `nv` [rad/s or m/s].
    pub qd: &'a [f64],
    /// Measured wrench the controlled frame exerts on the environment (world axes, moment
    /// about the frame origin) [N, N·m]; zero when there is no sensor.
    pub wrench: Wrench,
}

impl<'a> RobotState<'a> {
    /// State without a wrench measurement.
    #[must_use]
    pub fn new(q: &'a [f64], qd: &'a [f64]) -> Self {
        RobotState {
            q,
            qd,
            wrench: Wrench::default(),
        }
    }

    /// The same state with a measured wrench.
    #[must_use]
    pub fn with_wrench(mut self, wrench: Wrench) -> Self {
        self.wrench = wrench;
        self
    }

    /// `true` if every number is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.q.iter().chain(self.qd).all(|x| x.is_finite())
            && self.wrench.to_vector6().iter().all(|x| x.is_finite())
    }
}

/// The commanded joint torque and its parts, `nv` entries each [N·m or N].
///
/// `total` is what leaves the controller (after the safety layer); `stiffness + damping +
/// gravity + feedforward` is what the law asked for before saturation and rate limiting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueParts {
    /// Number of meaningful entries.
    pub nv: usize,
    /// Commanded torque after the safety layer.
    pub total: JointVector,
    /// Elastic (spring) part.
    pub stiffness: JointVector,
    /// Damping part.
    pub damping: JointVector,
    /// Gravity compensation part.
    pub gravity: JointVector,
    /// Feed-forward part (desired force, inertial and Coriolis terms, PID integral, …).
    pub feedforward: JointVector,
    /// What the safety layer did.
    pub flags: SafetyFlags,
}

impl TorqueParts {
    /// All zero, for `nv` joints.
    #[must_use]
    pub fn zeros(nv: usize) -> Self {
        TorqueParts {
            nv,
            total: JointVector::zeros(),
            stiffness: JointVector::zeros(),
            damping: JointVector::zeros(),
            gravity: JointVector::zeros(),
            feedforward: JointVector::zeros(),
            flags: SafetyFlags::default(),
        }
    }

    /// Start a step for `nv` joints in place: the first `nv` entries of every part and the
    /// flags become zero (entries past `nv` are never written by a law, so they stay zero).
    #[inline]
    pub fn clear(&mut self, nv: usize) {
        let n = nv.min(crate::MAX_NV);
        self.nv = n;
        // One pass over the five parts (a `fill` each would be five `memset` calls).
        for i in 0..n {
            self.total[i] = 0.0;
            self.stiffness[i] = 0.0;
            self.damping[i] = 0.0;
            self.gravity[i] = 0.0;
            self.feedforward[i] = 0.0;
        }
        self.flags = SafetyFlags::default();
    }

    /// Sum of the parts (the torque before the safety layer).
    #[must_use]
    pub fn requested(&self) -> JointVector {
        let mut sum = JointVector::zeros();
        for i in 0..self.nv.min(crate::MAX_NV) {
            sum[i] = self.requested_at(i);
        }
        sum
    }

    /// The sum of the parts of joint `i` (`i < MAX_NV`).
    #[inline]
    pub(crate) fn requested_at(&self, i: usize) -> f64 {
        self.stiffness[i] + self.damping[i] + self.gravity[i] + self.feedforward[i]
    }

    /// `total` ← the sum of the parts (first `nv` entries; the rest stay zero).
    #[inline]
    pub(crate) fn sum_requested_into_total(&mut self) {
        for i in 0..self.nv.min(crate::MAX_NV) {
            self.total[i] = self.requested_at(i);
        }
    }

    /// The commanded torque as a slice of length `nv`.
    #[must_use]
    pub fn tau(&self) -> &[f64] {
        &self.total.as_slice()[..self.nv]
    }
}
