//! The safety layer: saturation and rate limits are never exceeded (proptest), NaN/∞ inputs
//! give a flagged safe torque (or an error under the error policy) from every controller, a
//! NaN torque never leaves the library, the energy tank never drops below its floor, and
//! Cartesian errors are clipped.

mod common;

use common::random_model;
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, CartesianImpedanceGains, EnergyTank, HoganGains,
    HoganImpedance, HoganReference, JointPid, JointPidGains, NonFinitePolicy, PoseReference,
    RobotState, SafetyFlags, SafetyLimits, SafetyState,
};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Twist;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, gravity, Data, Error, JointVector, Model, Vector6};
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn saturation_and_rate_limits_are_never_exceeded(seed in any::<u64>(), rate in 1.0..500.0f64, dt in 1e-4..1e-2f64) {
        let model = random_model(91, 5);
        let mut limits = SafetyLimits::from_model(&model).with_rate_limit(rate).unwrap();
        limits.effort = JointVector::from_fn(|i, _| if i < 5 { 2.0 + i as f64 } else { 0.0 });
        let mut state = SafetyState::default();
        let mut r = SplitMix64::new(seed);
        let mut prev: Option<JointVector> = None;
        for _ in 0..200 {
            let mut tau = JointVector::from_fn(|i, _| if i < 5 { r.range(-50.0, 50.0) } else { 0.0 });
            let mut flags = SafetyFlags::default();
            limits.apply(&mut state, &mut tau, dt, &mut flags);
            for i in 0..5 {
                prop_assert!(tau[i].abs() <= limits.effort[i] + 1e-12);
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
            .update(m, data, &st, &q_d, &zero, 1e-3)
            .map(|o| (o.torque.tau().to_vec(), o.torque.flags)),
        l.s4.update(m, data, &st, &Vector3::new(f, 0.0, 0.0), 1e-3)
            .map(|o| (o.torque.tau().to_vec(), o.torque.flags)),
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
