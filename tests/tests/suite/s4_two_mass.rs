//! An independent check of the `compliant-base` physics: S4's own coupled model (eq. 10, Fig. 4)
//! — a base mass on K_b, D_b carrying a tip mass M_r through the controller, the tip pressing a
//! spring–damper environment — integrated here with S4's law, against the Rapier simulation of
//! the whole iiwa on its sprung mount.
//!
//! The two-mass model lumps the arm: M_r = Λ_xx at the tip, the rest of the arm (total mass − M_r)
//! moves with the base. It leaves out the arm's other axes and joints, so it is a check on the
//! mechanism (the base mode, the force-source inner loop, the G_pf wind-up), not a bitwise twin:
//! bandwidths must agree to 10 %, and the two must agree on which runs overshoot by more than 1 %.

// 3.14, 6.28 and 12.56 below are S4's filter bandwidths ω_f [rad/s], not π and its multiples.
#![allow(clippy::approx_constant)]

use impedance_core::control::{AdaptiveForceParams, AdaptiveForceTracking};
use impedance_core::Model;
use impedance_sim::scenarios::signals::{step_bandwidth_hz, step_figures};
use impedance_sim::scenarios::{self, ScenarioOptions};
use nalgebra::Vector3;
use serde_json::Value;

/// What the model needs from the scenario (its defaults, read back from its metrics).
struct Cell {
    m_r: f64,
    m_base: f64,
    k_b: f64,
    d_b: f64,
    k_e: f64,
    d_e: f64,
    k_r: f64,
    h_r: f64,
    h0: f64,
    alpha: f64,
    f_d: f64,
    t_step: f64,
    dt: f64,
    duration: f64,
}

/// Overshoot [%] and bandwidth [Hz] of the two-mass model under S4's law (`adaptive`) or the
/// fixed offset (α = h₀ = 0). Semi-implicit Euler at `dt`; the controller sees the force of the
/// previous period, as in the simulation. `arm` is only there for the law's constructor (its
/// inner impedance is not used here).
fn two_mass(arm: &Model, c: &Cell, omega_f: f64, adaptive: bool) -> (f64, f64) {
    let (alpha, h0) = if adaptive {
        (c.alpha, c.h0)
    } else {
        (0.0, 0.0)
    };
    let params = AdaptiveForceParams {
        alpha,
        h0,
        omega_f,
        stiffness: Vector3::repeat(c.k_r),
        mass: Vector3::repeat(c.m_r),
        damping_ratio: c.h_r,
        rotational_stiffness: Vector3::zeros(),
        rotational_damping: Vector3::zeros(),
        force_axes: [true, false, false],
        min_force: 0.5,
        joint_damping: 0.0,
    };
    let mut law = AdaptiveForceTracking::new(arm, arm.ee_frame(), params).unwrap();
    let d_r = 2.0 * c.h_r * (c.k_r * c.m_r).sqrt();
    // x_b: base displacement towards the environment; x_r: tip relative to the base.
    let (mut x_b, mut v_b, mut x_r, mut v_r, mut f_seen) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let n = (c.duration / c.dt).round() as usize;
    let (mut t, mut f) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let time = k as f64 * c.dt;
        let f_d = if time >= c.t_step { c.f_d } else { 0.0 };
        let terms = law
            .adapt(
                &Vector3::new(x_r, 0.0, 0.0),
                &Vector3::new(v_r, 0.0, 0.0),
                &Vector3::new(f_seen, 0.0, 0.0),
                &Vector3::new(f_d, 0.0, 0.0),
                c.dt,
            )
            .unwrap();
        // The inner impedance: a spring to the set-point and the damping D_r.
        let push = c.k_r * (terms.setpoint.x - x_r) - d_r * v_r;
        let f_env = (c.k_e * (x_b + x_r) + c.d_e * (v_b + v_r)).max(0.0);
        let a_b = (-c.k_b * x_b - c.d_b * v_b - push) / c.m_base;
        let a_r = (push - f_env) / c.m_r - a_b;
        v_b += a_b * c.dt;
        x_b += v_b * c.dt;
        v_r += a_r * c.dt;
        x_r += v_r * c.dt;
        f_seen = f_env;
        t.push(time + c.dt);
        f.push(f_env);
    }
    (
        step_figures(&t, &f, c.t_step, c.f_d).overshoot_pct,
        step_bandwidth_hz(&t, &f, c.t_step, c.f_d, 20.0),
    )
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}` in {v}"))
}

#[test]
fn the_simulated_arm_on_its_base_behaves_like_s4_two_mass_model() {
    let sets = [("bases".to_string(), "linear".to_string())];
    let m = scenarios::run("compliant-base", &sets, &ScenarioOptions::default()).unwrap();
    let p = &m["parameters"];
    let par = |k: &str| {
        p[k].as_f64()
            .or_else(|| p[k].as_str().and_then(|s| s.parse().ok()))
            .unwrap_or_else(|| panic!("parameter {k}: {p}"))
    };
    let runs = m["runs"].as_array().unwrap();
    let m_r = num(&runs[0], "apparent_mass_kg");
    let arm = Model::from_urdf_str(
        impedance_sim::robots::urdf("kuka_iiwa14").unwrap(),
        Some("ee"),
    )
    .unwrap();
    let cell = Cell {
        m_r,
        m_base: par("base_mass") + arm.total_mass() - m_r,
        k_b: par("base_stiffness"),
        d_b: num(&runs[0], "base_damping_nsm"),
        k_e: par("env_stiffness"),
        d_e: par("env_damping"),
        k_r: par("k_r"),
        h_r: par("h_r"),
        h0: par("h0"),
        alpha: par("alpha"),
        f_d: par("force").abs(),
        t_step: par("t_step"),
        dt: par("dt"),
        duration: 6.0,
    };
    for r in runs {
        let (w, adaptive) = (num(r, "omega_f"), r["controller"] == "adaptive");
        let (os, bw) = two_mass(&arm, &cell, w, adaptive);
        let (os_sim, bw_sim) = (num(r, "overshoot_pct"), num(r, "bandwidth_hz"));
        eprintln!("ω_f {w:5} {:8}: sim {os_sim:6.2} % {bw_sim:.3} Hz, two-mass model {os:6.2} % {bw:.3} Hz", r["controller"].as_str().unwrap());
        assert!(
            (bw_sim - bw).abs() / bw < 0.10,
            "ω_f {w}, adaptive {adaptive}: bandwidth sim {bw_sim} vs model {bw}"
        );
        assert_eq!(
            os_sim > 1.0,
            os > 1.0,
            "ω_f {w}, adaptive {adaptive}: overshoot sim {os_sim} % vs model {os} %"
        );
    }
    // The loop-rate limit is the law's, not Rapier's: sampled at 1 kHz the model, too, cannot
    // hold the gain G_pf winds up to at the slow reference.
    let (os_1khz, _) = two_mass(&arm, &Cell { dt: 1e-3, ..cell }, 3.14, true);
    assert!(
        os_1khz > 20.0,
        "two-mass model at 1 kHz, ω_f = 3.14: {os_1khz} %"
    );
}
