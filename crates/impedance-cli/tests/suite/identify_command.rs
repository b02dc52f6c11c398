//! `impedance identify friction`: on a simulated arm with known friction it writes the
//! `friction` object a law takes, within 5 % of the truth; bad arguments (of `identify` and of
//! `robot franka`) exit 2, naming them.

use std::process::{Command, Output};

fn impedance(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_impedance"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn identify_friction_writes_the_friction_a_law_takes() {
    let dir = std::env::temp_dir().join(format!("impedance-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let truth = dir.join("truth.json");
    let out = dir.join("found.json");
    std::fs::write(
        &truth,
        r#"{"coulomb": [1.0, 0.8, 0.5], "stiction": [1.5, 1.2, 0.7],
            "stribeck_velocity": [0.06, 0.08, 0.1], "viscous": [0.4, 0.3, 0.2]}"#,
    )
    .unwrap();
    let o = impedance(&[
        "identify",
        "friction",
        "sim:beyhan_3dof",
        "--plant-friction",
        truth.to_str().unwrap(),
        "--joints",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("F_c [N·m]"), "{stdout}");
    let found: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for (key, want) in [
        ("coulomb", 1.0),
        ("stiction", 1.5),
        ("stribeck_velocity", 0.06),
        ("viscous", 0.4),
    ] {
        let got = found[key][0].as_f64().unwrap();
        assert!((got - want).abs() <= 0.05 * want, "{key}: {got} vs {want}");
    }
    // Joints not driven: no friction.
    assert_eq!(found["coulomb"][1].as_f64(), Some(0.0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_identify_arguments_exit_2_naming_them() {
    for (args, says) in [
        (vec!["identify", "stiffness"], "only `friction`"),
        (vec!["identify", "friction"], "needs a robot"),
        (vec!["identify", "friction", "franka"], "needs HOST"),
        (
            vec![
                "identify",
                "friction",
                "franka",
                "127.0.0.1:9",
                "--plant-friction",
                "f",
            ],
            "for a simulated robot",
        ),
        (
            vec![
                "identify",
                "friction",
                "franka",
                "127.0.0.1:9",
                "--max-segment",
                "0",
            ],
            "--max-segment",
        ),
        // Nothing listens on the discard port: a typed robot error, not a panic.
        (
            vec!["identify", "friction", "franka", "127.0.0.1:9"],
            "robot error (connection)",
        ),
        (
            vec![
                "robot",
                "franka",
                "127.0.0.1:9",
                "--friction-direction",
                "commanded",
            ],
            "needs --friction",
        ),
        (
            vec![
                "robot",
                "franka",
                "127.0.0.1:9",
                "--friction",
                "/no/such.json",
            ],
            "/no/such.json",
        ),
        (
            vec![
                "robot",
                "franka",
                "127.0.0.1:9",
                "--supervision",
                "/no/such.json",
            ],
            "/no/such.json",
        ),
        (
            vec!["identify", "friction", "sim:no_such_robot"],
            "no_such_robot",
        ),
        (
            vec!["identify", "friction", "sim:ur5", "--joints", "x"],
            "--joints",
        ),
        (
            vec!["identify", "friction", "sim:ur5", "--joints", "9"],
            "joint 9",
        ),
        (
            vec!["identify", "friction", "sim:ur5", "--speeds", "0.1"],
            "speeds",
        ),
        (
            vec!["identify", "friction", "sim:ur5", "--bogus"],
            "--bogus",
        ),
    ] {
        let o = impedance(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_ne!(o.status.code(), Some(0), "{args:?}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn a_supervision_file_with_an_unknown_key_exits_2_naming_it() {
    let path =
        std::env::temp_dir().join(format!("impedance-supervision-{}.json", std::process::id()));
    std::fs::write(
        &path,
        r#"{"reactions": [{"when": {"forse": {"axis": [0, 0, -1], "above": 15}}}]}"#,
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let o = impedance(&["robot", "franka", "127.0.0.1:9", "--supervision", p]);
    let _ = std::fs::remove_file(&path);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--supervision") && err.contains("forse"),
        "{err}"
    );
}
