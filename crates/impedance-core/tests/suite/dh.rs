//! The 3-DOF arm of paper S2 from its modified-DH table (Table 1) against the paper's closed
//! form (eq. 7) and, with feature `urdf`, against our `urdf/beyhan_3dof.urdf`.

use core::f64::consts::FRAC_PI_2;
use impedance_core::model::{DhJoint, DhRow, Inertia};
use impedance_core::random::SplitMix64;
use impedance_core::{forward_kinematics, Data, Model};
use nalgebra::{Matrix3, Matrix4, Vector3};

const L1: f64 = 0.20;
const L2: f64 = 0.30;
const L3: f64 = 0.30;

/// Table 1: rows (α_{i−1}, a_{i−1}, d_i, θ_i).
fn table() -> [DhRow; 4] {
    [
        DhRow {
            alpha: 0.0,
            a: 0.0,
            d: L1,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: FRAC_PI_2,
            a: 0.0,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: 0.0,
            a: L2,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: 0.0,
            a: L3,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Fixed,
        },
    ]
}

/// The link inertias of urdf/beyhan_3dof.urdf (same frames as the DH table).
fn inertias() -> [Inertia; 3] {
    let d = |a: f64, b: f64, c: f64| Matrix3::from_diagonal(&Vector3::new(a, b, c));
    [
        Inertia::new(0.30, Vector3::new(0.0, 0.0, -0.03), d(4e-4, 4e-4, 3e-4)).unwrap(),
        Inertia::new(
            0.40,
            Vector3::new(0.15, 0.0, 0.0),
            d(8e-5, 3.04e-3, 3.04e-3),
        )
        .unwrap(),
        Inertia::new(0.35, Vector3::new(0.17, 0.0, 0.0), d(7e-5, 2.7e-3, 2.7e-3)).unwrap(),
    ]
}

/// Paper S2 eq. (7).
fn eq7(t1: f64, t2: f64, t3: f64) -> Matrix4<f64> {
    let (c1, s1) = (t1.cos(), t1.sin());
    let (c2, s2) = (t2.cos(), t2.sin());
    let (c23, s23) = ((t2 + t3).cos(), (t2 + t3).sin());
    let r = L2 * c2 + L3 * c23;
    Matrix4::new(
        c1 * c23,
        -c1 * s23,
        s1,
        c1 * r,
        s1 * c23,
        -s1 * s23,
        -c1,
        s1 * r,
        s23,
        c23,
        0.0,
        L1 + L2 * s2 + L3 * s23,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

#[test]
fn dh_model_matches_closed_form() {
    let model = Model::from_modified_dh("beyhan_3dof", &table(), &inertias()).unwrap();
    assert_eq!(model.nv(), 3);
    let ee = model.ee_frame();
    assert_eq!(model.frame(ee).unwrap().name(), "frame_4");
    let mut data = Data::new(&model);
    let mut r = SplitMix64::new(5);
    for _ in 0..50 {
        let q = [r.range(-3.0, 3.0), r.range(-3.0, 3.0), r.range(-3.0, 3.0)];
        forward_kinematics(&model, &mut data, &q).unwrap();
        let x = data.frame_pose(ee).unwrap().to_homogeneous();
        assert!((x - eq7(q[0], q[1], q[2])).amax() < 1e-14, "{q:?}");
    }
}

#[cfg(feature = "urdf")]
#[test]
fn dh_model_equals_urdf_model() {
    use impedance_core::{crba, gravity};
    // The URDF declares 0.005 kg·m² of armature per joint.
    let dh = Model::from_modified_dh("beyhan_3dof", &table(), &inertias())
        .unwrap()
        .with_armature(&[0.005; 3])
        .unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/beyhan_3dof.urdf");
    let urdf = Model::from_urdf_file(path, Some("ee")).unwrap();
    let (mut d1, mut d2) = (Data::new(&dh), Data::new(&urdf));
    let mut r = SplitMix64::new(9);
    for _ in 0..20 {
        let q = [r.range(-3.0, 3.0), r.range(-0.5, 3.0), r.range(-2.8, 2.8)];
        forward_kinematics(&dh, &mut d1, &q).unwrap();
        forward_kinematics(&urdf, &mut d2, &q).unwrap();
        let a = d1.frame_pose(dh.ee_frame()).unwrap().to_homogeneous();
        let b = d2.frame_pose(urdf.ee_frame()).unwrap().to_homogeneous();
        assert!((a - b).amax() < 1e-15);
        let g1 = gravity(&dh, &mut d1, &q).unwrap().to_vec();
        let g2 = gravity(&urdf, &mut d2, &q).unwrap().to_vec();
        assert!(g1.iter().zip(&g2).all(|(x, y)| (x - y).abs() < 1e-14));
        let m1 = crba(&dh, &mut d1, &q).unwrap().into_owned();
        let m2 = crba(&urdf, &mut d2, &q).unwrap().into_owned();
        assert!((m1 - m2).amax() < 1e-14);
    }
    // The home pose of paper S2: the tip near x = 0.34 m, z = 0.44 m is reachable.
    assert!((0.34f64.powi(2) + (0.44 - L1).powi(2)).sqrt() < L2 + L3);
}
