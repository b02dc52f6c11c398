//! The seven paper scenarios, run with their defaults, against their targets (issue "Reproduce
//! the five papers' experiments"; numbers and deviations in EXPERIMENTS.md). Where our
//! simulation misses a paper's number, the test checks what the physics does give and
//! EXPERIMENTS.md reports the miss — no target is loosened here.

// 3.14, 6.28 and 12.56 below are S4's filter bandwidths ω_f [rad/s], not π and its multiples.
#![allow(clippy::approx_constant)]

use impedance_sim::log::read_messages;
use impedance_sim::scenarios::{self, ScenarioOptions};
use serde_json::Value;
use std::path::PathBuf;

fn run(name: &str, sets: &[(&str, &str)]) -> Value {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| ((*k).into(), (*v).into()))
        .collect();
    scenarios::run(name, &sets, &ScenarioOptions::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}` in {v}"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("impedance-experiments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn one_dof_stiffness_lowers_the_error_and_less_damping_raises_the_vibration() {
    let m = run("one-dof", &[]);
    let e: Vec<f64> = m["rms_error_by_kc"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| num(r, "rms_error_m"))
        .collect();
    let k: Vec<f64> = m["rms_error_by_kc"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| num(r, "k_c"))
        .collect();
    assert!(
        k.windows(2).all(|w| w[1] > w[0]) && e.windows(2).all(|w| w[1] < w[0]),
        "{e:?}"
    );
    let rows = m["vibration_by_dc"].as_array().unwrap();
    let mut pairs: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (num(r, "d_c"), num(r, "oscillation_amplitude_m")))
        .collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    assert!(pairs.windows(2).all(|w| w[1].1 > w[0].1), "{pairs:?}");
}

#[test]
fn kinova_wall_stays_under_6_n_with_a_1_cm_penetration_and_the_log_agrees() {
    let path = tmp("kinova.mcap");
    let m = scenarios::run(
        "kinova-wall",
        &[],
        &ScenarioOptions {
            out: Some(path.clone()),
            ..ScenarioOptions::default()
        },
    )
    .unwrap();
    let f_max = num(&m, "max_contact_force_n");
    assert!(f_max < 6.0, "{m}");
    let d = num(&m, "steady_penetration_m");
    assert!((0.005..=0.015).contains(&d), "{m}");
    assert!(num(&m, "force_model_residual_pct") < 2.0, "{m}");
    // The spring balance of the issue: K_t (0.05 − d) = 500 d with K_t = 125 → d = 1 cm.
    assert!((d - 125.0 * 0.05 / 625.0).abs() < 1e-3, "{d}");
    // The max of /wrench/contact in the log is the metric.
    let logged = read_messages(&path)
        .unwrap()
        .iter()
        .filter(|m| m.topic == "/wrench/contact")
        .map(|m| m.data["normal_force"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (logged - f_max).abs() <= 1e-5 * f_max,
        "log {logged} vs metric {f_max}"
    );
    // Plain stiff position control drives far harder into the same wall.
    let pd = run("kinova-wall", &[("controller", "joint-pd")]);
    assert!(num(&pd, "max_contact_force_n") > 3.0 * f_max, "{pd}");
}

#[test]
fn ur5_tracks_within_2_pct_and_presses_10_n() {
    let m = run("ur5-tracking", &[]);
    assert!(num(&m, "max_tracking_error_pct") < 2.0, "{m}");
    assert!(num(&m, "max_orientation_error_rad") < 0.01, "{m}");
    assert!(
        (num(&m, "steady_contact_force_n") - 10.0).abs() <= 0.5,
        "{m}"
    );
}

#[test]
fn beyhan_admittance_cuts_the_impact_force_and_only_low_damping_overshoots() {
    let m = run("beyhan-wall", &[]);
    assert!(num(&m, "force_reduction_pct") >= 20.0, "{m}");
    assert!(
        num(&m, "peak_force_cic_n") < num(&m, "peak_force_pid_n"),
        "{m}"
    );
    assert!(
        num(&m, "z_drift_after_contact_cic_m") < num(&m, "z_drift_after_contact_pid_m"),
        "{m}"
    );
    for r in m["overshoot_by_zeta"].as_array().unwrap() {
        let (zeta, os) = (num(r, "zeta"), num(r, "overshoot_pct"));
        if zeta < 1.0 {
            assert!(os > 1.0, "ζ = {zeta} must overshoot: {r}");
        } else {
            assert!(os < 0.5, "ζ = {zeta} must not overshoot: {r}");
        }
    }
}

#[test]
fn dual_arm_external_and_internal_impedances_cut_their_forces() {
    let m = run("dual-arm", &[]);
    let c = |cfg: &str, key: &str| num(&m["configs"][cfg], key);
    let cut = |a: f64, b: f64| 100.0 * (a - b) / a;
    assert!(
        cut(
            c("position", "external_force_steady_n"),
            c("external", "external_force_steady_n")
        ) >= 50.0,
        "{m}"
    );
    assert!(
        cut(
            c("position", "internal_force_peak_n"),
            c("internal", "internal_force_peak_n")
        ) >= 50.0,
        "{m}"
    );
    assert!(
        cut(
            c("position", "external_force_steady_n"),
            c("both", "external_force_steady_n")
        ) >= 50.0,
        "{m}"
    );
    assert!(
        cut(
            c("position", "internal_force_peak_n"),
            c("both", "internal_force_peak_n")
        ) >= 50.0,
        "{m}"
    );
    // Position control squeezes the box because of the calibration error; without it the
    // squeeze vanishes (the error is the cause, not a simulation artefact).
    let exact = run(
        "dual-arm",
        &[
            ("configs", "position"),
            ("calibration_mm", "0"),
            ("calibration_rad", "0"),
        ],
    );
    assert!(
        num(&exact["configs"]["position"], "internal_force_peak_n")
            < 0.2 * c("position", "internal_force_peak_n"),
        "{exact}"
    );
}

fn find<'a>(
    runs: &'a [Value],
    base: &str,
    omega: f64,
    controller: &str,
    alpha: Option<f64>,
) -> &'a Value {
    runs.iter()
        .find(|r| {
            r["base"] == base
                && (num(r, "omega_f") - omega).abs() < 1e-9
                && r["controller"] == controller
                && alpha.is_none_or(|a| (num(r, "alpha") - a).abs() < 1e-12)
        })
        .unwrap_or_else(|| panic!("no run {base} {omega} {controller}"))
}

#[test]
fn compliant_base_adaptive_law_tracks_without_overshoot_at_the_filter_bandwidth() {
    let m = run("compliant-base", &[]);
    let runs = m["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 21);
    for r in runs {
        // Every run settles on f_d to 1 %; on the linear base to 0.05 N.
        let limit = if r["base"] == "linear" { 0.05 } else { 0.15 };
        assert!(num(r, "steady_error_n") < limit, "{r}");
    }
    // S4's targets on the linear base: no overshoot (≤ 1 %) for every ω_f, and the closed loop
    // reaches the 2 Hz of the reference filter at ω_f = 12.56 (≥ 1.8 Hz; ω_f/2π at 3.14).
    for w in [3.14, 6.28, 12.56] {
        let r = find(runs, "linear", w, "adaptive", Some(0.1));
        assert!(num(r, "overshoot_pct") <= 1.0, "{r}");
    }
    let fast = find(runs, "linear", 12.56, "adaptive", Some(0.1));
    assert!(num(fast, "bandwidth_hz") >= 1.8, "{fast}");
    let slow = find(runs, "linear", 3.14, "adaptive", Some(0.1));
    assert!((num(slow, "bandwidth_hz") - 0.5).abs() < 0.05, "{slow}");
    // The non-adaptive offset overshoots more than the adaptive law at the fast reference, on
    // every base, and the steel stop makes its overshoot worse than on the linear base.
    for base in ["linear", "hardening", "gap"] {
        let (a, b) = (
            find(runs, base, 12.56, "adaptive", Some(0.1)),
            find(runs, base, 12.56, "baseline", None),
        );
        assert!(
            num(b, "overshoot_pct") > num(a, "overshoot_pct") + 1.0,
            "{b} vs {a}"
        );
    }
    let (gap, lin) = (
        find(runs, "gap", 12.56, "baseline", None),
        find(runs, "linear", 12.56, "baseline", None),
    );
    assert!(
        num(gap, "overshoot_pct") > num(lin, "overshoot_pct"),
        "{gap} vs {lin}"
    );
    // The air gap is smaller than the deflection at 15 N, so the stop is hit.
    assert!(
        num(
            find(runs, "gap", 12.56, "adaptive", Some(0.1)),
            "max_base_deflection_m"
        ) > 0.002
    );
}

/// Why the scenario runs at 4 kHz (EXPERIMENTS.md): with S4's α in SI, G_pf winds up during a
/// slow reference to a force-loop gain K_r·G_pf ≈ α|f_d|K_r/(2ω_f) ≈ 600 at ω_f = 3.14, which a
/// 1 kHz loop cannot hold: the contact limit-cycles.
#[test]
fn compliant_base_at_1_khz_limit_cycles_under_s4_gains() {
    let m = run(
        "compliant-base",
        &[("bases", "linear"), ("omega_f", "3.14"), ("dt", "0.001")],
    );
    let r = find(
        m["runs"].as_array().unwrap(),
        "linear",
        3.14,
        "adaptive",
        Some(0.1),
    );
    assert!(num(r, "overshoot_pct") > 20.0, "{r}");
}

#[test]
fn frf_mass_identifies_the_model_apparent_mass_within_10_pct() {
    let m = run("frf-mass", &[]);
    let runs = m["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for r in runs {
        let (est, model) = (num(r, "m_est_kg"), num(r, "m_model_kg"));
        assert!((est - model).abs() / model < 0.10, "{r}");
        // f_N rises with √K_r.
        let f = num(r, "f_n_hz");
        assert!(
            (f - (num(r, "k_r") / model).sqrt() / (2.0 * std::f64::consts::PI)).abs() / f < 0.1,
            "{r}"
        );
    }
}
