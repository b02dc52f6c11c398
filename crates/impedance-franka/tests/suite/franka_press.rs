//! Issue 29 point 7, the hybrid press on a plant we did not write: S0 with the base's z
//! force-controlled (10 N down, closed on the contact observer: franka-sim's `O_F_ext_hat_K`
//! is always zero) and x, y compliant presses [`BOX`](super::franka_sim::BOX) on franka-sim
//! while its target slides 4 cm along x, the MJCF's joint friction compensated by the law; the
//! same script on our simulator's Panda (the MJCF's friction on its joints, a penalty floor
//! as far below the tip). Beside it, the classic press by stiffness: no force axis, the
//! target `F/k_t` below the surface where it is known to be.
//!
//! The truth is the plant's own contact force: MuJoCo's on the box (the server's record,
//! stamped with the robot time of the state it last sent) and our floor's reading (the
//! simulator's ideal contact wrench, what `SimArm` reports), averaged over the control
//! phase's last second.

use super::franka_sim::{connect, serial, BOX, MJCF_COULOMB, MJCF_VISCOUS};
use impedance_core::control::params::{
    Axes, AxesName, AxisKind, ForceSourceName, Friction, FrictionDirectionName, Gain, SelectedAxes,
    SensorAdmittance, Supervision,
};
use impedance_franka::sim_server::FrankaSim;
use impedance_franka::{run_move, MoveLaw, MoveOptions, MoveReport};
use impedance_sim::env::PenaltySurface;
use impedance_sim::realtime::SimArm;
use impedance_sim::{JointFriction, RobotOptions, Scene, SceneConfig};
use nalgebra::Vector3;

/// The force setpoint: what the tip exerts on the surface, along −z \[N\].
const FORCE: f64 = 10.0;
/// The surface below the lowest point of the arm at the start pose \[m\] (franka-sim: the
/// finger pads above [`BOX`]; our Panda: its `ee` sphere above the floor).
const GAP: f64 = 0.02;
/// S0's translational stiffness [N/m] (`MoveOptions`' default).
const K_T: f64 = 500.0;
/// franka-sim's start pose (`ARM_INITIAL_Q`), given to our simulator's Panda.
const Q0: [f64; 7] = [0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785];

/// How the press is made.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Press {
    /// z force-controlled from the observer.
    Force,
    /// No force axis: the target `FORCE / K_T` below the surface.
    Stiffness,
    /// No force axis: the target [`DEPTH`] below the surface, displaced by S0's admittance
    /// driven by the observer.
    Admittance,
}

/// How far the admittance's target goes below the surface \[m\].
const DEPTH: f64 = 0.02;
/// The admittance's stiffness on translation [N/m] (in series with S0's `K_T`).
const K_A: f64 = 500.0;
/// Our simulator's floor [N/m].
const K_FLOOR: f64 = 20_000.0;

/// A mass–damper–spring in the base's axes (2 kg / 0.2 kg·m², [`K_A`] / 50 N·m/rad,
/// critically damped) driven by the observer's estimate: franka-sim has no wrist sensor.
fn observer_admittance() -> SensorAdmittance {
    let mut a = SensorAdmittance::new(
        Gain::Vector(vec![2.0, 2.0, 2.0, 0.2, 0.2, 0.2]),
        Gain::Vector(vec![K_A, K_A, K_A, 50.0, 50.0, 50.0]),
    );
    a.frame = Some(Axes::Named(AxesName::Base));
    a.force_source = ForceSourceName::Observer;
    a
}

/// z of the base force-controlled (the setpoint 10 N down, integral 10 /s up to 10 N, past
/// 1 N of contact), read from the observer; the other axes compliant.
fn z_force_axis() -> SelectedAxes {
    let mut s = SelectedAxes::new([
        AxisKind::Impedance,
        AxisKind::Impedance,
        AxisKind::Force,
        AxisKind::Impedance,
        AxisKind::Impedance,
        AxisKind::Impedance,
    ]);
    s.frame = Some(Axes::Named(AxesName::Base));
    s.force = Gain::Vector(vec![0.0, 0.0, -FORCE, 0.0, 0.0, 0.0]);
    s.force_integral = Gain::Scalar(10.0);
    s.force_integral_limit = Gain::Scalar(10.0);
    s.force_contact_threshold = Gain::Scalar(1.0);
    s.force_source = ForceSourceName::Observer;
    s
}

fn options(press: Press, direction: Option<FrictionDirectionName>) -> MoveOptions {
    let friction = direction.map(|d| Friction {
        coulomb: Some(Gain::Vector(MJCF_COULOMB.to_vec())),
        viscous: Some(Gain::Scalar(MJCF_VISCOUS)),
        direction: d,
        ..Friction::default()
    });
    let (selection, admittance, dz) = match press {
        Press::Force => (Some(z_force_axis()), None, 0.0),
        Press::Stiffness => (None, None, -(GAP + FORCE / K_T)),
        Press::Admittance => (None, Some(observer_admittance()), -(GAP + DEPTH)),
    };
    MoveOptions {
        law: MoveLaw::Cartesian,
        offset: Vector3::new(0.04, 0.0, dz),
        ramp: 3.0,
        duration: 6.0,
        k_t: K_T,
        friction,
        supervision: Some(Supervision::observing(50.0)),
        selection,
        admittance,
        ..MoveOptions::default()
    }
}

/// One press on franka-sim: the report and MuJoCo's mean normal force on the box over the
/// control phase's last second.
fn on_franka_sim(
    press: Press,
    direction: Option<FrictionDirectionName>,
) -> Option<(MoveReport, f64)> {
    let server = FrankaSim::start_with_obstacle(None, &BOX)?;
    let o = options(press, direction);
    let r = run_move(connect(&server), &o).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    // The launcher flushes every 20 physics steps; the server keeps stepping after the run.
    std::thread::sleep(std::time::Duration::from_millis(300));
    let end = r.start_robot_time_s + r.control_time_s;
    let forces = server.obstacle_forces();
    // The record on the robot's clock: the first contact comes after the control phase starts
    // and before the target's ramp ends (the tip has 2 cm to fall).
    let touch = forces
        .iter()
        .find(|f| f.normal > 1.0)
        .map_or(f64::NAN, |f| f.robot_time);
    println!(
        "franka-sim: control from {:.3} s to {end:.3} s of robot time, MuJoCo's first contact at {touch:.3} s",
        r.start_robot_time_s
    );
    assert!(
        touch > r.start_robot_time_s && touch < r.start_robot_time_s + o.ramp,
        "the box's record does not line up with the run: contact at {touch} s"
    );
    let last: Vec<f64> = forces
        .iter()
        .filter(|f| f.robot_time >= end - 1.0 && f.robot_time <= end)
        .map(|f| f.normal)
        .collect();
    assert!(
        last.len() > 900,
        "the server's record covers the last second: {}",
        last.len()
    );
    Some((r, last.iter().sum::<f64>() / last.len() as f64))
}

/// The same press on our simulator's Panda, the MJCF's joint friction on its joints or none
/// (`plant_friction`), compensated by the law as `direction` says: the report and the floor's
/// mean normal force over the last second (the simulator reports its ideal contact wrench).
fn on_our_simulator(
    press: Press,
    plant_friction: bool,
    direction: Option<FrictionDirectionName>,
) -> (MoveReport, f64) {
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })
    .unwrap();
    let friction = MJCF_COULOMB
        .iter()
        .filter(|_| plant_friction)
        .map(|&c| JointFriction::coulomb_viscous(c, MJCF_VISCOUS))
        .collect();
    scene
        .add_robot(
            impedance_sim::robots::urdf("franka_panda").unwrap(),
            &RobotOptions {
                q0: Q0.to_vec(),
                friction,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    // The `ee` sphere (2 cm, centred 2 cm behind the frame) ends at the frame, pointing down;
    // the floor is 20 cm square, clear of the arm's lower links.
    let tip = scene.ee_pose(0).translation.vector;
    scene.add_surface(
        PenaltySurface::new(
            "floor",
            tip - Vector3::new(0.0, 0.0, GAP),
            Vector3::z(),
            0.1,
            K_FLOOR,
            100.0,
        )
        .unwrap(),
    );
    let r = run_move(
        SimArm::new(scene, false).unwrap(),
        &options(press, direction),
    )
    .unwrap();
    let f = -r.mean_reported_force_n[2];
    (r, f)
}

/// One run's line: the plant's force, the observer's, the path error off the force axes (with
/// no force axis: the whole distance from the target).
fn show(plant: &str, name: &str, r: &MoveReport, truth: f64) {
    let observed = r.mean_observed_force_n.map_or(f64::NAN, |f| -f[2]);
    println!(
        "press {plant}, {name}: contact force {truth:.2} N, observer {observed:.2} N, \
         path error {:.2} mm, peak torque rate {:.0} N·m/s, stopped still {}",
        r.max_path_error_m * 1e3,
        r.peak_torque_rate_nm_s,
        r.stopped_still
    );
}

#[test]
fn the_force_axis_presses_with_its_setpoint_on_franka_sim_and_on_our_simulator() {
    let _one = serial();
    let (velocity, commanded) = (
        Some(FrictionDirectionName::Velocity),
        Some(FrictionDirectionName::Commanded),
    );
    let force_axis = "force axis, MJCF friction compensated";
    let stiffness = "by stiffness, MJCF friction compensated (velocity)";
    let mut ours = Vec::new();
    for (name, press, plant_friction, direction) in [
        (
            "force axis, no joint friction".to_string(),
            Press::Force,
            false,
            None,
        ),
        (
            format!("{force_axis} (velocity)"),
            Press::Force,
            true,
            velocity,
        ),
        (
            format!("{force_axis} (commanded)"),
            Press::Force,
            true,
            commanded,
        ),
        (stiffness.to_string(), Press::Stiffness, true, velocity),
    ] {
        let (r, f) = on_our_simulator(press, plant_friction, direction);
        show("our simulator", &name, &r, f);
        ours.push((r, f));
    }
    let error = |f: f64| (f - FORCE).abs();
    let observer_at_setpoint = |(r, _): &(MoveReport, f64)| {
        assert!(r.stopped_still, "{r:?}");
        let observed = -r.mean_observed_force_n.expect("an observer")[2];
        assert!(error(observed) < 0.2, "the observer at {observed} N: {r:?}");
    };
    // Every force axis brings the observer to its setpoint (the integral converged), which is
    // the plant's force where the observer sees only the contact: our simulator without joint
    // friction (10.02 N seen), the tip sliding within 6 mm of its target (5 mm seen) …
    ours[..3].iter().for_each(observer_at_setpoint);
    assert!(error(ours[0].1) < 0.2, "{:?}", ours[0]);
    assert!(ours[0].0.max_path_error_m < 0.006, "{:?}", ours[0]);
    // … and within 1.5 N of it where the joints' friction is compensated by velocity (the
    // observer reads what the compensation misses as contact: 9.6 N here, 10.2–10.4 N on
    // franka-sim), the slide lagging up to 3 cm behind the friction (14–20 mm seen).
    let near = |(r, f): &(MoveReport, f64)| {
        assert!(error(*f) < 1.5, "{f} N: {r:?}");
        assert!(r.max_path_error_m < 0.03, "{r:?}");
    };
    near(&ours[1]);
    // Compensated in the commanded direction, in contact the compensation goes on pushing the
    // way the law pulls with up to F_s (core `FrictionDirection::Commanded`): never less than
    // the setpoint, more by as much as the static friction holds (10.5 N here; 10.3–10.5 N
    // on franka-sim, once 13.1 N) — reported, bounded only from below.
    assert!(ours[2].1 > FORCE - 0.5, "{:?}", ours[2]);
    let mut franka = Vec::new();
    for (name, press, direction) in [
        (format!("{force_axis} (velocity)"), Press::Force, velocity),
        (format!("{force_axis} (commanded)"), Press::Force, commanded),
        (
            "force axis, no friction compensation".to_string(),
            Press::Force,
            None,
        ),
        (stiffness.to_string(), Press::Stiffness, velocity),
    ] {
        let Some((r, f)) = on_franka_sim(press, direction) else {
            return;
        };
        show("franka-sim", &name, &r, f);
        franka.push((r, f));
    }
    for (r, _) in &franka {
        assert!(r.stopped_still, "{r:?}");
        assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
    }
    franka[..3].iter().for_each(observer_at_setpoint);
    near(&franka[0]);
    assert!(franka[1].1 > FORCE - 0.5, "{:?}", franka[1]);
    // Uncompensated, franka-sim's 0.25–1.14 N·m per joint is read as contact: the plant is
    // pushed 3–4 N harder (13.8 N seen), at least twice the compensated error.
    assert!(error(franka[2].1) > 2.0 * error(franka[0].1), "{franka:?}");
}

/// S0's admittance on the observer (no wrist sensor) against the same surfaces: the target
/// [`DEPTH`] below the surface, the contact force the springs in series give,
/// `DEPTH / (1/K_t + 1/k_a)` (5 N; on our simulator with its floor's `1/k` in the series too).
#[test]
fn the_admittance_on_the_observer_yields_as_its_springs_in_series() {
    let _one = serial();
    let velocity = Some(FrictionDirectionName::Velocity);
    let series = |k_floor: f64| DEPTH / (1.0 / K_T + 1.0 / K_A + 1.0 / k_floor);
    let ours = [
        ("no joint friction", false, None),
        ("MJCF friction compensated (velocity)", true, velocity),
    ]
    .map(|(name, plant_friction, direction)| {
        let (r, f) = on_our_simulator(Press::Admittance, plant_friction, direction);
        show("our simulator", &format!("admittance, {name}"), &r, f);
        (r, f)
    });
    let expected = series(K_FLOOR);
    println!(
        "springs in series: {expected:.3} N (our floor), {:.3} N (rigid)",
        series(f64::INFINITY)
    );
    for (r, _) in &ours {
        assert!(r.stopped_still, "{r:?}");
    }
    // Without joint friction the observer sees the contact alone: the series to 2 %.
    assert!(
        (ours[0].1 - expected).abs() < 0.02 * expected,
        "{:?}",
        ours[0]
    );
    // With the friction compensated by velocity, what it misses at rest (static friction)
    // shares the load and the observer reads it as contact (5.23 N seen).
    assert!((ours[1].1 - expected).abs() < 1.0, "{:?}", ours[1]);
    let mut franka = Vec::new();
    for (name, direction) in [
        ("MJCF friction compensated (velocity)", velocity),
        ("friction not compensated", None),
    ] {
        let Some((r, f)) = on_franka_sim(Press::Admittance, direction) else {
            return;
        };
        show("franka-sim", &format!("admittance, {name}"), &r, f);
        assert!(r.stopped_still, "{r:?}");
        assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
        franka.push((r, f));
    }
    // MuJoCo's contact is stiff beside 250 N/m: the two springs' 5 N, within the 1.5 N the
    // force axis is held to (the joints' stiction at rest, which neither the velocity
    // compensation nor the observer sees, shares the load with the springs: 5.9 N seen).
    let rigid = series(f64::INFINITY);
    assert!((franka[0].1 - rigid).abs() < 1.5, "{:?}", franka[0]);
}
