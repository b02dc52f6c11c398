//! # impedance-core
//!
//! Kinematics, dynamics, spatial springs and impedance control laws for robot arms, written
//! for hard real-time loops: `#![no_std]`, no heap allocation in anything called per control
//! step, `dt` always an explicit argument.
//!
//! * [`spatial`]: skew/vee, SO(3) exp/log, unit-quaternion errors, SE(3) adjoints, twist and
//!   wrench changes of frame and of reference point.
//! * [`spring`]: the co-stiffness spatial spring (Stramigioli / Fasse–Broenink, paper S0) and
//!   the geometrically consistent quaternion spring (Caccavale et al., paper S3).
//! * [`model`]: the immutable [`Model`] (from URDF with feature `urdf`, from a modified-DH
//!   table, or programmatically) and the reusable [`Data`] workspace.
//! * [`algo`]: [`forward_kinematics`], [`frame_jacobian`], [`frame_jacobian_dot_times_v`],
//!   [`gravity`], [`rnea`], [`crba`], [`coriolis`], [`coriolis_matrix`], [`generalized_momentum`],
//!   [`operational_space_inertia`], [`forward_dynamics`].
//!
//! Conventions (see `NOTATION.md`): frames in monogram notation (`X_WE` is the pose of E in W),
//! spatial 6-vectors **linear first** (`[v; ω]`, `[f; τ]`), SI units.
//!
//! ```
//! use impedance_core::{model::ModelBuilder, model::JointKind, Data, gravity};
//! use nalgebra::{Isometry3, Vector3, Matrix3};
//! use impedance_core::model::Inertia;
//!
//! // A 1-DOF pendulum: a 1 kg point mass 0.5 m along x from a revolute joint about y.
//! let mut b = ModelBuilder::new("pendulum");
//! let j = b.add_joint("hinge", None, JointKind::Revolute, Vector3::y(), Isometry3::identity())?;
//! b.set_inertia(j, Inertia::new(1.0, Vector3::new(0.5, 0.0, 0.0), Matrix3::zeros())?)?;
//! let model = b.build()?;
//! let mut data = Data::new(&model);
//! let g = gravity(&model, &mut data, &[0.0])?;
//! // Weight m·g at 0.5 m: |τ| = 1 · 9.81 · 0.5 N·m.
//! assert!((g[0].abs() - 4.905).abs() < 1e-12);
//! # Ok::<(), impedance_core::Error>(())
//! ```
#![no_std]
#![warn(missing_docs)]
#![deny(unsafe_code)]
// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops over several fixed-size arrays in lockstep read like the equations they implement.
#![allow(clippy::needless_range_loop)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "impedance-core needs floating-point functions: enable feature `std` (default) or `libm`."
);

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(any(feature = "std", test))]
extern crate std;

pub mod algo;
#[cfg(feature = "builtin")]
pub mod builtin;
pub mod control;
pub mod error;
mod eval;
pub mod identify;
pub mod math;
pub mod model;
pub mod random;
pub mod spatial;
pub mod spring;
pub mod valid;

mod name;
mod store;

pub use algo::{
    coriolis, coriolis_matrix, crba, forward_dynamics, forward_kinematics, frame_jacobian,
    frame_jacobian_dot_times_v, frame_placement, generalized_momentum, gravity, manipulability,
    operational_space_inertia, rnea, ReferenceFrame,
};
pub use control::TorqueParts;
pub use error::{Error, Result};
pub use model::{Data, FrameId, Model, Payload, PayloadGravity};
pub use name::{Name, NAME_CAPACITY};

/// The workspace README's Rust blocks, compiled and run as doctests (they use feature
/// `builtin`).
#[cfg(all(doctest, feature = "builtin"))]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// This crate's README's Rust block, compiled as a doctest (feature `params`).
#[cfg(all(doctest, feature = "params"))]
#[doc = include_str!("../README.md")]
pub struct CrateReadmeDoctests;

/// The URDF parser our loader uses (feature `urdf`), re-exported so dependants parse with the
/// same version.
#[cfg(feature = "urdf")]
pub use urdf_rs;

/// Largest number of joint degrees of freedom a [`Model`] can hold: 64 with feature `std` (or
/// `max-nv-64`), 32 with `max-nv-32`, otherwise 16 (a `no_std` build picks its capacity; the
/// largest enabled feature wins, so the features stay additive).
///
/// Every joint-space quantity is stored in fixed-capacity arrays of this size and the
/// algorithms loop over the model's run-time `nv` only (see `ARCHITECTURE.md`: one
/// implementation serves compile-time-known arms and URDFs loaded at run time).
#[cfg(feature = "max-nv-64")]
pub const MAX_NV: usize = 64;
/// Largest number of joint degrees of freedom a [`Model`] can hold (feature `max-nv-32`).
#[cfg(all(feature = "max-nv-32", not(feature = "max-nv-64")))]
pub const MAX_NV: usize = 32;
/// Largest number of joint degrees of freedom a [`Model`] can hold (no capacity feature).
#[cfg(not(any(feature = "max-nv-32", feature = "max-nv-64")))]
pub const MAX_NV: usize = 16;

/// Largest number of frames (URDF links and extra frames) a [`Model`] can hold: three per
/// joint of capacity (a body frame, and room for fixed links such as flanges and tools).
pub const MAX_FRAMES: usize = 3 * MAX_NV;

/// A joint-space vector with capacity [`MAX_NV`]; entries past `nv` are zero.
pub type JointVector = nalgebra::SVector<f64, MAX_NV>;

/// A 6 × [`MAX_NV`] Jacobian, linear rows first; algorithms write the first `nv` columns only
/// (the rest stay as made: zero for `Jacobian::zeros()`). [`Model::jacobian_view`] is the
/// 6 × `nv` part, to print or multiply.
pub type Jacobian = nalgebra::SMatrix<f64, 6, MAX_NV>;

/// The model's 6 × `nv` columns of a [`Jacobian`] (a view, no copy).
pub type JacobianView<'a> =
    nalgebra::MatrixView<'a, f64, nalgebra::U6, nalgebra::Dyn, nalgebra::U1, nalgebra::U6>;

/// A [`MAX_NV`] × [`MAX_NV`] joint-space matrix; only the leading `nv × nv` block is used.
pub type JointMatrix = nalgebra::SMatrix<f64, MAX_NV, MAX_NV>;

/// The model's `nv × nv` block of a [`JointMatrix`] (a view, no copy).
pub type JointMatrixView<'a> = nalgebra::MatrixView<
    'a,
    f64,
    nalgebra::Dyn,
    nalgebra::Dyn,
    nalgebra::U1,
    nalgebra::Const<MAX_NV>,
>;

/// Spatial 6-vector, linear part first.
pub type Vector6 = nalgebra::Vector6<f64>;

/// 6 × 6 matrix acting on linear-first spatial vectors.
pub type Matrix6 = nalgebra::Matrix6<f64>;
