//! One test per URDF error variant, and tolerance of what real URDFs contain.
#![cfg(feature = "urdf")]

use impedance_core::{Error, Model};

fn wrap(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"t\">\n{body}\n</robot>")
}

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn two_links(joint_type: &str, child_inertial: &str) -> String {
    wrap(&format!(
        r#"<link name="a">{INERTIAL}</link>
<link name="b">{child_inertial}</link>
<joint name="j" type="{joint_type}"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>"#
    ))
}

#[test]
fn missing_file() {
    let e = Model::from_urdf_file("/nonexistent/robot.urdf", None).unwrap_err();
    assert!(matches!(e, Error::FileNotFound { .. }), "{e}");
    assert!(e.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn malformed_xml() {
    let e = Model::from_urdf_str("<robot name=\"t\"><link name=\"a\"></robot>", None).unwrap_err();
    assert!(matches!(e, Error::UrdfParse { .. }), "{e}");
    let e = Model::from_urdf_str("not xml at all <<<", None).unwrap_err();
    assert!(matches!(e, Error::UrdfParse { .. }), "{e}");
}

#[test]
fn floating_and_planar_joints() {
    for (t, kind) in [
        ("floating", "floating"),
        ("planar", "planar"),
        ("spherical", "spherical"),
    ] {
        let e = Model::from_urdf_str(&two_links(t, INERTIAL), None).unwrap_err();
        assert_eq!(
            e,
            Error::UnsupportedJoint {
                joint: impedance_core::Name::new("j").unwrap(),
                kind
            }
        );
    }
}

#[test]
fn moving_link_without_inertial() {
    let e = Model::from_urdf_str(&two_links("revolute", ""), None).unwrap_err();
    assert!(
        matches!(e, Error::MissingInertial { link } if link == "b"),
        "{e}"
    );
    // A fixed child without inertial is fine (a frame).
    assert!(Model::from_urdf_str(
        &wrap(&format!(r#"<link name="a">{INERTIAL}</link><link name="b"/><link name="c">{INERTIAL}</link>
<joint name="j" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="f" type="fixed"><parent link="c"/><child link="b"/></joint>"#)),
        None
    )
    .is_ok());
}

#[test]
fn negative_mass() {
    let bad = r#"<inertial><mass value="-1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    let e = Model::from_urdf_str(&two_links("revolute", bad), None).unwrap_err();
    assert!(
        matches!(e, Error::NegativeMass { link, mass } if link == "b" && mass == -1.0),
        "{e}"
    );
}

#[test]
fn non_positive_definite_inertia() {
    // A negative principal moment.
    let bad = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="-0.01" iyz="0" izz="0.01"/></inertial>"#;
    let e = Model::from_urdf_str(&two_links("revolute", bad), None).unwrap_err();
    assert!(
        matches!(e, Error::InvalidInertia { link, .. } if link == "b"),
        "{e}"
    );
    // Positive moments that no body can have (1 + 1 < 3).
    let bad = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03"/></inertial>"#;
    let e = Model::from_urdf_str(&two_links("revolute", bad), None).unwrap_err();
    assert!(
        matches!(e, Error::InvalidInertia { reason, .. } if reason.contains("triangle")),
        "{e}"
    );
    // Off-diagonal terms making the tensor indefinite.
    let bad = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0.05" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    assert!(matches!(
        Model::from_urdf_str(&two_links("revolute", bad), None),
        Err(Error::InvalidInertia { .. })
    ));
}

#[test]
fn kinematic_loops() {
    // Link c with two parents.
    let xml = wrap(&format!(
        r#"<link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link><link name="c">{INERTIAL}</link>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j3" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    ));
    assert!(
        matches!(Model::from_urdf_str(&xml, None), Err(Error::KinematicLoop { link }) if link == "c")
    );
    // A cycle b -> c -> b beside a root a (every link has one parent except a).
    let xml = wrap(&format!(
        r#"<link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link><link name="c">{INERTIAL}</link>
<joint name="j1" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    ));
    assert!(matches!(
        Model::from_urdf_str(&xml, None),
        Err(Error::KinematicLoop { .. })
    ));
}

#[test]
fn unknown_frame_and_link() {
    let e = Model::from_urdf_str(&two_links("revolute", INERTIAL), Some("tool")).unwrap_err();
    assert!(
        matches!(e, Error::UnknownFrame { name } if name == "tool"),
        "{e}"
    );
    let xml = wrap(&format!(
        r#"<link name="a">{INERTIAL}</link>
<joint name="j" type="revolute"><parent link="a"/><child link="ghost"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    ));
    assert!(
        matches!(Model::from_urdf_str(&xml, None), Err(Error::UnknownLink { name }) if name == "ghost")
    );
}

#[test]
fn two_roots_and_no_links() {
    let xml = wrap(&format!(
        r#"<link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link>"#
    ));
    assert!(matches!(
        Model::from_urdf_str(&xml, None),
        Err(Error::InvalidTree { .. })
    ));
    assert!(matches!(
        Model::from_urdf_str(&wrap(""), None),
        Err(Error::InvalidTree { .. })
    ));
}

#[test]
fn inertial_rpy_is_applied_and_unknown_tags_are_skipped() {
    // A thin rod along x, declared along z and rotated by rpy = (0, π/2, 0).
    let xml = wrap(&format!(
        r#"<material name="Grey"><color rgba="0.5 0.5 0.5 1"/></material>
<link name="a">{INERTIAL}</link>
<link name="b"><inertial><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><mass value="2"/>
  <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/></inertial>
  <gazebo><mu>1</mu></gazebo></link>
<joint name="j" type="continuous" xmlns:drake="http://drake.mit.edu"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
  <limit effort="10" velocity="2" drake:acceleration="3"/><dynamics damping="0.5" friction="0.1" armature="0.02" K="7000"/></joint>
<frame link="b" name="extra" xyz="0 0 0"/>"#
    ));
    let m = Model::from_urdf_str(&xml, None).unwrap();
    let j = &m.joints()[0];
    let i = j.inertia().rotational;
    // R_y(π/2) maps z to x: the small moment now lies on x.
    assert!(
        (i[(0, 0)] - 0.001).abs() < 1e-12 && (i[(2, 2)] - 0.02).abs() < 1e-12,
        "{i}"
    );
    assert_eq!(j.limits().lower, f64::NEG_INFINITY);
    assert_eq!(j.limits().effort, 10.0);
    assert_eq!((j.damping(), j.friction(), j.armature()), (0.5, 0.1, 0.02));
}
