//! A robot from URDF as one Rapier multibody (reduced coordinates), in the core's joint order.
//!
//! * Bodies are placed at the core's forward kinematics of `q0`, with the URDF inertias
//!   (rotated by the inertial `rpy`, links welded by fixed joints merged) as additional mass
//!   properties; colliders are primitive shapes with zero density.
//! * Joint `i` connects body `parent(i)` (or the fixed mount) with `local_frame1 = X_PJ · B`,
//!   `local_frame2 = B`, where `B` turns Rapier's joint X axis onto the URDF axis.
//! * Rapier's hidden defaults are switched off: the 0.1 N·m·s/rad joint damping on every DoF,
//!   contacts between adjacent links, sleeping. Robot colliders never collide with each other
//!   (one interaction group), only with the environment.
//! * Armature, and optionally the URDF damping and Coulomb friction, go to Rapier's per-DoF
//!   `armature_mut`, `damping_mut` (implicitly integrated) and `frictions_mut`.

use crate::convert::{mat_glam, pose_glam, pose_na, vec_glam, vec_na};
use crate::error::{config, Result};
use impedance_core::model::JointKind;
use impedance_core::{forward_kinematics, Data, FrameId, Model};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

mod build;
mod friction;
use build::{attach_colliders, initialise_joints, insert_links, insert_mount, load_model};
pub use friction::JointFriction;

/// Interaction group of robot colliders.
pub(crate) const ROBOT_GROUP: Group = Group::GROUP_1;
/// Interaction group of environment colliders.
pub(crate) const ENV_GROUP: Group = Group::GROUP_2;

/// How the robot's root is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mount {
    /// Bolted to the world at the base pose.
    Fixed,
    /// On a prismatic compliant base (paper S4): a body of `mass` \[kg\] sliding along the world
    /// axis `axis`; the spring is an environment element ([`crate::env::BaseSpring`]).
    Prismatic {
        /// Sliding axis, world frame (normalised).
        axis: Vector3<f64>,
        /// Moving mass `M_b` \[kg\].
        mass: f64,
    },
}

/// Options for [`SimRobot::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobotOptions {
    /// End-effector frame (default: `ee`, else the loader's choice).
    pub ee_frame: Option<String>,
    /// Pose of the robot's root frame in the world, `X_WB`.
    pub base: Isometry3<f64>,
    /// Initial joint positions (`nv`); zeros if empty.
    pub q0: Vec<f64>,
    /// How the root is held.
    pub mount: Mount,
    /// Apply the URDF `<dynamics damping>` as joint damping (default off: controllers and
    /// sim then agree on the dynamics; turn on to test robustness).
    pub urdf_damping: bool,
    /// Apply the URDF `<dynamics friction>` as Coulomb friction, with stiction at the same
    /// level (default on; our URDFs carry none).
    pub urdf_friction: bool,
    /// Each joint's friction in the plant (Stribeck dry friction and viscous friction,
    /// [`JointFriction`]); empty (the default): the URDF's, as `urdf_friction` and
    /// `urdf_damping` say.
    pub friction: Vec<JointFriction>,
    /// The actuators deliver at most the URDF `<limit effort>` of each joint: a larger command
    /// is clipped in the plant (logged as `tau_applied` beside `tau_cmd`). Default on; off
    /// gives the ideal actuator that applies any finite torque.
    pub actuator_saturation: bool,
}

impl Default for RobotOptions {
    fn default() -> Self {
        RobotOptions {
            ee_frame: None,
            base: Isometry3::identity(),
            q0: Vec::new(),
            mount: Mount::Fixed,
            urdf_damping: false,
            urdf_friction: true,
            friction: Vec::new(),
            actuator_saturation: true,
        }
    }
}

/// The sliding body of a [`Mount::Prismatic`] in Rapier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MountBody {
    /// The body.
    pub body: RigidBodyHandle,
    /// Its link in the multibody.
    pub link_id: usize,
    /// Its DoF in the multibody's generalised coordinates.
    pub dof: usize,
    /// Sliding axis, world frame (unit).
    pub axis: Vector3<f64>,
}

/// What [`SimRobot::build`] has placed in the world so far.
struct Placed {
    ground: RigidBodyHandle,
    /// The body the arm hangs from: the ground, or the mount.
    root: RigidBodyHandle,
    mount: Option<MountBody>,
    links: Vec<Link>,
    handle: Option<MultibodyJointHandle>,
}

/// One moving joint of the robot in Rapier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Link {
    pub body: RigidBodyHandle,
    pub link_id: usize,
    pub dof: usize,
    pub kind: JointKind,
    pub axis: Vector3<f64>,
    pub parent_body: RigidBodyHandle,
    pub parent_dynamic: bool,
}

/// A collider of the robot and the frame it hangs on.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotCollider {
    /// Rapier collider.
    pub handle: ColliderHandle,
    /// Body (core joint index) it is attached to, `None` for the root.
    pub body: Option<usize>,
    /// URDF link it came from.
    pub link: String,
}

/// A robot in a Rapier world.
#[derive(Debug, Clone)]
pub struct SimRobot {
    /// The core model (arm only, in the robot's base frame) — the same numbers Rapier uses.
    pub model: Model,
    /// Its end-effector frame.
    pub ee: FrameId,
    pub(crate) handle: MultibodyJointHandle,
    pub(crate) ground: RigidBodyHandle,
    pub(crate) mount_body: Option<MountBody>,
    pub(crate) links: Vec<Link>,
    pub(crate) colliders: Vec<RobotCollider>,
    pub(crate) base: Isometry3<f64>,
    /// Torques the actuators apply (the command, clipped at `tau_max`).
    pub(crate) tau: Vec<f64>,
    /// Torques last commanded.
    pub(crate) tau_cmd: Vec<f64>,
    /// Per joint, the largest torque the actuator delivers (`+∞`: unlimited).
    pub(crate) tau_max: Vec<f64>,
    /// Per joint, its friction in the plant.
    pub(crate) friction: Vec<JointFriction>,
    /// How its root is held.
    pub(crate) mount: Mount,
    /// Its joints integrated by the core ([`crate::plant`]) instead of Rapier, when the scene
    /// runs on [`Backend::Core`](crate::plant::Backend::Core).
    pub(crate) plant: Option<Box<crate::plant::CorePlant>>,
}

impl SimRobot {
    /// Build the robot described by URDF text `xml` into `world`: load the core model, place
    /// the ground and the optional mount, the links, the colliders, then set the joint state
    /// and Rapier's per-DoF parameters.
    ///
    /// # Errors
    /// URDF and model errors, a `q0` of the wrong length, an invalid mount.
    pub fn build(world: &mut PhysicsWorld, xml: &str, options: &RobotOptions) -> Result<SimRobot> {
        let (model, urdf, q0) = load_model(xml, options)?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q0)?;
        let mut placed = insert_mount(world, options)?;
        insert_links(world, &model, &data, options, &mut placed)?;
        let handle = placed
            .handle
            .ok_or_else(|| config("a robot needs at least one moving joint"))?;
        let colliders = attach_colliders(world, &urdf, &model, &placed)?;
        let friction = friction::plant_friction(&model, options)?;
        initialise_joints(world, handle, &model, &friction, &q0, &mut placed)?;
        // Rapier folds the additional mass properties in at its first step; until then a body's
        // centre of mass reads as its origin. Fold them in now, so forces applied before the
        // first step (and every step of the core backend, which never runs Rapier's) act
        // about the right centre of mass and `point_velocity` is right.
        for b in placed
            .links
            .iter()
            .map(|l| l.body)
            .chain(placed.mount.map(|m| m.body))
        {
            let colliders = &world.colliders;
            world.bodies[b].recompute_mass_properties_from_colliders(colliders);
        }
        let (ee, nv) = (model.ee_frame(), model.nv());
        Ok(SimRobot {
            ee,
            handle,
            ground: placed.ground,
            mount_body: placed.mount,
            links: placed.links,
            colliders,
            base: options.base,
            tau: vec![0.0; nv],
            tau_cmd: vec![0.0; nv],
            tau_max: model
                .joints()
                .iter()
                .map(|j| match j.limits().effort {
                    e if options.actuator_saturation && e > 0.0 => e,
                    _ => f64::INFINITY,
                })
                .collect(),
            friction,
            mount: options.mount,
            plant: None,
            model,
        })
    }

    /// Each joint's friction in the plant.
    #[must_use]
    pub fn friction(&self) -> &[JointFriction] {
        &self.friction
    }

    /// Set the dry-friction level of each joint whose level follows its velocity (a Stribeck
    /// dip), from the velocity now; before each substep.
    pub(crate) fn update_friction(&self, world: &mut PhysicsWorld) {
        if !self.friction.iter().any(JointFriction::varies) {
            return;
        }
        if let Some((mb, _)) = world.multibody_joints.get_mut(self.handle) {
            for (l, f) in self.links.iter().zip(&self.friction) {
                if f.varies() {
                    let qd = mb.generalized_velocity()[l.dof];
                    mb.frictions_mut()[l.dof] = f.level(qd);
                }
            }
        }
    }

    /// Number of arm joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Pose of the robot's root in the world at rest, `X_WB`.
    #[must_use]
    pub fn base_pose(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// The body the first joint hangs on: the mount's sliding body, or the fixed ground.
    #[must_use]
    pub fn root_body(&self) -> RigidBodyHandle {
        self.mount_body.map_or(self.ground, |m| m.body)
    }

    /// The robot's colliders.
    #[must_use]
    pub fn colliders(&self) -> &[RobotCollider] {
        &self.colliders
    }

    /// Rapier body of core joint `i`.
    #[must_use]
    pub fn body(&self, i: usize) -> RigidBodyHandle {
        self.links[i].body
    }

    /// The body carrying the end-effector frame (where the wrist sensor sits), or the root.
    #[must_use]
    pub fn ee_body(&self) -> RigidBodyHandle {
        match self.model.frame(self.ee).ok().and_then(|f| f.parent()) {
            Some(i) => self.links[i].body,
            None => self.mount_body.map_or(self.ground, |m| m.body),
        }
    }

    /// How its root is held.
    #[must_use]
    pub fn mount_kind(&self) -> Mount {
        self.mount
    }

    /// Which engine integrates its joints.
    #[must_use]
    pub fn backend(&self) -> crate::plant::Backend {
        if self.plant.is_some() {
            crate::plant::Backend::Core
        } else {
            crate::plant::Backend::Rapier
        }
    }

    /// Joint positions and velocities in the core's order.
    pub fn read_state(&self, world: &PhysicsWorld, q: &mut [f64], qd: &mut [f64]) {
        if let Some(p) = &self.plant {
            p.read(q, qd);
            return;
        }
        if let Some((mb, _)) = world.multibody_joints.get(self.handle) {
            let v = mb.generalized_velocity();
            for (i, l) in self.links.iter().enumerate() {
                if let Some(link) = mb.link(l.link_id) {
                    let c = link.joint().coords();
                    q[i] = if l.kind == JointKind::Prismatic {
                        c[0]
                    } else {
                        c[3]
                    };
                }
                qd[i] = v[l.dof];
            }
        }
    }

    /// Position \[m\] and velocity [m/s] of the compliant mount along its axis, if any.
    #[must_use]
    pub fn mount_state(&self, world: &PhysicsWorld) -> Option<(f64, f64)> {
        if let Some(p) = &self.plant {
            return p.mount_state();
        }
        let mount = self.mount_body?;
        let (mb, _) = world.multibody_joints.get(self.handle)?;
        let link = mb.link(mount.link_id)?;
        Some((
            link.joint().coords()[0],
            mb.generalized_velocity()[mount.dof],
        ))
    }

    /// The mount body, its DoF and world axis.
    #[must_use]
    pub fn mount(&self) -> Option<(RigidBodyHandle, Vector3<f64>)> {
        self.mount_body.map(|m| (m.body, m.axis))
    }

    /// Set the joint state (and zero the mount's).
    ///
    /// # Errors
    /// Wrong lengths.
    pub fn set_state(&mut self, world: &mut PhysicsWorld, q: &[f64], qd: &[f64]) -> Result<()> {
        if q.len() != self.nv() || qd.len() != self.nv() {
            return Err(config("set_state: wrong length"));
        }
        if let Some(mut p) = self.plant.take() {
            let mount = p.mount_state().map(|(x, _)| (x, 0.0));
            let r = p.set_state(world, q, qd, mount);
            self.plant = Some(p);
            return r;
        }
        self.set_rapier_state(world, q, qd, None)
    }

    /// Set the state of Rapier's multibody: the joints' and the mount's (`None`: the mount
    /// stays where it is, at rest).
    pub(crate) fn set_rapier_state(
        &self,
        world: &mut PhysicsWorld,
        q: &[f64],
        qd: &[f64],
        mount: Option<(f64, f64)>,
    ) -> Result<()> {
        let mut now_q = vec![0.0; self.nv()];
        let mut now_qd = vec![0.0; self.nv()];
        self.read_state(world, &mut now_q, &mut now_qd);
        let (mb, _) = world
            .multibody_joints
            .get_mut(self.handle)
            .ok_or_else(|| config("multibody lost"))?;
        let mut disp = vec![0.0; mb.ndofs()];
        for (i, l) in self.links.iter().enumerate() {
            disp[l.dof] = q[i] - now_q[i];
        }
        if let (Some(m), Some((x, _))) = (self.mount_body, mount) {
            let now = mb
                .link(m.link_id)
                .map_or(0.0, |link| link.joint().coords()[0]);
            disp[m.dof] = x - now;
        }
        mb.apply_displacements(&disp);
        let mut v = mb.generalized_velocity_mut();
        v.fill(0.0);
        for (i, l) in self.links.iter().enumerate() {
            v[l.dof] = qd[i];
        }
        if let (Some(m), Some((_, xd))) = (self.mount_body, mount) {
            v[m.dof] = xd;
        }
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
        Ok(())
    }

    /// Integrate its joints with `backend` from now on, carrying the state over.
    ///
    /// # Errors
    /// The core plant cannot be built from its model.
    pub(crate) fn use_backend(
        &mut self,
        world: &mut PhysicsWorld,
        backend: crate::plant::Backend,
    ) -> Result<()> {
        match (backend, self.plant.take()) {
            (crate::plant::Backend::Core, None) => {
                self.plant = Some(Box::new(crate::plant::CorePlant::new(self, world)?));
            }
            (crate::plant::Backend::Core, Some(p)) => self.plant = Some(p),
            (crate::plant::Backend::Rapier, Some(p)) => {
                let (mut q, mut qd) = (vec![0.0; self.nv()], vec![0.0; self.nv()]);
                p.read(&mut q, &mut qd);
                self.set_rapier_state(world, &q, &qd, p.mount_state())?;
            }
            (crate::plant::Backend::Rapier, None) => {}
        }
        Ok(())
    }

    /// One substep of `h` \[s\] of the core plant, if it runs on one: the applied torques and
    /// the forces on its bodies integrated (see [`crate::plant`]). A failed step (a non-finite
    /// state) leaves the joint state non-finite, which the runner reports as a divergence.
    pub(crate) fn step_core(&mut self, world: &mut PhysicsWorld, h: f64) {
        if let Some(p) = &mut self.plant {
            if p.step(world, h, &self.tau).is_err() {
                p.poison();
            }
        }
    }

    /// World pose of the body of core joint `i`.
    #[must_use]
    pub fn body_pose(&self, world: &PhysicsWorld, i: usize) -> Isometry3<f64> {
        pose_na(world.bodies[self.links[i].body].position())
    }

    /// Store the torques to apply at the next step (`nv`, core order) [N·m or N].
    ///
    /// # Errors
    /// Wrong length or non-finite torques.
    pub fn set_torques(&mut self, tau: &[f64]) -> Result<()> {
        if tau.len() != self.nv() {
            return Err(config(format!(
                "torque has {} entries, expected {}",
                tau.len(),
                self.nv()
            )));
        }
        if !tau.iter().all(|t| t.is_finite()) {
            return Err(config("non-finite joint torque"));
        }
        self.tau_cmd.copy_from_slice(tau);
        for ((applied, t), max) in self.tau.iter_mut().zip(tau).zip(&self.tau_max) {
            *applied = t.clamp(-max, *max);
        }
        Ok(())
    }

    /// The torques that will be applied: the command clipped at the actuators' effort limits
    /// (see [`RobotOptions::actuator_saturation`]).
    #[must_use]
    pub fn torques(&self) -> &[f64] {
        &self.tau
    }

    /// The torques last commanded (before the actuators' saturation).
    #[must_use]
    pub fn commanded_torques(&self) -> &[f64] {
        &self.tau_cmd
    }

    /// Apply the stored torques: τ·a on each child body and −τ·a on its parent (Rapier has no
    /// generalised-force API; it maps body wrenches to joints through Jᵀ, which gives exactly
    /// τ on the joint and nothing elsewhere). Prismatic joints: equal and opposite forces at
    /// the same point. Forces must have been reset for this step.
    pub(crate) fn apply_torques(&self, world: &mut PhysicsWorld) {
        for (i, l) in self.links.iter().enumerate() {
            let t = self.tau[i];
            if t == 0.0 {
                continue;
            }
            let r = world.bodies[l.body].rotation();
            let a = r * vec_glam(&l.axis);
            match l.kind {
                JointKind::Prismatic => {
                    let p = world.bodies[l.body].translation();
                    world.bodies[l.body].add_force_at_point(a * t, p, true);
                    if l.parent_dynamic {
                        world.bodies[l.parent_body].add_force_at_point(-a * t, p, true);
                    }
                }
                _ => {
                    world.bodies[l.body].add_torque(a * t, true);
                    if l.parent_dynamic {
                        world.bodies[l.parent_body].add_torque(-a * t, true);
                    }
                }
            }
        }
    }

    /// Reset every body's user force and torque.
    pub(crate) fn reset_forces(&self, world: &mut PhysicsWorld) {
        for l in &self.links {
            let b = &mut world.bodies[l.body];
            b.reset_forces(true);
            b.reset_torques(true);
        }
        if let Some(MountBody { body: b, .. }) = self.mount_body {
            world.bodies[b].reset_forces(true);
            world.bodies[b].reset_torques(true);
        }
    }

    /// World velocity of the material point `p` (world) of body `body`.
    #[must_use]
    pub(crate) fn point_velocity(
        world: &PhysicsWorld,
        body: RigidBodyHandle,
        p: &Vector3<f64>,
    ) -> Vector3<f64> {
        let b = &world.bodies[body];
        let com = vec_na(b.center_of_mass());
        vec_na(b.linvel()) + vec_na(b.angvel()).cross(&(p - com))
    }
}
