//! `wrist-admittance`: the Gen3 under S0 with an admittance driven by a wrist force/torque
//! sensor — the simulator's measuring flange sensor (the wrench the last joint passes into the
//! end-effector body: contact, the last link's weight and its inertial forces), read in the
//! sensor's own axes with a constant offset added, as a real sensor reports it. The law
//! removes the offset and the weight of the body beyond the sensor from the model
//! (`tool = "body"`), and the admittance (mass, damping ratio, stiffness per axis) displaces
//! the reference that S0's stiff spring tracks.
//!
//! The arm holds its home pose; from `t_push` on a hand pushes the end effector with `push`
//! along y. At rest the tip should yield `push / k + push / K_t` (the admittance's spring in
//! series with S0's); before the push it should not move — without the compensation
//! (`--variant uncompensated`) the link's weight and the offset read as a push.

use super::params::{non_negative, positive, to_json, ScenarioParams};
use super::setup::{max, r6};
use super::{ScenarioOptions, Spec, Variant};
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::runner::{run as run_sim, Observation};
use crate::scene::Scene;
use impedance_core::control::params::{self as law_params, Described, Gain};
use impedance_core::control::params::{Sensor, SensorAdmittance, Tool, ToolName};
use impedance_core::control::{CartesianImpedance, PoseReference};
use impedance_core::spatial::Wrench;
use impedance_core::{frame_placement, Data};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "wrist-admittance",
    paper: "none (issue 29: admittance from a wrist sensor, tool weight and offset removed)",
    summary: "Gen3 yields to a 5 N push through an admittance on its flange F/T reading (offset and the last link's weight removed with the model)",
    duration: 5.0,
    variants: &[Variant {
        name: "uncompensated",
        summary: "the reading taken as it is: the link's weight and the sensor offset act as a push",
        sets: &[("compensate", "false")],
    }],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `wrist-admittance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// remove the sensor offset and the end-effector body's weight (the model's) from the reading
    pub compensate: bool,
    /// the admittance's translational mass \[kg\]
    pub mass: f64,
    /// the admittance's rotational inertia \[kg·m²\]
    pub inertia: f64,
    /// the admittance's translational stiffness k \[N/m\]
    pub stiffness: f64,
    /// the admittance's rotational stiffness \[N·m/rad\]
    pub rotational_stiffness: f64,
    /// the admittance's damping ratio (every axis)
    pub damping_ratio: f64,
    /// S0's translational stiffness K_t \[N/m\] (the inner impedance)
    pub k_t: f64,
    /// S0's rotational stiffness K_o \[N·m/rad\]
    pub k_o: f64,
    /// joint damping D_n \[N·m·s/rad\] on every joint
    pub joint_damping: f64,
    /// the push along y on the end effector \[N\]
    pub push: f64,
    /// when the push starts \[s\]
    pub t_push: f64,
    /// the sensor's offset force, on each of its axes \[N\] (moments: a tenth of it, N·m)
    pub offset: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            compensate: true,
            mass: 2.0,
            inertia: 0.05,
            stiffness: 200.0,
            rotational_stiffness: 10.0,
            damping_ratio: 1.0,
            k_t: 1500.0,
            k_o: 60.0,
            joint_damping: 0.5,
            push: 5.0,
            t_push: 1.0,
            offset: 1.5,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("k_t", self.k_t),
            ("k_o", self.k_o),
            ("stiffness", self.stiffness),
            ("rotational_stiffness", self.rotational_stiffness),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("damping_ratio", self.damping_ratio),
            ("joint_damping", self.joint_damping),
            ("t_push", self.t_push),
        ] {
            non_negative(k, x)?;
        }
        if !(self.push.is_finite() && self.offset.is_finite()) {
            return Err(config("wrist-admittance: push and offset must be finite"));
        }
        Ok(())
    }
}

/// The sensor's offset: `offset` N on each axis, a tenth of it in N·m, signs mixed.
fn offset(p: &Params) -> [f64; 6] {
    let o = p.offset;
    [o, -o, 0.5 * o, 0.1 * o, -0.05 * o, 0.08 * o]
}

/// S0 (critically damped for 2 kg / 0.05 kg·m², feed-forward on) with the admittance.
fn law_description(p: &Params) -> law_params::Cartesian {
    let d_t = 2.0 * (p.k_t * 2.0_f64).sqrt();
    let d_o = 2.0 * (p.k_o * 0.05_f64).sqrt();
    let mut c = law_params::Cartesian::new(p.k_t, p.k_o);
    c.joint_damping = Gain::Scalar(p.joint_damping);
    c.cartesian_damping = Some(Gain::Vector(vec![d_t, d_t, d_t, d_o, d_o, d_o]));
    c.feedforward = true;
    let (m, i, k, kr) = (p.mass, p.inertia, p.stiffness, p.rotational_stiffness);
    let mut a = SensorAdmittance::new(
        Gain::Vector(vec![m, m, m, i, i, i]),
        Gain::Vector(vec![k, k, k, kr, kr, kr]),
    );
    a.damping_ratio = Gain::Scalar(p.damping_ratio);
    a.frame = Some(law_params::Axes::Named(law_params::AxesName::Base));
    a.sensor = Some(Sensor {
        pose: None,
        offset: Gain::Vector(if p.compensate {
            offset(p).to_vec()
        } else {
            vec![0.0; 6]
        }),
        tool: Some(Tool::Named(if p.compensate {
            ToolName::Body
        } else {
            ToolName::None
        })),
    });
    c.admittance = Some(a);
    c
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let (mut scene, model, home) = super::setup::gen3_scene(0.0)?;
    let ee = model.ee_frame();
    scene.schedule_external_force(0, Vector3::new(0.0, p.push, 0.0), p.t_push);
    let law = CartesianImpedance::from_params(&model, &law_description(p))?;
    let reference = move |_: &Observation| Ok(PoseReference::from(home));
    // The sensor: the flange reading in the end effector's axes (the sensor frame), plus its
    // offset — what a wrist F/T sensor between the last joint and its link reports.
    let (sensor_model, mut sensor_data) = (model.clone(), Data::new(&model));
    let bias = offset(p);
    let mut failure = None;
    let sensor = |obs: &Observation, _arm: usize| {
        let r = &obs.robots[0];
        let r_we = match frame_placement(&sensor_model, &mut sensor_data, &r.q, ee) {
            Ok(x) => x.rotation,
            Err(e) => {
                failure.get_or_insert(e.to_string());
                return Wrench::default();
            }
        };
        let r_ew = r_we.inverse();
        Wrench {
            force: r_ew * r.flange.force + Vector3::new(bias[0], bias[1], bias[2]),
            torque: r_ew * r.flange.torque + Vector3::new(bias[3], bias[4], bias[5]),
        }
    };
    let mut ctl = LawController::new(&scene, law, reference)?.with_wrench(sensor);
    let (mut before, mut pushed, mut off_axis) = (Vec::new(), Vec::new(), Vec::new());
    let settled = p.t_push + 0.6 * (o.duration.unwrap_or(SCENARIO.duration) - p.t_push);
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let d = s.ee_pose(0).translation.vector - home.translation.vector;
        let t = s.time();
        if t < p.t_push {
            before.push(d.norm());
        } else if t >= settled {
            pushed.push(d.y);
            off_axis.push((d.x * d.x + d.z * d.z).sqrt());
        }
    };
    let duration = o.duration.unwrap_or(SCENARIO.duration);
    if !(duration > 0.0) {
        return Err(config("wrist-admittance: the duration must be > 0"));
    }
    run_sim(
        &mut scene,
        &mut ctl,
        &o.run_options(duration, o.run_log(RUN_ID, true)),
        Some(&mut hook),
    )?;
    drop(ctl);
    if let Some(e) = failure {
        return Err(config(format!(
            "wrist-admittance: the sensor model failed: {e}"
        )));
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| r6(v.iter().sum::<f64>() / v.len() as f64));
    let expected = p.push / p.stiffness + p.push / p.k_t;
    let metrics = json!({
        "drift_before_push_m": (!before.is_empty()).then(|| r6(max(&before))),
        "displacement_pushed_m": mean(&pushed),
        "expected_displacement_m": r6(expected),
        "off_axis_pushed_m": (!off_axis.is_empty()).then(|| r6(max(&off_axis))),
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
