//! Two UR5 arms holding the S3 box still: the vertical wrist forces sum to the object's
//! weight (± 1 %).

use crate::common;

use common::urdf;
use impedance_core::control::grasp::grasp_inverse;
use impedance_core::control::DlsIk;
use impedance_core::{frame_jacobian, gravity, Data, Jacobian, Model, ReferenceFrame, Vector6};
use impedance_sim::env::Grasp;
use impedance_sim::{RobotOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

fn ik(model: &Model, target: &Isometry3<f64>) -> Vec<f64> {
    let mut data = Data::new(model);
    let solver = DlsIk {
        max_iterations: 2000,
        tolerance: 1e-10,
        ..DlsIk::default()
    };
    for seed in [
        [0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
        [0.5, -1.0, 1.2, -1.7, -1.57, 0.3],
        [-0.5, -1.4, 1.8, -2.0, 1.57, 0.0],
    ] {
        if let Ok(s) = solver.solve(model, &mut data, model.ee_frame(), target, &seed) {
            return s.q.as_slice()[..6].to_vec();
        }
    }
    panic!("no IK solution");
}

#[test]
fn two_arms_hold_the_object_and_carry_its_weight() {
    let xml = urdf("ur5.urdf");
    let model = Model::from_urdf_str(&xml, Some("ee")).unwrap();
    let object = Isometry3::translation(0.5, 0.0, 0.4);
    let bases = [
        Isometry3::translation(0.0, 0.45, 0.0),
        Isometry3::translation(0.0, -0.45, 0.0),
    ];
    // End effectors on the ±y faces, tool z pointing into the object.
    let r1 = Rotation3::from_matrix_unchecked(Matrix3::new(
        1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0,
    ));
    let r2 = Rotation3::from_matrix_unchecked(Matrix3::new(
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0,
    ));
    let ee = [
        Isometry3::from_parts(
            Translation3::new(0.5, 0.12, 0.4),
            UnitQuaternion::from_rotation_matrix(&r1),
        ),
        Isometry3::from_parts(
            Translation3::new(0.5, -0.12, 0.4),
            UnitQuaternion::from_rotation_matrix(&r2),
        ),
    ];
    let q: Vec<Vec<f64>> = (0..2)
        .map(|k| ik(&model, &(bases[k].inverse() * ee[k])))
        .collect();
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let arms: Vec<usize> = (0..2)
        .map(|k| {
            scene
                .add_robot(
                    &xml,
                    &RobotOptions {
                        base: bases[k],
                        q0: q[k].clone(),
                        ..Default::default()
                    },
                )
                .unwrap()
        })
        .collect();
    let (m, inertia) = (
        1.3792,
        Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123)),
    );
    let grasp = {
        let robots: Vec<(usize, &impedance_sim::SimRobot)> =
            arms.iter().map(|&i| (i, &scene.robots[i])).collect();
        Grasp::new(
            &mut scene.world,
            &robots,
            m,
            inertia,
            Vector3::new(0.24, 0.24, 0.45),
            object,
        )
        .unwrap()
    };
    scene.add(grasp);
    // Holding torques: gravity of the arm plus Jᵀ of each arm's share of the weight, shared
    // through the object point (W†).
    let sticks = [
        ee[0].translation.vector - object.translation.vector,
        ee[1].translation.vector - object.translation.vector,
    ];
    let share =
        grasp_inverse(&sticks[0], &sticks[1]) * Vector6::new(0.0, 0.0, m * 9.81, 0.0, 0.0, 0.0);
    let mut data = [Data::new(&model), Data::new(&model)];
    let mut sum_fz = 0.0;
    let mut h_e = Vector6::zeros();
    let n = 1000;
    for step in 0..n {
        for k in 0..2 {
            let (mut qs, mut qd) = (vec![0.0; 6], vec![0.0; 6]);
            scene.sense(arms[k], &mut qs, &mut qd);
            let g = gravity(&model, &mut data[k], &qs).unwrap().to_vec();
            let mut j = Jacobian::zeros();
            frame_jacobian(
                &model,
                &mut data[k],
                &qs,
                model.ee_frame(),
                ReferenceFrame::WorldAligned,
                &mut j,
            )
            .unwrap();
            // The arm's share, rotated into its base axes (bases are not rotated here).
            let w = share.fixed_rows::<6>(6 * k).into_owned();
            let tau: Vec<f64> = (0..6)
                .map(|i| g[i] + j.column(i).dot(&w) - 5.0 * qd[i])
                .collect();
            scene.set_torques(arms[k], &tau).unwrap();
        }
        scene.step();
        if step >= n - 200 {
            let (a, b) = (scene.wrist_wrench(arms[0]), scene.wrist_wrench(arms[1]));
            sum_fz += a.force.z + b.force.z;
            let d = impedance_core::control::grasp::decompose(
                &sticks[0],
                &sticks[1],
                &a.to_vector6(),
                &b.to_vector6(),
            );
            h_e += d.external / 200.0;
        }
    }
    let fz = sum_fz / 200.0;
    let weight = m * 9.81;
    assert!(
        (fz - weight).abs() < 0.01 * weight,
        "Σ F_z = {fz} N, weight {weight} N"
    );
    // The wrenches the arms exert on the object balance its weight about its centre too.
    assert!(
        (h_e - Vector6::new(0.0, 0.0, weight, 0.0, 0.0, 0.0)).amax() < 0.01 * weight,
        "h_e = {h_e}"
    );
    let drift = (scene.grasp().unwrap().pose(&scene.world).translation.vector
        - object.translation.vector)
        .norm();
    assert!(drift < 2e-3, "the object stays put: {drift} m");
}
