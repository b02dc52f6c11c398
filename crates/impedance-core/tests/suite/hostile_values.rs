//! The second robustness round's reproducers, each a typed error or a documented recovery:
//! huge negative stiffness and damping, extreme references that used to poison a set-point
//! filter or S4's adaptation, limits and checks that NaN or −∞ used to switch off, NaN
//! trajectories — and the shared matrix rule checked against a reference, with a planted
//! naive rule (the one that accepted −1e308) shown to fail the same property.

use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, CartesianImpedanceGains, ControlLaw, ForceReference,
    HoganGains, HoganImpedance, NullspacePosture, PoseFilter, PoseReference, RobotState,
    SafetyLimits, TransformTrajectory,
};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Wrench;
use impedance_core::spring::{GeometricSpring, SpatialSpring};
use impedance_core::{frame_placement, valid, Data, Error, JointVector, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, Matrix6, Quaternion, SymmetricEigen, UnitQuaternion, Vector3};

use crate::common::{adaptive_params, random_chain};

const Q: [f64; 7] = [0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2];
const QD: [f64; 7] = [0.1, -0.2, 0.3, 0.0, 0.1, -0.1, 0.2];

fn model() -> Model {
    random_chain(26, 7)
}

fn tip(model: &Model) -> Isometry3<f64> {
    frame_placement(model, &mut Data::new(model), &Q, model.ee_frame()).unwrap()
}

fn typed(r: Result<impl std::fmt::Debug, Error>, what: &str) {
    let e = r.expect_err(what);
    assert!(!e.to_string().is_empty(), "{what}: {e:?}");
}

#[test]
fn huge_negative_stiffness_and_damping_are_refused_everywhere() {
    let huge = Matrix3::from_diagonal_element(-1e308);
    let k = Matrix3::from_diagonal_element(100.0);
    typed(
        SpatialSpring::new(huge, k, Matrix3::zeros()),
        "SpatialSpring K_t",
    );
    typed(
        SpatialSpring::new(k, huge, Matrix3::zeros()),
        "SpatialSpring K_o",
    );
    typed(GeometricSpring::new(huge, k), "GeometricSpring K_p");
    typed(GeometricSpring::new(k, huge), "GeometricSpring K_o");
    let spring = SpatialSpring::new(k, k, Matrix3::zeros()).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[0.1; 7]).unwrap();
    typed(
        gains.with_cartesian_damping(Matrix6::from_diagonal_element(-1e308)),
        "Cartesian damping",
    );
    let model = model();
    let mut law = CartesianImpedance::new(&model, model.ee_frame(), gains).unwrap();
    let mut d = JointVector::zeros();
    d[0] = -1e308;
    typed(law.set_damping(d, Matrix6::zeros()), "set_damping joint");
    typed(
        law.set_damping(JointVector::zeros(), Matrix6::from_diagonal_element(-1e308)),
        "set_damping Cartesian",
    );
    // A negative entry within range is refused by its eigenvalue, reported in its own units.
    match SpatialSpring::new(Matrix3::from_diagonal_element(-2e11), k, Matrix3::zeros()) {
        Err(Error::NotPositiveSemidefinite { min_eigenvalue, .. }) => {
            assert!(
                (min_eigenvalue + 2e11).abs() < 1e-3 * 2e11,
                "{min_eigenvalue}"
            );
        }
        other => panic!("expected NotPositiveSemidefinite, got {other:?}"),
    }
    // A co-stiffness whose product overflows is refused, not turned into NaN.
    typed(
        SpatialSpring::new(k, k, Matrix3::from_diagonal_element(1e300)),
        "overflowing K_c",
    );
}

/// A symmetric 3 × 3 matrix of random eigenvalues (some negative, some huge) and axes.
fn random_symmetric(r: &mut SplitMix64) -> Matrix3<f64> {
    let scale = 10f64.powf(r.range(-300.0, 308.0));
    let e = Vector3::new(r.range(-1.0, 1.0), r.range(0.0, 1.0), r.range(0.0, 1.0)) * scale;
    let axis = Vector3::new(r.normal(), r.normal(), r.normal());
    let rot = UnitQuaternion::from_scaled_axis(axis).to_rotation_matrix();
    let m = rot.matrix() * Matrix3::from_diagonal(&e) * rot.matrix().transpose();
    // Exactly symmetric, as a user would write it.
    Matrix3::from_fn(|i, j| if i <= j { m[(i, j)] } else { m[(j, i)] })
}

/// The property of a matrix rule: it accepts exactly the finite, in-range, symmetric
/// matrices whose eigenvalues (of the matrix scaled to 1, in exact-enough arithmetic) are not
/// below −tol. The first counterexample, if any.
fn counterexample(check: impl Fn(&Matrix3<f64>) -> bool) -> Option<Matrix3<f64>> {
    let mut r = SplitMix64::new(26);
    let mut cases: Vec<Matrix3<f64>> = (0..4000).map(|_| random_symmetric(&mut r)).collect();
    cases.push(Matrix3::from_diagonal_element(-1e308));
    cases.push(Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1e308)));
    cases.into_iter().find(|m| {
        let big = m.amax();
        let reference = big <= valid::MAX_GAIN && {
            let unit = m / big.max(1.0);
            SymmetricEigen::new(unit).eigenvalues.min() >= -valid::MATRIX_TOL
        };
        check(m) != reference
    })
}

#[test]
fn the_matrix_rule_accepts_exactly_the_valid_matrices() {
    assert_eq!(
        counterexample(|m| valid::check_psd3("K", m).is_ok()),
        None,
        "check_psd3 disagrees with the reference"
    );
}

#[test]
fn a_planted_naive_matrix_rule_fails_the_same_property() {
    // The rule before this round: symmetrise, eigenvalues, refuse below −tol. Its overflow
    // (0.5·(K + Kᵀ) of −1e308 is −∞, the eigenvalues NaN, `NaN < −tol` false) accepts −1e308.
    let naive = |m: &Matrix3<f64>| {
        let min = SymmetricEigen::new(0.5 * (m + m.transpose()))
            .eigenvalues
            .min();
        // `NaN < −tol` is false: a NaN eigenvalue passed.
        min.is_nan() || min >= -valid::MATRIX_TOL * m.amax().max(1.0)
    };
    assert!(
        counterexample(naive).is_some(),
        "the property cannot tell the naive rule from ours"
    );
}

fn cartesian(model: &Model, filter: bool) -> CartesianImpedance {
    let spring = SpatialSpring::diagonal(Vector3::repeat(500.0), Vector3::repeat(30.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[0.5; 7]).unwrap();
    let law = CartesianImpedance::new(model, model.ee_frame(), gains).unwrap();
    if filter {
        law.with_setpoint_filter(PoseFilter::new(0.05).unwrap())
    } else {
        law
    }
}

fn bits(tau: &[f64]) -> Vec<u64> {
    tau.iter().map(|t| t.to_bits()).collect()
}

#[test]
fn a_setpoint_filter_refuses_a_huge_quaternion_and_goes_on_as_if_it_never_came() {
    let model = model();
    let (mut hit, mut twin) = (cartesian(&model, true), cartesian(&model, true));
    let (mut d1, mut d2) = (Data::new(&model), Data::new(&model));
    let state = RobotState::new(&Q, &QD);
    let mut x = tip(&model);
    x.translation.vector.x += 0.02;
    let good = PoseReference::from(x);
    let mut bad = good;
    bad.pose.rotation = UnitQuaternion::new_unchecked(Quaternion::new(1.0, 1e308, 0.0, 0.0));
    for law in [&mut hit, &mut twin] {
        law.update(&model, &mut Data::new(&model), &state, &good, 1e-3)
            .unwrap();
    }
    for _ in 0..3 {
        let e = hit.update(&model, &mut d1, &state, &bad, 1e-3).unwrap_err();
        assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
    }
    // The first clean period after the refused ones is the twin's, bit for bit.
    for _ in 0..5 {
        let a = hit.update(&model, &mut d1, &state, &good, 1e-3).unwrap();
        let b = twin.update(&model, &mut d2, &state, &good, 1e-3).unwrap();
        assert!(!a.torque.flags.safe_torque);
        assert_eq!(
            bits(a.torque.total.as_slice()),
            bits(b.torque.total.as_slice())
        );
    }
    // The filter on its own: a refused sample leaves its state alone.
    let (mut f, mut f2) = (
        PoseFilter::new(0.05).unwrap(),
        PoseFilter::new(0.05).unwrap(),
    );
    let mut y = x;
    y.translation.vector.z -= 0.05;
    f.update(&x, 1e-3).unwrap();
    f2.update(&x, 1e-3).unwrap();
    typed(f.update(&bad.pose, 1e-3), "filter, huge quaternion");
    typed(f.update(&y, 1e308), "filter, huge dt");
    assert_eq!(f.update(&y, 1e-3).unwrap(), f2.update(&y, 1e-3).unwrap());
}

fn s4(model: &Model) -> AdaptiveForceTracking {
    AdaptiveForceTracking::new(model, model.ee_frame(), adaptive_params()).unwrap()
}

#[test]
fn s4_refuses_huge_force_and_dt_and_recovers_at_once() {
    let model = model();
    let (mut hit, mut twin) = (s4(&model), s4(&model));
    let (mut d1, mut d2) = (Data::new(&model), Data::new(&model));
    let wrench = Wrench {
        force: Vector3::new(4.0, 0.0, -1.0),
        torque: Vector3::zeros(),
    };
    let state = RobotState::new(&Q, &QD).with_wrench(wrench);
    let good = ForceReference::track(Vector3::new(5.0, 0.0, 0.0));
    let huge = ForceReference::track(Vector3::new(1e308, 0.0, 0.0));
    for law in [&mut hit, &mut twin] {
        law.update(&model, &mut Data::new(&model), &state, &good, 1e-3)
            .unwrap();
    }
    for _ in 0..3 {
        typed(
            hit.update(&model, &mut d1, &state, &huge, 1e-3),
            "S4 f_d = 1e308",
        );
        typed(
            hit.update(&model, &mut d1, &state, &good, 1e308),
            "S4 dt = 1e308",
        );
    }
    for _ in 0..5 {
        let a = hit.update(&model, &mut d1, &state, &good, 1e-3).unwrap();
        let b = twin.update(&model, &mut d2, &state, &good, 1e-3).unwrap();
        assert!(!a.torque().flags.safe_torque);
        assert_eq!(
            bits(a.torque().total.as_slice()),
            bits(b.torque().total.as_slice())
        );
    }
    // A NaN hold pose is refused and the law keeps its own.
    let mut nan = tip(&model);
    nan.translation.vector.y = f64::NAN;
    typed(hit.set_hold_pose(nan), "set_hold_pose(NaN)");
    let mut far = tip(&model);
    far.translation.vector.y = 1e308;
    typed(hit.set_hold_pose(far), "set_hold_pose(1e308)");
    let a = hit.update(&model, &mut d1, &state, &good, 1e-3).unwrap();
    let b = twin.update(&model, &mut d2, &state, &good, 1e-3).unwrap();
    assert_eq!(
        bits(a.torque().total.as_slice()),
        bits(b.torque().total.as_slice())
    );
}

#[test]
fn a_huge_posture_target_is_refused() {
    let model = model();
    let mut law = cartesian(&model, false)
        .with_posture(&model, &[1.0; 7], &[0.1; 7], &Q)
        .unwrap();
    let mut q = Q;
    q[3] = 1e308;
    typed(law.set_posture(&q), "set_posture(1e308)");
    q[3] = f64::NAN;
    typed(law.set_posture(&q), "set_posture(NaN)");
    assert_eq!(law.posture().unwrap(), &Q[..]);
    // Huge or NaN posture gains too.
    typed(
        NullspacePosture::new(&model, model.ee_frame(), &[1e308; 7], &[0.1; 7]),
        "posture stiffness 1e308",
    );
}

#[test]
fn limits_and_checks_are_never_silently_off() {
    let model = model();
    for bad in [f64::NAN, f64::NEG_INFINITY, -1.0] {
        typed(
            SafetyLimits::from_model(&model).with_error_clipping(bad, 0.5),
            "max_position_error",
        );
        typed(
            SafetyLimits::from_model(&model).with_error_clipping(0.1, bad),
            "max_orientation_error",
        );
        typed(
            SafetyLimits::from_model(&model).with_rate_limit(bad),
            "rate limit",
        );
    }
    // +∞ is "no clipping", stated, and accepted.
    SafetyLimits::from_model(&model)
        .with_error_clipping(f64::INFINITY, f64::INFINITY)
        .unwrap();
    let gains = HoganGains::new(
        Vector6::repeat(2.0),
        Vector6::repeat(60.0),
        Vector6::repeat(400.0),
    )
    .unwrap();
    for dt in [f64::NAN, -1e-3, 0.0, f64::INFINITY, 1e308] {
        typed(
            HoganImpedance::new_checked(&model, model.ee_frame(), gains, dt),
            "Hogan check_dt",
        );
    }
    // Gains a law divides by or multiplies with, out of range.
    typed(
        HoganGains::new(
            Vector6::repeat(5e-324),
            Vector6::repeat(60.0),
            Vector6::repeat(400.0),
        ),
        "Hogan M_d denormal",
    );
    typed(
        HoganGains::new(
            Vector6::repeat(2.0),
            Vector6::repeat(60.0),
            Vector6::repeat(1e308),
        ),
        "Hogan K_d 1e308",
    );
}

#[test]
fn nan_trajectories_are_refused() {
    let model = model();
    let x = tip(&model);
    let mut nan = x;
    nan.translation.vector.z = f64::NAN;
    typed(TransformTrajectory::new(nan, x, 0.0, 1.0), "NaN start");
    typed(TransformTrajectory::new(x, nan, 0.0, 1.0), "NaN end");
    let mut unnormal = x;
    unnormal.rotation = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
    typed(
        TransformTrajectory::new(x, unnormal, 0.0, 1.0),
        "non-unit end",
    );
    let t = TransformTrajectory::new(x, x, 0.0, 1.0).unwrap();
    typed(t.sample(f64::NAN), "sample(NaN)");
    assert!(t.sample(0.5).is_ok());
}
