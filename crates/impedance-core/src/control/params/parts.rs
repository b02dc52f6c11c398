//! The pieces several descriptions share: a gain given as a scalar, a diagonal or a matrix;
//! a frame by index or name; safety limits; an energy tank; the axes of a stiffness.

use crate::control::{EnergyTank, NonFinitePolicy, SafetyLimits, StiffnessFrame};
use crate::error::{Error, Result};
use crate::model::{FrameId, Model};
use crate::JointVector;
use alloc::string::String;
use alloc::vec::Vec;
use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, UnitQuaternion};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A gain or limit: one number for every axis (or joint), one per axis (a diagonal), or a full
/// matrix given row by row.
///
/// JSON has no infinity: serde_json writes `+∞` as `null`, so a `null` entry reads back as
/// `+∞` (an unbounded limit; as a gain it is refused like any infinite gain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Gain {
    /// The same value on every axis or joint.
    Scalar(#[serde(deserialize_with = "real")] f64),
    /// One value per axis or joint.
    Vector(#[serde(deserialize_with = "reals")] Vec<f64>),
    /// A matrix, row by row.
    Matrix(#[serde(deserialize_with = "rows_of_reals")] Vec<Vec<f64>>),
}

/// A number, `null` read as `+∞`.
fn real<'de, D: serde::Deserializer<'de>>(d: D) -> core::result::Result<f64, D::Error> {
    Option::<f64>::deserialize(d).map(|x| x.unwrap_or(f64::INFINITY))
}

fn reals<'de, D: serde::Deserializer<'de>>(d: D) -> core::result::Result<Vec<f64>, D::Error> {
    let v = Vec::<Option<f64>>::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
}

fn rows_of_reals<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> core::result::Result<Vec<Vec<f64>>, D::Error> {
    let v = Vec::<Vec<Option<f64>>>::deserialize(d)?;
    Ok(v.into_iter()
        .map(|r| r.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
        .collect())
}

impl From<f64> for Gain {
    fn from(k: f64) -> Self {
        Gain::Scalar(k)
    }
}

/// `m` row by row.
fn rows<const N: usize>(m: &SMatrix<f64, N, N>) -> Vec<Vec<f64>> {
    (0..N)
        .map(|i| (0..N).map(|j| m[(i, j)]).collect())
        .collect()
}

/// `e` about the description's field the table maps its input to (`(input, field)`), else
/// unchanged.
pub(crate) fn renamed(e: Error, table: &[(&str, &'static str)]) -> Error {
    match e
        .what()
        .and_then(|w| table.iter().find(|(from, _)| *from == w))
    {
        Some((_, field)) => e.named(field),
        None => e,
    }
}

fn mismatch(what: &'static str, expected: usize, found: usize) -> Error {
    Error::DimensionMismatch {
        what,
        expected,
        found,
    }
}

impl Gain {
    /// An `N × N` matrix: `k·I`, `diag(v)` or the matrix itself.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a vector or matrix of another size.
    pub fn square<const N: usize>(&self, what: &'static str) -> Result<SMatrix<f64, N, N>> {
        match self {
            Gain::Scalar(k) => Ok(SMatrix::from_diagonal_element(*k)),
            Gain::Vector(_) => Ok(SMatrix::from_diagonal(&self.diagonal::<N>(what)?)),
            Gain::Matrix(rows) => {
                if rows.len() != N {
                    return Err(mismatch(what, N, rows.len()));
                }
                if let Some(r) = rows.iter().find(|r| r.len() != N) {
                    return Err(mismatch(what, N, r.len()));
                }
                Ok(SMatrix::from_fn(|i, j| rows[i][j]))
            }
        }
    }

    /// An `N`-vector: `k` on every axis or the vector itself.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a vector of another length or a matrix.
    pub fn diagonal<const N: usize>(&self, what: &'static str) -> Result<SVector<f64, N>> {
        match self {
            Gain::Scalar(k) => Ok(SVector::repeat(*k)),
            Gain::Vector(v) if v.len() == N => Ok(SVector::from_column_slice(v)),
            Gain::Vector(v) => Err(mismatch(what, N, v.len())),
            Gain::Matrix(rows) => Err(mismatch(what, N, rows.len() * N)),
        }
    }

    /// A value per joint of an `nv`-joint model (entries past `nv` are zero).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a vector of another length or a matrix.
    pub fn per_joint(&self, what: &'static str, nv: usize) -> Result<JointVector> {
        let mut out = JointVector::zeros();
        let n = nv.min(crate::MAX_NV);
        match self {
            Gain::Scalar(k) => out.as_mut_slice()[..n].fill(*k),
            Gain::Vector(v) if v.len() == nv && nv <= crate::MAX_NV => {
                out.as_mut_slice()[..nv].copy_from_slice(v);
            }
            Gain::Vector(v) => return Err(mismatch(what, nv, v.len())),
            Gain::Matrix(rows) => return Err(mismatch(what, nv, rows.len() * nv)),
        }
        Ok(out)
    }

    /// A matrix, row by row.
    #[must_use]
    pub fn of_matrix<const N: usize>(m: &SMatrix<f64, N, N>) -> Gain {
        Gain::Matrix(rows(m))
    }

    /// A vector.
    #[must_use]
    pub fn of_slice(v: &[f64]) -> Gain {
        Gain::Vector(v.to_vec())
    }
}

/// A frame of the model, by index or by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum FrameRef {
    /// The frame's index.
    Index(usize),
    /// The frame's name.
    Name(String),
}

impl FrameRef {
    /// The frame's id in `model`; `None` is the model's end effector.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::UnknownFrame`].
    pub fn resolve(frame: Option<&FrameRef>, model: &Model) -> Result<FrameId> {
        match frame {
            None => Ok(model.ee_frame()),
            Some(FrameRef::Index(i)) => model.frame(FrameId(*i)).map(|_| FrameId(*i)),
            Some(FrameRef::Name(n)) => model.frame_id(n),
        }
    }
}

/// What a law does with a NaN or infinite input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NonFinite {
    /// Command the safe torque (gravity plus joint damping) and flag it.
    #[default]
    SafeTorque,
    /// Return [`Error::NonFinite`].
    Error,
}

/// The safety limits every law ends with ([`SafetyLimits`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Effort bound per joint \[N·m or N\] (one number or one per joint; `+∞`: none);
    /// default: the model's effort limits.
    #[serde(default)]
    pub effort: Option<Gain>,
    /// Torque-rate bound per joint \[N·m/s\]; default: none.
    #[serde(default)]
    pub max_rate: Option<Gain>,
    /// Bound on the Cartesian position error \[m\]; default: none.
    #[serde(default)]
    pub max_position_error: Option<f64>,
    /// Bound on the Cartesian orientation error \[rad\]; default: none.
    #[serde(default)]
    pub max_orientation_error: Option<f64>,
    /// What a NaN or infinite input does: `"safe_torque"` (the default) or `"error"`.
    #[serde(default)]
    pub non_finite: NonFinite,
}

impl Limits {
    /// The limits for `model`.
    ///
    /// # Errors
    /// As [`SafetyLimits`]' constructors.
    pub fn build(&self, model: &Model) -> Result<SafetyLimits> {
        let nv = model.nv();
        let mut s = SafetyLimits::from_model(model);
        if let Some(e) = &self.effort {
            s = s.with_effort(&e.per_joint("effort", nv)?.as_slice()[..nv])?;
        }
        if let Some(r) = &self.max_rate {
            s = s.with_rate_limits(&r.per_joint("max_rate", nv)?.as_slice()[..nv])?;
        }
        if self.max_position_error.is_some() || self.max_orientation_error.is_some() {
            s = s.with_error_clipping(
                self.max_position_error.unwrap_or(f64::INFINITY),
                self.max_orientation_error.unwrap_or(f64::INFINITY),
            )?;
        }
        Ok(s.with_policy(match self.non_finite {
            NonFinite::SafeTorque => NonFinitePolicy::SafeTorque,
            NonFinite::Error => NonFinitePolicy::Error,
        }))
    }

    /// The description of `limits`.
    #[must_use]
    pub fn of(limits: &SafetyLimits) -> Limits {
        let bound = |x: f64| x.is_finite().then_some(x);
        let rate = limits.max_rate();
        Limits {
            effort: Some(Gain::of_slice(limits.effort())),
            max_rate: rate
                .iter()
                .any(|x| x.is_finite())
                .then(|| Gain::of_slice(rate)),
            max_position_error: bound(limits.max_position_error()),
            max_orientation_error: bound(limits.max_orientation_error()),
            non_finite: match limits.policy() {
                NonFinitePolicy::SafeTorque => NonFinite::SafeTorque,
                NonFinitePolicy::Error => NonFinite::Error,
            },
        }
    }
}

/// An energy tank ([`EnergyTank`]) \[J\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Energy at the start \[J\].
    pub initial: f64,
    /// The level the tank never goes below \[J\].
    pub floor: f64,
    /// The level the tank never goes above \[J\].
    pub max: f64,
    /// The guarded terms fade out over this much energy above the floor \[J\]; default 0.
    #[serde(default)]
    pub fade: f64,
}

impl Tank {
    /// The tank, full to `initial`.
    ///
    /// # Errors
    /// As [`EnergyTank::new`].
    pub fn build(&self) -> Result<EnergyTank> {
        EnergyTank::new(self.initial, self.floor, self.max, self.fade).map_err(|e| e.named("tank"))
    }

    /// The description of `tank` (its initial level, not its level now).
    #[must_use]
    pub fn of(tank: &EnergyTank) -> Tank {
        Tank {
            initial: tank.initial(),
            floor: tank.floor(),
            max: tank.max(),
            fade: tank.fade(),
        }
    }
}

/// A named stiffness frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AxesName {
    /// The desired (tip) frame's axes: paper S0's spring.
    Tip,
    /// The base (world) axes.
    Base,
}

/// The axes a Cartesian stiffness is given in: `"tip"`, `"base"`, or a user frame's
/// orientation in the base as a 3 × 3 rotation (or a 4 × 4 pose, whose rotation is used) or
/// a unit quaternion `[x, y, z, w]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Axes {
    /// `"tip"` or `"base"`.
    Named(AxesName),
    /// A unit quaternion `[x, y, z, w]` (`R_BU`).
    Quaternion([f64; 4]),
    /// A rotation `R_BU` (3 × 3), or a pose (4 × 4) whose rotation block is used.
    Matrix(Vec<Vec<f64>>),
}

impl Axes {
    /// The stiffness frame.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a matrix that is neither 3 × 3 nor 4 × 4,
    /// [`Error::InvalidParameter`] for one that is not a rotation (orthonormal to 1e-6,
    /// determinant +1), and a quaternion as [`crate::valid::unit_quaternion`].
    pub fn resolve(&self) -> Result<StiffnessFrame> {
        const WHAT: &str = "stiffness_frame";
        match self {
            Axes::Named(AxesName::Tip) => Ok(StiffnessFrame::Tip),
            Axes::Named(AxesName::Base) => Ok(StiffnessFrame::Base),
            Axes::Quaternion(q) => Ok(StiffnessFrame::User(crate::valid::unit_quaternion(
                WHAT, *q,
            )?)),
            Axes::Matrix(rows) => {
                let n = rows.len();
                if !(n == 3 || n == 4) || rows.iter().any(|r| r.len() != n) {
                    return Err(mismatch(WHAT, 3, n));
                }
                let r = Matrix3::from_fn(|i, j| rows[i][j]);
                crate::error::check_finite(WHAT, r.as_slice())?;
                let orthonormal = (r.transpose() * r - Matrix3::identity()).amax() < 1e-6
                    && r.determinant() > 0.0;
                if !orthonormal {
                    return Err(Error::InvalidParameter {
                        what: WHAT,
                        reason: "must be a rotation matrix (orthonormal, determinant +1)",
                    });
                }
                Ok(StiffnessFrame::User(UnitQuaternion::from_rotation_matrix(
                    &Rotation3::from_matrix_unchecked(r),
                )))
            }
        }
    }

    /// The description of `frame` (a user frame as its quaternion, exact).
    #[must_use]
    pub fn of(frame: StiffnessFrame) -> Axes {
        match frame {
            StiffnessFrame::Tip => Axes::Named(AxesName::Tip),
            StiffnessFrame::Base => Axes::Named(AxesName::Base),
            StiffnessFrame::User(q) => {
                let c = q.coords;
                Axes::Quaternion([c.x, c.y, c.z, c.w])
            }
        }
    }
}

/// A pose: a position and a unit quaternion (what `params()` gives, exact), or a 4 × 4
/// homogeneous transform row by row (its rotation block orthonormal to 1e-6 with determinant
/// +1, its last row `[0, 0, 0, 1]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Pose {
    /// `{"position": [x, y, z], "quaternion": [x, y, z, w]}` \[m\].
    Parts {
        /// Translation \[m\].
        position: [f64; 3],
        /// Rotation, unit quaternion `[x, y, z, w]`.
        quaternion: [f64; 4],
    },
    /// A 4 × 4 homogeneous transform, row by row.
    Matrix(Vec<Vec<f64>>),
}

impl Pose {
    /// The pose.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a matrix of another shape, [`Error::NonFinite`],
    /// [`Error::InvalidParameter`] for a block that is not a rotation or a bad last row, and
    /// the rules of [`crate::valid::check_pose`].
    pub fn resolve(&self, what: &'static str) -> Result<nalgebra::Isometry3<f64>> {
        let pose = match self {
            Pose::Parts {
                position,
                quaternion,
            } => nalgebra::Isometry3::from_parts(
                nalgebra::Translation3::new(position[0], position[1], position[2]),
                crate::valid::unit_quaternion(what, *quaternion)?,
            ),
            Pose::Matrix(rows) => matrix_pose(rows, what)?,
        };
        crate::valid::check_pose(what, &pose)?;
        Ok(pose)
    }

    /// The description of `pose` (exact).
    #[must_use]
    pub fn of(pose: &nalgebra::Isometry3<f64>) -> Pose {
        let t = pose.translation.vector;
        let q = pose.rotation.coords;
        Pose::Parts {
            position: [t.x, t.y, t.z],
            quaternion: [q.x, q.y, q.z, q.w],
        }
    }
}

fn matrix_pose(rows: &[Vec<f64>], what: &'static str) -> Result<nalgebra::Isometry3<f64>> {
    if rows.len() != 4 {
        return Err(mismatch(what, 4, rows.len()));
    }
    if let Some(r) = rows.iter().find(|r| r.len() != 4) {
        return Err(mismatch(what, 4, r.len()));
    }
    let m = nalgebra::Matrix4::from_fn(|i, j| rows[i][j]);
    crate::error::check_finite(what, m.as_slice())?;
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let last = m[(3, 0)].abs() + m[(3, 1)].abs() + m[(3, 2)].abs() + (m[(3, 3)] - 1.0).abs();
    let orthonormal =
        (r.transpose() * r - Matrix3::identity()).amax() <= 1e-6 && r.determinant() > 0.0;
    if !orthonormal || last > 1e-9 {
        return Err(Error::InvalidParameter {
            what,
            reason: "must be a homogeneous transform: orthonormal rotation block with det +1 and last row [0, 0, 0, 1]",
        });
    }
    Ok(nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r)),
    ))
}
