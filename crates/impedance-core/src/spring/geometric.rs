//! The geometrically consistent quaternion spring of paper S3 (Caccavale et al. 2008, eqs. 14–19).

use super::check_psd3;
use crate::error::Result;
use crate::spatial::{quaternion_error, rotation_matrix, skew, Wrench};
use nalgebra::{Isometry3, Matrix3, Vector3};

/// A 6-DOF spring between a desired frame Σ_d and a sprung frame Σ_r, without coupling.
///
/// With `Δp = p_d − p_r` (base frame) and `Q_dr = Q_r⁻¹ ∗ Q_d = {η, ε^r}` (`η ≥ 0`):
///
/// * `V_p = ½ Δpᵀ K′_p Δp`, `K′_p = ½ R_d K_p R_dᵀ + ½ R_r K_p R_rᵀ` (eq. 14)
/// * `f = K′_p Δp`, `μ_Δp = K″_p Δp` (eq. 15)
/// * `V_o = 2 ε^rᵀ K_o ε^r` (eq. 16)
/// * `μ_Δo = K′_o ε`, `K′_o = 2 Eᵀ(η, ε) R_r K_o R_rᵀ`, `E = ηI − S(ε)`, `ε = R_r ε^r` (eq. 17)
///
/// **Which `K″_p` we ship.** Paper S3 prints `K″_p = ½ S(Δp) R_d K_p R_dᵀ`. Differentiating
/// `V_p` for a rotation `δθ` of Σ_r about its own origin gives
/// `δV_p = ¼ Δpᵀ (S(δθ) A_r − A_r S(δθ)) Δp = −δθ · ½ S(Δp) A_r Δp` with `A_r = R_r K_p R_rᵀ`,
/// because only `A_r` in `K′_p` turns with Σ_r. So the moment that makes the wrench `−∇V` is
/// `K″_p = ½ S(Δp) R_r K_p R_rᵀ`, and that is what [`wrench`](Self::wrench) uses. The two
/// agree when `R_d = R_r` or `K_p` is isotropic; the printed one violates `−∇V` otherwise
/// (a test shows both facts).
///
/// The wrench is the one applied to Σ_r, in base coordinates, moment about Σ_r's origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometricSpring {
    k_p: Matrix3<f64>,
    k_o: Matrix3<f64>,
}

impl GeometricSpring {
    /// Translational `K_p` [N/m] and rotational `K_o` [N·m/rad] stiffness, both expressed
    /// in Σ_r at equilibrium.
    ///
    /// # Errors
    /// [`crate::Error::NotSymmetric`], [`crate::Error::NotPositiveSemidefinite`] or
    /// [`crate::Error::NonFinite`] for an invalid block.
    pub fn new(k_p: Matrix3<f64>, k_o: Matrix3<f64>) -> Result<Self> {
        check_psd3("K_p", &k_p)?;
        check_psd3("K_o", &k_o)?;
        Ok(GeometricSpring { k_p, k_o })
    }

    /// Diagonal stiffness `K_p = diag(k_p)` [N/m], `K_o = diag(k_o)` [N·m/rad].
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn diagonal(k_p: Vector3<f64>, k_o: Vector3<f64>) -> Result<Self> {
        Self::new(Matrix3::from_diagonal(&k_p), Matrix3::from_diagonal(&k_o))
    }

    /// Translational stiffness `K_p` [N/m].
    #[must_use]
    pub fn translational(&self) -> &Matrix3<f64> {
        &self.k_p
    }

    /// Rotational stiffness `K_o` [N·m/rad].
    #[must_use]
    pub fn rotational(&self) -> &Matrix3<f64> {
        &self.k_o
    }

    /// Elastic wrench on Σ_r (pose `x_wr`) pulled towards Σ_d (pose `x_wd`), both in the
    /// base frame; result in base coordinates, moment about Σ_r's origin (eq. 18).
    #[must_use]
    pub fn wrench(&self, x_wr: &Isometry3<f64>, x_wd: &Isometry3<f64>) -> Wrench {
        let r_r = rotation_matrix(x_wr);
        let r_d = rotation_matrix(x_wd);
        let dp = x_wd.translation.vector - x_wr.translation.vector;
        let a_r = r_r * self.k_p * r_r.transpose();
        let a_d = r_d * self.k_p * r_d.transpose();
        let force = 0.5 * (a_d + a_r) * dp;
        let mu_p = 0.5 * dp.cross(&(a_r * dp));
        let (eta, eps_r) = quaternion_error(&x_wr.rotation, &x_wd.rotation);
        let eps = r_r * eps_r;
        let e = Matrix3::identity() * eta - skew(&eps);
        let mu_o = 2.0 * e.transpose() * (r_r * self.k_o * r_r.transpose()) * eps;
        Wrench {
            force,
            torque: mu_p + mu_o,
        }
    }

    /// Potential energy `V_p + V_o` \[J\] (eqs. 14 and 16).
    #[must_use]
    pub fn energy(&self, x_wr: &Isometry3<f64>, x_wd: &Isometry3<f64>) -> f64 {
        let r_r = rotation_matrix(x_wr);
        let r_d = rotation_matrix(x_wd);
        let dp = x_wd.translation.vector - x_wr.translation.vector;
        let kp = 0.5 * (r_d * self.k_p * r_d.transpose() + r_r * self.k_p * r_r.transpose());
        let (_, eps_r) = quaternion_error(&x_wr.rotation, &x_wd.rotation);
        0.5 * dp.dot(&(kp * dp)) + 2.0 * eps_r.dot(&(self.k_o * eps_r))
    }
}
