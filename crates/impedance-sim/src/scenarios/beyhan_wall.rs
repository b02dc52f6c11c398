//! `beyhan-wall` (paper S2): the 3-DOF arm follows Cartesian min-jerk references past a wall at
//! x = 0.42 m, once under joint PID + gravity compensation alone and once with the C-IC
//! admittance outer loop (m = 1, k = 20.25, b = 100.8: ζ = 11.2, ω_n = 4.5), plus ζ = 0.7 and
//! 2.2, all over the same inner loop.

use super::setup::{max, r6};
use super::{Param, Params, ScenarioInfo, ScenarioOptions};
use crate::env::PenaltySurface;
use crate::error::Result;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Controller, Observation, RunOptions};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    ik_3dof, min_jerk, AdmittanceControl, AdmittanceFilter, AdmittanceOutput, ControlLaw, Elbow,
    JointPid, JointPidGains, RobotState, ThreeDofIk,
};
use impedance_core::{crba, Data, Model};
use nalgebra::{Isometry3, Vector3};
use serde_json::json;

pub(crate) const INFO: ScenarioInfo = ScenarioInfo {
    name: "beyhan-wall",
    paper: "S2 (Beyhan & Adar, 3-DOF C-IC against a wall)",
    summary: "PID+GC vs position-based C-IC pushing past a wall at x = 0.42 m; S2 reports 4.954 N vs 3.881 N (−21.66 %)",
    params: &[
        Param { key: "wall_x", default: "0.42", help: "wall position [m] (S2: 42 cm)" },
        Param { key: "wall_stiffness", default: "20000", help: "wall stiffness [N/m] (rigid-ish; S2 gives none)" },
        Param { key: "wall_damping", default: "20", help: "wall damping [N·s/m]" },
        Param { key: "start", default: "0.34,0.0,0.44", help: "start of the reference [m] (S2: x = 34 cm, z = 44 cm)" },
        Param { key: "end", default: "0.48,0.04,0.40", help: "end of the reference [m] (past the wall; contact near t = 5.35 s)" },
        Param { key: "t_move", default: "10", help: "duration of the min-jerk reference [s]" },
        Param { key: "poles", default: "-8,-16,-24", help: "closed-loop poles of each joint's PID loop [1/s] (pole placement on our model)" },
        Param { key: "integral_limit", default: "1.5", help: "anti-windup bound |K_I ∫e| [N·m]" },
        Param { key: "omega_n", default: "4.5", help: "C-IC natural frequency ω_n [rad/s] (S2: 4.5)" },
        Param { key: "zeta", default: "11.2", help: "C-IC damping ratio of the headline run (S2: 11.2)" },
        Param { key: "zeta_sweep", default: "0.7,2.2,11.2", help: "damping ratios of the sweep (S2: 0.7, 2.2, 11.2)" },
        Param { key: "mass", default: "1", help: "C-IC inertia m (S2: 1)" },
        Param { key: "push", default: "0.5", help: "step force of the ζ sweep, pushing the tip towards −x in free space [N]" },
        Param { key: "log_run", default: "cic", help: "which run the MCAP log (--out) records: cic or pid" },
    ],
    duration: 14.0,
};

const L: (f64, f64, f64) = (0.20, 0.30, 0.30);

struct Motion {
    p0: Vector3<f64>,
    p1: Vector3<f64>,
    duration: f64,
}

impl Motion {
    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (s, sd, _) = min_jerk(t / self.duration);
        (
            self.p0 + (self.p1 - self.p0) * s,
            (self.p1 - self.p0) * (sd / self.duration),
        )
    }
}

struct WallController {
    model: Model,
    data: Data,
    law: AdmittanceControl,
    motion: Motion,
    last: Option<AdmittanceOutput>,
}

impl Controller for WallController {
    fn name(&self) -> &str {
        if self.law.has_admittance() {
            "c_ic"
        } else {
            "pid_gc"
        }
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let (p_ref, _) = self.motion.at(obs.t);
        let state = RobotState::new(&r.q, &r.qd).with_wrench(r.wrist);
        let out = self
            .law
            .update(&self.model, &mut self.data, &state, &p_ref, obs.dt)?;
        tau[0].copy_from_slice(out.pid.torque.tau());
        self.last = Some(out);
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let o = self.last.as_ref()?;
        Some(json!({
            "joint_error": &o.pid.error.as_slice()[..3],
            "integral": &o.pid.integral.as_slice()[..3],
            "admittance_displacement": o.displacement.as_slice(),
            "saturated": o.pid.torque.flags.saturated,
        }))
    }

    fn target(&self, _k: usize) -> Option<Isometry3<f64>> {
        let p = self.last.as_ref()?.commanded;
        Some(Isometry3::translation(p.x, p.y, p.z))
    }
}

struct Outcome {
    peak_force: f64,
    z_drift: f64,
}

fn vec3(v: &[f64]) -> Result<Vector3<f64>> {
    if v.len() == 3 {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(crate::error::config(
            "start/end need three comma-separated numbers",
        ))
    }
}

fn one_run(p: &Params, o: &ScenarioOptions, zeta: Option<f64>, log: bool) -> Result<Outcome> {
    let xml = crate::robots::urdf("beyhan_3dof")?;
    let motion = Motion {
        p0: vec3(&p.list("start")?)?,
        p1: vec3(&p.list("end")?)?,
        duration: p.f64_min("t_move", 0.0, false)?,
    };
    let q0 = ik_3dof(L.0, L.1, L.2, &motion.p0, Elbow::Up)?.to_vec();
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    scene.add_robot(
        xml,
        &RobotOptions {
            q0: q0.clone(),
            ..RobotOptions::default()
        },
    )?;
    let wall_x = p.f64("wall_x")?;
    scene.add_surface(PenaltySurface::new(
        "wall",
        Vector3::new(wall_x, 0.0, motion.p0.z),
        -Vector3::x(),
        0.25,
        p.f64_min("wall_stiffness", 0.0, false)?,
        p.f64_min("wall_damping", 0.0, true)?,
    )?);
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    // Pole placement on our model: each joint as the inertia M_ii(q0) (armature included).
    let m = crba(&model, &mut data, &q0)?.into_owned();
    let inertia: Vec<f64> = (0..3).map(|i| m[(i, i)]).collect();
    let poles = p.list("poles")?;
    if poles.len() != 3 {
        return Err(crate::error::config("poles: three numbers"));
    }
    let gains = JointPidGains::pole_placement(&inertia, [poles[0], poles[1], poles[2]])?
        .with_integral_limit(p.f64_min("integral_limit", 0.0, true)?)?;
    let pid = JointPid::new(&model, gains)?;
    let admittance = match zeta {
        Some(z) => Some(AdmittanceFilter::from_natural_frequency(
            p.f64_min("omega_n", 0.0, false)?,
            z,
            p.f64_min("mass", 0.0, false)?,
            3,
        )?),
        None => None,
    };
    let ik = ThreeDofIk {
        links: [L.0, L.1, L.2],
        elbow: Elbow::Up,
    };
    let mut ctl = WallController {
        model,
        data,
        law: AdmittanceControl::new(admittance, ik, pid)?,
        motion,
        last: None,
    };
    let (mut t, mut force, mut z_err) = (Vec::new(), Vec::new(), Vec::new());
    let motion2 = Motion {
        p0: ctl.motion.p0,
        p1: ctl.motion.p1,
        duration: ctl.motion.duration,
    };
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let r = &s.robots[0];
        let x = crate::convert::pose_na(s.world.bodies[r.ee_body()].position())
            * r.model
                .frame(r.ee)
                .map(|f| f.placement())
                .unwrap_or_else(|_| Isometry3::identity());
        let (p_ref, _) = motion2.at(s.time());
        t.push(s.time());
        force.push(s.surfaces[0].reading().normal_force);
        z_err.push(x.translation.z - p_ref.z);
    };
    let opts = o.run_options(INFO.duration, if log { o.out.clone() } else { None });
    run_sim(&mut scene, &mut ctl, &opts, Some(&mut hook))?;
    let contact = force.iter().position(|f| *f > 0.05).unwrap_or(force.len());
    let z_drift = z_err[contact.min(z_err.len())..]
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    Ok(Outcome {
        peak_force: max(&force),
        z_drift,
    })
}

/// The ζ sweep: the arm holds the start pose in free space and, at t = 1 s, a step force
/// `push` acts on its tip along −x. The C-IC lets the tip give way by F/k; the overshoot of
/// that displacement over F/k shows the damping ratio (S2 Fig. 11).
fn push_run(p: &Params, o: &ScenarioOptions, zeta: f64) -> Result<f64> {
    let xml = crate::robots::urdf("beyhan_3dof")?;
    let p0 = vec3(&p.list("start")?)?;
    let q0 = ik_3dof(L.0, L.1, L.2, &p0, Elbow::Up)?.to_vec();
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    scene.add_robot(
        xml,
        &RobotOptions {
            q0: q0.clone(),
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    let m = crba(&model, &mut data, &q0)?.into_owned();
    let poles = p.list("poles")?;
    let gains = JointPidGains::pole_placement(
        &[m[(0, 0)], m[(1, 1)], m[(2, 2)]],
        [poles[0], poles[1], poles[2]],
    )?
    .with_integral_limit(p.f64_min("integral_limit", 0.0, true)?)?;
    let (omega, mass, push) = (
        p.f64_min("omega_n", 0.0, false)?,
        p.f64_min("mass", 0.0, false)?,
        p.f64_min("push", 0.0, false)?,
    );
    let admittance = Some(AdmittanceFilter::from_natural_frequency(
        omega, zeta, mass, 3,
    )?);
    let motion = Motion {
        p0,
        p1: p0,
        duration: 1.0,
    };
    let pid = JointPid::new(&scene.robots[0].model, gains)?;
    let ik = ThreeDofIk {
        links: [L.0, L.1, L.2],
        elbow: Elbow::Up,
    };
    let mut ctl = WallController {
        model,
        data,
        law: AdmittanceControl::new(admittance, ik, pid)?,
        motion,
        last: None,
    };
    let x_start = scene.ee_pose(0).translation.x;
    let mut peak: f64 = 0.0;
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        peak = peak.max(x_start - s.ee_pose(0).translation.x);
    };
    let mut wrapper = crate::runner::FnController(|obs: &Observation, tau: &mut [Vec<f64>]| {
        ctl.control(obs, tau)
    });
    let opts = o.run_options(8.0, None);
    // Apply the push from t = 1 s through the step hook of a first 1-s run, then continue.
    run_sim(
        &mut scene,
        &mut wrapper,
        &RunOptions {
            duration: 1.0,
            ..opts.clone()
        },
        None,
    )?;
    scene.set_external_force(0, Vector3::new(-push, 0.0, 0.0));
    run_sim(
        &mut scene,
        &mut wrapper,
        &RunOptions {
            duration: 7.0,
            ..opts
        },
        Some(&mut hook),
    )?;
    let expected = push / (omega * omega * mass);
    Ok(100.0 * ((peak - expected) / expected).max(0.0))
}

pub(crate) fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let log_pid = p.choice("log_run", &["cic", "pid"])? == "pid";
    let pid = one_run(p, o, None, log_pid)?;
    let zeta = p.f64_min("zeta", 0.0, true)?;
    let cic = one_run(p, o, Some(zeta), !log_pid)?;
    let mut by_zeta = Vec::new();
    for z in p.list("zeta_sweep")? {
        let wall = one_run(p, o, Some(z), false)?;
        by_zeta.push(json!({"zeta": z, "overshoot_pct": r6(push_run(p, o, z)?), "peak_force_n": r6(wall.peak_force)}));
    }
    let reduction = 100.0 * (pid.peak_force - cic.peak_force) / pid.peak_force;
    Ok(json!({
        "scenario": INFO.name,
        "peak_force_pid_n": r6(pid.peak_force),
        "peak_force_cic_n": r6(cic.peak_force),
        "force_reduction_pct": r6(reduction),
        "z_drift_after_contact_pid_m": r6(pid.z_drift),
        "z_drift_after_contact_cic_m": r6(cic.z_drift),
        "overshoot_by_zeta": by_zeta,
        "paper": {"peak_force_pid_n": 4.954, "peak_force_cic_n": 3.881, "force_reduction_pct": 21.66},
        "parameters": p.to_json(),
    }))
}
