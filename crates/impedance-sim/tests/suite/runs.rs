//! Every run of a scenario logged (`--out-dir`) with a manifest that matches the files and
//! the metrics; named variants.

use impedance_sim::log::read_messages;
use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::SimError;

use crate::common;

use common::Tmp;

fn tmp(name: &str) -> Tmp {
    Tmp::new("runs", name)
}

fn manifest(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn every_run_of_beyhan_wall_has_its_log_and_its_manifest_entry() {
    let dir = tmp("beyhan");
    let metrics = scenarios::run(
        "beyhan-wall",
        &[("zeta_sweep".into(), "0.7,2.2".into())],
        &ScenarioOptions {
            out_dir: Some(dir.to_path_buf()),
            ..ScenarioOptions::default()
        },
    )
    .unwrap();
    let m = manifest(&dir);
    let ids: Vec<&str> = m["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        [
            "pid_gc",
            "c_ic",
            "wall-zeta=0.7",
            "push-zeta=0.7",
            "wall-zeta=2.2",
            "push-zeta=2.2"
        ]
    );
    for r in m["runs"].as_array().unwrap() {
        let log = dir.join(r["log"].as_str().unwrap());
        let msgs = read_messages(&log).unwrap();
        assert!(msgs.iter().any(|x| x.topic == "/joint_states"), "{log:?}");
        // A push run carries its push (−x on the tip, so the tool "exerts" +x): the ideal
        // contact wrench reads it from the period that starts at t = 1 s.
        if r["id"].as_str().unwrap().starts_with("push-") {
            let pushed = msgs
                .iter()
                .filter(|x| x.topic == "/wrench/ideal_contact")
                .find(|x| x.data["force"][0].as_f64().unwrap() > 0.4)
                .unwrap();
            assert!((pushed.time - 1.001).abs() < 1e-9, "{}", pushed.time);
        }
    }
    // The manifest's numbers are the scenario's (serde_json's default parser may be one ulp
    // off on unrounded numbers such as the health's fractions: those are compared apart).
    let strip = |v: &serde_json::Value| {
        let mut v = v.clone();
        v.as_object_mut().unwrap().remove("health");
        v
    };
    assert_eq!(strip(&m["metrics"]), strip(&metrics));
    let f = |v: &serde_json::Value| v["health"]["saturated_fraction"].as_f64().unwrap();
    assert!((f(&m["metrics"]) - f(&metrics)).abs() < 1e-15);
    assert_eq!(
        m["runs"][1]["metrics"]["peak_force_n"],
        metrics["peak_force_cic_n"]
    );
    assert_eq!(
        m["runs"][3]["metrics"]["overshoot_pct"],
        metrics["overshoot_by_zeta"][0]["overshoot_pct"]
    );
    assert!(m["error"].is_null());
}

#[test]
fn a_failing_scenario_still_leaves_a_manifest_with_its_error() {
    let dir = tmp("diverged");
    // A control period 160 × the scenario's 0.25 ms: the loop is unstable and runs away within a
    // second (0.02 s is already unstable but only saturates on some roundings, and 0.025 s
    // runs away after 4 s: too near the edge for a fixture).
    let e = scenarios::run(
        "compliant-base",
        &[
            ("dt".into(), "0.04".into()),
            ("bases".into(), "linear".into()),
        ],
        &ScenarioOptions {
            out_dir: Some(dir.to_path_buf()),
            ..ScenarioOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Diverged { .. }), "{e}");
    let m = manifest(&dir);
    assert!(m["error"].as_str().unwrap().contains("diverged"), "{m}");
    assert!(m["metrics"].is_null());
}

#[test]
fn out_and_out_dir_together_are_refused() {
    let e = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            out: Some(tmp("a.mcap").to_path_buf()),
            out_dir: Some(tmp("b").to_path_buf()),
            duration: Some(0.01),
            ..ScenarioOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("not both"), "{e}");
}

#[test]
fn a_variant_applies_its_parameters_and_the_user_overrides_win() {
    let opts = |v: &str| ScenarioOptions {
        variant: Some(v.into()),
        duration: Some(0.05),
        ..ScenarioOptions::default()
    };
    let m = scenarios::run("frf-mass", &[], &opts("kuka-hold"));
    // A 0.05 s chirp identifies nothing (an error), so the parameters are read elsewhere.
    assert!(m.is_err());
    let m = scenarios::run("beyhan-wall", &[], &opts("s2-poles-no-integral")).unwrap();
    assert_eq!(m["variant"], "s2-poles-no-integral");
    assert_eq!(m["parameters"]["integral_limit"], 0.0);
    assert_eq!(
        m["parameters"]["poles"],
        serde_json::json!([-0.23, -5.4, -16.5])
    );
    let m = scenarios::run(
        "beyhan-wall",
        &[("integral_limit".into(), "1".into())],
        &opts("s2-poles-no-integral"),
    )
    .unwrap();
    assert_eq!(m["parameters"]["integral_limit"], 1.0);
    let e = scenarios::run("frf-mass", &[], &opts("nope")).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("nope") && text.contains("kuka-hold"),
        "{text}"
    );
    let e = scenarios::run("kinova-wall", &[], &opts("x")).unwrap_err();
    assert!(e.to_string().contains("it has none"), "{e}");
}

#[test]
fn a_topic_list_logs_those_topics_only_and_simulates_the_same() {
    let run = |dir: &std::path::Path, topics: Option<&str>| {
        scenarios::run(
            "dual-arm",
            &[],
            &ScenarioOptions {
                out_dir: Some(dir.to_path_buf()),
                duration: Some(0.3),
                topics: topics.map(|t| impedance_sim::log::TopicFilter::parse(t).unwrap()),
                ..ScenarioOptions::default()
            },
        )
        .unwrap()
    };
    let (all, some) = (tmp("topics-all"), tmp("topics-some"));
    let metrics_all = run(&all, None);
    let metrics_some = run(&some, Some("/ee/pose,/wrench/contact,/controller"));
    assert_eq!(metrics_all, metrics_some);
    let (m_all, m_some) = (manifest(&all), manifest(&some));
    assert!(m_all["topics"].is_null());
    assert_eq!(
        m_some["topics"],
        serde_json::json!(["/ee/pose", "/wrench/contact", "/controller"])
    );
    let kept = |t: &str| {
        t.starts_with("/ee/pose/")
            || t == "/wrench/contact"
            || t.starts_with("/controller/")
            || t == "/diagnostics"
    };
    for r in m_some["runs"].as_array().unwrap() {
        let file = r["log"].as_str().unwrap();
        let full = read_messages(all.join(file)).unwrap();
        let filtered = read_messages(some.join(file)).unwrap();
        // The same messages, bit for bit, less the topics left out (kept: both arms' poses, the
        // controller's terms, the surface's wrench, and how the run ended).
        // The filter's list of topics names every topic a full log has (a topic it missed
        // could not be asked for).
        for m in &full {
            let named = impedance_sim::log::TOPICS
                .iter()
                .any(|t| m.topic == *t || m.topic.starts_with(&format!("{t}/")));
            assert!(named, "{file}: {} is not in log::TOPICS", m.topic);
        }
        let expected: Vec<_> = full.iter().filter(|m| kept(&m.topic)).collect();
        assert!(expected.len() > 100, "{file}: {}", expected.len());
        assert_eq!(filtered.iter().collect::<Vec<_>>(), expected, "{file}");
        for t in ["/ee/pose/arm0", "/ee/pose/arm1", "/wrench/contact"] {
            assert!(filtered.iter().any(|m| m.topic == t), "{file}: no {t}");
        }
        let size = |d: &std::path::Path| std::fs::metadata(d.join(file)).unwrap().len();
        assert!(size(&some) * 3 < size(&all), "{file}");
    }
}
