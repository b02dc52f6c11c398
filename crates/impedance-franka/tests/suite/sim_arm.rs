//! The same move and loop on our simulator (the robot handle is the only change): the Gen3 of
//! paper S0's scene (before its skin) moved 3 cm back from it by S0, S1 and a held joint PID.

use impedance_franka::{run_move, MoveLaw, MoveOptions};
use impedance_sim::realtime::SimArm;
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params};
use nalgebra::Vector3;

fn arm() -> SimArm {
    let w = wall_scene(&Params::default()).unwrap();
    SimArm::new(w.scene, false).unwrap()
}

#[test]
fn every_law_runs_the_move_on_the_simulator() {
    for (law, offset) in [
        (MoveLaw::Cartesian, Vector3::new(0.0, 0.0, 0.03)),
        (MoveLaw::Hogan, Vector3::new(0.0, 0.0, 0.03)),
        (MoveLaw::Joint, Vector3::zeros()),
    ] {
        let options = MoveOptions {
            law,
            offset,
            duration: 3.0,
            k_t: 300.0,
            k_o: 30.0,
            ..MoveOptions::default()
        };
        let r = run_move(arm(), &options).unwrap_or_else(|e| panic!("{law:?}: {e}"));
        assert_eq!(r.periods - r.stop_periods, 3000, "{law:?}: {r:?}");
        assert!(r.final_position_error_m < 0.01, "{law:?}: {r:?}");
        assert!(r.stopped_still, "{law:?}: {r:?}");
        assert_eq!(r.missed_periods, 0, "{law:?}: {r:?}");
    }
}

#[test]
fn a_joint_law_refuses_a_cartesian_move() {
    let options = MoveOptions {
        law: MoveLaw::Joint,
        offset: Vector3::new(0.01, 0.0, 0.0),
        ..MoveOptions::default()
    };
    assert!(run_move(arm(), &options).is_err());
}

/// The two laws `run_move` does not drive, through the loop directly: S4 holding its
/// set-point (a held reference, no contact) and the null-space posture pulling joint 0 to its
/// posture (on a free arm its projector leaves the task frame unconstrained only where the
/// arm is redundant; here it must at least run, stay finite and stop calmly).
#[test]
fn s4_and_the_null_space_posture_run_in_the_loop() {
    use impedance_core::control::{
        AdaptiveForceParams, AdaptiveForceTracking, ForceReference, JointReference,
        NullspacePosture,
    };
    use impedance_sim::realtime::{LoopOptions, RealtimeLoop, RealtimeRobot};
    let options = LoopOptions {
        max_steps: Some(2000),
        ..LoopOptions::default()
    };
    let robot = arm();
    let model = robot.model().clone();
    let params = AdaptiveForceParams {
        alpha: 0.1,
        h0: 0.25,
        omega_f: std::f64::consts::TAU,
        stiffness: Vector3::repeat(500.0),
        mass: Vector3::repeat(3.0),
        damping_ratio: 0.7,
        rotational_stiffness: Vector3::repeat(30.0),
        rotational_damping: Vector3::repeat(3.0),
        force_axes: [false, false, true],
        min_force: 0.1,
        joint_damping: 2.0,
    };
    let s4 = AdaptiveForceTracking::new(&model, model.ee_frame(), params).unwrap();
    let start = tip_now(&mut arm(), &model);
    let mut rt = RealtimeLoop::start(robot, s4, ForceReference::held(), options).unwrap();
    let stats = rt.join().unwrap();
    let (end, _) = rt.telemetry();
    assert!(
        stats.stopped_still && stats.steps >= 2000,
        "S4: {}",
        stats.steps
    );
    let moved = (Vector3::from(end.tip) - start).norm();
    assert!(moved < 0.01, "S4 held its set-point: moved {moved}");

    let robot = arm();
    let model = robot.model().clone();
    let nv = model.nv();
    let posture =
        NullspacePosture::new(&model, model.ee_frame(), &vec![20.0; nv], &vec![2.0; nv]).unwrap();
    let mut reading = impedance_sim::realtime::Reading::new(nv);
    arm().read_now(&mut reading).unwrap();
    let q = reading.q[..nv].to_vec();
    let mut rt = RealtimeLoop::start(
        robot,
        posture,
        JointReference::position(&q).unwrap(),
        options,
    )
    .unwrap();
    let stats = rt.join().unwrap();
    let (end, _) = rt.telemetry();
    assert!(stats.stopped_still, "null space: {}", stats.steps);
    assert!(end.q[..nv].iter().all(|x| x.is_finite()));
}

/// The end-effector position of a fresh arm.
fn tip_now(robot: &mut SimArm, model: &impedance_core::Model) -> Vector3<f64> {
    use impedance_sim::realtime::RealtimeRobot;
    let nv = model.nv();
    let mut reading = impedance_sim::realtime::Reading::new(nv);
    robot.read_now(&mut reading).unwrap();
    let mut data = impedance_core::Data::new(model);
    impedance_core::frame_placement(model, &mut data, &reading.q[..nv], model.ee_frame())
        .unwrap()
        .translation
        .vector
}

/// A NaN target through the real-time loop: the law commands its safe torque in those
/// periods and the loop's telemetry and statistics count them; a clean target resumes the
/// law; once stopped, the loop refuses new targets.
#[test]
fn the_loop_counts_safe_torque_periods_and_refuses_targets_once_stopped() {
    use impedance_core::control::{CartesianImpedance, CartesianImpedanceGains, PoseReference};
    use impedance_core::spring::SpatialSpring;
    use impedance_sim::realtime::{LoopOptions, RealtimeLoop, RealtimeRobot};
    let robot = arm();
    let model = robot.model().clone();
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(30.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &vec![2.0; model.nv()]).unwrap();
    let law = CartesianImpedance::new(&model, model.ee_frame(), gains).unwrap();
    let tip = tip_now(&mut arm(), &model);
    let home = nalgebra::Isometry3::from_parts(tip.into(), tip_rotation(&model));
    let mut rt = RealtimeLoop::start(
        robot,
        law,
        PoseReference::from(home),
        // The bound of every wait below is the loop's own budget of simulated periods
        // (1000 s of robot time), never a wall-clock deadline.
        LoopOptions {
            max_steps: Some(1_000_000),
            ..LoopOptions::default()
        },
    )
    .unwrap();
    let wait = |rt: &RealtimeLoop<_>, what: &str, cond: &dyn Fn(u64, u64) -> bool| loop {
        let (t, e) = rt.telemetry();
        assert!(e.is_none(), "{e:?}");
        if cond(t.steps, t.safe_torque_steps) {
            return (t.steps, t.safe_torque_steps);
        }
        assert!(t.running, "{what}: the loop ended after {} steps", t.steps);
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    wait(&rt, "start", &|steps, _| steps > 50);
    let mut nan = PoseReference::from(home);
    nan.pose.translation.vector.x = f64::NAN;
    rt.set_reference(nan).unwrap();
    let (_, safe) = wait(&rt, "safe torque", &|_, safe| safe >= 10);
    rt.set_reference(PoseReference::from(home)).unwrap();
    // Clean periods after the NaN ones: the count stops growing.
    let (at, safe_then) = wait(&rt, "resume", &|_, _| true);
    wait(&rt, "clean periods", &|steps, _| steps > at + 200);
    let stats = rt.stop().unwrap();
    assert!(stats.safe_torque_steps >= safe);
    assert!(
        stats.safe_torque_steps <= safe_then + 2,
        "{} safe-torque periods after a clean target (had {safe_then})",
        stats.safe_torque_steps
    );
    assert!(rt.set_reference(PoseReference::from(home)).is_err());
}

/// The end-effector orientation of a fresh arm.
fn tip_rotation(model: &impedance_core::Model) -> nalgebra::UnitQuaternion<f64> {
    use impedance_sim::realtime::RealtimeRobot;
    let mut robot = arm();
    let mut reading = impedance_sim::realtime::Reading::new(model.nv());
    robot.read_now(&mut reading).unwrap();
    impedance_core::frame_placement(
        model,
        &mut impedance_core::Data::new(model),
        &reading.q[..model.nv()],
        model.ee_frame(),
    )
    .unwrap()
    .rotation
}

/// S0 (300 N/m) holding the home tip of `robot`'s kinova-wall scene, with `supervision` (the
/// description's JSON), in the loop for at most `max_steps` periods; the loop and the home pose.
fn start_supervised(
    robot: impedance_sim::realtime::SimArm,
    supervision: serde_json::Value,
    max_steps: u64,
) -> (
    impedance_sim::realtime::RealtimeLoop<impedance_core::control::CartesianImpedance>,
    nalgebra::Isometry3<f64>,
) {
    use impedance_core::control::{
        params, CartesianImpedance, CartesianImpedanceGains, PoseReference,
    };
    use impedance_core::spring::SpatialSpring;
    use impedance_sim::realtime::{LoopOptions, RealtimeLoop, RealtimeRobot};
    let model = robot.model().clone();
    let supervision: params::Supervision = serde_json::from_value(supervision).unwrap();
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(30.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &vec![2.0; model.nv()]).unwrap();
    let law = CartesianImpedance::new(&model, model.ee_frame(), gains)
        .unwrap()
        .with_supervision(supervision.build(&model).unwrap());
    let tip = tip_now(&mut arm(), &model);
    let home = nalgebra::Isometry3::from_parts(tip.into(), tip_rotation(&model));
    let options = LoopOptions {
        max_steps: Some(max_steps),
        ..LoopOptions::default()
    };
    let rt = RealtimeLoop::start(robot, law, PoseReference::from(home), options).unwrap();
    (rt, home)
}

/// A `report` reaction switches the loop to its reaction reference: pushed into the skin, the
/// observer's force crosses 2 N, the loop retreats to the home pose by itself and refuses the
/// policy's references from then on. Waits are bounded by simulated periods.
#[test]
fn a_reaction_switches_the_loop_to_its_reaction_reference() {
    use impedance_core::control::PoseReference;
    use impedance_sim::realtime::{RealtimeLoop, Telemetry};
    let (mut rt, home) = start_supervised(
        arm(),
        serde_json::json!({
            "observer": {"gain": 50.0},
            "reactions": [{"when": {"force": {"axis": [1.0, 0.0, 0.0], "above": 2.0}},
                           "then": "report"}],
        }),
        1_000_000,
    );
    rt.set_reaction_reference(PoseReference::from(home))
        .unwrap();
    let wait = |rt: &RealtimeLoop<_>, what: &str, cond: &dyn Fn(&Telemetry) -> bool| loop {
        let (t, e) = rt.telemetry();
        assert!(e.is_none(), "{e:?}");
        if cond(&t) {
            return t;
        }
        assert!(t.running, "{what}: the loop ended after {} steps", t.steps);
        std::thread::sleep(std::time::Duration::from_millis(2));
    };
    wait(&rt, "start", &|t| t.steps > 50);
    // Into the skin (10 cm beyond home): 15 cm out.
    let mut into = home;
    into.translation.vector.x += 0.15;
    rt.set_reference(PoseReference::from(into)).unwrap();
    let at = wait(&rt, "the switch", &|t| t.switched).steps;
    assert!(rt.set_reference(PoseReference::from(into)).is_err());
    let back = wait(&rt, "the retreat", &|t| t.steps > at + 3000);
    let off = (Vector3::from(back.tip) - home.translation.vector).norm();
    let stats = rt.stop().unwrap();
    let when = stats.reaction_time.expect("the reaction fired");
    println!("reaction at {when} s (period {at}); back at home within {off} m");
    assert!(off < 0.01, "the tip went back home: {off} m off");
    // The tip reached the skin (≥ 10 cm out) before it fired: the reaction is the push's.
    assert!(when > 0.05, "{when}");
}

/// A reference from the other side feeds the law's watchdog: fed every few periods the law
/// runs on; never fed, the watchdog (0.2 s) stops it. Paced at the robot's 1 kHz.
#[test]
fn references_feed_the_watchdog_of_the_law_in_the_loop() {
    use impedance_core::control::PoseReference;
    use impedance_sim::realtime::SimArm;
    use impedance_sim::scenarios::kinova_wall::{wall_scene, Params};
    let run = |fed: bool| {
        let robot = SimArm::new(wall_scene(&Params::default()).unwrap().scene, true).unwrap();
        let watchdog = serde_json::json!({"watchdog": {"timeout": 0.2, "then": "stop"}});
        let (mut rt, home) = start_supervised(robot, watchdog, 800);
        while !rt.is_finished() {
            if fed {
                let _ = rt.set_reference(PoseReference::from(home));
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        rt.join().unwrap()
    };
    assert!(!run(true).law_stopped, "fed, the law runs on");
    assert!(
        run(false).law_stopped,
        "never fed, the watchdog stops the law"
    );
}
