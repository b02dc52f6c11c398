//! What Foxglove's 3D panel draws from a log: the `/tf` tree (world → each robot's `base` →
//! its links → its fixed frames such as `ee`, plus a frame per scene element), the robots'
//! collision geometry on their link frames (`/scene/robot`, once), the elements' geometry
//! (`/scene/environment`) and the contact forces as arrows (`/scene/forces`).

use super::foxglove::{Color, CubePrimitive, CylinderPrimitive, FrameTransform, SceneEntity};
use crate::convert::{pose_na, vec_na};
use crate::robot::SimRobot;
use crate::scene::Scene;
use impedance_core::model::FrameKind;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::parry::shape::Shape;

/// Length of a force arrow per newton \[m/N\] (10 N: 10 cm).
pub const FORCE_ARROW_SCALE: f64 = 0.01;

const LINK: Color = Color {
    r: 0.62,
    g: 0.66,
    b: 0.74,
    a: 1.0,
};
const SURFACE: Color = Color {
    r: 0.93,
    g: 0.62,
    b: 0.30,
    a: 0.45,
};
const FORCE: Color = Color {
    r: 0.85,
    g: 0.10,
    b: 0.10,
    a: 1.0,
};

/// `arm<k>/` when a scene has several robots, else nothing: the prefix of robot `k`'s frames.
pub(crate) fn frame_prefix(k: usize, n: usize) -> String {
    if n > 1 {
        format!("arm{k}/")
    } else {
        String::new()
    }
}

/// The `/tf` frame of body `i` of robot `r` (`None`: its root, `base`).
fn body_frame(r: &SimRobot, prefix: &str, body: Option<usize>) -> String {
    match body {
        Some(i) => format!("{prefix}{}", r.model.joints()[i].link_name()),
        None => format!("{prefix}base"),
    }
}

/// Every frame's pose in its parent at `t`: each robot's root in the world, each link in its
/// parent link, each fixed frame (`ee`, `tip`, …) in its link, and each scene element's frame
/// in the world.
pub(crate) fn transforms(scene: &Scene, t: f64) -> Vec<FrameTransform> {
    let mut out = Vec::new();
    let n = scene.robots.len();
    for (k, r) in scene.robots.iter().enumerate() {
        let p = frame_prefix(k, n);
        let x_wr = pose_na(scene.world.bodies[r.root_body()].position());
        let base = body_frame(r, &p, None);
        out.push(FrameTransform::new(t, "world", &base, &x_wr));
        let pose_of = |b: Option<usize>| b.map_or(x_wr, |i| r.body_pose(&scene.world, i));
        for (i, j) in r.model.joints().iter().enumerate() {
            let rel = pose_of(j.parent()).inverse() * r.body_pose(&scene.world, i);
            out.push(FrameTransform::new(
                t,
                &body_frame(r, &p, j.parent()),
                &body_frame(r, &p, Some(i)),
                &rel,
            ));
        }
        for f in r.model.frames() {
            if f.kind() == FrameKind::Fixed && f.name() != "base" {
                out.push(FrameTransform::new(
                    t,
                    &body_frame(r, &p, f.parent()),
                    &format!("{p}{}", f.name()),
                    &f.placement(),
                ));
            }
        }
    }
    for e in &scene.elements {
        let mut first = None;
        e.shapes(&scene.world, &mut |_, x| {
            first.get_or_insert(*x);
        });
        if let Some(x) = first {
            out.push(FrameTransform::new(t, "world", e.name(), &x));
        }
    }
    out
}

/// Add `shape` at `pose` (in the entity's frame) as Foxglove primitives: balls, boxes,
/// cylinders, capsules (a cylinder and two spheres). Returns false for a shape it cannot draw.
fn add_shape(
    entity: &mut SceneEntity,
    shape: &dyn Shape,
    pose: &Isometry3<f64>,
    color: Color,
) -> bool {
    let sphere = |c: &Vector3<f64>, radius: f64| CubePrimitive {
        pose: (&(pose * Translation3::from(*c))).into(),
        size: (&Vector3::repeat(2.0 * radius)).into(),
        color,
    };
    if let Some(b) = shape.as_ball() {
        entity.spheres.push(sphere(&Vector3::zeros(), b.radius));
    } else if let Some(c) = shape.as_cuboid() {
        entity.cubes.push(CubePrimitive {
            pose: pose.into(),
            size: (&(vec_na(c.half_extents) * 2.0)).into(),
            color,
        });
    } else if let Some(c) = shape.as_cylinder() {
        // Parry's cylinder runs along y, Foxglove's along z.
        let z_to_y = UnitQuaternion::from_scaled_axis(Vector3::x() * -core::f64::consts::FRAC_PI_2);
        entity.cylinders.push(CylinderPrimitive {
            pose: (&(pose * z_to_y)).into(),
            size: (&Vector3::new(2.0 * c.radius, 2.0 * c.radius, 2.0 * c.half_height)).into(),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        });
    } else if let Some(c) = shape.as_capsule() {
        let (a, b) = (vec_na(c.segment.a), vec_na(c.segment.b));
        let axis = b - a;
        let rot = UnitQuaternion::rotation_between(&Vector3::z(), &axis)
            .unwrap_or_else(UnitQuaternion::identity);
        let mid = Isometry3::from_parts(((a + b) * 0.5).into(), rot);
        entity.cylinders.push(CylinderPrimitive {
            pose: (&(pose * mid)).into(),
            size: (&Vector3::new(2.0 * c.radius, 2.0 * c.radius, axis.norm())).into(),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        });
        entity.spheres.push(sphere(&a, c.radius));
        entity.spheres.push(sphere(&b, c.radius));
    } else {
        return false;
    }
    true
}

/// The robots' collision primitives, one entity per link frame, locked to it (they move with
/// `/tf`).
pub(crate) fn robot_entities(scene: &Scene, t: f64) -> Vec<SceneEntity> {
    let mut out: Vec<SceneEntity> = Vec::new();
    let n = scene.robots.len();
    for (k, r) in scene.robots.iter().enumerate() {
        let p = frame_prefix(k, n);
        for c in r.colliders() {
            let col = &scene.world.colliders[c.handle];
            let frame = body_frame(r, &p, c.body);
            let local = col
                .position_wrt_parent()
                .map_or_else(Isometry3::identity, pose_na);
            let id = format!("robot/{frame}");
            let i = match out.iter().position(|e| e.id == id) {
                Some(i) => i,
                None => {
                    out.push(SceneEntity::new(t, &frame, &id, true));
                    out.len() - 1
                }
            };
            add_shape(&mut out[i], col.shape(), &local, LINK);
        }
    }
    out
}

/// Each scene element's geometry at its current pose, in the world frame.
pub(crate) fn environment_entities(scene: &Scene, t: f64) -> Vec<SceneEntity> {
    let mut out = Vec::new();
    for e in &scene.elements {
        let mut entity = SceneEntity::new(t, "world", &format!("environment/{}", e.name()), false);
        e.shapes(&scene.world, &mut |shape, x| {
            add_shape(&mut entity, shape, x, SURFACE);
        });
        if !entity.is_empty() {
            out.push(entity);
        }
    }
    out
}

/// Each contact-sensing element's force on the environment as an arrow ending at the contact
/// point ([`FORCE_ARROW_SCALE`]); an element out of contact sends its entity empty, which
/// clears the arrow.
pub(crate) fn force_entities(scene: &Scene, t: f64) -> Vec<SceneEntity> {
    let mut out = Vec::new();
    for e in &scene.elements {
        if let Some(r) = e.reading() {
            let mut entity = SceneEntity::new(t, "world", &format!("force/{}", e.name()), false);
            if r.in_contact {
                entity.push_force_arrow(&r.point, &r.force, FORCE_ARROW_SCALE, FORCE);
            }
            out.push(entity);
        }
    }
    out
}
