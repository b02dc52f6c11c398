//! Rigid-body inertia: mass, centre of mass and rotational inertia.

use super::pose::Pose;
use crate::error::{Error, Result};
use crate::name::Name;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Inertia of a rigid body in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass in the body frame \[m\].
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes [kg·m²].
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia::ZERO
    }
}

impl Inertia {
    /// No mass.
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Mass \[kg\], centre of mass \[m\] and rotational inertia about it [kg·m²], validated.
    ///
    /// Accepted: zero mass with zero inertia (a frame), and any symmetric positive
    /// semi-definite tensor whose principal moments obey the triangle inequality
    /// (`I₁ + I₂ ≥ I₃`; point masses and thin rods, which are semi-definite, are physical
    /// limits and are accepted, as Pinocchio does).
    ///
    /// # Errors
    /// [`Error::NegativeMass`], [`Error::InvalidInertia`] (not symmetric, a negative principal
    /// moment, triangle inequality violated), [`Error::NonFinite`].
    pub fn new(mass: f64, com: Vector3<f64>, rotational: Matrix3<f64>) -> Result<Self> {
        let link = Name::EMPTY;
        if !mass.is_finite() || !com.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { what: "inertia" });
        }
        if !rotational.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { what: "inertia" });
        }
        if mass < 0.0 {
            return Err(Error::NegativeMass { link, mass });
        }
        let scale = rotational.amax().max(1e-12);
        if (rotational - rotational.transpose()).amax() > 1e-9 * scale {
            return Err(Error::InvalidInertia {
                link,
                reason: "not symmetric",
            });
        }
        let ev = SymmetricEigen::new(rotational).eigenvalues;
        let tol = 1e-9 * scale;
        if ev.min() < -tol {
            return Err(Error::InvalidInertia {
                link,
                reason: "a principal moment is negative",
            });
        }
        let sum = ev.sum();
        if ev.iter().any(|&e| sum - e < e - tol) {
            return Err(Error::InvalidInertia {
                link,
                reason: "principal moments violate the triangle inequality",
            });
        }
        Ok(Inertia {
            mass,
            com,
            rotational,
        })
    }

    /// The same body seen from another frame: `x` is the pose of the body frame in that frame.
    #[must_use]
    pub(crate) fn transformed(&self, x: &Pose) -> Inertia {
        Inertia {
            mass: self.mass,
            com: x.transform_point(&self.com),
            rotational: x.r * self.rotational * x.r.transpose(),
        }
    }

    /// Two bodies rigidly joined, both expressed in the same frame (parallel-axis theorem).
    #[must_use]
    pub(crate) fn merged(&self, o: &Inertia) -> Inertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertia::ZERO;
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let shift = |i: &Inertia| {
            let d = i.com - c;
            i.rotational + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * i.mass
        };
        Inertia {
            mass: m,
            com: c,
            rotational: shift(self) + shift(o),
        }
    }
}
