//! Hostile URDF input and extreme numbers: every case is a typed error, never a panic, a stack
//! overflow, an unbounded read or a NaN result.
#![cfg(feature = "urdf")]

use impedance_core::model::{MAX_URDF_BYTES, MAX_URDF_DEPTH};
use impedance_core::{coriolis, forward_dynamics, gravity, rnea, Data, Error, Model, MAX_NV};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn chain(n: usize, limit: &str, origin: &str, inertial: &str) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"t\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        s += &format!("<link name=\"l{i}\">{inertial}</link>\n");
        s += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>{origin}<axis xyz=\"0 1 0\"/>{limit}</joint>\n",
            i - 1
        );
    }
    s + "</robot>\n"
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#;
const ORIGIN: &str = r#"<origin xyz="0 0 0.1" rpy="0 0 0"/>"#;

#[test]
fn deep_nesting_is_refused_before_parsing_even_on_a_small_stack() {
    let n = 12_000;
    let xml = format!(
        "<robot name=\"t\"><link name=\"a\">{}{}</link></robot>",
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    // A 1 MiB stack (half a test thread's): a recursive parser overflows it long before 12,000
    // levels; the depth scan is a loop.
    let e = std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(move || Model::from_urdf_str(&xml, None).unwrap_err())
        .unwrap()
        .join()
        .unwrap();
    assert!(matches!(e, Error::UrdfTooLarge { .. }), "{e}");
    assert!(e.to_string().contains(&MAX_URDF_DEPTH.to_string()), "{e}");
    // Just inside the limit is parsed (and fails for what it is, not for its depth).
    let ok = format!(
        "<robot name=\"t\"><link name=\"a\">{}{}</link></robot>",
        "<x>".repeat(MAX_URDF_DEPTH - 3),
        "</x>".repeat(MAX_URDF_DEPTH - 3)
    );
    let r = Model::from_urdf_str(&ok, None);
    assert!(!matches!(r, Err(Error::UrdfTooLarge { .. })), "{r:?}");
}

#[test]
fn special_files_and_directories_are_refused_without_reading() {
    for (path, kind) in [("/dev/zero", "device"), ("/tmp", "directory")] {
        let e = Model::from_urdf_file(path, None).unwrap_err();
        assert!(matches!(e, Error::NotAFile { .. }), "{path}: {e}");
        assert!(e.to_string().contains(kind), "{e}");
    }
}

#[test]
fn oversized_files_and_strings_are_refused() {
    let dir = std::env::temp_dir().join(format!("impedance-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.urdf");
    let big = format!(
        "<robot name=\"t\">{}</robot>",
        " ".repeat(MAX_URDF_BYTES + 1)
    );
    std::fs::write(&path, &big).unwrap();
    let e = Model::from_urdf_file(&path, None).unwrap_err();
    assert!(matches!(e, Error::UrdfTooLarge { .. }), "{e}");
    let e = Model::from_urdf_str(&big, None).unwrap_err();
    assert!(matches!(e, Error::UrdfTooLarge { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn negative_or_nan_effort_and_velocity_are_errors_not_missing_limits() {
    for limit in [
        r#"<limit lower="-1" upper="1" effort="-10" velocity="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="nan" velocity="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="-inf" velocity="1"/>"#,
        r#"<limit lower="-1" upper="1" effort="10" velocity="-1"/>"#,
        r#"<limit lower="-1" upper="1" effort="10" velocity="NaN"/>"#,
        r#"<limit lower="nan" upper="1" effort="10" velocity="1"/>"#,
    ] {
        let e = Model::from_urdf_str(&chain(1, limit, ORIGIN, INERTIAL), None).unwrap_err();
        assert!(
            matches!(e, Error::InvalidLimits { joint } if joint == "j1"),
            "{limit}: {e}"
        );
    }
    // Zero and +inf still mean "no limit"; a positive limit is kept.
    for (limit, effort) in [
        (
            r#"<limit lower="-1" upper="1" effort="0" velocity="0"/>"#,
            f64::INFINITY,
        ),
        (
            r#"<limit lower="-1" upper="1" effort="inf" velocity="1"/>"#,
            f64::INFINITY,
        ),
        (LIMIT, 10.0),
    ] {
        let m = Model::from_urdf_str(&chain(1, limit, ORIGIN, INERTIAL), None).unwrap();
        assert_eq!(m.joints()[0].limits().effort, effort, "{limit}");
    }
}

#[test]
fn extreme_numbers_are_refused_at_load() {
    let huge_origin = r#"<origin xyz="0 0 1e308" rpy="0 0 0"/>"#;
    let huge_mass = INERTIAL.replace(r#"value="1""#, r#"value="1e308""#);
    let huge_com = INERTIAL.replace(r#"xyz="0 0 0.1""#, r#"xyz="1e308 0 0""#);
    let huge_inertia = INERTIAL
        .replace(r#"izz="0.01""#, r#"izz="1e300""#)
        .replace(r#"ixx="0.01""#, r#"ixx="1e300""#)
        .replace(r#"iyy="0.01""#, r#"iyy="1e300""#);
    for xml in [
        chain(2, LIMIT, huge_origin, INERTIAL),
        chain(2, LIMIT, ORIGIN, &huge_mass),
        chain(2, LIMIT, ORIGIN, &huge_com),
        chain(2, LIMIT, ORIGIN, &huge_inertia),
    ] {
        let e = Model::from_urdf_str(&xml, None).unwrap_err();
        assert!(matches!(e, Error::OutOfRange { .. }), "{e}");
    }
}

#[test]
fn overflowing_states_are_errors_not_nan() {
    let m = Model::from_urdf_str(&chain(3, LIMIT, ORIGIN, INERTIAL), None).unwrap();
    let mut d = Data::new(&m);
    let q = [0.1, 0.2, 0.3];
    let e = coriolis(&m, &mut d, &q, &[1e300; 3]).unwrap_err();
    assert!(matches!(e, Error::Overflow { .. }), "{e}");
    let e = rnea(&m, &mut d, &q, &[1e300; 3], &[0.0; 3]).unwrap_err();
    assert!(matches!(e, Error::Overflow { .. }), "{e}");
    let e = forward_dynamics(&m, &mut d, &q, &[0.0; 3], &[1e308, -1e308, 1e308]).unwrap_err();
    assert!(matches!(e, Error::Overflow { .. }), "{e}");
    // The same Data still gives finite results afterwards.
    let g = gravity(&m, &mut d, &q).unwrap().to_vec();
    assert!(g.iter().all(|x| x.is_finite()));
}

#[test]
fn duplicate_link_names_are_named_as_such() {
    let xml = chain(2, LIMIT, ORIGIN, INERTIAL).replace("<link name=\"l2\">", "<link name=\"l1\">");
    let e = Model::from_urdf_str(&xml, None).unwrap_err();
    assert!(
        matches!(e, Error::DuplicateName { name } if name == "l1"),
        "{e}"
    );
}

#[test]
fn capacity_holds_models_of_64_joints_and_refuses_more() {
    const { assert!(MAX_NV >= 64) };
    let m = Model::from_urdf_str(&chain(MAX_NV, LIMIT, ORIGIN, INERTIAL), None).unwrap();
    assert_eq!(m.nv(), MAX_NV);
    let mut d = Data::new(&m);
    let q = vec![0.01; MAX_NV];
    assert!(gravity(&m, &mut d, &q)
        .unwrap()
        .iter()
        .all(|x| x.is_finite()));
    let e = Model::from_urdf_str(&chain(MAX_NV + 1, LIMIT, ORIGIN, INERTIAL), None).unwrap_err();
    assert!(matches!(e, Error::CapacityExceeded { .. }), "{e}");
}
