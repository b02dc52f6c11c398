//! Joints (one degree of freedom each) and the bodies they move.

use super::inertia::{Inertia, InertiaFactor};
use super::pose::Pose;
use crate::name::Name;
use nalgebra::{Isometry3, Vector3};

/// The kind of a one-DOF joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, with position limits \[rad\].
    Revolute,
    /// Rotation about the axis without position limits; still one angle per DOF \[rad\].
    Continuous,
    /// Translation along the axis \[m\].
    Prismatic,
}

impl JointKind {
    /// `true` for revolute and continuous joints.
    #[must_use]
    pub fn is_revolute(self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }
}

/// Position, velocity and effort limits of a joint (SI: rad or m, rad/s or m/s, N·m or N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (`-∞` if none).
    pub lower: f64,
    /// Upper position limit (`+∞` if none).
    pub upper: f64,
    /// Largest speed (`+∞` if none).
    pub velocity: f64,
    /// Largest torque or force (`+∞` if none).
    pub effort: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits::UNLIMITED
    }
}

impl JointLimits {
    /// No limits at all.
    pub const UNLIMITED: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
}

/// Which unit axis a joint turns about, so forward kinematics can skip a general rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AxisKind {
    X,
    Y,
    Z,
    General,
}

/// A moving joint together with the body (link) it moves.
///
/// The body frame coincides with the joint frame (URDF convention): at `q = 0` it sits at
/// `placement` in the parent body's frame and the joint turns or slides along `axis`, given
/// in that frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    pub(crate) name: Name,
    pub(crate) link: Name,
    pub(crate) parent: Option<usize>,
    pub(crate) kind: JointKind,
    pub(crate) axis: Vector3<f64>,
    pub(crate) axis_kind: AxisKind,
    /// `axis = sign · e_k` when `axis_kind` is X, Y or Z.
    pub(crate) axis_sign: f64,
    pub(crate) placement: Pose,
    pub(crate) inertia: Inertia,
    /// `inertia.rotational` factored for cheap rotation ([`Joint::set_inertia`] keeps it).
    pub(crate) inertia_factor: InertiaFactor,
    pub(crate) limits: JointLimits,
    pub(crate) damping: f64,
    pub(crate) friction: f64,
    pub(crate) armature: f64,
    /// One past the last body of this joint's subtree (bodies are in depth-first order).
    pub(crate) subtree_end: usize,
}

impl Default for Joint {
    fn default() -> Self {
        Joint {
            name: Name::EMPTY,
            link: Name::EMPTY,
            parent: None,
            kind: JointKind::Revolute,
            axis: Vector3::z(),
            axis_kind: AxisKind::Z,
            axis_sign: 1.0,
            placement: Pose::IDENTITY,
            inertia: Inertia::ZERO,
            inertia_factor: InertiaFactor::ZERO,
            limits: JointLimits::UNLIMITED,
            damping: 0.0,
            friction: 0.0,
            armature: 0.0,
            subtree_end: 0,
        }
    }
}

impl Joint {
    /// Joint name.
    #[must_use]
    pub fn name(&self) -> &str {
        self.name.as_str()
    }
    /// Name of the link (body) this joint moves.
    #[must_use]
    pub fn link_name(&self) -> &str {
        self.link.as_str()
    }
    /// Index of the parent joint's body, `None` for a joint on the fixed root.
    #[must_use]
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }
    /// Revolute, continuous or prismatic.
    #[must_use]
    pub fn kind(&self) -> JointKind {
        self.kind
    }
    /// Unit axis in the joint frame.
    #[must_use]
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }
    /// Pose of the joint frame in the parent body frame at `q = 0`.
    #[must_use]
    pub fn placement(&self) -> Isometry3<f64> {
        self.placement.to_isometry()
    }
    /// Inertia of the moved body (including links welded to it by fixed joints), body frame.
    #[must_use]
    pub fn inertia(&self) -> &Inertia {
        &self.inertia
    }
    /// Position, velocity and effort limits.
    #[must_use]
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }
    /// Viscous damping [N·m·s/rad or N·s/m] (URDF `<dynamics damping>`; not used by `rnea`).
    #[must_use]
    pub fn damping(&self) -> f64 {
        self.damping
    }
    /// Coulomb friction [N·m or N] (URDF `<dynamics friction>`; not used by `rnea`).
    #[must_use]
    pub fn friction(&self) -> f64 {
        self.friction
    }
    /// Armature: reflected rotor inertia [kg·m² or kg], added to `M`'s diagonal by `crba`
    /// and to `τ` by `rnea`.
    #[must_use]
    pub fn armature(&self) -> f64 {
        self.armature
    }

    /// Set the body's inertia and its rotation factor together.
    pub(crate) fn set_inertia(&mut self, inertia: Inertia) {
        self.inertia = inertia;
        self.inertia_factor = InertiaFactor::of(&inertia.rotational);
    }

    pub(crate) fn classify_axis(axis: &Vector3<f64>) -> (AxisKind, f64) {
        let exact = |i: usize| {
            (0..3).all(|k| {
                if k == i {
                    axis[k].abs() == 1.0
                } else {
                    axis[k] == 0.0
                }
            })
        };
        for (i, kind) in [(0, AxisKind::X), (1, AxisKind::Y), (2, AxisKind::Z)] {
            if exact(i) {
                return (kind, axis[i]);
            }
        }
        (AxisKind::General, 1.0)
    }
}
