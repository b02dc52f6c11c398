//! Every algorithm of impedance-core against Pinocchio 4.1 reference values
//! (`../shared/reference/*.json`) on our own URDF files, ≤ 1e-9.
//!
//! Agreement here also proves our urdf/ files carry the manufacturers' numbers. Skips with a
//! message where the reference folder is absent (users' clones).

use impedance_core::{
    coriolis, coriolis_matrix, crba, forward_kinematics, frame_jacobian,
    frame_jacobian_dot_times_v, gravity, operational_space_inertia, rnea, Data, Jacobian, Model,
    ReferenceFrame,
};
use impedance_tests::{assert_close, load_reference, mat_of, urdf, vec_of};

/// Our URDF for a reference robot, and reference link name → our frame name.
fn setup(robot: &str) -> (&'static str, &'static [(&'static str, &'static str)]) {
    match robot {
        "gen3" => (
            "kinova_gen3.urdf",
            &[
                ("base_link", "base"),
                ("shoulder_link", "link_1"),
                ("half_arm_1_link", "link_2"),
                ("half_arm_2_link", "link_3"),
                ("forearm_link", "link_4"),
                ("spherical_wrist_1_link", "link_5"),
                ("spherical_wrist_2_link", "link_6"),
                ("bracelet_link", "link_7"),
                ("end_effector_link", "ee"),
            ],
        ),
        "ur5" => (
            "ur5.urdf",
            &[
                ("world", "base"),
                ("base_link", "base"),
                ("shoulder_link", "link_1"),
                ("upper_arm_link", "link_2"),
                ("forearm_link", "link_3"),
                ("wrist_1_link", "link_4"),
                ("wrist_2_link", "link_5"),
                ("wrist_3_link", "link_6"),
                ("ee_link", "flange"),
                ("tool0", "ee"),
            ],
        ),
        "iiwa14" => (
            "kuka_iiwa14.urdf",
            &[
                ("base", "base"),
                ("iiwa_link_0", "base"),
                ("iiwa_link_1", "link_1"),
                ("iiwa_link_2", "link_2"),
                ("iiwa_link_3", "link_3"),
                ("iiwa_link_4", "link_4"),
                ("iiwa_link_5", "link_5"),
                ("iiwa_link_6", "link_6"),
                ("iiwa_link_7", "link_7"),
                ("iiwa_link_ee", "ee"),
                ("iiwa_link_ee_kuka", "ee_kuka"),
            ],
        ),
        "panda" => (
            "franka_panda.urdf",
            &[
                ("panda_link0", "base"),
                ("panda_link1", "link_1"),
                ("panda_link2", "link_2"),
                ("panda_link3", "link_3"),
                ("panda_link4", "link_4"),
                ("panda_link5", "link_5"),
                ("panda_link6", "link_6"),
                ("panda_link7", "link_7"),
                ("panda_link8", "flange"),
                ("panda_hand", "hand"),
                ("panda_leftfinger", "finger_left"),
                ("panda_rightfinger", "finger_right"),
                ("panda_hand_tcp", "ee"),
            ],
        ),
        _ => unreachable!(),
    }
}

fn flat(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

fn pose_rows(x: &nalgebra::Isometry3<f64>) -> Vec<f64> {
    let m = x.to_homogeneous();
    (0..4)
        .flat_map(|r| (0..4).map(move |c| m[(r, c)]))
        .collect()
}

fn jac_rows(j: &Jacobian, nv: usize) -> Vec<f64> {
    (0..6)
        .flat_map(|r| (0..nv).map(move |c| j[(r, c)]))
        .collect()
}

const TOL: f64 = 1e-9;

fn check_robot(robot: &str) {
    let Some(r) = load_reference(robot) else {
        return;
    };
    let (file, links) = setup(robot);
    let model = Model::from_urdf_file(urdf(file), Some("ee")).expect("our URDF loads");
    let nv = model.nv();
    // The reference has no rotor inertia; our files carry armature for simulation.
    assert!(
        model.armature().iter().any(|a| *a > 0.0),
        "{robot}: our URDF declares armature"
    );
    let model = model.with_armature(&vec![0.0; nv]).unwrap();
    assert_eq!(nv as u64, r["nv"].as_u64().unwrap());
    let ref_names: Vec<String> = r["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().into())
        .collect();
    assert_eq!(ref_names.len(), nv);
    for (i, j) in model.joints().iter().enumerate() {
        let rj = &r["joints"][i];
        let eff = rj["effort_limit"].as_f64().unwrap();
        assert_eq!(j.limits().effort, eff, "{robot} joint {i} effort");
        let vel = rj["velocity_limit"].as_f64().unwrap();
        assert!(
            (j.limits().velocity - vel).abs() < 1e-12,
            "{robot} joint {i} velocity"
        );
        match rj["lower"].as_f64() {
            Some(lo) => assert!((j.limits().lower - lo).abs() < 1e-12),
            None => assert!(j.limits().lower.is_infinite()),
        }
    }
    assert!(
        (model.total_mass() - r["total_mass_moving"].as_f64().unwrap()).abs() < 1e-12,
        "{robot} mass"
    );
    let ee = model.frame_id("ee").unwrap();
    let mut data = Data::new(&model);
    for case in r["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let what = |q: &str| format!("{robot}/{name}: {q}");
        let q = vec_of(&case["q"]);
        let qd = vec_of(&case["qd"]);
        let qdd = vec_of(&case["qdd"]);
        forward_kinematics(&model, &mut data, &q).unwrap();
        assert_close(
            &what("ee_pose"),
            &pose_rows(&data.frame_pose(ee).unwrap()),
            &flat(&mat_of(&case["ee_pose"])),
            TOL,
        );
        for (rn, ours) in links {
            let Some(refpose) = case["link_poses"].get(*rn) else {
                continue;
            };
            let id = model.frame_id(ours).unwrap();
            assert_close(
                &what(&format!("pose of {rn}")),
                &pose_rows(&data.frame_pose(id).unwrap()),
                &flat(&mat_of(refpose)),
                TOL,
            );
        }
        let mut j = Jacobian::zeros();
        frame_jacobian(
            &model,
            &mut data,
            &q,
            ee,
            ReferenceFrame::WorldAligned,
            &mut j,
        )
        .unwrap();
        assert_close(
            &what("J_lwa"),
            &jac_rows(&j, nv),
            &flat(&mat_of(&case["J_lwa"])),
            TOL,
        );
        frame_jacobian(&model, &mut data, &q, ee, ReferenceFrame::Local, &mut j).unwrap();
        assert_close(
            &what("J_local"),
            &jac_rows(&j, nv),
            &flat(&mat_of(&case["J_local"])),
            TOL,
        );
        let djqd = frame_jacobian_dot_times_v(
            &model,
            &mut data,
            &q,
            &qd,
            ee,
            ReferenceFrame::WorldAligned,
        )
        .unwrap();
        assert_close(
            &what("dJ_lwa qd"),
            djqd.as_slice(),
            &vec_of(&case["dJ_lwa_qd"]),
            TOL,
        );
        assert_close(
            &what("g"),
            gravity(&model, &mut data, &q).unwrap(),
            &vec_of(&case["gravity_torque"]),
            TOL,
        );
        let m: Vec<f64> = {
            let m = crba(&model, &mut data, &q).unwrap();
            (0..nv)
                .flat_map(|r| (0..nv).map(move |c| (r, c)))
                .map(|(r, c)| m[(r, c)])
                .collect()
        };
        assert_close(&what("M"), &m, &flat(&mat_of(&case["mass_matrix"])), TOL);
        assert_close(
            &what("rnea"),
            rnea(&model, &mut data, &q, &qd, &qdd).unwrap(),
            &vec_of(&case["rnea_tau"]),
            TOL,
        );
        assert_close(
            &what("C qd"),
            coriolis(&model, &mut data, &q, &qd).unwrap(),
            &vec_of(&case["coriolis_vector"]),
            TOL,
        );
        let c: Vec<f64> = {
            let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap();
            (0..nv)
                .flat_map(|r| (0..nv).map(move |k| (r, k)))
                .map(|(r, k)| c[(r, k)])
                .collect()
        };
        assert_close(
            &what("C"),
            &c,
            &flat(&mat_of(&case["coriolis_matrix"])),
            TOL,
        );
        if let Some(lam) = case["op_space_inertia_lwa"].as_array() {
            let rows: Vec<Vec<f64>> = lam.iter().map(vec_of).collect();
            let reference = flat(&rows);
            let scale = reference.iter().fold(1.0f64, |a, b| a.max(b.abs()));
            let l =
                operational_space_inertia(&model, &mut data, &q, ee, ReferenceFrame::WorldAligned)
                    .unwrap();
            let ours: Vec<f64> = (0..6)
                .flat_map(|r| (0..6).map(move |c| (r, c)))
                .map(|(r, c)| l[(r, c)])
                .collect();
            assert_close(&what("Lambda"), &ours, &reference, TOL * scale);
        }
    }
}

#[test]
fn gen3_matches_pinocchio() {
    check_robot("gen3");
}

#[test]
fn ur5_matches_pinocchio() {
    check_robot("ur5");
}

#[test]
fn iiwa14_matches_pinocchio() {
    check_robot("iiwa14");
}

#[test]
fn panda_matches_pinocchio() {
    check_robot("panda");
}
