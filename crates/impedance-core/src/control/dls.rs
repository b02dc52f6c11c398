//! Damped least-squares (pseudo-)inverse of a task Jacobian.

use crate::algo::linalg::Chol6;
use crate::error::{Error, Result};
use crate::{math, Jacobian, Matrix6, Vector6};

/// A damped inverse `J# = Jᵀ (J Jᵀ + λ² I)⁻¹` (`nv × 6`), and how much damping it used.
///
/// It keeps the 6 × 6 factor `(J Jᵀ + λ² I)⁻¹` and borrows `J`, so that making one costs
/// nothing proportional to the joint capacity; [`apply`](Self::apply) forms `J# v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedInverse<'j> {
    jac: &'j Jacobian,
    /// `(J Jᵀ + λ² I)⁻¹`.
    pub factor: Matrix6,
    /// Damping λ used [same units as J's singular values].
    pub damping: f64,
    /// Smallest singular value of J.
    pub min_singular_value: f64,
    /// Number of joints.
    pub nv: usize,
}

impl DampedInverse<'_> {
    /// `J# v` (`nv` meaningful entries; the rest are zero).
    #[must_use]
    #[inline]
    pub fn apply(&self, v: &Vector6) -> crate::JointVector {
        let mut out = crate::JointVector::zeros();
        self.apply_into(v, out.as_mut_slice());
        out
    }

    /// `J# v` formed row by row of `J#` (`J#_rc = Σ_k J_kr F_kc`, then `Σ_c J#_rc v_c`): the
    /// association an iterative solver's results were computed with before the factor was
    /// kept, so its converged solutions (start poses of the scenarios) stay bit for bit.
    #[must_use]
    pub(crate) fn apply_by_rows(&self, v: &Vector6) -> crate::JointVector {
        let mut out = crate::JointVector::zeros();
        for r in 0..self.nv {
            let row = Vector6::from_fn(|c, _| {
                (0..6).map(|k| self.jac[(k, r)] * self.factor[(k, c)]).sum()
            });
            out[r] = (0..6).map(|c| row[c] * v[c]).sum();
        }
        out
    }

    /// `J# v` into the first `nv` entries of `out` (nothing else is written).
    #[inline]
    pub fn apply_into(&self, v: &Vector6, out: &mut [f64]) {
        let w = self.factor * v;
        for (r, o) in out.iter_mut().take(self.nv).enumerate() {
            *o = (0..6).map(|k| self.jac[(k, r)] * w[k]).sum();
        }
    }
}

/// `J# = Jᵀ (J Jᵀ + λ² I)⁻¹` with the damping of Nakamura & Hanafusa / Maciejewski & Klein:
/// `λ = 0` while the smallest singular value σ_min ≥ `threshold`, else
/// `λ² = max_damping² (1 − (σ_min/threshold)²)`. With `λ = 0` and a square, regular J this is
/// exactly `J⁻¹`; for a redundant arm it is the Moore–Penrose inverse.
///
/// # Errors
/// [`Error::Singular`] if `J Jᵀ + λ² I` cannot be inverted (a rank-deficient J with no damping),
/// [`Error::InvalidParameter`] for negative parameters.
pub fn damped_pseudo_inverse(
    jac: &Jacobian,
    nv: usize,
    threshold: f64,
    max_damping: f64,
) -> Result<DampedInverse<'_>> {
    if !(threshold >= 0.0 && max_damping >= 0.0) {
        return Err(Error::InvalidParameter {
            what: "damping",
            reason: "threshold and max damping must be non-negative",
        });
    }
    let jjt = jjt(jac, nv);
    let chol = Chol6::new(&jjt);
    let inv0 = chol.map(|c| c.inverse());
    let sigma_min = match &inv0 {
        Some(inv) => math::sqrt(min_eigenvalue(inv)),
        None => 0.0,
    };
    let lambda2 = if sigma_min >= threshold || threshold == 0.0 {
        0.0
    } else {
        let r = sigma_min / threshold;
        max_damping * max_damping * (1.0 - r * r)
    };
    let inv = match (lambda2 == 0.0, inv0) {
        (true, Some(inv)) => inv,
        _ => Chol6::new(&(jjt + Matrix6::identity() * lambda2))
            .ok_or(Error::Singular {
                what: "J Jᵀ + λ² I",
            })?
            .inverse(),
    };
    Ok(DampedInverse {
        jac,
        factor: inv,
        damping: math::sqrt(lambda2),
        min_singular_value: sigma_min,
        nv,
    })
}

/// Smallest eigenvalue of an SPD 6 × 6 matrix `A` given `A⁻¹`: power iteration on `A⁻¹` with a
/// Rayleigh quotient (12 steps; near a singularity the gap to the next eigenvalue is large and
/// it converges in a few). Far cheaper than a full eigen-decomposition.
fn min_eigenvalue(a_inv: &Matrix6) -> f64 {
    let mut x = Vector6::repeat(1.0 / math::sqrt(6.0));
    let mut mu = 0.0;
    for _ in 0..12 {
        let y = a_inv * x;
        mu = x.dot(&y);
        let n = y.norm();
        if !(n > 0.0 && n.is_finite()) {
            return 0.0;
        }
        x = y / n;
    }
    if mu > 0.0 {
        1.0 / mu
    } else {
        0.0
    }
}

/// `J J ᵀ` (6 × 6) of the first `nv` columns.
pub(crate) fn jjt(jac: &Jacobian, nv: usize) -> Matrix6 {
    let mut a = Matrix6::zeros();
    for r in 0..6 {
        for c in r..6 {
            let v: f64 = (0..nv).map(|k| jac[(r, k)] * jac[(c, k)]).sum();
            a[(r, c)] = v;
            a[(c, r)] = v;
        }
    }
    a
}

/// `Jᵀ (J Jᵀ + λ² I)⁻¹` for a given `λ²`, as a [`DampedInverse`].
pub(crate) fn inverse_with<'j>(
    jac: &'j Jacobian,
    jjt: &Matrix6,
    nv: usize,
    lambda2: f64,
) -> Result<DampedInverse<'j>> {
    let a = jjt + Matrix6::identity() * lambda2;
    let factor = Chol6::new(&a)
        .ok_or(Error::Singular {
            what: "J Jᵀ + λ² I",
        })?
        .inverse();
    Ok(DampedInverse {
        jac,
        factor,
        damping: math::sqrt(lambda2),
        min_singular_value: f64::NAN,
        nv,
    })
}
