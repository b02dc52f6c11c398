//! Rigid-body inertia: mass, centre of mass and rotational inertia.

use super::pose::Pose;
use crate::error::{Error, Result};
use crate::eval::Eval;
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

/// A rotational inertia written as `iso · 1 + u uᵀ + w wᵀ` (`iso` its smallest principal
/// moment; `u`, `w` the other two principal axes scaled by the square roots of their excess),
/// so a rotation `R I Rᵀ = iso · 1 + (R u)(R u)ᵀ + (R w)(R w)ᵀ` costs two vector rotations
/// instead of two matrix products. Computed once per body when the model is made or its
/// payload changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InertiaFactor {
    pub iso: f64,
    pub u: Vector3<f64>,
    pub w: Vector3<f64>,
}

impl InertiaFactor {
    pub const ZERO: InertiaFactor = InertiaFactor {
        iso: 0.0,
        u: Vector3::new(0.0, 0.0, 0.0),
        w: Vector3::new(0.0, 0.0, 0.0),
    };

    /// The factor of a symmetric positive semi-definite `i`.
    pub fn of(i: &Matrix3<f64>) -> InertiaFactor {
        if *i == Matrix3::zeros() {
            return InertiaFactor::ZERO;
        }
        let e = SymmetricEigen::new(*i);
        let mut k = [0usize, 1, 2];
        k.sort_unstable_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
        let iso = e.eigenvalues[k[0]];
        let axis = |n: usize| {
            let excess = e.eigenvalues[k[n]] - iso;
            e.eigenvectors.column(k[n]) * crate::math::sqrt(excess.max(0.0))
        };
        InertiaFactor {
            iso,
            u: axis(1),
            w: axis(2),
        }
    }

    /// The matrix `iso · 1 + u uᵀ + w wᵀ` (the unit test's reference).
    #[cfg(test)]
    pub fn matrix(&self) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.sym_with::<crate::eval::Plain>();
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// The matrix's distinct entries `[xx, yy, zz, xy, xz, yz]`, each sum of products
    /// evaluated by `M`.
    #[inline(always)]
    pub fn sym_with<M: Eval>(&self) -> [f64; 6] {
        let (u, w) = (&self.u, &self.w);
        let e = |a: usize, b: usize| M::mad(w[a], w[b], u[a] * u[b]);
        [
            self.iso + e(0, 0),
            self.iso + e(1, 1),
            self.iso + e(2, 2),
            e(0, 1),
            e(0, 2),
            e(1, 2),
        ]
    }

    /// `(iso · 1 + u uᵀ + w wᵀ) x`.
    #[inline(always)]
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        x * self.iso + self.u * self.u.dot(x) + self.w * self.w.dot(x)
    }

    /// The same inertia in axes rotated by `r` (`R I Rᵀ`), each sum of products evaluated
    /// by `M`.
    #[inline(always)]
    pub fn rotated_with<M: Eval>(&self, r: &Matrix3<f64>) -> InertiaFactor {
        InertiaFactor {
            iso: self.iso,
            u: super::pose::mul3v_with::<M>(r, &self.u),
            w: super::pose::mul3v_with::<M>(r, &self.w),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(feature = "std")]
    use crate::eval::Fused;
    use crate::eval::Plain;
    use crate::random::SplitMix64;

    /// The factor rebuilds the tensor, and its rotation equals `R I Rᵀ`, for degenerate
    /// (zero, isotropic, a rod, two equal moments) and random inertias.
    #[test]
    fn factor_rebuilds_and_rotates_the_tensor() {
        let mut rng = SplitMix64::new(7);
        let fixed = [
            Matrix3::zeros(),
            Matrix3::identity() * 0.3,
            Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.5)),
        ];
        for k in 0..204 {
            let i = if k < fixed.len() {
                fixed[k]
            } else {
                let a = Matrix3::from_fn(|_, _| rng.normal());
                a * a.transpose() * rng.range(1e-4, 10.0)
            };
            let f = InertiaFactor::of(&i);
            let scale = i.amax().max(1e-300);
            assert!(
                (f.matrix() - i).amax() <= 1e-14 * scale,
                "{i} vs {}",
                f.matrix()
            );
            let w = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            let r = crate::spatial::exp_so3(&w);
            let want = r * i * r.transpose();
            assert!((f.rotated_with::<Plain>(&r).matrix() - want).amax() <= 1e-14 * scale);
            #[cfg(feature = "std")]
            {
                let (plain, fused) = (f.sym_with::<Plain>(), f.sym_with::<Fused>());
                assert!(plain
                    .iter()
                    .zip(&fused)
                    .all(|(a, b)| (a - b).abs() <= 1e-14 * scale));
                assert!((f.rotated_with::<Fused>(&r).matrix() - want).amax() <= 1e-14 * scale);
            }
            let x = Vector3::new(rng.normal(), rng.normal(), rng.normal());
            assert!((f.apply(&x) - i * x).amax() <= 1e-14 * scale * x.amax());
        }
    }
}
