//! S1's and S0's smooth stiffness changes: with a time constant, a stiffness set at run time is
//! approached by a first-order filter, so at a fixed state the torque changes per step by at
//! most the full jump's `dt/τ` (without it, the whole jump in one step); the damping follows
//! the stiffness at the kept ratio; the description carries both.
#![cfg(feature = "params")]

use crate::law_params::setup;
use impedance_core::control::params::{self, Described};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, HoganImpedance, HoganReference,
    PoseReference, RobotState, SafetyLimits,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{Data, Matrix6, Model, Vector6};
use nalgebra::Vector3;

const Q: [f64; 7] = [0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2];

fn run(model: &Model, law: &mut HoganImpedance, r: &HoganReference, steps: usize) -> Vec<Vec<f64>> {
    let mut data = Data::new(model);
    let qd = [0.0; 7];
    (0..steps)
        .map(|_| {
            law.update(model, &mut data, &RobotState::new(&Q, &qd), r, 1e-3)
                .unwrap()
                .torque
                .tau()
                .to_vec()
        })
        .collect()
}

fn largest_step(t: &[Vec<f64>]) -> f64 {
    t.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_stiffness_change_is_smoothed_and_the_damping_ratio_kept() {
    let (model, _) = setup();
    let x = impedance_core::frame_placement(&model, &mut Data::new(&model), &Q, model.ee_frame())
        .unwrap();
    let mut pose = x;
    pose.translation.vector += Vector3::new(0.03, -0.02, 0.01);
    let r = HoganReference {
        pose,
        twist: Default::default(),
        acceleration: Default::default(),
        force: Default::default(),
    };
    let mut p = params::Hogan::new(2.0, 200.0);
    p.damping_ratio = Some(0.8);
    p.limits = Some(params::Limits {
        effort: Some(params::Gain::Scalar(1e9)),
        ..params::Limits::default()
    });
    let mut plain = HoganImpedance::from_params(&model, &p).unwrap();
    let mut t = run(&model, &mut plain, &r, 2);
    plain.set_stiffness(Vector6::repeat(2000.0)).unwrap();
    t.extend(run(&model, &mut plain, &r, 3));
    let jump = largest_step(&t);
    assert!(
        jump > 1.0,
        "the plain change steps the torque by {jump} N·m"
    );

    p.stiffness_time_constant = 0.1;
    p.keep_damping_ratio = true;
    let mut smooth = HoganImpedance::from_params(&model, &p).unwrap();
    assert_eq!(smooth.params().stiffness_time_constant, 0.1);
    assert!(smooth.params().keep_damping_ratio);
    let mut t = run(&model, &mut smooth, &r, 2);
    smooth.set_stiffness(Vector6::repeat(2000.0)).unwrap();
    t.extend(run(&model, &mut smooth, &r, 2000));
    let bound = jump * (1e-3 / 0.1);
    let worst = largest_step(&t);
    assert!(
        worst <= bound * 1.01,
        "per step {worst} N·m, bound {bound} (the jump {jump} × dt/τ)"
    );
    // After 2000 steps (20 τ) the filter has left 1800·e^(−20) of the change, and the damping
    // is 2 ζ √(M K) at ζ = 0.8.
    let g = smooth.gains();
    let left = 1800.0 * (-1e-3_f64 / 0.1).exp().powi(2000);
    for i in 0..6 {
        let want = 2000.0 - left;
        assert!(
            (g.stiffness[i] - want).abs() < 1e-9,
            "{} vs {want}",
            g.stiffness[i]
        );
        let want = 2.0 * 0.8 * (g.mass[i] * g.stiffness[i]).sqrt();
        assert!(
            (g.damping[i] - want).abs() < 1e-9 * want,
            "{} vs {want}",
            g.damping[i]
        );
    }
    // Without keeping the ratio, the damping stays.
    p.keep_damping_ratio = false;
    let mut fixed = HoganImpedance::from_params(&model, &p).unwrap();
    let before = fixed.gains().damping;
    fixed.set_stiffness(Vector6::repeat(2000.0)).unwrap();
    run(&model, &mut fixed, &r, 10);
    assert_eq!(fixed.gains().damping, before);
    // A negative time constant is refused, naming it.
    p.stiffness_time_constant = -1.0;
    assert_eq!(
        HoganImpedance::from_params(&model, &p).unwrap_err().what(),
        Some("stiffness_time_constant")
    );
}

#[test]
fn s0s_spring_change_is_smoothed_and_its_cartesian_damping_follows() {
    let (model, _) = setup();
    let mut data = Data::new(&model);
    let x = impedance_core::frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    let mut pose = x;
    pose.translation.vector += Vector3::new(0.03, -0.02, 0.01);
    let reference = PoseReference::from(pose);
    let spring = |k_t: f64| SpatialSpring::diagonal(Vector3::repeat(k_t), Vector3::repeat(10.0));
    let mut d_c = Matrix6::zeros();
    for i in 0..6 {
        d_c[(i, i)] = if i < 3 { 20.0 } else { 1.0 };
    }
    let gains = CartesianImpedanceGains::new(spring(300.0).unwrap(), &[0.5; 7])
        .unwrap()
        .with_cartesian_damping(d_c)
        .unwrap();
    let limits = SafetyLimits::from_model(&model)
        .with_effort(&[1e9; 7])
        .unwrap();
    let law = CartesianImpedance::new(&model, model.ee_frame(), gains)
        .unwrap()
        .with_limits(limits);
    let torques = |law: &mut CartesianImpedance, steps: usize| -> Vec<Vec<f64>> {
        let mut data = Data::new(&model);
        let qd = [0.0; 7];
        (0..steps)
            .map(|_| {
                let s = RobotState::new(&Q, &qd);
                let out = law.update(&model, &mut data, &s, &reference, 1e-3).unwrap();
                out.torque.tau().to_vec()
            })
            .collect()
    };
    let stiffer = spring(1200.0).unwrap();
    let mut plain = law.clone();
    let mut t = torques(&mut plain, 2);
    plain.set_spring(stiffer);
    t.extend(torques(&mut plain, 3));
    let jump = largest_step(&t);
    assert!(
        jump > 1.0,
        "the plain change steps the torque by {jump} N·m"
    );
    assert_eq!(
        plain.gains().cartesian_damping,
        d_c,
        "no smoothing: damping stays"
    );

    let tau = 0.05;
    let mut smooth = law.clone().with_stiffness_smoothing(tau, true).unwrap();
    assert_eq!(smooth.stiffness_smoothing(), (tau, true));
    let mut t = torques(&mut smooth, 2);
    smooth.set_spring(stiffer);
    t.extend(torques(&mut smooth, 1500));
    // The wrench is linear in K: the first step carries (1 − e^(−dt/τ)) of the jump, and
    // every later one less.
    let bound = jump * (1.0 - (-1e-3_f64 / tau).exp());
    let worst = largest_step(&t);
    assert!(
        worst <= bound * (1.0 + 1e-9) && worst > 0.9 * bound,
        "per step {worst} N·m, bound {bound} (the jump {jump} × (1 − e^(−dt/τ)))"
    );
    // After 1500 steps (30 τ, 900·e^(−30) N/m left: within a part in 10⁹ the target is
    // taken) the spring is the new one, and the translational damping is √4 = 2 times larger, the rotational one unchanged.
    assert_eq!(smooth.gains().spring, stiffer);
    assert_eq!(smooth.target_spring(), &stiffer);
    let d = smooth.gains().cartesian_damping;
    for i in 0..6 {
        let want = if i < 3 { 40.0 } else { 1.0 };
        assert!((d[(i, i)] - want).abs() < 1e-6, "D_c[{i}] = {}", d[(i, i)]);
    }
    // The description carries both, and builds the same law.
    let p = smooth.params();
    assert_eq!(
        (p.stiffness_time_constant, p.keep_damping_ratio),
        (tau, true)
    );
    let rebuilt = CartesianImpedance::from_params(&model, &p).unwrap();
    assert_eq!(rebuilt.stiffness_smoothing(), (tau, true));
    let mut bad = p.clone();
    bad.stiffness_time_constant = f64::NAN;
    assert_eq!(
        CartesianImpedance::from_params(&model, &bad)
            .unwrap_err()
            .what(),
        Some("stiffness_time_constant")
    );
}
