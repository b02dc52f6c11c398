//! Two arms holding one object (paper S3): the object is a free rigid body tied to each
//! end effector by a fixed impulse joint (multibodies are trees; the closed chain is closed
//! by the impulse joints).

use super::element::Element;
use crate::convert::{mat_glam, pose_glam, pose_na};
use crate::error::{config, Result};
use crate::robot::{SimRobot, ENV_GROUP};
use impedance_core::spatial::Wrench;
use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d_f64::prelude::*;

/// The wrench one end effector exerts on the object, world axes, moment about the end
/// effector's frame origin (paper S3's `h_k`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GraspReading {
    /// Force \[N\].
    pub force: Vector3<f64>,
    /// Moment [N·m].
    pub torque: Vector3<f64>,
}

/// The held object and its grasp joints.
#[derive(Debug, Clone)]
pub struct Grasp {
    /// The object body.
    pub body: RigidBodyHandle,
    /// The object's collider (a box).
    pub collider: ColliderHandle,
    /// Per arm: robot index, joint handle, end-effector body, pose of the joint anchor in the
    /// end-effector body (= the arm's EE frame in that body).
    pub(crate) joints: Vec<(usize, ImpulseJointHandle, RigidBodyHandle, Isometry3<f64>)>,
    readings: Vec<GraspReading>,
    acc: Vec<GraspReading>,
    samples: usize,
}

impl Grasp {
    /// A box object of `mass` \[kg\], inertia `inertia` (object frame) [kg·m²] and full size
    /// `size` \[m\] at pose `pose`, rigidly tied to the end-effector frame of every robot in
    /// `robots` (at their current poses).
    ///
    /// # Errors
    /// Non-positive mass or size.
    pub fn new(
        world: &mut PhysicsWorld,
        robots: &[(usize, &SimRobot)],
        mass: f64,
        inertia: Matrix3<f64>,
        size: Vector3<f64>,
        pose: Isometry3<f64>,
    ) -> Result<Self> {
        if !(mass > 0.0 && size.iter().all(|s| *s > 0.0)) {
            return Err(config("object: mass and size must be positive"));
        }
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(pose_glam(&pose))
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    rapier3d_f64::math::Vector::ZERO,
                    mass,
                    mat_glam(&inertia),
                ))
                .can_sleep(false),
        );
        let collider = world.insert_collider(
            ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
                .density(0.0)
                .collision_groups(InteractionGroups::new(
                    ENV_GROUP,
                    Group::NONE,
                    InteractionTestMode::And,
                )),
            Some(body),
        );
        let mut joints = Vec::new();
        for (index, robot) in robots {
            let ee_body = robot.ee_body();
            let x_w_body = pose_na(world.bodies[ee_body].position());
            let frame = robot.model.frame(robot.ee)?;
            let x_body_ee = frame.placement();
            let x_ee_obj = (x_w_body * x_body_ee).inverse() * pose;
            let joint = FixedJointBuilder::new()
                .local_frame1(pose_glam(&(x_body_ee * x_ee_obj)))
                .local_frame2(Pose::IDENTITY);
            let h = world.insert_impulse_joint(ee_body, body, joint);
            joints.push((*index, h, ee_body, x_body_ee));
        }
        let n = joints.len();
        Ok(Grasp {
            body,
            collider,
            joints,
            readings: vec![GraspReading::default(); n],
            acc: vec![GraspReading::default(); n],
            samples: 0,
        })
    }

    /// The wrench of each arm (in the order the robots were given), last control period.
    #[must_use]
    pub fn readings(&self) -> &[GraspReading] {
        &self.readings
    }

    /// The object's pose.
    #[must_use]
    pub fn pose(&self, world: &PhysicsWorld) -> Isometry3<f64> {
        pose_na(world.bodies[self.body].position())
    }

    fn begin(&mut self) {
        self.acc
            .iter_mut()
            .for_each(|r| *r = GraspReading::default());
        self.samples = 0;
    }

    /// Read the joint impulses after a substep. Rapier keeps the last solver iteration's
    /// impulse only; the force over the step is `impulses × iterations / dt`, expressed in the
    /// joint's frame 1 (the anchor on the end-effector body). Rapier's impulse is the one the
    /// joint applies to body 1 (the end effector); the object receives its opposite (sign
    /// checked against the object's weight in `tests/suite/grasp.rs`).
    fn read(&mut self, world: &PhysicsWorld, dt: f64, iterations: usize) {
        for (k, (_, h, ee_body, x_body_ee)) in self.joints.iter().enumerate() {
            let Some(j) = world.impulse_joints.get(*h) else {
                continue;
            };
            let x_w_body = pose_na(world.bodies[*ee_body].position());
            let frame1 = x_w_body * pose_na(&j.data.local_frame1);
            let s = iterations as f64 / dt;
            let imp = j.impulses;
            let f_local = Vector3::new(imp[0], imp[1], imp[2]) * s;
            let m_local = Vector3::new(imp[3], imp[4], imp[5]) * s;
            let f = -(frame1.rotation * f_local);
            let m_anchor = -(frame1.rotation * m_local);
            // Moment about the EE origin: shift from the anchor (the object frame).
            let p_ee = (x_w_body * x_body_ee).translation.vector;
            let m = m_anchor + (frame1.translation.vector - p_ee).cross(&f);
            self.acc[k].force += f;
            self.acc[k].torque += m;
        }
        self.samples += 1;
    }

    fn end(&mut self) {
        let k = self.samples.max(1) as f64;
        for (r, a) in self.readings.iter_mut().zip(&self.acc) {
            *r = GraspReading {
                force: a.force / k,
                torque: a.torque / k,
            };
        }
    }
}

impl Element for Grasp {
    fn collider(&self) -> Option<ColliderHandle> {
        Some(self.collider)
    }

    fn name(&self) -> &str {
        "object"
    }

    fn object_collider(&self) -> Option<ColliderHandle> {
        Some(self.collider)
    }

    fn pushed_bodies(&self, out: &mut dyn FnMut(RigidBodyHandle)) {
        out(self.body);
    }

    fn begin_period(&mut self) {
        self.begin();
    }

    fn after_substep(&mut self, world: &PhysicsWorld, dt: f64, iterations: usize) {
        self.read(world, dt, iterations);
    }

    fn end_period(&mut self, _world: &PhysicsWorld) {
        self.end();
    }

    fn wrist_wrench(&self, robot: usize) -> Option<Wrench> {
        let k = self.joints.iter().position(|(r, ..)| *r == robot)?;
        let g = self.readings.get(k)?;
        Some(Wrench {
            force: g.force,
            torque: g.torque,
        })
    }
}
