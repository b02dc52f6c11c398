//! Our laws on a Franka server we did not write: `franka-sim` (PyPI; MuJoCo FR3 behind the
//! real FCI protocol), started here on 127.0.0.1 with a free port from its own virtual
//! environment and killed by PID whatever happens.
//!
//! The server comes from `impedance_franka::sim_server` (without it installed these tests say
//! so and return, unless `IMPEDANCE_REQUIRE_FRANKA_SIM=1`). Every assertion is on robot
//! (simulated) time.

use impedance_franka::sim_server::{free_port, FrankaSim};
use impedance_franka::{run_move, Franka, FrankaOptions, MoveLaw, MoveOptions, Realtime};
use impedance_sim::error::RobotFault;
use impedance_sim::log::read_log;
use impedance_sim::SimError;
use nalgebra::Vector3;
use std::net::TcpListener;
use std::sync::atomic::Ordering;
use std::sync::Mutex;
use std::time::Duration;

/// One server at a time: two MuJoCo servers and their clients would share two cores.
static SERIAL: Mutex<()> = Mutex::new(());

pub(crate) fn connect(server: &FrankaSim) -> Franka {
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    Franka::connect(&server.address(), &options)
        .unwrap_or_else(|e| panic!("{e}\n{}", server.logs()))
}

pub(crate) fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|p| p.into_inner())
}

#[test]
fn holds_the_pose_for_3_s_without_adding_gravity_twice() {
    let _one = serial();
    let Some(server) = FrankaSim::start(None) else {
        return;
    };
    let franka = connect(&server);
    // The model has no gravity: the robot compensates it (adding ours would lift the arm).
    assert_eq!(
        impedance_sim::realtime::RealtimeRobot::model(&franka).gravity(),
        Vector3::zeros()
    );
    let options = MoveOptions {
        duration: 3.0,
        ..MoveOptions::default()
    };
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    assert!(r.control_time_s >= 2.99, "{r:?}");
    assert!(r.max_position_error_m < 0.005, "{r:?}");
    assert!(r.final_position_error_m < 0.005, "{r:?}");
    assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
    assert!(r.stopped_still && r.stop_periods > 0, "{r:?}");
}

#[test]
fn s0_moves_the_tip_5_cm_and_logs_the_run() {
    let _one = serial();
    let Some(server) = FrankaSim::start(None) else {
        return;
    };
    let franka = connect(&server);
    let out =
        std::env::temp_dir().join(format!("impedance-franka-move-{}.mcap", std::process::id()));
    let options = MoveOptions {
        law: MoveLaw::Cartesian,
        offset: Vector3::new(0.05, 0.0, 0.0),
        duration: 4.0,
        out: Some(out.clone()),
        ..MoveOptions::default()
    };
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    // The MuJoCo FR3 has joint friction: a spring stops short of its goal (measured here:
    // 15–20 mm at 500 N/m); it must still cover most of the move and settle calmly.
    assert!(r.final_position_error_m < 0.025, "{r:?}");
    assert!(r.overshoot_m < 0.005, "{r:?}");
    assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
    assert!(r.stopped_still, "{r:?}");
    let log = read_log(&out).expect("the log opens with our reader");
    let _ = std::fs::remove_file(&out);
    for topic in [
        "/joint_states",
        "/ee/pose",
        "/ee/target",
        "/wrench/ideal_contact",
    ] {
        let n = log.messages.iter().filter(|m| m.topic == topic).count() as u64;
        assert_eq!(n, r.periods, "{topic}: one message per period");
    }
}

#[test]
fn a_stop_request_ends_in_the_calm_stop() {
    let _one = serial();
    let Some(server) = FrankaSim::start(None) else {
        return;
    };
    let franka = connect(&server);
    let options = MoveOptions {
        offset: Vector3::new(0.0, 0.0, 0.05),
        duration: 30.0,
        ..MoveOptions::default()
    };
    let stop = options.stop.clone();
    // What Ctrl-C does in the CLI: set the flag while the run goes on.
    let pressed = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_secs(2));
        stop.store(true, Ordering::SeqCst);
    });
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    pressed.join().unwrap();
    assert!(r.interrupted, "{r:?}");
    assert!(r.control_time_s < 29.0, "{r:?}");
    assert!(r.stop_periods > 0 && r.stopped_still, "{r:?}");
}

#[test]
fn a_refused_connection_is_a_typed_error() {
    let port = free_port();
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    match Franka::connect(&format!("127.0.0.1:{port}"), &options) {
        Err(SimError::Robot {
            fault: RobotFault::Connection,
            message,
        }) => assert!(!message.is_empty()),
        Err(e) => panic!("another error: {e:?}"),
        Ok(_) => panic!("connected to nothing"),
    }
}

#[test]
fn a_port_that_is_not_fci_is_a_typed_error() {
    // A server that accepts and answers something that is not FCI.
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let serve = std::thread::spawn(move || {
        if let Ok((mut s, _)) = listener.accept() {
            use std::io::Write;
            let _ = s.write_all(b"HTTP/1.1 400 Bad Request\r\n\r\n");
        }
    });
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    let r = Franka::connect(&format!("127.0.0.1:{port}"), &options);
    serve.join().unwrap();
    match r {
        Err(SimError::Robot { fault, message }) => {
            assert!(
                matches!(
                    fault,
                    RobotFault::Protocol | RobotFault::Connection | RobotFault::Refused
                ),
                "{fault:?}: {message}"
            );
        }
        Err(e) => panic!("another error: {e:?}"),
        Ok(_) => panic!("took an HTTP server for a Franka"),
    }
}

#[test]
fn s1_and_the_joint_pid_run_on_the_franka_too() {
    let _one = serial();
    let Some(server) = FrankaSim::start(None) else {
        return;
    };
    for (law, offset) in [
        (MoveLaw::Joint, Vector3::zeros()),
        (MoveLaw::Hogan, Vector3::new(0.0, 0.0, 0.03)),
    ] {
        let options = MoveOptions {
            law,
            offset,
            duration: 3.0,
            ..MoveOptions::default()
        };
        let r = run_move(connect(&server), &options)
            .unwrap_or_else(|e| panic!("{law:?}: {e}\n{}", server.logs()));
        // Friction holds S1 short of its goal too; it must cover most of the move.
        assert!(r.final_position_error_m < 0.02, "{law:?}: {r:?}");
        assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{law:?}: {r:?}");
        assert!(r.stopped_still, "{law:?}: {r:?}");
        std::thread::sleep(Duration::from_millis(1500)); // the server takes the next client
    }
}

/// The MuJoCo FR3's own joint friction (franky-sim's `fr3.xml`: `frictionloss` [N·m] and
/// `damping` [N·m·s/rad]), what the identification should find.
pub(crate) const MJCF_COULOMB: [f64; 7] = [1.137, 1.137, 1.137, 1.137, 0.763, 0.44, 0.248];
pub(crate) const MJCF_VISCOUS: f64 = 0.21;

#[test]
fn identified_friction_compensation_brings_s0_to_its_goal() {
    use impedance_core::control::params::{Friction, FrictionDirectionName, Gain};
    let _one = serial();
    // Identify every joint through the FCI protocol, as `impedance identify friction franka`.
    // The server is paced by the wall clock: on a loaded (shared) machine it misses periods,
    // the segments stop being steady and the identification refuses, naming them — what a
    // user then does, the test does too: it tries again on a fresh server, at most three
    // times. Refused three times, the server cannot hold its 1 kHz on this machine now (it
    // happens on a shared machine: 750–990 Hz in its own statistics, and the code of a commit
    // whose run had passed fails the same way) — the test says so and skips. Any other error,
    // and a wrong result, fail at once.
    let mut attempt = 0;
    let (found, fits) = loop {
        attempt += 1;
        let Some(server) = FrankaSim::start(None) else {
            return;
        };
        let mut franka = connect(&server);
        let experiment = impedance_franka::identify::franka_experiment();
        match impedance_franka::identify::identify_friction_realtime(
            &mut franka,
            &experiment,
            &mut || false,
        ) {
            Ok(found) => break found,
            Err(e) if attempt < 3 && e.to_string().contains("not steady") => {
                println!("identification attempt {attempt} refused, trying again: {e}");
            }
            Err(e) if e.to_string().contains("not steady") => {
                eprintln!(
                    "SKIPPED: franka-sim did not hold its period on this machine (the \
                     identification refused three fresh servers' segments as not steady): {e}"
                );
                return;
            }
            Err(e) => panic!("{e}\n{}", server.logs()),
        }
    };
    for f in &fits {
        println!(
            "joint {}: F_c {:.4} (MJCF {}) F_s {:.4} v_s {:.4} F_v {:.4} (MJCF {MJCF_VISCOUS}) \
             rms {:.4} dropped {:?}",
            f.joint,
            f.fit.coulomb,
            MJCF_COULOMB[f.joint],
            f.fit.stiction,
            f.fit.stribeck_velocity,
            f.fit.viscous,
            f.fit.rms,
            f.dropped
        );
    }
    // The friction torque at 0.05 and 0.2 rad/s of every joint but the shoulder (joint 1
    // carries the arm's weight, which the server's own gravity compensation leaves partly to
    // the fit) within 5 % of the MJCF's `frictionloss + damping·q̇`.
    for f in fits.iter().filter(|f| f.joint != 1) {
        for v in [0.05, 0.2] {
            let want = MJCF_COULOMB[f.joint] + MJCF_VISCOUS * v;
            let got = f.fit.torque(v);
            assert!(
                (got - want).abs() < 0.05 * want,
                "joint {} at {v} rad/s: {got} vs {want} N·m",
                f.joint
            );
        }
    }
    // The 5 cm move of S0 at 500 N/m over 6 s, plain and compensated with what was identified,
    // each from the server's start pose (a fresh server per move, as EXPERIMENTS.md's table of
    // this plant: moves chained from where the last one ended start further out each time).
    let gain = |v: &[f64]| Gain::Vector(v.to_vec());
    let friction = Friction {
        coulomb: Some(gain(&found.coulomb)),
        stiction: Some(gain(&found.stiction)),
        stribeck_velocity: gain(&found.stribeck_velocity),
        viscous: Some(gain(&found.viscous)),
        ..Friction::default()
    };
    let commanded = Friction {
        direction: FrictionDirectionName::Commanded,
        ..friction.clone()
    };
    let mut error = Vec::new();
    for (name, f) in [
        ("none", None),
        ("velocity", Some(friction)),
        ("commanded", Some(commanded)),
    ] {
        let options = MoveOptions {
            law: MoveLaw::Cartesian,
            offset: Vector3::new(0.05, 0.0, 0.0),
            duration: 6.0,
            friction: f,
            ..MoveOptions::default()
        };
        let Some(server) = FrankaSim::start(None) else {
            return;
        };
        let r = run_move(connect(&server), &options)
            .unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
        println!(
            "S0 500 N/m, 5 cm, friction compensation {name}: final error {:.2} mm, overshoot \
             {:.2} mm",
            r.final_position_error_m * 1e3,
            r.overshoot_m * 1e3
        );
        assert!(r.stopped_still, "{r:?}");
        assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
        error.push(r.final_position_error_m);
    }
    // Friction stops the plain spring short (16–17 mm in every run); compensated by velocity
    // it overshoots and sticks past the goal; in the commanded direction near rest S0 ends
    // within issue 28's 1 mm (EXPERIMENTS.md).
    assert!(error[0] > 0.010, "plain: {} m", error[0]);
    assert!(
        error[1] < 0.6 * error[0],
        "velocity compensation: {error:?}"
    );
    assert!(error[2] <= 0.001, "commanded compensation: {error:?}");
}

/// A box on the server's table, its top 2 cm below the fingertips of the arm's start pose
/// (franka-sim's `ARM_INITIAL_Q`; the lowest collision geometry, the finger pads, is at
/// z = 0.5125 m there, from MuJoCo's `mj_geomDistance`).
pub(crate) const BOX: impedance_franka::sim_server::Obstacle =
    impedance_franka::sim_server::Obstacle {
        center: [0.5544, 0.0, 0.4425],
        half_size: [0.1, 0.1, 0.05],
    };

/// S0 (500 N/m) pushes down into [`BOX`]: the target sinks 10 cm over 5 s, 8 cm past the box's
/// top, and the contact observer's reaction at 15 N either stops the law (`then` = "stop") or
/// only reports ("report"). The run's report and MuJoCo's contact force on the box, one entry
/// per physics step.
fn push_into_the_box(
    then: &str,
) -> Option<(
    impedance_franka::MoveReport,
    Vec<impedance_franka::sim_server::ObstacleForce>,
)> {
    let server = FrankaSim::start_with_obstacle(None, &BOX)?;
    let supervision: impedance_core::control::params::Supervision =
        serde_json::from_value(serde_json::json!({
            "observer": {"gain": 50.0},
            "reactions": [{"when": {"force": {"axis": [0.0, 0.0, -1.0], "above": 15.0}},
                           "then": then}],
        }))
        .expect("a supervision");
    let options = MoveOptions {
        law: MoveLaw::Cartesian,
        offset: Vector3::new(0.0, 0.0, -0.10),
        ramp: 5.0,
        duration: 6.0,
        supervision: Some(supervision),
        ..MoveOptions::default()
    };
    let r =
        run_move(connect(&server), &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    // The launcher flushes every 20 physics steps; the server keeps stepping after the run.
    std::thread::sleep(Duration::from_millis(300));
    Some((r, server.obstacle_forces()))
}

#[test]
fn a_force_reaction_stops_a_push_into_a_box_before_20_n() {
    let _one = serial();
    let Some((reported, pushed)) = push_into_the_box("report") else {
        return;
    };
    let Some((stopped, held)) = push_into_the_box("stop") else {
        return;
    };
    let peak = |f: &[impedance_franka::sim_server::ObstacleForce]| {
        f.iter().map(|x| x.normal).fold(0.0, f64::max)
    };
    let last =
        |f: &[impedance_franka::sim_server::ObstacleForce]| f.last().map_or(f64::NAN, |x| x.normal);
    for (name, r, f) in [("report", &reported, &pushed), ("stop", &stopped, &held)] {
        println!(
            "push into the box, reaction {name}: MuJoCo's peak contact force {:.2} N, last \
             {:.2} N over {} steps; reaction at {:?} s with the observer at {:?} N; observer \
             peak {:.2} N; law stopped {}",
            peak(f),
            last(f),
            f.len(),
            r.reaction_time_s,
            r.observed_force_at_reaction_n,
            r.peak_observed_force_n,
            r.law_stopped
        );
    }
    // Both runs reached the box and the observer saw the push cross 15 N.
    assert!(
        pushed.len() > 5000 && held.len() > 5000,
        "the server logged the run"
    );
    assert!(reported.reaction_time_s.is_some(), "{reported:?}");
    assert!(stopped.reaction_time_s.is_some(), "{stopped:?}");
    // Reported only, the spring keeps pushing far past 20 N (8 cm × 500 N/m at the end) …
    assert!(peak(&pushed) > 30.0, "peak {}", peak(&pushed));
    // … stopped, the push ends before 20 N, the law comes to rest and lets go of the box.
    assert!(peak(&held) < 20.0, "peak {}", peak(&held));
    assert!(stopped.law_stopped, "{stopped:?}");
    assert!(last(&held) < 5.0, "last {}", last(&held));
    assert!(
        stopped.peak_torque_rate_nm_s <= 1000.0 + 1e-6,
        "{stopped:?}"
    );
}
