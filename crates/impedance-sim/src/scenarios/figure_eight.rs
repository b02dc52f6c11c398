//! `figure-eight`: the Gen3 under S0 tracks a streamed figure-eight in free space (the y-z
//! plane through its home tip, orientation held), with or without the reference's
//! feed-forward, in the impedance or the operational-space mode — what the task dynamics
//! ([`TaskDynamics`](impedance_core::control::TaskDynamics)) change for a moving target.
//!
//! The path is Gerono's lemniscate `y = (s/2) sin θ`, `z = (s/4) sin 2θ` (`s` the size), its
//! phase `θ` brought up to `2π/period` over the first period by a minimum-jerk speed ramp,
//! so the arm starts at rest on the path; the reference carries the path's twist and
//! acceleration (read by the law only with `feedforward` or in the `osc` mode).

use super::params::{non_negative, positive, to_json, ScenarioParams};
use super::setup::{max, r6};
use super::{ScenarioOptions, Spec, Variant};
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::runner::{run as run_sim, Observation};
use crate::scene::Scene;
use impedance_core::control::params::{self as law_params, Described, Gain, TaskMode};
use impedance_core::control::{min_jerk, CartesianImpedance, PoseReference};
use impedance_core::spatial::Twist;
use nalgebra::{Isometry3, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "figure-eight",
    paper: "none (issue 29: streamed references with feed-forward; operational-space control)",
    summary: "Gen3 tracks a streamed 20 cm figure-eight in free space: S0 with or without the feed-forward, or in the operational-space mode",
    duration: 12.0,
    variants: &[
        Variant {
            name: "feedforward",
            summary: "S0 with the reference's twist and acceleration fed forward",
            sets: &[("feedforward", "true")],
        },
        Variant {
            name: "osc",
            summary: "operational-space control (2 kg, 0.05 kg·m² apparent mass per axis)",
            sets: &[("feedforward", "true"), ("mode", "osc")],
        },
    ],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `figure-eight`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// feed the reference's acceleration forward (Jᵀ Λ (a_D − J̇ q̇) + c) and its twist into the
    /// Cartesian damping; false: the pose alone, as plain S0 (the osc mode always feeds forward)
    pub feedforward: bool,
    /// impedance (S0's law) or osc (operational-space control with the apparent mass `osc_mass`)
    pub mode: TaskMode,
    /// period of one figure-eight \[s\] (the first one ramps the speed up)
    pub period: f64,
    /// width of the figure-eight along y \[m\] (its height along z is half)
    pub size: f64,
    /// translational stiffness K_t \[N/m\] (isotropic)
    pub k_t: f64,
    /// rotational stiffness K_o \[N·m/rad\] (isotropic)
    pub k_o: f64,
    /// damping ratio of the Cartesian damping for the apparent masses below
    pub damping_ratio: f64,
    /// translational apparent mass \[kg\]: the osc mode's M_d and the mass the Cartesian damping
    /// is sized for
    pub osc_mass: f64,
    /// rotational apparent mass \[kg·m²\] (as `osc_mass`)
    pub osc_inertia: f64,
    /// joint damping D_n \[N·m·s/rad\] on every joint (the null space's only damping)
    pub joint_damping: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            feedforward: false,
            mode: TaskMode::Impedance,
            period: 4.0,
            size: 0.2,
            k_t: 400.0,
            k_o: 20.0,
            damping_ratio: 1.0,
            osc_mass: 2.0,
            osc_inertia: 0.05,
            joint_damping: 0.5,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("period", self.period),
            ("k_t", self.k_t),
            ("k_o", self.k_o),
            ("osc_mass", self.osc_mass),
            ("osc_inertia", self.osc_inertia),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("size", self.size),
            ("damping_ratio", self.damping_ratio),
            ("joint_damping", self.joint_damping),
        ] {
            non_negative(k, x)?;
        }
        if self.mode == TaskMode::Osc && !self.feedforward {
            return Err(crate::error::SimError::InvalidValue {
                key: "feedforward".into(),
                value: "false".into(),
                reason: "the osc mode always feeds the acceleration forward (set feedforward=true)"
                    .into(),
            });
        }
        Ok(())
    }
}

/// The figure-eight through `home`'s tip: pose, twist and acceleration at `t`.
#[derive(Clone, Copy)]
struct Path {
    home: Isometry3<f64>,
    half: f64,
    omega: f64,
    ramp: f64,
}

impl Path {
    /// `(θ, θ̇, θ̈)`: the speed `θ̇ = ω s(t/T)` with the minimum-jerk `s` over the first period
    /// `T`, then `ω`; `θ` its integral (`∫₀ᵘ s = 2.5u⁴ − 3u⁵ + u⁶`).
    fn phase(&self, t: f64) -> (f64, f64, f64) {
        let (w, tr) = (self.omega, self.ramp);
        if t >= tr {
            return (w * (0.5 * tr + (t - tr)), w, 0.0);
        }
        let u = (t / tr).max(0.0);
        let (s, sd, _) = min_jerk(u);
        let integral = u.powi(4) * (2.5 - 3.0 * u + u * u);
        (w * tr * integral, w * s, w * sd / tr)
    }

    fn at(&self, t: f64) -> PoseReference {
        let (th, thd, thdd) = self.phase(t);
        let a = self.half;
        let (s1, c1) = th.sin_cos();
        let (s2, c2) = (2.0 * th).sin_cos();
        // y = a sin θ, z = (a/2) sin 2θ and their first two derivatives through θ(t).
        let (y, yd, ydd) = (a * s1, a * c1 * thd, a * (c1 * thdd - s1 * thd * thd));
        let (z, zd, zdd) = (
            0.5 * a * s2,
            a * c2 * thd,
            a * (c2 * thdd - 2.0 * s2 * thd * thd),
        );
        let mut pose = self.home;
        pose.translation.vector += Vector3::new(0.0, y, z);
        PoseReference::new(
            pose,
            Twist {
                linear: Vector3::new(0.0, yd, zd),
                angular: Vector3::zeros(),
            },
            Twist {
                linear: Vector3::new(0.0, ydd, zdd),
                angular: Vector3::zeros(),
            },
        )
    }
}

/// The law's description: S0 with the Cartesian damping sized for the apparent masses.
pub(super) fn law_description(p: &Params) -> law_params::Cartesian {
    let d_t = 2.0 * p.damping_ratio * (p.k_t * p.osc_mass).sqrt();
    let d_o = 2.0 * p.damping_ratio * (p.k_o * p.osc_inertia).sqrt();
    let mut c = law_params::Cartesian::new(p.k_t, p.k_o);
    c.joint_damping = Gain::Scalar(p.joint_damping);
    c.cartesian_damping = Some(Gain::Vector(vec![d_t, d_t, d_t, d_o, d_o, d_o]));
    c.mode = p.mode;
    c.feedforward = p.feedforward;
    if p.mode == TaskMode::Osc {
        let (m, i) = (p.osc_mass, p.osc_inertia);
        c.osc_mass = Some(Gain::Vector(vec![m, m, m, i, i, i]));
    }
    c
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let (mut scene, model, home) = super::setup::gen3_scene(0.0)?;
    let path = Path {
        home,
        half: 0.5 * p.size,
        omega: std::f64::consts::TAU / p.period,
        ramp: p.period,
    };
    // The same path for the metrics hook (the reference closure owns its own copy).
    let check = path;
    let law = CartesianImpedance::from_params(&model, &law_description(p))?;
    let feedforward = p.feedforward;
    let reference = move |obs: &Observation| {
        let r = path.at(obs.t);
        // Without the feed-forward the stream is the pose alone (plain S0's reference).
        Ok(if feedforward {
            r
        } else {
            PoseReference::from(r.pose)
        })
    };
    let mut ctl = LawController::new(&scene, law, reference)?;
    let (mut error, mut rotation) = (Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let x = s.ee_pose(0);
        let d = check.at(s.time()).pose;
        error.push((d.translation.vector - x.translation.vector).norm());
        rotation.push(d.rotation.angle_to(&x.rotation));
    };
    let duration = o.duration.unwrap_or(SCENARIO.duration);
    if !(duration > 0.0) {
        return Err(config("figure-eight: the duration must be > 0"));
    }
    run_sim(
        &mut scene,
        &mut ctl,
        &o.run_options(duration, o.run_log(RUN_ID, true)),
        Some(&mut hook),
    )?;
    let rms = (error.iter().map(|e| e * e).sum::<f64>() / error.len().max(1) as f64).sqrt();
    let metrics = json!({
        "max_tracking_error_m": r6(max(&error)),
        "rms_tracking_error_m": r6(rms),
        "max_orientation_error_rad": r6(max(&rotation)),
    });
    o.record_run(RUN_ID, json!({}), metrics.clone());
    let mut out = json!({
        "scenario": SCENARIO.name,
        "paper": {},
        "parameters": to_json(p),
    });
    super::runs::merge(&mut out, metrics);
    Ok(out)
}

/// The id of the scenario's one run.
const RUN_ID: &str = "main";
