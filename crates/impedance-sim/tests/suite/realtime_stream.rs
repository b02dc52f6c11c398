//! The real-time loop's reference horizon on our simulator: a moving Cartesian reference set
//! once is carried along its twist for the horizon, then held where it got to; without a
//! horizon it is held as it came.

use impedance_core::control::params::{self, Described, Gain};
use impedance_core::control::{CartesianImpedance, PoseReference};
use impedance_core::spatial::Twist;
use impedance_core::{frame_placement, Data};
use impedance_sim::realtime::{LoopOptions, RealtimeLoop, RealtimeRobot, SimArm};
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params};
use nalgebra::Vector3;

/// `(tip at the end, the telemetry's target)` after 2 s of S0 (with the feed-forward) given
/// one reference at home moving at 5 cm/s along y, under `horizon` \[s\].
fn carried_for(horizon: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    // The kinova-wall scene, its skin 10 cm ahead along x: a move along y stays clear of it.
    let robot = SimArm::new(wall_scene(&Params::default()).unwrap().scene, false).unwrap();
    let model = robot.model().clone();
    let mut reading = impedance_sim::realtime::Reading::new(model.nv());
    let mut probe = SimArm::new(wall_scene(&Params::default()).unwrap().scene, false).unwrap();
    probe.read_now(&mut reading).unwrap();
    let home = frame_placement(
        &model,
        &mut Data::new(&model),
        &reading.q[..model.nv()],
        model.ee_frame(),
    )
    .unwrap();
    let mut p = params::Cartesian::new(400.0, 20.0);
    p.joint_damping = Gain::Scalar(0.5);
    p.cartesian_damping = Some(Gain::Vector(vec![56.6, 56.6, 56.6, 2.0, 2.0, 2.0]));
    p.feedforward = true;
    let law = CartesianImpedance::from_params(&model, &p).unwrap();
    let moving = PoseReference::new(
        home,
        Twist {
            linear: Vector3::new(0.0, 0.05, 0.0),
            angular: Vector3::zeros(),
        },
        Twist::default(),
    );
    let options = LoopOptions {
        max_steps: Some(2000),
        reference_horizon: horizon,
        ..LoopOptions::default()
    };
    let mut rt = RealtimeLoop::start(robot, law, moving, options).unwrap();
    let stats = rt.join().unwrap();
    assert!(stats.steps >= 2000);
    let (end, _) = rt.telemetry();
    (
        Vector3::from(end.tip),
        Vector3::from(end.target),
        home.translation.vector,
    )
}

#[test]
fn a_moving_reference_is_carried_for_the_horizon_then_held() {
    let (tip, target, home) = carried_for(0.4);
    // 0.4 s at 5 cm/s: the target 2 cm along y, exactly; the arm there within a millimetre.
    let expected = home + Vector3::new(0.0, 0.02, 0.0);
    assert!((target - expected).norm() < 1e-12, "target {target:?}");
    assert!(
        (tip - expected).norm() < 1e-3,
        "tip {:?} mm off",
        (tip - expected) * 1e3
    );
    // Without a horizon the reference stays where it came: the target is home (its twist
    // alone, held, leads the tip by the damping's D v / K ≈ 7 mm, and the arm stays there).
    let (tip, target, home) = carried_for(0.0);
    assert!((target - home).norm() < 1e-12);
    assert!((tip - expected).norm() > 5e-3, "held: tip {:?}", tip - home);
}
