//! Rigid-body algorithms as free functions, Pinocchio style: each takes the immutable
//! [`Model`](crate::Model), the [`Data`](crate::Data) workspace and the joint state as slices
//! of length `nv`, writes into `Data` and returns a view of its result.
//!
//! All computations happen in world coordinates (spatial vectors at the world origin), which
//! makes the composite-inertia and Jacobian algorithms need no frame changes between bodies.
//! Nothing here allocates.

mod coriolis;
mod crba;
mod jacobian;
mod kinematics;
pub(crate) mod linalg;
mod manipulability;
mod momentum;
mod op_space;
mod rnea;
pub(crate) mod spatial_inertia;

pub use coriolis::coriolis_matrix;
pub(crate) use crba::compute_mass_matrix as crba_into_data;
pub use crba::{crba, forward_dynamics};
pub(crate) use jacobian::world_jacobian;
pub use jacobian::{frame_jacobian, frame_jacobian_dot_times_v, ReferenceFrame};
pub(crate) use kinematics::{ensure_kinematics, frame_pose};
pub use kinematics::{forward_kinematics, frame_placement};
pub use manipulability::manipulability;
pub use momentum::generalized_momentum;
pub(crate) use op_space::inverse_task_inertia;
pub use op_space::operational_space_inertia;
pub use rnea::{coriolis, gravity, nonlinear_effects, rnea};
