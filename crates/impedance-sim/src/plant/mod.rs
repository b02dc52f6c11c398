//! The core backend: an arm's joints integrated by `impedance-core`'s own articulated
//! dynamics instead of Rapier's multibody.
//!
//! The plant is the robot's model restated in the world frame (its root placed at `X_WB`, the
//! world's gravity), with a prismatic mount as one more joint at the root. Each substep:
//!
//! 1. the environment's forces are read off the links' Rapier bodies (every element and push
//!    applies them as it does on Rapier: `add_force_at_point` on a link body) and mapped to
//!    joint torques through the links' Jacobians, `τ_ext = Σ_k J_kᵀ F_k` (one backward pass);
//! 2. the velocity is updated semi-implicitly, implicit in the joints' viscous damping:
//!    `(M + h D) q̇⁺ = M q̇ + h (τ + τ_ext − C(q, q̇) q̇ − g(q))` (CRBA and RNEA of the core,
//!    armature in `M`), then dry friction and position limits as bounded impulses
//!    (`solve.rs`);
//! 3. the position follows with the new velocity, `q⁺ = q + h q̇⁺` (symplectic Euler);
//! 4. the links' Rapier bodies and colliders are moved to the new forward kinematics and
//!    given the new velocities, so penalty queries, sensors and logs read them as before.
//!
//! Why this integrator, and its limit, is in `ARCHITECTURE.md` ("The core backend").

pub(crate) mod solve;

use crate::convert::{pose_glam, vec_glam, vec_na};
use crate::error::{config, Result, SimError};
use crate::robot::{JointFriction, Mount, SimRobot};
use impedance_core::algo::{crba, forward_kinematics, nonlinear_effects};
use impedance_core::model::{Inertia, JointKind, JointLimits, ModelBuilder};
use impedance_core::{Data, Model};
use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use solve::{Row, Solver};

/// Which engine integrates a scene's arms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// Rapier's reduced-coordinate multibody and solver: rigid bodies, rigid contacts and
    /// closed chains (a held object) need it.
    #[default]
    Rapier,
    /// The core's articulated dynamics ([`crate::plant`]): arms with penalty contacts,
    /// compliant bases and pushes.
    Core,
}

impl Backend {
    /// Its name (`rapier`, `core`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Backend::Rapier => "rapier",
            Backend::Core => "core",
        }
    }

    /// Parse `rapier` or `core`.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`] naming both.
    pub fn parse(s: &str) -> Result<Backend> {
        match s {
            "rapier" => Ok(Backend::Rapier),
            "core" => Ok(Backend::Core),
            _ => Err(SimError::InvalidValue {
                key: "--backend".into(),
                value: s.into(),
                reason: "`core` or `rapier`".into(),
            }),
        }
    }
}

impl core::fmt::Display for Backend {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A collider that moves with a plant body.
#[derive(Debug, Clone, Copy)]
struct Moving {
    handle: ColliderHandle,
    body: usize,
    local: Isometry3<f64>,
}

/// One robot integrated by the core.
#[derive(Clone)]
pub(crate) struct CorePlant {
    model: Model,
    data: Data,
    /// 1 with a prismatic mount (the plant's joint 0), else 0.
    offset: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// Per plant joint: its Rapier body, the body's centre of mass (body frame), its joint
    /// axis (body frame), revolute or not, its parent.
    bodies: Vec<RigidBodyHandle>,
    coms: Vec<Vector3<f64>>,
    axes: Vec<Vector3<f64>>,
    revolute: Vec<bool>,
    parents: Vec<Option<usize>>,
    colliders: Vec<Moving>,
    friction: Vec<JointFriction>,
    viscous: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per plant joint, reused: world poses, world joint axes, centres of mass (world),
    /// external force and moment about the world origin, body velocities (origin, angular),
    /// joint torques, right-hand side.
    poses: Vec<Isometry3<f64>>,
    world_axes: Vec<Vector3<f64>>,
    world_coms: Vec<Vector3<f64>>,
    force: Vec<(Vector3<f64>, Vector3<f64>)>,
    twist: Vec<(Vector3<f64>, Vector3<f64>)>,
    tau: Vec<f64>,
    rhs: Vec<f64>,
    solver: Box<Solver>,
}

/// The plant model of `robot`: its model in the world frame, a prismatic mount as joint 0.
fn plant_model(robot: &SimRobot, gravity: Vector3<f64>) -> Result<(Model, usize)> {
    let arm = &robot.model;
    let mut b = ModelBuilder::new(arm.name());
    let base = *robot.base_pose();
    let offset = match robot.mount_kind() {
        Mount::Fixed => 0,
        Mount::Prismatic { axis, mass } => {
            let axis_local = base.rotation.inverse() * axis.normalize();
            let j = b.add_joint("mount", None, JointKind::Prismatic, axis_local, base)?;
            let i = mass * 0.01; // as Rapier's mount body (robot/build.rs)
            b.set_inertia(
                j,
                Inertia::new(mass, Vector3::zeros(), Matrix3::from_diagonal_element(i))?,
            )?;
            1
        }
    };
    for j in arm.joints() {
        let (parent, placement) = match j.parent() {
            Some(p) => (Some(p + offset), j.placement()),
            None if offset == 1 => (Some(0), j.placement()),
            None => (None, base * j.placement()),
        };
        let k = b.add_joint(j.name(), parent, j.kind(), j.axis(), placement)?;
        b.set_inertia(k, *j.inertia())?;
        b.set_armature(k, j.armature())?;
    }
    b.set_gravity(gravity);
    Ok((b.build()?, offset))
}

impl core::fmt::Debug for CorePlant {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("CorePlant")
            .field("model", &self.model.name())
            .field("q", &self.q)
            .field("qd", &self.qd)
            .finish_non_exhaustive()
    }
}

impl CorePlant {
    /// The plant of `robot` in `world`, starting from Rapier's state of it now.
    pub fn new(robot: &SimRobot, world: &PhysicsWorld) -> Result<CorePlant> {
        let (model, offset) = plant_model(robot, vec_na(world.gravity))?;
        let n = model.nv();
        let nv = robot.nv();
        let mut q = vec![0.0; n];
        let mut qd = vec![0.0; n];
        robot.read_state(world, &mut q[offset..], &mut qd[offset..]);
        let mut bodies = Vec::with_capacity(n);
        if let Some((body, _)) = robot.mount() {
            bodies.push(body);
            if let Some((x, v)) = robot.mount_state(world) {
                (q[0], qd[0]) = (x, v);
            }
        }
        bodies.extend((0..nv).map(|i| robot.body(i)));
        let joints = model.joints();
        // The limits as the robot's model states them (the plant model is kinematics and
        // inertia only).
        let arm = robot.model.joints();
        let colliders = robot
            .colliders()
            .iter()
            .filter_map(|c| {
                let col = &world.colliders[c.handle];
                let parent = col.parent()?;
                let body = bodies.iter().position(|b| *b == parent)?;
                let local = crate::convert::pose_na(col.position_wrt_parent()?);
                Some(Moving {
                    handle: c.handle,
                    body,
                    local,
                })
            })
            .collect();
        let mut friction = vec![JointFriction::NONE; offset];
        friction.extend_from_slice(robot.friction());
        // Each joint's position bounds: none for the mount or a continuous joint.
        let (lower, upper): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|k| match k.checked_sub(offset).map(|a| &arm[a]) {
                Some(j) if j.kind() != JointKind::Continuous => {
                    let l: &JointLimits = j.limits();
                    (l.lower, l.upper)
                }
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            })
            .unzip();
        let mut plant = CorePlant {
            data: Data::new(&model),
            offset,
            bodies,
            coms: joints.iter().map(|j| j.inertia().com).collect(),
            axes: joints.iter().map(|j| j.axis()).collect(),
            revolute: joints
                .iter()
                .map(|j| j.kind() != JointKind::Prismatic)
                .collect(),
            parents: joints.iter().map(|j| j.parent()).collect(),
            colliders,
            viscous: friction.iter().map(|f| f.viscous).collect(),
            friction,
            lower,
            upper,
            poses: vec![Isometry3::identity(); n],
            world_axes: vec![Vector3::zeros(); n],
            world_coms: vec![Vector3::zeros(); n],
            force: vec![(Vector3::zeros(), Vector3::zeros()); n],
            twist: vec![(Vector3::zeros(), Vector3::zeros()); n],
            tau: vec![0.0; n],
            rhs: vec![0.0; n],
            solver: Box::default(),
            q,
            qd,
            model,
        };
        plant.update_poses()?;
        Ok(plant)
    }

    /// The arm's joint state (core order).
    pub fn read(&self, q: &mut [f64], qd: &mut [f64]) {
        let o = self.offset;
        let n = self.q.len() - o;
        q[..n].copy_from_slice(&self.q[o..]);
        qd[..n].copy_from_slice(&self.qd[o..]);
    }

    /// Mark the state non-finite (a failed step: the runner reports the divergence).
    pub fn poison(&mut self) {
        self.q.fill(f64::NAN);
        self.qd.fill(f64::NAN);
    }

    /// The mount's position \[m\] and velocity [m/s], if it has one.
    pub fn mount_state(&self) -> Option<(f64, f64)> {
        (self.offset == 1).then(|| (self.q[0], self.qd[0]))
    }

    /// Set the arm's joint state and the mount's (`None`: keep it), and move the bodies.
    pub fn set_state(
        &mut self,
        world: &mut PhysicsWorld,
        q: &[f64],
        qd: &[f64],
        mount: Option<(f64, f64)>,
    ) -> Result<()> {
        let o = self.offset;
        self.q[o..].copy_from_slice(q);
        self.qd[o..].copy_from_slice(qd);
        if let (Some((x, v)), 1) = (mount, o) {
            (self.q[0], self.qd[0]) = (x, v);
        }
        self.update_poses()?;
        self.write_bodies(world);
        Ok(())
    }

    /// The bodies' poses, joint axes and centres of mass at `q` (world).
    fn update_poses(&mut self) -> Result<()> {
        forward_kinematics(&self.model, &mut self.data, &self.q)?;
        for k in 0..self.poses.len() {
            let x = self.data.body_pose(k)?;
            self.world_axes[k] = x.rotation * self.axes[k];
            self.world_coms[k] = (x * nalgebra::Point3::from(self.coms[k])).coords;
            self.poses[k] = x;
        }
        Ok(())
    }

    /// Generalised forces of the forces and torques the elements put on the link bodies.
    fn external_torques(&mut self, world: &PhysicsWorld) {
        for (k, b) in self.bodies.iter().enumerate() {
            let body = &world.bodies[*b];
            let f = vec_na(body.user_force());
            let c = vec_na(body.center_of_mass());
            self.force[k] = (f, vec_na(body.user_torque()) + c.cross(&f));
        }
        for k in (0..self.bodies.len()).rev() {
            let (f, m) = self.force[k];
            let (a, o) = (self.world_axes[k], self.poses[k].translation.vector);
            self.tau[k] = if self.revolute[k] {
                a.dot(&(m - o.cross(&f)))
            } else {
                a.dot(&f)
            };
            if let Some(p) = self.parents[k] {
                self.force[p].0 += f;
                self.force[p].1 += m;
            }
        }
    }

    /// Advance one substep of `h` \[s\] with the actuators' torques `tau` (arm joints).
    #[allow(clippy::needless_range_loop)] // rows of M, τ and q̇ indexed as the algebra writes them
    ///
    /// # Errors
    /// A core error (a non-finite state: the simulation diverged).
    pub fn step(&mut self, world: &mut PhysicsWorld, h: f64, tau: &[f64]) -> Result<()> {
        let (n, o) = (self.q.len(), self.offset);
        self.external_torques(world);
        for (t, a) in self.tau[o..].iter_mut().zip(tau) {
            *t += a;
        }
        let bias = nonlinear_effects(&self.model, &mut self.data, &self.q, &self.qd)?;
        for k in 0..n {
            self.rhs[k] = h * (self.tau[k] - bias[k]);
        }
        let m = crba(&self.model, &mut self.data, &self.q)?;
        for i in 0..n {
            self.rhs[i] += (0..n).map(|j| m[(i, j)] * self.qd[j]).sum::<f64>();
        }
        self.solver
            .set_matrix(n, |i, j| m[(i, j)], h, &self.viscous);
        if !self.solver.factor(n) {
            return Err(config(
                "core backend: the mass matrix is not positive definite",
            ));
        }
        self.solver.solve(n, &mut self.rhs);
        self.rows(h);
        self.solver.constrain(n, &mut self.rhs);
        for k in 0..n {
            self.qd[k] = self.rhs[k];
            self.q[k] += h * self.qd[k];
        }
        self.update_poses()?;
        self.write_bodies(world);
        Ok(())
    }

    /// The constraint rows of this substep: each joint's dry friction at its level now, and
    /// the limits the unconstrained velocity `rhs` would cross.
    fn rows(&mut self, h: f64) {
        let s = &mut *self.solver;
        s.nrows = 0;
        let mut push = |joint: usize, target: f64, lo: f64, hi: f64| {
            s.rows[s.nrows] = Row {
                joint,
                target,
                lo,
                hi,
                lambda: 0.0,
            };
            s.nrows += 1;
        };
        for k in 0..self.q.len() {
            let level = self.friction[k].level(self.qd[k]);
            if level > 0.0 {
                push(k, 0.0, -h * level, h * level);
            }
            let next = self.q[k] + h * self.rhs[k];
            if next < self.lower[k] {
                push(k, (self.lower[k] - self.q[k]) / h, 0.0, f64::INFINITY);
            } else if next > self.upper[k] {
                push(k, (self.upper[k] - self.q[k]) / h, f64::NEG_INFINITY, 0.0);
            }
        }
    }

    /// Move the link bodies and their colliders to the poses now and give them the joint
    /// velocities' body velocities (centre-of-mass velocity and angular velocity).
    fn write_bodies(&mut self, world: &mut PhysicsWorld) {
        for k in 0..self.bodies.len() {
            let (a, o) = (self.world_axes[k], self.poses[k].translation.vector);
            let (mut v, mut w) = match self.parents[k] {
                Some(p) => {
                    let (vp, wp) = self.twist[p];
                    let op = self.poses[p].translation.vector;
                    (vp + wp.cross(&(o - op)), wp)
                }
                None => (Vector3::zeros(), Vector3::zeros()),
            };
            if self.revolute[k] {
                w += a * self.qd[k];
            } else {
                v += a * self.qd[k];
            }
            self.twist[k] = (v, w);
            let body = &mut world.bodies[self.bodies[k]];
            body.set_position(pose_glam(&self.poses[k]), false);
            body.set_linvel(vec_glam(&(v + w.cross(&(self.world_coms[k] - o)))), false);
            body.set_angvel(vec_glam(&w), false);
        }
        for c in &self.colliders {
            let x = self.poses[c.body] * c.local;
            world.colliders[c.handle].set_position(pose_glam(&x));
        }
    }
}
