//! `kinova-wall` (paper S0): a Kinova Gen3 under the co-stiffness Cartesian impedance moves
//! its tip 5 cm into a skin-like wall (500 N/m, 0.1 N·s/m) placed 10 cm beyond the home tip.

use super::params::{non_negative, positive, to_json, ScenarioParams};
use super::setup::{force_stop, max, mean_after, r6};
use super::{ScenarioOptions, Spec};
use crate::env::PenaltySurface;
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::{JointFriction, RobotOptions};
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, DlsIk, ForceSource, FrictionCompensation,
    FrictionDirection, JointPid, JointPidGains, JointReference, PoseReference, Supervision,
    TransformTrajectory, DEFAULT_TORQUE_EPSILON,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Matrix6, Model, MAX_NV};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "kinova-wall",
    paper: "S0 (MathWorks, Kinova Gen3 Cartesian impedance)",
    summary:
        "Gen3 tip driven 5 cm into a 500 N/m skin 10 cm beyond home; S0 reports ≈ 1 cm and < 6 N",
    duration: 6.0,
    variants: &[],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Which law drives the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum WallLaw {
    /// S0's Cartesian impedance.
    Impedance,
    /// A stiff joint-position PD + gravity along the IK of the same path.
    JointPd,
}

/// How the law compensates the plant's joint friction (`joint_friction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Compensation {
    /// No compensation.
    None,
    /// The known Coulomb friction, the sign of each joint's velocity.
    Velocity,
    /// The same, near rest the sign of the law's own torque.
    Commanded,
}

/// Parameters of `kinova-wall` (defaults: paper S0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// impedance (S0's law) or joint-pd (stiff joint-position PD + gravity)
    pub controller: WallLaw,
    /// translational stiffness K_t [N/m] (isotropic)
    pub k_t: f64,
    /// rotational stiffness K_o [N·m/rad] (isotropic)
    pub k_o: f64,
    /// joint damping D_n [N·m·s/rad] on every joint (stable thanks to the armature)
    pub joint_damping: f64,
    /// translational Cartesian damping [N·s/m] (0: off)
    pub cartesian_damping: f64,
    /// skin stiffness [N/m] (S0: 500)
    pub wall_stiffness: f64,
    /// skin damping [N·s/m] (S0: 0.1)
    pub wall_damping: f64,
    /// wall distance beyond the home tip along x \[m\] (S0: 0.1)
    pub wall_offset: f64,
    /// goal depth inside the wall \[m\] (S0: depthOfIngress = 0.05)
    pub ingress: f64,
    /// trajectory start \[s\] (S0: 0.5)
    pub t_start: f64,
    /// trajectory end \[s\] (S0: 2)
    pub t_end: f64,
    /// joint-pd stiffness [N·m/rad]
    pub pd_kp: f64,
    /// joint-pd damping [N·m·s/rad]
    pub pd_kd: f64,
    /// Rapier solver iterations (no rigid contact here)
    pub solver_iterations: u64,
    /// stop the push when the contact observer's force into the wall exceeds this \[N\] (a
    /// supervision reaction with the damping-only stop; 0: off)
    pub stop_above: f64,
    /// the contact observer's gain K_O \[1/s\] (with `stop_above`)
    pub observer_gain: f64,
    /// Coulomb friction of every joint of the simulated Gen3 \[N·m\] (static level the same;
    /// 0: none, as its URDF)
    pub joint_friction: f64,
    /// the law's compensation of that friction (the known level): none, velocity or commanded
    pub friction_compensation: Compensation,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            controller: WallLaw::Impedance,
            k_t: 125.0,
            k_o: 10.0,
            joint_damping: 5.0,
            cartesian_damping: 0.0,
            wall_stiffness: 500.0,
            wall_damping: 0.1,
            wall_offset: 0.10,
            ingress: 0.05,
            t_start: 0.5,
            t_end: 2.0,
            pd_kp: 400.0,
            pd_kd: 20.0,
            solver_iterations: 1,
            stop_above: 0.0,
            observer_gain: 50.0,
            joint_friction: 0.0,
            friction_compensation: Compensation::None,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("k_t", self.k_t),
            ("k_o", self.k_o),
            ("joint_damping", self.joint_damping),
        ] {
            non_negative(k, x)?;
        }
        non_negative("cartesian_damping", self.cartesian_damping)?;
        positive("wall_stiffness", self.wall_stiffness)?;
        non_negative("wall_damping", self.wall_damping)?;
        positive("wall_offset", self.wall_offset)?;
        non_negative("ingress", self.ingress)?;
        positive("pd_kp", self.pd_kp)?;
        non_negative("pd_kd", self.pd_kd)?;
        non_negative("stop_above", self.stop_above)?;
        non_negative("joint_friction", self.joint_friction)?;
        positive("observer_gain", self.observer_gain)
    }
}

/// The trajectory's `(s, ds/dt)` at `t`, recovered from its position (the interpolation is
/// along a straight line, so the fraction of the way is the same for every coordinate).
fn interpolation_fraction(traj: &TransformTrajectory, t: f64) -> (f64, f64) {
    let d = traj.end().translation.vector - traj.start().translation.vector;
    let n2 = d.norm_squared().max(1e-300);
    // Only a NaN time fails; the runner's times are finite.
    traj.sample(t).map_or((f64::NAN, f64::NAN), |p| {
        (
            (p.pose.translation.vector - traj.start().translation.vector).dot(&d) / n2,
            p.twist.linear.dot(&d) / n2,
        )
    })
}

/// The scene of `kinova-wall` before any controller: the Gen3 at home facing the skin, and
/// the task (what a foreign controller, e.g. through the C ABI, needs to run it).
pub struct WallScene {
    /// The simulated world (robot 0: the Gen3).
    pub scene: Scene,
    /// Index of the skin element.
    pub surface: usize,
    /// The home configuration \[rad\].
    pub q_home: Vec<f64>,
    /// The tip pose at home, `X_WE`.
    pub home: nalgebra::Isometry3<f64>,
    /// The goal, `ingress` beyond the skin.
    pub goal: nalgebra::Isometry3<f64>,
    /// Home → goal between `t_start` and `t_end`.
    pub trajectory: TransformTrajectory,
}

/// Build the scene and task of `kinova-wall` for `p` (the controller is the caller's).
///
/// # Errors
/// Bad parameters, model errors.
pub fn wall_scene(p: &Params) -> Result<WallScene> {
    p.validate()?;
    let xml = crate::robots::urdf("kinova_gen3")?;
    let q_home = super::setup::gen3_home();
    let cfg = SceneConfig {
        solver_iterations: p.solver_iterations.max(1) as usize,
        ..SceneConfig::default()
    };
    let mut scene = Scene::new(cfg)?;
    let friction = if p.joint_friction > 0.0 {
        vec![JointFriction::coulomb_viscous(p.joint_friction, 0.0); q_home.len()]
    } else {
        Vec::new()
    };
    let r = scene.add_robot(
        xml,
        &RobotOptions {
            q0: q_home.clone(),
            friction,
            ..RobotOptions::default()
        },
    )?;
    let model = &scene.robots[r].model;
    let mut data = Data::new(model);
    let home = frame_placement(model, &mut data, &q_home, model.ee_frame())?;
    let wall_point = home.translation.vector + Vector3::new(p.wall_offset, 0.0, 0.0);
    let surface = scene.add_surface(PenaltySurface::new(
        "skin",
        wall_point,
        -Vector3::x(),
        0.5,
        p.wall_stiffness,
        p.wall_damping,
    )?);
    let mut goal = home;
    goal.translation.vector.x += p.wall_offset + p.ingress;
    let trajectory = TransformTrajectory::new(home, goal, p.t_start, p.t_end)?;
    Ok(WallScene {
        scene,
        surface,
        q_home,
        home,
        goal,
        trajectory,
    })
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let WallScene {
        mut scene,
        surface,
        q_home,
        goal,
        trajectory: traj,
        ..
    } = wall_scene(p)?;
    let cfg = scene.config;
    let model = scene.robots[0].model.clone();
    let ee = model.ee_frame();
    let mut data = Data::new(&model);
    // The wall's plane, for the depth of the tip from its pose (the tool sphere's far surface
    // is the end-effector origin): independent of the contact law's own reading.
    let (wall_point, wall_normal) = scene
        .element::<crate::env::PenaltySurface>(surface)
        .map(|w| (w.point(), w.normal()))
        .ok_or_else(|| config("kinova-wall: the wall is missing"))?;
    let mut controller: Box<dyn Controller> = match p.controller {
        WallLaw::Impedance => {
            let spring = SpatialSpring::diagonal(Vector3::repeat(p.k_t), Vector3::repeat(p.k_o))?;
            let mut dc = Matrix6::zeros();
            for i in 0..3 {
                dc[(i, i)] = p.cartesian_damping;
            }
            let gains = CartesianImpedanceGains::new(spring, &vec![p.joint_damping; model.nv()])?
                .with_cartesian_damping(dc)?;
            let mut law =
                CartesianImpedance::new_checked(&model, &mut data, ee, gains, &q_home, cfg.dt)?;
            law.set_supervision(push_stop(p, &model, wall_normal)?);
            law.set_friction(compensation(p, model.nv())?);
            Box::new(LawController::new(
                &scene,
                law,
                move |obs: &Observation| Ok(PoseReference::from(traj.sample(obs.t)?)),
            )?)
        }
        WallLaw::JointPd => {
            let ik = DlsIk {
                max_iterations: 500,
                ..DlsIk::default()
            };
            let sol = ik
                .solve(&model, &mut data, ee, &goal, &q_home)
                .map_err(|_| config("joint-pd: the goal pose has no IK solution"))?;
            let nv = model.nv();
            let gains = JointPidGains::new(&vec![p.pd_kp; nv], &vec![0.0; nv], &vec![p.pd_kd; nv])?;
            let (q0, q1) = (q_home.clone(), sol.q);
            // Joint-space interpolation with the same time scaling as the pose.
            let reference = move |obs: &Observation| {
                let frac = interpolation_fraction(&traj, obs.t);
                let (mut q_d, mut qd_d) = ([0.0; MAX_NV], [0.0; MAX_NV]);
                for i in 0..nv {
                    q_d[i] = q0[i] + frac.0 * (q1[i] - q0[i]);
                    qd_d[i] = frac.1 * (q1[i] - q0[i]);
                }
                Ok(JointReference::new(&q_d[..nv], &qd_d[..nv])?)
            };
            let mut law = JointPid::new(&model, gains)?;
            law.set_supervision(push_stop(p, &model, wall_normal)?);
            law.set_friction(compensation(p, nv)?);
            Box::new(LawController::new(&scene, law, reference)?.named("joint_pd"))
        }
    };
    let (mut t, mut force, mut depth, mut depth_pose) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let c = s.reading(surface);
        t.push(s.time());
        force.push(c.normal_force);
        depth.push(c.penetration);
        let tip = s.ee_pose(0).translation.vector;
        depth_pose.push((-(tip - wall_point).dot(&wall_normal)).max(0.0));
    };
    let duration = o.duration.unwrap_or(SCENARIO.duration);
    let report = run_sim(
        &mut scene,
        controller.as_mut(),
        &o.run_options(duration, o.run_log(RUN_ID, true)),
        Some(&mut hook),
    )?;
    let from = (report.time - 0.5).max(0.0);
    let f_ss = mean_after(&t, &force, from);
    let d_ss = mean_after(&t, &depth, from);
    let d_pose = mean_after(&t, &depth_pose, from);
    // The force law checked with the depth from the tip's pose, not the law's own reading.
    let residual = if f_ss > 0.0 {
        100.0 * (f_ss - p.wall_stiffness * d_pose).abs() / f_ss
    } else {
        f64::NAN
    };
    let metrics = json!({
        "max_contact_force_n": r6(max(&force)),
        "steady_penetration_m": r6(d_ss),
        "steady_penetration_from_pose_m": r6(d_pose),
        "steady_contact_force_n": r6(f_ss),
        "force_model_residual_pct": r6(residual),
        "max_penetration_m": r6(max(&depth)),
    });
    o.record_run(RUN_ID, json!({}), metrics.clone());
    let mut out = json!({
        "scenario": SCENARIO.name,
        "controller": p.controller,
        "duration_s": report.time,
        "paper": {"max_contact_force_n": "< 6", "steady_penetration_m": "≈ 0.01"},
        "parameters": to_json(p),
    });
    super::runs::merge(&mut out, metrics);
    Ok(out)
}

/// With `stop_above` > 0: the contact observer at the tip and a reaction that stops the law
/// when the force the tip exerts into the wall (against its outward `normal`) exceeds it.
fn push_stop(p: &Params, model: &Model, normal: Vector3<f64>) -> Result<Option<Supervision>> {
    force_stop(
        model,
        ForceSource::Observer,
        -normal,
        p.stop_above,
        p.observer_gain,
    )
}

/// The law's compensation of the plant's `joint_friction` (`None` without either).
fn compensation(p: &Params, nv: usize) -> Result<Option<FrictionCompensation>> {
    let direction = match p.friction_compensation {
        Compensation::None => return Ok(None),
        Compensation::Velocity => FrictionDirection::Velocity,
        Compensation::Commanded => FrictionDirection::Commanded {
            torque_epsilon: DEFAULT_TORQUE_EPSILON,
        },
    };
    if p.joint_friction <= 0.0 {
        return Ok(None);
    }
    Ok(Some(
        FrictionCompensation::new(&vec![p.joint_friction; nv], &vec![0.0; nv])?
            .with_direction(direction)?,
    ))
}

/// The id of the scenario's one run.
const RUN_ID: &str = "main";
