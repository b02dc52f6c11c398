//! `compliant-base` (paper S4): a KUKA iiwa 14 on a compliant base (linear, hardening, or an
//! air gap then a steel stop) pushes a compliant environment ahead of it with a reference
//! force stepped to f_d = −15 N, under S4's adaptive set-point law (eqs. 4–6) over a Cartesian
//! impedance, and under a non-adaptive baseline for contrast.
//!
//! The loop runs at 4 kHz: with S4's α (SI) the gain G_pf winds up to a force loop that a 1 kHz
//! loop cannot hold (EXPERIMENTS.md shows the rate sweep; `--set dt=0.001` reproduces the limit
//! cycle). `outer_every` runs the adaptive law slower than the inner impedance.

use super::params::{list, non_negative, positive, to_json, ScenarioParams};
use super::setup::{force_stop, iiwa_ahead, r6, IiwaAhead};
use super::signals::{step_bandwidth_hz, step_figures};
use super::{ScenarioOptions, Spec, Variant};
use crate::env::{BaseLaw, BaseSpring, PenaltySurface};
use crate::error::Result;
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::{Mount, RobotOptions};
use crate::runner::{run as run_sim, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    AdaptiveForceOutput, AdaptiveForceParams, AdaptiveForceTracking, ForceReference, ForceSource,
};
use impedance_core::{operational_space_inertia, Data, Model, ReferenceFrame};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "compliant-base",
    paper: "S4 (Roveda et al. 2019, adaptive force tracking on a compliant base)",
    summary: "iiwa 14 on a compliant base pushes a compliant environment; f_d steps to −15 N; adaptive law vs fixed offset",
    duration: 6.0,
    variants: &[Variant {
        name: "s4-1khz",
        summary: "S4's 1 kHz robot interface with a noisy, filtered wrist force sensor (0.1 N, 50 Hz: ours) and the largest α of our sweep that keeps the overshoot ≤ 1 % at ω_f = 3.14 and 6.28 (EXPERIMENTS.md)",
        sets: &[
            ("dt", "0.001"),
            ("force_noise", "0.1"),
            ("force_filter_hz", "50"),
            ("alpha", "0.001"),
            ("alpha_gap", "0.0001"),
        ],
    }],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// The bases of S4 Fig. 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Base {
    /// A linear spring (Fig. 5a).
    Linear,
    /// A hardening spring (Fig. 5b).
    Hardening,
    /// An air gap, then a steel stop (Fig. 5c).
    Gap,
}

impl Base {
    fn name(self) -> &'static str {
        match self {
            Base::Linear => "linear",
            Base::Hardening => "hardening",
            Base::Gap => "gap",
        }
    }
}

/// Parameters of `compliant-base` (defaults: paper S4 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// which bases to run: linear (S4 Fig. 5a), hardening (5b), gap (5c)
    pub bases: Vec<Base>,
    /// reference-filter bandwidths ω_f [rad/s] (S4)
    pub omega_f: Vec<f64>,
    /// deformation gain α [m/(N²·s)] (S4: 0.1)
    pub alpha: f64,
    /// the reduced α [m/(N²·s)] also run on the gap base (S4 Fig. 9: 0.01)
    pub alpha_gap: f64,
    /// target additional damping h₀ (S4: 0.25)
    pub h0: f64,
    /// impedance damping ratio h_r (S4: 0.5)
    pub h_r: f64,
    /// reference force f_d along world x, exerted on the environment [N] (S4: −15)
    pub force: f64,
    /// impedance stiffness K_r on x, y, z [N/m] (S4 Table 1 middle value)
    pub k_r: f64,
    /// rotational stiffness [N·m/rad] (orientation held)
    pub k_rot: f64,
    /// rotational damping [N·m·s/rad]
    pub d_rot: f64,
    /// joint damping of the inner impedance [N·m·s/rad] (null space of the 7-DOF arm)
    pub joint_damping: f64,
    /// K_b [N/m] (S4: 4000)
    pub base_stiffness: f64,
    /// moving mass of the mount M_b [kg] (ours; the arm's links move with it)
    pub base_mass: f64,
    /// ζ_b of the base mode: D_b = 2 ζ_b √(K_b (M_b + arm mass)) (ours: a lightly damped structure)
    pub base_damping_ratio: f64,
    /// cubic coefficient of the hardening base K₃ [N/m³] (ours)
    pub hardening: f64,
    /// air gap before the steel stop [m] (< 15 N / K_b = 3.75 mm, so the stop is hit)
    pub gap: f64,
    /// steel-stop stiffness [N/m] (ours)
    pub stop_stiffness: f64,
    /// environment stiffness K_e [N/m] (ours: S4 is silent)
    pub env_stiffness: f64,
    /// environment damping D_e [N·s/m] (ours)
    pub env_damping: f64,
    /// time of the reference step [s]
    pub t_step: f64,
    /// control and physics period [s] (ours: S4's gains need ≥ 4 kHz, see EXPERIMENTS.md)
    pub dt: f64,
    /// the adaptive law (eqs. 4–6) updates the set-point every this many periods; the inner impedance runs every period
    pub outer_every: u64,
    /// physics substeps per control period (the plant alone at dt/substeps; EXPERIMENTS.md,
    /// "Backends")
    pub substeps: u64,
    /// standard deviation of the wrist force sensor's noise [N] (0: ideal)
    pub force_noise: f64,
    /// cut-off of the wrist force sensor's first-order low-pass [Hz] (0: none)
    pub force_filter_hz: f64,
    /// stop the law when the wrist sensor's force on the environment along the reference's
    /// direction exceeds this \[N\] (a supervision reaction with the damping-only stop; 0: off)
    pub stop_above: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            bases: vec![Base::Linear, Base::Hardening, Base::Gap],
            // S4's printed bandwidths, not π and 2π.
            #[allow(clippy::approx_constant)]
            omega_f: vec![3.14, 6.28, 12.56],
            alpha: 0.1,
            alpha_gap: 0.01,
            h0: 0.25,
            h_r: 0.5,
            force: -15.0,
            k_r: 2500.0,
            k_rot: 200.0,
            d_rot: 20.0,
            joint_damping: 1.0,
            base_stiffness: 4000.0,
            base_mass: 10.0,
            base_damping_ratio: 0.1,
            hardening: 5.3e7,
            gap: 0.002,
            stop_stiffness: 1e6,
            env_stiffness: 10000.0,
            env_damping: 10.0,
            t_step: 0.5,
            dt: 0.00025,
            outer_every: 1,
            substeps: 1,
            force_noise: 0.0,
            force_filter_hz: 0.0,
            stop_above: 0.0,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        list("omega_f", &self.omega_f, None, Some(true))?;
        for (k, x) in [
            ("k_r", self.k_r),
            ("base_stiffness", self.base_stiffness),
            ("base_mass", self.base_mass),
            ("stop_stiffness", self.stop_stiffness),
        ] {
            positive(k, x)?;
        }
        positive("env_stiffness", self.env_stiffness)?;
        positive("dt", self.dt)?;
        super::params::substeps("substeps", self.substeps)?;
        for (k, x) in [
            ("alpha", self.alpha),
            ("alpha_gap", self.alpha_gap),
            ("h0", self.h0),
            ("h_r", self.h_r),
            ("k_rot", self.k_rot),
        ] {
            non_negative(k, x)?;
        }
        for (k, x) in [
            ("d_rot", self.d_rot),
            ("joint_damping", self.joint_damping),
            ("base_damping_ratio", self.base_damping_ratio),
        ] {
            non_negative(k, x)?;
        }
        for (k, x) in [
            ("hardening", self.hardening),
            ("gap", self.gap),
            ("env_damping", self.env_damping),
            ("t_step", self.t_step),
            ("force_noise", self.force_noise),
            ("force_filter_hz", self.force_filter_hz),
            ("stop_above", self.stop_above),
        ] {
            non_negative(k, x)?;
        }
        if self.force == 0.0 || !self.force.is_finite() {
            return Err(crate::SimError::InvalidValue {
                key: "force".into(),
                value: self.force.to_string(),
                reason: "a non-zero number [N]".into(),
            });
        }
        if !(1..=1_000_000).contains(&self.outer_every) {
            return Err(crate::SimError::InvalidValue {
                key: "outer_every".into(),
                value: self.outer_every.to_string(),
                reason: "a whole number of periods from 1 to 10⁶".into(),
            });
        }
        if self.bases.is_empty() {
            return Err(crate::SimError::InvalidValue {
                key: "bases".into(),
                value: String::new(),
                reason: "at least one base".into(),
            });
        }
        Ok(())
    }
}

/// Which controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Law {
    /// S4's eqs. 4–6.
    Adaptive,
    /// The same inner impedance with a fixed set-point offset `x⁰ = x + K_r⁻¹ f^f`
    /// (`G_pf ≡ 0`, `G_h ≡ 0`).
    Baseline,
}

#[derive(Debug, Clone, Copy)]
struct RunSpec {
    base: Base,
    omega_f: f64,
    alpha: f64,
    law: Law,
}

impl RunSpec {
    fn law_name(&self) -> &'static str {
        if self.law == Law::Adaptive {
            "adaptive"
        } else {
            "baseline"
        }
    }

    /// `<base>-omega_f=<ω_f>-<law>[-alpha=<α>]`.
    fn id(&self) -> String {
        let mut id = format!(
            "{}-omega_f={}-{}",
            self.base.name(),
            self.omega_f,
            self.law_name()
        );
        if self.law == Law::Adaptive {
            id.push_str(&format!("-alpha={}", self.alpha));
        }
        id
    }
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
fn base_law(p: &Params, base: Base, moving_mass: f64) -> BaseLaw {
    let stiffness = p.base_stiffness;
    let damping = 2.0 * p.base_damping_ratio * (stiffness * moving_mass).sqrt();
    match base {
        Base::Linear => BaseLaw::Linear { stiffness, damping },
        Base::Hardening => BaseLaw::Hardening {
            stiffness,
            cubic: p.hardening,
            damping,
        },
        Base::Gap => BaseLaw::Gap {
            stiffness,
            gap: p.gap,
            stop_stiffness: p.stop_stiffness,
            damping,
        },
    }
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
        // The controlled point is the probe's apex (`tip`, 4 cm beyond the flange): the probe
        // sphere is the only part of the arm that reaches the environment.
        let probe = Model::from_urdf_str(xml, Some("tip"))?;
        Ok(Cell {
            xml,
            start: iiwa_ahead(&probe)?,
            arm_mass: probe.total_mass(),
        })
    }
}

fn one_run(
    p: &Params,
    o: &ScenarioOptions,
    cell: &Cell,
    spec: RunSpec,
    log: Option<std::path::PathBuf>,
) -> Result<RunResult> {
    let (xml, s) = (cell.xml, &cell.start);
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        dt: p.dt,
        substeps: p.substeps as usize,
        ..SceneConfig::default()
    })?;
    scene.set_sensors(crate::scene::SensorConfig {
        force_noise: p.force_noise,
        force_filter_hz: p.force_filter_hz,
        seed: o.seed.unwrap_or(1),
        ..crate::scene::SensorConfig::default()
    });
    let m_b = p.base_mass;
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
            ee_frame: Some("tip".into()),
            ..RobotOptions::default()
        },
    )?;
    let base = base_law(p, spec.base, m_b + cell.arm_mass);
    let base_id = scene.add(BaseSpring::new(r, base)?);
    // The environment's face passes through the start tip, facing the robot (+x).
    let surface = scene.add_surface(PenaltySurface::new(
        "environment",
        s.tip,
        Vector3::x(),
        0.1,
        p.env_stiffness,
        p.env_damping,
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
    let k_r = p.k_r;
    let (h0, alpha) = match spec.law {
        Law::Adaptive => (p.h0, spec.alpha),
        Law::Baseline => (0.0, 0.0),
    };
    let params = AdaptiveForceParams {
        alpha,
        h0,
        omega_f: spec.omega_f,
        stiffness: Vector3::repeat(k_r),
        // Apparent mass with the other Cartesian axes held stiff: the diagonal of Λ.
        mass: Vector3::new(lambda[(0, 0)], lambda[(1, 1)], lambda[(2, 2)]),
        damping_ratio: p.h_r,
        rotational_stiffness: Vector3::repeat(p.k_rot),
        rotational_damping: Vector3::repeat(p.d_rot),
        force_axes: [true, false, false],
        min_force: 0.5,
        joint_damping: p.joint_damping,
    };
    let mut law = AdaptiveForceTracking::new(&model, model.ee_frame(), params)?;
    let (force, t_step, outer_every) = (p.force, p.t_step, p.outer_every);
    // The law works in base axes: the reference force is rotated into them (the measured
    // wrench is rotated by the adapter); the outer law adapts every `outer_every` periods over
    // that many periods and holds its set-point in between.
    let r_bw = s.base.rotation.inverse();
    let pushing = r_bw * Vector3::new(force.signum(), 0.0, 0.0);
    law.set_supervision(force_stop(
        &model,
        ForceSource::Sensor,
        pushing,
        p.stop_above,
        0.0,
    )?);
    let step = |obs: &Observation| (obs.t / obs.dt).round() as u64;
    let reference = move |obs: &Observation| {
        if step(obs) % outer_every == 0 {
            let f_d_world = Vector3::new(if obs.t >= t_step { force } else { 0.0 }, 0.0, 0.0);
            Ok(ForceReference::track(r_bw * f_d_world))
        } else {
            Ok(ForceReference::held())
        }
    };
    let period = move |obs: &Observation| {
        if step(obs) % outer_every == 0 {
            obs.dt * outer_every as f64
        } else {
            obs.dt
        }
    };
    let world = move |v: &Vector3<f64>| (r_bw.inverse() * v).as_slice().to_vec();
    let fields = move |_: &ForceReference, o: &AdaptiveForceOutput| {
        let t = &o.terms;
        json!({
            "f_desired": world(&t.f_desired),
            "f_filtered": world(&t.f_filtered),
            "f_measured": world(&t.f_measured),
            "g_pf": t.g_pf.as_slice(),
            "g_h": t.g_h.as_slice(),
            "setpoint_base": t.setpoint.as_slice(),
        })
    };
    let mut ctl = LawController::new(&scene, law, reference)?
        .with_period(period)
        .with_log(fields);
    let (mut t, mut f, mut deflection) = (Vec::new(), Vec::new(), Vec::new());
    let mut hook = |sc: &Scene, _: &Observation, _: &[Vec<f64>]| {
        t.push(sc.time());
        f.push(sc.reading(surface).force.x);
        deflection.push(
            sc.element::<BaseSpring>(base_id)
                .map_or(0.0, |b| b.state.0.abs()),
        );
    };
    let opts = o.run_options(SCENARIO.duration, log);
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

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let (omegas, alpha, alpha_gap) = (&p.omega_f, p.alpha, p.alpha_gap);
    let mut specs = Vec::new();
    for base in p.bases.iter().copied() {
        for &omega_f in omegas {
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
            if base == Base::Gap {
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
    // `--out` records the first run (first base, first ω_f, adaptive); `--out-dir` every one.
    for (i, spec) in specs.iter().enumerate() {
        let log = o.run_log(&spec.id(), i == 0);
        results.push(one_run(p, o, &cell, *spec, log)?);
    }
    let runs: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let row = json!({
                "base": r.spec.base.name(),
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
            });
            o.record_run(&r.spec.id(), json!({"base": r.spec.base.name(), "omega_f": r.spec.omega_f, "alpha": r.spec.alpha, "controller": r.spec.law_name()}), row.clone());
            row
        })
        .collect();
    Ok(json!({
        "scenario": SCENARIO.name,
        "runs": runs,
        "paper": {
            "linear_overshoot": "none for every ω_f (Fig. 6)",
            "bandwidth_hz": "2 (vs 0.66 of the earlier method [14])",
            "hardening": "a limited overshoot only at ω_f = 12.56 (Fig. 7)",
            "gap": "overshoots with α = 0.1 (Fig. 8), reduced with α = 0.01 (Fig. 9)",
        },
        "parameters": to_json(p),
    }))
}
