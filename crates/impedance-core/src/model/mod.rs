//! Robot models: the immutable [`Model`] and the reusable [`Data`] workspace.
//!
//! A model is a tree of one-DOF joints (revolute, continuous, prismatic) in depth-first
//! order, each moving one body; fixed joints are merged into their parent body and the
//! child link kept as a [`Frame`]. Build one with [`ModelBuilder`], from a modified-DH table
//! ([`Model::from_modified_dh`]) or from URDF (feature `urdf`, [`Model::from_urdf_file`]).

pub mod bounds;
mod builder;
mod data;
mod dh;
mod frame;
pub(crate) mod inertia;
pub(crate) mod joint;
mod payload;
pub(crate) mod pose;
#[cfg(feature = "urdf")]
mod urdf;

pub use builder::ModelBuilder;
pub use data::Data;
pub use dh::{DhJoint, DhRow};
pub use frame::{Frame, FrameId, FrameKind};
pub use inertia::Inertia;
pub use joint::{Joint, JointKind, JointLimits};
pub use payload::{Payload, PayloadGravity};
pub use pose::rpy_matrix;
#[cfg(feature = "urdf")]
pub use urdf::{read_urdf_file, UrdfOptions, MAX_URDF_BYTES, MAX_URDF_DEPTH};

use crate::error::{Error, Result};
use crate::name::Name;
use crate::store::Store;
use crate::{JointVector, MAX_FRAMES, MAX_NV};
use nalgebra::Vector3;

/// An immutable robot model: joint tree, inertias, frames, limits, gravity.
///
/// Sizes: `nv` joints (one DOF each, `nv ≤ MAX_NV`), `nframes ≤ MAX_FRAMES` frames. Its
/// arrays are boxed once when it is built (feature `alloc`), or stored inline without `alloc`
/// (so a `no_std` target can keep one in a `static`).
#[derive(Clone)]
pub struct Model {
    pub(crate) name: Name,
    pub(crate) nv: usize,
    pub(crate) joints: Store<[joint::Joint; MAX_NV]>,
    pub(crate) nframes: usize,
    pub(crate) frames: Store<[Frame; MAX_FRAMES]>,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) ee_frame: FrameId,
    pub(crate) fingerprint: u64,
    /// Whether a joint is prismatic: only then can a finite `q` move a body arbitrarily far,
    /// so only then do kinematics, Jacobians, `M` and `g` need an overflow check (see
    /// [`bounds`]).
    pub(crate) prismatic: bool,
    /// Whether the joints form one chain (joint `i`'s parent is `i − 1`), so the algorithms
    /// can walk ancestors as a range.
    pub(crate) chain: bool,
    /// Whether that chain turns every joint about its own +z (most manufacturers' URDFs), so
    /// forward kinematics needs no per-joint dispatch.
    pub(crate) z_chain: bool,
    /// The payload set at run time ([`Model::set_payload`]).
    pub(crate) payload: Option<payload::PayloadSlot>,
    /// Changes with the payload, so a `Data`'s cached world inertias are refreshed.
    pub(crate) inertia_key: u64,
}

impl core::fmt::Debug for Model {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.name)
            .field("nv", &self.nv)
            .field("joints", &self.joints())
            .field("frames", &self.frames())
            .field("gravity", &self.gravity)
            .field("ee_frame", &self.ee_frame)
            .field("payload", &self.payload())
            .finish()
    }
}

impl Model {
    /// Robot name.
    #[must_use]
    pub fn name(&self) -> &str {
        self.name.as_str()
    }

    /// Number of degrees of freedom (= number of moving joints).
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The 6 × `nv` columns of `jac` that this model's algorithms write (what to print: the
    /// columns past `nv` of a [`Jacobian`](crate::Jacobian) are capacity, not joints).
    #[must_use]
    pub fn jacobian_view<'a>(&self, jac: &'a crate::Jacobian) -> crate::JacobianView<'a> {
        jac.columns(0, self.nv)
    }

    /// The leading `nv × nv` block of a joint-space matrix (e.g. the mass matrix of
    /// `Data::mass_matrix_full`).
    #[must_use]
    pub fn joint_matrix_view<'a>(&self, m: &'a crate::JointMatrix) -> crate::JointMatrixView<'a> {
        m.view((0, 0), (self.nv, self.nv))
    }

    /// The moving joints in depth-first order (the order of every joint-space vector).
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints[..self.nv]
    }

    /// Joint `i`.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] if `i >= nv`.
    pub fn joint(&self, i: usize) -> Result<&Joint> {
        self.joints().get(i).ok_or(Error::InvalidIndex {
            what: "joint",
            index: i,
            count: self.nv,
        })
    }

    /// Index of the joint called `name`.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`].
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints()
            .iter()
            .position(|j| j.name == name)
            .ok_or(Error::UnknownJoint {
                name: Name::truncated(name),
            })
    }

    /// All frames: the root first, then each body followed by the frames welded to it.
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames[..self.nframes]
    }

    /// Frame `id`.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] if `id` is out of range.
    pub fn frame(&self, id: FrameId) -> Result<&Frame> {
        self.frames().get(id.0).ok_or(Error::InvalidIndex {
            what: "frame",
            index: id.0,
            count: self.nframes,
        })
    }

    /// Id of the frame called `name`.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`].
    pub fn frame_id(&self, name: &str) -> Result<FrameId> {
        self.frames()
            .iter()
            .position(|f| f.name == name)
            .map(FrameId)
            .ok_or(Error::UnknownFrame {
                name: Name::truncated(name),
            })
    }

    /// The end-effector frame used when a caller does not name one.
    #[must_use]
    pub fn ee_frame(&self) -> FrameId {
        self.ee_frame
    }

    /// A copy whose end-effector frame is `name`.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`].
    pub fn with_ee_frame(&self, name: &str) -> Result<Model> {
        let id = self.frame_id(name)?;
        let mut m = self.clone();
        m.ee_frame = id;
        Ok(m)
    }

    /// Gravity acceleration in the root frame [m/s²] (default `[0, 0, −9.81]`).
    #[must_use]
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// A copy with another gravity vector [m/s²].
    ///
    /// # Errors
    /// [`Error::NonFinite`].
    pub fn with_gravity(&self, g: Vector3<f64>) -> Result<Model> {
        if !g.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { what: "gravity" });
        }
        let mut m = self.clone();
        m.gravity = g;
        m.fingerprint = m.compute_fingerprint();
        Ok(m)
    }

    /// A copy with the given armature (reflected rotor inertia) per joint [kg·m² or kg].
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::InvalidParameter`] for negative or
    /// non-finite entries.
    pub fn with_armature(&self, armature: &[f64]) -> Result<Model> {
        crate::error::check_len("armature", armature, self.nv)?;
        if armature.iter().any(|a| !a.is_finite() || *a < 0.0) {
            return Err(Error::InvalidParameter {
                what: "armature",
                reason: "must be finite and non-negative",
            });
        }
        let mut m = self.clone();
        for (j, a) in m.joints[..self.nv].iter_mut().zip(armature) {
            j.armature = *a;
        }
        m.fingerprint = m.compute_fingerprint();
        Ok(m)
    }

    /// Sum of the masses of all moving bodies \[kg\] (bodies welded to the root excluded).
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        self.joints().iter().map(|j| j.inertia.mass).sum()
    }

    /// Lower position limits (`-∞` for continuous joints).
    #[must_use]
    pub fn lower_limits(&self) -> JointVector {
        self.collect(|j| j.limits.lower)
    }

    /// Upper position limits (`+∞` for continuous joints).
    #[must_use]
    pub fn upper_limits(&self) -> JointVector {
        self.collect(|j| j.limits.upper)
    }

    /// Effort limits [N·m or N] (`+∞` where the URDF gives none).
    #[must_use]
    pub fn effort_limits(&self) -> JointVector {
        self.collect(|j| j.limits.effort)
    }

    /// Velocity limits [rad/s or m/s].
    #[must_use]
    pub fn velocity_limits(&self) -> JointVector {
        self.collect(|j| j.limits.velocity)
    }

    /// Armature per joint [kg·m² or kg].
    #[must_use]
    pub fn armature(&self) -> JointVector {
        self.collect(|j| j.armature)
    }

    /// Joint names in joint-space order (feature `alloc`).
    #[cfg(feature = "alloc")]
    #[must_use]
    pub fn joint_names(&self) -> alloc::vec::Vec<&str> {
        self.joints().iter().map(Joint::name).collect()
    }

    /// Frame names in frame-id order (feature `alloc`).
    #[cfg(feature = "alloc")]
    #[must_use]
    pub fn frame_names(&self) -> alloc::vec::Vec<&str> {
        self.frames().iter().map(Frame::name).collect()
    }

    fn collect(&self, f: impl Fn(&Joint) -> f64) -> JointVector {
        let mut v = JointVector::zeros();
        for (i, j) in self.joints().iter().enumerate() {
            v[i] = f(j);
        }
        v
    }

    /// `true` if joint `j`'s body lies in the subtree of joint `i` (or `i == j`).
    #[must_use]
    pub fn in_subtree(&self, i: usize, j: usize) -> bool {
        i < self.nv && i <= j && j < self.joints[i].subtree_end
    }

    /// A hash of every number the algorithms read; `Data` remembers it to catch a
    /// `Data` used with the wrong model.
    pub(crate) fn compute_fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |x: f64| {
            for b in x.to_bits().to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        eat(self.nv as f64);
        eat(self.nframes as f64);
        self.gravity.iter().for_each(|x| eat(*x));
        for (i, j) in self.joints().iter().enumerate() {
            // Without the payload: a `Data` stays valid when one is set or changed.
            let inertia = self.bare_inertia(i);
            eat(j.parent.map_or(-1.0, |p| p as f64));
            eat(j.kind as u8 as f64);
            j.axis
                .iter()
                .chain(j.placement.r.iter())
                .chain(j.placement.p.iter())
                .for_each(|x| eat(*x));
            eat(inertia.mass);
            inertia
                .com
                .iter()
                .chain(inertia.rotational.iter())
                .for_each(|x| eat(*x));
            eat(j.armature);
        }
        for f in self.frames() {
            eat(f.parent.map_or(-1.0, |p| p as f64));
            f.placement
                .r
                .iter()
                .chain(f.placement.p.iter())
                .for_each(|x| eat(*x));
        }
        h
    }
}
