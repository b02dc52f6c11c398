//! `frf-mass` (paper S4 §II-A): identify the apparent mass of the impedance-controlled iiwa 14
//! along x. A 0–5.5 Hz chirp drives the impedance set-point `x⁰`, the tip position `x` is
//! measured, the H1 estimate of `X/X⁰` is fitted with a mass–spring–damper, and
//! `M_r = K_r/(2π f_N)²` is compared with the model's apparent mass at that pose.

use super::params::{list, non_negative, positive, to_json, ScenarioParams};
use super::setup::{iiwa_ahead, r6, IiwaAhead};
use super::signals::{h1_estimate, low_frequency_gain, quadrature_frequency};
use super::{ScenarioOptions, Spec, Variant};
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, CartesianOutput, PoseReference,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{
    frame_placement, operational_space_inertia, Data, Matrix6, Model, ReferenceFrame,
};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "frf-mass",
    paper: "S4 §II-A (Roveda et al. 2019, impedance mass identification)",
    summary: "chirp 0–5.5 Hz on the impedance set-point along x; H1 FRF → f_N → M_r = K_r/(2πf_N)²",
    duration: 43.0,
    variants: &[Variant {
        name: "kuka-hold",
        summary: "the other axes held as a KUKA's Cartesian impedance would: 2500 N/m and 200 N·m/rad instead of 20000 and 1000",
        sets: &[("k_hold", "2500"), ("k_rot", "200")],
    }],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `frf-mass` (defaults: paper S4 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// impedance stiffnesses K_r,x [N/m] (S4 Table 1)
    pub k_r: Vec<f64>,
    /// damping ratio: D_r,x = 2 h_r √(K_r M_r) with M_r from the model (S4: 0.5)
    pub h_r: f64,
    /// chirp end frequency [Hz] (S4: 0–5.5 Hz)
    pub f_max: f64,
    /// chirp duration [s] (ours), followed by 3 s at rest
    pub chirp_time: f64,
    /// chirp amplitude [m] (ours)
    pub amplitude: f64,
    /// stiffness holding y and z [N/m] (ours: "held stiff")
    pub k_hold: f64,
    /// rotational stiffness [N·m/rad] (ours)
    pub k_rot: f64,
    /// damping on y and z [N·s/m]
    pub d_hold: f64,
    /// rotational damping [N·m·s/rad]
    pub d_rot: f64,
    /// joint damping [N·m·s/rad] (adds damping, not stiffness)
    pub joint_damping: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            k_r: vec![500.0, 2500.0, 5000.0],
            h_r: 0.5,
            f_max: 5.5,
            chirp_time: 40.0,
            amplitude: 0.005,
            k_hold: 20000.0,
            k_rot: 1000.0,
            d_hold: 400.0,
            d_rot: 20.0,
            joint_damping: 0.0,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        list("k_r", &self.k_r, None, Some(true))?;
        for (k, x) in [
            ("f_max", self.f_max),
            ("chirp_time", self.chirp_time),
            ("amplitude", self.amplitude),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [("k_hold", self.k_hold), ("k_rot", self.k_rot)] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("h_r", self.h_r),
            ("d_hold", self.d_hold),
            ("d_rot", self.d_rot),
            ("joint_damping", self.joint_damping),
        ] {
            non_negative(k, x)?;
        }
        Ok(())
    }
}

const REST: f64 = 3.0;

/// The chirp on the set-point `x⁰` along x \[m\].
fn setpoint(amplitude: f64, rate: f64, chirp_time: f64, t: f64) -> f64 {
    if t < chirp_time {
        amplitude * (core::f64::consts::PI * rate * t * t).sin()
    } else {
        0.0
    }
}

struct Identified {
    k_r: f64,
    f_n: f64,
    m_est: f64,
    m_held: f64,
    m_free: f64,
    m_bare: f64,
    dc_gain: f64,
}

fn identify(
    p: &Params,
    o: &ScenarioOptions,
    xml: &str,
    s: &IiwaAhead,
    k_r: f64,
    log_path: Option<std::path::PathBuf>,
) -> Result<Identified> {
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    let r = scene.add_robot(
        xml,
        &RobotOptions {
            base: s.base,
            q0: s.q0.to_vec(),
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[r].model.clone();
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let lambda =
        operational_space_inertia(&model, &mut data, &s.q0, ee, ReferenceFrame::WorldAligned)?;
    let m_held = lambda[(0, 0)];
    let m_free = lambda.try_inverse().map_or(f64::NAN, |li| 1.0 / li[(0, 0)]);
    // The same without our URDF's armature (rotor inertia), for comparison with S4's robot.
    let bare = model.with_armature(&vec![0.0; model.nv()])?;
    let m_bare = operational_space_inertia(
        &bare,
        &mut Data::new(&bare),
        &s.q0,
        ee,
        ReferenceFrame::WorldAligned,
    )?[(0, 0)];
    let (k_hold, k_rot) = (p.k_hold, p.k_rot);
    let spring =
        SpatialSpring::diagonal(Vector3::new(k_r, k_hold, k_hold), Vector3::repeat(k_rot))?;
    let mut d = Matrix6::zeros();
    d[(0, 0)] = 2.0 * p.h_r * (k_r * m_held).sqrt();
    let d_hold = p.d_hold;
    (d[(1, 1)], d[(2, 2)]) = (d_hold, d_hold);
    let d_rot = p.d_rot;
    for i in 3..6 {
        d[(i, i)] = d_rot;
    }
    let gains = CartesianImpedanceGains::new(spring, &vec![p.joint_damping; model.nv()])?
        .with_cartesian_damping(d)?;
    let dt = scene.config.dt;
    let law = CartesianImpedance::new_checked(&model, &mut data, ee, gains, &s.q0, dt)?;
    let start = frame_placement(&model, &mut data, &s.q0, ee)?;
    let (f_max, chirp_time, amplitude) = (p.f_max, p.chirp_time, p.amplitude);
    let rate = f_max / chirp_time;
    // `(set-point x⁰, measured x)` along base x per step [m].
    let mut record: Vec<(f64, f64)> = Vec::new();
    let rec = &mut record;
    let reference = move |obs: &Observation| {
        let x0 = setpoint(amplitude, rate, chirp_time, obs.t);
        let mut target = start;
        target.translation.vector.x += x0;
        let q = &obs.robots[0].q;
        let x = frame_placement(&model, &mut data, q, model.ee_frame())?
            .translation
            .vector
            .x
            - start.translation.vector.x;
        rec.push((x0, x));
        Ok(PoseReference::from(target))
    };
    let log = move |r: &PoseReference, o: &CartesianOutput| {
        let x0 = r.pose.translation.vector.x - start.translation.vector.x;
        json!({ "setpoint_x": x0, "x": o.tip_pose.translation.vector.x - start.translation.vector.x })
    };
    let mut shaker = LawController::new(&scene, law, reference)?.with_log(log);
    let duration = o.duration.unwrap_or(chirp_time + REST);
    let opts = o.run_options(duration, log_path);
    run_sim(&mut scene, &mut shaker, &opts, None)?;
    drop(shaker);
    let (u, y): (Vec<f64>, Vec<f64>) = record.iter().copied().unzip();
    let frf = h1_estimate(&u, &y, dt, f_max);
    let f_n = quadrature_frequency(&frf).ok_or_else(|| {
        config(format!(
            "K_r = {k_r}: the FRF phase never reaches −90° below {f_max} Hz"
        ))
    })?;
    let dc_gain = low_frequency_gain(&frf, 0.3);
    Ok(Identified {
        k_r,
        f_n,
        m_est: k_r / (2.0 * core::f64::consts::PI * f_n).powi(2),
        m_held,
        m_free,
        m_bare,
        dc_gain,
    })
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let ks = &p.k_r;
    let paper = |k: f64| match k as i64 {
        500 => Some((1.2, 8.8)),
        2500 => Some((3.0, 7.0)),
        5000 => Some((4.3, 6.8)),
        _ => None,
    };
    let xml = crate::robots::urdf("kuka_iiwa14")?;
    let start = iiwa_ahead(&Model::from_urdf_str(xml, Some("ee"))?)?;
    let mut runs = Vec::new();
    for (i, k) in ks.iter().enumerate() {
        // `--out` records the first stiffness; `--out-dir` every one.
        let run_id = format!("k_r={k}");
        let id = identify(p, o, xml, &start, *k, o.run_log(&run_id, i == 0))?;
        let row = json!({
            "k_r": id.k_r,
            "f_n_hz": r6(id.f_n),
            "m_est_kg": r6(id.m_est),
            "m_model_kg": r6(id.m_held),
            "m_model_free_kg": r6(id.m_free),
            "m_model_without_armature_kg": r6(id.m_bare),
            "error_pct": r6(100.0 * (id.m_est - id.m_held) / id.m_held),
            "dc_gain": r6(id.dc_gain),
            "paper_f_n_hz": paper(*k).map(|x| x.0),
            "paper_m_kg": paper(*k).map(|x| x.1),
        });
        o.record_run(&run_id, json!({"k_r": k}), row.clone());
        runs.push(row);
    }
    Ok(json!({
        "scenario": SCENARIO.name,
        "runs": runs,
        "m_model_definition": "Λ_xx = [(J M⁻¹ Jᵀ)⁻¹]_xx: the other Cartesian axes are held stiff (k_hold, k_rot); m_model_free_kg = 1/(Λ⁻¹)_xx is the mass with them free",
        "paper": {"m_kg": [8.8, 7.0, 6.8], "f_n_hz": [1.2, 3.0, 4.3]},
        "parameters": to_json(p),
    }))
}
