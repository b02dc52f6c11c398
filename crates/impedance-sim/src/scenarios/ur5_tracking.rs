//! `ur5-tracking` (paper S1): a UR5 under Hogan impedance realised by inverse dynamics tracks
//! x and y references that vary continuously within 0.30–0.40 m (z and orientation held),
//! then presses on a surface normal to x with a desired force of 10 N.

use super::params::{non_negative, positive, to_json, ScenarioParams};
use super::setup::{force_stop, max, mean_after, r6};
use super::{ScenarioOptions, Spec};
use crate::env::PenaltySurface;
use crate::error::{config, Result};
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::{
    min_jerk, DlsIk, ForceSource, HoganGains, HoganImpedance, HoganReference,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{Data, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "ur5-tracking",
    paper: "S1 (Šumarac, Rodić & Jovanović, UR5 impedance control)",
    summary: "Hogan impedance over inverse dynamics: x/y tracking within 0.30–0.40 m, then f_d = 10 N on a surface normal to x",
    duration: 12.0,
    variants: &[],
    backends: &[Backend::Core, Backend::Rapier],
    run,
};

/// Parameters of `ur5-tracking` (defaults: paper S1 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// desired inertia M_d, translational [kg] (rotational: mass/10 kg·m²)
    pub mass: f64,
    /// desired stiffness K_d, translational [N/m] (rotational: stiffness/5 N·m/rad)
    pub stiffness: f64,
    /// B_d = 2 ζ √(M_d K_d)
    pub damping_ratio: f64,
    /// half-range of the x/y references [m] (S1: 0.30–0.40 m)
    pub amplitude: f64,
    /// period of the x reference [s] (y runs at twice the frequency)
    pub period: f64,
    /// centre of the x/y references [m]
    pub center: f64,
    /// constant z reference [m]
    pub z: f64,
    /// surface position along x [m]
    pub surface_x: f64,
    /// surface stiffness [N/m] (rigid-ish)
    pub surface_stiffness: f64,
    /// surface damping [N·s/m]
    pub surface_damping: f64,
    /// half-size of the square plate [m]
    pub surface_half_size: f64,
    /// desired force f_d along +x [N] (S1: 10 N)
    pub force: f64,
    /// stop the law when the contact observer's force into the surface (+x) exceeds this \[N\]
    /// (a supervision reaction with the damping-only stop; 0: off)
    pub stop_above: f64,
    /// the contact observer's gain K_O \[1/s\] (with `stop_above`)
    pub observer_gain: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mass: 2.0,
            stiffness: 500.0,
            damping_ratio: 1.0,
            amplitude: 0.05,
            period: 4.0,
            center: 0.35,
            z: 0.30,
            surface_x: 0.43,
            surface_stiffness: 50000.0,
            surface_damping: 50.0,
            surface_half_size: 0.05,
            force: 10.0,
            stop_above: 0.0,
            observer_gain: 50.0,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        for (k, x) in [
            ("mass", self.mass),
            ("stiffness", self.stiffness),
            ("period", self.period),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("surface_half_size", self.surface_half_size),
            ("surface_stiffness", self.surface_stiffness),
        ] {
            positive(k, x)?;
        }
        for (k, x) in [
            ("damping_ratio", self.damping_ratio),
            ("amplitude", self.amplitude),
            ("force", self.force),
        ] {
            non_negative(k, x)?;
        }
        non_negative("surface_damping", self.surface_damping)?;
        non_negative("stop_above", self.stop_above)?;
        positive("observer_gain", self.observer_gain)
    }
}

/// Timeline \[s\]: 0–6 free-space tracking (amplitude ramped in over 0–1 and out over 5–6),
/// 6–8 approach to the surface, 8.5–9.5 desired force ramped in, 9.5–12 hold.
const FREE_END: f64 = 6.0;
/// The UR5 frame the law controls: the apex of the probe sphere.
const TOOL_FRAME: &str = "tip";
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

impl Reference {
    fn new(p: &Params, rotation: UnitQuaternion<f64>) -> Self {
        Reference {
            center: p.center,
            amplitude: p.amplitude,
            omega: std::f64::consts::TAU / p.period,
            z: p.z,
            surface_x: p.surface_x,
            force: p.force,
            rotation,
        }
    }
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

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    let xml = crate::robots::urdf("ur5")?;
    // The controlled point is the probe's apex (`tip`, 4 cm beyond the flange): the probe
    // sphere is the only part of the arm that reaches the plate.
    let probe = Model::from_urdf_str(xml, Some(TOOL_FRAME))?;
    // Tool z along +x (towards the surface): R = [y_w, z_w, x_w].
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
        Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
    ));
    let reference = Reference::new(p, rotation);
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
            ee_frame: Some(TOOL_FRAME.into()),
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[0].model.clone();
    let surface = scene.add_surface(PenaltySurface::new(
        "surface",
        Vector3::new(reference.surface_x, reference.center, reference.z),
        -Vector3::x(),
        p.surface_half_size,
        p.surface_stiffness,
        p.surface_damping,
    )?);
    let (m, k, zeta) = (p.mass, p.stiffness, p.damping_ratio);
    let gains = HoganGains::with_damping_ratio(
        Vector6::new(m, m, m, m / 10.0, m / 10.0, m / 10.0),
        Vector6::new(k, k, k, k / 5.0, k / 5.0, k / 5.0),
        zeta,
    )?;
    let mut law = HoganImpedance::new_checked(&model, model.ee_frame(), gains, scene.config.dt)?;
    law.set_supervision(force_stop(
        &model,
        ForceSource::Observer,
        Vector3::x(),
        p.stop_above,
        p.observer_gain,
    )?);
    let mut ctl = LawController::new(
        &scene,
        law,
        move |obs: &Observation| Ok(reference.at(obs.t)),
    )?;
    // One series per signal, each a `Vec<f64>`.
    let [mut t, mut e_pos, mut e_rot, mut fx, mut fn_, mut f_flange] =
        std::array::from_fn::<Vec<f64>, 6, _>(|_| Vec::new());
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
        f_flange.push(s.flange_wrench(0).force.x);
        fn_.push(s.reading(surface).normal_force);
    };
    let duration = o.duration.unwrap_or(SCENARIO.duration);
    let report = run_sim(
        &mut scene,
        &mut ctl,
        &o.run_options(duration, o.run_log(RUN_ID, true)),
        Some(&mut hook),
    )?;
    let free: Vec<usize> = (0..t.len()).filter(|&i| t[i] <= FREE_END).collect();
    let max_e = free.iter().map(|&i| e_pos[i]).fold(0.0, f64::max);
    let max_o = free.iter().map(|&i| e_rot[i]).fold(0.0, f64::max);
    let times: Vec<f64> = (1..=fx.len()).map(|i| i as f64 * scene.config.dt).collect();
    let from = (report.time - 2.0).max(APPROACH_END);
    let metrics = json!({
        "max_tracking_error_m": r6(max_e),
        "max_tracking_error_pct": r6(100.0 * max_e / 0.10),
        "max_orientation_error_rad": r6(max_o),
        "steady_contact_force_n": r6(mean_after(&times, &fx, from)),
        "steady_contact_force_transducer_n": r6(mean_after(&times, &fn_, from)),
        "steady_flange_force_n": r6(mean_after(&times, &f_flange, from)),
        "max_contact_force_n": r6(max(&fn_)),
    });
    o.record_run(RUN_ID, json!({}), metrics.clone());
    let mut out = json!({
        "scenario": SCENARIO.name,
        "paper": {"max_tracking_error_pct": "< 2", "steady_contact_force_n": "10 (inferred from eq. 1, not measured)"},
        "parameters": to_json(p),
    });
    super::runs::merge(&mut out, metrics);
    Ok(out)
}

/// The id of the scenario's one run.
const RUN_ID: &str = "main";

/// The reference at time `t` (rebuilt from the parameters for the metrics hook).
fn ctl_reference(t: &f64, p: &Params) -> Option<HoganReference> {
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
        Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
    ));
    let r = Reference::new(p, rotation);
    Some(r.at(*t))
}
