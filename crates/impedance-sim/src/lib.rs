//! # impedance-sim
//!
//! Rapier (`rapier3d-f64 = 0.36.1`) scenes for torque-controlled arms built from URDF: torque
//! actuation, soft and rigid contact with force sensing, compliant bases, two arms holding an
//! object, a deterministic runner, MCAP logging and the `impedance` command-line tool.
//!
//! All glam ⇄ nalgebra conversion happens in [`convert`].
#![warn(missing_docs)]
// `!(x > 0.0)` is deliberate: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod cli;
pub mod controller;
pub mod convert;
pub mod env;
pub mod error;
pub mod flange;
pub mod health;
pub mod identify;
pub mod law;
pub mod law_params;
pub mod live;
pub mod log;
pub mod plant;
mod quiet_panic;
pub mod realtime;
pub mod robot;
pub mod robots;
pub mod runner;
pub mod scenarios;
pub mod scene;
pub mod sensors;
mod text;

pub use error::{Result, SimError};
pub use impedance_core as core;
pub use law::{LawController, LoggedLaw};
pub use plant::Backend;
pub use robot::{JointFriction, Mount, RobotOptions, SimRobot};
pub use runner::{
    run, Controller, FnController, Observation, RobotObservation, RunOptions, RunReport,
};
pub use scene::{Scene, SceneConfig, SensorConfig};
