//! The runner and the log: bitwise determinism, an MCAP file whose messages read back (also
//! with the Python `mcap` package when it is installed), divergence reported with a readable
//! log, and typed errors for bad configurations.

use impedance_sim::env::{BaseLaw, BaseSpring, PenaltySurface};
use impedance_sim::log::read_messages;
use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::{
    robots, run, FnController, Observation, RobotOptions, RunOptions, Scene, SceneConfig, SimError,
};
use nalgebra::Vector3;
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("impedance-sim-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn short() -> ScenarioOptions {
    ScenarioOptions {
        duration: Some(1.0),
        ..ScenarioOptions::default()
    }
}

#[test]
fn identical_runs_give_bitwise_identical_logs() {
    let (a, b) = (tmp("a.mcap"), tmp("b.mcap"));
    let m1 = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            out: Some(a.clone()),
            ..short()
        },
    )
    .unwrap();
    let m2 = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            out: Some(b.clone()),
            ..short()
        },
    )
    .unwrap();
    assert_eq!(m1, m2);
    let (x, y) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(x.len() > 10_000);
    assert!(x == y, "logs differ");
}

#[test]
fn the_log_reads_back_and_matches_the_metrics() {
    let path = tmp("k.mcap");
    let metrics = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            out: Some(path.clone()),
            duration: Some(2.5),
            ..ScenarioOptions::default()
        },
    )
    .unwrap();
    let msgs = read_messages(&path).unwrap();
    let count = |t: &str| msgs.iter().filter(|m| m.topic == t).count();
    // The initial state (t = 0) and one per period.
    assert_eq!(count("/joint_states"), 2501);
    assert_eq!(count("/wrench/contact"), 2500);
    // And the initial view at t = 0.
    assert_eq!(count("/tf"), 251);
    assert_eq!(count("/diagnostics"), 1);
    let max_force = msgs
        .iter()
        .filter(|m| m.topic == "/wrench/contact")
        .map(|m| m.data["normal_force"].as_f64().unwrap())
        .fold(0.0, f64::max);
    let reported = metrics["max_contact_force_n"].as_f64().unwrap();
    assert!(
        (max_force - reported).abs() < 1e-5 * reported.max(1.0),
        "{max_force} vs {reported}"
    );
    let js = msgs.iter().find(|m| m.topic == "/joint_states").unwrap();
    assert_eq!(js.data["q"].as_array().unwrap().len(), 7);
    let tf = msgs.iter().find(|m| m.topic == "/tf").unwrap();
    let children: Vec<&str> = tf.data["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["child_frame_id"].as_str().unwrap())
        .collect();
    for f in ["base", "link_1", "link_7", "ee", "skin"] {
        assert!(children.contains(&f), "{f} in {children:?}");
    }
    // The Python reader, if available, sees the same counts.
    let script = format!(
        "from mcap.reader import make_reader\nimport collections\nc=collections.Counter()\nwith open(r'{}','rb') as f:\n    for s,ch,m in make_reader(f).iter_messages(): c[ch.topic]+=1\nprint(c['/joint_states'], c['/wrench/contact'], c['/tf'])",
        path.display()
    );
    match std::process::Command::new("python3")
        .arg("-c")
        .arg(&script)
        .output()
    {
        Ok(out) if out.status.success() => {
            assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "2501 2500 251");
        }
        _ => eprintln!(
            "skipping the Python mcap check: python3 with the `mcap` package is not available"
        ),
    }
}

#[test]
fn an_unstable_loop_is_reported_as_diverged_with_a_readable_log() {
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let r = scene
        .add_robot(
            robots::urdf("kinova_gen3").unwrap(),
            &RobotOptions::default(),
        )
        .unwrap();
    // Positive velocity feedback: the arm accelerates until the guard trips.
    let mut ctl = FnController(|obs: &Observation, tau: &mut [Vec<f64>]| {
        for (t, v) in tau[0].iter_mut().zip(&obs.robots[0].qd) {
            *t = 50.0 * v + 1.0;
        }
        Ok(())
    });
    let path = tmp("diverged.mcap");
    let err = run(
        &mut scene,
        &mut ctl,
        &RunOptions {
            duration: 10.0,
            log: Some(path.clone()),
            ..RunOptions::default()
        },
        None,
    )
    .unwrap_err();
    match &err {
        SimError::Diverged { time, what } => {
            assert!(*time > 0.0 && *time < 10.0, "{time}");
            assert!(
                what.contains("runs away") || what.contains("non-finite"),
                "{what}"
            );
        }
        other => panic!("expected a divergence, got {other}"),
    }
    let msgs = read_messages(&path).unwrap();
    let diag = msgs
        .iter()
        .rev()
        .find(|m| m.topic == "/diagnostics")
        .unwrap();
    assert_eq!(diag.data["level"], "error");
    assert!(diag.data["message"].as_str().unwrap().contains("diverged"));
    let _ = r;
}

#[test]
fn bad_configurations_are_typed_errors() {
    assert!(matches!(
        robots::urdf("nao"),
        Err(SimError::UnknownRobot { .. })
    ));
    assert!(matches!(
        PenaltySurface::new("wall", Vector3::zeros(), Vector3::x(), 0.5, -500.0, 0.1),
        Err(SimError::InvalidConfig { .. })
    ));
    assert!(matches!(
        BaseSpring::new(
            0,
            BaseLaw::Linear {
                stiffness: -1.0,
                damping: 0.0
            }
        ),
        Err(SimError::InvalidConfig { .. })
    ));
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let opts = RobotOptions {
        ee_frame: Some("gripper".into()),
        ..RobotOptions::default()
    };
    let e = scene
        .add_robot(robots::urdf("ur5").unwrap(), &opts)
        .unwrap_err();
    assert!(
        matches!(
            e,
            SimError::Core(impedance_core::Error::UnknownFrame { .. })
        ),
        "{e}"
    );
    assert!(Scene::new(SceneConfig {
        dt: 0.0,
        ..SceneConfig::default()
    })
    .is_err());
    // The scenario front end.
    assert!(matches!(
        scenarios::run("kinova-roof", &[], &short()),
        Err(SimError::UnknownScenario { .. })
    ));
    let bad_key =
        scenarios::run("kinova-wall", &[("stiffness".into(), "1".into())], &short()).unwrap_err();
    assert!(
        matches!(&bad_key, SimError::UnknownKey { valid, .. } if valid.iter().any(|k| k == "k_t")),
        "{bad_key}"
    );
    let bad_value = scenarios::run(
        "kinova-wall",
        &[("wall_stiffness".into(), "-500".into())],
        &short(),
    )
    .unwrap_err();
    assert!(matches!(bad_value, SimError::InvalidValue { .. }));
    let bad_choice = scenarios::run(
        "kinova-wall",
        &[("controller".into(), "pid".into())],
        &short(),
    )
    .unwrap_err();
    let msg = bad_choice.to_string();
    assert!(
        matches!(bad_choice, SimError::InvalidValue { .. })
            && msg.contains("`impedance`")
            && msg.contains("`joint-pd`"),
        "{msg}"
    );
}

#[test]
fn safe_torque_periods_count_in_the_run_health_and_warn() {
    use impedance_core::control::{CartesianImpedance, CartesianImpedanceGains, PoseReference};
    use impedance_core::spring::SpatialSpring;
    use impedance_core::{frame_placement, Data};
    use impedance_sim::law::LawController;
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let q0 = vec![0.0, 0.26, 3.0, -2.27, 0.0, 0.96, 1.5];
    scene
        .add_robot(
            robots::urdf("kinova_gen3").unwrap(),
            &RobotOptions {
                q0: q0.clone(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let model = scene.robots[0].model.clone();
    let ee = model.ee_frame();
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[1.0; 7]).unwrap();
    let law = CartesianImpedance::new(&model, ee, gains).unwrap();
    let x = frame_placement(&model, &mut Data::new(&model), &q0, ee).unwrap();
    // A reference that is NaN for 0.1 s of simulated time: the law commands its safe torque
    // in those periods (its NaN policy), and the run says so.
    let reference = move |obs: &Observation| {
        let mut r = PoseReference::from(x);
        if (0.1..0.2).contains(&obs.t) {
            r.pose.translation.vector.x = f64::NAN;
        }
        Ok(r)
    };
    let mut ctl = LawController::new(&scene, law, reference).unwrap();
    let report = run(
        &mut scene,
        &mut ctl,
        &RunOptions {
            duration: 0.5,
            ..RunOptions::default()
        },
        None,
    )
    .unwrap();
    let h = report.health;
    assert!(
        (99..=101).contains(&h.safe_torque_steps),
        "{} safe-torque periods of {}",
        h.safe_torque_steps,
        h.steps
    );
    assert!(h.steps >= 500);
    let warnings = h.warnings();
    assert!(
        warnings.iter().any(|w| w.contains("safe fallback torque")),
        "{warnings:?}"
    );
    assert_eq!(h.to_json()["safe_torque_steps"], h.safe_torque_steps);
}
