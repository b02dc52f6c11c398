//! Our robot models, embedded (feature `builtin`): the URDFs of this crate's `urdf/` folder
//! (the repository's `urdf/`; sources and licences in `urdf/README.md`), so a program needs no
//! model files and no paths.
//!
//! ```
//! # fn main() -> Result<(), impedance_core::Error> {
//! let gen3 = impedance_core::Model::builtin("kinova_gen3")?;
//! assert_eq!(gen3.nv(), 7);
//! assert!(impedance_core::Model::builtin("nao").is_err());
//! # Ok(())
//! # }
//! ```

use crate::error::{Error, Result};
use crate::model::Model;
use crate::name::Name;

/// `(name, URDF text)` of every built-in robot.
pub const ROBOTS: [(&str, &str); 5] = [
    ("kinova_gen3", include_str!("../urdf/kinova_gen3.urdf")),
    ("ur5", include_str!("../urdf/ur5.urdf")),
    ("kuka_iiwa14", include_str!("../urdf/kuka_iiwa14.urdf")),
    ("franka_panda", include_str!("../urdf/franka_panda.urdf")),
    ("beyhan_3dof", include_str!("../urdf/beyhan_3dof.urdf")),
];

const D: f64 = core::f64::consts::PI / 180.0;

/// A ready pose of each built-in robot \[rad\], inside its joint limits (a simulation's
/// default start; zeros are outside the Panda's joint 4 limits): the Gen3's home of paper S0,
/// UR's and Franka's usual ready poses, and bent arms for the iiwa and the 3-DOF arm.
pub const READY: [(&str, &[f64]); 5] = [
    (
        "kinova_gen3",
        &[
            0.0,
            15.0 * D,
            180.0 * D,
            -130.0 * D,
            0.0,
            55.0 * D,
            90.0 * D,
        ],
    ),
    (
        "ur5",
        &[0.0, -90.0 * D, 90.0 * D, -90.0 * D, -90.0 * D, 0.0],
    ),
    (
        "kuka_iiwa14",
        &[0.0, 30.0 * D, 0.0, -60.0 * D, 0.0, 90.0 * D, 0.0],
    ),
    (
        "franka_panda",
        &[0.0, -45.0 * D, 0.0, -135.0 * D, 0.0, 90.0 * D, 45.0 * D],
    ),
    ("beyhan_3dof", &[0.0, 45.0 * D, -90.0 * D]),
];

/// The ready pose of built-in robot `name` ([`READY`]) \[rad\].
///
/// # Errors
/// [`Error::UnknownRobot`].
pub fn ready_pose(name: &str) -> Result<&'static [f64]> {
    READY
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, q)| *q)
        .ok_or_else(|| Error::UnknownRobot {
            name: Name::truncated(name),
        })
}

/// The names of the built-in robots, in [`ROBOTS`] order.
#[must_use]
pub fn names() -> [&'static str; 5] {
    ROBOTS.map(|(n, _)| n)
}

/// The URDF text of built-in robot `name`.
///
/// # Errors
/// [`Error::UnknownRobot`] (its message lists the valid names).
pub fn urdf(name: &str) -> Result<&'static str> {
    ROBOTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, x)| *x)
        .ok_or_else(|| Error::UnknownRobot {
            name: Name::truncated(name),
        })
}

impl Model {
    /// Built-in robot `name` ([`ROBOTS`]) with its `ee` frame as the end effector.
    ///
    /// # Errors
    /// [`Error::UnknownRobot`].
    pub fn builtin(name: &str) -> Result<Model> {
        Model::from_urdf_str(urdf(name)?, Some("ee"))
    }
}
