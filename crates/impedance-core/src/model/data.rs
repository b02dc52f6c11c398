//! The reusable workspace every algorithm writes into.

use super::pose::Pose;
use super::{FrameId, Model};
use crate::algo::spatial_inertia::{CentroidalInertia, SpatialInertia};
use crate::error::{Error, Result};
use crate::store::Store;
use crate::{JointMatrix, JointVector, Matrix6, Vector6, MAX_FRAMES, MAX_NV};
use nalgebra::{DMatrixView, Isometry3, Vector3};

/// Workspace for one [`Model`]: poses, velocities, forces, `M`, `C`, … (its arrays are
/// allocated once by [`Data::new`] with feature `alloc`, inline without; never per call).
///
/// Create it once with [`Data::new`] and pass it to every algorithm; results are read back
/// through the accessors. Kinematics are cached: calling several algorithms with the same
/// `q` computes forward kinematics once. A `Data` belongs to the model it was made for;
/// using it with another model is reported as [`Error::InvalidParameter`].
#[derive(Clone)]
pub struct Data {
    pub(crate) fingerprint: u64,
    pub(crate) nv: usize,
    pub(crate) nframes: usize,
    pub(crate) q: [f64; MAX_NV],
    pub(crate) kinematics_valid: bool,
    pub(crate) frames_valid: bool,
    pub(crate) inertia_valid: bool,
    /// The model's `inertia_key` the cached world inertias were computed with.
    pub(crate) inertia_key: u64,
    /// `X_W_i` of every body.
    pub(crate) body: Store<[Pose; MAX_NV]>,
    /// Joint axis of every body in world coordinates.
    pub(crate) axis: Store<[Vector3<f64>; MAX_NV]>,
    pub(crate) frames: Store<[Pose; MAX_FRAMES]>,
    /// Spatial velocity and acceleration of every body (world frame, at the world origin).
    pub(crate) v: Store<[Vector6; MAX_NV]>,
    pub(crate) a: Store<[Vector6; MAX_NV]>,
    /// Spatial force transmitted across each joint (world frame, at the world origin).
    pub(crate) f: Store<[Vector6; MAX_NV]>,
    /// Angular velocity and origin velocity of every body (J̇ q̇'s scratch).
    pub(crate) omega: Store<[Vector3<f64>; MAX_NV]>,
    pub(crate) origin_velocity: Store<[Vector3<f64>; MAX_NV]>,
    /// Motion subspace of every joint (world frame), written by RNEA and CRBA (the Coriolis
    /// matrix reads CRBA's).
    pub(crate) subspace: Store<[Vector6; MAX_NV]>,
    /// Body inertias in world axes about their centres of mass, and subtree (composite)
    /// spatial inertias about the world origin.
    pub(crate) inertia: Store<[CentroidalInertia; MAX_NV]>,
    pub(crate) composite: Store<[SpatialInertia; MAX_NV]>,
    pub(crate) subtree_mass: [f64; MAX_NV],
    pub(crate) subtree_moment: Store<[Vector3<f64>; MAX_NV]>,
    pub(crate) tau: JointVector,
    pub(crate) gravity: JointVector,
    pub(crate) qdd: JointVector,
    pub(crate) mass: Store<JointMatrix>,
    pub(crate) chol: Store<JointMatrix>,
    pub(crate) coriolis: Store<JointMatrix>,
    pub(crate) b_composite: Store<[Matrix6; MAX_NV]>,
    pub(crate) lambda: Matrix6,
}

impl Data {
    /// A workspace sized for `model`.
    #[must_use]
    pub fn new(model: &Model) -> Data {
        Data {
            fingerprint: model.fingerprint,
            nv: model.nv,
            nframes: model.nframes,
            q: [0.0; MAX_NV],
            kinematics_valid: false,
            frames_valid: false,
            inertia_valid: false,
            inertia_key: 0,
            body: Store::new([Pose::IDENTITY; MAX_NV]),
            axis: Store::new([Vector3::zeros(); MAX_NV]),
            frames: Store::new([Pose::IDENTITY; MAX_FRAMES]),
            v: Store::new([Vector6::zeros(); MAX_NV]),
            a: Store::new([Vector6::zeros(); MAX_NV]),
            f: Store::new([Vector6::zeros(); MAX_NV]),
            subspace: Store::new([Vector6::zeros(); MAX_NV]),
            omega: Store::new([Vector3::zeros(); MAX_NV]),
            origin_velocity: Store::new([Vector3::zeros(); MAX_NV]),
            inertia: Store::new([CentroidalInertia::ZERO; MAX_NV]),
            composite: Store::new([SpatialInertia::ZERO; MAX_NV]),
            subtree_mass: [0.0; MAX_NV],
            subtree_moment: Store::new([Vector3::zeros(); MAX_NV]),
            tau: JointVector::zeros(),
            gravity: JointVector::zeros(),
            qdd: JointVector::zeros(),
            mass: Store::new(JointMatrix::zeros()),
            chol: Store::new(JointMatrix::zeros()),
            coriolis: Store::new(JointMatrix::zeros()),
            b_composite: Store::new([Matrix6::zeros(); MAX_NV]),
            lambda: Matrix6::zeros(),
        }
    }

    pub(crate) fn check_model(&self, model: &Model) -> Result<()> {
        if self.fingerprint == model.fingerprint {
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                what: "data",
                reason: "this Data was created for another model (use Data::new(&model))",
            })
        }
    }

    /// Joint torques of the last [`rnea`](crate::rnea) (length `nv`) [N·m or N].
    #[must_use]
    pub fn tau(&self) -> &[f64] {
        &self.tau.as_slice()[..self.nv]
    }

    /// Gravity torques `g(q)` of the last [`gravity`](crate::gravity) (length `nv`).
    #[must_use]
    pub fn gravity_torque(&self) -> &[f64] {
        &self.gravity.as_slice()[..self.nv]
    }

    /// Joint accelerations of the last [`forward_dynamics`](crate::forward_dynamics).
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        &self.qdd.as_slice()[..self.nv]
    }

    /// The mass matrix of the last [`crba`](crate::crba), `nv × nv` view.
    #[must_use]
    pub fn mass_matrix(&self) -> DMatrixView<'_, f64, nalgebra::U1, nalgebra::Const<MAX_NV>> {
        self.mass.view((0, 0), (self.nv, self.nv))
    }

    /// The full-capacity mass matrix (only the leading `nv × nv` block is meaningful).
    #[must_use]
    pub fn mass_matrix_full(&self) -> &JointMatrix {
        &self.mass
    }

    /// The Coriolis matrix of the last [`coriolis_matrix`](crate::coriolis_matrix), `nv × nv`.
    #[must_use]
    pub fn coriolis_matrix(&self) -> DMatrixView<'_, f64, nalgebra::U1, nalgebra::Const<MAX_NV>> {
        self.coriolis.view((0, 0), (self.nv, self.nv))
    }

    /// Pose `X_W_i` of body `i` from the last kinematics update.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`].
    pub fn body_pose(&self, i: usize) -> Result<Isometry3<f64>> {
        if i < self.nv {
            Ok(self.body[i].to_isometry())
        } else {
            Err(Error::InvalidIndex {
                what: "body",
                index: i,
                count: self.nv,
            })
        }
    }

    /// Pose of frame `id` from the last [`forward_kinematics`](crate::forward_kinematics).
    ///
    /// # Errors
    /// [`Error::InvalidIndex`]; [`Error::InvalidParameter`] if forward kinematics has not
    /// been run since the last change of `q`.
    pub fn frame_pose(&self, id: FrameId) -> Result<Isometry3<f64>> {
        if !self.frames_valid {
            return Err(Error::InvalidParameter {
                what: "data",
                reason: "call forward_kinematics before reading frame poses",
            });
        }
        self.frames[..self.nframes]
            .get(id.0)
            .map(|p| p.to_isometry())
            .ok_or(Error::InvalidIndex {
                what: "frame",
                index: id.0,
                count: self.nframes,
            })
    }
}
