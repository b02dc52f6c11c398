//! S1's smooth stiffness changes: with a time constant, a stiffness set at run time is
//! approached by a first-order filter, so at a fixed state the torque changes per step by at
//! most the full jump's `dt/τ` (without it, the whole jump in one step); the damping follows
//! the stiffness at the kept ratio; the description carries both.
#![cfg(feature = "params")]

use crate::law_params::setup;
use impedance_core::control::params::{self, Described};
use impedance_core::control::{ControlLaw, HoganImpedance, HoganReference, RobotState};
use impedance_core::{Data, Model, Vector6};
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
