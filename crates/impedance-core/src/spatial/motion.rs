//! Linear-first twist and wrench types.

use crate::Vector6;
use nalgebra::Vector3;

/// A twist (spatial velocity), linear part first: `[v; ω]` in [m/s] and [rad/s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Velocity of the reference point [m/s].
    pub linear: Vector3<f64>,
    /// Angular velocity [rad/s].
    pub angular: Vector3<f64>,
}

/// A wrench, force first: `[f; τ]` in \[N\] and [N·m].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force \[N\].
    pub force: Vector3<f64>,
    /// Moment about the reference point [N·m].
    pub torque: Vector3<f64>,
}

impl Twist {
    /// From a linear-first 6-vector `[v; ω]`.
    #[must_use]
    pub fn from_vector6(v: &Vector6) -> Self {
        Twist {
            linear: v.fixed_rows::<3>(0).into(),
            angular: v.fixed_rows::<3>(3).into(),
        }
    }
    /// As a linear-first 6-vector `[v; ω]`.
    #[must_use]
    pub fn to_vector6(&self) -> Vector6 {
        let (v, w) = (self.linear, self.angular);
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }
    /// Power `v·f + ω·τ` \[W\] delivered by `wrench` moving with this twist (same point, axes).
    #[must_use]
    pub fn power(&self, wrench: &Wrench) -> f64 {
        self.linear.dot(&wrench.force) + self.angular.dot(&wrench.torque)
    }
}

impl Wrench {
    /// From a force-first 6-vector `[f; τ]`.
    #[must_use]
    pub fn from_vector6(v: &Vector6) -> Self {
        Wrench {
            force: v.fixed_rows::<3>(0).into(),
            torque: v.fixed_rows::<3>(3).into(),
        }
    }
    /// As a force-first 6-vector `[f; τ]`.
    #[must_use]
    pub fn to_vector6(&self) -> Vector6 {
        let (f, t) = (self.force, self.torque);
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
    /// From paper S0's moment-first order `[m; f]` (conversion at the boundary).
    #[must_use]
    pub fn from_moment_first(v: &Vector6) -> Self {
        Wrench {
            force: v.fixed_rows::<3>(3).into(),
            torque: v.fixed_rows::<3>(0).into(),
        }
    }
    /// To paper S0's moment-first order `[m; f]`.
    #[must_use]
    pub fn to_moment_first(&self) -> Vector6 {
        let (f, t) = (self.force, self.torque);
        Vector6::new(t.x, t.y, t.z, f.x, f.y, f.z)
    }
}

impl core::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            torque: self.torque + o.torque,
        }
    }
}

impl core::ops::Neg for Wrench {
    type Output = Wrench;
    fn neg(self) -> Wrench {
        Wrench {
            force: -self.force,
            torque: -self.torque,
        }
    }
}
