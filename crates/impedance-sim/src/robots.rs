//! Our robot models, embedded in the binary (so the CLI and the Python wheel need no files).

use crate::error::{Result, SimError};

/// `(name, URDF text)` of every robot in `urdf/`.
pub const ROBOTS: [(&str, &str); 5] = [
    (
        "kinova_gen3",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../urdf/kinova_gen3.urdf"
        )),
    ),
    (
        "ur5",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../urdf/ur5.urdf")),
    ),
    (
        "kuka_iiwa14",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../urdf/kuka_iiwa14.urdf"
        )),
    ),
    (
        "franka_panda",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../urdf/franka_panda.urdf"
        )),
    ),
    (
        "beyhan_3dof",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../urdf/beyhan_3dof.urdf"
        )),
    ),
];

/// The URDF text of robot `name`.
///
/// # Errors
/// [`SimError::UnknownRobot`] listing the valid names.
pub fn urdf(name: &str) -> Result<&'static str> {
    ROBOTS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, x)| *x)
        .ok_or_else(|| SimError::UnknownRobot {
            name: name.into(),
            valid: ROBOTS.iter().map(|(n, _)| n.to_string()).collect(),
        })
}
