//! A real loop's guarantees: torn and concurrent logs, bounded work, interruption, and runs
//! that would step nothing.

use impedance_sim::log::{read_log, read_messages, McapLog};
use impedance_sim::runner::Poll;
use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::{Scene, SceneConfig, SimError};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("impedance-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn write_log(path: &PathBuf, n: usize) {
    let mut log = McapLog::create(path).unwrap();
    for i in 0..n {
        let msg = serde_json::json!({ "i": i, "pad": "x".repeat(200) });
        log.write("/t", "T", "{}", i as f64 * 1e-3, &msg).unwrap();
    }
    log.finish().unwrap();
}

#[test]
fn a_truncated_log_gives_every_complete_chunk_and_says_so() {
    let path = tmp("torn.mcap");
    // ≈ 230 B per message: 20,000 messages fill four 1 MiB chunks and part of a fifth.
    write_log(&path, 20_000);
    let full = std::fs::read(&path).unwrap();
    assert_eq!(read_messages(&path).unwrap().len(), 20_000);
    let torn = tmp("torn-cut.mcap");
    // Cut inside the last chunk, as a SIGKILL does (the footer and summary are missing).
    std::fs::write(&torn, &full[..full.len() * 9 / 10]).unwrap();
    let contents = read_log(&torn).unwrap();
    let n = contents.messages.len();
    assert!(n >= 4 * 4000, "recovered only {n}");
    assert!(n < 20_000);
    for (k, m) in contents.messages.iter().enumerate() {
        assert_eq!(
            m.data["i"], k,
            "messages are recovered in order, none skipped"
        );
    }
    let note = contents.recovery_note().unwrap();
    assert!(note.contains(&format!("recovered {n} messages")), "{note}");
    assert!(
        read_messages(&torn).is_err(),
        "the strict reader refuses it"
    );
}

#[test]
fn a_log_appears_only_when_finished_and_concurrent_writers_do_not_tear_it() {
    let path = tmp("shared.mcap");
    let mut a = McapLog::create(&path).unwrap();
    let mut b = McapLog::create(&path).unwrap();
    for i in 0..3000 {
        a.write("/a", "T", "{}", i as f64, &serde_json::json!({ "i": i }))
            .unwrap();
        b.write("/b", "T", "{}", i as f64, &serde_json::json!({ "i": i }))
            .unwrap();
    }
    assert!(
        !path.exists(),
        "nothing at the path before a log is finished"
    );
    a.finish().unwrap();
    let first = read_messages(&path).unwrap();
    assert!(first.iter().all(|m| m.topic == "/a") && first.len() == 3000);
    b.finish().unwrap();
    let second = read_messages(&path).unwrap();
    assert!(second.iter().all(|m| m.topic == "/b") && second.len() == 3000);
    let leftovers = std::fs::read_dir(path.parent().unwrap())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("shared.mcap.partial")
        })
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn a_log_never_replaces_a_device() {
    let e = McapLog::create("/dev/null").unwrap_err();
    assert!(e.to_string().contains("not a regular file"), "{e}");
}

#[test]
fn timing_and_solver_settings_are_bounded() {
    for cfg in [
        SceneConfig {
            dt: 1e-300,
            ..SceneConfig::default()
        },
        SceneConfig {
            solver_iterations: 100_000_000,
            ..SceneConfig::default()
        },
        SceneConfig {
            substeps: 1_000_000,
            ..SceneConfig::default()
        },
    ] {
        let e = Scene::new(cfg).err().expect("refused");
        assert!(matches!(e, SimError::InvalidConfig { .. }), "{e}");
    }
    for (scenario, key, value) in [
        ("compliant-base", "dt", "1e-300"),
        ("kinova-wall", "solver_iterations", "100000000"),
    ] {
        let e = scenarios::run(
            scenario,
            &[(key.into(), value.into())],
            &ScenarioOptions::default(),
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                SimError::InvalidConfig { .. } | SimError::InvalidValue { .. }
            ),
            "{key}: {e}"
        );
    }
}

#[test]
fn a_run_that_would_step_nothing_or_too_much_is_an_error() {
    let e = scenarios::run(
        "compliant-base",
        &[("dt".into(), "100".into())],
        &ScenarioOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no control period"), "{e}");
    let e = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            duration: Some(1e12),
            ..ScenarioOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("more than"), "{e}");
}

#[test]
fn a_poll_interrupts_every_run_of_a_scenario_and_it_says_so() {
    let calls = Arc::new(AtomicUsize::new(0));
    let c = calls.clone();
    let out = tmp("interrupted.mcap");
    let e = scenarios::run(
        "frf-mass",
        &[],
        &ScenarioOptions {
            out: Some(out.clone()),
            // Days of wall time if the poll were ignored: returning at all is the proof.
            duration: Some(1e5),
            poll: Some(Poll(Arc::new(move || {
                c.fetch_add(1, Ordering::SeqCst) >= 2
            }))),
            ..ScenarioOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Interrupted { .. }), "{e}");
    assert!(calls.load(Ordering::SeqCst) >= 3);
    if out.exists() {
        assert!(
            read_messages(&out).is_ok(),
            "an interrupted run's log is complete"
        );
    }
}

#[test]
fn a_law_that_overflows_on_a_runaway_state_is_reported_as_divergence() {
    // At dt = 20 ms the dual-arm cell blows up; the CLIK's J̇ q̇ overflows before the joint
    // speed check trips. That is the run diverging, not a bad input.
    let e = scenarios::run(
        "dual-arm",
        &[("dt".into(), "0.02".into())],
        &ScenarioOptions {
            duration: Some(2.0),
            ..ScenarioOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Diverged { .. }), "{e}");
}
