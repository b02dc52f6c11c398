//! `beyhan-wall` (paper S2): the 3-DOF arm follows Cartesian min-jerk references past a wall at
//! x = 0.42 m, once under joint PID + gravity compensation alone and once with the C-IC
//! admittance outer loop (m = 1, k = 20.25, b = 100.8: ζ = 11.2, ω_n = 4.5), plus ζ = 0.7 and
//! 2.2, all over the same inner loop.

use super::params::{list, non_negative, positive, to_json, ScenarioParams};
use super::setup::{force_stop, max, r6};
use super::{ScenarioOptions, Spec, Variant};
use crate::env::PenaltySurface;
use crate::error::Result;
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    ik_3dof, min_jerk, AdmittanceControl, AdmittanceFilter, Elbow, ForceSource, JointPid,
    JointPidGains, ThreeDofIk,
};
use impedance_core::{crba, Data};
use nalgebra::{Isometry3, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "beyhan-wall",
    paper: "S2 (Beyhan & Adar, 3-DOF C-IC against a wall)",
    summary: "PID+GC vs position-based C-IC pushing past a wall at x = 0.42 m; S2 reports 4.954 N vs 3.881 N (−21.66 %)",
    duration: 14.0,
    variants: &[
        Variant {
            name: "s2-poles",
            summary: "each joint's PID placed at S2's own closed-loop poles s = −0.23, −5.4, −16.5 (S2 eq. 23), on our model",
            sets: &[("poles", "-0.23,-5.4,-16.5")],
        },
        Variant {
            name: "s2-poles-no-integral",
            summary: "S2's poles as in s2-poles, with the integral action held at zero (integral_limit = 0)",
            sets: &[("poles", "-0.23,-5.4,-16.5"), ("integral_limit", "0")],
        },
    ],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Which run the MCAP log records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum LogRun {
    /// The C-IC run.
    Cic,
    /// The PID + GC run.
    Pid,
}

/// Parameters of `beyhan-wall` (defaults: paper S2 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// wall position [m] (S2: 42 cm)
    pub wall_x: f64,
    /// wall stiffness [N/m] (rigid-ish; S2 gives none)
    pub wall_stiffness: f64,
    /// wall damping [N·s/m]
    pub wall_damping: f64,
    /// start of the reference [m] (S2: x = 34 cm, z = 44 cm)
    pub start: [f64; 3],
    /// end of the reference [m] (past the wall; contact near t = 5.35 s)
    pub end: [f64; 3],
    /// duration of the min-jerk reference [s]
    pub t_move: f64,
    /// closed-loop poles of each joint's PID loop [1/s] (pole placement on our model)
    pub poles: [f64; 3],
    /// anti-windup bound |K_I ∫e| [N·m]
    pub integral_limit: f64,
    /// C-IC natural frequency ω_n [rad/s] (S2: 4.5)
    pub omega_n: f64,
    /// C-IC damping ratio of the headline run (S2: 11.2)
    pub zeta: f64,
    /// damping ratios of the sweep (S2: 0.7, 2.2, 11.2)
    pub zeta_sweep: Vec<f64>,
    /// C-IC inertia m [kg] (S2: 1)
    pub mass: f64,
    /// step force of the ζ sweep, pushing the tip towards −x in free space [N]
    pub push: f64,
    /// which run the MCAP log (--out) records: cic or pid
    pub log_run: LogRun,
    /// stop the wall runs' law when the contact observer's force into the wall (+x) exceeds
    /// this \[N\] (a supervision reaction with the damping-only stop; 0: off)
    pub stop_above: f64,
    /// the contact observer's gain K_O \[1/s\] (with `stop_above`)
    pub observer_gain: f64,
    /// physics substeps per 1 ms control period (the stiff wall's impact peak converges with
    /// more; EXPERIMENTS.md, "Backends")
    pub substeps: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            wall_x: 0.42,
            wall_stiffness: 20000.0,
            wall_damping: 20.0,
            start: [0.34, 0.0, 0.44],
            end: [0.48, 0.04, 0.40],
            t_move: 10.0,
            poles: [-8.0, -16.0, -24.0],
            integral_limit: 1.5,
            omega_n: 4.5,
            zeta: 11.2,
            zeta_sweep: vec![0.7, 2.2, 11.2],
            mass: 1.0,
            push: 0.5,
            log_run: LogRun::Cic,
            stop_above: 0.0,
            observer_gain: 50.0,
            substeps: 1,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("wall_stiffness", self.wall_stiffness),
            ("t_move", self.t_move),
            ("omega_n", self.omega_n),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("mass", self.mass),
            ("push", self.push),
            ("observer_gain", self.observer_gain),
        ] {
            positive(k, x)?;
        }
        non_negative("stop_above", self.stop_above)?;
        super::params::substeps("substeps", self.substeps)?;
        for (k, x) in [
            ("wall_damping", self.wall_damping),
            ("integral_limit", self.integral_limit),
            ("zeta", self.zeta),
        ] {
            non_negative(k, x)?;
        }
        list("poles", &self.poles, Some(3), Some(false))?;
        list("zeta_sweep", &self.zeta_sweep, None, None)?;
        if self.wall_x.is_finite() {
            Ok(())
        } else {
            Err(crate::SimError::InvalidValue {
                key: "wall_x".into(),
                value: self.wall_x.to_string(),
                reason: "a finite number".into(),
            })
        }
    }
}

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

/// The C-IC (with an admittance filter) or PID + GC (without) towards the motion.
fn controller(
    scene: &Scene,
    law: AdmittanceControl,
    motion: Motion,
) -> Result<LawController<'static, AdmittanceControl>> {
    let name = if law.has_admittance() {
        "c_ic"
    } else {
        "pid_gc"
    };
    Ok(
        LawController::new(scene, law, move |obs: &Observation| Ok(motion.at(obs.t).0))?
            .named(name),
    )
}

struct Outcome {
    peak_force: f64,
    z_drift: f64,
}

/// The 3-DOF arm with its tip at `start` (closed-form IK, elbow up), in a scene of its own.
fn arm_at(start: &Vector3<f64>, substeps: u64) -> Result<(Scene, Vec<f64>)> {
    let q0 = ik_3dof(L.0, L.1, L.2, start, Elbow::Up)?.to_vec();
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        substeps: substeps as usize,
        ..SceneConfig::default()
    })?;
    scene.add_robot(
        crate::robots::urdf("beyhan_3dof")?,
        &RobotOptions {
            q0: q0.clone(),
            ..RobotOptions::default()
        },
    )?;
    Ok((scene, q0))
}

/// The C-IC with damping ratio `zeta` (`None`: PID + GC alone) over the joint PID whose gains
/// place each joint's poles on our model at `q0` (each joint as the inertia `M_ii(q0)`,
/// armature included).
fn c_ic(p: &Params, scene: &Scene, q0: &[f64], zeta: Option<f64>) -> Result<AdmittanceControl> {
    let model = &scene.robots[0].model;
    let m = crba(model, &mut Data::new(model), q0)?.into_owned();
    let poles = p.poles;
    let gains = JointPidGains::pole_placement(
        &[m[(0, 0)], m[(1, 1)], m[(2, 2)]],
        [poles[0], poles[1], poles[2]],
    )?
    .with_integral_limit(p.integral_limit)?;
    let admittance = match zeta {
        Some(z) => Some(AdmittanceFilter::from_natural_frequency(
            p.omega_n, z, p.mass, 3,
        )?),
        None => None,
    };
    let ik = ThreeDofIk {
        links: [L.0, L.1, L.2],
        elbow: Elbow::Up,
    };
    Ok(AdmittanceControl::new(
        admittance,
        ik,
        JointPid::new(model, gains)?,
    )?)
}

fn one_run(
    p: &Params,
    o: &ScenarioOptions,
    zeta: Option<f64>,
    id: &str,
    primary: bool,
) -> Result<Outcome> {
    let motion = Motion {
        p0: Vector3::from(p.start),
        p1: Vector3::from(p.end),
        duration: p.t_move,
    };
    let (mut scene, q0) = arm_at(&motion.p0, p.substeps)?;
    let wall_x = p.wall_x;
    let surface = scene.add_surface(PenaltySurface::new(
        "wall",
        Vector3::new(wall_x, 0.0, motion.p0.z),
        -Vector3::x(),
        0.25,
        p.wall_stiffness,
        p.wall_damping,
    )?);
    let mut law = c_ic(p, &scene, &q0, zeta)?;
    law.set_supervision(force_stop(
        &scene.robots[0].model,
        ForceSource::Observer,
        Vector3::x(),
        p.stop_above,
        p.observer_gain,
    )?);
    let motion2 = Motion {
        p0: motion.p0,
        p1: motion.p1,
        duration: motion.duration,
    };
    let mut ctl = controller(&scene, law, motion)?;
    let (mut t, mut force, mut z_err) = (Vec::new(), Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let r = &s.robots[0];
        let x = crate::convert::pose_na(s.world.bodies[r.ee_body()].position())
            * r.model
                .frame(r.ee)
                .map(|f| f.placement())
                .unwrap_or_else(|_| Isometry3::identity());
        let (p_ref, _) = motion2.at(s.time());
        t.push(s.time());
        force.push(s.reading(surface).normal_force);
        z_err.push(x.translation.z - p_ref.z);
    };
    let opts = o.run_options(SCENARIO.duration, o.run_log(id, primary));
    run_sim(&mut scene, &mut ctl, &opts, Some(&mut hook))?;
    let contact = force.iter().position(|f| *f > 0.05).unwrap_or(force.len());
    let z_drift = z_err[contact.min(z_err.len())..]
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    o.record_run(
        id,
        json!({"controller": if zeta.is_some() { "c_ic" } else { "pid_gc" }, "zeta": zeta}),
        json!({"peak_force_n": r6(max(&force)), "z_drift_after_contact_m": r6(z_drift)}),
    );
    Ok(Outcome {
        peak_force: max(&force),
        z_drift,
    })
}

/// The ζ sweep: the arm holds the start pose in free space and, at t = 1 s, a step force
/// `push` acts on its tip along −x. The C-IC lets the tip give way by F/k; the overshoot of
/// that displacement over F/k shows the damping ratio (S2 Fig. 11).
fn push_run(p: &Params, o: &ScenarioOptions, zeta: f64) -> Result<f64> {
    let p0 = Vector3::from(p.start);
    let (mut scene, q0) = arm_at(&p0, p.substeps)?;
    let (omega, mass, push) = (p.omega_n, p.mass, p.push);
    let motion = Motion {
        p0,
        p1: p0,
        duration: 1.0,
    };
    let mut ctl = controller(&scene, c_ic(p, &scene, &q0, Some(zeta))?, motion)?;
    let x_start = scene.ee_pose(0).translation.x;
    let mut peak: f64 = 0.0;
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        if s.time() > PUSH_AT {
            peak = peak.max(x_start - s.ee_pose(0).translation.x);
        }
    };
    // One run: the push (logged in the ideal contact wrench) acts from t = 1 s.
    scene.schedule_external_force(0, Vector3::new(-push, 0.0, 0.0), PUSH_AT);
    let id = format!("push-zeta={zeta}");
    let opts = o.run_options(8.0, o.run_log(&id, false));
    run_sim(&mut scene, &mut ctl, &opts, Some(&mut hook))?;
    let expected = push / (omega * omega * mass);
    let overshoot = 100.0 * ((peak - expected) / expected).max(0.0);
    o.record_run(
        &id,
        json!({"zeta": zeta, "push_n": push, "push_at_s": PUSH_AT}),
        json!({"peak_displacement_m": r6(peak), "expected_displacement_m": r6(expected), "overshoot_pct": r6(overshoot)}),
    );
    Ok(overshoot)
}

/// When the step force of the ζ runs starts \[s\].
const PUSH_AT: f64 = 1.0;

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let log_pid = p.log_run == LogRun::Pid;
    let pid = one_run(p, o, None, "pid_gc", log_pid)?;
    let zeta = p.zeta;
    let cic = one_run(p, o, Some(zeta), "c_ic", !log_pid)?;
    let mut by_zeta = Vec::new();
    for &z in &p.zeta_sweep {
        let wall = one_run(p, o, Some(z), &format!("wall-zeta={z}"), false)?;
        by_zeta.push(json!({"zeta": z, "overshoot_pct": r6(push_run(p, o, z)?), "peak_force_n": r6(wall.peak_force)}));
    }
    let reduction = 100.0 * (pid.peak_force - cic.peak_force) / pid.peak_force;
    Ok(json!({
        "scenario": SCENARIO.name,
        "peak_force_pid_n": r6(pid.peak_force),
        "peak_force_cic_n": r6(cic.peak_force),
        "force_reduction_pct": r6(reduction),
        "z_drift_after_contact_pid_m": r6(pid.z_drift),
        "z_drift_after_contact_cic_m": r6(cic.z_drift),
        "overshoot_by_zeta": by_zeta,
        "paper": {"peak_force_pid_n": 4.954, "peak_force_cic_n": 3.881, "force_reduction_pct": 21.66},
        "parameters": to_json(p),
    }))
}
