//! `one-dof` (paper S0, 1-DOF section): a mass pulled to a set-point by
//! `F_c = K_c (X_d − X_m) − D_c Ẋ_m` under a large seeded random disturbance; sweeps of `K_c`
//! and `D_c` check S0's two claims (more stiffness, less error; less damping, more vibration).

use super::params::{list, non_negative, positive, to_json, ScenarioParams};
use super::setup::{mean_after, r6};
use super::{ScenarioOptions, Spec};
use crate::error::Result;
use crate::plant::Backend;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{ControlLaw, OneDofImpedance, RandomDisturbance, RobotState};
use impedance_core::Data;
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "one-dof",
    paper: "S0 (1-DOF impedance example)",
    summary: "mass–spring–damper impedance with a random disturbance: sweeps of K_c and D_c",
    duration: 10.0,
    variants: &[],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `one-dof` (defaults: paper S0's 1-DOF example where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// moving mass m [kg] (S0 gives none)
    pub mass: f64,
    /// stiffnesses of the K_c sweep [N/m]
    pub k_c_sweep: Vec<f64>,
    /// damping during the K_c sweep [N·s/m]
    pub d_c: f64,
    /// dampings of the D_c sweep [N·s/m]
    pub d_c_sweep: Vec<f64>,
    /// stiffness during the D_c sweep [N/m]
    pub k_c: f64,
    /// set-point step X_d [m] at t = 0.5 s
    pub step: f64,
    /// disturbance standard deviation [N] (large against 1 kg)
    pub disturbance_std: f64,
    /// disturbance hold time [s] (100 Hz band)
    pub disturbance_hold: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mass: 1.0,
            k_c_sweep: vec![25.0, 50.0, 100.0, 200.0, 400.0],
            d_c: 10.0,
            d_c_sweep: vec![20.0, 10.0, 5.0, 2.5, 1.25],
            k_c: 100.0,
            step: 0.1,
            disturbance_std: 5.0,
            disturbance_hold: 0.01,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        positive("mass", self.mass)?;
        non_negative("disturbance_std", self.disturbance_std)?;
        positive("disturbance_hold", self.disturbance_hold)?;
        non_negative("d_c", self.d_c)?;
        non_negative("k_c", self.k_c)?;
        list("k_c_sweep", &self.k_c_sweep, None, None)?;
        list("d_c_sweep", &self.d_c_sweep, None, None)
    }
}

/// A 1-DOF slider for the mass: one prismatic joint along x (our own model).
fn slider(mass: f64) -> String {
    format!(
        r#"<robot name="one_dof">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="mass"><inertial><mass value="{mass}"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="mass"/><axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1e6" velocity="100"/></joint>
  <link name="ee"/><joint name="ee_fixed" type="fixed"><parent link="mass"/><child link="ee"/></joint>
</robot>"#
    )
}

struct Outcome {
    rms_error: f64,
    vibration: f64,
}

/// What every run of the sweeps shares: the mass, the reference step and the disturbance.
#[derive(Debug, Clone, Copy)]
struct Cell {
    mass: f64,
    step: f64,
    std: f64,
    hold: f64,
    seed: u64,
}

/// The law through its one interface plus the disturbance force on the same joint; both are
/// logged on `/controller/one_dof` (`f_c_n`, `disturbance_n`, `x_d_m`).
struct Pulled<'a> {
    model: &'a impedance_core::Model,
    data: Data,
    law: OneDofImpedance,
    disturbance: RandomDisturbance,
    step: f64,
    last: (f64, f64, f64),
    safe_torque: bool,
}

impl Pulled<'_> {
    fn x_d(&self, t: f64) -> f64 {
        if t >= 0.5 {
            self.step
        } else {
            0.0
        }
    }
}

impl Controller for Pulled<'_> {
    fn name(&self) -> &str {
        "one_dof"
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let state = RobotState::new(&r.q, &r.qd);
        let x_d = self.x_d(obs.t);
        let out = self
            .law
            .update(self.model, &mut self.data, &state, &x_d, obs.dt)?;
        let f_c = out.tau()[0];
        self.safe_torque = out.flags.safe_torque;
        let f_dist = self.disturbance.sample(obs.dt)?;
        tau[0][0] = f_c + f_dist;
        self.last = (f_c, f_dist, x_d);
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let (f_c, d, x_d) = self.last;
        Some(json!({"f_c_n": f_c, "disturbance_n": d, "x_d_m": x_d}))
    }

    fn safe_torque(&self) -> bool {
        self.safe_torque
    }
}

fn one_run(
    c: Cell,
    k: f64,
    d: f64,
    o: &ScenarioOptions,
    id: &str,
    primary: bool,
) -> Result<Outcome> {
    let Cell {
        mass,
        step,
        std,
        hold,
        seed,
    } = c;
    let mut scene = Scene::new(SceneConfig {
        gravity: Vector3::zeros(),
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    scene.add_robot(&slider(mass), &RobotOptions::default())?;
    let model = scene.robots[0].model.clone();
    let mut ctl = Pulled {
        model: &model,
        data: Data::new(&model),
        law: OneDofImpedance::new(k, d)?,
        disturbance: RandomDisturbance::new(seed, std, hold)?,
        step,
        last: (0.0, 0.0, 0.0),
        safe_torque: false,
    };
    let x_d = |t: f64| if t >= 0.5 { step } else { 0.0 };
    let (mut t, mut e) = (Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let (mut q, mut qd) = ([0.0], [0.0]);
        s.robots[0].read_state(&s.world, &mut q, &mut qd);
        t.push(s.time());
        e.push(x_d(s.time()) - q[0]);
    };
    let opts = o.run_options(SCENARIO.duration, o.run_log(id, primary));
    run_sim(&mut scene, &mut ctl, &opts, Some(&mut hook))?;
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt();
    // Vibration: spread of the error once the step has settled (t > 2 s).
    let mean = mean_after(&t, &e, 2.0);
    let late: Vec<f64> = t
        .iter()
        .zip(&e)
        .filter(|(ti, _)| **ti >= 2.0)
        .map(|(_, x)| (x - mean) * (x - mean))
        .collect();
    let vibration = (late.iter().sum::<f64>() / late.len().max(1) as f64).sqrt();
    o.record_run(
        id,
        json!({"k_c": k, "d_c": d}),
        json!({"rms_error_m": r6(rms), "oscillation_amplitude_m": r6(vibration)}),
    );
    Ok(Outcome {
        rms_error: rms,
        vibration,
    })
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let (mass, step, std, hold) = (p.mass, p.step, p.disturbance_std, p.disturbance_hold);
    let seed = o.seed.unwrap_or(1);
    let (d_fixed, k_fixed) = (p.d_c, p.k_c);
    let cell = Cell {
        mass,
        step,
        std,
        hold,
        seed,
    };
    let mut by_k = Vec::new();
    for (i, k) in p.k_c_sweep.iter().copied().enumerate() {
        // The same disturbance sequence in every run (same seed): only the gains change.
        let out = one_run(cell, k, d_fixed, o, &format!("k_c_sweep-{k}"), i == 0)?;
        by_k.push(json!({"k_c": k, "rms_error_m": r6(out.rms_error)}));
    }
    let mut by_d = Vec::new();
    for &d in &p.d_c_sweep {
        let out = one_run(cell, k_fixed, d, o, &format!("d_c_sweep-{d}"), false)?;
        by_d.push(json!({"d_c": d, "oscillation_amplitude_m": r6(out.vibration)}));
    }
    let err: Vec<f64> = by_k
        .iter()
        .map(|v| v["rms_error_m"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let vib: Vec<f64> = by_d
        .iter()
        .map(|v| v["oscillation_amplitude_m"].as_f64().unwrap_or(f64::NAN))
        .collect();
    Ok(json!({
        "scenario": SCENARIO.name,
        "rms_error_by_kc": by_k,
        "vibration_by_dc": by_d,
        "rms_error_strictly_decreasing_in_kc": err.windows(2).all(|w| w[1] < w[0]),
        "vibration_increasing_as_dc_decreases": vib.windows(2).all(|w| w[1] > w[0]),
        "paper": {"claims": ["increasing K_c lowers the motion error", "decreasing D_c raises the vibration"]},
        "seed": seed,
        "parameters": to_json(p),
    }))
}
