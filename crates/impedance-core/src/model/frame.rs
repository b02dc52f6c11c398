//! Frames: every link, plus frames welded to links by fixed joints.

use super::pose::Pose;
use crate::name::Name;
use nalgebra::Isometry3;

/// Index of a frame in a [`Model`](super::Model).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);

/// What a frame is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    /// The fixed root (world) link.
    Root,
    /// The frame of a moving body (the URDF child link of a moving joint).
    Body,
    /// A link welded to a body (or to the root) by a fixed joint, kept as a frame.
    Fixed,
}

/// A named frame rigidly attached to a body or to the root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub(crate) name: Name,
    pub(crate) parent: Option<usize>,
    pub(crate) placement: Pose,
    pub(crate) kind: FrameKind,
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            name: Name::EMPTY,
            parent: None,
            placement: Pose::IDENTITY,
            kind: FrameKind::Root,
        }
    }
}

impl Frame {
    /// Frame name.
    #[must_use]
    pub fn name(&self) -> &str {
        self.name.as_str()
    }
    /// Body (joint index) it is attached to; `None` for the root.
    #[must_use]
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }
    /// Pose in the parent body frame (or in the root frame).
    #[must_use]
    pub fn placement(&self) -> Isometry3<f64> {
        self.placement.to_isometry()
    }
    /// What the frame is attached to.
    #[must_use]
    pub fn kind(&self) -> FrameKind {
        self.kind
    }
}
