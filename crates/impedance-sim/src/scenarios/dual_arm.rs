//! `dual-arm` (paper S3): two UR5 arms (6-DOF stand-ins for the COMAU Smart-3 S) hold the S3
//! box, lift it and turn it 0.23 rad about y, lower it onto a compliant surface whose height the
//! controller does not know, and push 11 mm further — in the four configurations of S3
//! (position only, external impedance, internal impedance, both). The controllers' grasp
//! geometry carries a calibration error so that position control squeezes the object.

use super::params::{list, non_negative, positive, to_json, ScenarioParams};
use super::setup::{ik, max, mean_after, r6, UR5_SEEDS};
use super::{ScenarioOptions, Spec};
use crate::env::{Grasp, PenaltySurface};
use crate::error::Result;
use crate::law::LawController;
use crate::plant::Backend;
use crate::robot::RobotOptions;
use crate::runner::{run as run_sim, Observation};
use crate::scene::{Scene, SceneConfig};
use impedance_core::control::grasp::decompose;
use impedance_core::control::{
    min_jerk, ArmSetup, ClikGains, CooperativeConfig, CooperativeImpedance, ImpedanceParams,
    JointPidGains, TrajectoryPoint,
};
use impedance_core::spatial::Twist;
use impedance_core::{Model, Vector6};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::json;

pub(crate) const SCENARIO: Spec<Params> = Spec {
    name: "dual-arm",
    paper: "S3 (Caccavale et al., dual-arm six-DOF impedance)",
    summary: "two UR5 hold the S3 box against a compliant surface in the four configurations",
    duration: 12.0,
    variants: &[],
    backends: &[Backend::Rapier],
    run,
};

/// One of S3's four configurations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Configuration {
    /// Both impedances off.
    Position,
    /// External (object) impedance only.
    External,
    /// Internal impedance only.
    Internal,
    /// Both.
    Both,
}

/// Parameters of `dual-arm` (defaults: paper S3 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// compliant surface stiffness [N/m] (S3: a wooden plane; value ours)
    pub surface_stiffness: f64,
    /// surface damping [N·s/m]
    pub surface_damping: f64,
    /// how much higher the surface is than planned [m] (unknown to the controller)
    pub surface_offset: f64,
    /// extra push after contact [m] (S3: 0.011)
    pub push: f64,
    /// object rotation about y during the lift [rad] (S3: 0.23)
    pub rotation: f64,
    /// grasp calibration error: arm 2's virtual stick is this much short [mm]
    pub calibration_mm: f64,
    /// grasp calibration error about x [rad]
    pub calibration_rad: f64,
    /// α_p = α_o (S3: 1.5)
    pub alpha: f64,
    /// joint PID K_P per joint [N·m/rad] (re-tuned for torque control)
    pub kp: Vec<f64>,
    /// joint PID K_D per joint [N·m·s/rad]
    pub kd: Vec<f64>,
    /// joint PID K_I per joint [N·m/(rad·s)]
    pub ki: Vec<f64>,
    /// first-order low-pass on the wrist F/T sensors [Hz] (0: none)
    pub force_filter_hz: f64,
    /// which of the four configurations to run: position, external, internal, both (the MCAP log records the last)
    pub configs: Vec<Configuration>,
    /// control and physics period [s]
    pub dt: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            surface_stiffness: 10000.0,
            surface_damping: 200.0,
            surface_offset: 0.005,
            push: 0.011,
            rotation: 0.23,
            calibration_mm: 2.0,
            calibration_rad: 0.01,
            alpha: 1.5,
            kp: vec![4000.0, 4000.0, 2000.0, 300.0, 300.0, 200.0],
            kd: vec![150.0, 150.0, 80.0, 10.0, 10.0, 6.0],
            ki: vec![2000.0, 2000.0, 1000.0, 150.0, 150.0, 100.0],
            force_filter_hz: 0.0,
            configs: vec![
                Configuration::Position,
                Configuration::External,
                Configuration::Internal,
                Configuration::Both,
            ],
            dt: 0.001,
        }
    }
}

impl ScenarioParams for Params {
    fn validate(&self) -> Result<()> {
        positive("surface_stiffness", self.surface_stiffness)?;
        positive("dt", self.dt)?;
        for (k, x) in [
            ("surface_damping", self.surface_damping),
            ("push", self.push),
            ("force_filter_hz", self.force_filter_hz),
        ] {
            non_negative(k, x)?;
        }
        for (k, v) in [("kp", &self.kp), ("kd", &self.kd), ("ki", &self.ki)] {
            list(k, v, Some(6), None)?;
        }
        if self.configs.is_empty() {
            return Err(crate::SimError::InvalidValue {
                key: "configs".into(),
                value: String::new(),
                reason: "at least one configuration".into(),
            });
        }
        Ok(())
    }
}

/// Object size (x, y, z) \[m\], mass \[kg\] and inertia [kg·m²] from S3 §VI.
const SIZE: [f64; 3] = [0.24, 0.24, 0.45];
const MASS: f64 = 1.3792;

fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123))
}

/// S3's impedance parameters (translational first).
fn external_params() -> ImpedanceParams {
    ImpedanceParams {
        mass: Vector6::zeros(),
        damping: Vector6::new(1300.0, 1300.0, 1500.0, 10.0, 10.0, 10.0),
        stiffness: Vector6::new(650.0, 650.0, 800.0, 1.5, 1.5, 10.0),
    }
}

fn internal_params() -> ImpedanceParams {
    ImpedanceParams {
        mass: Vector6::new(2.0, 1.0, 2.0, 2.0, 2.0, 2.0),
        damping: Vector6::new(1e3, 1e3, 1e3, 80.0, 80.0, 80.0),
        stiffness: Vector6::new(370.0, 500.0, 370.0, 2.0, 2.0, 2.0),
    }
}

/// The desired object trajectory: settle 0–1 s, lift 5 cm and rotate about y 1–4 s, lower to
/// the planned contact 4–7 s, push further 7–10 s, hold.
struct Plan {
    start: Isometry3<f64>,
    rotation: f64,
    lift: f64,
    descent: f64,
    push: f64,
}

impl Plan {
    fn at(&self, t: f64) -> TrajectoryPoint {
        let seg = |t: f64, a: f64, b: f64| {
            let (s, sd, sdd) = min_jerk((t - a) / (b - a));
            (s, sd / (b - a), sdd / ((b - a) * (b - a)))
        };
        let (s1, s1d, s1dd) = seg(t, 1.0, 4.0);
        let (s2, s2d, s2dd) = seg(t, 4.0, 7.0);
        let (s3, s3d, s3dd) = seg(t, 7.0, 10.0);
        let z = self.lift * s1 - self.descent * s2 - self.push * s3;
        let zd = self.lift * s1d - self.descent * s2d - self.push * s3d;
        let zdd = self.lift * s1dd - self.descent * s2dd - self.push * s3dd;
        let angle = self.rotation * s1;
        let rot = UnitQuaternion::from_scaled_axis(Vector3::y() * angle) * self.start.rotation;
        TrajectoryPoint {
            pose: Isometry3::from_parts(
                Translation3::from(self.start.translation.vector + Vector3::new(0.0, 0.0, z)),
                rot,
            ),
            twist: Twist {
                linear: Vector3::new(0.0, 0.0, zd),
                angular: Vector3::y() * self.rotation * s1d,
            },
            acceleration: Twist {
                linear: Vector3::new(0.0, 0.0, zdd),
                angular: Vector3::y() * self.rotation * s1dd,
            },
        }
    }
}

#[derive(Debug, Default)]
struct Outcome {
    external_force_peak: f64,
    external_force_steady: f64,
    external_moment_peak: f64,
    internal_force_peak: f64,
    internal_moment_peak: f64,
    position_error: f64,
    /// Object orientation error ∠(R_d, R) over the last second, mean and largest \[rad\].
    orientation_error: f64,
    orientation_error_max: f64,
    /// `|f_e|` of S3's `h_e = W h`, the arms' resultant force on the object (gravity
    /// included): largest and over the last second \[N\].
    h_e_force_peak: f64,
    h_e_force_steady: f64,
}

fn gains(p: &Params) -> Result<JointPidGains> {
    let g = JointPidGains::new(&p.kp, &p.ki, &p.kd)?;
    Ok(g.with_integral_limit(40.0)?)
}

fn one_run(
    p: &Params,
    o: &ScenarioOptions,
    external: bool,
    internal: bool,
    log: Option<std::path::PathBuf>,
) -> Result<Outcome> {
    let xml = crate::robots::urdf("ur5")?;
    let probe = Model::from_urdf_str(xml, Some("ee"))?;
    let object = Isometry3::translation(0.5, 0.0, 0.40);
    let bases = [
        Isometry3::translation(0.0, 0.45, 0.0),
        Isometry3::translation(0.0, -0.45, 0.0),
    ];
    // End effectors on the ±y faces, tool z into the object.
    let r1 = Rotation3::from_matrix_unchecked(Matrix3::new(
        1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0,
    ));
    let r2 = Rotation3::from_matrix_unchecked(Matrix3::new(
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0,
    ));
    let ee = [
        Isometry3::from_parts(
            Translation3::new(0.5, SIZE[1] / 2.0, 0.40),
            UnitQuaternion::from_rotation_matrix(&r1),
        ),
        Isometry3::from_parts(
            Translation3::new(0.5, -SIZE[1] / 2.0, 0.40),
            UnitQuaternion::from_rotation_matrix(&r2),
        ),
    ];
    let q0: Vec<Vec<f64>> = (0..2)
        .map(|k| ik(&probe, &(bases[k].inverse() * ee[k]), &UR5_SEEDS))
        .collect::<Result<_>>()?;
    // Rapier's solver carries the grasp: 4 iterations keep the closed chain to ≈ 1e-6 m.
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 4,
        dt: p.dt,
        ..SceneConfig::default()
    })?;
    scene.set_sensors(crate::scene::SensorConfig {
        force_filter_hz: p.force_filter_hz,
        ..crate::scene::SensorConfig::default()
    });
    for k in 0..2 {
        scene.add_robot(
            xml,
            &RobotOptions {
                base: bases[k],
                q0: q0[k].clone(),
                ..RobotOptions::default()
            },
        )?;
    }
    let grasp = {
        let robots: Vec<(usize, &crate::robot::SimRobot)> =
            (0..2).map(|k| (k, &scene.robots[k])).collect();
        Grasp::new(
            &mut scene.world,
            &robots,
            MASS,
            inertia(),
            Vector3::new(SIZE[0], SIZE[1], SIZE[2]),
            object,
        )?
    };
    scene.add(grasp);
    // The plan lowers the rotated box until its lowest corner reaches the planned height.
    let rotation = p.rotation;
    let lift = 0.05;
    let lowest = 0.5 * (SIZE[0] * rotation.sin().abs() + SIZE[2] * rotation.cos());
    let planned_surface = 0.12;
    let descent = object.translation.z + lift - lowest - planned_surface;
    let surface_z = planned_surface + p.surface_offset;
    let surface = scene.add_surface(PenaltySurface::new(
        "surface",
        Vector3::new(0.5, 0.0, surface_z),
        Vector3::z(),
        0.4,
        p.surface_stiffness,
        p.surface_damping,
    )?);
    let models = [scene.robots[0].model.clone(), scene.robots[1].model.clone()];
    // The controller's belief about the grasp: arm 2's stick short by the calibration error.
    let cal_m = p.calibration_mm * 1e-3;
    let cal_r = p.calibration_rad;
    let true_grasp = [object.inverse() * ee[0], object.inverse() * ee[1]];
    let believed = [
        true_grasp[0],
        Isometry3::from_parts(
            Translation3::new(0.0, cal_m, 0.0),
            UnitQuaternion::from_scaled_axis(Vector3::x() * cal_r),
        ) * true_grasp[1],
    ];
    let setup = |k: usize| -> Result<ArmSetup> {
        Ok(ArmSetup {
            base: bases[k],
            frame: models[k].ee_frame(),
            grasp: believed[k],
            pid: gains(p)?,
            clik: ClikGains::paper(),
            internal: internal_params(),
        })
    };
    let alpha = p.alpha;
    let config = CooperativeConfig {
        object_mass: MASS,
        object_inertia: inertia(),
        alpha: [alpha, alpha],
        external: external_params(),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        external_on: external,
        internal_on: internal,
    };
    let law = CooperativeImpedance::new([&models[0], &models[1]], [setup(0)?, setup(1)?], config)?;
    let plan = Plan {
        start: object,
        rotation,
        lift,
        descent,
        push: p.push,
    };
    let plan_copy = Plan { ..plan };
    let mut cell = LawController::new(&scene, law, move |obs: &Observation| Ok(plan.at(obs.t)))?;
    // One series per signal, each a `Vec<f64>` of one entry per period.
    let [mut t, mut f_env, mut m_env, mut f_int, mut m_int, mut e_pos, mut e_rot, mut h_e] =
        std::array::from_fn::<Vec<f64>, 8, _>(|_| Vec::new());
    let mut hook = |s: &Scene, _: &Observation, _: &[Vec<f64>]| {
        let g = s
            .grasp()
            .map(|g| g.pose(&s.world))
            .unwrap_or_else(Isometry3::identity);
        let c = s.reading(surface);
        t.push(s.time());
        f_env.push(c.force.norm());
        m_env.push(if c.in_contact {
            (c.point - g.translation.vector).cross(&c.force).norm()
        } else {
            0.0
        });
        // Internal wrench from the true sticks (ground truth of the squeeze).
        let (a, b) = (s.wrist_wrench_true(0), s.wrist_wrench_true(1));
        let r: Vec<Vector3<f64>> = (0..2)
            .map(|k| s.ee_pose(k).translation.vector - g.translation.vector)
            .collect();
        let d = decompose(&r[0], &r[1], &a.to_vector6(), &b.to_vector6());
        f_int.push(d.internal.fixed_rows::<3>(0).norm());
        m_int.push(d.internal.fixed_rows::<3>(3).norm());
        let desired = plan_copy.at(s.time()).pose;
        e_pos.push((desired.translation.vector - g.translation.vector).norm());
        e_rot.push(desired.rotation.angle_to(&g.rotation));
        h_e.push(d.external.fixed_rows::<3>(0).norm());
    };
    let opts = o.run_options(SCENARIO.duration, log);
    let report = run_sim(&mut scene, &mut cell, &opts, Some(&mut hook))?;
    // Ignore the first 0.5 s while the grasp settles.
    let settled = |v: &[f64]| max(&v[t.iter().position(|x| *x >= 0.5).unwrap_or(0)..]);
    let from = (report.time - 1.0).max(0.0);
    Ok(Outcome {
        external_force_peak: max(&f_env),
        external_force_steady: mean_after(&t, &f_env, from),
        external_moment_peak: max(&m_env),
        internal_force_peak: settled(&f_int),
        internal_moment_peak: settled(&m_int),
        position_error: mean_after(&t, &e_pos, from),
        orientation_error: mean_after(&t, &e_rot, from),
        orientation_error_max: settled(&e_rot),
        h_e_force_peak: settled(&h_e),
        h_e_force_steady: mean_after(&t, &h_e, from),
    })
}

fn run(p: &Params, o: &ScenarioOptions) -> Result<serde_json::Value> {
    use Configuration::{Both, External, Internal, Position};
    let all = [
        ("position", Position, false, false),
        ("external", External, true, false),
        ("internal", Internal, false, true),
        ("both", Both, true, true),
    ];
    let chosen: Vec<_> = all
        .iter()
        .filter(|(_, c, _, _)| p.configs.contains(c))
        .map(|(n, _, e, i)| (*n, *e, *i))
        .collect();
    let mut configs = serde_json::Map::new();
    for (i, (name, ext, int)) in chosen.iter().enumerate() {
        // `--out` records the last configuration run; `--out-dir` every one.
        let log = o.run_log(name, i + 1 == chosen.len());
        let out = one_run(p, o, *ext, *int, log)?;
        let metrics = json!({
            "external_force_peak_n": r6(out.external_force_peak),
            "external_force_steady_n": r6(out.external_force_steady),
            "external_moment_peak_nm": r6(out.external_moment_peak),
            "internal_force_peak_n": r6(out.internal_force_peak),
            "internal_moment_peak_nm": r6(out.internal_moment_peak),
            "object_position_error_m": r6(out.position_error),
            "object_orientation_error_rad": r6(out.orientation_error),
            "object_orientation_error_max_rad": r6(out.orientation_error_max),
            "h_e_force_peak_n": r6(out.h_e_force_peak),
            "h_e_force_steady_n": r6(out.h_e_force_steady),
        });
        o.record_run(
            name,
            json!({"external_impedance": ext, "internal_impedance": int}),
            metrics.clone(),
        );
        configs.insert((*name).into(), metrics);
    }
    let get = |c: &str, k: &str| configs.get(c).and_then(|v| v[k].as_f64());
    let cut = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) if a > 0.0 => Some(r6(100.0 * (a - b) / a)),
        _ => None,
    };
    Ok(json!({
        "scenario": SCENARIO.name,
        "configs": configs,
        "external_force_cut_pct": cut(get("position", "external_force_steady_n"), get("external", "external_force_steady_n")),
        "internal_force_cut_pct": cut(get("position", "internal_force_peak_n"), get("internal", "internal_force_peak_n")),
        "both_external_force_cut_pct": cut(get("position", "external_force_steady_n"), get("both", "external_force_steady_n")),
        "both_internal_force_cut_pct": cut(get("position", "internal_force_peak_n"), get("both", "internal_force_peak_n")),
        "paper": {"finding": "external impedance limits the contact force, internal impedance the squeeze; both together limit both"},
        "parameters": to_json(p),
    }))
}
