//! The core backend against Rapier: every scenario both run gives the same metrics within the
//! tolerances below; an undamped free swing on the core conserves energy; joint limits hold;
//! what needs Rapier says so; the metrics and the log name the backend that ran.
//!
//! Tolerances (relative to the larger magnitude; any difference below 1e-6 in the metric's
//! unit passes, which covers values at round-off such as a 1e-11 N steady error):
//! * errors (tracking, force, drift, off-axis motion): 5 %;
//! * overshoots: 0.1 percentage point (the peak to 0.1 % of its set-point);
//! * peaks and maxima (forces, penetrations, deflections): 1 %;
//! * everything else (steady forces and penetrations, bandwidths, rise times, …): 0.5 %.

use crate::common::{self, Tmp};
use impedance_core::algo::crba;
use impedance_core::Data;
use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::{Backend, RobotOptions, Scene, SceneConfig, SimError};
use nalgebra::Vector3;

/// Scenario `name` with `set` on `backend`: its metrics.
fn metrics(name: &str, set: &[(&str, &str)], backend: Backend) -> serde_json::Value {
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(k, v)| ((*k).into(), (*v).into()))
        .collect();
    let options = ScenarioOptions {
        backend: Some(backend),
        ..ScenarioOptions::default()
    };
    let m = scenarios::run(name, &set, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(
        m["backend"],
        backend.name(),
        "{name}: the metrics name the backend"
    );
    m
}

/// Every numeric leaf of a metrics object, by path (health, parameters, the paper's numbers
/// and the backend's name left out).
fn leaves(v: &serde_json::Value, path: &str, out: &mut Vec<(String, f64)>) {
    match v {
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                if !["health", "warnings", "parameters", "paper", "backend"].contains(&k.as_str()) {
                    leaves(x, &format!("{path}.{k}"), out);
                }
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                leaves(x, &format!("{path}[{i}]"), out);
            }
        }
        serde_json::Value::Number(n) => out.push((path.to_string(), n.as_f64().unwrap_or(0.0))),
        _ => {}
    }
}

/// The tolerance class of a metric by its name: `(relative, absolute in percentage points)`.
fn tolerance(path: &str) -> (f64, f64) {
    let key = path.rsplit('.').next().unwrap_or(path);
    if key.contains("error") || key.contains("drift") || key.contains("off_axis") {
        (0.05, 0.0)
    } else if key.contains("overshoot") {
        (0.0, 0.1)
    } else if key.contains("peak") || key.starts_with("max_") {
        (0.01, 0.0)
    } else {
        (0.005, 0.0)
    }
}

/// `f` on Rapier and on the core, side by side on two threads (the machine's cores the other
/// tests leave idle): `(rapier, core)`.
fn on_both<T: Send>(f: impl Fn(Backend) -> T + Sync) -> (T, T) {
    std::thread::scope(|s| {
        let rapier = s.spawn(|| f(Backend::Rapier));
        let core = f(Backend::Core);
        (rapier.join().expect("the Rapier run panicked"), core)
    })
}

/// Run `name` on both backends and compare every metric.
fn agree(name: &str, set: &[(&str, &str)]) {
    let (mut rapier, mut core) = (Vec::new(), Vec::new());
    let (m_rapier, m_core) = on_both(|backend| metrics(name, set, backend));
    leaves(&m_rapier, "", &mut rapier);
    leaves(&m_core, "", &mut core);
    assert_eq!(rapier.len(), core.len(), "{name}: the same metrics");
    let mut bad = Vec::new();
    for ((path, r), (path_c, c)) in rapier.iter().zip(&core) {
        assert_eq!(path, path_c);
        let (rel, points) = tolerance(path);
        let d = (r - c).abs();
        let ok = d <= 1e-6 || d <= rel * r.abs().max(c.abs()) || d <= points;
        if !ok {
            bad.push(format!("{path}: rapier {r}, core {c}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{name}: the backends disagree on {} of {} metrics:\n{}",
        bad.len(),
        rapier.len(),
        bad.join("\n")
    );
}

macro_rules! agreement {
    ($($test:ident: $name:literal $(, $k:literal = $v:literal)*;)*) => {$(
        #[test]
        fn $test() {
            agree($name, &[$(($k, $v)),*]);
        }
    )*};
}

agreement! {
    one_dof_agrees_on_both_backends: "one-dof";
    kinova_wall_agrees_on_both_backends: "kinova-wall";
    ur5_tracking_agrees_on_both_backends: "ur5-tracking";
    // The ζ runs' stiff 20 kN/m impact: at one 1 ms substep Rapier's peak is 1.3 % above the
    // core's (the core's is within 0.2 % of the converged value, Rapier's 1.5 %: see
    // `beyhan_walls_impact_converges_on_both_backends`); at 4 substeps both are converged
    // to 0.3 %, and every metric is compared there.
    beyhan_wall_agrees_on_both_backends: "beyhan-wall", "substeps" = "4";
    // Its three bases as three tests (each a full 6 s run on both backends), side by side.
    compliant_base_linear_agrees_on_both_backends: "compliant-base", "bases" = "linear";
    compliant_base_hardening_agrees_on_both_backends: "compliant-base", "bases" = "hardening";
    compliant_base_gap_agrees_on_both_backends: "compliant-base", "bases" = "gap";
    frf_mass_agrees_on_both_backends: "frf-mass";
    figure_eight_agrees_on_both_backends: "figure-eight";
    hybrid_press_agrees_on_both_backends: "hybrid-press";
    wrist_admittance_agrees_on_both_backends: "wrist-admittance";
}

/// The impact peak of beyhan-wall's ζ = 0.7 wall run at `substeps` on `backend`.
fn impact_peak(substeps: &str, backend: Backend) -> f64 {
    let set = [("substeps", substeps), ("zeta_sweep", "0.7")];
    metrics("beyhan-wall", &set, backend)["overshoot_by_zeta"][0]["peak_force_n"]
        .as_f64()
        .unwrap_or(f64::NAN)
}

#[test]
fn beyhan_walls_impact_converges_on_both_backends() {
    // The converged peak: both backends at 16 substeps agree to 0.1 %.
    let (r16, c16) = on_both(|backend| impact_peak("16", backend));
    assert!(
        (r16 - c16).abs() < 1e-3 * c16,
        "converged: rapier {r16}, core {c16}"
    );
    // At the default one substep the core is the closer of the two.
    let (r1, c1) = on_both(|backend| impact_peak("1", backend));
    let truth = 0.5 * (r16 + c16);
    assert!(
        (c1 - truth).abs() < 0.005 * truth && (c1 - truth).abs() < (r1 - truth).abs(),
        "1 substep: core {c1}, rapier {r1}, converged {truth}"
    );
}

/// `E = ½ q̇ᵀ M(q) q̇ − Σ m_i g·c_i(q)` of `model` \[J\].
fn energy(model: &impedance_core::Model, q: &[f64], qd: &[f64]) -> f64 {
    let mut d = Data::new(model);
    let m = crba(model, &mut d, q).unwrap().into_owned();
    let v = nalgebra::DVector::from_column_slice(qd);
    let kinetic = 0.5 * (v.transpose() * &m * &v)[(0, 0)];
    let g = model.gravity();
    let potential: f64 = model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let c = d.body_pose(i).unwrap() * nalgebra::Point3::from(j.inertia().com);
            -j.inertia().mass * g.dot(&c.coords)
        })
        .sum();
    kinetic + potential
}

/// The UR5 (no joint damping or friction in its URDF; its armature is in `M`) released from rest at
/// `Q_SWING` swings under gravity alone for 10 s with `substeps` per 1 ms period on the core
/// backend. Returns the largest energy error and the largest kinetic energy \[J\].
fn free_swing(substeps: usize) -> (f64, f64) {
    const Q_SWING: [f64; 6] = [0.3, 0.9, 0.6, -0.5, 0.8, 0.2];
    let mut scene = Scene::new(SceneConfig {
        substeps,
        ..SceneConfig::default()
    })
    .unwrap();
    scene
        .add_robot(
            &common::urdf("ur5.urdf"),
            &RobotOptions {
                q0: Q_SWING.to_vec(),
                actuator_saturation: false,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    scene.set_backend(Backend::Core).unwrap();
    let model = scene.robots[0].model.clone();
    assert!(model
        .joints()
        .iter()
        .all(|j| j.damping() == 0.0 && j.friction() == 0.0));
    let (mut q, mut qd) = (vec![0.0; 6], vec![0.0; 6]);
    scene.sense(0, &mut q, &mut qd);
    let e0 = energy(&model, &q, &qd);
    let (lower, upper) = (model.lower_limits(), model.upper_limits());
    let (mut worst, mut kinetic) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        scene.set_torques(0, &[0.0; 6]).unwrap();
        scene.step();
        scene.sense(0, &mut q, &mut qd);
        // Far from every limit (a limit would take energy out).
        assert!(
            (0..6).all(|i| q[i] > lower[i] + 0.1 && q[i] < upper[i] - 0.1),
            "{q:?}"
        );
        worst = worst.max((energy(&model, &q, &qd) - e0).abs());
        kinetic = kinetic.max(energy(&model, &q, &qd) - energy(&model, &q, &[0.0; 6]));
    }
    (worst, kinetic)
}

#[test]
fn an_undamped_free_swing_conserves_energy_on_the_core_backend() {
    // The integrator is first order (symplectic Euler with the Coriolis forces explicit, as
    // MuJoCo's Euler): the energy error oscillates and does not grow, within 1.4 % of the
    // swing's largest kinetic energy at 1 ms and ten times less at 0.1 ms.
    let (worst, kinetic) = free_swing(1);
    assert!(kinetic > 5.0, "it swings: {kinetic} J");
    assert!(
        worst < 0.02 * kinetic,
        "1 ms: energy error {worst} J of {kinetic} J"
    );
    let (worst_fine, _) = free_swing(10);
    assert!(
        worst_fine < 0.002 * kinetic,
        "0.1 ms: {worst_fine} J of {kinetic} J"
    );
    assert!(
        worst_fine < 0.2 * worst,
        "first order: {worst_fine} J vs {worst} J"
    );
}

#[test]
fn a_joint_limit_holds_on_the_core_backend() {
    // The Gen3's joint 2 (±2.24 rad) driven towards its upper limit by a constant torque.
    let q0 = vec![0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0,
                actuator_saturation: false,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    scene.set_backend(Backend::Core).unwrap();
    let upper = scene.robots[0].model.upper_limits()[1];
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    let mut highest = f64::NEG_INFINITY;
    for _ in 0..2000 {
        scene
            .set_torques(0, &[0.0, 30.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .unwrap();
        scene.step();
        scene.sense(0, &mut q, &mut qd);
        highest = highest.max(q[1]);
    }
    assert!(
        highest <= upper + 1e-9,
        "joint 2 reached {highest}, its limit is {upper}"
    );
    assert!(
        (q[1] - upper).abs() < 1e-6 && qd[1].abs() < 1e-6,
        "it rests on the limit: {} {}",
        q[1],
        qd[1]
    );
}

#[test]
fn what_needs_rapier_refuses_the_core_backend() {
    // A scenario: a typed error naming the backends it runs on.
    let options = ScenarioOptions {
        backend: Some(Backend::Core),
        ..ScenarioOptions::default()
    };
    match scenarios::run("dual-arm", &[], &options) {
        Err(SimError::InvalidValue { key, reason, .. }) => {
            assert_eq!(key, "--backend");
            assert!(reason.contains("rapier"), "{reason}");
        }
        other => panic!("dual-arm on core: {other:?}"),
    }
    // A scene with a Rapier rigid surface: refused by name; a core scene given one switches
    // back to Rapier (its state carried over) and says so.
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: vec![0.0, 0.3, 0.0, 1.5, 0.0, 1.0, 0.0],
                ..RobotOptions::default()
            },
        )
        .unwrap();
    scene.set_backend(Backend::Core).unwrap();
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    for _ in 0..50 {
        scene.set_torques(0, &[0.0; 7]).unwrap();
        scene.step();
    }
    scene.sense(0, &mut q, &mut qd);
    let plate = impedance_sim::env::RigidSurface::new(
        &mut scene.world,
        "plate",
        Vector3::new(0.5, 0.0, 0.0),
        -Vector3::x(),
        0.2,
    )
    .unwrap();
    scene.add(plate);
    assert_eq!(scene.backend(), Backend::Rapier);
    let (mut q2, mut qd2) = (vec![0.0; 7], vec![0.0; 7]);
    scene.sense(0, &mut q2, &mut qd2);
    assert_eq!((q, qd), (q2, qd2), "the state carried over");
    let err = scene.set_backend(Backend::Core).unwrap_err().to_string();
    assert!(err.contains("plate") && err.contains("rapier"), "{err}");
}

#[test]
fn the_log_names_the_backend() {
    let dir = Tmp::new("backend-log", "");
    std::fs::create_dir_all(&*dir).unwrap();
    for backend in [Backend::Core, Backend::Rapier] {
        let out = dir.join(format!("{}.mcap", backend.name()));
        let options = ScenarioOptions {
            backend: Some(backend),
            out: Some(out.clone()),
            duration: Some(0.05),
            ..ScenarioOptions::default()
        };
        scenarios::run("kinova-wall", &[], &options).unwrap();
        let msgs = impedance_sim::log::read_messages(&out).unwrap();
        let diag = msgs.iter().find(|m| m.topic == "/diagnostics").unwrap();
        assert_eq!(diag.data["backend"], backend.name());
    }
}
