//! Rigid contact through Rapier's own solver: a fixed surface, and a sprung plate.

use super::element::ContactReading;
use super::element::Element;
use crate::convert::{pose_glam, vec_glam, vec_na};
use crate::error::{config, Result};
use crate::robot::{SimRobot, ENV_GROUP, ROBOT_GROUP};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

fn slab(
    point: &Vector3<f64>,
    normal: &Vector3<f64>,
    half_size: f64,
    half_thickness: f64,
) -> (Isometry3<f64>, ColliderBuilder) {
    let n = normal.normalize();
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &n)
        .unwrap_or_else(|| UnitQuaternion::from_scaled_axis(Vector3::x() * core::f64::consts::PI));
    let pose = Isometry3::from_parts((point - n * half_thickness).into(), rot);
    let c = ColliderBuilder::cuboid(half_size, half_size, half_thickness)
        .friction(0.0)
        .collision_groups(InteractionGroups::new(
            ENV_GROUP,
            ROBOT_GROUP,
            InteractionTestMode::And,
        ));
    (pose, c)
}

/// Sum the contact impulses between `collider` and the robot colliders over one substep:
/// returns (force on the environment collider's side, contact point).
fn contact_force(
    world: &PhysicsWorld,
    collider: ColliderHandle,
    dt: f64,
) -> (Vector3<f64>, Vector3<f64>, bool) {
    let mut f = Vector3::zeros();
    let mut point = Vector3::zeros();
    let mut any = false;
    for pair in world.narrow_phase.contact_pairs_with(collider) {
        if !pair.has_any_active_contact() {
            continue;
        }
        // The impulse pushes collider1 and collider2 apart along the normal from 1 to 2.
        let imp = vec_na(pair.total_impulse());
        let on_env = if pair.collider1 == collider {
            -imp
        } else {
            imp
        };
        f += on_env / dt;
        if let Some(m) = pair.manifolds().first() {
            if let Some(p) = m.points.first() {
                let c1 = &world.colliders[pair.collider1];
                point = vec_na(c1.position().transform_point(p.local_p1));
            }
        }
        any = true;
    }
    (f, point, any)
}

/// A fixed slab that robots touch through Rapier's contact solver.
#[derive(Debug, Clone)]
pub struct RigidSurface {
    /// Name.
    pub name: String,
    /// The collider.
    pub collider: ColliderHandle,
    normal: Vector3<f64>,
    reading: ContactReading,
    acc: Vector3<f64>,
    point: Vector3<f64>,
    any: bool,
    samples: usize,
}

impl RigidSurface {
    /// A slab whose outer face passes through `point` with outward `normal`.
    ///
    /// # Errors
    /// A zero normal.
    pub fn new(
        world: &mut PhysicsWorld,
        name: &str,
        point: Vector3<f64>,
        normal: Vector3<f64>,
        half_size: f64,
    ) -> Result<Self> {
        if normal.norm() < 1e-9 {
            return Err(config("rigid surface: zero normal"));
        }
        let (pose, c) = slab(&point, &normal, half_size, 0.05);
        let body = world.insert_body(RigidBodyBuilder::fixed().pose(pose_glam(&pose)));
        let collider = world.insert_collider(c, Some(body));
        Ok(RigidSurface {
            name: name.into(),
            collider,
            normal: normal.normalize(),
            reading: ContactReading::default(),
            acc: Vector3::zeros(),
            point: Vector3::zeros(),
            any: false,
            samples: 0,
        })
    }

    /// The reading of the last control period.
    #[must_use]
    pub fn reading(&self) -> &ContactReading {
        &self.reading
    }
}

/// A light plate on a prismatic impulse joint whose motor is a spring–damper: the material
/// of a soft wall with mass (an option; S0's skin is massless, see [`super::PenaltySurface`]).
#[derive(Debug, Clone)]
pub struct SprungPlate {
    /// The plate's collider.
    pub collider: ColliderHandle,
    /// The plate body.
    pub body: RigidBodyHandle,
    normal: Vector3<f64>,
    rest: Vector3<f64>,
    reading: ContactReading,
    acc: Vector3<f64>,
    samples: usize,
    any: bool,
}

impl SprungPlate {
    /// A plate of `mass` \[kg\] with its face at `point`, outward `normal`, on a spring `k`
    /// [N/m] with damping `c` [N·s/m].
    ///
    /// # Errors
    /// Non-positive mass or stiffness.
    pub fn new(
        world: &mut PhysicsWorld,
        point: Vector3<f64>,
        normal: Vector3<f64>,
        mass: f64,
        k: f64,
        c: f64,
    ) -> Result<Self> {
        if !(mass > 0.0 && k > 0.0 && c >= 0.0 && normal.norm() > 1e-9) {
            return Err(config(
                "sprung plate: need mass > 0, k > 0, c ≥ 0 and a normal",
            ));
        }
        let n = normal.normalize();
        let (pose, collider) = slab(&point, &n, 0.3, 0.01);
        let ground = world.insert_body(RigidBodyBuilder::fixed().pose(pose_glam(&pose)));
        let i = mass * 0.01;
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(pose_glam(&pose))
                .additional_mass_properties(MassProperties::new(
                    rapier3d_f64::math::Vector::ZERO,
                    mass,
                    rapier3d_f64::math::Vector::new(i, i, i),
                ))
                .gravity_scale(0.0)
                .can_sleep(false),
        );
        let collider = world.insert_collider(collider.density(0.0), Some(body));
        // The plate's local z is the normal: slide along it, the motor is the material.
        let joint = PrismaticJointBuilder::new(rapier3d_f64::math::Vector::Z)
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, k, c);
        world.insert_impulse_joint(ground, body, joint);
        let _ = vec_glam(&n);
        Ok(SprungPlate {
            collider,
            body,
            normal: n,
            rest: point,
            reading: ContactReading::default(),
            acc: Vector3::zeros(),
            samples: 0,
            any: false,
        })
    }

    /// The reading of the last control period (penetration = plate displacement).
    #[must_use]
    pub fn reading(&self) -> &ContactReading {
        &self.reading
    }

    /// Let robot colliders touch the plate (they already do through the groups).
    pub fn touch_robot(&mut self, _robot: &SimRobot) {}
}

impl Element for RigidSurface {
    fn collider(&self) -> Option<ColliderHandle> {
        Some(self.collider)
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn begin_period(&mut self) {
        self.acc = Vector3::zeros();
        self.any = false;
        self.samples = 0;
    }

    fn after_substep(&mut self, world: &PhysicsWorld, dt: f64, _iterations: usize) {
        let (f, p, any) = contact_force(world, self.collider, dt);
        self.acc += f;
        if any {
            self.point = p;
        }
        self.any |= any;
        self.samples += 1;
    }

    fn end_period(&mut self, _world: &PhysicsWorld) {
        let f = self.acc / self.samples.max(1) as f64;
        self.reading = ContactReading {
            force: f,
            normal_force: -f.dot(&self.normal),
            penetration: 0.0,
            penetration_rate: 0.0,
            point: self.point,
            in_contact: self.any,
        };
    }

    fn reading(&self) -> Option<&ContactReading> {
        Some(&self.reading)
    }
}

impl Element for SprungPlate {
    fn collider(&self) -> Option<ColliderHandle> {
        Some(self.collider)
    }

    fn name(&self) -> &str {
        "plate"
    }

    fn begin_period(&mut self) {
        self.acc = Vector3::zeros();
        self.samples = 0;
        self.any = false;
    }

    fn after_substep(&mut self, world: &PhysicsWorld, dt: f64, _iterations: usize) {
        let (f, _, any) = contact_force(world, self.collider, dt);
        self.acc += f;
        self.any |= any;
        self.samples += 1;
    }

    fn end_period(&mut self, world: &PhysicsWorld) {
        let f = self.acc / self.samples.max(1) as f64;
        let face = vec_na(world.bodies[self.body].translation()) + self.normal * 0.01;
        self.reading = ContactReading {
            force: f,
            normal_force: -f.dot(&self.normal),
            penetration: (self.rest - face).dot(&self.normal).max(0.0),
            penetration_rate: -vec_na(world.bodies[self.body].linvel()).dot(&self.normal),
            point: face,
            in_contact: self.any,
        };
    }

    fn reading(&self) -> Option<&ContactReading> {
        Some(&self.reading)
    }
}
