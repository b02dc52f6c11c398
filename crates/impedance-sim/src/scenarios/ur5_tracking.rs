//! `ur5-tracking` (paper S1): a UR5 under Hogan impedance realised by inverse dynamics tracks
//! x and y references that vary continuously within 0.30–0.40 m (z and orientation held),
//! then presses on a surface normal to x with a desired force of 10 N.

use super::setup::{max, mean_after, r6};
use super::{Param, Params, ScenarioInfo, ScenarioOptions};
use crate::env::PenaltySurface;
use crate::error::{config, Result};
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Controller, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    min_jerk, ControlLaw, DlsIk, HoganGains, HoganImpedance, HoganOutput, HoganReference,
    RobotState,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{Data, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde_json::json;

pub(crate) const INFO: ScenarioInfo = ScenarioInfo {
    name: "ur5-tracking",
    paper: "S1 (Šumarac, Rodić & Jovanović, UR5 impedance control)",
    summary: "Hogan impedance over inverse dynamics: x/y tracking within 0.30–0.40 m, then f_d = 10 N on a surface normal to x",
    params: &[
        Param { key: "mass", default: "2", help: "desired inertia M_d, translational [kg] (rotational: mass/10 kg·m²)" },
        Param { key: "stiffness", default: "500", help: "desired stiffness K_d, translational [N/m] (rotational: stiffness/5 N·m/rad)" },
        Param { key: "damping_ratio", default: "1.0", help: "B_d = 2 ζ √(M_d K_d)" },
        Param { key: "amplitude", default: "0.05", help: "half-range of the x/y references [m] (S1: 0.30–0.40 m)" },
        Param { key: "period", default: "4", help: "period of the x reference [s] (y runs at twice the frequency)" },
        Param { key: "center", default: "0.35", help: "centre of the x/y references [m]" },
        Param { key: "z", default: "0.30", help: "constant z reference [m]" },
        Param { key: "surface_x", default: "0.43", help: "surface position along x [m]" },
        Param { key: "surface_stiffness", default: "50000", help: "surface stiffness [N/m] (rigid-ish)" },
        Param { key: "surface_damping", default: "50", help: "surface damping [N·s/m]" },
        Param { key: "surface_half_size", default: "0.05", help: "half-size of the square plate [m] (small, so only the tool touches it)" },
        Param { key: "force", default: "10", help: "desired force f_d along +x [N] (S1: 10 N)" },
    ],
    duration: 12.0,
};

/// Timeline \[s\]: 0–6 free-space tracking (amplitude ramped in over 0–1 and out over 5–6),
/// 6–8 approach to the surface, 8.5–9.5 desired force ramped in, 9.5–12 hold.
const FREE_END: f64 = 6.0;
const APPROACH_END: f64 = 8.0;

struct Reference {
    center: f64,
    amplitude: f64,
    omega: f64,
    z: f64,
    surface_x: f64,
    force: f64,
    rotation: UnitQuaternion<f64>,
}

/// `(value, first, second derivative)` of a min-jerk ramp from 0 to 1 over `[t0, t1]`.
fn ramp(t: f64, t0: f64, t1: f64) -> (f64, f64, f64) {
    let d = t1 - t0;
    let (s, sd, sdd) = min_jerk((t - t0) / d);
    (s, sd / d, sdd / (d * d))
}

impl Reference {
    /// `(x, ẋ, ẍ)` of a windowed sinusoid `c + a(t) sin(k ω t)`.
    fn wave(&self, t: f64, k: f64) -> (f64, f64, f64) {
        let (u, ud, udd) = ramp(t, 0.0, 1.0);
        let (dn, dnd, dndd) = ramp(t, 5.0, FREE_END);
        let (w, wd, wdd) = (
            u * (1.0 - dn),
            ud * (1.0 - dn) - u * dnd,
            udd * (1.0 - dn) - 2.0 * ud * dnd - u * dndd,
        );
        let a = self.amplitude;
        let om = k * self.omega;
        let (s, c) = (om * t).sin_cos();
        (
            self.center + a * w * s,
            a * (wd * s + w * om * c),
            a * (wdd * s + 2.0 * wd * om * c - w * om * om * s),
        )
    }

    fn at(&self, t: f64) -> HoganReference {
        let (mut x, y, z) = (self.wave(t, 1.0), self.wave(t, 2.0), (self.z, 0.0, 0.0));
        let mut force = 0.0;
        if t > FREE_END {
            let (s, sd, sdd) = ramp(t, FREE_END, APPROACH_END);
            let span = self.surface_x - self.center;
            x = (self.center + span * s, span * sd, span * sdd);
            force = self.force * ramp(t, APPROACH_END + 0.5, APPROACH_END + 1.5).0;
        }
        let (y, z) = if t > FREE_END {
            ((self.center, 0.0, 0.0), z)
        } else {
            (y, z)
        };
        HoganReference {
            pose: Isometry3::from_parts(Translation3::new(x.0, y.0, z.0), self.rotation),
            twist: Twist {
                linear: Vector3::new(x.1, y.1, z.1),
                angular: Vector3::zeros(),
            },
            acceleration: Twist {
                linear: Vector3::new(x.2, y.2, z.2),
                angular: Vector3::zeros(),
            },
            force: Wrench {
                force: Vector3::new(force, 0.0, 0.0),
                torque: Vector3::zeros(),
            },
        }
    }
}

struct Tracking {
    model: Model,
    data: Data,
    law: HoganImpedance,
    reference: Reference,
    last: Option<HoganOutput>,
    target: Isometry3<f64>,
}

impl Controller for Tracking {
    fn name(&self) -> &str {
        "hogan_impedance"
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let r = &obs.robots[0];
        let state = RobotState::new(&r.q, &r.qd).with_wrench(r.wrist);
        let reference = self.reference.at(obs.t);
        self.target = reference.pose;
        let out = self
            .law
            .update(&self.model, &mut self.data, &state, &reference, obs.dt)?;
        tau[0].copy_from_slice(out.torque.tau());
        self.last = Some(out);
        Ok(())
    }

    fn log_fields(&self) -> Option<serde_json::Value> {
        let o = self.last.as_ref()?;
        Some(json!({
            "pose_error": o.pose_error.as_slice(),
            "velocity_error": o.velocity_error.as_slice(),
            "task_acceleration": o.task_acceleration.as_slice(),
            "inverse_damping": o.damping,
            "min_singular_value": o.min_singular_value,
            "saturated": o.torque.flags.saturated,
        }))
    }

    fn target(&self, _k: usize) -> Option<Isometry3<f64>> {
        Some(self.target)
    }
}

pub(crate) fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let xml = crate::robots::urdf("ur5")?;
    let probe = Model::from_urdf_str(xml, Some("ee"))?;
    // Tool z along +x (towards the surface): R = [y_w, z_w, x_w].
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
        Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
    ));
    let reference = Reference {
        center: p.f64("center")?,
        amplitude: p.f64_min("amplitude", 0.0, true)?,
        omega: std::f64::consts::TAU / p.f64_min("period", 0.0, false)?,
        z: p.f64("z")?,
        surface_x: p.f64("surface_x")?,
        force: p.f64_min("force", 0.0, true)?,
        rotation,
    };
    let start = reference.at(0.0).pose;
    let mut data = Data::new(&probe);
    let ik = DlsIk {
        max_iterations: 2000,
        ..DlsIk::default()
    };
    let q0 = [
        [0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
        [0.8, -1.0, 1.6, -2.2, -1.57, 0.0],
        [0.8, -1.4, 1.8, -0.4, 1.57, 0.0],
    ]
    .iter()
    .find_map(|seed| {
        ik.solve(&probe, &mut data, probe.ee_frame(), &start, seed)
            .ok()
    })
    .ok_or_else(|| config("ur5-tracking: the start pose has no IK solution"))?;
    let q0 = q0.q.as_slice()[..6].to_vec();
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    scene.add_robot(
        xml,
        &RobotOptions {
            q0,
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[0].model.clone();
    scene.add_surface(PenaltySurface::new(
        "surface",
        Vector3::new(reference.surface_x, reference.center, reference.z),
        -Vector3::x(),
        p.f64_min("surface_half_size", 0.0, false)?,
        p.f64_min("surface_stiffness", 0.0, false)?,
        p.f64_min("surface_damping", 0.0, true)?,
    )?);
    let (m, k, zeta) = (
        p.f64_min("mass", 0.0, false)?,
        p.f64_min("stiffness", 0.0, false)?,
        p.f64_min("damping_ratio", 0.0, true)?,
    );
    let gains = HoganGains::with_damping_ratio(
        Vector6::new(m, m, m, m / 10.0, m / 10.0, m / 10.0),
        Vector6::new(k, k, k, k / 5.0, k / 5.0, k / 5.0),
        zeta,
    )?;
    let law = HoganImpedance::new_checked(&model, model.ee_frame(), gains, scene.config.dt)?;
    let mut ctl = Tracking {
        model: model.clone(),
        data: Data::new(&model),
        law,
        reference,
        last: None,
        target: start,
    };
    let (mut t, mut e_pos, mut e_rot, mut fx, mut fn_) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let r = &s.robots[0];
        let body = crate::convert::pose_na(s.world.bodies[r.ee_body()].position());
        let x = body
            * r.model
                .frame(r.ee)
                .map(|f| f.placement())
                .unwrap_or_else(|_| Isometry3::identity());
        let d = ctl_reference(&s.time(), p);
        if let Some(d) = d {
            t.push(s.time());
            e_pos.push((d.pose.translation.vector - x.translation.vector).norm());
            e_rot.push(d.pose.rotation.angle_to(&x.rotation));
        }
        fx.push(s.wrist_wrench(0).force.x);
        fn_.push(s.surfaces[0].reading().normal_force);
    };
    let duration = o.duration.unwrap_or(INFO.duration);
    let report = run_sim(
        &mut scene,
        &mut ctl,
        &o.run_options(duration, o.out.clone()),
        Some(&mut hook),
    )?;
    let free: Vec<usize> = (0..t.len()).filter(|&i| t[i] <= FREE_END).collect();
    let max_e = free.iter().map(|&i| e_pos[i]).fold(0.0, f64::max);
    let max_o = free.iter().map(|&i| e_rot[i]).fold(0.0, f64::max);
    let times: Vec<f64> = (1..=fx.len()).map(|i| i as f64 * scene.config.dt).collect();
    let from = (report.time - 2.0).max(APPROACH_END);
    Ok(json!({
        "scenario": INFO.name,
        "max_tracking_error_m": r6(max_e),
        "max_tracking_error_pct": r6(100.0 * max_e / 0.10),
        "max_orientation_error_rad": r6(max_o),
        "steady_contact_force_n": r6(mean_after(&times, &fx, from)),
        "steady_contact_force_transducer_n": r6(mean_after(&times, &fn_, from)),
        "max_contact_force_n": r6(max(&fn_)),
        "paper": {"max_tracking_error_pct": "< 2", "steady_contact_force_n": "10 (inferred from eq. 1, not measured)"},
        "parameters": p.to_json(),
    }))
}

/// The reference at time `t` (rebuilt from the parameters for the metrics hook).
fn ctl_reference(t: &f64, p: &Params) -> Option<HoganReference> {
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
        Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
    ));
    let r = Reference {
        center: p.f64("center").ok()?,
        amplitude: p.f64("amplitude").ok()?,
        omega: std::f64::consts::TAU / p.f64("period").ok()?,
        z: p.f64("z").ok()?,
        surface_x: p.f64("surface_x").ok()?,
        force: p.f64("force").ok()?,
        rotation,
    };
    Some(r.at(*t))
}
