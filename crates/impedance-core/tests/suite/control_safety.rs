//! The safety layer: saturation and rate limits are never exceeded (proptest), NaN/∞ inputs
//! give a flagged safe torque (or an error under the error policy) from every controller, a
//! NaN torque never leaves the library, the energy tank never drops below its floor, and
//! Cartesian errors are clipped.

use crate::common;

use common::random_model;
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, CartesianImpedanceGains, EnergyTank, HoganGains,
    HoganImpedance, HoganReference, JointPid, JointPidGains, NonFinitePolicy, PoseReference,
    RobotState, SafetyFlags, SafetyLimits, SafetyState,
};
use impedance_core::control::{ControlLaw, JointReference, NullspacePosture, OneDofImpedance};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Twist;
use impedance_core::spatial::Wrench;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, gravity, Data, Error, JointVector, Model, Vector6};
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn saturation_and_rate_limits_are_never_exceeded(seed in any::<u64>(), rate in 1.0..500.0f64, dt in 1e-4..1e-2f64) {
        let model = random_model(91, 5);
        let limits = SafetyLimits::from_model(&model)
            .with_rate_limit(rate)
            .unwrap()
            .with_effort(&[2.0, 3.0, 4.0, 5.0, 6.0])
            .unwrap();
        let mut state = SafetyState::default();
        let mut r = SplitMix64::new(seed);
        let mut prev: Option<JointVector> = None;
        for _ in 0..200 {
            let mut tau = JointVector::from_fn(|i, _| if i < 5 { r.range(-50.0, 50.0) } else { 0.0 });
            let mut flags = SafetyFlags::default();
            limits.apply(&mut state, &mut tau, dt, &mut flags);
            for i in 0..5 {
                prop_assert!(tau[i].abs() <= limits.effort()[i] + 1e-12);
                if let Some(p) = prev {
                    prop_assert!((tau[i] - p[i]).abs() <= rate * dt + 1e-9);
                }
            }
            prev = Some(tau);
        }
    }

    #[test]
    fn tank_never_drops_below_its_floor(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let floor = r.range(0.0, 1.0);
        let mut tank = EnergyTank::new(floor + r.range(0.0, 2.0), floor, floor + 5.0, r.range(0.0, 0.5)).unwrap();
        for _ in 0..500 {
            let qd = [r.range(-2.0, 2.0), r.range(-2.0, 2.0), r.range(-2.0, 2.0)];
            let mut tau = [r.range(-30.0, 30.0), r.range(-30.0, 30.0), r.range(-30.0, 30.0)];
            let rep = tank.regulate(&qd, &mut tau, r.range(0.0, 2.0), r.range(1e-4, 1e-2)).unwrap();
            prop_assert!(rep.energy >= floor - 1e-12, "{} < {}", rep.energy, floor);
            prop_assert!(tank.energy() >= floor - 1e-12);
        }
    }
}

fn finite(tau: &[f64]) -> bool {
    tau.iter().all(|x| x.is_finite())
}

struct Laws {
    model: Model,
    s0: CartesianImpedance,
    s1: HoganImpedance,
    pid: JointPid,
    s4: AdaptiveForceTracking,
}

fn laws(policy: NonFinitePolicy) -> Laws {
    let model = random_model(92, 6);
    let ee = model.ee_frame();
    let limits = SafetyLimits::from_model(&model).with_policy(policy);
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let s0 = CartesianImpedance::new(
        &model,
        ee,
        CartesianImpedanceGains::new(spring, &[0.5; 6]).unwrap(),
    )
    .unwrap()
    .with_limits(limits);
    let s1 = HoganImpedance::new(
        &model,
        ee,
        HoganGains::with_damping_ratio(Vector6::repeat(1.0), Vector6::repeat(100.0), 1.0).unwrap(),
    )
    .unwrap()
    .with_limits(limits);
    let pid = JointPid::new(
        &model,
        JointPidGains::new(&[10.0; 6], &[1.0; 6], &[1.0; 6]).unwrap(),
    )
    .unwrap()
    .with_limits(limits);
    let params = common::adaptive_params();
    let s4 = AdaptiveForceTracking::new(&model, ee, params)
        .unwrap()
        .with_limits(limits);
    Laws {
        model,
        s0,
        s1,
        pid,
        s4,
    }
}

/// Run every law once; return their torques.
fn run_all(
    l: &mut Laws,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    x_d: Isometry3<f64>,
    f: f64,
) -> Vec<Result<(Vec<f64>, SafetyFlags), Error>> {
    let m = &l.model;
    let st = RobotState::new(q, qd);
    let r_s1 = HoganReference {
        pose: x_d,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Default::default(),
    };
    // The PID's reference is joint space: poison it when the pose is poisoned.
    let q_d = if x_d.translation.vector.iter().all(|v| v.is_finite()) {
        [0.2; 6]
    } else {
        [f64::NAN; 6]
    };
    let zero = [0.0; 6];
    vec![
        l.s0.update(m, data, &st, &PoseReference::from(x_d), 1e-3)
            .map(|o| (o.torque.tau().to_vec(), o.torque.flags)),
        l.s1.update(m, data, &st, &r_s1, 1e-3)
            .map(|o| (o.torque.tau().to_vec(), o.torque.flags)),
        l.pid
            .update(
                m,
                data,
                &st,
                &JointReference::new(&q_d, &zero).unwrap(),
                1e-3,
            )
            .map(|o| (o.torque.tau().to_vec(), o.torque.flags)),
        l.s4.update(m, data, &st, &Vector3::new(f, 0.0, 0.0).into(), 1e-3)
            .map(|o| (o.torque().tau().to_vec(), o.torque().flags)),
    ]
}

#[test]
fn nan_state_gives_a_flagged_zero_torque() {
    let mut l = laws(NonFinitePolicy::SafeTorque);
    let mut data = Data::new(&l.model);
    let q = [0.1, f64::NAN, 0.3, 0.0, 0.2, 0.1];
    for out in run_all(
        &mut l,
        &mut data,
        &q,
        &[0.0; 6],
        Isometry3::identity(),
        -10.0,
    ) {
        let (tau, flags) = out.unwrap();
        assert!(finite(&tau) && tau.iter().all(|t| *t == 0.0));
        assert!(flags.non_finite_input && flags.safe_torque);
    }
}

#[test]
fn nan_reference_gives_gravity_plus_damping() {
    let mut l = laws(NonFinitePolicy::SafeTorque);
    let mut data = Data::new(&l.model);
    let q = [0.1, -0.2, 0.3, 0.0, 0.2, 0.1];
    let qd = [0.1; 6];
    let g = gravity(&l.model, &mut data, &q).unwrap().to_vec();
    let mut bad = Isometry3::identity();
    bad.translation.x = f64::NAN;
    let outs = run_all(&mut l, &mut data, &q, &qd, bad, f64::INFINITY);
    for (k, out) in outs.into_iter().enumerate() {
        let (tau, flags) = out.unwrap();
        assert!(finite(&tau), "law {k}");
        assert!(flags.non_finite_input && flags.safe_torque, "law {k}");
        // Gravity compensation minus a non-negative damping times q̇ (> 0 here).
        for i in 0..6 {
            assert!(tau[i] <= g[i] + 1e-12, "law {k} joint {i}");
        }
    }
}

#[test]
fn error_policy_returns_a_typed_error() {
    let mut l = laws(NonFinitePolicy::Error);
    let mut data = Data::new(&l.model);
    let q = [0.1, f64::INFINITY, 0.3, 0.0, 0.2, 0.1];
    for out in run_all(
        &mut l,
        &mut data,
        &q,
        &[0.0; 6],
        Isometry3::identity(),
        -10.0,
    ) {
        assert!(matches!(out, Err(Error::NonFinite { .. })), "{out:?}");
    }
    // Wrong lengths are always errors.
    let mut l = laws(NonFinitePolicy::SafeTorque);
    let m = l.model.clone();
    assert!(matches!(
        l.s0.update(
            &m,
            &mut data,
            &RobotState::new(&[0.0; 5], &[0.0; 6]),
            &PoseReference::from(Isometry3::identity()),
            1e-3
        ),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        l.s0.update(
            &m,
            &mut data,
            &RobotState::new(&[0.0; 6], &[0.0; 6]),
            &PoseReference::from(Isometry3::identity()),
            -1.0
        ),
        Err(Error::InvalidParameter { what: "dt", .. })
    ));
}

#[test]
fn huge_references_are_clipped_and_stay_finite() {
    let model = random_model(93, 6);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let limits = SafetyLimits::from_model(&model)
        .with_error_clipping(0.05, 0.2)
        .unwrap();
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let mut s0 = CartesianImpedance::new(
        &model,
        ee,
        CartesianImpedanceGains::new(spring, &[0.0; 6]).unwrap(),
    )
    .unwrap()
    .with_limits(limits)
    .with_gravity_compensation(false);
    let q = [0.1, -0.2, 0.3, 0.0, 0.2, 0.1];
    let x = frame_placement(&model, &mut data, &q, ee).unwrap();
    let far = x * Isometry3::translation(1e6, 0.0, 0.0);
    let out = s0
        .update(
            &model,
            &mut data,
            &RobotState::new(&q, &[0.0; 6]),
            &PoseReference::from(far),
            1e-3,
        )
        .unwrap();
    assert!(out.torque.flags.error_clipped);
    // The spring acts on at most 5 cm: |f| ≤ 300 N/m · 0.05 m.
    assert!(
        out.wrench_world.force.norm() <= 15.0 + 1e-9,
        "{}",
        out.wrench_world.force.norm()
    );
    assert!(finite(out.torque.tau()));
}

#[test]
fn limits_are_validated_when_built() {
    let model = random_model(95, 3);
    let base = SafetyLimits::from_model(&model);
    for bad in [f64::NAN, -5.0, f64::NEG_INFINITY] {
        assert!(matches!(
            base.with_effort(&[1.0, bad, 1.0]),
            Err(Error::InvalidParameter { what: "effort", .. })
        ));
        assert!(matches!(
            base.with_rate_limits(&[bad, 1.0, 1.0]),
            Err(Error::InvalidParameter {
                what: "max_rate",
                ..
            })
        ));
    }
    assert!(matches!(
        base.with_effort(&[1.0, 1.0]),
        Err(Error::DimensionMismatch { .. })
    ));
    // +∞ is the explicit "no limit"; 0 is a valid (zero-torque) limit.
    let l = base.with_effort(&[f64::INFINITY, 0.0, 2.0]).unwrap();
    let mut tau = JointVector::from_fn(|i, _| if i < 3 { 7.0 } else { 0.0 });
    let mut flags = SafetyFlags::default();
    l.apply(&mut SafetyState::default(), &mut tau, 1e-3, &mut flags);
    assert_eq!(&tau.as_slice()[..3], &[7.0, 0.0, 2.0]);
    assert!(flags.saturated);
}

/// Every input of a law under one policy: a NaN in the pose, in the reference twist or in the
/// measured wrench gives the same flagged safe torque; under the error policy each raises.
#[test]
fn every_input_follows_the_same_policy() {
    let model = random_model(96, 6);
    let ee = model.ee_frame();
    let mut data = Data::new(&model);
    let q = [0.1, -0.2, 0.3, 0.0, 0.2, 0.1];
    let qd = [0.1; 6];
    let x = frame_placement(&model, &mut data, &q, ee).unwrap();
    let mut bad_pose = PoseReference::from(x);
    bad_pose.pose.translation.x = f64::NAN;
    let mut bad_twist = PoseReference::from(x);
    bad_twist.twist.linear.y = f64::NAN;
    let bad_wrench = Wrench {
        force: Vector3::new(f64::NAN, 0.0, 0.0),
        torque: Vector3::zeros(),
    };
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[0.5; 6]).unwrap();
    for policy in [NonFinitePolicy::SafeTorque, NonFinitePolicy::Error] {
        let limits = SafetyLimits::from_model(&model).with_policy(policy);
        let mut s0 = CartesianImpedance::new(&model, ee, gains)
            .unwrap()
            .with_limits(limits);
        let cases = [
            (RobotState::new(&q, &qd), bad_pose),
            (RobotState::new(&q, &qd), bad_twist),
            (
                RobotState::new(&q, &qd).with_wrench(bad_wrench),
                PoseReference::from(x),
            ),
        ];
        let mut torques = Vec::new();
        for (st, r) in &cases {
            let out = s0.update(&model, &mut data, st, r, 1e-3);
            match policy {
                NonFinitePolicy::SafeTorque => {
                    let out = out.unwrap();
                    assert!(out.torque.flags.non_finite_input && out.torque.flags.safe_torque);
                    torques.push(out.torque.tau().to_vec());
                }
                NonFinitePolicy::Error => {
                    assert!(matches!(out, Err(Error::NonFinite { .. })), "{out:?}");
                }
            }
        }
        if let [a, rest @ ..] = torques.as_slice() {
            assert!(
                rest.iter().all(|t| t == a),
                "the three inputs give one safe torque"
            );
        }
        // The null-space posture follows the same policy (its fallback has no gravity).
        let mut null = NullspacePosture::new(&model, ee, &[5.0; 6], &[0.5; 6])
            .unwrap()
            .with_limits(limits);
        let mut nan_posture = JointReference::position(&q).unwrap();
        nan_posture.q[2] = f64::NAN;
        let out = null.update(
            &model,
            &mut data,
            &RobotState::new(&q, &qd),
            &nan_posture,
            1e-3,
        );
        match policy {
            NonFinitePolicy::SafeTorque => {
                let out = out.unwrap();
                assert!(out.torque.flags.safe_torque);
                for (t, v) in out.torque.tau().iter().zip(qd) {
                    assert!((t + 0.5 * v).abs() < 1e-15);
                }
            }
            NonFinitePolicy::Error => assert!(matches!(out, Err(Error::NonFinite { .. }))),
        }
        // So does the 1-DOF law.
        let slider = random_model(97, 1);
        let mut sd = Data::new(&slider);
        let mut one = OneDofImpedance::new(100.0, 5.0)
            .unwrap()
            .with_limits(SafetyLimits::unlimited(1).with_policy(policy));
        let out = one.update(
            &slider,
            &mut sd,
            &RobotState::new(&[0.0], &[0.2]),
            &f64::NAN,
            1e-3,
        );
        match policy {
            NonFinitePolicy::SafeTorque => assert_eq!(out.unwrap().tau(), &[-1.0]),
            NonFinitePolicy::Error => assert!(matches!(out, Err(Error::NonFinite { .. }))),
        }
    }
}
