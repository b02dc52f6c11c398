//! Joint friction in our plant: a joint held by stiction does not move under a torque below
//! `F_s`; above it, it breaks free and slides where the torque equals the sliding friction
//! `F_c + (F_s − F_c)·exp(−(q̇/v_s)²) + F_v·q̇` (the Stribeck curve, worked by hand).

use crate::common::{self, scenario};
use impedance_core::{gravity, Data};
use impedance_sim::robot::{JointFriction, RobotOptions};
use impedance_sim::{Backend, Scene, SceneConfig};

const Q: [f64; 7] = [0.1, 0.4, 3.0, -2.0, 0.3, 0.9, 1.2];
const WRIST: JointFriction = JointFriction {
    coulomb: 1.0,
    stiction: 1.5,
    stribeck_velocity: 0.1,
    viscous: 0.2,
};

/// The Gen3 with joints 1–6 held by a stiction no torque here reaches and joint 7 given
/// [`WRIST`]; gravity compensated exactly, plus `extra` \[N·m\] on joint 7 for `seconds`, on
/// `backend`. Returns joint 7's travel \[rad\] and final velocity \[rad/s\].
fn push_the_wrist(extra: f64, seconds: f64, backend: Backend) -> (f64, f64) {
    let mut friction = vec![JointFriction::coulomb_viscous(1e4, 0.0); 6];
    friction.push(WRIST);
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: Q.to_vec(),
                friction,
                actuator_saturation: false,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    scene.set_backend(backend).unwrap();
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    scene.sense(0, &mut q, &mut qd);
    let start = q[6];
    let steps = (seconds / 1e-3).round() as usize;
    for _ in 0..steps {
        let mut tau = gravity(&model, &mut data, &q).unwrap().to_vec();
        tau[6] += extra;
        scene.set_torques(0, &tau).unwrap();
        scene.step();
        scene.sense(0, &mut q, &mut qd);
    }
    (q[6] - start, qd[6])
}

#[test]
fn a_joint_is_held_below_its_static_friction_and_slides_on_the_stribeck_curve_above_it() {
    held_then_sliding(Backend::Rapier);
}

#[test]
fn on_the_core_backend_too_a_joint_is_held_by_stiction_and_slides_on_the_stribeck_curve() {
    held_then_sliding(Backend::Core);
}

fn held_then_sliding(backend: Backend) {
    // Below F_s = 1.5 N·m (but above F_c = 1): stiction holds it.
    let (travel, v) = push_the_wrist(1.4, 0.5, backend);
    assert!(
        travel.abs() < 1e-6 && v.abs() < 1e-6,
        "held: {travel} rad, {v} rad/s"
    );
    // Above F_s it breaks free; sliding, the dry level falls to F_c: 1.6 = 1 + 0.2 v → 3 rad/s.
    let (travel, v) = push_the_wrist(1.6, 3.0, backend);
    let expected = (1.6 - WRIST.coulomb) / WRIST.viscous;
    assert!(travel > 1.0, "it slid ({travel} rad)");
    assert!(
        (v - expected).abs() < 0.01 * expected,
        "steady velocity {v} rad/s, the Stribeck curve says {expected}"
    );
    assert!((WRIST.torque(v) - 1.6).abs() < 0.02);
    // The same the other way.
    let (_, v) = push_the_wrist(-1.6, 3.0, backend);
    assert!((v + expected).abs() < 0.01 * expected, "{v}");
}

#[test]
fn bad_plant_friction_is_refused() {
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let xml = common::urdf("kinova_gen3.urdf");
    let bad = |friction: Vec<JointFriction>| RobotOptions {
        friction,
        ..RobotOptions::default()
    };
    assert!(scene.add_robot(&xml, &bad(vec![WRIST; 3])).is_err());
    let mut negative = vec![WRIST; 7];
    negative[2].coulomb = -1.0;
    assert!(scene.add_robot(&xml, &bad(negative)).is_err());
    let mut zero_vs = vec![WRIST; 7];
    zero_vs[0].stribeck_velocity = 0.0;
    assert!(scene.add_robot(&xml, &bad(zero_vs)).is_err());
}

/// Known friction on every joint of the Gen3: a different curve on each, the wrist's (joints
/// 4–6, a fifth of the shoulder's inertia) smaller, as on the real arm.
fn truth() -> Vec<JointFriction> {
    (0..7)
        .map(|i| {
            let scale = if i < 4 { 1.0 } else { 0.4 };
            JointFriction {
                coulomb: scale * (0.8 + 0.2 * i as f64),
                stiction: scale * (1.3 + 0.3 * i as f64),
                stribeck_velocity: 0.05 + 0.01 * i as f64,
                viscous: scale * (0.5 + 0.1 * i as f64),
            }
        })
        .collect()
}

#[test]
fn identification_recovers_the_plants_friction_within_5_percent() {
    use impedance_sim::identify::{identify_friction, FrictionExperiment};
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: Q.to_vec(),
                friction: truth(),
                actuator_saturation: false,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let experiment = FrictionExperiment {
        joints: vec![0, 3, 5, 6],
        ..FrictionExperiment::default()
    };
    let (found, fits) = identify_friction(&mut scene, 0, &experiment, &mut || false).unwrap();
    for fit in &fits {
        let (want, got) = (truth()[fit.joint], found.joint(fit.joint));
        eprintln!(
            "joint {}: {got:?} (rms {:.4}, dropped {:?}) vs {want:?}",
            fit.joint, fit.fit.rms, fit.dropped
        );
        for (name, g, w) in [
            ("coulomb", got.coulomb, want.coulomb),
            ("stiction", got.stiction, want.stiction),
            (
                "stribeck_velocity",
                got.stribeck_velocity,
                want.stribeck_velocity,
            ),
            ("viscous", got.viscous, want.viscous),
        ] {
            assert!(
                (g - w).abs() <= 0.05 * w,
                "joint {}: {name} {g} vs {w} (samples {:?} {:?})",
                fit.joint,
                fit.qd,
                fit.tau
            );
        }
    }
    // The joints not driven are left at no friction.
    assert_eq!(found.coulomb[1], 0.0);
}

/// S0's spring (600 N/m, 30 N·m/rad) moving the Gen3's tip 5 cm on our plant with [`truth`]'s
/// friction, with `friction` compensation or none: the final position error \[m\] after 4 s.
fn s0_move(friction: Option<serde_json::Value>) -> f64 {
    use impedance_core::control::params::{Cartesian, Described};
    use impedance_core::control::{CartesianImpedance, ControlLaw, PoseReference, RobotState};
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: Q.to_vec(),
                friction: truth(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let model = scene.robots[0].model.clone();
    let mut p = serde_json::json!({ "k_t": 600.0, "k_o": 30.0, "joint_damping": 0.5,
        "cartesian_damping": [40, 40, 40, 1, 1, 1] });
    if let Some(f) = friction {
        p["friction"] = f;
    }
    let p: Cartesian = serde_json::from_value(p).unwrap();
    let mut law = CartesianImpedance::from_params(&model, &p).unwrap();
    let mut data = Data::new(&model);
    let mut target =
        impedance_core::frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    target.translation.vector += nalgebra::Vector3::new(0.05, 0.0, 0.0);
    let reference = PoseReference::from(target);
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    for _ in 0..4000 {
        scene.sense(0, &mut q, &mut qd);
        let out = law
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &qd),
                &reference,
                1e-3,
            )
            .unwrap();
        scene.set_torques(0, out.torque.tau()).unwrap();
        scene.step();
    }
    scene.sense(0, &mut q, &mut qd);
    let x = impedance_core::frame_placement(&model, &mut data, &q, model.ee_frame()).unwrap();
    (x.translation.vector - target.translation.vector).norm()
}

#[test]
fn friction_compensation_brings_s0_to_its_target_on_a_plant_with_friction() {
    let plain = s0_move(None);
    let t = truth();
    let field = |f: fn(&JointFriction) -> f64| t.iter().map(f).collect::<Vec<f64>>();
    let known = serde_json::json!({
        "coulomb": field(|j| j.coulomb), "stiction": field(|j| j.stiction),
        "stribeck_velocity": field(|j| j.stribeck_velocity), "viscous": field(|j| j.viscous),
    });
    let by_velocity = s0_move(Some(known.clone()));
    let mut commanded = known;
    commanded["direction"] = "commanded".into();
    let commanded = s0_move(Some(commanded));
    // Measured here: 10.8 mm plain, 6.4 mm by velocity, 0.55 mm commanded (the default
    // τ_ε = 0.05 N·m; 1.7 mm with the earlier blend weighted by |q̇|/ε and τ_ε = 0.1, which
    // left part of the friction uncompensated while a joint crept).
    eprintln!(
        "final error: plain {plain:.5} m, compensated by velocity {by_velocity:.5} m, \
         commanded {commanded:.5} m"
    );
    assert!(
        plain > 5e-3,
        "friction stops the plain spring short ({plain} m)"
    );
    assert!(by_velocity < plain, "{by_velocity} vs {plain}");
    assert!(commanded < 1e-3, "{commanded} m (plain {plain} m)");
}

#[test]
fn kinova_walls_friction_switches_give_the_plant_friction_and_its_compensation() {
    let steady = |set: &[(&str, &str)]| {
        let m = scenario("kinova-wall", set).unwrap();
        m["steady_contact_force_n"].as_f64().unwrap()
    };
    let frictionless = steady(&[]);
    let plain = steady(&[("joint_friction", "0.5")]);
    let by_velocity = steady(&[
        ("joint_friction", "0.5"),
        ("friction_compensation", "velocity"),
    ]);
    let commanded = steady(&[
        ("joint_friction", "0.5"),
        ("friction_compensation", "commanded"),
    ]);
    // Measured here: 4.956 N frictionless; with 0.5 N·m per joint 2.83 N plain, 3.92 N by
    // velocity, 6.06 N commanded (in contact the law's torque is held by the wall, not by
    // friction, so the commanded direction keeps pushing: the force ends above the
    // frictionless one).
    println!(
        "kinova-wall steady force: frictionless {frictionless} N; joint friction 0.5 N·m: plain \
         {plain} N, by velocity {by_velocity} N, commanded {commanded} N"
    );
    assert!(plain < frictionless - 1.0, "{plain} vs {frictionless}");
    for c in [by_velocity, commanded] {
        assert!(
            (c - frictionless).abs() < (plain - frictionless).abs(),
            "{c} vs plain {plain}, frictionless {frictionless}"
        );
    }
    assert!(commanded > frictionless, "{commanded}");
    // Compensation without plant friction compensates nothing: the frictionless run.
    assert_eq!(
        steady(&[("friction_compensation", "commanded")]),
        frictionless
    );
    let e = scenario("kinova-wall", &[("joint_friction", "-1")]);
    assert!(e.unwrap_err().to_string().contains("joint_friction"));
}
