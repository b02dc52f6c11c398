//! Our robot models, embedded in the binary (so the CLI and the Python wheel need no files):
//! impedance-core's built-in models (`impedance_core::builtin`).

use crate::error::{Result, SimError};

/// `(name, URDF text)` of every robot in `urdf/`.
pub use impedance_core::builtin::ROBOTS;

/// The URDF text of robot `name`.
///
/// # Errors
/// [`SimError::UnknownRobot`] listing the valid names.
pub fn urdf(name: &str) -> Result<&'static str> {
    impedance_core::builtin::urdf(name).map_err(|_| SimError::UnknownRobot {
        name: name.into(),
        valid: ROBOTS.iter().map(|(n, _)| n.to_string()).collect(),
    })
}

/// The ready pose of robot `name` \[rad\] (inside its joint limits; see
/// `impedance_core::builtin::READY`).
///
/// # Errors
/// [`SimError::UnknownRobot`].
pub fn ready_pose(name: &str) -> Result<&'static [f64]> {
    urdf(name)?;
    impedance_core::builtin::ready_pose(name).map_err(SimError::from)
}
