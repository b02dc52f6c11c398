//! The one interface of everything in a scene besides the robots: [`Element`].
//!
//! A [`crate::Scene`] holds one list of elements and steps them in insertion order through the
//! same phases each control period: `begin_period`, then per physics substep
//! `before_substep` (apply forces) and, after Rapier's step, `after_substep` (read impulses),
//! then `end_period`. An element may measure a contact (`reading`, logged on
//! `/wrench/contact`), push robot bodies (`wrench_on`, felt by the wrist sensor), hold a
//! robot's end effector (`wrist_wrench`), or be an object other elements touch.

use crate::robot::SimRobot;
use impedance_core::spatial::Wrench;
use nalgebra::Vector3;
use rapier3d_f64::prelude::*;
use std::any::Any;

/// What a contact element measured during the last control period (averaged over substeps).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactReading {
    /// Force the robots exert on the environment, world axes \[N\].
    pub force: Vector3<f64>,
    /// Normal component of `force` (along the surface's inward normal) \[N\].
    pub normal_force: f64,
    /// Largest penetration depth `δ` \[m\] (0 when not touching).
    pub penetration: f64,
    /// Its rate `δ̇` [m/s].
    pub penetration_rate: f64,
    /// Force-weighted contact point, world \[m\].
    pub point: Vector3<f64>,
    /// Whether anything touched.
    pub in_contact: bool,
}

/// What one collider met on a surface over the last control period.
#[derive(Debug, Clone, PartialEq)]
pub struct ColliderContact {
    /// `arm<k>/<URDF link>` for a robot's collider, `object` for anything else.
    pub label: String,
    /// Force on the environment through this collider, averaged over the period, world \[N\].
    pub force: Vector3<f64>,
    /// Force-weighted contact point, world \[m\].
    pub point: Vector3<f64>,
    /// Largest penetration depth of this collider during the period \[m\].
    pub penetration: f64,
}

/// Report collider `c`'s shape at its world pose (what [`Element::shapes`] gives for an element
/// that is one Rapier collider).
fn collider_shape(
    world: &PhysicsWorld,
    c: ColliderHandle,
    out: &mut dyn FnMut(&dyn rapier3d_f64::parry::shape::Shape, &nalgebra::Isometry3<f64>),
) {
    let c = &world.colliders[c];
    out(c.shape(), &crate::convert::pose_na(c.position()));
}

/// Downcasting to the concrete type: every element has it (a blanket impl), so no element
/// writes its own.
pub trait AsAny: Any {
    /// For downcasting to the concrete element.
    fn as_any(&self) -> &dyn Any;
    /// For downcasting to the concrete element.
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: Any> AsAny for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// An environment element: a surface, a base spring, a held object.
pub trait Element: AsAny + Send {
    /// Name (the `source` of its `/wrench/contact` messages).
    fn name(&self) -> &str;

    /// Robot `index` was added to the scene (or was there when this element was added).
    fn touch_robot(&mut self, _index: usize, _robot: &SimRobot, _world: &PhysicsWorld) {}

    /// An object's collider that other elements may touch (a held object).
    fn object_collider(&self) -> Option<ColliderHandle> {
        None
    }

    /// Another element's object collider, to touch.
    fn touch_object(&mut self, _collider: ColliderHandle, _world: &PhysicsWorld) {}

    /// Its geometry for viewers, each part as (shape, world pose): logged on
    /// `/scene/environment` and as a `/tf` frame named after the element (the first part's
    /// pose; a surface's slab has its z axis along the outward normal). Default: its
    /// [`collider`](Self::collider)'s shape, or nothing.
    fn shapes(
        &self,
        world: &PhysicsWorld,
        out: &mut dyn FnMut(&dyn rapier3d_f64::parry::shape::Shape, &nalgebra::Isometry3<f64>),
    ) {
        if let Some(c) = self.collider() {
            collider_shape(world, c, out);
        }
    }

    /// The one Rapier collider the element is, if it is one: its `shapes` by default.
    fn collider(&self) -> Option<ColliderHandle> {
        None
    }

    /// Dynamic non-robot bodies this element pushes or holds: their user forces are reset
    /// before every substep (Rapier keeps them until they are).
    fn pushed_bodies(&self, _out: &mut dyn FnMut(RigidBodyHandle)) {}

    /// Whether it runs on the core backend ([`crate::plant`]): it only applies forces to the
    /// robots' bodies (`add_force_at_point`) and reads their motion, needing no Rapier step.
    /// Default `false`.
    fn runs_on_core(&self) -> bool {
        false
    }

    /// Start of a control period.
    fn begin_period(&mut self) {}

    /// Apply this element's forces for one substep.
    fn before_substep(&mut self, _robots: &[SimRobot], _world: &mut PhysicsWorld) {}

    /// Read what Rapier's substep did (`dt` \[s\] substep, solver iterations).
    fn after_substep(&mut self, _world: &PhysicsWorld, _dt: f64, _iterations: usize) {}

    /// End of a control period.
    fn end_period(&mut self, _world: &PhysicsWorld) {}

    /// What it is, for the log's `/scene/elements` (a JSON object with `kind` and its
    /// geometry and material), if it has a description.
    fn describe(&self) -> Option<serde_json::Value> {
        None
    }

    /// The force transducer's reading of the last period, if it measures a contact.
    fn reading(&self) -> Option<&ContactReading> {
        None
    }

    /// Each collider that touched this element during the last period, with its own force,
    /// point and depth (logged on `/contact/colliders`), if it resolves contacts per collider.
    fn collider_contacts(&self, _out: &mut dyn FnMut(&ColliderContact)) {}

    /// The force this element put on `body` over the period's substeps and its moment about
    /// the world origin (summed; penalty contact), if it pushes robots.
    fn wrench_on(&self, _body: RigidBodyHandle) -> Option<Wrench> {
        None
    }

    /// The wrench robot `robot`'s end effector exerts on this element, measured directly
    /// (world axes, about the end effector), if it holds that robot.
    fn wrist_wrench(&self, _robot: usize) -> Option<Wrench> {
        None
    }
}
