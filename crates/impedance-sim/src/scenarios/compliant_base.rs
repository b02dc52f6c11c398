//! `compliant-base` (paper S4): a KUKA iiwa 14 on a compliant base (linear, hardening, or an
//! air gap then a steel stop) pushes a compliant environment ahead of it with a reference
//! force stepped to f_d = −15 N, under S4's adaptive set-point law (eqs. 4–6) over a Cartesian
//! impedance, and under a non-adaptive baseline for contrast.
//!
//! The loop runs at 4 kHz: with S4's α (SI) the gain G_pf winds up to a force loop that a 1 kHz
//! loop cannot hold (EXPERIMENTS.md shows the rate sweep; `--set dt=0.001` reproduces the limit
//! cycle). `outer_every` runs the adaptive law slower than the inner impedance.

use super::setup::{iiwa_ahead, r6, IiwaAhead};
use super::signals::{step_bandwidth_hz, step_figures};
use super::{Param, Params, ScenarioInfo, ScenarioOptions};
use crate::env::{BaseLaw, BaseSpring, PenaltySurface};
use crate::error::{config, Result};
use crate::robot::{Mount, RobotOptions};
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    AdaptiveForceOutput, AdaptiveForceParams, AdaptiveForceTracking, ControlLaw, ForceReference,
    RobotState,
};
use impedance_core::spatial::Wrench;
use impedance_core::{operational_space_inertia, Data, Model, ReferenceFrame};
use nalgebra::{UnitQuaternion, Vector3};
use serde_json::json;

pub(crate) const INFO: ScenarioInfo = ScenarioInfo {
    name: "compliant-base",
    paper: "S4 (Roveda et al. 2019, adaptive force tracking on a compliant base)",
    summary: "iiwa 14 on a compliant base pushes a compliant environment; f_d steps to −15 N; adaptive law vs fixed offset",
    params: &[
        Param { key: "bases", default: "linear,hardening,gap", help: "which bases to run: linear (S4 Fig. 5a), hardening (5b), gap (5c)" },
        Param { key: "omega_f", default: "3.14,6.28,12.56", help: "reference-filter bandwidths ω_f [rad/s] (S4)" },
        Param { key: "alpha", default: "0.1", help: "deformation gain α [m/(N²·s)] (S4: 0.1)" },
        Param { key: "alpha_gap", default: "0.01", help: "the reduced α [m/(N²·s)] also run on the gap base (S4 Fig. 9: 0.01)" },
        Param { key: "h0", default: "0.25", help: "target additional damping h₀ (S4: 0.25)" },
        Param { key: "h_r", default: "0.5", help: "impedance damping ratio h_r (S4: 0.5)" },
        Param { key: "force", default: "-15", help: "reference force f_d along world x, exerted on the environment [N] (S4: −15)" },
        Param { key: "k_r", default: "2500", help: "impedance stiffness K_r on x, y, z [N/m] (S4 Table 1 middle value)" },
        Param { key: "k_rot", default: "200", help: "rotational stiffness [N·m/rad] (orientation held)" },
        Param { key: "d_rot", default: "20", help: "rotational damping [N·m·s/rad]" },
        Param { key: "joint_damping", default: "1", help: "joint damping of the inner impedance [N·m·s/rad] (null space of the 7-DOF arm)" },
        Param { key: "base_stiffness", default: "4000", help: "K_b [N/m] (S4: 4000)" },
        Param { key: "base_mass", default: "10", help: "moving mass of the mount M_b [kg] (ours; the arm's links move with it)" },
        Param { key: "base_damping_ratio", default: "0.1", help: "ζ_b of the base mode: D_b = 2 ζ_b √(K_b (M_b + arm mass)) (ours: a lightly damped structure)" },
        Param { key: "hardening", default: "5.3e7", help: "cubic coefficient of the hardening base K₃ [N/m³] (ours)" },
        Param { key: "gap", default: "0.002", help: "air gap before the steel stop [m] (< 15 N / K_b = 3.75 mm, so the stop is hit)" },
        Param { key: "stop_stiffness", default: "1e6", help: "steel-stop stiffness [N/m] (ours)" },
        Param { key: "env_stiffness", default: "10000", help: "environment stiffness K_e [N/m] (ours: S4 is silent)" },
        Param { key: "env_damping", default: "10", help: "environment damping D_e [N·s/m] (ours)" },
        Param { key: "t_step", default: "0.5", help: "time of the reference step [s]" },
        Param { key: "dt", default: "0.00025", help: "control and physics period [s] (ours: S4's gains need ≥ 4 kHz, see EXPERIMENTS.md)" },
        Param { key: "outer_every", default: "1", help: "the adaptive law (eqs. 4–6) updates the set-point every this many periods; the inner impedance runs every period" },
    ],
    duration: 6.0,
};

/// Which controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Law {
    /// S4's eqs. 4–6.
    Adaptive,
    /// The same inner impedance with a fixed set-point offset `x⁰ = x + K_r⁻¹ f^f`
    /// (`G_pf ≡ 0`, `G_h ≡ 0`).
    Baseline,
}

struct Pusher {
    model: Model,
    data: Data,
    law: AdaptiveForceTracking,
    /// Rotation from world to base axes (the controller works in base axes).
    r_bw: UnitQuaternion<f64>,
    force: f64,
    t_step: f64,
    /// The outer law runs every `outer_every` control periods (counted by `tick`).
    outer_every: u64,
    tick: u64,
    last: Option<AdaptiveForceOutput>,
}

impl Controller for Pusher {
    fn name(&self) -> &str {
        "adaptive_force_tracking"
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let w = Wrench {
            force: self.r_bw * r.wrist.force,
            torque: self.r_bw * r.wrist.torque,
        };
        let state = RobotState::new(&r.q, &r.qd).with_wrench(w);
        let f_d_world = Vector3::new(
            if obs.t >= self.t_step {
                self.force
            } else {
                0.0
            },
            0.0,
            0.0,
        );
        let out = if self.tick % self.outer_every == 0 {
            let outer_dt = obs.dt * self.outer_every as f64;
            self.law.update(
                &self.model,
                &mut self.data,
                &state,
                &ForceReference::track(self.r_bw * f_d_world),
                outer_dt,
            )?
        } else {
            self.law.update(
                &self.model,
                &mut self.data,
                &state,
                &ForceReference::held(),
                obs.dt,
            )?
        };
        self.tick += 1;
        tau[0].copy_from_slice(out.torque.tau());
        self.last = Some(out);
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let o = self.last.as_ref()?;
        let world = |v: &Vector3<f64>| (self.r_bw.inverse() * v).as_slice().to_vec();
        let t = &o.terms;
        Some(json!({
            "f_desired": world(&t.f_desired),
            "f_filtered": world(&t.f_filtered),
            "f_measured": world(&t.f_measured),
            "g_pf": t.g_pf.as_slice(),
            "g_h": t.g_h.as_slice(),
            "setpoint_base": t.setpoint.as_slice(),
        }))
    }
}

#[derive(Debug, Clone, Copy)]
struct RunSpec {
    base: &'static str,
    omega_f: f64,
    alpha: f64,
    law: Law,
}

struct RunResult {
    spec: RunSpec,
    overshoot_pct: f64,
    rise_time_s: f64,
    steady_error_n: f64,
    bandwidth_hz: f64,
    peak_force_n: f64,
    max_base_deflection_m: f64,
    apparent_mass_kg: f64,
    base_damping: f64,
}

/// The base spring; `moving_mass` \[kg\] is everything the mount carries (its own mass and the arm's).
fn base_law(p: &Params, name: &str, moving_mass: f64) -> Result<BaseLaw> {
    let stiffness = p.f64_min("base_stiffness", 0.0, false)?;
    let damping =
        2.0 * p.f64_min("base_damping_ratio", 0.0, true)? * (stiffness * moving_mass).sqrt();
    Ok(match name {
        "linear" => BaseLaw::Linear { stiffness, damping },
        "hardening" => BaseLaw::Hardening {
            stiffness,
            cubic: p.f64_min("hardening", 0.0, true)?,
            damping,
        },
        "gap" => BaseLaw::Gap {
            stiffness,
            gap: p.f64_min("gap", 0.0, true)?,
            stop_stiffness: p.f64_min("stop_stiffness", 0.0, false)?,
            damping,
        },
        other => {
            return Err(config(format!(
                "unknown base {other:?}; expected linear, hardening or gap"
            )))
        }
    })
}

/// What every run shares: the robot, its start pose (one IK solve) and its moving mass.
struct Cell {
    xml: &'static str,
    start: IiwaAhead,
    arm_mass: f64,
}

impl Cell {
    fn new() -> Result<Self> {
        let xml = crate::robots::urdf("kuka_iiwa14")?;
        let probe = Model::from_urdf_str(xml, Some("ee"))?;
        Ok(Cell {
            xml,
            start: iiwa_ahead(&probe)?,
            arm_mass: probe.total_mass(),
        })
    }
}

/// The bases of S4 Fig. 5, by name.
const BASES: [&str; 3] = ["linear", "hardening", "gap"];

fn one_run(
    p: &Params,
    o: &ScenarioOptions,
    cell: &Cell,
    spec: RunSpec,
    log: bool,
) -> Result<RunResult> {
    let (xml, s) = (cell.xml, &cell.start);
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        dt: p.f64_min("dt", 0.0, false)?,
        ..SceneConfig::default()
    })?;
    let m_b = p.f64_min("base_mass", 0.0, false)?;
    let mount = Mount::Prismatic {
        axis: Vector3::x(),
        mass: m_b,
    };
    let r = scene.add_robot(
        xml,
        &RobotOptions {
            base: s.base,
            q0: s.q0.to_vec(),
            mount,
            ..RobotOptions::default()
        },
    )?;
    let base = base_law(p, spec.base, m_b + cell.arm_mass)?;
    scene.bases.push(BaseSpring::new(r, base)?);
    // The environment's face passes through the start tip, facing the robot (+x).
    scene.add_surface(PenaltySurface::new(
        "environment",
        s.tip,
        Vector3::x(),
        0.1,
        p.f64_min("env_stiffness", 0.0, false)?,
        p.f64_min("env_damping", 0.0, true)?,
    )?);
    let model = scene.robots[r].model.clone();
    let mut data = Data::new(&model);
    let lambda = operational_space_inertia(
        &model,
        &mut data,
        &s.q0,
        model.ee_frame(),
        ReferenceFrame::WorldAligned,
    )?;
    let k_r = p.f64_min("k_r", 0.0, false)?;
    let (h0, alpha) = match spec.law {
        Law::Adaptive => (p.f64_min("h0", 0.0, true)?, spec.alpha),
        Law::Baseline => (0.0, 0.0),
    };
    let params = AdaptiveForceParams {
        alpha,
        h0,
        omega_f: spec.omega_f,
        stiffness: Vector3::repeat(k_r),
        // Apparent mass with the other Cartesian axes held stiff: the diagonal of Λ.
        mass: Vector3::new(lambda[(0, 0)], lambda[(1, 1)], lambda[(2, 2)]),
        damping_ratio: p.f64_min("h_r", 0.0, true)?,
        rotational_stiffness: Vector3::repeat(p.f64_min("k_rot", 0.0, true)?),
        rotational_damping: Vector3::repeat(p.f64_min("d_rot", 0.0, true)?),
        force_axes: [true, false, false],
        min_force: 0.5,
        joint_damping: p.f64_min("joint_damping", 0.0, true)?,
    };
    let law = AdaptiveForceTracking::new(&model, model.ee_frame(), params)?;
    let force = p.f64("force")?;
    if force == 0.0 || !force.is_finite() {
        return Err(config("force must be a non-zero number [N]"));
    }
    let t_step = p.f64_min("t_step", 0.0, true)?;
    let outer_every = p.f64_min("outer_every", 1.0, true)?;
    if outer_every.fract() != 0.0 || outer_every > 1e6 {
        return Err(config("outer_every must be a whole number of periods ≥ 1"));
    }
    let outer_every = outer_every as u64;
    let mut ctl = Pusher {
        model,
        data,
        law,
        r_bw: s.base.rotation.inverse(),
        force,
        t_step,
        outer_every,
        tick: 0,
        last: None,
    };
    let (mut t, mut f, mut deflection) = (Vec::new(), Vec::new(), Vec::new());
    let mut hook = |sc: &Scene, _: &Observation, _: &[Vec<f64>]| {
        t.push(sc.time());
        f.push(sc.surfaces[0].reading().force.x);
        deflection.push(sc.bases[0].state.0.abs());
    };
    let opts = o.run_options(INFO.duration, if log { o.out.clone() } else { None });
    run_sim(&mut scene, &mut ctl, &opts, Some(&mut hook))?;
    let fig = step_figures(&t, &f, t_step, force);
    let peak = f.iter().map(|x| x * force.signum()).fold(0.0, f64::max);
    Ok(RunResult {
        spec,
        overshoot_pct: fig.overshoot_pct,
        rise_time_s: fig.rise_time_s,
        steady_error_n: fig.steady_error,
        bandwidth_hz: step_bandwidth_hz(&t, &f, t_step, force, 20.0),
        peak_force_n: peak,
        max_base_deflection_m: deflection.iter().copied().fold(0.0, f64::max),
        apparent_mass_kg: lambda[(0, 0)],
        base_damping: match base {
            BaseLaw::Linear { damping, .. }
            | BaseLaw::Hardening { damping, .. }
            | BaseLaw::Gap { damping, .. } => damping,
        },
    })
}

pub(crate) fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let omegas = p.list("omega_f")?;
    if omegas.is_empty() || omegas.iter().any(|w| !(*w > 0.0)) {
        return Err(config("omega_f must list positive bandwidths [rad/s]"));
    }
    let (alpha, alpha_gap) = (
        p.f64_min("alpha", 0.0, true)?,
        p.f64_min("alpha_gap", 0.0, true)?,
    );
    let mut specs = Vec::new();
    for name in p.str("bases")?.split(',').map(str::trim) {
        let base = BASES.iter().copied().find(|b| *b == name).ok_or_else(|| {
            config(format!(
                "unknown base {name:?}; expected linear, hardening or gap"
            ))
        })?;
        for &omega_f in &omegas {
            specs.push(RunSpec {
                base,
                omega_f,
                alpha,
                law: Law::Adaptive,
            });
            specs.push(RunSpec {
                base,
                omega_f,
                alpha: 0.0,
                law: Law::Baseline,
            });
            if base == "gap" {
                specs.push(RunSpec {
                    base,
                    omega_f,
                    alpha: alpha_gap,
                    law: Law::Adaptive,
                });
            }
        }
    }
    let cell = Cell::new()?;
    let mut results = Vec::new();
    // The MCAP log (--out) records the first run (first base, first ω_f, adaptive).
    for (i, spec) in specs.iter().enumerate() {
        results.push(one_run(p, o, &cell, *spec, i == 0)?);
    }
    let runs: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            json!({
                "base": r.spec.base,
                "omega_f": r.spec.omega_f,
                "alpha": if r.spec.law == Law::Adaptive { Some(r.spec.alpha) } else { None },
                "controller": if r.spec.law == Law::Adaptive { "adaptive" } else { "baseline" },
                "overshoot_pct": r6(r.overshoot_pct),
                "rise_time_s": r6(r.rise_time_s),
                "steady_error_n": r6(r.steady_error_n),
                "bandwidth_hz": r6(r.bandwidth_hz),
                "peak_force_n": r6(r.peak_force_n),
                "max_base_deflection_m": r6(r.max_base_deflection_m),
                "reference_bandwidth_hz": r6(r.spec.omega_f / (2.0 * core::f64::consts::PI)),
                "apparent_mass_kg": r6(r.apparent_mass_kg),
                "base_damping_nsm": r6(r.base_damping),
            })
        })
        .collect();
    Ok(json!({
        "scenario": INFO.name,
        "runs": runs,
        "paper": {
            "linear_overshoot": "none for every ω_f (Fig. 6)",
            "bandwidth_hz": "2 (vs 0.66 of the earlier method [14])",
            "hardening": "a limited overshoot only at ω_f = 12.56 (Fig. 7)",
            "gap": "overshoots with α = 0.1 (Fig. 8), reduced with α = 0.01 (Fig. 9)",
        },
        "parameters": p.to_json(),
    }))
}
