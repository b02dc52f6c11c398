//! Property tests of the spatial-math helpers: exp/log round trips on SO(3) and SE(3),
//! adjoint identities.

use impedance_core::spatial::{
    adjoint, adjoint_dual, exp_se3, exp_so3, log_se3, log_so3, quaternion_from_matrix,
    transform_twist, Twist, Wrench,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn iso() -> impl Strategy<Value = Isometry3<f64>> {
    (vec3(), vec3()).prop_map(|(t, w)| {
        Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(w))
    })
}

proptest! {
    /// Shepperd's method against nalgebra's own quaternion, on rotations of every angle up to
    /// π about any axis (so each of its four branches is taken: near π about x, y or z the
    /// largest component is not the scalar one), unit and with a non-negative scalar part.
    #[test]
    fn quaternion_from_matrix_matches_nalgebra(axis in vec3(), angle in 0.0..std::f64::consts::PI) {
        prop_assume!(axis.norm() > 1e-3);
        let q = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
        let q = if q.w < 0.0 { UnitQuaternion::new_unchecked(-q.into_inner()) } else { q };
        let got = quaternion_from_matrix(q.to_rotation_matrix().matrix());
        prop_assert!(got.w >= 0.0);
        prop_assert!((got.into_inner().norm() - 1.0).abs() < 1e-15);
        prop_assert!((got.coords - q.coords).amax() < 1e-14, "{got:?} vs {q:?}");
    }

    #[test]
    fn so3_exp_log_round_trip(w in vec3()) {
        // Keep |w| < π so the logarithm returns w itself.
        let w = if w.norm() >= 3.1 { w * (3.1 / w.norm()) } else { w };
        let r = exp_so3(&w);
        prop_assert!((log_so3(&r) - w).norm() < 1e-9);
        let q = UnitQuaternion::from_scaled_axis(w);
        prop_assert!((q.to_rotation_matrix().into_inner() - r).amax() < 1e-14);
    }

    #[test]
    fn se3_exp_log_round_trip(x in iso()) {
        let y = exp_se3(&log_se3(&x));
        prop_assert!((y.translation.vector - x.translation.vector).norm() < 1e-9);
        prop_assert!(y.rotation.angle_to(&x.rotation) < 1e-9);
    }

    #[test]
    fn adjoint_is_a_homomorphism(a in iso(), b in iso(), v in vec3(), w in vec3()) {
        let ab = a * b;
        prop_assert!((adjoint(&ab) - adjoint(&a) * adjoint(&b)).amax() < 1e-12 * 10.0);
        prop_assert!((adjoint(&a) * adjoint(&a.inverse()) - nalgebra::Matrix6::identity()).amax() < 1e-12 * 10.0);
        prop_assert!((adjoint_dual(&ab) - adjoint_dual(&a) * adjoint_dual(&b)).amax() < 1e-11);
        // Power invariance.
        let t = Twist { linear: v, angular: w };
        let f = Wrench { force: w, torque: v };
        let p_b = t.power(&f);
        let ta: Vector6<f64> = adjoint(&a) * t.to_vector6();
        let fa: Vector6<f64> = adjoint_dual(&a) * f.to_vector6();
        prop_assert!((ta.dot(&fa) - p_b).abs() < 1e-10 * (1.0 + p_b.abs()));
        prop_assert!((transform_twist(&a, &t).to_vector6() - ta).amax() < 1e-12 * 10.0);
    }
}

/// Half turns (and just short of them) about each axis: the branches whose largest component
/// is x, y or z.
#[test]
fn quaternion_from_matrix_of_half_turns() {
    for axis in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, -2.0, 0.5),
    ] {
        for angle in [std::f64::consts::PI, std::f64::consts::PI - 1e-3] {
            let q = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
            let got = quaternion_from_matrix(q.to_rotation_matrix().matrix());
            // q and −q are the same rotation; ours has w ≥ 0.
            let d = (got.coords - q.coords)
                .amax()
                .min((got.coords + q.coords).amax());
            assert!(d < 1e-14, "{axis} {angle}: {got:?} vs {q:?}");
            assert!(got.w >= 0.0);
        }
    }
}
