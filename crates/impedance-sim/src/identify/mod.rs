//! Friction identification on a simulated robot: each joint in turn is driven through
//! constant-velocity segments (out and back at each speed) by a joint PID holding every other
//! joint still; in the last third of each segment (steady) the friction torque is what the actuator
//! gives beyond the rigid-body dynamics, `τ − rnea(q, q̇, 0)`, against the measured velocity;
//! the core's [`fit_friction`] fits the Stribeck curve to those samples.
//!
//! The result is written as the `friction` object of a law's description (`coulomb`,
//! `stiction`, `stribeck_velocity`, `viscous`, one value per joint), so it can be given to any
//! law as it is.

pub mod command;

use crate::error::{config, Result, SimError};
use crate::robot::JointFriction;
use crate::scene::Scene;
use impedance_core::control::{ControlLaw, JointPid, JointPidGains, JointReference, RobotState};
use impedance_core::identify::{fit_friction, FrictionFit};
use impedance_core::{crba, rnea, Data, Model};
use serde::{Deserialize, Serialize};

/// How the joints are driven.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionExperiment {
    /// The joints to identify (core order); the others are left at zero friction in the result.
    pub joints: Vec<usize>,
    /// The speeds of the segments \[rad/s\] (each run out and back).
    pub speeds: Vec<f64>,
    /// The travel of a segment \[rad\] (bounded by `max_segment` seconds at low speed).
    pub travel: f64,
    /// The longest segment \[s\].
    pub max_segment: f64,
    /// The PID's bandwidth \[rad/s\] (gains from the joint-space inertia at the start).
    pub bandwidth: f64,
    /// The PID's least damping \[N·m·s/rad\] (it should exceed the steepest fall of the
    /// Stribeck curve, `≈ 0.86 (F_s − F_c)/v_s`), capped at `0.8 I/dt` for the sampled loop.
    /// A segment too slow for the joint still sticks and slips; it is dropped (its velocity
    /// is not steady: its mean is more than 5 % from the segment's speed, or more than 5 % of
    /// its samples stray more than 10 % from it).
    pub min_damping: f64,
    /// The least joint inertia \[kg·m²\] the gains are made for: a real arm's rotors
    /// (armature) add inertia its model may lack (a Franka's URDF has none; its wrist joints'
    /// link inertia alone would give a loop too loose to hold a speed). 0: the model's.
    pub min_inertia: f64,
}

impl FrictionExperiment {
    /// Whether it can run on a robot of `nv` joints (before anything moves).
    ///
    /// # Errors
    /// Fewer than two speeds, a speed not finite and positive, a joint the robot lacks.
    pub fn check(&self, nv: usize) -> Result<()> {
        if self.speeds.iter().any(|v| !(v.is_finite() && *v > 0.0)) || self.speeds.len() < 2 {
            return Err(config("speeds: at least two, each finite and > 0 [rad/s]"));
        }
        if let Some(j) = self.joints.iter().find(|j| **j >= nv) {
            return Err(config(format!("joint {j}: the robot has {nv}")));
        }
        Ok(())
    }
}

impl Default for FrictionExperiment {
    fn default() -> Self {
        FrictionExperiment {
            joints: Vec::new(),
            speeds: vec![0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.25, 0.4, 0.6, 0.8],
            travel: 0.8,
            max_segment: 2.0,
            bandwidth: 40.0,
            min_damping: 20.0,
            min_inertia: 0.0,
        }
    }
}

/// Identified friction, per joint of the robot (the `friction` object of a law).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentifiedFriction {
    /// `F_c` \[N·m\] per joint.
    pub coulomb: Vec<f64>,
    /// `F_s` \[N·m\] per joint.
    pub stiction: Vec<f64>,
    /// `v_s` \[rad/s\] per joint.
    pub stribeck_velocity: Vec<f64>,
    /// `F_v` \[N·m·s/rad\] per joint.
    pub viscous: Vec<f64>,
}

impl IdentifiedFriction {
    /// The curve of joint `i` as the plant's friction.
    #[must_use]
    pub fn joint(&self, i: usize) -> JointFriction {
        JointFriction {
            coulomb: self.coulomb[i],
            stiction: self.stiction[i],
            stribeck_velocity: self.stribeck_velocity[i],
            viscous: self.viscous[i],
        }
    }

    /// Every joint's curve as the plant's friction (for a simulated robot's options).
    ///
    /// # Errors
    /// Lists of different lengths.
    pub fn joints(&self) -> Result<Vec<JointFriction>> {
        let n = self.coulomb.len();
        if [
            self.stiction.len(),
            self.stribeck_velocity.len(),
            self.viscous.len(),
        ] != [n; 3]
        {
            return Err(config("friction lists of different lengths"));
        }
        Ok((0..n).map(|i| self.joint(i)).collect())
    }
}

/// One joint's samples and fit.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFit {
    /// The joint.
    pub joint: usize,
    /// Mean velocity of the last third of each segment \[rad/s\].
    pub qd: Vec<f64>,
    /// Mean friction torque of each \[N·m\].
    pub tau: Vec<f64>,
    /// The segments (their signed speed \[rad/s\]) dropped as not steady (stick-slip).
    pub dropped: Vec<f64>,
    /// The fit.
    pub fit: FrictionFit,
}

/// What the friction experiment drives, one control period at a time: a simulated robot
/// ([`identify_friction`]) or a real one (the Franka crate's torque session).
pub trait JointPlant {
    /// Apply `tau` \[N·m\] for one period; then `q`, `qd` ← the state after it and
    /// `applied` ← the torque the plant applied (after its own limits).
    ///
    /// # Errors
    /// The plant failed (a lost connection, a reflex, a limit, a diverged simulation).
    fn period(
        &mut self,
        tau: &[f64],
        q: &mut [f64],
        qd: &mut [f64],
        applied: &mut [f64],
    ) -> Result<()>;
    /// The plant's clock \[s\].
    fn time(&self) -> f64;
}

/// Robot `r` of a scene as the experiment's plant.
struct ScenePlant<'a> {
    scene: &'a mut Scene,
    r: usize,
}

impl JointPlant for ScenePlant<'_> {
    fn period(
        &mut self,
        tau: &[f64],
        q: &mut [f64],
        qd: &mut [f64],
        applied: &mut [f64],
    ) -> Result<()> {
        self.scene.set_torques(self.r, tau)?;
        self.scene.step();
        self.scene.sense(self.r, q, qd);
        applied.copy_from_slice(self.scene.robots[self.r].torques());
        Ok(())
    }

    fn time(&self) -> f64 {
        self.scene.time()
    }
}

/// Identify the friction of robot `r` of `scene` (from its state now); `poll` is asked every
/// simulated 0.1 s and stops the run (`SimError::Interrupted`) when it says so.
///
/// # Errors
/// A joint index out of range, no speeds, a bad step, a fit the samples do not allow.
pub fn identify_friction(
    scene: &mut Scene,
    r: usize,
    experiment: &FrictionExperiment,
    poll: &mut dyn FnMut() -> bool,
) -> Result<(IdentifiedFriction, Vec<JointFit>)> {
    let model = scene.robots[r].model.clone();
    let dt = scene.config.dt;
    let nv = model.nv();
    let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
    scene.sense(r, &mut q, &mut qd);
    let mut plant = ScenePlant { scene, r };
    identify_friction_on(&mut plant, &model, (&q, &qd), dt, experiment, poll)
}

/// The experiment on any [`JointPlant`] of `model` at the state `(q, qd)` now, period `dt`
/// \[s\] (as [`identify_friction`], whose plant is a simulated robot).
///
/// # Errors
/// As [`identify_friction`], and the plant's.
pub fn identify_friction_on(
    plant: &mut dyn JointPlant,
    model: &Model,
    (q_now, qd_now): (&[f64], &[f64]),
    dt: f64,
    experiment: &FrictionExperiment,
    poll: &mut dyn FnMut() -> bool,
) -> Result<(IdentifiedFriction, Vec<JointFit>)> {
    let nv = model.nv();
    experiment.check(nv)?;
    if q_now.len() != nv || qd_now.len() != nv {
        return Err(config(format!("the state needs {nv} joints")));
    }
    let mut data = Data::new(model);
    let (mut q, mut qd) = (q_now.to_vec(), qd_now.to_vec());
    let mut applied = vec![0.0; nv];
    let q0 = q.clone();
    let m = crba(model, &mut data, &q0)?;
    let w = experiment.bandwidth;
    let inertia: Vec<f64> = (0..nv)
        .map(|i| (m[(i, i)] + model.joints()[i].armature()).max(experiment.min_inertia))
        .collect();
    let kp: Vec<f64> = inertia.iter().map(|m| m * w * w).collect();
    let kd: Vec<f64> = inertia
        .iter()
        .map(|m| (2.0 * m * w).max(experiment.min_damping).min(0.8 * m / dt))
        .collect();
    let ki: Vec<f64> = kp.iter().map(|k| k * w / 4.0).collect();
    let mut out = IdentifiedFriction {
        coulomb: vec![0.0; nv],
        stiction: vec![0.0; nv],
        stribeck_velocity: vec![0.1; nv],
        viscous: vec![0.0; nv],
    };
    let mut fits = Vec::new();
    let mut steps_since_poll = 0usize;
    // The per-step buffers, reused: the reference (`q0` but the driven joint) and q̈ = 0.
    let (mut q_ref, mut qd_ref, zero) = (q0.clone(), vec![0.0; nv], vec![0.0; nv]);
    let mut reference = JointReference::new(&q_ref, &qd_ref)?;
    for &j in &experiment.joints {
        let mut pid = JointPid::new(model, JointPidGains::new(&kp, &ki, &kd)?)?;
        let (mut samples_v, mut samples_t, mut dropped) = (Vec::new(), Vec::new(), Vec::new());
        let mut offset = 0.0;
        for &speed in &experiment.speeds {
            let duration = (experiment.travel / speed).min(experiment.max_segment);
            for direction in [1.0, -1.0] {
                let v = direction * speed;
                let steps = (duration / dt).round().max(4.0) as usize;
                let (mut sum_v, mut sum_t, mut n) = (0.0, 0.0, 0usize);
                let mut strays = 0usize;
                for k in 0..steps {
                    offset += v * dt;
                    (q_ref[j], qd_ref[j]) = (q0[j] + offset, v);
                    reference.set(&q_ref, &qd_ref)?;
                    let state = RobotState::new(&q, &qd);
                    let tau = pid.update(model, &mut data, &state, &reference, dt)?;
                    plant.period(tau.torque.tau(), &mut q, &mut qd, &mut applied)?;
                    if 3 * k >= 2 * steps {
                        let dynamics = rnea(model, &mut data, &q, &qd, &zero)?[j];
                        sum_v += qd[j];
                        sum_t += applied[j] - dynamics;
                        n += 1;
                        strays += usize::from((qd[j] - v).abs() > 0.1 * speed);
                    }
                    steps_since_poll += 1;
                    if steps_since_poll as f64 * dt >= 0.1 {
                        steps_since_poll = 0;
                        if poll() {
                            return Err(SimError::Interrupted { log: None });
                        }
                    }
                    if !q.iter().chain(&qd).all(|x| x.is_finite()) {
                        return Err(SimError::Diverged {
                            time: plant.time(),
                            what: "the friction experiment's joint state".into(),
                        });
                    }
                }
                // Steady: the mean within 5 % of the speed and at most 5 % of the samples
                // more than 10 % off it (a missed period or two pass; stick-slip does not).
                let mean = sum_v / n as f64;
                if (mean - v).abs() <= 0.05 * speed && 20 * strays <= n {
                    samples_v.push(sum_v / n as f64);
                    samples_t.push(sum_t / n as f64);
                } else {
                    dropped.push(v);
                }
            }
        }
        // The next joint's run holds this one at its start.
        (q_ref[j], qd_ref[j]) = (q0[j], 0.0);
        let fit = fit_friction(&samples_v, &samples_t).map_err(|e| {
            config(format!(
                "joint {j}: {e}; segments dropped as not steady (stick-slip or a loose \
                 tracking loop) at {dropped:?} rad/s"
            ))
        })?;
        out.coulomb[j] = fit.coulomb;
        out.stiction[j] = fit.stiction;
        out.stribeck_velocity[j] = fit.stribeck_velocity;
        out.viscous[j] = fit.viscous;
        fits.push(JointFit {
            joint: j,
            qd: samples_v,
            tau: samples_t,
            dropped,
            fit,
        });
    }
    Ok((out, fits))
}
