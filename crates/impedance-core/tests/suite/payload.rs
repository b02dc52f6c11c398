//! A payload set at run time against the same payload written into the URDF as a fixed link
//! (merged by the URDF loader, an independent path), and the firmware switch.
#![cfg(feature = "urdf")]

use impedance_core::model::{Payload, PayloadGravity};
use impedance_core::{crba, gravity, rnea, Data, Error, FrameId, Model};
use nalgebra::{Matrix3, Vector3};

const URDF: &str = include_str!("../../urdf/kinova_gen3.urdf");

/// Which error a bad payload must give.
type Expected = fn(&Error) -> bool;

fn payload() -> Payload {
    Payload {
        mass: 1.7,
        com: Vector3::new(0.012, -0.021, 0.085),
        inertia: Matrix3::new(
            0.004, 0.0002, -0.0001, 0.0002, 0.005, 0.0003, -0.0001, 0.0003, 0.003,
        ),
    }
}

/// The Gen3 with `p` as a fixed child link of the end-effector link.
fn with_payload_link(p: &Payload) -> Model {
    let bare = Model::from_urdf_str(URDF, None).unwrap();
    let ee = bare.frame(bare.ee_frame()).unwrap().name().to_string();
    let i = &p.inertia;
    let extra = format!(
        r#"<link name="payload_ref"><inertial><origin xyz="{} {} {}" rpy="0 0 0"/><mass value="{}"/><inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/></inertial></link>
<joint name="payload_fix" type="fixed"><parent link="{ee}"/><child link="payload_ref"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
</robot>"#,
        p.com.x,
        p.com.y,
        p.com.z,
        p.mass,
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)]
    );
    let xml = URDF.replacen("</robot>", &extra, 1);
    Model::from_urdf_str(&xml, Some(&ee)).unwrap()
}

fn configurations() -> Vec<([f64; 7], [f64; 7], [f64; 7])> {
    (0..6)
        .map(|k| {
            let s = k as f64;
            let f = |a: f64, b: f64| core::array::from_fn(|j| (a * (j as f64 + 1.0) + b * s).sin());
            (f(0.7, 1.3), f(1.1, 0.4), f(0.3, 2.1))
        })
        .collect()
}

fn close(a: &[f64], b: &[f64], what: &str) {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= 1e-12 * scale, "{what}[{i}]: {x} vs {y}");
    }
}

fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> Vec<f64> {
    crba(model, data, q).unwrap().iter().copied().collect()
}

#[test]
fn a_compensated_payload_is_the_payload_link_of_the_urdf() {
    let reference = with_payload_link(&payload());
    let mut model = Model::from_urdf_str(URDF, None).unwrap();
    model
        .set_payload(model.ee_frame(), &payload(), PayloadGravity::Compensated)
        .unwrap();
    let (mut d, mut dr) = (Data::new(&model), Data::new(&reference));
    for (q, qd, qdd) in configurations() {
        close(
            gravity(&model, &mut d, &q).unwrap(),
            gravity(&reference, &mut dr, &q).unwrap(),
            "g",
        );
        close(
            &mass_matrix(&model, &mut d, &q),
            &mass_matrix(&reference, &mut dr, &q),
            "M",
        );
        close(
            rnea(&model, &mut d, &q, &qd, &qdd).unwrap(),
            rnea(&reference, &mut dr, &q, &qd, &qdd).unwrap(),
            "rnea",
        );
    }
}

#[test]
fn a_firmware_payload_is_in_the_dynamics_but_not_in_gravity() {
    let reference = with_payload_link(&payload());
    let bare = Model::from_urdf_str(URDF, None).unwrap();
    let mut model = bare.clone();
    model
        .set_payload(model.ee_frame(), &payload(), PayloadGravity::Firmware)
        .unwrap();
    let (mut d, mut dr, mut db) = (Data::new(&model), Data::new(&reference), Data::new(&bare));
    for (q, _, _) in configurations() {
        assert_eq!(
            gravity(&model, &mut d, &q).unwrap(),
            gravity(&bare, &mut db, &q).unwrap(),
            "the payload's weight is the firmware's"
        );
        close(
            &mass_matrix(&model, &mut d, &q),
            &mass_matrix(&reference, &mut dr, &q),
            "M",
        );
    }
}

#[test]
fn setting_a_payload_keeps_the_data_valid_and_refreshes_its_cache() {
    let bare = Model::from_urdf_str(URDF, None).unwrap();
    let reference = with_payload_link(&payload());
    let mut model = bare.clone();
    let mut data = Data::new(&model);
    let (q, _, _) = configurations()[2];
    let m_bare = mass_matrix(&model, &mut data, &q);
    model
        .set_payload(model.ee_frame(), &payload(), PayloadGravity::Compensated)
        .unwrap();
    // Same q, same Data: the cached world inertias must not be reused.
    let m_payload = mass_matrix(&model, &mut data, &q);
    close(
        &m_payload,
        &mass_matrix(&reference, &mut Data::new(&reference), &q),
        "M after set_payload",
    );
    assert_ne!(m_bare, m_payload);
    model.clear_payload();
    assert_eq!(
        mass_matrix(&model, &mut data, &q),
        m_bare,
        "cleared: bitwise bare"
    );
    assert!(model.payload().is_none());
}

#[test]
fn a_second_payload_replaces_the_first() {
    let mut model = Model::from_urdf_str(URDF, None).unwrap();
    let ee = model.ee_frame();
    let light = Payload::point_mass(0.3, Vector3::new(0.0, 0.0, 0.05));
    model
        .set_payload(ee, &light, PayloadGravity::Compensated)
        .unwrap();
    model
        .set_payload(ee, &payload(), PayloadGravity::Compensated)
        .unwrap();
    let reference = with_payload_link(&payload());
    let (q, _, _) = configurations()[4];
    close(
        gravity(&model, &mut Data::new(&model), &q).unwrap(),
        gravity(&reference, &mut Data::new(&reference), &q).unwrap(),
        "g",
    );
    assert_eq!(model.payload().map(|p| p.1), Some(payload()));
}

#[test]
fn bad_payloads_are_typed_errors_and_leave_the_model_unchanged() {
    let bare = Model::from_urdf_str(URDF, None).unwrap();
    let mut model = bare.clone();
    let ee = model.ee_frame();
    let base = FrameId(0);
    let mut nan = payload();
    nan.com.x = f64::NAN;
    let mut heavy = payload();
    heavy.mass = 1e8;
    let mut asymmetric = payload();
    asymmetric.inertia[(0, 1)] = 0.5;
    let cases: [(FrameId, Payload, Expected); 5] = [
        (
            ee,
            Payload {
                mass: -1.0,
                ..payload()
            },
            |e| matches!(e, Error::NegativeMass { .. }),
        ),
        (ee, nan, |e| matches!(e, Error::NonFinite { .. })),
        (ee, heavy, |e| matches!(e, Error::OutOfRange { .. })),
        (ee, asymmetric, |e| {
            matches!(e, Error::InvalidInertia { .. })
        }),
        (base, payload(), |e| {
            matches!(e, Error::InvalidParameter { .. })
        }),
    ];
    for (frame, p, expected) in cases {
        let e = model
            .set_payload(frame, &p, PayloadGravity::Compensated)
            .unwrap_err();
        assert!(expected(&e), "{p:?} on {frame:?}: {e}");
        assert!(model.payload().is_none());
    }
    let e = model
        .set_payload(FrameId(10_000), &payload(), PayloadGravity::Compensated)
        .unwrap_err();
    assert!(matches!(e, Error::InvalidIndex { .. }), "{e}");
    let (q, _, _) = configurations()[1];
    assert_eq!(
        gravity(&model, &mut Data::new(&model), &q).unwrap(),
        gravity(&bare, &mut Data::new(&bare), &q).unwrap()
    );
}
