//! A rotation-matrix rigid transform used inside the algorithms (cheaper to compose than
//! quaternions when axes are read off as columns).

use crate::eval::{Eval, Plain};
use crate::spatial::{quaternion_from_matrix, rotation_matrix};
use nalgebra::{Isometry3, Matrix3, Translation3, Vector3};

/// `X_AB` as a rotation matrix `r = R_AB` and translation `p = p_AB` (B's origin in A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };

    pub fn from_isometry(x: &Isometry3<f64>) -> Pose {
        Pose {
            r: rotation_matrix(x),
            p: x.translation.vector,
        }
    }

    pub fn to_isometry(self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.p), quaternion_from_matrix(&self.r))
    }

    /// `X_AC = X_AB * X_BC`.
    #[inline(always)]
    pub fn compose(&self, b: &Pose) -> Pose {
        self.compose_with::<Plain>(b)
    }

    /// [`Pose::compose`] with each sum of products evaluated by `M`.
    #[inline(always)]
    pub fn compose_with<M: Eval>(&self, b: &Pose) -> Pose {
        Pose {
            r: mul3_with::<M>(&self.r, &b.r),
            p: self.p + mul3v_with::<M>(&self.r, &b.p),
        }
    }

    /// A point given in B, expressed in A.
    #[inline(always)]
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.p + self.r * p
    }

    /// [`Pose::transform_point`] with each sum of products evaluated by `M`.
    #[inline(always)]
    pub fn transform_point_with<M: Eval>(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.p + mul3v_with::<M>(&self.r, p)
    }
}

/// URDF `rpy` (fixed-axis roll about x, then pitch about y, then yaw about z):
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`.
#[must_use]
pub fn rpy_matrix(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sr, cr) = crate::math::sin_cos(roll);
    let (sp, cp) = crate::math::sin_cos(pitch);
    let (sy, cy) = crate::math::sin_cos(yaw);
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// `a · b` for 3 × 3 matrices, written out (nalgebra's generic product is slower at this size).
#[inline(always)]
pub(crate) fn mul3(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    mul3_with::<Plain>(a, b)
}

/// [`mul3`] with each sum of products evaluated by `M`.
#[inline(always)]
pub(crate) fn mul3_with<M: Eval>(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let (a, b) = (a.as_slice(), b.as_slice()); // column-major
    let mut c = [0.0; 9];
    for j in 0..3 {
        let (b0, b1, b2) = (b[3 * j], b[3 * j + 1], b[3 * j + 2]);
        for i in 0..3 {
            c[3 * j + i] = M::mad(a[6 + i], b2, M::mad(a[3 + i], b1, a[i] * b0));
        }
    }
    Matrix3::from_column_slice(&c)
}

/// `a · v` for a 3 × 3 matrix and a 3-vector, written out.
#[inline(always)]
pub(crate) fn mul3v(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    mul3v_with::<Plain>(a, v)
}

/// [`mul3v`] with each sum of products evaluated by `M`.
#[inline(always)]
pub(crate) fn mul3v_with<M: Eval>(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let a = a.as_slice();
    let row = |i: usize| M::mad(a[6 + i], v.z, M::mad(a[3 + i], v.y, a[i] * v.x));
    Vector3::new(row(0), row(1), row(2))
}

/// A spatial 6-vector (linear first) with both halves rotated by `r`.
#[inline]
pub(crate) fn rotate6(r: &Matrix3<f64>, v: &crate::Vector6) -> crate::Vector6 {
    let l = mul3v(r, &Vector3::new(v[0], v[1], v[2]));
    let a = mul3v(r, &Vector3::new(v[3], v[4], v[5]));
    crate::Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}
