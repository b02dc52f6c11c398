//! SO(3): skew/vee, exponential and logarithm, unit-quaternion errors.

use crate::math;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The cross-product matrix `\[v\]×`, so that `skew(a) * b == a.cross(&b)`.
#[inline]
#[must_use]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The vector of a skew-symmetric matrix: `vee(skew(v)) == v`.
///
/// For a general matrix this reads the skew-symmetric part, i.e. `vee(m) == vee(skew_part(m))`.
#[inline]
#[must_use]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// The skew-symmetric part `as(A) = ½ (A − Aᵀ)` (paper S0's `as(·)` operator).
#[inline]
#[must_use]
pub fn skew_part(a: &Matrix3<f64>) -> Matrix3<f64> {
    0.5 * (a - a.transpose())
}

/// Rotation matrix `exp([ω]×)` of a rotation vector ω \[rad\] (Rodrigues), accurate near 0.
#[must_use]
pub fn exp_so3(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = math::sqrt(t2);
    // a = sin t / t, b = (1 − cos t) / t², with Taylor series below 1e-4 rad (error < 1e-17).
    let (a, b) = if t < 1e-4 {
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        let (s, c) = math::sin_cos(t);
        (s / t, (1.0 - c) / t2)
    };
    let k = skew(w);
    Matrix3::identity() + a * k + b * (k * k)
}

/// Unit quaternion of a rotation matrix (Shepperd's method: well conditioned everywhere).
///
/// The result has a non-negative scalar part.
#[must_use]
#[inline]
pub fn quaternion_from_matrix(r: &Matrix3<f64>) -> UnitQuaternion<f64> {
    // Each branch gives the quaternion times 4·(its largest component): the largest is then
    // normalised away, so one square root and one division serve (instead of a root for the
    // scale, three divisions, and the normalisation's root and divisions).
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let (w, x, y, z);
    if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
        w = 1.0 + tr;
        x = r[(2, 1)] - r[(1, 2)];
        y = r[(0, 2)] - r[(2, 0)];
        z = r[(1, 0)] - r[(0, 1)];
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        w = r[(2, 1)] - r[(1, 2)];
        x = 1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)];
        y = r[(0, 1)] + r[(1, 0)];
        z = r[(0, 2)] + r[(2, 0)];
    } else if r[(1, 1)] >= r[(2, 2)] {
        w = r[(0, 2)] - r[(2, 0)];
        x = r[(0, 1)] + r[(1, 0)];
        y = 1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)];
        z = r[(1, 2)] + r[(2, 1)];
    } else {
        w = r[(1, 0)] - r[(0, 1)];
        x = r[(0, 2)] + r[(2, 0)];
        y = r[(1, 2)] + r[(2, 1)];
        z = 1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)];
    }
    let n = math::sqrt(w * w + x * x + y * y + z * z);
    let s = if w < 0.0 { -1.0 / n } else { 1.0 / n };
    UnitQuaternion::new_unchecked(Quaternion::new(w * s, x * s, y * s, z * s))
}

/// Rotation vector ω with `exp_so3(ω) == r`, |ω| ∈ [0, π].
///
/// Goes through the unit quaternion, `θ = 2·atan2(|ε|, η)`, which stays accurate near 0 and
/// near π (where `acos((tr R − 1)/2)` loses half the digits).
#[must_use]
#[inline]
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let q = quaternion_from_matrix(r);
    log_quaternion(&q)
}

/// Rotation vector of a unit quaternion, taking the shorter way (|ω| ≤ π).
#[must_use]
pub(crate) fn log_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (mut eta, mut eps) = (q.w, q.imag());
    if eta < 0.0 {
        eta = -eta;
        eps = -eps;
    }
    let s = eps.norm();
    if s < 1e-8 {
        // θ/sin(θ/2) → 2 (1 + θ²/24): with s ≈ θ/2, θ ≈ 2s.
        eps * (2.0 / eta) * (1.0 - s * s / (3.0 * eta * eta))
    } else {
        let theta = 2.0 * math::atan2(s, eta);
        eps * (theta / s)
    }
}

/// Vector part of the unit-quaternion orientation error from `current` to `desired`.
///
/// Returns `ε` of `Q = current⁻¹ ∗ desired` with the sign chosen so that `η ≥ 0`
/// (shortest rotation), expressed in the *current* frame, together with `η`. This is the
/// error of papers S1 (eq. 2) and S3 (eqs. 9 and 12); `2ε ≈ θ` for small errors.
#[must_use]
pub fn quaternion_error(
    current: &UnitQuaternion<f64>,
    desired: &UnitQuaternion<f64>,
) -> (f64, Vector3<f64>) {
    let q = current.inverse() * desired;
    if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).abs().max() < tol
    }

    #[test]
    fn skew_vee_round_trip() {
        let v = Vector3::new(0.3, -1.2, 2.5);
        assert_eq!(vee(&skew(&v)), v);
        let b = Vector3::new(-0.7, 0.1, 0.4);
        assert!((skew(&v) * b - v.cross(&b)).norm() < 1e-15);
    }

    #[test]
    fn exp_log_near_zero_and_pi() {
        for &t in &[0.0, 1e-12, 1e-7, 1e-3, 0.5, 2.0, PI - 1e-6, PI - 1e-10, PI] {
            let axis = Vector3::new(0.2, -0.5, 0.84).normalize();
            let w = axis * t;
            let r = exp_so3(&w);
            assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-15);
            let w2 = log_so3(&r);
            // At exactly π, ω and −ω are the same rotation.
            let err = (w2 - w).norm().min((w2 + w).norm());
            assert!(err < 1e-9, "t = {t}: err {err}");
            assert!(close(&exp_so3(&w2), &r, 1e-14));
        }
    }

    #[test]
    fn exp_small_angle_matches_series() {
        // exp(\[w\]x) = I + \[w\]x + ½\[w\]x² + O(|w|³); for |w| = 1e-6 the cubic term is 1e-19.
        let w = Vector3::new(1e-6, -2e-6, 0.5e-6);
        let k = skew(&w);
        let expect = Matrix3::identity() + k + 0.5 * k * k;
        // Entries are ~1, so compare at a few ulps.
        assert!(close(&exp_so3(&w), &expect, 4e-16));
    }

    #[test]
    fn quaternion_error_small_is_half_angle() {
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let d = r * UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, 2e-4, -3e-4));
        let (eta, eps) = quaternion_error(&r, &d);
        assert!(eta > 0.0);
        assert!((2.0 * eps - Vector3::new(1e-4, 2e-4, -3e-4)).norm() < 1e-11);
    }
}
