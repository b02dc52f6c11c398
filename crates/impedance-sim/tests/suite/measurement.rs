//! What the simulator measures and logs, checked against physics it does not use to compute
//! it: the flange F/T sensor (Newton–Euler of the end-effector body) against the weight of the
//! last link and against the joint's actuator torque; actuator saturation in the plant; which
//! colliders touch a surface; the instant `/ee/target` samples.

use crate::common;

use impedance_core::{gravity, Data};
use impedance_sim::log::read_log;
use impedance_sim::runner::{Controller, Observation, RunOptions};
use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::{run, Result, RobotOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Translation3, Vector3};

fn gen3(q0: &[f64]) -> Scene {
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    scene
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: q0.to_vec(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    scene
}

fn tmp(name: &str) -> common::Tmp {
    common::Tmp::new("measure", name)
}

const Q: [f64; 7] = [0.1, 0.4, 3.0, -2.0, 0.3, 0.9, 1.2];

#[test]
fn flange_sensor_reads_the_weight_of_the_last_link_when_held_still() {
    let mut scene = gen3(&Q);
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    let last = *model.joints().last().unwrap().inertia();
    for _ in 0..200 {
        let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
        scene.sense(0, &mut q, &mut qd);
        let g = gravity(&model, &mut data, &q).unwrap().to_vec();
        scene.set_torques(0, &g).unwrap();
        scene.step();
    }
    let f = scene.flange_wrench(0);
    // The arm holds the last link up: m g upwards through the joint, no contact.
    let weight = Vector3::new(0.0, 0.0, last.mass * 9.81);
    assert!(
        (f.force - weight).norm() < 1e-6 * weight.norm().max(1.0),
        "flange force {:?}, weight {weight:?}",
        f.force
    );
    // Its moment about the end-effector origin: the weight's lever from there.
    let x_body = scene.robots[0].body_pose(&scene.world, 6);
    let c = x_body * nalgebra::Point3::from(last.com);
    let p_e = scene.ee_pose(0).translation.vector;
    let m = (c.coords - p_e).cross(&weight);
    assert!((f.torque - m).norm() < 1e-6, "{:?} vs {m:?}", f.torque);
    // The ideal contact wrench has nothing to say here.
    assert_eq!(scene.wrist_wrench(0).force, Vector3::zeros());
}

#[test]
fn flange_sensor_moment_about_the_last_axis_is_the_actuator_torque_in_motion() {
    // Free motion, no gravity compensation, varying torques: a frictionless revolute joint
    // transmits no moment about its axis except the actuator's, less what its rotor (the
    // armature, reflected inertia I_a) takes to accelerate: τ₇ − I_a q̈₇.
    let mut scene = gen3(&Q);
    let armature = scene.robots[0].model.joints()[6].armature();
    assert!(armature > 0.0);
    let mut worst: f64 = 0.0;
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    scene.sense(0, &mut q, &mut qd);
    for k in 0..400 {
        let t = k as f64 * 1e-3;
        let tau = [
            3.0 * (7.0 * t).sin(),
            0.0,
            1.0,
            -2.0 * (5.0 * t).cos(),
            0.5,
            0.2,
            0.4 * (11.0 * t).sin() + 0.1,
        ];
        scene.set_torques(0, &tau).unwrap();
        let qd7 = qd[6];
        scene.step();
        scene.sense(0, &mut q, &mut qd);
        let qdd7 = (qd[6] - qd7) / 1e-3;
        let f = scene.flange_wrench(0);
        let x_body = scene.robots[0].body_pose(&scene.world, 6);
        let axis = x_body.rotation * Vector3::z();
        let o = x_body.translation.vector;
        let p_e = scene.ee_pose(0).translation.vector;
        let about_joint = f.torque + (p_e - o).cross(&f.force);
        worst = worst.max((axis.dot(&about_joint) - (tau[6] - armature * qdd7)).abs());
    }
    // Finite differences over one 1 ms period: ≈ 0.15 % of |τ₇| ≤ 0.5 N·m.
    assert!(
        worst < 1e-3,
        "axis moment differs from τ₇ − I_a q̈₇ by up to {worst} N·m"
    );
}

#[test]
fn flange_sensor_equals_the_contact_wrench_plus_the_link_weight_pressing_a_wall() {
    let p = scenarios::kinova_wall::Params::default();
    let mut wall = scenarios::kinova_wall::wall_scene(&p).unwrap();
    let scene = &mut wall.scene;
    let model = scene.robots[0].model.clone();
    let last = *model.joints().last().unwrap().inertia();
    let mut data = Data::new(&model);
    // Push the tip into the wall with a constant force through Jᵀ (plus gravity).
    let push = impedance_core::spatial::Wrench {
        force: Vector3::new(4.0, 0.0, 0.0),
        torque: Vector3::zeros(),
    };
    let mut j = impedance_core::Jacobian::zeros();
    for _ in 0..3000 {
        let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
        scene.sense(0, &mut q, &mut qd);
        let mut tau = gravity(&model, &mut data, &q).unwrap().to_vec();
        impedance_core::frame_jacobian(
            &model,
            &mut data,
            &q,
            model.ee_frame(),
            impedance_core::ReferenceFrame::WorldAligned,
            &mut j,
        )
        .unwrap();
        let v = push.to_vector6();
        for (i, t) in tau.iter_mut().enumerate() {
            *t += (0..6).map(|r| j[(r, i)] * v[r]).sum::<f64>() - 2.0 * qd[i];
        }
        scene.set_torques(0, &tau).unwrap();
        scene.step();
    }
    let ideal = scene.wrist_wrench(0).force;
    let flange = scene.flange_wrench(0).force;
    assert!((ideal.x - 4.0).abs() < 0.05, "contact {ideal:?}");
    let weight = Vector3::new(0.0, 0.0, last.mass * 9.81);
    assert!(
        (flange - ideal - weight).norm() < 1e-3,
        "flange {flange:?} = contact {ideal:?} + weight {weight:?}?"
    );
}

#[test]
fn the_plant_saturates_at_the_effort_limit_and_the_log_shows_both_torques() {
    let path = tmp("sat.mcap");
    let mut scene = gen3(&Q);
    let limit = scene.robots[0].model.joints()[0].limits().effort;
    let mut ctl = impedance_sim::FnController(|_: &Observation, tau: &mut [Vec<f64>]| {
        tau[0][0] = 10.0 * limit;
        Ok(())
    });
    run(
        &mut scene,
        &mut ctl,
        &RunOptions {
            duration: 0.01,
            log: Some(path.clone()),
            ..RunOptions::default()
        },
        None,
    )
    .unwrap();
    assert_eq!(scene.robots[0].torques()[0], limit);
    assert_eq!(scene.robots[0].commanded_torques()[0], 10.0 * limit);
    let log = read_log(&path).unwrap();
    let js = log
        .messages
        .iter()
        .find(|m| m.topic == "/joint_states" && m.time > 0.0)
        .unwrap();
    assert_eq!(js.data["tau_cmd"][0].as_f64(), Some(10.0 * limit));
    assert_eq!(js.data["tau_applied"][0].as_f64(), Some(limit));
    // Off: the ideal actuator applies the command.
    let mut ideal = Scene::new(SceneConfig::default()).unwrap();
    ideal
        .add_robot(
            &common::urdf("kinova_gen3.urdf"),
            &RobotOptions {
                q0: Q.to_vec(),
                actuator_saturation: false,
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let mut tau = [0.0; 7];
    tau[0] = 10.0 * limit;
    ideal.set_torques(0, &tau).unwrap();
    assert_eq!(ideal.robots[0].torques()[0], 10.0 * limit);
}

#[test]
fn ur5_tracking_touches_the_plate_with_the_probe_only_at_the_declared_stiffness() {
    let path = tmp("ur5.mcap");
    let metrics = scenarios::run(
        "ur5-tracking",
        &[],
        &ScenarioOptions {
            out: Some(path.clone()),
            ..ScenarioOptions::default()
        },
    )
    .unwrap();
    let log = read_log(&path).unwrap();
    let mut touching = std::collections::BTreeSet::new();
    let mut last = None;
    for m in log
        .messages
        .iter()
        .filter(|m| m.topic == "/contact/colliders")
    {
        for c in m.data["contacts"].as_array().unwrap() {
            touching.insert(c["collider"].as_str().unwrap().to_string());
        }
        last = Some(m.data.clone());
    }
    assert_eq!(
        touching.into_iter().collect::<Vec<_>>(),
        vec!["arm0/ee".to_string()]
    );
    // At the end: force over depth is the plate's declared 50 kN/m (damping idle at rest).
    let c = &last.unwrap()["contacts"][0];
    let k = 50_000.0;
    assert!(
        (c["force"][0].as_f64().unwrap().abs() / c["penetration"].as_f64().unwrap() - k).abs()
            < 0.01 * k,
        "{c}"
    );
    // One contact law: the steady force is f_d/(1 + K_d/k) = 10/(1 + 500/50000).
    let f = metrics["steady_contact_force_n"].as_f64().unwrap();
    assert!((f - 10.0 / 1.01).abs() < 0.01, "steady force {f} N");
}

/// A controller whose target at an observation is a pose with x = the observation's time.
struct Clock(f64);

impl Controller for Clock {
    fn control(&mut self, obs: &Observation, _: &mut [Vec<f64>]) -> Result<()> {
        self.0 = obs.t;
        Ok(())
    }
    fn target(&self, _: usize) -> Option<Isometry3<f64>> {
        Some(Isometry3::from_parts(
            Translation3::new(self.0, 0.0, 0.0),
            nalgebra::UnitQuaternion::identity(),
        ))
    }
}

#[test]
fn ee_target_is_stamped_with_the_time_of_the_observation_it_was_computed_from() {
    let path = tmp("t.mcap");
    let mut scene = gen3(&Q);
    run(
        &mut scene,
        &mut Clock(-1.0),
        &RunOptions {
            duration: 0.02,
            log: Some(path.clone()),
            ..RunOptions::default()
        },
        None,
    )
    .unwrap();
    let log = read_log(&path).unwrap();
    let targets: Vec<_> = log
        .messages
        .iter()
        .filter(|m| m.topic == "/ee/target")
        .collect();
    assert_eq!(targets.len(), 20);
    for m in &targets {
        let x = m.data["position"][0].as_f64().unwrap();
        assert!((m.time - x).abs() < 1e-9 && (m.data["t"].as_f64().unwrap() - x).abs() < 1e-12);
    }
    assert_eq!(targets[0].time, 0.0);
    // The initial state is stamped 0, the state after each step with the end of its period.
    let poses: Vec<f64> = log
        .messages
        .iter()
        .filter(|m| m.topic == "/ee/pose")
        .map(|m| m.time)
        .collect();
    assert_eq!(poses.len(), 21);
    for (i, t) in poses.iter().enumerate() {
        assert!((t - i as f64 * 1e-3).abs() < 1e-12, "pose {i} at {t}");
    }
}
