//! `kinova-wall` (paper S0): a Kinova Gen3 under the co-stiffness Cartesian impedance moves
//! its tip 5 cm into a skin-like wall (500 N/m, 0.1 N·s/m) placed 10 cm beyond the home tip.

use super::setup::{max, mean_after, r6};
use super::{Param, Params, ScenarioInfo, ScenarioOptions};
use crate::env::PenaltySurface;
use crate::error::{config, Result};
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, CartesianOutput, ControlLaw, DlsIk, JointPid,
    JointPidGains, JointReference, PoseReference, RobotState, TransformTrajectory,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Matrix6, Model};
use nalgebra::{Isometry3, Vector3};
use serde_json::json;

pub(crate) const INFO: ScenarioInfo = ScenarioInfo {
    name: "kinova-wall",
    paper: "S0 (MathWorks, Kinova Gen3 Cartesian impedance)",
    summary:
        "Gen3 tip driven 5 cm into a 500 N/m skin 10 cm beyond home; S0 reports ≈ 1 cm and < 6 N",
    params: &[
        Param {
            key: "controller",
            default: "impedance",
            help: "impedance (S0's law) or joint-pd (stiff joint-position PD + gravity)",
        },
        Param {
            key: "k_t",
            default: "125",
            help: "translational stiffness K_t [N/m] (isotropic)",
        },
        Param {
            key: "k_o",
            default: "10",
            help: "rotational stiffness K_o [N·m/rad] (isotropic)",
        },
        Param {
            key: "joint_damping",
            default: "5",
            help: "joint damping D_n [N·m·s/rad] on every joint (stable thanks to the armature)",
        },
        Param {
            key: "cartesian_damping",
            default: "0",
            help: "translational Cartesian damping [N·s/m] (0: off)",
        },
        Param {
            key: "wall_stiffness",
            default: "500",
            help: "skin stiffness [N/m] (S0: 500)",
        },
        Param {
            key: "wall_damping",
            default: "0.1",
            help: "skin damping [N·s/m] (S0: 0.1)",
        },
        Param {
            key: "wall_offset",
            default: "0.10",
            help: "wall distance beyond the home tip along x [m] (S0: 0.1)",
        },
        Param {
            key: "ingress",
            default: "0.05",
            help: "goal depth inside the wall [m] (S0: depthOfIngress = 0.05)",
        },
        Param {
            key: "t_start",
            default: "0.5",
            help: "trajectory start [s] (S0: 0.5)",
        },
        Param {
            key: "t_end",
            default: "2.0",
            help: "trajectory end [s] (S0: 2)",
        },
        Param {
            key: "pd_kp",
            default: "400",
            help: "joint-pd stiffness [N·m/rad]",
        },
        Param {
            key: "pd_kd",
            default: "20",
            help: "joint-pd damping [N·m·s/rad]",
        },
        Param {
            key: "solver_iterations",
            default: "1",
            help: "Rapier solver iterations (no rigid contact here)",
        },
    ],
    duration: 6.0,
};

enum Law {
    Impedance(Box<CartesianImpedance>),
    JointPd {
        pid: Box<JointPid>,
        q0: Vec<f64>,
        q1: Vec<f64>,
    },
}

struct WallController {
    model: Model,
    data: Data,
    law: Law,
    traj: TransformTrajectory,
    last: Option<CartesianOutput>,
    target: Isometry3<f64>,
}

impl Controller for WallController {
    fn name(&self) -> &str {
        match self.law {
            Law::Impedance(_) => "cartesian_impedance",
            Law::JointPd { .. } => "joint_pd",
        }
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let state = RobotState::new(&r.q, &r.qd).with_wrench(r.wrist);
        let point = self.traj.sample(obs.t);
        self.target = point.pose;
        match &mut self.law {
            Law::Impedance(c) => {
                let out = c.update(
                    &self.model,
                    &mut self.data,
                    &state,
                    &PoseReference::from(point),
                    obs.dt,
                )?;
                tau[0].copy_from_slice(out.torque.tau());
                self.last = Some(out);
            }
            Law::JointPd { pid, q0, q1 } => {
                // Joint-space interpolation with the same time scaling as the pose.
                let frac = interpolation_fraction(&self.traj, obs.t);
                let q_d: Vec<f64> = q0
                    .iter()
                    .zip(q1.iter())
                    .map(|(a, b)| a + frac.0 * (b - a))
                    .collect();
                let qd_d: Vec<f64> = q0
                    .iter()
                    .zip(q1.iter())
                    .map(|(a, b)| frac.1 * (b - a))
                    .collect();
                let reference = JointReference::new(&q_d, &qd_d)?;
                let out = pid.update(&self.model, &mut self.data, &state, &reference, obs.dt)?;
                tau[0].copy_from_slice(out.torque.tau());
            }
        }
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let o = self.last.as_ref()?;
        Some(json!({
            "pose_error": o.pose_error.as_slice(),
            "spring_energy": o.spring_energy,
            "wrench_world": o.wrench_world.to_vector6().as_slice(),
            "tau_stiffness": &o.torque.stiffness.as_slice()[..o.torque.nv],
            "tau_damping": &o.torque.damping.as_slice()[..o.torque.nv],
            "tau_gravity": &o.torque.gravity.as_slice()[..o.torque.nv],
            "saturated": o.torque.flags.saturated,
            "safe_torque": o.torque.flags.safe_torque,
        }))
    }

    fn target(&self, _k: usize) -> Option<Isometry3<f64>> {
        Some(self.target)
    }
}

/// The trajectory's `(s, ds/dt)` at `t`, recovered from its position (the interpolation is
/// along a straight line, so the fraction of the way is the same for every coordinate).
fn interpolation_fraction(traj: &TransformTrajectory, t: f64) -> (f64, f64) {
    let d = traj.end().translation.vector - traj.start().translation.vector;
    let p = traj.sample(t);
    let n2 = d.norm_squared().max(1e-300);
    (
        (p.pose.translation.vector - traj.start().translation.vector).dot(&d) / n2,
        p.twist.linear.dot(&d) / n2,
    )
}

pub(crate) fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let xml = crate::robots::urdf("kinova_gen3")?;
    let q_home: Vec<f64> = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let cfg = SceneConfig {
        solver_iterations: p.usize("solver_iterations")?.max(1),
        ..SceneConfig::default()
    };
    let mut scene = Scene::new(cfg)?;
    let r = scene.add_robot(
        xml,
        &RobotOptions {
            q0: q_home.clone(),
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[r].model.clone();
    let ee = model.ee_frame();
    let mut data = Data::new(&model);
    let x_home = frame_placement(&model, &mut data, &q_home, ee)?;
    let offset = p.f64_min("wall_offset", 0.0, false)?;
    let ingress = p.f64_min("ingress", 0.0, true)?;
    let k_wall = p.f64_min("wall_stiffness", 0.0, false)?;
    let c_wall = p.f64_min("wall_damping", 0.0, true)?;
    let wall_point = x_home.translation.vector + Vector3::new(offset, 0.0, 0.0);
    scene.add_surface(PenaltySurface::new(
        "skin",
        wall_point,
        -Vector3::x(),
        0.5,
        k_wall,
        c_wall,
    )?);
    let mut goal = x_home;
    goal.translation.vector.x += offset + ingress;
    let traj = TransformTrajectory::new(x_home, goal, p.f64("t_start")?, p.f64("t_end")?)?;
    let controller_kind = p.choice("controller", &["impedance", "joint-pd"])?;
    let law = if controller_kind == "impedance" {
        let spring = SpatialSpring::diagonal(
            Vector3::repeat(p.f64_min("k_t", 0.0, true)?),
            Vector3::repeat(p.f64_min("k_o", 0.0, true)?),
        )?;
        let cd = p.f64_min("cartesian_damping", 0.0, true)?;
        let mut dc = Matrix6::zeros();
        for i in 0..3 {
            dc[(i, i)] = cd;
        }
        let gains = CartesianImpedanceGains::new(
            spring,
            &vec![p.f64_min("joint_damping", 0.0, true)?; model.nv()],
        )?
        .with_cartesian_damping(dc)?;
        let c = CartesianImpedance::new_checked(&model, &mut data, ee, gains, &q_home, cfg.dt)?;
        Law::Impedance(Box::new(c))
    } else {
        let ik = DlsIk {
            max_iterations: 500,
            ..DlsIk::default()
        };
        let sol = ik
            .solve(&model, &mut data, ee, &goal, &q_home)
            .map_err(|_| config("joint-pd: the goal pose has no IK solution"))?;
        let (kp, kd) = (
            p.f64_min("pd_kp", 0.0, false)?,
            p.f64_min("pd_kd", 0.0, true)?,
        );
        let gains = JointPidGains::new(
            &vec![kp; model.nv()],
            &vec![0.0; model.nv()],
            &vec![kd; model.nv()],
        )?;
        Law::JointPd {
            pid: Box::new(JointPid::new(&model, gains)?),
            q0: q_home.clone(),
            q1: sol.q.as_slice()[..model.nv()].to_vec(),
        }
    };
    let mut controller = WallController {
        model: model.clone(),
        data,
        law,
        traj,
        last: None,
        target: x_home,
    };
    let (mut t, mut force, mut depth) = (Vec::new(), Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let c = s.surfaces[0].reading();
        t.push(s.time());
        force.push(c.normal_force);
        depth.push(c.penetration);
    };
    let duration = o.duration.unwrap_or(INFO.duration);
    let report = run_sim(
        &mut scene,
        &mut controller,
        &o.run_options(duration, o.out.clone()),
        Some(&mut hook),
    )?;
    let from = (report.time - 0.5).max(0.0);
    let f_ss = mean_after(&t, &force, from);
    let d_ss = mean_after(&t, &depth, from);
    let residual = if f_ss > 0.0 {
        100.0 * (f_ss - k_wall * d_ss).abs() / f_ss
    } else {
        f64::NAN
    };
    Ok(json!({
        "scenario": INFO.name,
        "controller": controller_kind,
        "max_contact_force_n": r6(max(&force)),
        "steady_penetration_m": r6(d_ss),
        "steady_contact_force_n": r6(f_ss),
        "force_model_residual_pct": r6(residual),
        "max_penetration_m": r6(max(&depth)),
        "duration_s": report.time,
        "paper": {"max_contact_force_n": "< 6", "steady_penetration_m": "≈ 0.01"},
        "parameters": p.to_json(),
    }))
}
