//! Spatial math: SO(3), SE(3), adjoints, twists and wrenches.
//!
//! All 6-vectors are **linear first**: a twist is `[v; ω]`, a wrench `[f; τ]`.
//! Poses are nalgebra [`Isometry3<f64>`](nalgebra::Isometry3); `X_AB` is the pose of frame B
//! in frame A, so `X_AC = X_AB * X_BC`.

mod motion;
mod se3;
mod so3;

pub use motion::{Twist, Wrench};
pub use se3::{
    adjoint, adjoint_dual, exp_se3, log_se3, pose_from_parts, rotation_matrix, shift_twist,
    shift_wrench, transform_twist, transform_wrench,
};
pub use so3::{exp_so3, log_so3, quaternion_error, quaternion_from_matrix, skew, skew_part, vee};
