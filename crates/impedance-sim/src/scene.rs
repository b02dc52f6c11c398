//! A scene: the Rapier world, its robots and environment, stepped one control period at a
//! time (sense → control → actuate → step is the runner's loop; this is the "step").

use crate::convert::vec_glam;
use crate::env::{ContactReading, Element, Grasp, PenaltySurface};
use crate::error::{config, Result};
use crate::robot::{RobotOptions, SimRobot};
pub use crate::sensors::SensorConfig;
use crate::sensors::Sensors;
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

/// The world and everything in it.
pub struct Scene {
    /// Rapier's world (public for custom scenes; prefer the methods).
    pub world: PhysicsWorld,
    /// Timing and solver settings.
    pub config: SceneConfig,
    /// Robots, in insertion order.
    pub robots: Vec<SimRobot>,
    /// Surfaces, bases, held objects: stepped in insertion order (see [`Element`]).
    pub elements: Vec<Box<dyn Element>>,
    sensors: Sensors,
    time: f64,
    steps: u64,
    wrist: Vec<Wrench>,
    wrist_filtered: Vec<Wrench>,
    transducers: Vec<ContactReading>,
    /// Per robot: the push on its end effector and the time it starts \[s\].
    pushes: Vec<(Vector3<f64>, f64)>,
    rigid_wrist: Vec<Wrench>,
    /// The end-effector bodies' motion at the start of the period, and the flange sensors.
    flange_before: Vec<crate::flange::BodyMotion>,
    flange: Vec<Wrench>,
    backend: crate::plant::Backend,
}

/// Most physics substeps per control period.
pub const MAX_SUBSTEPS: usize = 1000;
/// Most solver iterations per substep.
pub const MAX_SOLVER_ITERATIONS: usize = 1000;
/// Shortest control period \[s\] (1 µs; a 1 MHz loop is beyond any robot).
pub const MIN_DT: f64 = 1e-6;

impl Scene {
    /// An empty scene.
    ///
    /// # Errors
    /// Invalid timing or solver settings.
    pub fn new(config: SceneConfig) -> Result<Self> {
        if !(config.dt >= MIN_DT
            && config.dt.is_finite()
            && (1..=MAX_SUBSTEPS).contains(&config.substeps)
            && (1..=MAX_SOLVER_ITERATIONS).contains(&config.solver_iterations)
            && config.contact_frequency > 0.0
            && config.contact_frequency.is_finite())
        {
            return Err(config_err(&format!(
                "dt ≥ {MIN_DT:e} s and finite, 1 ≤ substeps ≤ {MAX_SUBSTEPS}, 1 ≤ solver_iterations ≤ {MAX_SOLVER_ITERATIONS} and a finite contact_frequency > 0 are required (got dt = {}, substeps = {}, solver_iterations = {}, contact_frequency = {})",
                config.dt, config.substeps, config.solver_iterations, config.contact_frequency
            )));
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
            robots: Vec::new(),
            elements: Vec::new(),
            sensors: Sensors::new(SensorConfig::default()),
            time: 0.0,
            steps: 0,
            wrist: Vec::new(),
            wrist_filtered: Vec::new(),
            transducers: Vec::new(),
            pushes: Vec::new(),
            rigid_wrist: Vec::new(),
            flange_before: Vec::new(),
            flange: Vec::new(),
            backend: crate::plant::Backend::Rapier,
        })
    }

    /// Which engine integrates the arms (see [`crate::plant`]).
    #[must_use]
    pub fn backend(&self) -> crate::plant::Backend {
        self.backend
    }

    /// Integrate the arms with `backend` from now on, carrying their state over.
    /// [`Backend::Core`](crate::plant::Backend::Core) needs a scene whose only dynamic bodies
    /// are the robots' and whose elements all run on it (penalty surfaces, base springs); an
    /// element added later that does not (a rigid surface, a held object) switches the scene
    /// back to Rapier, which [`backend`](Self::backend) then reports.
    ///
    /// # Errors
    /// [`SimError::InvalidConfig`](crate::SimError::InvalidConfig) naming what needs Rapier.
    pub fn set_backend(&mut self, backend: crate::plant::Backend) -> Result<()> {
        if backend == crate::plant::Backend::Core {
            if let Some(e) = self.elements.iter().find(|e| !e.runs_on_core()) {
                return Err(config(format!(
                    "the core backend cannot run element `{}` (rigid bodies, rigid contacts and held objects need Rapier): use the rapier backend",
                    e.name()
                )));
            }
            let own: std::collections::HashSet<RigidBodyHandle> = self
                .robots
                .iter()
                .flat_map(|r| (0..r.nv()).map(|i| r.body(i)).chain(r.mount().map(|m| m.0)))
                .collect();
            if let Some((h, _)) = self
                .world
                .bodies
                .iter()
                .find(|(h, b)| b.is_dynamic() && !own.contains(h))
            {
                return Err(config(format!(
                    "the core backend integrates only the robots' links; the scene has another dynamic body ({h:?}): use the rapier backend"
                )));
            }
        }
        for r in &mut self.robots {
            r.use_backend(&mut self.world, backend)?;
        }
        self.backend = backend;
        Ok(())
    }

    /// The sensor settings.
    #[must_use]
    pub fn sensors(&self) -> &SensorConfig {
        &self.sensors.config
    }

    /// Set the sensor noise and filter (and reseed the noise).
    pub fn set_sensors(&mut self, sensors: SensorConfig) {
        self.sensors = Sensors::new(sensors);
    }

    /// Add a robot from URDF text; returns its index.
    ///
    /// # Errors
    /// As [`SimRobot::build`].
    pub fn add_robot(&mut self, xml: &str, options: &RobotOptions) -> Result<usize> {
        let mut r = SimRobot::build(&mut self.world, xml, options)?;
        r.use_backend(&mut self.world, self.backend)?;
        for e in &mut self.elements {
            e.touch_robot(self.robots.len(), &r, &self.world);
        }
        self.robots.push(r);
        self.rigid_wrist.push(Wrench::default());
        self.wrist.push(Wrench::default());
        self.wrist_filtered.push(Wrench::default());
        self.flange_before.push(Default::default());
        self.flange.push(Wrench::default());
        self.pushes.push((Vector3::zeros(), 0.0));
        Ok(self.robots.len() - 1)
    }

    /// Add an element (it touches every robot and every object already there); returns its
    /// index in [`elements`](Self::elements).
    pub fn add<E: Element>(&mut self, mut element: E) -> usize {
        for (i, r) in self.robots.iter().enumerate() {
            element.touch_robot(i, r, &self.world);
        }
        for other in &self.elements {
            if let Some(c) = other.object_collider() {
                element.touch_object(c, &self.world);
            }
        }
        if let Some(c) = element.object_collider() {
            for other in &mut self.elements {
                other.touch_object(c, &self.world);
            }
        }
        if self.backend == crate::plant::Backend::Core && !element.runs_on_core() {
            // Switching back carries the exact state over; it cannot fail.
            let _ = self.set_backend(crate::plant::Backend::Rapier);
        }
        self.elements.push(Box::new(element));
        self.elements.len() - 1
    }

    /// Add a penalty surface that pushes every robot and object; returns its index.
    pub fn add_surface(&mut self, surface: PenaltySurface) -> usize {
        self.add(surface)
    }

    /// [`add_surface`](Self::add_surface), refused when a collider it pushes starts more than
    /// `max_penetration` \[m\] inside it (a surface that swallows links would fling them out
    /// at the first step); the scene is then left as it was.
    ///
    /// # Errors
    /// [`SimError::InvalidConfig`](crate::SimError::InvalidConfig) naming each such collider and its depth.
    pub fn add_surface_checked(
        &mut self,
        surface: PenaltySurface,
        max_penetration: f64,
    ) -> Result<usize> {
        if !(max_penetration >= 0.0) {
            return Err(config("the largest initial penetration must be ≥ 0 m"));
        }
        let name = surface.name.clone();
        let i = self.add(surface);
        let deep: Vec<String> = self
            .element::<PenaltySurface>(i)
            .map(|s| s.penetrations(&self.world))
            .unwrap_or_default()
            .into_iter()
            .filter(|(_, d)| *d > max_penetration)
            .map(|(c, d)| format!("{c} {:.1} mm", d * 1e3))
            .collect();
        if deep.is_empty() {
            return Ok(i);
        }
        self.elements.pop();
        Err(config(format!(
            "surface `{name}` starts with colliders deep inside it ({}; more than {max_penetration} m): move it, make it smaller or thinner, or choose the links it pushes",
            deep.join(", ")
        )))
    }

    /// Element `index` as a `E`, if it is one.
    #[must_use]
    pub fn element<E: Element>(&self, index: usize) -> Option<&E> {
        self.elements.get(index)?.as_ref().as_any().downcast_ref()
    }

    /// Element `index` as a `E`, if it is one.
    pub fn element_mut<E: Element>(&mut self, index: usize) -> Option<&mut E> {
        self.elements
            .get_mut(index)?
            .as_mut()
            .as_any_mut()
            .downcast_mut()
    }

    /// Every element that is a `E`, in insertion order.
    pub fn elements_of<E: Element>(&self) -> impl Iterator<Item = &E> {
        self.elements
            .iter()
            .filter_map(|e| e.as_ref().as_any().downcast_ref())
    }

    /// The noise-free contact reading of element `index` over the last period (default if it
    /// measures none).
    #[must_use]
    pub fn reading(&self, index: usize) -> ContactReading {
        self.elements
            .get(index)
            .and_then(|e| e.reading())
            .copied()
            .unwrap_or_default()
    }

    /// The held object, if any.
    #[must_use]
    pub fn grasp(&self) -> Option<&Grasp> {
        self.elements_of::<Grasp>().next()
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
        self.sensors.encoders(q);
    }

    /// The ideal contact wrench of robot `r`, the wrist reading the scenarios' laws get: the
    /// wrench its end-effector body exerts on whatever it touches, summed from the contact
    /// forces the simulator applied (world axes, moment about the end-effector frame origin),
    /// averaged over the last control period, with noise and filtering if configured. This is
    /// the `wrench` the core's laws expect; it is not a measurement (no weight, no inertia of
    /// the link beyond a sensor): [`flange_wrench`](Self::flange_wrench) is.
    #[must_use]
    pub fn wrist_wrench(&self, r: usize) -> Wrench {
        self.wrist_filtered[r]
    }

    /// The noise-free ideal contact wrench (what [`wrist_wrench`](Self::wrist_wrench) reads
    /// before noise and filtering).
    #[must_use]
    pub fn wrist_wrench_true(&self, r: usize) -> Wrench {
        self.wrist[r]
    }

    /// The measuring wrist force/torque sensor of robot `r` over the last period: the wrench
    /// the last joint passes into the end-effector body, from that body's Newton–Euler balance
    /// on Rapier's motion (see [`crate::flange`]); world axes, moment about the end-effector
    /// origin, noise-free. It reads the ideal contact wrench plus the weight and the inertial
    /// forces of the last link (logged on `/wrench/flange`).
    #[must_use]
    pub fn flange_wrench(&self, r: usize) -> Wrench {
        self.flange[r]
    }

    /// The environment's force transducers, one per element that measures a contact, in
    /// insertion order: the force on the environment over the last period, with the configured
    /// force noise and low-pass filter (the noise-free readings are on each element).
    #[must_use]
    pub fn transducers(&self) -> &[crate::env::ContactReading] {
        &self.transducers
    }

    /// Push robot `r`'s end-effector frame origin with `force` \[N\] (world axes) from now on
    /// (a hand, a test rig); the wrist sensor feels it like a contact.
    pub fn set_external_force(&mut self, r: usize, force: Vector3<f64>) {
        self.schedule_external_force(r, force, self.time);
    }

    /// Push robot `r`'s end-effector frame origin with `force` \[N\] (world axes) from the
    /// period that starts at `from` \[s\] on (a step input inside one run).
    pub fn schedule_external_force(&mut self, r: usize, force: Vector3<f64>, from: f64) {
        if let Some(p) = self.pushes.get_mut(r) {
            *p = (force, from);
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
        let iterations = self.config.solver_iterations;
        for e in &mut self.elements {
            e.begin_period();
        }
        self.rigid_wrist
            .iter_mut()
            .for_each(|w| *w = Wrench::default());
        for (before, r) in self.flange_before.iter_mut().zip(&self.robots) {
            *before = crate::flange::motion(r, &self.world);
        }
        let core = self.backend == crate::plant::Backend::Core;
        for _ in 0..self.config.substeps {
            for r in &self.robots {
                r.reset_forces(&mut self.world);
            }
            // Objects that elements push or hold (Rapier keeps user forces until reset).
            let bodies = &mut self.world.bodies;
            for e in &self.elements {
                e.pushed_bodies(&mut |body| {
                    bodies[body].reset_forces(true);
                    bodies[body].reset_torques(true);
                });
            }
            if !core {
                for r in &self.robots {
                    r.update_friction(&mut self.world);
                    r.apply_torques(&mut self.world);
                }
            }
            // A push applies from the period whose start is within half a period of `from`.
            let now = self.time + 0.5 * self.config.dt;
            for (i, (f, from)) in self.pushes.iter().enumerate() {
                if *f != Vector3::zeros() && now >= *from {
                    let p = self.ee_pose(i).translation.vector;
                    let body = self.robots[i].ee_body();
                    self.world.bodies[body].add_force_at_point(vec_glam(f), vec_glam(&p), true);
                    self.rigid_wrist[i].force += f;
                    self.rigid_wrist[i].torque += p.cross(f);
                }
            }
            for e in &mut self.elements {
                e.before_substep(&self.robots, &mut self.world);
            }
            if core {
                for r in &mut self.robots {
                    r.step_core(&mut self.world, sub_dt);
                }
            } else {
                self.world.step();
            }
            for e in &mut self.elements {
                e.after_substep(&self.world, sub_dt, iterations);
            }
            if !core {
                for (i, r) in self.robots.iter().enumerate() {
                    self.rigid_wrist[i] =
                        self.rigid_wrist[i] + rigid_contact_wrench(&self.world, r);
                }
            }
        }
        for e in &mut self.elements {
            e.end_period(&self.world);
        }
        self.update_wrist();
        self.update_transducers();
        self.time = (self.steps + 1) as f64 * self.config.dt;
        self.steps += 1;
    }

    /// Assemble every robot's wrist wrench from what touched its end-effector body.
    fn update_wrist(&mut self) {
        let n_sub = self.config.substeps as f64;
        for i in 0..self.robots.len() {
            let body = self.robots[i].ee_body();
            // Force on the robot and its moment about the world origin.
            let mut on = Wrench::default();
            for e in &self.elements {
                if let Some(w) = e.wrench_on(body) {
                    on = on + w;
                }
            }
            on = on + self.rigid_wrist[i];
            on.force /= n_sub;
            on.torque /= n_sub;
            let p_e = self.ee_pose(i).translation.vector;
            // Exerted by the tool: the negative, moment taken about the EE origin.
            let mut w = Wrench {
                force: -on.force,
                torque: -(on.torque - p_e.cross(&on.force)),
            };
            for e in &self.elements {
                if let Some(held) = e.wrist_wrench(i) {
                    w.force += held.force;
                    w.torque += held.torque;
                    // On the body, moment about the world origin.
                    on.force -= held.force;
                    on.torque -= held.torque + p_e.cross(&held.force);
                }
            }
            self.flange[i] = crate::flange::cut_wrench(
                &self.robots[i],
                &self.world,
                &self.flange_before[i],
                &on,
                &self.config.gravity,
                &p_e,
                self.config.dt,
            );
            self.wrist[i] = w;
            self.wrist_filtered[i] = self.sensors.wrist(i, w, self.config.dt);
        }
    }

    fn update_transducers(&mut self) {
        self.transducers.clear();
        self.transducers
            .extend(self.elements.iter().filter_map(|e| e.reading().copied()));
        self.sensors
            .transducers(&mut self.transducers, self.config.dt);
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
