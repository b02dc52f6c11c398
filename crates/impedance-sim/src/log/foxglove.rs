//! Foxglove's well-known message types in their JSON encoding, with their JSON Schemas:
//! `foxglove.FrameTransforms` (`/tf`), `foxglove.SceneUpdate` (the robot's and the scene's
//! geometry, the contact-force arrows) and `foxglove.PoseInFrame` (the end-effector, target and
//! object poses). Foxglove's 3D panel recognises a channel by its schema name; the field names
//! and shapes here are Foxglove's.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde::Serialize;
use serde_json::{json, Value};
use std::sync::OnceLock;

/// A Foxglove time (also its duration, for an entity's lifetime).
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq)]
pub struct Time {
    /// Seconds.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

impl Time {
    /// From seconds (negative times clamp to 0).
    #[must_use]
    pub fn from_secs(t: f64) -> Self {
        let ns = (t.max(0.0) * 1e9).round() as u64;
        Time {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `foxglove.Vector3`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Vector {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<&Vector3<f64>> for Vector {
    fn from(v: &Vector3<f64>) -> Self {
        Vector {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl From<&UnitQuaternion<f64>> for Quaternion {
    fn from(q: &UnitQuaternion<f64>) -> Self {
        let c = q.coords;
        Quaternion {
            x: c.x,
            y: c.y,
            z: c.z,
            w: c.w,
        }
    }
}

/// `foxglove.Pose`: position \[m\] and orientation.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Pose {
    /// Position \[m\].
    pub position: Vector,
    /// Orientation.
    pub orientation: Quaternion,
}

impl From<&Isometry3<f64>> for Pose {
    fn from(x: &Isometry3<f64>) -> Self {
        Pose {
            position: (&x.translation.vector).into(),
            orientation: (&x.rotation).into(),
        }
    }
}

/// `foxglove.Color` (components in 0..1).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

/// `foxglove.FrameTransform`: the child frame's pose in its parent.
#[derive(Debug, Clone, Serialize)]
pub struct FrameTransform {
    /// Time.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: String,
    /// Child frame.
    pub child_frame_id: String,
    /// Translation of the child in the parent \[m\].
    pub translation: Vector,
    /// Rotation of the child in the parent.
    pub rotation: Quaternion,
}

impl FrameTransform {
    /// `child`'s pose `x` in `parent` at `t` \[s\].
    #[must_use]
    pub fn new(t: f64, parent: &str, child: &str, x: &Isometry3<f64>) -> Self {
        FrameTransform {
            timestamp: Time::from_secs(t),
            parent_frame_id: parent.to_string(),
            child_frame_id: child.to_string(),
            translation: (&x.translation.vector).into(),
            rotation: (&x.rotation).into(),
        }
    }
}

/// `foxglove.FrameTransforms` on `/tf`.
#[derive(Debug, Clone, Serialize)]
pub struct FrameTransforms {
    /// The transforms of one instant.
    pub transforms: Vec<FrameTransform>,
}

/// `foxglove.CubePrimitive` (also `foxglove.SpherePrimitive`, whose fields are the same):
/// a box or an ellipsoid of full size `size` \[m\] centred at `pose`.
#[derive(Debug, Clone, Serialize)]
pub struct CubePrimitive {
    /// Centre and orientation in the entity's frame.
    pub pose: Pose,
    /// Full extents \[m\].
    pub size: Vector,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`: a cylinder along the pose's z axis.
#[derive(Debug, Clone, Serialize)]
pub struct CylinderPrimitive {
    /// Centre and orientation in the entity's frame (axis = z).
    pub pose: Pose,
    /// Diameters in x and y, length in z \[m\].
    pub size: Vector,
    /// Scale of the bottom face (1: a cylinder).
    pub bottom_scale: f64,
    /// Scale of the top face.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.ArrowPrimitive`: an arrow from the pose's origin along its x axis.
#[derive(Debug, Clone, Serialize)]
pub struct ArrowPrimitive {
    /// Tail and direction (x axis) in the entity's frame.
    pub pose: Pose,
    /// Shaft length \[m\].
    pub shaft_length: f64,
    /// Shaft diameter \[m\].
    pub shaft_diameter: f64,
    /// Head length \[m\].
    pub head_length: f64,
    /// Head diameter \[m\].
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.KeyValuePair` (entity metadata).
#[derive(Debug, Clone, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.SceneEntity`: primitives in one frame. The kinds we do not draw (lines,
/// triangles, texts, models) are present and empty, as Foxglove's schema lists them.
#[derive(Debug, Clone, Serialize)]
pub struct SceneEntity {
    /// Time.
    pub timestamp: Time,
    /// Frame the primitives' poses are in.
    pub frame_id: String,
    /// Identifier: a later entity with the same id replaces this one.
    pub id: String,
    /// How long it shows (0: until replaced).
    pub lifetime: Time,
    /// Whether it moves with its frame (true) or stays where the frame was at `timestamp`.
    pub frame_locked: bool,
    /// What it is.
    pub metadata: Vec<KeyValuePair>,
    /// Arrows.
    pub arrows: Vec<ArrowPrimitive>,
    /// Boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Spheres.
    pub spheres: Vec<CubePrimitive>,
    /// Cylinders.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Not drawn by us.
    pub lines: [(); 0],
    /// Not drawn by us.
    pub triangles: [(); 0],
    /// Not drawn by us.
    pub texts: [(); 0],
    /// Not drawn by us.
    pub models: [(); 0],
}

impl SceneEntity {
    /// An empty entity `id` in `frame` at `t` \[s\], shown until replaced.
    #[must_use]
    pub fn new(t: f64, frame: &str, id: &str, frame_locked: bool) -> Self {
        SceneEntity {
            timestamp: Time::from_secs(t),
            frame_id: frame.to_string(),
            id: id.to_string(),
            lifetime: Time { sec: 0, nsec: 0 },
            frame_locked,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: [],
            triangles: [],
            texts: [],
            models: [],
        }
    }

    /// Whether it has nothing to draw.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.arrows.is_empty()
            && self.cubes.is_empty()
            && self.spheres.is_empty()
            && self.cylinders.is_empty()
    }

    /// An arrow drawing force `f` \[N\] that ends at `point` (so it stays outside the surface
    /// it presses on), `scale` \[m/N\] long per newton. Nothing for a force below 1 mN.
    pub fn push_force_arrow(
        &mut self,
        point: &Vector3<f64>,
        f: &Vector3<f64>,
        scale: f64,
        color: Color,
    ) {
        let n = f.norm();
        if !(n > 1e-3 && n.is_finite()) {
            return;
        }
        let length = n * scale;
        let head = (0.25 * length).min(0.02);
        let dir = f / n;
        let rot = UnitQuaternion::rotation_between(&Vector3::x(), &dir).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::PI)
        });
        let tail = point - dir * length;
        self.arrows.push(ArrowPrimitive {
            pose: (&Isometry3::from_parts(tail.into(), rot)).into(),
            shaft_length: length - head,
            shaft_diameter: 0.006,
            head_length: head,
            head_diameter: 0.015,
            color,
        });
    }
}

/// `foxglove.SceneUpdate`.
#[derive(Debug, Clone, Serialize)]
pub struct SceneUpdate {
    /// Deletions (we never delete: entities are replaced by id).
    pub deletions: [(); 0],
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.PoseInFrame`, with our array fields beside Foxglove's (`t` \[s\], `position`
/// \[m\], `orientation` `[x, y, z, w]`) so that plots and our own readers keep their flat
/// columns: `/ee/pose`, `/ee/target`, `/object/pose`.
#[derive(Debug, Clone, Serialize)]
pub struct PoseInFrame {
    /// Time.
    pub timestamp: Time,
    /// Frame the pose is in.
    pub frame_id: String,
    /// The pose.
    pub pose: Pose,
    /// Time \[s\].
    pub t: f64,
    /// Position \[m\].
    pub position: [f64; 3],
    /// Orientation quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

impl PoseInFrame {
    /// Pose `x` in `frame` at `t` \[s\].
    #[must_use]
    pub fn new(t: f64, frame: &str, x: &Isometry3<f64>) -> Self {
        let p = x.translation.vector;
        let q = x.rotation.coords;
        PoseInFrame {
            timestamp: Time::from_secs(t),
            frame_id: frame.to_string(),
            pose: x.into(),
            t,
            position: [p.x, p.y, p.z],
            orientation: [q.x, q.y, q.z, q.w],
        }
    }
}

fn number() -> Value {
    json!({"type": "number"})
}

fn object(title: &str, properties: Value) -> Value {
    json!({"title": title, "type": "object", "properties": properties})
}

fn time() -> Value {
    object(
        "time",
        json!({"sec": {"type": "integer", "minimum": 0},
               "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}),
    )
}

fn vector3() -> Value {
    object(
        "foxglove.Vector3",
        json!({"x": number(), "y": number(), "z": number()}),
    )
}

fn quaternion() -> Value {
    object(
        "foxglove.Quaternion",
        json!({"x": number(), "y": number(), "z": number(), "w": number()}),
    )
}

fn pose() -> Value {
    object(
        "foxglove.Pose",
        json!({"position": vector3(), "orientation": quaternion()}),
    )
}

fn color() -> Value {
    object(
        "foxglove.Color",
        json!({"r": number(), "g": number(), "b": number(), "a": number()}),
    )
}

fn array(items: Value) -> Value {
    json!({"type": "array", "items": items})
}

fn frame_transform() -> Value {
    object(
        "foxglove.FrameTransform",
        json!({"timestamp": time(), "parent_frame_id": {"type": "string"},
               "child_frame_id": {"type": "string"}, "translation": vector3(),
               "rotation": quaternion()}),
    )
}

fn scene_entity() -> Value {
    let sized = |title: &str| {
        object(
            title,
            json!({"pose": pose(), "size": vector3(), "color": color()}),
        )
    };
    let empty = || json!({"type": "array", "maxItems": 0});
    object(
        "foxglove.SceneEntity",
        json!({
            "timestamp": time(), "frame_id": {"type": "string"}, "id": {"type": "string"},
            "lifetime": time(), "frame_locked": {"type": "boolean"},
            "metadata": array(object("foxglove.KeyValuePair",
                json!({"key": {"type": "string"}, "value": {"type": "string"}}))),
            "arrows": array(object("foxglove.ArrowPrimitive", json!({
                "pose": pose(), "shaft_length": number(), "shaft_diameter": number(),
                "head_length": number(), "head_diameter": number(), "color": color()}))),
            "cubes": array(sized("foxglove.CubePrimitive")),
            "spheres": array(sized("foxglove.SpherePrimitive")),
            "cylinders": array(object("foxglove.CylinderPrimitive", json!({
                "pose": pose(), "size": vector3(), "bottom_scale": number(),
                "top_scale": number(), "color": color()}))),
            "lines": empty(), "triangles": empty(), "texts": empty(), "models": empty(),
        }),
    )
}

fn cached(cell: &'static OnceLock<String>, build: fn() -> Value) -> &'static str {
    cell.get_or_init(|| build().to_string())
}

/// JSON Schema of `foxglove.FrameTransforms`.
pub fn frame_transforms_schema() -> &'static str {
    static S: OnceLock<String> = OnceLock::new();
    cached(&S, || {
        object(
            "foxglove.FrameTransforms",
            json!({"transforms": array(frame_transform())}),
        )
    })
}

/// JSON Schema of `foxglove.SceneUpdate`.
pub fn scene_update_schema() -> &'static str {
    static S: OnceLock<String> = OnceLock::new();
    cached(&S, || {
        object(
            "foxglove.SceneUpdate",
            json!({"deletions": {"type": "array", "maxItems": 0},
                   "entities": array(scene_entity())}),
        )
    })
}

/// JSON Schema of [`PoseInFrame`] (Foxglove's fields and ours).
pub fn pose_in_frame_schema() -> &'static str {
    static S: OnceLock<String> = OnceLock::new();
    cached(&S, || {
        let fixed =
            |n: usize| json!({"type": "array", "items": number(), "minItems": n, "maxItems": n});
        let mut v = object(
            "foxglove.PoseInFrame",
            json!({"timestamp": time(), "frame_id": {"type": "string"}, "pose": pose(),
                   "t": number(), "position": fixed(3), "orientation": fixed(4)}),
        );
        v["required"] = json!([
            "timestamp",
            "frame_id",
            "pose",
            "t",
            "position",
            "orientation"
        ]);
        v
    })
}
