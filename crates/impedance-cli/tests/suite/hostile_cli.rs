//! The command line against odd arguments: a gain that would overflow every period, empty
//! and overlong output names, FIFOs, a key both swept and fixed, `describe --json`.

use std::path::PathBuf;
use std::process::{Command, Output};

fn impedance(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_impedance"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("impedance-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_gain_that_overflows_every_period_is_refused_before_the_run() {
    // It used to run, commanding the safe torque in every period, with no warning.
    let o = impedance(&[
        "run",
        "kinova-wall",
        "--duration",
        "0.1",
        "--set",
        "k_t=1e308",
    ]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("MAX_GAIN"), "{}", stderr(&o));
    let o = impedance(&[
        "run",
        "kinova-wall",
        "--duration",
        "0.1",
        "--set",
        "k_t=1e308",
        "--strict",
    ]);
    assert_ne!(o.status.code(), Some(0));
}

#[test]
fn empty_output_paths_are_refused_like_each_other() {
    for args in [
        &["run", "kinova-wall", "--duration", "0.01", "--out", ""][..],
        &["run", "kinova-wall", "--duration", "0.01", "--out-dir", ""][..],
        &[
            "sweep",
            "kinova-wall",
            "--grid",
            "k_t=100",
            "--duration",
            "0.01",
            "--log-dir",
            "",
        ][..],
    ] {
        let o = impedance(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("empty"), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_255_character_log_name_is_written() {
    let dir = scratch("long");
    let name = format!("{}.mcap", "k".repeat(250));
    assert_eq!(name.len(), 255);
    let out = dir.join(&name);
    let o = impedance(&[
        "run",
        "kinova-wall",
        "--duration",
        "0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.is_file());
    // No temporary file is left beside it.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_sweep_table_is_not_written_into_a_fifo() {
    let dir = scratch("fifo");
    let fifo = dir.join("table.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipping: mkfifo is not available");
        return;
    }
    let o = impedance(&[
        "sweep",
        "kinova-wall",
        "--grid",
        "k_t=100",
        "--duration",
        "0.01",
        "--out",
        fifo.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_key_both_swept_and_fixed_is_a_usage_error() {
    let o = impedance(&[
        "sweep",
        "kinova-wall",
        "--grid",
        "k_t=100,200",
        "--set",
        "k_t=300",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not both"), "{}", stderr(&o));
}

#[test]
fn describe_json_is_the_description_as_json() {
    let o = impedance(&["describe", "kinova-wall", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["name"], "kinova-wall");
    let params = v["params"].as_array().unwrap();
    assert!(params.iter().any(|p| p["key"] == "k_t"));
    // The text form lists the same keys.
    let text = impedance(&["describe", "kinova-wall"]);
    let text = String::from_utf8_lossy(&text.stdout);
    for p in params {
        assert!(text.contains(p["key"].as_str().unwrap()), "{p}");
    }
    let bad = impedance(&["describe", "kinova-wall", "--yaml"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn a_sweep_logs_only_the_topics_asked_for() {
    let dir = scratch("sweep-topics");
    let o = impedance(&[
        "sweep",
        "kinova-wall",
        "--grid",
        "k_t=100,200",
        "--duration",
        "0.02",
        "--log-dir",
        dir.to_str().unwrap(),
        "--topics",
        "/ee/pose",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for i in 0..2 {
        let log = dir.join(format!("run-{i}.mcap"));
        let topics: std::collections::BTreeSet<String> = impedance_sim::log::read_messages(&log)
            .unwrap()
            .into_iter()
            .map(|m| m.topic)
            .collect();
        assert!(!topics.is_empty());
        // `/diagnostics` is always logged (how the run ended).
        assert!(
            topics
                .iter()
                .all(|t| t.starts_with("/ee/pose") || t == "/diagnostics"),
            "{topics:?}"
        );
    }
    // A filter without logs to filter is a usage error, not silently dropped.
    let o = impedance(&[
        "sweep",
        "kinova-wall",
        "--grid",
        "k_t=100",
        "--topics",
        "/ee/pose",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}
