//! `frf-mass` (paper S4 §II-A): identify the apparent mass of the impedance-controlled iiwa 14
//! along x. A 0–5.5 Hz chirp drives the impedance set-point `x⁰`, the tip position `x` is
//! measured, the H1 estimate of `X/X⁰` is fitted with a mass–spring–damper, and
//! `M_r = K_r/(2π f_N)²` is compared with the model's apparent mass at that pose.

use super::setup::{iiwa_ahead, r6, IiwaAhead};
use super::signals::{h1_estimate, low_frequency_gain, quadrature_frequency};
use super::{Param, Params, ScenarioInfo, ScenarioOptions};
use crate::error::{config, Result};
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, PoseReference, RobotState,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{
    frame_placement, operational_space_inertia, Data, Matrix6, Model, ReferenceFrame,
};
use nalgebra::{Isometry3, Vector3};
use serde_json::json;

pub(crate) const INFO: ScenarioInfo = ScenarioInfo {
    name: "frf-mass",
    paper: "S4 §II-A (Roveda et al. 2019, impedance mass identification)",
    summary: "chirp 0–5.5 Hz on the impedance set-point along x; H1 FRF → f_N → M_r = K_r/(2πf_N)²",
    params: &[
        Param {
            key: "k_r",
            default: "500,2500,5000",
            help: "impedance stiffnesses K_r,x [N/m] (S4 Table 1)",
        },
        Param {
            key: "h_r",
            default: "0.5",
            help: "damping ratio: D_r,x = 2 h_r √(K_r M_r) with M_r from the model (S4: 0.5)",
        },
        Param {
            key: "f_max",
            default: "5.5",
            help: "chirp end frequency [Hz] (S4: 0–5.5 Hz)",
        },
        Param {
            key: "chirp_time",
            default: "40",
            help: "chirp duration [s] (ours), followed by 3 s at rest",
        },
        Param {
            key: "amplitude",
            default: "0.005",
            help: "chirp amplitude [m] (ours)",
        },
        Param {
            key: "k_hold",
            default: "20000",
            help: "stiffness holding y and z [N/m] (ours: \"held stiff\")",
        },
        Param {
            key: "k_rot",
            default: "1000",
            help: "rotational stiffness [N·m/rad] (ours)",
        },
        Param {
            key: "d_hold",
            default: "400",
            help: "damping on y and z [N·s/m]",
        },
        Param {
            key: "d_rot",
            default: "20",
            help: "rotational damping [N·m·s/rad]",
        },
        Param {
            key: "joint_damping",
            default: "0",
            help: "joint damping [N·m·s/rad] (adds damping, not stiffness)",
        },
    ],
    duration: 43.0,
};

const REST: f64 = 3.0;

struct Shaker {
    model: Model,
    data: Data,
    law: CartesianImpedance,
    start: Isometry3<f64>,
    amplitude: f64,
    rate: f64,
    chirp_time: f64,
    /// `(set-point x⁰, measured x)` along base x per step \[m\].
    record: Vec<(f64, f64)>,
}

impl Shaker {
    fn setpoint(&self, t: f64) -> f64 {
        if t < self.chirp_time {
            self.amplitude * (core::f64::consts::PI * self.rate * t * t).sin()
        } else {
            0.0
        }
    }
}

impl Controller for Shaker {
    fn name(&self) -> &str {
        "cartesian_impedance"
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let x0 = self.setpoint(obs.t);
        let mut target = self.start;
        target.translation.vector.x += x0;
        let x = frame_placement(&self.model, &mut self.data, &r.q, self.model.ee_frame())?
            .translation
            .vector
            .x
            - self.start.translation.vector.x;
        self.record.push((x0, x));
        let out = self.law.update(
            &self.model,
            &mut self.data,
            &RobotState::new(&r.q, &r.qd),
            &PoseReference::from(target),
            obs.dt,
        )?;
        tau[0].copy_from_slice(out.torque.tau());
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let (x0, x) = self.record.last()?;
        Some(json!({ "setpoint_x": x0, "x": x }))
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
    log: bool,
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
    let (k_hold, k_rot) = (
        p.f64_min("k_hold", 0.0, false)?,
        p.f64_min("k_rot", 0.0, false)?,
    );
    let spring =
        SpatialSpring::diagonal(Vector3::new(k_r, k_hold, k_hold), Vector3::repeat(k_rot))?;
    let mut d = Matrix6::zeros();
    d[(0, 0)] = 2.0 * p.f64_min("h_r", 0.0, true)? * (k_r * m_held).sqrt();
    let d_hold = p.f64_min("d_hold", 0.0, true)?;
    (d[(1, 1)], d[(2, 2)]) = (d_hold, d_hold);
    let d_rot = p.f64_min("d_rot", 0.0, true)?;
    for i in 3..6 {
        d[(i, i)] = d_rot;
    }
    let gains = CartesianImpedanceGains::new(
        spring,
        &vec![p.f64_min("joint_damping", 0.0, true)?; model.nv()],
    )?
    .with_cartesian_damping(d)?;
    let dt = scene.config.dt;
    let law = CartesianImpedance::new_checked(&model, &mut data, ee, gains, &s.q0, dt)?;
    let start = frame_placement(&model, &mut data, &s.q0, ee)?;
    let (f_max, chirp_time) = (
        p.f64_min("f_max", 0.0, false)?,
        p.f64_min("chirp_time", 0.0, false)?,
    );
    let mut shaker = Shaker {
        model,
        data,
        law,
        start,
        amplitude: p.f64_min("amplitude", 0.0, false)?,
        rate: f_max / chirp_time,
        chirp_time,
        record: Vec::new(),
    };
    let duration = o.duration.unwrap_or(chirp_time + REST);
    let opts = o.run_options(duration, if log { o.out.clone() } else { None });
    run_sim(&mut scene, &mut shaker, &opts, None)?;
    let (u, y): (Vec<f64>, Vec<f64>) = shaker.record.iter().copied().unzip();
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

pub(crate) fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let ks = p.list("k_r")?;
    if ks.is_empty() || ks.iter().any(|k| !(*k > 0.0)) {
        return Err(config("k_r must list positive stiffnesses [N/m]"));
    }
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
        // The MCAP log (--out) records the first stiffness.
        let id = identify(p, o, xml, &start, *k, i == 0)?;
        runs.push(json!({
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
        }));
    }
    Ok(json!({
        "scenario": INFO.name,
        "runs": runs,
        "m_model_definition": "Λ_xx = [(J M⁻¹ Jᵀ)⁻¹]_xx: the other Cartesian axes are held stiff (k_hold, k_rot); m_model_free_kg = 1/(Λ⁻¹)_xx is the mass with them free",
        "paper": {"m_kg": [8.8, 7.0, 6.8], "f_n_hz": [1.2, 3.0, 4.3]},
        "parameters": p.to_json(),
    }))
}
