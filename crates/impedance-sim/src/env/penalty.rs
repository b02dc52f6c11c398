//! Massless penalty contact: the skin of paper S0 and other soft surfaces.

use super::element::{ColliderContact, ContactReading, Element};
use crate::convert::{pose_glam, pose_na, vec_glam, vec_na};
use crate::error::{config, Result};
use crate::robot::SimRobot;
use impedance_core::spatial::Wrench;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::SharedShape;
use rapier3d_f64::prelude::*;

/// A target collider of a robot that the surface pushes, with what it met this period.
#[derive(Debug, Clone, PartialEq)]
struct Target {
    /// Owning robot, or `None` (an object).
    robot: Option<usize>,
    collider: ColliderHandle,
    body: RigidBodyHandle,
    /// Summed over the period's substeps: its contact, `point` weighted by the normal force.
    met: ColliderContact,
    touched: bool,
    /// The collider's bounding sphere: centre (collider frame) and radius \[m\]; a collider
    /// whose sphere misses the slab cannot touch it, so its exact query is skipped.
    bound: (Vector3<f64>, f64),
}

impl Target {
    fn new(
        robot: Option<usize>,
        collider: ColliderHandle,
        body: RigidBodyHandle,
        label: String,
        world: &PhysicsWorld,
    ) -> Self {
        let sphere = world.colliders[collider]
            .shape()
            .compute_local_bounding_sphere();
        Target {
            bound: (vec_na(sphere.center()), sphere.radius()),
            robot,
            collider,
            body,
            met: ColliderContact {
                label,
                force: Vector3::zeros(),
                point: Vector3::zeros(),
                penetration: 0.0,
            },
            touched: false,
        }
    }
}

/// A massless penalty surface: a shape fixed in the world (a slab), an outward normal, and
/// the material law `F = max(0, k δ + c δ̇)` along that normal.
///
/// Robot colliders are pushed at their deepest point (one law per collider). Objects added with
/// [`touch_collider`](Self::touch_collider) that are cuboids are pushed at each vertex inside the
/// slab, each with the law: a box resting on an edge or a face is carried by two or four such
/// springs, so tilting it meets a restoring moment. A single deepest point would jump between
/// the corners of a level edge and rock the box (bang-bang moment).
#[derive(Debug, Clone)]
pub struct PenaltySurface {
    /// Name (for logs).
    pub name: String,
    shape: SharedShape,
    pose: Isometry3<f64>,
    normal: Vector3<f64>,
    /// Stiffness `k` [N/m].
    pub stiffness: f64,
    /// Damping `c` [N·s/m].
    pub damping: f64,
    /// Viscous tangential damping [N·s/m] (a simple friction model; 0: frictionless).
    pub tangential_damping: f64,
    targets: Vec<Target>,
    reading: ContactReading,
    acc: ContactReading,
    samples: usize,
    /// Every force applied this period: (body, force, moment about the world origin), summed
    /// over substeps by [`wrench_on`](Self::wrench_on).
    pub(crate) on_robot: Vec<(RigidBodyHandle, Vector3<f64>, Vector3<f64>)>,
    /// Contact points (world) and depths of one target, reused across substeps.
    scratch: Vec<(Vector3<f64>, f64)>,
    /// The robot links whose colliders it pushes (`None`: every collider of every robot).
    pushes: Option<Vec<String>>,
}

impl PenaltySurface {
    /// A slab of half-thickness `thickness/2` and half-size `half_size` in the plane, whose
    /// outer face passes through `point` with outward normal `normal` (both world).
    ///
    /// # Errors
    /// Negative gains, a zero normal.
    pub fn new(
        name: &str,
        point: Vector3<f64>,
        normal: Vector3<f64>,
        half_size: f64,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self> {
        if !(stiffness > 0.0 && damping >= 0.0 && half_size > 0.0 && normal.norm() > 1e-9) {
            return Err(config(format!(
                "surface `{name}`: need k > 0, c ≥ 0, a size and a normal"
            )));
        }
        let n = normal.normalize();
        let thickness = 0.5;
        // A cuboid whose local +z face is the surface.
        let rot =
            nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &n).unwrap_or_else(|| {
                nalgebra::UnitQuaternion::from_scaled_axis(Vector3::x() * core::f64::consts::PI)
            });
        let center = point - n * (thickness / 2.0);
        Ok(PenaltySurface {
            name: name.to_string(),
            shape: SharedShape::cuboid(half_size, half_size, thickness / 2.0),
            pose: Isometry3::from_parts(center.into(), rot),
            normal: n,
            stiffness,
            damping,
            tangential_damping: 0.0,
            targets: Vec::new(),
            reading: ContactReading::default(),
            acc: ContactReading::default(),
            samples: 0,
            on_robot: Vec::new(),
            scratch: Vec::with_capacity(8),
            pushes: None,
        })
    }

    /// The same surface with its slab `thickness` \[m\] deep behind the face (default 0.5 m):
    /// a robot collider deeper behind the face than that is not pushed (a thin surface does not
    /// reach links far behind it).
    ///
    /// # Errors
    /// A thickness that is not positive and finite.
    pub fn with_thickness(mut self, thickness: f64) -> Result<Self> {
        if !(thickness > 0.0 && thickness.is_finite()) {
            return Err(config(format!(
                "surface `{}`: thickness must be > 0, got {thickness}",
                self.name
            )));
        }
        let (point, half_size) = (
            self.point(),
            self.shape.as_cuboid().map_or(0.5, |c| c.half_extents.x),
        );
        self.shape = SharedShape::cuboid(half_size, half_size, thickness / 2.0);
        self.pose.translation.vector = point - self.normal * (thickness / 2.0);
        Ok(self)
    }

    /// The same surface pushing only the colliders of these robot links (URDF link names;
    /// every collider of every robot by default). Objects it touches are not affected.
    #[must_use]
    pub fn pushing(mut self, links: Vec<String>) -> Self {
        self.pushes = Some(links);
        self
    }

    /// Every collider it pushes: `arm<k>/<link>` or `object`.
    pub fn pushed_colliders(&self) -> impl Iterator<Item = &str> + '_ {
        self.targets.iter().map(|t| t.met.label.as_str())
    }

    /// How deep each collider it pushes is inside it now \[m\] (0 when clear): a collider that
    /// starts deep inside is a scene mistake (the surface would fling it out).
    #[must_use]
    pub fn penetrations(&self, world: &PhysicsWorld) -> Vec<(String, f64)> {
        let surface_pose = pose_glam(&self.pose);
        self.targets
            .iter()
            .map(|t| {
                let col = &world.colliders[t.collider];
                let depth = match query::contact(
                    col.position(),
                    col.shape(),
                    &surface_pose,
                    &*self.shape,
                    0.0,
                ) {
                    Ok(Some(c)) if c.dist < 0.0 => -c.dist,
                    _ => 0.0,
                };
                (t.met.label.clone(), depth)
            })
            .collect()
    }

    /// Paper S0's skin-like material: 500 N/m, 0.1 N·s/m.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn skin(point: Vector3<f64>, normal: Vector3<f64>) -> Result<Self> {
        Self::new("skin", point, normal, 0.5, 500.0, 0.1)
    }

    /// The outward normal (from the surface into free space).
    #[must_use]
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// A point on the surface.
    #[must_use]
    pub fn point(&self) -> Vector3<f64> {
        self.pose.translation.vector
            + self.normal * self.shape.as_cuboid().map_or(0.0, |c| c.half_extents.z)
    }

    /// Let the surface push the colliders of robot `index`.
    pub fn touch_robot(&mut self, index: usize, robot: &SimRobot, world: &PhysicsWorld) {
        for c in robot.colliders() {
            if self
                .pushes
                .as_ref()
                .is_some_and(|links| !links.contains(&c.link))
            {
                continue;
            }
            if let Some(parent) = world.colliders[c.handle].parent() {
                let label = format!("arm{index}/{}", c.link);
                self.targets
                    .push(Target::new(Some(index), c.handle, parent, label, world));
            }
        }
    }

    /// Let the surface push any other collider (e.g. a held object); a cuboid is pushed at its
    /// vertices (see the type's docs).
    pub fn touch_collider(&mut self, collider: ColliderHandle, world: &PhysicsWorld) {
        if let Some(parent) = world.colliders[collider].parent() {
            self.targets
                .push(Target::new(None, collider, parent, "object".into(), world));
        }
    }

    /// The bodies of the objects (not robots) this surface pushes.
    pub(crate) fn object_bodies(&self) -> impl Iterator<Item = RigidBodyHandle> + '_ {
        self.targets
            .iter()
            .filter(|t| t.robot.is_none())
            .map(|t| t.body)
    }

    /// The reading averaged over the last control period.
    #[must_use]
    pub fn reading(&self) -> &ContactReading {
        &self.reading
    }

    /// Every collider that touched the surface during the last control period, in the order
    /// they were added (forces and points averaged over the period's substeps).
    pub fn collider_contacts(&self) -> impl Iterator<Item = &ColliderContact> + '_ {
        self.targets.iter().filter(|t| t.touched).map(|t| &t.met)
    }

    fn begin(&mut self) {
        self.acc = ContactReading::default();
        self.samples = 0;
        self.on_robot.clear();
        for t in &mut self.targets {
            t.met.force = Vector3::zeros();
            t.met.point = Vector3::zeros();
            t.met.penetration = 0.0;
            t.touched = false;
        }
    }

    /// Compute and apply the contact forces of one substep.
    fn apply(&mut self, world: &mut PhysicsWorld) {
        let surface_pose = pose_glam(&self.pose);
        let n = self.normal;
        let mut total = Vector3::zeros();
        let mut weighted_point = Vector3::zeros();
        let (mut depth, mut rate, mut any) = (0.0f64, 0.0, false);
        let mut points = core::mem::take(&mut self.scratch);
        let mut targets = core::mem::take(&mut self.targets);
        for t in &mut targets {
            let col = &world.colliders[t.collider];
            points.clear();
            // Objects that are cuboids: every penetrating vertex; anything else: the deepest point.
            match col.shape().as_cuboid().filter(|_| t.robot.is_none()) {
                Some(cuboid) => self.penetrating_vertices(
                    &pose_na(col.position()),
                    &vec_na(cuboid.half_extents),
                    &mut points,
                ),
                None if !self.may_touch(col, &t.bound) => continue,
                None => {
                    let Ok(Some(c)) = query::contact(
                        col.position(),
                        col.shape(),
                        &surface_pose,
                        &*self.shape,
                        0.0,
                    ) else {
                        continue;
                    };
                    if c.dist < 0.0 {
                        points.push(((vec_na(c.point1) + vec_na(c.point2)) * 0.5, -c.dist));
                    }
                }
            }
            for &(p, delta) in &points {
                let v = SimRobot::point_velocity(world, t.body, &p);
                let delta_dot = -v.dot(&n);
                let f_n = (self.stiffness * delta + self.damping * delta_dot).max(0.0);
                let v_t = v - n * v.dot(&n);
                let f = n * f_n - v_t * self.tangential_damping;
                world.bodies[t.body].add_force_at_point(vec_glam(&f), vec_glam(&p), true);
                total -= f;
                weighted_point += p * f_n;
                if delta > depth {
                    depth = delta;
                    rate = delta_dot;
                }
                any = true;
                let moment = p.cross(&f);
                self.on_robot.push((t.body, f, moment));
                t.met.force -= f;
                t.met.point += p * f_n;
                t.met.penetration = t.met.penetration.max(delta);
                t.touched = true;
            }
        }
        self.scratch = points;
        self.targets = targets;
        let f_normal = -total.dot(&n);
        self.acc.force += total;
        self.acc.normal_force += f_normal;
        if f_normal > 0.0 {
            self.acc.point += weighted_point / f_normal.max(1e-300);
        }
        self.acc.penetration += depth;
        self.acc.penetration_rate += rate;
        self.acc.in_contact |= any;
        self.samples += 1;
    }

    /// Whether collider `col`, whose bounding sphere is `bound` (centre in the collider's
    /// frame, radius), can overlap the slab: `false` only when it cannot — its sphere misses
    /// the slab's box, or its deepest point along the inward normal (its support point) lies
    /// in front of the face. The exact query of a collider that passes decides.
    fn may_touch(&self, col: &Collider, bound: &(Vector3<f64>, f64)) -> bool {
        let Some(slab) = self.shape.as_cuboid() else {
            return true;
        };
        let pose = pose_na(col.position());
        let c = pose * nalgebra::Point3::from(bound.0);
        let q = self.pose.inverse_transform_point(&c);
        let hs = vec_na(slab.half_extents);
        let r = bound.1;
        if !(q.x.abs() <= hs.x + r && q.y.abs() <= hs.y + r && q.z.abs() <= hs.z + r) {
            return false;
        }
        if let Some(support) = col.shape().as_support_map() {
            let inward = pose.rotation.inverse() * -self.normal;
            let deepest = pose
                * nalgebra::Point3::from(vec_na(support.local_support_point(vec_glam(&inward))));
            if self.normal.dot(&(deepest.coords - self.point())) > 0.0 {
                return false;
            }
        }
        true
    }

    /// The vertices of the cuboid `half_extents` at `pose` that lie inside the slab, with their
    /// depth below its outer face \[m\].
    fn penetrating_vertices(
        &self,
        pose: &Isometry3<f64>,
        half_extents: &Vector3<f64>,
        out: &mut Vec<(Vector3<f64>, f64)>,
    ) {
        let Some(slab) = self.shape.as_cuboid() else {
            return;
        };
        let hs = vec_na(slab.half_extents);
        for k in 0..8 {
            let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            let local = Vector3::new(
                sign(1) * half_extents.x,
                sign(2) * half_extents.y,
                sign(4) * half_extents.z,
            );
            let p = pose * nalgebra::Point3::from(local);
            let q = self.pose.inverse_transform_point(&p);
            if q.x.abs() <= hs.x && q.y.abs() <= hs.y && q.z.abs() <= hs.z && q.z < hs.z {
                out.push((p.coords, hs.z - q.z));
            }
        }
    }

    fn end(&mut self) {
        let k = self.samples.max(1) as f64;
        for t in &mut self.targets {
            let f_n = -t.met.force.dot(&self.normal);
            t.met.point = if f_n > 0.0 {
                t.met.point / f_n
            } else {
                Vector3::zeros()
            };
            t.met.force /= k;
        }
        self.reading = ContactReading {
            force: self.acc.force / k,
            normal_force: self.acc.normal_force / k,
            penetration: self.acc.penetration / k,
            penetration_rate: self.acc.penetration_rate / k,
            point: self.acc.point / k,
            in_contact: self.acc.in_contact,
        };
    }

    /// The wrench (force, moment about the world origin) this surface applied on `body`,
    /// summed over the substeps of the period.
    fn wrench_on_body(&self, body: RigidBodyHandle) -> Wrench {
        let mut w = Wrench::default();
        for (b, f, m) in &self.on_robot {
            if *b == body {
                w.force += f;
                w.torque += m;
            }
        }
        w
    }
}

impl Element for PenaltySurface {
    fn shapes(
        &self,
        _world: &PhysicsWorld,
        out: &mut dyn FnMut(&dyn rapier3d_f64::parry::shape::Shape, &Isometry3<f64>),
    ) {
        out(&*self.shape, &self.pose);
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn touch_robot(&mut self, index: usize, robot: &SimRobot, world: &PhysicsWorld) {
        PenaltySurface::touch_robot(self, index, robot, world);
    }

    fn touch_object(&mut self, collider: ColliderHandle, world: &PhysicsWorld) {
        self.touch_collider(collider, world);
    }

    fn pushed_bodies(&self, out: &mut dyn FnMut(RigidBodyHandle)) {
        self.object_bodies().for_each(out);
    }

    fn runs_on_core(&self) -> bool {
        self.targets.iter().all(|t| t.robot.is_some())
    }

    fn begin_period(&mut self) {
        self.begin();
    }

    fn before_substep(&mut self, _robots: &[SimRobot], world: &mut PhysicsWorld) {
        self.apply(world);
    }

    fn end_period(&mut self, _world: &PhysicsWorld) {
        self.end();
    }

    fn reading(&self) -> Option<&ContactReading> {
        Some(&self.reading)
    }

    fn wrench_on(&self, body: RigidBodyHandle) -> Option<Wrench> {
        Some(self.wrench_on_body(body))
    }

    fn describe(&self) -> Option<serde_json::Value> {
        let (p, n) = (self.point(), self.normal);
        Some(serde_json::json!({
            "kind": "penalty_surface",
            "point": [p.x, p.y, p.z],
            "normal": [n.x, n.y, n.z],
            "half_size": self.shape.as_cuboid().map(|c| c.half_extents.x),
            "thickness": self.shape.as_cuboid().map(|c| 2.0 * c.half_extents.z),
            "pushes": self.pushed_colliders().collect::<Vec<_>>(),
            "stiffness": self.stiffness,
            "damping": self.damping,
            "tangential_damping": self.tangential_damping,
        }))
    }

    fn collider_contacts(&self, out: &mut dyn FnMut(&ColliderContact)) {
        PenaltySurface::collider_contacts(self).for_each(out);
    }
}
