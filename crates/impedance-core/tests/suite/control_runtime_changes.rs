//! What a robot changes at run time: the stiffness frame of S0's law (tip, base, user) and
//! its change without a torque jump (ramp, tank), the null-space posture joined to the law,
//! and S1's stiffness through its tank.

use crate::common;

use common::{random_model, random_q};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, EnergyTank, HoganGains,
    HoganImpedance, HoganReference, JointReference, NullspacePosture, PoseReference, RobotState,
    SafetyLimits, StiffnessFrame,
};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Twist;
use impedance_core::spring::SpatialSpring;
use impedance_core::Vector6;
use impedance_core::{frame_placement, Data, Model};
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

const K: [f64; 3] = [100.0, 1000.0, 10.0];

fn law(model: &Model, frame: StiffnessFrame) -> CartesianImpedance {
    let spring = SpatialSpring::diagonal(Vector3::from(K), Vector3::repeat(5.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &vec![0.0; model.nv()]).unwrap();
    CartesianImpedance::new(model, model.ee_frame(), gains)
        .unwrap()
        .with_limits(SafetyLimits::unlimited(model.nv()))
        .with_gravity_compensation(false)
        .with_stiffness_frame(frame)
}

/// A configuration, its tip pose, and a desired pose with the tip's orientation, displaced by
/// `-delta` (so the tip sits at `+delta` from it, world axes).
fn setup(seed: u64, delta: Vector3<f64>) -> (Model, Vec<f64>, Isometry3<f64>) {
    let model = random_model(seed, 7);
    let mut r = SplitMix64::new(seed);
    let q = random_q(&mut r, 7, 1.5);
    let mut x_wd = frame_placement(&model, &mut Data::new(&model), &q, model.ee_frame()).unwrap();
    x_wd.translation.vector -= delta;
    (model, q, x_wd)
}

fn force(
    model: &Model,
    law: &mut CartesianImpedance,
    q: &[f64],
    x_wd: &Isometry3<f64>,
) -> Vector3<f64> {
    let qd = vec![0.0; model.nv()];
    let out = law
        .update(
            model,
            &mut Data::new(model),
            &RobotState::new(q, &qd),
            &PoseReference::from(*x_wd),
            1e-3,
        )
        .unwrap();
    out.wrench_world.force
}

fn assert_close(a: &Vector3<f64>, b: &Vector3<f64>, what: &str) {
    assert!(
        (a - b).norm() <= 1e-9 * b.norm().max(1.0),
        "{what}: {a:?} vs {b:?}"
    );
}

#[test]
fn a_pure_translation_meets_the_stiffness_of_the_chosen_axes() {
    let delta = Vector3::new(0.01, -0.02, 0.015);
    for seed in [3, 8, 21] {
        let (model, q, x_wd) = setup(seed, delta);
        let k = Matrix3::from_diagonal(&Vector3::from(K));
        let r_wd = x_wd.rotation.to_rotation_matrix().into_inner();
        // Base axes: f_W = −K δ_W whatever the tool's orientation.
        let f = force(&model, &mut law(&model, StiffnessFrame::Base), &q, &x_wd);
        assert_close(&f, &(-k * delta), "base");
        // Tip axes (S0): f_W = −R_WD K R_WDᵀ δ_W, another force for a turned tool.
        let f_tip = force(&model, &mut law(&model, StiffnessFrame::Tip), &q, &x_wd);
        let expected_tip = -(r_wd * k * r_wd.transpose()) * delta;
        assert_close(&f_tip, &expected_tip, "tip");
        assert!((f_tip - f).norm() > 1.0, "the frames differ for this pose");
        // A user frame U fixed in the base: f_W = −R_WU K R_WUᵀ δ_W.
        let r_wu = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
        let f_user = force(
            &model,
            &mut law(&model, StiffnessFrame::User(r_wu)),
            &q,
            &x_wd,
        );
        let r = r_wu.to_rotation_matrix().into_inner();
        assert_close(&f_user, &(-(r * k * r.transpose()) * delta), "user");
    }
}

/// Torques of `steps` steps at rest at `q` towards `x_wd`, changing to `to` over `duration`
/// after the first step.
fn ramp(
    model: &Model,
    mut law: CartesianImpedance,
    q: &[f64],
    x_wd: &Isometry3<f64>,
    to: StiffnessFrame,
    duration: f64,
    steps: usize,
) -> (Vec<Vec<f64>>, Vec<bool>) {
    let qd = vec![0.0; model.nv()];
    let mut data = Data::new(model);
    let reference = PoseReference::from(*x_wd);
    let (mut taus, mut limited) = (Vec::new(), Vec::new());
    for k in 0..steps {
        if k == 1 {
            law.set_stiffness_frame(to, duration).unwrap();
        }
        let out = law
            .update(model, &mut data, &RobotState::new(q, &qd), &reference, 1e-3)
            .unwrap();
        taus.push(out.torque.tau().to_vec());
        limited.push(out.torque.flags.tank_limited);
    }
    (taus, limited)
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_frame_change_ramps_the_torque_without_a_jump() {
    let (model, q, x_wd) = setup(8, Vector3::new(0.02, -0.03, 0.01));
    let steps = 120;
    let (taus, _) = ramp(
        &model,
        law(&model, StiffnessFrame::Tip),
        &q,
        &x_wd,
        StiffnessFrame::Base,
        0.1,
        steps,
    );
    let start = &taus[0];
    let end = ramp(
        &model,
        law(&model, StiffnessFrame::Base),
        &q,
        &x_wd,
        StiffnessFrame::Base,
        0.0,
        1,
    )
    .0[0]
        .clone();
    let total = distance(start, &end);
    assert!(total > 0.5, "the change is visible: {total}");
    // 100 steps of 1 ms: every step moves by 1/100 of the way (linear in the blend).
    for w in taus.windows(2) {
        assert!(
            distance(&w[0], &w[1]) <= total / 100.0 * (1.0 + 1e-9),
            "a jump"
        );
    }
    assert!(
        distance(&taus[steps - 1], &end) <= 1e-9 * total,
        "reaches the base frame"
    );
    // Duration 0 is immediate.
    let (now, _) = ramp(
        &model,
        law(&model, StiffnessFrame::Tip),
        &q,
        &x_wd,
        StiffnessFrame::Base,
        0.0,
        3,
    );
    assert!(distance(&now[1], &end) <= 1e-9 * total);
}

#[test]
fn an_empty_tank_holds_back_a_frame_change_that_adds_energy() {
    let (model, q, x_wd) = setup(8, Vector3::new(0.02, -0.03, 0.01));
    // The energy of both springs at this pose decides which way the change goes.
    let mut data = Data::new(&model);
    let qd = vec![0.0; 7];
    let mut energy = |frame| {
        law(&model, frame)
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &qd),
                &PoseReference::from(x_wd),
                1e-3,
            )
            .unwrap()
            .spring_energy
    };
    let (e_tip, e_base) = (energy(StiffnessFrame::Tip), energy(StiffnessFrame::Base));
    let (low, high) = if e_tip < e_base {
        (StiffnessFrame::Tip, StiffnessFrame::Base)
    } else {
        (StiffnessFrame::Base, StiffnessFrame::Tip)
    };
    let empty = || EnergyTank::new(0.0, 0.0, 10.0, 0.0).unwrap();
    // Upwards with an empty tank: nothing moves, every step is flagged.
    let (taus, limited) = ramp(
        &model,
        law(&model, low).with_tank(empty()),
        &q,
        &x_wd,
        high,
        0.05,
        60,
    );
    assert!(distance(&taus[0], &taus[59]) == 0.0, "held back");
    assert!(limited[1..].iter().all(|l| *l));
    // Downwards: the released energy fills the tank and the change completes.
    let mut down = law(&model, high).with_tank(empty());
    let reference = PoseReference::from(x_wd);
    for k in 0..60 {
        if k == 1 {
            down.set_stiffness_frame(low, 0.05).unwrap();
        }
        down.update(
            &model,
            &mut data,
            &RobotState::new(&q, &qd),
            &reference,
            1e-3,
        )
        .unwrap();
    }
    let out = down
        .update(
            &model,
            &mut data,
            &RobotState::new(&q, &qd),
            &reference,
            1e-3,
        )
        .unwrap();
    let tank = out.tank.unwrap().energy;
    assert!(
        (tank - (e_tip - e_base).abs()).abs() < 1e-9,
        "tank {tank} vs {}",
        (e_tip - e_base).abs()
    );
    assert!(down.set_stiffness_frame(high, -1.0).is_err());
    assert!(down.set_stiffness_frame(high, f64::NAN).is_err());
}

#[test]
fn the_posture_joins_the_law_before_the_one_safety_finish() {
    let model = random_model(51, 7);
    let (stiffness, damping) = ([20.0; 7], [2.0; 7]);
    let q_n = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 0.7];
    let mut r = SplitMix64::new(9);
    let mut data = Data::new(&model);
    let q = random_q(&mut r, 7, 1.5);
    let qd = random_q(&mut r, 7, 0.5);
    let x_wd = frame_placement(
        &model,
        &mut data,
        &random_q(&mut r, 7, 1.5),
        model.ee_frame(),
    )
    .unwrap();
    let state = RobotState::new(&q, &qd);
    let reference = PoseReference::from(x_wd);
    let plain = law(&model, StiffnessFrame::Tip)
        .update(&model, &mut data, &state, &reference, 1e-3)
        .unwrap();
    let mut combined = law(&model, StiffnessFrame::Tip)
        .with_posture(&model, &stiffness, &damping, &q_n)
        .unwrap();
    let with = combined
        .update(&model, &mut data, &state, &reference, 1e-3)
        .unwrap();
    let posture = NullspacePosture::new(&model, model.ee_frame(), &stiffness, &damping)
        .unwrap()
        .with_limits(SafetyLimits::unlimited(7))
        .update(
            &model,
            &mut data,
            &state,
            &JointReference::position(&q_n).unwrap(),
            1e-3,
        )
        .unwrap();
    for i in 0..7 {
        let sum = plain.torque.total[i] + posture.torque.total[i];
        assert!(
            (with.torque.total[i] - sum).abs() < 1e-9 * sum.abs().max(1.0),
            "joint {i}"
        );
    }
    assert!(posture.torque.total.amax() > 1e-3);
    // Moving the target moves the torque; bad targets are refused.
    combined.set_posture(&[0.0; 7]).unwrap();
    assert_eq!(combined.posture(), Some(&[0.0; 7][..]));
    let moved = combined
        .update(&model, &mut data, &state, &reference, 1e-3)
        .unwrap();
    assert_ne!(moved.torque.total, with.torque.total);
    assert!(combined.set_posture(&[0.0; 6]).is_err());
    assert!(combined.set_posture(&[f64::NAN; 7]).is_err());
    assert!(law(&model, StiffnessFrame::Tip).set_posture(&q_n).is_err());
    // The sum is saturated once, by the law's limits.
    let limits = SafetyLimits::unlimited(7).with_effort(&[0.01; 7]).unwrap();
    let mut tight = law(&model, StiffnessFrame::Tip)
        .with_posture(&model, &stiffness, &damping, &q_n)
        .unwrap()
        .with_limits(limits);
    let out = tight
        .update(&model, &mut data, &state, &reference, 1e-3)
        .unwrap();
    assert!(out.torque.flags.saturated);
    assert!(out.torque.tau().iter().all(|t| t.abs() <= 0.01));
}

#[test]
fn hogan_stiffness_changes_at_the_next_step_or_as_the_tank_allows() {
    let (model, q, x_wd) = setup(8, Vector3::new(0.02, -0.03, 0.01));
    let qd = vec![0.1; 7];
    let mass = Vector6::repeat(2.0);
    let gains = |k: f64| HoganGains::with_damping_ratio(mass, Vector6::repeat(k), 0.7).unwrap();
    let reference = HoganReference {
        pose: x_wd,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Default::default(),
    };
    let fresh = |k: f64| {
        HoganImpedance::new(&model, model.ee_frame(), gains(k))
            .unwrap()
            .with_limits(SafetyLimits::unlimited(7))
    };
    let mut data = Data::new(&model);
    let state = RobotState::new(&q, &qd);
    let mut step = |law: &mut HoganImpedance| {
        law.update(&model, &mut data, &state, &reference, 1e-3)
            .unwrap()
    };
    // Without a tank: the next step is the stiffer law's (the damping stays as built).
    let mut law = fresh(100.0);
    let soft = step(&mut law);
    let stiff = Vector6::repeat(400.0);
    law.set_stiffness(stiff).unwrap();
    let changed = step(&mut law);
    let mut reference_law = HoganImpedance::new(
        &model,
        model.ee_frame(),
        HoganGains::new(mass, gains(100.0).damping, stiff).unwrap(),
    )
    .unwrap()
    .with_limits(SafetyLimits::unlimited(7));
    assert_eq!(changed.torque.total, step(&mut reference_law).torque.total);
    assert_ne!(changed.torque.total, soft.torque.total);
    assert_eq!(law.gains().stiffness, stiff);
    // An empty tank holds an increase back entirely (at rest nothing is dissipated into it).
    let still = vec![0.0; 7];
    let rest = RobotState::new(&q, &still);
    let mut step_at_rest = |law: &mut HoganImpedance| {
        law.update(&model, &mut data, &rest, &reference, 1e-3)
            .unwrap()
    };
    let mut tanked = fresh(100.0).with_tank(EnergyTank::new(0.0, 0.0, 1.0, 0.0).unwrap());
    let before = step_at_rest(&mut tanked);
    tanked.set_stiffness(stiff).unwrap();
    let held = step_at_rest(&mut tanked);
    assert!(held.torque.flags.tank_limited);
    assert_eq!(held.torque.stiffness, before.torque.stiffness);
    assert_eq!(tanked.gains().stiffness, Vector6::repeat(100.0));
    // Bad stiffness is refused and changes nothing.
    assert!(tanked.set_stiffness(Vector6::repeat(-1.0)).is_err());
    assert!(tanked.set_stiffness(Vector6::repeat(f64::NAN)).is_err());
}
