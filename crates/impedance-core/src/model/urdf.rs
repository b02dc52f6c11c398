//! URDF loading (feature `urdf`), on urdf-rs 0.10.
//!
//! * inertial `rpy` is applied: `I_link = R(rpy) I R(rpy)ᵀ`, CoM = inertial `xyz`;
//! * limits, `<dynamics damping friction>` are kept; our extension attribute
//!   `<dynamics armature="…"/>` (reflected rotor inertia [kg·m²]) is read too;
//! * unknown elements and attributes are skipped (Drake `<frame>`, `drake:acceleration`, …);
//! * fixed joints are merged: the child's inertia joins the parent body and the child link
//!   stays as a frame; `<mimic>` is ignored (the joint stays independent, as in Pinocchio).

use super::inertia::Inertia;
use super::pose::{rpy_matrix, Pose};
use super::{JointKind, JointLimits, Model, ModelBuilder};
use crate::error::{Error, Result};
use crate::name::Name;
use nalgebra::{Matrix3, Vector3};
use std::collections::{HashMap, HashSet};
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};

/// Longest URDF document accepted \[bytes\] (16 MiB; robot descriptions are kilobytes, a mesh-free
/// humanoid well under 1 MiB). Longer input is refused before it is read in full.
pub const MAX_URDF_BYTES: usize = 16 << 20;

/// Deepest element nesting accepted (a URDF needs 4: robot, link, inertial, origin; vendor
/// extensions a few more). Checked by a streaming scan before the document is parsed.
pub const MAX_URDF_DEPTH: usize = 64;

/// Options for [`Model::from_urdf_file_with`].
#[derive(Debug, Clone, Copy, Default)]
pub struct UrdfOptions<'a> {
    /// Default end-effector frame; `None` picks a frame named `ee`, else the last frame.
    pub ee_frame: Option<&'a str>,
}

fn nm(s: &str) -> Result<Name> {
    Name::new(s).ok_or(Error::NameTooLong {
        name: Name::truncated(s),
    })
}

fn pose(o: &urdf_rs::Pose) -> Pose {
    Pose {
        r: rpy_matrix(o.rpy[0], o.rpy[1], o.rpy[2]),
        p: Vector3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
    }
}

/// What urdf-rs does not tell us: which links have an `<inertial>` element, and the
/// `armature` attribute of each joint's `<dynamics>`.
struct Extras {
    links_with_inertial: HashSet<String>,
    armature: HashMap<String, f64>,
}

fn scan_extras(xml: &str) -> Result<Extras> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<(Vec<u8>, Option<String>)> = Vec::new();
    let mut extras = Extras {
        links_with_inertial: HashSet::new(),
        armature: HashMap::new(),
    };
    let parse_err = |e: &dyn core::fmt::Display| Error::UrdfParse {
        message: e.to_string(),
    };
    loop {
        let ev = reader.read_event().map_err(|e| parse_err(&e))?;
        let (start, empty) = match &ev {
            Event::Start(s) => (Some(s), false),
            Event::Empty(s) => (Some(s), true),
            Event::End(_) => {
                stack.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let Some(s) = start else { continue };
        let tag = s.name().as_ref().to_vec();
        let attr = |key: &str| -> Result<Option<String>> {
            match s.try_get_attribute(key).map_err(|e| parse_err(&e))? {
                Some(a) => Ok(Some(
                    a.unescape_value().map_err(|e| parse_err(&e))?.into_owned(),
                )),
                None => Ok(None),
            }
        };
        let depth = stack.len();
        if depth >= MAX_URDF_DEPTH {
            return Err(Error::UrdfTooLarge {
                message: format!(
                    "elements nest deeper than {MAX_URDF_DEPTH} levels (at byte {})",
                    reader.buffer_position()
                ),
            });
        }
        let parent_is =
            |t: &[u8]| stack.last().is_some_and(|(p, _)| p.as_slice() == t) && depth == 2;
        if tag == b"inertial" && parent_is(b"link") {
            if let Some((_, Some(link))) = stack.last() {
                extras.links_with_inertial.insert(link.clone());
            }
        }
        if tag == b"dynamics" && parent_is(b"joint") {
            if let (Some((_, Some(joint))), Some(a)) = (stack.last(), attr("armature")?) {
                let v: f64 = a.trim().parse().map_err(|_| Error::UrdfParse {
                    message: format!("joint `{joint}`: armature `{a}` is not a number"),
                })?;
                extras.armature.insert(joint.clone(), v);
            }
        }
        if !empty {
            let name = if depth == 1 && (tag == b"link" || tag == b"joint") {
                attr("name")?
            } else {
                None
            };
            stack.push((tag, name));
        }
    }
    Ok(extras)
}

impl Model {
    /// Load a URDF file; `ee_frame` names the default end-effector frame.
    ///
    /// # Errors
    /// [`Error::FileNotFound`], [`Error::UrdfParse`], [`Error::UnsupportedJoint`] (floating,
    /// planar, spherical), [`Error::MissingInertial`], [`Error::NegativeMass`],
    /// [`Error::InvalidInertia`], [`Error::KinematicLoop`], [`Error::InvalidTree`],
    /// [`Error::UnknownLink`], [`Error::UnknownFrame`], capacity errors.
    pub fn from_urdf_file(
        path: impl AsRef<std::path::Path>,
        ee_frame: Option<&str>,
    ) -> Result<Model> {
        Self::from_urdf_file_with(path, UrdfOptions { ee_frame })
    }

    /// [`from_urdf_file`](Self::from_urdf_file) with options.
    ///
    /// # Errors
    /// As [`from_urdf_file`](Self::from_urdf_file).
    pub fn from_urdf_file_with(
        path: impl AsRef<std::path::Path>,
        options: UrdfOptions<'_>,
    ) -> Result<Model> {
        let xml = read_urdf_file(path.as_ref())?;
        Self::from_urdf_str(&xml, options.ee_frame)
    }

    /// Build a model from URDF text.
    ///
    /// # Errors
    /// As [`from_urdf_file`](Self::from_urdf_file) except `FileNotFound`.
    pub fn from_urdf_str(xml: &str, ee_frame: Option<&str>) -> Result<Model> {
        Self::from_urdf_str_with_robot(xml, ee_frame).map(|(m, _)| m)
    }

    /// [`from_urdf_str`](Self::from_urdf_str), also returning the urdf-rs parse it was built
    /// from (the simulator reads the collision geometry from the same parse).
    ///
    /// # Errors
    /// As [`from_urdf_str`](Self::from_urdf_str).
    pub fn from_urdf_str_with_robot(
        xml: &str,
        ee_frame: Option<&str>,
    ) -> Result<(Model, urdf_rs::Robot)> {
        if xml.len() > MAX_URDF_BYTES {
            return Err(too_long(xml.len()));
        }
        let extras = scan_extras(xml)?;
        let robot = urdf_rs::read_from_string(xml).map_err(|e| Error::UrdfParse {
            message: e.to_string(),
        })?;
        let model = build(&robot, &extras, ee_frame)?;
        Ok((model, robot))
    }
}

fn too_long(len: usize) -> Error {
    Error::UrdfTooLarge {
        message: format!("{len} bytes or more, longer than the {MAX_URDF_BYTES} accepted"),
    }
}

/// The text of a URDF file: a regular file of at most [`MAX_URDF_BYTES`] (devices, pipes and
/// directories are refused without reading them).
///
/// # Errors
/// [`Error::FileNotFound`], [`Error::NotAFile`], [`Error::UrdfTooLarge`], and
/// [`Error::UrdfParse`] for text that is not UTF-8.
pub fn read_urdf_file(path: &std::path::Path) -> Result<String> {
    use std::io::Read;
    let unreadable = |e: std::io::Error| Error::FileNotFound {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    let kind = if meta.is_dir() {
        Some("a directory")
    } else if !meta.is_file() {
        Some("a device, pipe or socket")
    } else {
        None
    };
    if let Some(kind) = kind {
        return Err(Error::NotAFile {
            path: path.display().to_string(),
            kind,
        });
    }
    let file = std::fs::File::open(path).map_err(unreadable)?;
    let mut bytes = Vec::new();
    file.take(MAX_URDF_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() > MAX_URDF_BYTES {
        return Err(too_long(bytes.len()));
    }
    String::from_utf8(bytes).map_err(|e| Error::UrdfParse {
        message: format!("`{}` is not UTF-8 text: {e}", path.display()),
    })
}

fn build(robot: &urdf_rs::Robot, extras: &Extras, ee_frame: Option<&str>) -> Result<Model> {
    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(Error::DuplicateName {
                name: Name::truncated(&l.name),
            });
        }
    }
    // Parent joint of every child link; a second parent closes a loop.
    let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    for j in &robot.joints {
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains_key(l.as_str()) {
                return Err(Error::UnknownLink {
                    name: Name::truncated(l),
                });
            }
        }
        if parent_joint.insert(j.child.link.as_str(), j).is_some() || j.child.link == j.parent.link
        {
            return Err(Error::KinematicLoop {
                link: Name::truncated(&j.child.link),
            });
        }
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            let link = robot.links.first().map(|l| l.name.as_str()).unwrap_or("");
            return Err(if robot.links.is_empty() {
                Error::InvalidTree {
                    reason: "the URDF has no links",
                }
            } else {
                Error::KinematicLoop {
                    link: Name::truncated(link),
                }
            });
        }
        _ => {
            return Err(Error::InvalidTree {
                reason: "more than one root link (links without a parent joint)",
            })
        }
    };
    let mut b = ModelBuilder::new(&robot.name);
    b.set_root_name(root)?;
    // Depth-first traversal: (link, body it belongs to, pose of the link in that body).
    let mut stack: Vec<(&str, Option<usize>, Pose)> = vec![(root, None, Pose::IDENTITY)];
    let mut visited = 1usize;
    while let Some((link, body, x_bl)) = stack.pop() {
        let children: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| j.parent.link == link)
            .collect();
        for j in children {
            visited += 1;
            let child = j.child.link.as_str();
            let x_bc = x_bl.compose(&pose(&j.origin));
            let child_link = links[child];
            let inertia = link_inertia(child_link, extras)?;
            let kind = match j.joint_type {
                urdf_rs::JointType::Fixed => {
                    if let Some(ine) = inertia {
                        b.add_welded_inertia(body, &x_bc.to_isometry(), &ine)?;
                    }
                    b.add_frame(child, body, &x_bc.to_isometry())?;
                    stack.push((child, body, x_bc));
                    continue;
                }
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Floating => return Err(unsupported(j, "floating")),
                urdf_rs::JointType::Planar => return Err(unsupported(j, "planar")),
                urdf_rs::JointType::Spherical => return Err(unsupported(j, "spherical")),
            };
            let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
            let idx = b.add_joint(&j.name, body, kind, axis, x_bc.to_isometry())?;
            b.set_link_name(idx, child)?;
            let inertia = inertia.ok_or(Error::MissingInertial { link: nm(child)? })?;
            b.set_inertia(idx, inertia)?;
            b.set_limits(idx, limits(j, kind)?)?;
            if let Some(d) = &j.dynamics {
                b.set_dynamics(idx, d.damping, d.friction)?;
            }
            if let Some(a) = extras.armature.get(&j.name) {
                b.set_armature(idx, *a)?;
            }
            stack.push((child, Some(idx), Pose::IDENTITY));
        }
    }
    if visited != robot.links.len() {
        // Every non-root link has exactly one parent, so an unreachable link sits on a cycle.
        let reached: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let link = reached.first().copied().unwrap_or("");
        return Err(Error::KinematicLoop {
            link: Name::truncated(link),
        });
    }
    if let Some(ee) = ee_frame {
        b.set_ee_frame(ee)?;
    }
    b.build()
}

fn unsupported(j: &urdf_rs::Joint, kind: &'static str) -> Error {
    Error::UnsupportedJoint {
        joint: Name::truncated(&j.name),
        kind,
    }
}

/// The link's inertia in its own frame, or `None` if it has no `<inertial>`.
fn link_inertia(link: &urdf_rs::Link, extras: &Extras) -> Result<Option<Inertia>> {
    if !extras.links_with_inertial.contains(&link.name) {
        return Ok(None);
    }
    let i = &link.inertial;
    let t = &i.inertia;
    let local = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let o = pose(&i.origin);
    let rotated = o.r * local * o.r.transpose();
    Inertia::new(i.mass.value, o.p, rotated)
        .map(Some)
        .map_err(|e| e.for_link(Name::truncated(&link.name)))
}

/// Limits of a moving joint; a missing `<limit>` (all zero) or a zero effort/velocity mean
/// "no limit" (a zero effort limit cannot be meant literally), as does `+inf`. A negative or
/// NaN effort or velocity, or NaN position limits, are errors: a limit is never dropped.
fn limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits> {
    let l = &j.limit;
    let invalid = || Error::InvalidLimits {
        joint: Name::truncated(&j.name),
    };
    let bound = |x: f64| {
        if x == 0.0 {
            Ok(f64::INFINITY)
        } else if x > 0.0 {
            Ok(x)
        } else {
            Err(invalid())
        }
    };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ if l.lower == 0.0 && l.upper == 0.0 => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (l.lower, l.upper),
    };
    if lower.is_nan() || upper.is_nan() {
        return Err(invalid());
    }
    Ok(JointLimits {
        lower,
        upper,
        velocity: bound(l.velocity)?,
        effort: bound(l.effort)?,
    })
}
