//! Cholesky factorisation of the leading `n × n` block of a fixed-capacity matrix.

use crate::error::{Error, Result};
use crate::{math, JointMatrix};

/// `a = L Lᵀ` for the leading `n × n` block of symmetric `a`; `L` written to `l`'s lower
/// triangle (its strict upper triangle is zeroed).
///
/// # Errors
/// [`Error::Singular`] if the block is not positive definite.
pub(crate) fn cholesky(
    what: &'static str,
    a: &JointMatrix,
    n: usize,
    l: &mut JointMatrix,
) -> Result<()> {
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0) || !d.is_finite() {
            return Err(Error::Singular { what });
        }
        let d = math::sqrt(d);
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
            l[(j, i)] = 0.0;
        }
    }
    Ok(())
}

/// Solve `L y = b` in place (forward substitution), `n` entries of `b`.
pub(crate) fn solve_lower(l: &JointMatrix, n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solve `Lᵀ x = y` in place (back substitution).
pub(crate) fn solve_upper_transposed(l: &JointMatrix, n: usize, b: &mut [f64]) {
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Cholesky factor of a symmetric positive-definite 6 × 6 matrix, with hand-written solves
/// (nalgebra's generic ones are several times slower at this size).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Chol6 {
    l: [[f64; 6]; 6],
    inv_diag: [f64; 6],
}

impl Chol6 {
    /// Factor `a`; `None` if it is not positive definite.
    pub(crate) fn new(a: &crate::Matrix6) -> Option<Chol6> {
        let mut l = [[0.0; 6]; 6];
        for j in 0..6 {
            let mut d = a[(j, j)];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if !(d > 0.0) || !d.is_finite() {
                return None;
            }
            let d = math::sqrt(d);
            l[j][j] = d;
            for i in j + 1..6 {
                let mut s = a[(i, j)];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                l[i][j] = s / d;
            }
        }
        let mut inv_diag = [0.0; 6];
        for i in 0..6 {
            inv_diag[i] = 1.0 / l[i][i];
        }
        Some(Chol6 { l, inv_diag })
    }

    /// Solve `a x = b` (inlined: `inverse` runs it once per column).
    #[inline]
    pub(crate) fn solve(&self, b: &crate::Vector6) -> crate::Vector6 {
        let l = &self.l;
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i][k] * y[k];
            }
            y[i] = s * self.inv_diag[i];
        }
        for i in (0..6).rev() {
            let mut s = y[i];
            for k in i + 1..6 {
                s -= l[k][i] * y[k];
            }
            y[i] = s * self.inv_diag[i];
        }
        crate::Vector6::from_column_slice(&y)
    }

    /// `a⁻¹`.
    pub(crate) fn inverse(&self) -> crate::Matrix6 {
        let mut inv = crate::Matrix6::zeros();
        for c in 0..6 {
            let mut e = crate::Vector6::zeros();
            e[c] = 1.0;
            inv.set_column(c, &self.solve(&e));
        }
        inv
    }

    /// `√det a`, the product of the factor's diagonal.
    pub(crate) fn sqrt_det(&self) -> f64 {
        (0..6).map(|i| self.l[i][i]).product()
    }

    /// Smallest diagonal entry of the factor.
    pub(crate) fn min_diagonal(&self) -> f64 {
        (0..6).map(|i| self.l[i][i]).fold(f64::INFINITY, f64::min)
    }

    /// Largest diagonal entry of the factor.
    pub(crate) fn max_diagonal(&self) -> f64 {
        (0..6).map(|i| self.l[i][i]).fold(0.0, f64::max)
    }
}
