//! SE(3): exponential/logarithm, adjoint maps, changes of frame and of reference point.

use super::so3::{exp_so3, log_so3, skew};
use super::{Twist, Wrench};
use crate::math;
use crate::{Matrix6, Vector6};
use nalgebra::{Isometry3, Matrix3, Translation3, Vector3};

/// The rotation matrix of a pose.
#[inline]
#[must_use]
pub fn rotation_matrix(x: &Isometry3<f64>) -> Matrix3<f64> {
    x.rotation.to_rotation_matrix().into_inner()
}

/// Adjoint `Ad_X` (6 × 6, linear first) of `X = X_AB`: maps a twist expressed in B (at B's
/// origin) to the same twist expressed in A (at A's origin).
///
/// `Ad_X = [[R, \[p\]×R], [0, R]]`.
#[must_use]
pub fn adjoint(x_ab: &Isometry3<f64>) -> Matrix6 {
    let r = rotation_matrix(x_ab);
    let pr = skew(&x_ab.translation.vector) * r;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&pr);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}

/// Dual adjoint for wrenches of `X = X_AB`: maps a wrench expressed in B (moment about B's
/// origin) to the same wrench expressed in A (moment about A's origin).
///
/// Equals `Ad_{X_BA}ᵀ = [[R, 0], [\[p\]×R, R]]`; power is preserved: with
/// `V_A = adjoint(X) V_B` and `F_A = adjoint_dual(X) F_B`, `V_A · F_A = V_B · F_B`.
#[must_use]
pub fn adjoint_dual(x_ab: &Isometry3<f64>) -> Matrix6 {
    let r = rotation_matrix(x_ab);
    let pr = skew(&x_ab.translation.vector) * r;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&pr);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}

/// Twist given in B (reference point B's origin) re-expressed in A (point A's origin).
#[must_use]
pub fn transform_twist(x_ab: &Isometry3<f64>, v_b: &Twist) -> Twist {
    let w = x_ab.rotation * v_b.angular;
    let v = x_ab.rotation * v_b.linear + x_ab.translation.vector.cross(&w);
    Twist {
        linear: v,
        angular: w,
    }
}

/// Wrench given in B (moment about B's origin) re-expressed in A (moment about A's origin).
#[must_use]
pub fn transform_wrench(x_ab: &Isometry3<f64>, f_b: &Wrench) -> Wrench {
    let f = x_ab.rotation * f_b.force;
    let t = x_ab.rotation * f_b.torque + x_ab.translation.vector.cross(&f);
    Wrench {
        force: f,
        torque: t,
    }
}

/// Same twist, same axes, reference point moved from P to Q: `v_Q = v_P + ω × p_PQ`.
#[must_use]
pub fn shift_twist(v_p: &Twist, p_pq: &Vector3<f64>) -> Twist {
    Twist {
        linear: v_p.linear + v_p.angular.cross(p_pq),
        angular: v_p.angular,
    }
}

/// Same wrench, same axes, moment taken about Q instead of P: `τ_Q = τ_P − p_PQ × f`.
#[must_use]
pub fn shift_wrench(f_p: &Wrench, p_pq: &Vector3<f64>) -> Wrench {
    Wrench {
        force: f_p.force,
        torque: f_p.torque - p_pq.cross(&f_p.force),
    }
}

/// Exponential of a body twist `ξ = [v; ω]` (one unit of time): the pose reached by moving
/// with constant body twist ξ from the identity.
#[must_use]
pub fn exp_se3(xi: &Vector6) -> Isometry3<f64> {
    let v = Vector3::new(xi[0], xi[1], xi[2]);
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let r = exp_so3(&w);
    let t2 = w.norm_squared();
    let (b, c) = if t2 < 1e-8 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = math::sqrt(t2);
        let (s, co) = math::sin_cos(t);
        ((1.0 - co) / t2, (t - s) / (t2 * t))
    };
    let k = skew(&w);
    let jl = Matrix3::identity() + b * k + c * (k * k);
    pose_from_parts(&r, &(jl * v))
}

/// Logarithm of a pose: the body twist `[v; ω]` with `exp_se3(ξ) == x`, |ω| ≤ π.
#[must_use]
pub fn log_se3(x: &Isometry3<f64>) -> Vector6 {
    let r = rotation_matrix(x);
    let w = log_so3(&r);
    let t2 = w.norm_squared();
    let t = math::sqrt(t2);
    // J_l⁻¹ = I − ½[ω]× + d [ω]×², d = (1 − (t/2)·cot(t/2)) / t².
    let d = if t < 1e-4 {
        1.0 / 12.0 + t2 / 720.0
    } else {
        let half = 0.5 * t;
        let (s, c) = math::sin_cos(half);
        (1.0 - half * c / s) / t2
    };
    let k = skew(&w);
    let jinv = Matrix3::identity() - 0.5 * k + d * (k * k);
    let v = jinv * x.translation.vector;
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// A pose from a rotation matrix (assumed orthonormal) and a translation.
#[must_use]
pub fn pose_from_parts(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(*p),
        super::so3::quaternion_from_matrix(r),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn pose() -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(0.3, -0.4, 1.1),
            UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3),
        )
    }

    #[test]
    fn adjoint_matches_transform_twist_and_wrench() {
        let x = pose();
        let v = Twist {
            linear: Vector3::new(0.1, 0.2, -0.3),
            angular: Vector3::new(-1.0, 0.5, 0.2),
        };
        let f = Wrench {
            force: Vector3::new(3.0, -1.0, 2.0),
            torque: Vector3::new(0.5, 0.1, -0.4),
        };
        let va = transform_twist(&x, &v);
        let fa = transform_wrench(&x, &f);
        assert!((adjoint(&x) * v.to_vector6() - va.to_vector6()).norm() < 1e-14);
        assert!((adjoint_dual(&x) * f.to_vector6() - fa.to_vector6()).norm() < 1e-14);
        // Power is frame independent.
        assert!((va.power(&fa) - v.power(&f)).abs() < 1e-13);
        // adjoint_dual(X) = Ad(X⁻¹)ᵀ
        assert!((adjoint_dual(&x) - adjoint(&x.inverse()).transpose()).norm() < 1e-14);
    }

    #[test]
    fn exp_log_se3_round_trip() {
        let x = pose();
        let xi = log_se3(&x);
        let y = exp_se3(&xi);
        assert!((y.translation.vector - x.translation.vector).norm() < 1e-13);
        assert!(y.rotation.angle_to(&x.rotation) < 1e-13);
    }

    #[test]
    fn shift_is_consistent_with_transform() {
        let v = Twist {
            linear: Vector3::new(0.1, 0.2, -0.3),
            angular: Vector3::new(-1.0, 0.5, 0.2),
        };
        let p = Vector3::new(0.5, -0.2, 0.1);
        // Moving the reference point by p equals re-expressing in a frame translated by p.
        let x = Isometry3::translation(p.x, p.y, p.z);
        let via_transform = transform_twist(&x.inverse(), &v);
        assert!((shift_twist(&v, &p).to_vector6() - via_transform.to_vector6()).norm() < 1e-15);
        let f = Wrench {
            force: Vector3::new(3.0, -1.0, 2.0),
            torque: Vector3::new(0.5, 0.1, -0.4),
        };
        let fw = transform_wrench(&x.inverse(), &f);
        assert!((shift_wrench(&f, &p).to_vector6() - fw.to_vector6()).norm() < 1e-15);
    }
}
