//! A scene: the Rapier world, its robots and environment, stepped one control period at a
//! time (sense → control → actuate → step is the runner's loop; this is the "step").

use crate::convert::vec_glam;
use crate::env::{BaseSpring, Grasp, PenaltySurface, RigidSurface, SprungPlate};
use crate::error::{config, Result};
use crate::robot::{RobotOptions, SimRobot};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Wrench;
use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

/// Solver and timing settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneConfig {
    /// Control period \[s\] (default 1 ms).
    pub dt: f64,
    /// Physics substeps per control period (default 1).
    pub substeps: usize,
    /// Rapier solver iterations (default 4; contact forces are the same at 1, see
    /// `BENCHMARKS.md`).
    pub solver_iterations: usize,
    /// Natural frequency of Rapier's contact softness \[Hz\] (default 300; Rapier's 30 Hz
    /// default makes rigid contact forces read ≈ 9 % low).
    pub contact_frequency: f64,
    /// Gravity [m/s²].
    pub gravity: Vector3<f64>,
}

impl Default for SceneConfig {
    fn default() -> Self {
        SceneConfig {
            dt: 1e-3,
            substeps: 1,
            solver_iterations: 4,
            contact_frequency: 300.0,
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }
}

/// Measurement noise and filtering of the simulated sensors (all off by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Standard deviation of encoder noise on q \[rad\].
    pub encoder_noise: f64,
    /// Standard deviation of force noise \[N\].
    pub force_noise: f64,
    /// Standard deviation of torque noise [N·m].
    pub torque_noise: f64,
    /// Cut-off of a first-order low-pass on the force/torque readings \[Hz\] (0: none).
    pub force_filter_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            encoder_noise: 0.0,
            force_noise: 0.0,
            torque_noise: 0.0,
            force_filter_hz: 0.0,
            seed: 0,
        }
    }
}

/// The world and everything in it.
pub struct Scene {
    /// Rapier's world (public for custom scenes; prefer the methods).
    pub world: PhysicsWorld,
    /// Timing and solver settings.
    pub config: SceneConfig,
    /// Sensor settings.
    pub sensors: SensorConfig,
    /// Robots, in insertion order.
    pub robots: Vec<SimRobot>,
    /// Penalty (skin-like) surfaces.
    pub surfaces: Vec<PenaltySurface>,
    /// Rigid surfaces.
    pub rigid_surfaces: Vec<RigidSurface>,
    /// Sprung plates.
    pub plates: Vec<SprungPlate>,
    /// Compliant-base springs.
    pub bases: Vec<BaseSpring>,
    /// A held object.
    pub grasp: Option<Grasp>,
    time: f64,
    steps: u64,
    wrist: Vec<Wrench>,
    wrist_filtered: Vec<Wrench>,
    transducers: Vec<crate::env::ContactReading>,
    pushes: Vec<Vector3<f64>>,
    rng: SplitMix64,
}

impl Scene {
    /// An empty scene.
    ///
    /// # Errors
    /// Invalid timing or solver settings.
    pub fn new(config: SceneConfig) -> Result<Self> {
        if !(config.dt > 0.0
            && config.dt.is_finite()
            && config.substeps >= 1
            && config.solver_iterations >= 1
            && config.contact_frequency > 0.0)
        {
            return Err(config_err("dt > 0, substeps ≥ 1, solver_iterations ≥ 1 and contact_frequency > 0 are required"));
        }
        let mut world = PhysicsWorld {
            gravity: vec_glam(&config.gravity),
            ..PhysicsWorld::default()
        };
        world.integration_parameters.dt = config.dt / config.substeps as f64;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        world.integration_parameters.contact_softness =
            SpringCoefficients::new(config.contact_frequency, 10.0);
        Ok(Scene {
            world,
            config,
            sensors: SensorConfig::default(),
            robots: Vec::new(),
            surfaces: Vec::new(),
            rigid_surfaces: Vec::new(),
            plates: Vec::new(),
            bases: Vec::new(),
            grasp: None,
            time: 0.0,
            steps: 0,
            wrist: Vec::new(),
            wrist_filtered: Vec::new(),
            transducers: Vec::new(),
            pushes: Vec::new(),
            rng: SplitMix64::new(0),
        })
    }

    /// Set the sensor noise and filter (and reseed the noise).
    pub fn set_sensors(&mut self, sensors: SensorConfig) {
        self.sensors = sensors;
        self.rng = SplitMix64::new(sensors.seed);
    }

    /// Add a robot from URDF text; returns its index.
    ///
    /// # Errors
    /// As [`SimRobot::build`].
    pub fn add_robot(&mut self, xml: &str, options: &RobotOptions) -> Result<usize> {
        let r = SimRobot::build(&mut self.world, xml, options)?;
        self.robots.push(r);
        self.wrist.push(Wrench::default());
        self.wrist_filtered.push(Wrench::default());
        self.pushes.push(Vector3::zeros());
        Ok(self.robots.len() - 1)
    }

    /// Add a penalty surface that pushes every robot; returns its index.
    pub fn add_surface(&mut self, mut surface: PenaltySurface) -> usize {
        for (i, r) in self.robots.iter().enumerate() {
            surface.touch_robot(i, r, &self.world);
        }
        if let Some(g) = &self.grasp {
            surface.touch_collider(g.collider, &self.world);
        }
        self.surfaces.push(surface);
        self.surfaces.len() - 1
    }

    /// Simulated time \[s\].
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Control periods stepped so far.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Joint state of robot `r` as the encoders read it (with noise if configured).
    pub fn sense(&mut self, r: usize, q: &mut [f64], qd: &mut [f64]) {
        self.robots[r].read_state(&self.world, q, qd);
        if self.sensors.encoder_noise > 0.0 {
            for x in q.iter_mut() {
                *x += self.sensors.encoder_noise * self.rng.normal();
            }
        }
    }

    /// The wrist force/torque sensor of robot `r`: the wrench its end-effector body exerts on
    /// whatever it touches (world axes, moment about the end-effector frame origin), averaged
    /// over the last control period, with noise and filtering if configured. This is the
    /// `wrench` the core's laws expect.
    #[must_use]
    pub fn wrist_wrench(&self, r: usize) -> Wrench {
        self.wrist_filtered[r]
    }

    /// The noise-free wrist wrench (ground truth).
    #[must_use]
    pub fn wrist_wrench_true(&self, r: usize) -> Wrench {
        self.wrist[r]
    }

    /// The environment's force transducers, in the order penalty surfaces, rigid surfaces,
    /// sprung plates: the force on the environment over the last period, with the configured
    /// force noise and low-pass filter (the noise-free readings are on each element).
    #[must_use]
    pub fn transducers(&self) -> &[crate::env::ContactReading] {
        &self.transducers
    }

    /// Push robot `r`'s end-effector frame origin with `force` \[N\] (world axes) from now on
    /// (a hand, a test rig); the wrist sensor feels it like a contact.
    pub fn set_external_force(&mut self, r: usize, force: Vector3<f64>) {
        if let Some(p) = self.pushes.get_mut(r) {
            *p = force;
        }
    }

    /// World position of robot `r`'s end-effector frame.
    #[must_use]
    pub fn ee_pose(&self, r: usize) -> nalgebra::Isometry3<f64> {
        let robot = &self.robots[r];
        let x_w_body = crate::convert::pose_na(self.world.bodies[robot.ee_body()].position());
        let x_body_ee = robot
            .model
            .frame(robot.ee)
            .map(|f| f.placement())
            .unwrap_or_else(|_| nalgebra::Isometry3::identity());
        x_w_body * x_body_ee
    }

    /// Store the torques robot `r` applies during the next step.
    ///
    /// # Errors
    /// Wrong length, non-finite torques.
    pub fn set_torques(&mut self, r: usize, tau: &[f64]) -> Result<()> {
        self.robots
            .get_mut(r)
            .ok_or_else(|| config(format!("no robot {r}")))?
            .set_torques(tau)
    }

    /// Advance one control period.
    pub fn step(&mut self) {
        let sub_dt = self.world.integration_parameters.dt;
        for s in &mut self.surfaces {
            s.begin_period();
        }
        for s in &mut self.rigid_surfaces {
            s.begin_period();
        }
        for p in &mut self.plates {
            p.begin_period();
        }
        if let Some(g) = &mut self.grasp {
            g.begin_period();
        }
        let mut rigid_wrist = vec![Wrench::default(); self.robots.len()];
        for _ in 0..self.config.substeps {
            for r in &self.robots {
                r.reset_forces(&mut self.world);
            }
            // Objects: the held one and any other body a surface pushes (Rapier keeps user
            // forces until they are reset).
            let objects = self
                .grasp
                .iter()
                .map(|g| g.body)
                .chain(self.surfaces.iter().flat_map(PenaltySurface::object_bodies));
            for body in objects {
                self.world.bodies[body].reset_forces(true);
                self.world.bodies[body].reset_torques(true);
            }
            for r in &self.robots {
                r.apply_torques(&mut self.world);
            }
            for (i, f) in self.pushes.iter().enumerate() {
                if *f != Vector3::zeros() {
                    let p = self.ee_pose(i).translation.vector;
                    let body = self.robots[i].ee_body();
                    self.world.bodies[body].add_force_at_point(vec_glam(f), vec_glam(&p), true);
                    rigid_wrist[i].force += f;
                    rigid_wrist[i].torque += p.cross(f);
                }
            }
            for b in &mut self.bases {
                b.apply(&self.robots[b.robot], &mut self.world);
            }
            for s in &mut self.surfaces {
                s.apply(&mut self.world);
            }
            self.world.step();
            for s in &mut self.rigid_surfaces {
                s.after_substep(&self.world, sub_dt);
            }
            for p in &mut self.plates {
                p.after_substep(&self.world, sub_dt);
            }
            if let Some(g) = &mut self.grasp {
                g.after_substep(&self.world, sub_dt, self.config.solver_iterations);
            }
            for (i, r) in self.robots.iter().enumerate() {
                rigid_wrist[i] = rigid_wrist[i] + rigid_contact_wrench(&self.world, r);
            }
        }
        for s in &mut self.surfaces {
            s.end_period();
        }
        for s in &mut self.rigid_surfaces {
            s.end_period();
        }
        for p in &mut self.plates {
            p.end_period(&self.world);
        }
        if let Some(g) = &mut self.grasp {
            g.end_period();
        }
        self.update_wrist(&rigid_wrist);
        self.update_transducers();
        self.time = (self.steps + 1) as f64 * self.config.dt;
        self.steps += 1;
    }

    /// Assemble every robot's wrist wrench from what touched its end-effector body.
    fn update_wrist(&mut self, rigid: &[Wrench]) {
        let n_sub = self.config.substeps as f64;
        for (i, r) in self.robots.iter().enumerate() {
            let body = r.ee_body();
            // Force on the robot and its moment about the world origin.
            let mut on = Wrench::default();
            for s in &self.surfaces {
                on = on + s.wrench_on(body);
            }
            on = on + rigid[i];
            on.force /= n_sub;
            on.torque /= n_sub;
            let p_e = self.ee_pose(i).translation.vector;
            // Exerted by the tool: the negative, moment taken about the EE origin.
            let mut w = Wrench {
                force: -on.force,
                torque: -(on.torque - p_e.cross(&on.force)),
            };
            if let Some(g) = &self.grasp {
                if let Some(k) = g.joints.iter().position(|(ri, ..)| *ri == i) {
                    let gr = g.readings()[k];
                    w.force += gr.force;
                    w.torque += gr.torque;
                }
            }
            self.wrist[i] = w;
            let mut noisy = w;
            if self.sensors.force_noise > 0.0 || self.sensors.torque_noise > 0.0 {
                for k in 0..3 {
                    noisy.force[k] += self.sensors.force_noise * self.rng.normal();
                    noisy.torque[k] += self.sensors.torque_noise * self.rng.normal();
                }
            }
            let filtered = if self.sensors.force_filter_hz > 0.0 && self.steps > 0 {
                let a = 1.0
                    - (-core::f64::consts::TAU * self.sensors.force_filter_hz * self.config.dt)
                        .exp();
                let prev = self.wrist_filtered[i];
                Wrench {
                    force: prev.force + (noisy.force - prev.force) * a,
                    torque: prev.torque + (noisy.torque - prev.torque) * a,
                }
            } else {
                noisy
            };
            self.wrist_filtered[i] = filtered;
        }
    }
}

impl Scene {
    fn update_transducers(&mut self) {
        let truth: Vec<crate::env::ContactReading> = self
            .surfaces
            .iter()
            .map(|s| *s.reading())
            .chain(self.rigid_surfaces.iter().map(|s| *s.reading()))
            .chain(self.plates.iter().map(|p| *p.reading()))
            .collect();
        let a = if self.sensors.force_filter_hz > 0.0 && self.steps > 1 {
            1.0 - (-core::f64::consts::TAU * self.sensors.force_filter_hz * self.config.dt).exp()
        } else {
            1.0
        };
        let fresh = self.transducers.len() != truth.len();
        let mut out = Vec::with_capacity(truth.len());
        for (i, mut r) in truth.into_iter().enumerate() {
            if self.sensors.force_noise > 0.0 {
                let n = self.sensors.force_noise;
                r.force += Vector3::new(
                    n * self.rng.normal(),
                    n * self.rng.normal(),
                    n * self.rng.normal(),
                );
                r.normal_force += n * self.rng.normal();
            }
            if !fresh && a < 1.0 {
                let p = self.transducers[i];
                r.force = p.force + (r.force - p.force) * a;
                r.normal_force = p.normal_force + (r.normal_force - p.normal_force) * a;
            }
            out.push(r);
        }
        self.transducers = out;
    }
}

/// Rigid (Rapier-solver) contacts on a robot's end-effector body over one substep: the force
/// on the robot and its moment about the world origin.
fn rigid_contact_wrench(world: &PhysicsWorld, robot: &SimRobot) -> Wrench {
    let body = robot.ee_body();
    let dt = world.integration_parameters.dt;
    let mut w = Wrench::default();
    for c in robot.colliders() {
        let Some(parent) = world.colliders[c.handle].parent() else {
            continue;
        };
        if parent != body {
            continue;
        }
        for pair in world.narrow_phase.contact_pairs_with(c.handle) {
            if !pair.has_any_active_contact() {
                continue;
            }
            let imp = crate::convert::vec_na(pair.total_impulse());
            // total_impulse pushes collider2 away from collider1.
            let on_robot = if pair.collider1 == c.handle {
                -imp
            } else {
                imp
            } / dt;
            let mut p = crate::convert::vec_na(world.bodies[body].translation());
            if let Some(m) = pair.manifolds().first() {
                if let Some(pt) = m.points.first() {
                    let c1 = &world.colliders[pair.collider1];
                    p = crate::convert::vec_na(c1.position().transform_point(pt.local_p1));
                }
            }
            w.force += on_robot;
            w.torque += p.cross(&on_robot);
        }
    }
    w
}

fn config_err(what: &str) -> crate::SimError {
    config(what)
}
