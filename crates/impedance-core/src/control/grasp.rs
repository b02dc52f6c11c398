//! Grasp geometry of two arms holding one rigid object (paper S3 §II, eqs. 3–7).
//!
//! `r_k` is the vector from the object point (Σ_e's origin) to end effector `k`, world axes.
//! (S3 calls it the vector "from the k-th end effector to the point fixed on the object", but
//! eqs. (3) and (7) are consistent only with the direction object → end effector, which is
//! what physics needs: the moment of `f_k` about the object point is `r_k × f_k`.)
//!
//! Wrenches `h_k = [f_k; μ_k]` are those end effector `k` exerts on the object, world axes,
//! moment about the end effector's origin.

use crate::spatial::{skew, Twist};
use crate::Vector6;
use nalgebra::{Isometry3, Matrix3, SMatrix, UnitQuaternion, Vector3};

/// 6 × 12 grasp matrix.
pub type GraspMatrix = SMatrix<f64, 6, 12>;
/// 12 × 6 right inverse of the grasp matrix, or the null-space basis.
pub type GraspInverse = SMatrix<f64, 12, 6>;

/// `W = [[I, 0, I, 0], [S(r₁), I, S(r₂), I]]` (eq. 3): `h_e = W [h₁; h₂]`.
#[must_use]
pub fn grasp_matrix(r1: &Vector3<f64>, r2: &Vector3<f64>) -> GraspMatrix {
    let mut w = GraspMatrix::zeros();
    for (k, r) in [r1, r2].iter().enumerate() {
        let c = 6 * k;
        w.fixed_view_mut::<3, 3>(0, c)
            .copy_from(&Matrix3::identity());
        w.fixed_view_mut::<3, 3>(3, c).copy_from(&skew(r));
        w.fixed_view_mut::<3, 3>(3, c + 3)
            .copy_from(&Matrix3::identity());
    }
    w
}

/// The load-sharing right inverse `W† = ½ [[I, 0], [−S(r₁), I], [I, 0], [−S(r₂), I]]`.
///
/// Each arm takes half of the external wrench, applied *through the object point* (its own
/// moment cancels `r_k × f_k`): with `h_i = 0` no arm pushes against the other, which is
/// the "no internal stress" requirement of Walker, Freeman & Marcus (1989) that S3 cites.
/// The Moore–Penrose inverse `Wᵀ(WWᵀ)⁻¹` does not have this property for `r₁ ≠ −r₂`: it
/// spreads moments into opposite forces (a test shows the difference).
#[must_use]
pub fn grasp_inverse(r1: &Vector3<f64>, r2: &Vector3<f64>) -> GraspInverse {
    let mut w = GraspInverse::zeros();
    for (k, r) in [r1, r2].iter().enumerate() {
        let row = 6 * k;
        w.fixed_view_mut::<3, 3>(row, 0)
            .copy_from(&(Matrix3::identity() * 0.5));
        w.fixed_view_mut::<3, 3>(row + 3, 0)
            .copy_from(&(skew(r) * -0.5));
        w.fixed_view_mut::<3, 3>(row + 3, 3)
            .copy_from(&(Matrix3::identity() * 0.5));
    }
    w
}

/// A basis `V` of the null space of `W`: `h_i = [f_i; μ_i]` ↦ arm 1 exerts `[f_i; μ_i]`,
/// arm 2 `[−f_i; −μ_i + (S(r₂) − S(r₁)) f_i]` — equal and opposite about the object point.
#[must_use]
pub fn null_space(r1: &Vector3<f64>, r2: &Vector3<f64>) -> GraspInverse {
    let mut v = GraspInverse::zeros();
    v.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    v.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::identity());
    v.fixed_view_mut::<3, 3>(6, 0)
        .copy_from(&(-Matrix3::identity()));
    v.fixed_view_mut::<3, 3>(9, 0)
        .copy_from(&(skew(r2) - skew(r1)));
    v.fixed_view_mut::<3, 3>(9, 3)
        .copy_from(&(-Matrix3::identity()));
    v
}

/// `V† = (VᵀV)⁻¹ Vᵀ (I − W†W)`, the left inverse of `V` with `V† W† = 0`, so that
/// `W†W + V V† = I` and `h = h_E + h_I` exactly (eqs. 4–6).
#[must_use]
pub fn null_space_inverse(r1: &Vector3<f64>, r2: &Vector3<f64>) -> SMatrix<f64, 6, 12> {
    let v = null_space(r1, r2);
    let p = SMatrix::<f64, 12, 12>::identity() - grasp_inverse(r1, r2) * grasp_matrix(r1, r2);
    let vtv = v.transpose() * v;
    // VᵀV is symmetric positive definite (V has full column rank).
    let inv = nalgebra::Cholesky::new(vtv)
        .map(|c| c.inverse())
        .unwrap_or_else(SMatrix::<f64, 6, 6>::identity);
    inv * v.transpose() * p
}

/// The external/internal split of two end-effector wrenches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decomposition {
    /// `h_e = W h`: the wrench the arms exert on the object, at the object point (world).
    pub external: Vector6,
    /// `h_E,k = (W†W h)_k`: each arm's share of it (eq. 5).
    pub external_parts: [Vector6; 2],
    /// `h_I,k = (V V† h)_k`: each arm's internal (squeezing/twisting) wrench (eq. 6).
    pub internal_parts: [Vector6; 2],
    /// `h_i = V† h`: the internal wrench coordinates `[f_i; μ_i]`.
    pub internal: Vector6,
}

impl Decomposition {
    /// All zero.
    #[must_use]
    pub fn zero() -> Self {
        Decomposition {
            external: Vector6::zeros(),
            external_parts: [Vector6::zeros(); 2],
            internal_parts: [Vector6::zeros(); 2],
            internal: Vector6::zeros(),
        }
    }
}

/// Split `h₁`, `h₂` (world, moments about each end effector) into external and internal parts.
#[must_use]
pub fn decompose(
    r1: &Vector3<f64>,
    r2: &Vector3<f64>,
    h1: &Vector6,
    h2: &Vector6,
) -> Decomposition {
    let mut h = SMatrix::<f64, 12, 1>::zeros();
    h.fixed_rows_mut::<6>(0).copy_from(h1);
    h.fixed_rows_mut::<6>(6).copy_from(h2);
    let external = grasp_matrix(r1, r2) * h;
    let h_e = grasp_inverse(r1, r2) * external;
    let h_i = h - h_e;
    let internal = null_space_inverse(r1, r2) * h;
    let part =
        |x: &SMatrix<f64, 12, 1>, k: usize| -> Vector6 { x.fixed_rows::<6>(6 * k).into_owned() };
    Decomposition {
        external,
        external_parts: [part(&h_e, 0), part(&h_e, 1)],
        internal_parts: [part(&h_i, 0), part(&h_i, 1)],
        internal,
    }
}

/// Motion of end effector `k` rigidly attached to the object (eq. 7): given the object pose
/// `x_we`, twist and acceleration (world axes, of Σ_e's origin) and the pose `x_ek` of the end
/// effector in the object frame, returns the end effector's pose, twist and acceleration.
#[must_use]
pub fn end_effector_motion(
    x_we: &Isometry3<f64>,
    twist: &Twist,
    acceleration: &Twist,
    x_ek: &Isometry3<f64>,
) -> (Isometry3<f64>, Twist, Twist) {
    let r = x_we.rotation * x_ek.translation.vector;
    let w = twist.angular;
    let pose = Isometry3::from_parts(
        (x_we.translation.vector + r).into(),
        UnitQuaternion::new_normalize(*(x_we.rotation * x_ek.rotation).quaternion()),
    );
    let v = Twist {
        linear: twist.linear + w.cross(&r),
        angular: w,
    };
    let a = Twist {
        linear: acceleration.linear + w.cross(&w.cross(&r)) + acceleration.angular.cross(&r),
        angular: acceleration.angular,
    };
    (pose, v, a)
}
