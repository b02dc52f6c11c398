//! "A robot" as the real-time loop sees it ([`RealtimeRobot`]): a model, limits, and a session
//! that reads the state once per period (waiting for the robot's clock), takes a torque
//! command, and finishes. [`SimArm`] is our simulator behind that interface; a real robot's
//! client (e.g. `impedance-franka`) implements the same two traits, so code written against
//! the simulator runs on the robot by changing only the handle.

use crate::error::{config, Result};
use crate::runner::check_divergence;
use crate::scene::Scene;
use impedance_core::control::SafetyLimits;
use impedance_core::spatial::Wrench;
use impedance_core::{Model, MAX_NV};
use nalgebra::UnitQuaternion;
use std::time::{Duration, Instant};

/// Joint speed beyond which a simulated robot counts as diverged [rad/s] (the runner's default).
const MAX_JOINT_VELOCITY: f64 = 100.0;

/// How long before a deadline a paced loop stops sleeping and spins.
const SPIN: Duration = Duration::from_micros(200);

/// One period's measurement, fixed-size (reading it allocates nothing).
#[derive(Debug, Clone, Copy)]
pub struct Reading {
    /// Joints.
    pub nv: usize,
    /// Joint positions \[rad\].
    pub q: [f64; MAX_NV],
    /// Joint velocities [rad/s].
    pub qd: [f64; MAX_NV],
    /// The external wrench at the controlled frame's origin, as the robot reports it: the
    /// wrench the end-effector exerts on what it touches, base axes, linear first [N, N·m]
    /// (what the laws read as `RobotState::wrench`).
    pub wrench: Wrench,
    /// The robot's own clock at this reading \[s\].
    pub time: f64,
}

impl Reading {
    /// A zero reading for `nv` joints.
    #[must_use]
    pub fn new(nv: usize) -> Self {
        Reading {
            nv,
            q: [0.0; MAX_NV],
            qd: [0.0; MAX_NV],
            wrench: Wrench::default(),
            time: 0.0,
        }
    }
}

/// How a period arrived, by the robot's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// The period since the last reading \[s\] (the nominal `dt` on the first).
    pub dt: f64,
    /// Periods the robot's clock skipped before this one.
    pub missed: u64,
    /// How late the period started after its deadline \[µs\], where the robot paces itself by
    /// our wall clock (a paced simulation); `None` where the robot's own clock paces us.
    pub late_us: Option<f64>,
}

/// A robot the real-time loop can drive: its model and limits, and sessions of torque control.
///
/// Gravity: a robot whose firmware compensates gravity (a Franka) returns a model without
/// gravity, so every law's `g(q)` term is zero and no gravity is added twice; a simulated
/// robot returns the model with gravity.
pub trait RealtimeRobot: Send + 'static {
    /// A running torque-control session.
    type Session<'a>: RobotSession
    where
        Self: 'a;
    /// A short name for logs and messages (`"sim"`, `"franka"`).
    fn name(&self) -> &'static str;
    /// The model the laws use (the robot's own, in its base frame).
    fn model(&self) -> &Model;
    /// The nominal control period \[s\].
    fn dt(&self) -> f64;
    /// The limits every command is held to before it is sent: effort [N·m] and torque rate
    /// [N·m/s].
    fn limits(&self) -> SafetyLimits;
    /// Whether the loop ends the run (calmly, with [`RobotFault::LimitExceeded`]) when a joint
    /// leaves the model's position or velocity limits: `true` for a real robot; the
    /// simulator returns `false` (its physics holds the limits and its own divergence check
    /// stops a runaway).
    ///
    /// [`RobotFault::LimitExceeded`]: crate::error::RobotFault::LimitExceeded
    fn stops_at_state_limits(&self) -> bool {
        true
    }
    /// Read the robot's state now, outside a session (to set a first target).
    ///
    /// # Errors
    /// A lost connection.
    fn read_now(&mut self, out: &mut Reading) -> Result<()>;
    /// Start commanding torques.
    ///
    /// # Errors
    /// The robot refused or could not start ([`SimError::Robot`](crate::SimError::Robot)).
    fn start(&mut self) -> Result<Self::Session<'_>>;
}

/// One torque-control session of a [`RealtimeRobot`].
pub trait RobotSession {
    /// Wait for the next period and read the robot's state into `out`.
    ///
    /// # Errors
    /// The robot aborted the motion (reflex), the connection was lost, a simulation diverged.
    fn read(&mut self, out: &mut Reading) -> Result<Tick>;
    /// Command `tau` [N·m] (`nv` entries, finite, already within the robot's limits) for the
    /// period just read.
    ///
    /// # Errors
    /// As [`read`](Self::read).
    fn write(&mut self, tau: &[f64]) -> Result<()>;
    /// Command `tau` as the last command and end the session.
    ///
    /// # Errors
    /// As [`read`](Self::read).
    fn finish(self, tau: &[f64]) -> Result<()>;
}

/// Robot 0 of a simulated [`Scene`] as a [`RealtimeRobot`], paced by the wall clock at the
/// scene's period (`paced`) or stepped as fast as possible. Its wrench is the scene's ideal
/// contact wrench ([`Scene::wrist_wrench`]) rotated into the robot's base axes.
pub struct SimArm {
    scene: Scene,
    model: Model,
    paced: bool,
    scratch: Vec<(Vec<f64>, Vec<f64>)>,
}

impl SimArm {
    /// Robot 0 of `scene`.
    ///
    /// # Errors
    /// A scene without robots.
    pub fn new(scene: Scene, paced: bool) -> Result<Self> {
        let robot = scene
            .robots
            .first()
            .ok_or_else(|| config("the real-time loop needs a robot"))?;
        let model = robot.model.clone();
        let scratch = scene
            .robots
            .iter()
            .map(|r| (vec![0.0; r.nv()], vec![0.0; r.nv()]))
            .collect();
        Ok(SimArm {
            scene,
            model,
            paced,
            scratch,
        })
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
}

/// A running [`SimArm`].
pub struct SimSession<'a> {
    arm: &'a mut SimArm,
    r_bw: UnitQuaternion<f64>,
    start: Instant,
    k: u64,
}

impl RealtimeRobot for SimArm {
    type Session<'a> = SimSession<'a>;

    fn name(&self) -> &'static str {
        "sim"
    }

    fn model(&self) -> &Model {
        &self.model
    }

    fn dt(&self) -> f64 {
        self.scene.config.dt
    }

    fn limits(&self) -> SafetyLimits {
        SafetyLimits::from_model(&self.model)
    }

    fn stops_at_state_limits(&self) -> bool {
        false
    }

    fn read_now(&mut self, out: &mut Reading) -> Result<()> {
        let nv = out.nv;
        self.scene.sense(0, &mut out.q[..nv], &mut out.qd[..nv]);
        out.time = self.scene.time();
        Ok(())
    }

    fn start(&mut self) -> Result<SimSession<'_>> {
        // The laws work in the robot's base frame; the wrist sensor reads in world axes.
        let r_bw = self.scene.robots[0].base_pose().rotation.inverse();
        Ok(SimSession {
            arm: self,
            r_bw,
            start: Instant::now(),
            k: 0,
        })
    }
}

impl RobotSession for SimSession<'_> {
    fn read(&mut self, out: &mut Reading) -> Result<Tick> {
        let dt = self.arm.scene.config.dt;
        let mut late_us = None;
        let mut missed = 0;
        if self.arm.paced {
            let period = Duration::from_secs_f64(dt);
            let deadline = self.start + period.mul_f64(self.k as f64);
            // Sleep to just before the deadline (the OS wakes us late by tens of µs), then
            // spin the rest.
            let now = Instant::now();
            if now + SPIN < deadline {
                std::thread::sleep(deadline - now - SPIN);
            }
            while Instant::now() < deadline {
                std::hint::spin_loop();
            }
            let late = Instant::now().saturating_duration_since(deadline);
            late_us = Some(late.as_secs_f64() * 1e6);
            if late > period {
                missed = 1;
            }
        }
        let nv = out.nv;
        let scene = &mut self.arm.scene;
        scene.sense(0, &mut out.q[..nv], &mut out.qd[..nv]);
        let w = scene.wrist_wrench(0);
        out.wrench = Wrench {
            force: self.r_bw * w.force,
            torque: self.r_bw * w.torque,
        };
        out.time = scene.time();
        Ok(Tick {
            dt,
            missed,
            late_us,
        })
    }

    fn write(&mut self, tau: &[f64]) -> Result<()> {
        let arm = &mut *self.arm;
        arm.scene.set_torques(0, tau)?;
        arm.scene.step();
        check_divergence(&arm.scene, MAX_JOINT_VELOCITY, &mut arm.scratch)?;
        self.k += 1;
        Ok(())
    }

    fn finish(mut self, tau: &[f64]) -> Result<()> {
        self.write(tau)
    }
}
