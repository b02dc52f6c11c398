//! Rapier and the core agree: link poses (≤ 1e-9), accelerations under random torques
//! (≤ 1e-6), and gravity compensation holds every arm still (< 1e-6 rad over 5 s).

use crate::common;

use common::{urdf, ROBOTS};
use impedance_core::random::SplitMix64;
use impedance_core::{forward_dynamics, forward_kinematics, gravity, Data};
use impedance_sim::{RobotOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn random_q(r: &mut SplitMix64, model: &impedance_core::Model) -> Vec<f64> {
    model
        .joints()
        .iter()
        .map(|j| {
            let l = j.limits();
            let (lo, hi) = if l.lower.is_finite() {
                (l.lower, l.upper)
            } else {
                (-3.0, 3.0)
            };
            r.range(lo * 0.9, hi * 0.9)
        })
        .collect()
}

#[test]
fn rapier_link_poses_equal_core_forward_kinematics() {
    let mut r = SplitMix64::new(1);
    for name in ROBOTS {
        let xml = urdf(name);
        let base = Isometry3::from_parts(
            Translation3::new(0.3, -0.2, 0.1),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.7)),
        );
        for _ in 0..3 {
            let probe = impedance_core::Model::from_urdf_str(&xml, None).unwrap();
            let q = random_q(&mut r, &probe);
            let mut scene = Scene::new(SceneConfig::default()).unwrap();
            let i = scene
                .add_robot(
                    &xml,
                    &RobotOptions {
                        base,
                        q0: q.clone(),
                        ..Default::default()
                    },
                )
                .unwrap();
            let robot = &scene.robots[i];
            let mut data = Data::new(&robot.model);
            forward_kinematics(&robot.model, &mut data, &q).unwrap();
            let (mut qs, mut qds) = (vec![0.0; q.len()], vec![0.0; q.len()]);
            robot.read_state(&scene.world, &mut qs, &mut qds);
            for k in 0..q.len() {
                assert!((qs[k] - q[k]).abs() < 1e-12, "{name}: q read back");
                let core = base * data.body_pose(k).unwrap();
                let rap = robot.body_pose(&scene.world, k);
                let dp = (core.translation.vector - rap.translation.vector).norm();
                let dr = core.rotation.angle_to(&rap.rotation);
                assert!(
                    dp < 1e-9 && dr < 1e-9,
                    "{name} link {k}: {dp:e} m, {dr:e} rad"
                );
            }
        }
    }
}

#[test]
fn rapier_accelerations_equal_core_forward_dynamics() {
    // From rest under a random torque: q̈ = M⁻¹ (τ − g). One step of Rapier's integrator
    // gives Δq̇ / dt exactly that (no velocity yet, so no Coriolis term).
    let mut r = SplitMix64::new(2);
    for name in ROBOTS {
        let xml = urdf(name);
        let probe = impedance_core::Model::from_urdf_str(&xml, None).unwrap();
        let q = random_q(&mut r, &probe);
        let mut scene = Scene::new(SceneConfig {
            dt: 1e-4,
            ..SceneConfig::default()
        })
        .unwrap();
        let i = scene
            .add_robot(
                &xml,
                &RobotOptions {
                    q0: q.clone(),
                    ..Default::default()
                },
            )
            .unwrap();
        let nv = q.len();
        let tau: Vec<f64> = (0..nv).map(|_| r.range(-3.0, 3.0)).collect();
        scene.set_torques(i, &tau).unwrap();
        scene.step();
        let (mut q1, mut qd1) = (vec![0.0; nv], vec![0.0; nv]);
        scene.robots[i].read_state(&scene.world, &mut q1, &mut qd1);
        let model = scene.robots[i].model.clone();
        let mut data = Data::new(&model);
        let qdd = forward_dynamics(&model, &mut data, &q, &vec![0.0; nv], &tau)
            .unwrap()
            .to_vec();
        let scale = qdd.iter().fold(1.0f64, |a, b| a.max(b.abs()));
        for k in 0..nv {
            let a = qd1[k] / 1e-4;
            assert!(
                (a - qdd[k]).abs() < 1e-6 * scale,
                "{name} joint {k}: rapier {a} vs core {}",
                qdd[k]
            );
        }
    }
}

#[test]
fn gravity_compensation_holds_every_arm_still() {
    let mut r = SplitMix64::new(3);
    for name in ROBOTS {
        let xml = urdf(name);
        let probe = impedance_core::Model::from_urdf_str(&xml, None).unwrap();
        let q0 = random_q(&mut r, &probe);
        let mut scene = Scene::new(SceneConfig::default()).unwrap();
        let i = scene
            .add_robot(
                &xml,
                &RobotOptions {
                    q0: q0.clone(),
                    ..Default::default()
                },
            )
            .unwrap();
        let model = scene.robots[i].model.clone();
        let mut data = Data::new(&model);
        let nv = q0.len();
        let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
        for _ in 0..5000 {
            scene.sense(i, &mut q, &mut qd);
            let g = gravity(&model, &mut data, &q).unwrap().to_vec();
            scene.set_torques(i, &g).unwrap();
            scene.step();
        }
        scene.sense(i, &mut q, &mut qd);
        let drift = q
            .iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(drift < 1e-6, "{name}: drift {drift:e} rad after 5 s");
    }
}
