//! What a controller sees and does each control period: [`Observation`] (per robot: joint
//! state, wrist wrench) and the [`Controller`] trait the runner calls; [`FnController`] makes
//! one of a closure.

use crate::error::Result;
use crate::scene::Scene;
use impedance_core::spatial::Wrench;
use nalgebra::Isometry3;

/// What a controller sees of one robot at a control step.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotObservation {
    /// Joint positions (encoders, with noise if configured) [rad or m].
    pub q: Vec<f64>,
    /// Joint velocities [rad/s or m/s].
    pub qd: Vec<f64>,
    /// Wrist force/torque sensor: wrench the end effector exerts on the environment (world
    /// axes, about the end-effector origin) over the last period.
    pub wrist: Wrench,
    /// The measuring flange sensor: the wrench the last joint passes into the end-effector
    /// body over the last period (world axes, about the end-effector origin; the last link's
    /// weight and inertial forces included, see [`Scene::flange_wrench`]).
    pub flange: Wrench,
}

/// What a controller sees at a control step.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Time \[s\] (of the state, before this period's step).
    pub t: f64,
    /// Control period \[s\].
    pub dt: f64,
    /// Per robot.
    pub robots: Vec<RobotObservation>,
}

impl Observation {
    /// An observation with room for every robot of `scene` (zero state), to be filled each
    /// period without allocating.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        let robots = scene
            .robots
            .iter()
            .map(|r| RobotObservation {
                q: vec![0.0; r.nv()],
                qd: vec![0.0; r.nv()],
                wrist: Wrench::default(),
                flange: Wrench::default(),
            })
            .collect();
        Observation {
            t: scene.time(),
            dt: scene.config.dt,
            robots,
        }
    }

    /// Read every robot's sensors from `scene` into this observation (no allocation).
    pub fn sense(&mut self, scene: &mut Scene) {
        self.t = scene.time();
        for (k, r) in self.robots.iter_mut().enumerate() {
            scene.sense(k, &mut r.q, &mut r.qd);
            r.wrist = scene.wrist_wrench(k);
            r.flange = scene.flange_wrench(k);
        }
    }
}

/// Anything that turns observations into joint torques: the core's laws (wrapped by the
/// scenarios), Python callbacks, user code.
pub trait Controller {
    /// Name used for the `/controller/<name>` log topic.
    fn name(&self) -> &str {
        "controller"
    }

    /// Write the torques of every robot (`tau\[k\]` has `nv_k` entries) for the next period.
    ///
    /// # Errors
    /// Any error stops the run (the log is finalised).
    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()>;

    /// Internal terms to log on `/controller/<name>` after this step (errors, stiffness, tank
    /// energy, saturation flags, …).
    fn log_fields(&self) -> Option<serde_json::Value> {
        None
    }

    /// The desired end-effector pose of robot `k`, logged on `/ee/target`.
    fn target(&self, _k: usize) -> Option<Isometry3<f64>> {
        None
    }

    /// `true` if the last [`control`](Self::control) commanded a law's safe fallback torque
    /// instead of the law's own (an input or a result that was not finite); the run's
    /// [`Health`](crate::health::Health) counts these periods.
    fn safe_torque(&self) -> bool {
        false
    }
}

/// A controller from a closure.
pub struct FnController<F: FnMut(&Observation, &mut [Vec<f64>]) -> Result<()>>(pub F);

impl<F: FnMut(&Observation, &mut [Vec<f64>]) -> Result<()>> Controller for FnController<F> {
    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        (self.0)(obs, tau)
    }
}
