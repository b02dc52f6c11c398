//! `hybrid-press`: the Gen3 under S0 with selected axes presses a stiff wall along the base's
//! x with a force setpoint while its tip slides along y on the wall — hybrid force/motion
//! ([`Selection`](impedance_core::control::Selection)): x force-controlled from the wrist
//! reading, the other five axes compliant. The plant's joints carry uncompensated Coulomb
//! friction, which the force loop's integral has to overcome.
//!
//! The wall (normal −x) stands `wall_offset` beyond the home tip; the reference holds the
//! home pose and moves it `slide` along y between `t_start` and `t_end` (minimum jerk). With
//! `force_control` off the x axis is compliant too and the reference's x is placed
//! `force / k_t` inside the wall: the classic press by stiffness, whose force rests on where
//! the wall was assumed to be.

use super::params::{non_negative, positive, to_json, ScenarioParams};
use super::setup::{max, r6};
use super::{ScenarioOptions, Spec, Variant};
use crate::env::PenaltySurface;
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::runner::{run as run_sim, Observation};
use crate::scene::Scene;
use impedance_core::control::params::{self as law_params, AxisKind, Described, Gain};
use impedance_core::control::params::{Axes, AxesName, ForceSourceName, SelectedAxes};
use impedance_core::control::{CartesianImpedance, PoseReference, TransformTrajectory};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "hybrid-press",
    paper: "none (issue 29: selected axes, closed-loop force tracking)",
    summary: "Gen3 presses a 5 kN/m wall with 10 N along x (force-controlled) while sliding 10 cm along y (impedance), through uncompensated joint friction",
    duration: 5.0,
    variants: &[
        Variant {
            name: "open-loop",
            summary: "the force axis without its integral (the setpoint fed through Jᵀ alone)",
            sets: &[("force_integral", "0")],
        },
        Variant {
            name: "observer",
            summary: "no wrist sensor: the force axis closed on the law's momentum observer",
            sets: &[("force_source", "observer")],
        },
        Variant {
            name: "stiffness",
            summary: "no force axis: the press by stiffness, the reference force/k_t inside the wall",
            sets: &[("force_control", "false")],
        },
    ],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `hybrid-press`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// x force-controlled (true) or compliant with the reference inside the wall (false)
    pub force_control: bool,
    /// force setpoint along x, what the tip exerts on the wall \[N\]
    pub force: f64,
    /// integral gain of the force axis \[1/s\]
    pub force_integral: f64,
    /// proportional gain of the force axis (dimensionless)
    pub force_proportional: f64,
    /// bound of the force axis' integral term \[N\]
    pub force_integral_limit: f64,
    /// the integral advances only while the wall's reaction reaches this \[N\] (0: always)
    pub contact_threshold: f64,
    /// feed the slide's twist and acceleration forward (S0's task dynamics)
    pub feedforward: bool,
    /// where the force axis reads the force: sensor (the wrist's contact wrench) or observer
    /// (the law's momentum observer, no sensor: it also reads the joint friction as contact)
    pub force_source: ForceSourceName,
    /// Cartesian damping along the force axis \[N·s/m\] (its only damping besides the joints')
    pub force_damping: f64,
    /// translational stiffness K_t \[N/m\] (isotropic)
    pub k_t: f64,
    /// rotational stiffness K_o \[N·m/rad\] (isotropic)
    pub k_o: f64,
    /// damping ratio of the compliant axes' Cartesian damping (2 kg, 0.05 kg·m² assumed)
    pub damping_ratio: f64,
    /// joint damping D_n \[N·m·s/rad\] on every joint
    pub joint_damping: f64,
    /// wall stiffness \[N/m\]
    pub wall_stiffness: f64,
    /// wall damping \[N·s/m\]
    pub wall_damping: f64,
    /// the wall's distance beyond the home tip along x \[m\]
    pub wall_offset: f64,
    /// the slide along y \[m\]
    pub slide: f64,
    /// slide start \[s\]
    pub t_start: f64,
    /// slide end \[s\]
    pub t_end: f64,
    /// Coulomb friction of every joint of the simulated Gen3 \[N·m\], not compensated by the law
    pub joint_friction: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            force_control: true,
            force: 10.0,
            force_integral: 10.0,
            force_proportional: 0.0,
            force_integral_limit: 10.0,
            contact_threshold: 1.0,
            feedforward: true,
            force_source: ForceSourceName::Sensor,
            force_damping: 100.0,
            k_t: 400.0,
            k_o: 20.0,
            damping_ratio: 1.0,
            joint_damping: 0.5,
            wall_stiffness: 5000.0,
            wall_damping: 10.0,
            wall_offset: 0.01,
            slide: 0.1,
            t_start: 1.5,
            t_end: 3.5,
            joint_friction: 0.2,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("k_t", self.k_t),
            ("k_o", self.k_o),
            ("wall_stiffness", self.wall_stiffness),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("force", self.force),
            ("force_integral", self.force_integral),
            ("force_proportional", self.force_proportional),
            ("force_integral_limit", self.force_integral_limit),
            ("contact_threshold", self.contact_threshold),
            ("force_damping", self.force_damping),
            ("damping_ratio", self.damping_ratio),
            ("joint_damping", self.joint_damping),
            ("wall_damping", self.wall_damping),
            ("wall_offset", self.wall_offset),
            ("slide", self.slide),
            ("t_start", self.t_start),
            ("joint_friction", self.joint_friction),
        ] {
            non_negative(k, x)?;
        }
        if !(self.t_end > self.t_start) {
            return Err(config("hybrid-press: t_end must come after t_start"));
        }
        Ok(())
    }
}

/// The law: S0 with x of the base force-controlled (or, without force control, plain S0).
fn law_description(p: &Params) -> law_params::Cartesian {
    let d_t = 2.0 * p.damping_ratio * (p.k_t * 2.0_f64).sqrt();
    let d_o = 2.0 * p.damping_ratio * (p.k_o * 0.05_f64).sqrt();
    let mut c = law_params::Cartesian::new(p.k_t, p.k_o);
    c.joint_damping = Gain::Scalar(p.joint_damping);
    c.feedforward = p.feedforward;
    let d_x = if p.force_control {
        p.force_damping
    } else {
        d_t
    };
    c.cartesian_damping = Some(Gain::Vector(vec![d_x, d_t, d_t, d_o, d_o, d_o]));
    if p.force_control {
        let mut s = SelectedAxes::new([
            AxisKind::Force,
            AxisKind::Impedance,
            AxisKind::Impedance,
            AxisKind::Impedance,
            AxisKind::Impedance,
            AxisKind::Impedance,
        ]);
        s.frame = Some(Axes::Named(AxesName::Base));
        s.force = Gain::Vector(vec![p.force, 0.0, 0.0, 0.0, 0.0, 0.0]);
        s.force_integral = Gain::Scalar(p.force_integral);
        s.force_proportional = Gain::Scalar(p.force_proportional);
        s.force_integral_limit = Gain::Scalar(p.force_integral_limit);
        s.force_contact_threshold = Gain::Scalar(p.contact_threshold);
        s.force_source = p.force_source;
        if p.force_source == ForceSourceName::Observer {
            c.supervision = Some(law_params::Supervision::observing(50.0));
        }
        c.selection = Some(s);
    }
    c
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let (mut scene, model, home) = super::setup::gen3_scene(p.joint_friction)?;
    let wall_x = home.translation.vector.x + p.wall_offset;
    let wall = scene.add_surface(PenaltySurface::new(
        "wall",
        Vector3::new(wall_x, home.translation.vector.y, home.translation.vector.z),
        -Vector3::x(),
        0.5,
        p.wall_stiffness,
        p.wall_damping,
    )?);
    let mut start = home;
    if !p.force_control {
        // The press by stiffness: the reference `force / k_t` inside the assumed wall.
        start.translation.vector.x = wall_x + p.force / p.k_t;
    }
    let mut end = start;
    end.translation.vector.y += p.slide;
    let path = TransformTrajectory::new(start, end, p.t_start, p.t_end)?;
    let law = CartesianImpedance::from_params(&model, &law_description(p))?;
    let stream = path;
    let reference = move |obs: &Observation| Ok(PoseReference::from(stream.sample(obs.t)?));
    let mut ctl = LawController::new(&scene, law, reference)?;
    let settle = p.t_start;
    let (mut force_error, mut path_error, mut peak, mut hold) =
        (Vec::new(), Vec::new(), 0.0_f64, Vec::new());
    let mut lost = false;
    let mut failure = None;
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let Some(w) = s.element::<PenaltySurface>(wall) else {
            failure = Some("the wall is missing");
            return;
        };
        let f = w.reading().normal_force;
        peak = peak.max(f);
        let t = s.time();
        if t < settle {
            return;
        }
        lost |= !w.reading().in_contact;
        force_error.push(f - p.force);
        let x = s.ee_pose(0).translation.vector;
        let d = path.sample(t).map_or(x, |r| r.pose.translation.vector);
        path_error.push(((d.y - x.y).powi(2) + (d.z - x.z).powi(2)).sqrt());
        if t >= p.t_end {
            hold.push(f);
        }
    };
    let duration = o.duration.unwrap_or(SCENARIO.duration);
    if !(duration > 0.0) {
        return Err(config("hybrid-press: the duration must be > 0"));
    }
    run_sim(
        &mut scene,
        &mut ctl,
        &o.run_options(duration, o.run_log(RUN_ID, true)),
        Some(&mut hook),
    )?;
    if let Some(why) = failure {
        return Err(config(format!("hybrid-press: {why}")));
    }
    // A run that ends before the slide starts (or ends) has no samples there: those metrics
    // are null.
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let squares: Vec<f64> = force_error.iter().map(|e| e * e).collect();
    let abs: Vec<f64> = force_error.iter().map(|e| e.abs()).collect();
    let metrics = json!({
        "max_force_error_n": (!abs.is_empty()).then(|| r6(max(&abs))),
        "rms_force_error_n": mean(&squares).map(|m| r6(m.sqrt())),
        "mean_force_after_slide_n": mean(&hold).map(r6),
        "peak_force_n": r6(peak),
        "max_path_error_m": (!path_error.is_empty()).then(|| r6(max(&path_error))),
        "contact_lost": lost,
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
