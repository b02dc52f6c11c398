//! `impedance sweep`: the command writes its table and refuses a bad grid.

#[test]
fn the_sweep_command_writes_its_csv() {
    let out = std::env::temp_dir().join(format!("impedance-sweep-{}.csv", std::process::id()));
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_impedance"))
        .args([
            "sweep",
            "kinova-wall",
            "--grid",
            "k_t=100,200",
            "--grid",
            "joint_damping=1,2,5",
        ])
        .args(["--duration", "0.5", "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(String::from_utf8_lossy(&r.stderr).contains("6 runs (6 ok, 0 failed)"));
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_impedance"))
        .args(["sweep", "kinova-wall", "--grid", "k_t=1:0:1"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}
