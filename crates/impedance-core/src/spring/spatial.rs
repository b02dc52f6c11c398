//! The co-stiffness spatial spring of paper S0 (Stramigioli; Fasse & Broenink).

use super::{check_psd3, check_psd6};
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use crate::model::pose::mul3;
use crate::spatial::{rotation_matrix, skew, Wrench};
use crate::Matrix6;
use nalgebra::{Isometry3, Matrix3, Vector3};

/// A 6-DOF spring between a desired frame D and a tip frame T, defined by its potential energy.
///
/// The stiffness is `K = [[K_o, K_c], [K_cᵀ, K_t]]` in paper S0's rotation-first order; here
/// [`stiffness`](Self::stiffness) returns it linear first, `[[K_t, K_cᵀ], [K_c, K_o]]`.
/// Co-stiffnesses `G_x = ½ tr(K_x) I − K_x` (S0 prints "½tr(K_x)I K_x": the minus sign is
/// missing there). With `R = R_DT`, `p = p_DT` (tip pose seen from the desired frame):
///
/// * `\[m\]× = −2 as(G_o R) − as(G_t Rᵀ\[p\]×\[p\]×R) − 2 as(G_c \[p\]× R)`
/// * `\[f\]× = −Rᵀ as(G_t \[p\]×) R − as(G_t Rᵀ \[p\]× R) − 2 as(G_c R)`
/// * `V = −¼ tr(\[p\]× G_t \[p\]×) − ¼ tr(\[p\]× R G_t Rᵀ \[p\]×) + tr(G_o) − tr(G_o R) + tr(G_c Rᵀ \[p\]×)`
///
/// `(f, m)` is the wrench the spring applies to the tip, in tip coordinates (moment about the
/// tip origin); it equals `−∇V` for body-twist displacements of the tip and `−K [p; θ]` for
/// small ones. The constant `tr(G_o)` makes `V = 0` when the frames coincide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialSpring {
    k_t: Matrix3<f64>,
    k_o: Matrix3<f64>,
    k_c: Matrix3<f64>,
    g_t: Matrix3<f64>,
    g_o: Matrix3<f64>,
    g_c: Matrix3<f64>,
    coupled: bool,
}

fn co_stiffness(k: &Matrix3<f64>) -> Matrix3<f64> {
    Matrix3::identity() * (0.5 * k.trace()) - k
}

impl SpatialSpring {
    /// Translational `K_t` [N/m], rotational `K_o` [N·m/rad] and coupling `K_c` [N/rad]
    /// stiffness (all 3 × 3).
    ///
    /// # Errors
    /// [`Error::NotSymmetric`] if any block is not symmetric (a non-symmetric `K_c` breaks
    /// the co-stiffness construction: the wrench is then no longer `−∇V`),
    /// [`Error::NotPositiveSemidefinite`] if the assembled 6 × 6 `K` has a negative eigenvalue,
    /// [`Error::NonFinite`] for NaN/∞ entries, [`Error::InvalidParameter`] for an entry beyond
    /// [`crate::valid::MAX_GAIN`].
    pub fn new(k_t: Matrix3<f64>, k_o: Matrix3<f64>, k_c: Matrix3<f64>) -> Result<Self> {
        check_psd3("K_t", &k_t)?;
        check_psd3("K_o", &k_o)?;
        crate::valid::check_symmetric("K_c", &k_c)?;
        let s = SpatialSpring {
            k_t,
            k_o,
            k_c,
            g_t: co_stiffness(&k_t),
            g_o: co_stiffness(&k_o),
            g_c: co_stiffness(&k_c),
            coupled: k_c.iter().any(|x| *x != 0.0),
        };
        // Entries within MAX_GAIN keep the co-stiffness (sums and differences of them) finite.
        check_psd6("K", &s.stiffness())?;
        Ok(s)
    }

    /// Diagonal stiffness without coupling: `K_t = diag(k_t)` [N/m], `K_o = diag(k_o)` [N·m/rad].
    ///
    /// # Errors
    /// As [`new`](Self::new): negative or non-finite entries are rejected.
    pub fn diagonal(k_t: Vector3<f64>, k_o: Vector3<f64>) -> Result<Self> {
        Self::new(
            Matrix3::from_diagonal(&k_t),
            Matrix3::from_diagonal(&k_o),
            Matrix3::zeros(),
        )
    }

    /// The 6 × 6 stiffness, linear first: `[[K_t, K_cᵀ], [K_c, K_o]]`.
    #[must_use]
    pub fn stiffness(&self) -> Matrix6 {
        let mut k = Matrix6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.k_t);
        k.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&self.k_c.transpose());
        k.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.k_c);
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.k_o);
        k
    }

    /// The same spring expressed in axes rotated by `r` (`r` maps the spring's axes to the
    /// new ones): every block becomes `r K rᵀ`. Conjugation keeps symmetry and definiteness,
    /// so no check is needed.
    #[must_use]
    pub fn rotated(&self, r: &Matrix3<f64>) -> SpatialSpring {
        let rt = r.transpose();
        let c = |k: &Matrix3<f64>| mul3(&mul3(r, k), &rt);
        SpatialSpring {
            k_t: c(&self.k_t),
            k_o: c(&self.k_o),
            k_c: c(&self.k_c),
            g_t: c(&self.g_t),
            g_o: c(&self.g_o),
            g_c: c(&self.g_c),
            coupled: self.coupled,
        }
    }

    /// `(1 − s) a + s b` for `s` in [0, 1] (a convex blend of two springs is a spring; the
    /// co-stiffnesses are linear in `K`, so they blend alike).
    #[must_use]
    pub(crate) fn lerp(a: &SpatialSpring, b: &SpatialSpring, s: f64) -> SpatialSpring {
        let l = |x: &Matrix3<f64>, y: &Matrix3<f64>| x * (1.0 - s) + y * s;
        SpatialSpring {
            k_t: l(&a.k_t, &b.k_t),
            k_o: l(&a.k_o, &b.k_o),
            k_c: l(&a.k_c, &b.k_c),
            g_t: l(&a.g_t, &b.g_t),
            g_o: l(&a.g_o, &b.g_o),
            g_c: l(&a.g_c, &b.g_c),
            coupled: a.coupled || b.coupled,
        }
    }

    /// Translational block `K_t` [N/m].
    #[must_use]
    pub fn translational(&self) -> &Matrix3<f64> {
        &self.k_t
    }

    /// Rotational block `K_o` [N·m/rad].
    #[must_use]
    pub fn rotational(&self) -> &Matrix3<f64> {
        &self.k_o
    }

    /// Coupling block `K_c` [N/rad].
    #[must_use]
    pub fn coupling(&self) -> &Matrix3<f64> {
        &self.k_c
    }

    /// Wrench on the tip T, in T coordinates (moment about T's origin), for tip pose
    /// `x_dt = X_DT` seen from the desired frame D.
    #[must_use]
    pub fn wrench(&self, x_dt: &Isometry3<f64>) -> Wrench {
        self.wrench_rp(&rotation_matrix(x_dt), &x_dt.translation.vector)
    }

    /// [`wrench`](Self::wrench) from `R_DT` and `p_DT` directly.
    #[must_use]
    pub(crate) fn wrench_rp(&self, r: &Matrix3<f64>, p_dt: &Vector3<f64>) -> Wrench {
        self.wrench_energy_rp(r, p_dt).0
    }

    /// [`wrench`](Self::wrench) and [`energy`](Self::energy) together from `R_DT` and
    /// `p_DT`, sharing their products. With `P = [p]×`:
    /// `m = −2 as(G_o R) − as(G_t Rᵀ P P R)`, `f = −Rᵀ as(G_t P) R − as(G_t Rᵀ P R)` (and
    /// `−2 as(G_c P R)`, `−2 as(G_c R)` when coupled), each `as(·)` taken from the six
    /// off-diagonal entries of its product and `Rᵀ [w]× R = [Rᵀ w]×`; `V` from traces of
    /// products (nine products each).
    pub(crate) fn wrench_energy_rp(&self, r: &Matrix3<f64>, p_dt: &Vector3<f64>) -> (Wrench, f64) {
        let p = skew(p_dt);
        let gt_rt = mul3(&self.g_t, &r.transpose());
        let p_r = mul3(&p, r);
        let gt_rt_p = mul3(&gt_rt, &p);
        let mut torque = -2.0 * vee_of_product(&self.g_o, r) - vee_of_product(&gt_rt_p, &p_r);
        let mut force =
            -(r.transpose() * vee_of_product(&self.g_t, &p)) - vee_of_product(&gt_rt, &p_r);
        // V = −¼ tr(P G_t P) − ¼ tr(P R G_t Rᵀ P) + tr(G_o) − tr(G_o R) [+ tr(G_c Rᵀ P)],
        // with tr(P G_t P) = tr(G_t P P) and tr(P R G_t Rᵀ P) = tr(G_t Rᵀ P · P R).
        let mut energy = -0.25 * trace_of_product(&self.g_t, &mul3(&p, &p))
            - 0.25 * trace_of_product(&gt_rt_p, &p_r)
            + self.g_o.trace()
            - trace_of_product(&self.g_o, r);
        if self.coupled {
            torque -= 2.0 * vee_of_product(&self.g_c, &p_r);
            force -= 2.0 * vee_of_product(&self.g_c, r);
            // tr(G_c Rᵀ P) = tr(G_c (Pᵀ R)ᵀ) = −tr(G_c (P R)ᵀ).
            energy -= self.g_c.component_mul(&p_r).sum();
        }
        (Wrench { force, torque }, energy)
    }

    /// Potential energy \[J\] stored for tip pose `x_dt = X_DT`; zero when the frames coincide.
    #[must_use]
    pub fn energy(&self, x_dt: &Isometry3<f64>) -> f64 {
        self.energy_rp(&rotation_matrix(x_dt), &x_dt.translation.vector)
    }

    /// [`energy`](Self::energy) from `R_DT` and `p_DT` directly.
    #[must_use]
    pub(crate) fn energy_rp(&self, r: &Matrix3<f64>, p_dt: &Vector3<f64>) -> f64 {
        self.wrench_energy_rp(r, p_dt).1
    }
}

/// `vee(as(a · b))` from the six off-diagonal entries of `a · b` only.
#[inline(always)]
fn vee_of_product(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Vector3<f64> {
    let e =
        |i: usize, j: usize| a[(i, 0)] * b[(0, j)] + a[(i, 1)] * b[(1, j)] + a[(i, 2)] * b[(2, j)];
    0.5 * Vector3::new(e(2, 1) - e(1, 2), e(0, 2) - e(2, 0), e(1, 0) - e(0, 1))
}

/// `tr(a · b) = Σ a_ij b_ji`.
#[inline(always)]
fn trace_of_product(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    a.component_mul(&b.transpose()).sum()
}
