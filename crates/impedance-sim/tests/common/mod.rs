//! Helpers for the simulator tests.
#![allow(dead_code)]

use std::path::PathBuf;

pub const ROBOTS: [&str; 5] = [
    "kinova_gen3.urdf",
    "ur5.urdf",
    "kuka_iiwa14.urdf",
    "franka_panda.urdf",
    "beyhan_3dof.urdf",
];

pub fn urdf(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../urdf")
        .join(name);
    std::fs::read_to_string(p).expect("URDF readable")
}
