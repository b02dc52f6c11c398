//! The papers' experiments as runnable scenarios (`impedance run NAME`).
//!
//! Each scenario declares its parameters (with defaults taken from its paper, documented in
//! `EXPERIMENTS.md`), runs one or more simulations and returns a metrics object whose keys are
//! stable. `--set key=value` overrides a parameter; unknown keys and bad values are errors that
//! list what is valid.

mod beyhan_wall;
mod compliant_base;
mod dual_arm;
mod frf_mass;
mod kinova_wall;
mod one_dof;
mod params;
pub(crate) mod setup;
pub mod signals;
mod ur5_tracking;

pub use params::{Param, Params};

use crate::error::{Result, SimError};
use crate::runner::RunOptions;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A scenario's description.
#[derive(Debug, Clone, Copy)]
pub struct ScenarioInfo {
    /// Name on the command line.
    pub name: &'static str,
    /// Which paper it reproduces.
    pub paper: &'static str,
    /// One line.
    pub summary: &'static str,
    /// Parameters and their defaults.
    pub params: &'static [Param],
    /// Default simulated duration of each run \[s\].
    pub duration: f64,
}

/// Options common to every scenario run.
#[derive(Debug, Clone, Default)]
pub struct ScenarioOptions {
    /// MCAP log of the scenario's primary run.
    pub out: Option<PathBuf>,
    /// Override the duration of each run \[s\].
    pub duration: Option<f64>,
    /// Seed of the random sources (disturbances, noise).
    pub seed: Option<u64>,
    /// Show progress on stderr.
    pub progress: bool,
    /// Stop flag (Ctrl-C).
    pub stop: Option<Arc<AtomicBool>>,
}

impl ScenarioOptions {
    /// Run options for one simulation of `duration` \[s\], logging to `log` if given.
    pub(crate) fn run_options(&self, duration: f64, log: Option<PathBuf>) -> RunOptions {
        RunOptions {
            duration: self.duration.unwrap_or(duration),
            log,
            progress: self.progress,
            stop: self.stop.clone(),
            ..RunOptions::default()
        }
    }
}

type Runner = fn(&Params, &ScenarioOptions) -> Result<serde_json::Value>;

fn registry() -> Vec<(ScenarioInfo, Runner)> {
    vec![
        (one_dof::INFO, one_dof::run as Runner),
        (kinova_wall::INFO, kinova_wall::run as Runner),
        (ur5_tracking::INFO, ur5_tracking::run as Runner),
        (beyhan_wall::INFO, beyhan_wall::run as Runner),
        (dual_arm::INFO, dual_arm::run as Runner),
        (compliant_base::INFO, compliant_base::run as Runner),
        (frf_mass::INFO, frf_mass::run as Runner),
    ]
}

/// Every scenario.
#[must_use]
pub fn list() -> Vec<ScenarioInfo> {
    registry().into_iter().map(|(i, _)| i).collect()
}

/// Look a scenario up by name.
///
/// # Errors
/// [`SimError::UnknownScenario`] listing the valid names.
pub fn info(name: &str) -> Result<ScenarioInfo> {
    registry()
        .into_iter()
        .map(|(i, _)| i)
        .find(|i| i.name == name)
        .ok_or_else(|| SimError::UnknownScenario {
            name: name.into(),
            valid: list().iter().map(|i| i.name.to_string()).collect(),
        })
}

/// Run scenario `name` with `--set` overrides `sets`; returns its metrics object.
///
/// # Errors
/// Unknown scenario, keys or values; simulation errors (divergence, …).
pub fn run(
    name: &str,
    sets: &[(String, String)],
    options: &ScenarioOptions,
) -> Result<serde_json::Value> {
    let (info, runner) = registry()
        .into_iter()
        .find(|(i, _)| i.name == name)
        .ok_or_else(|| SimError::UnknownScenario {
            name: name.into(),
            valid: list().iter().map(|i| i.name.to_string()).collect(),
        })?;
    let params = Params::new(info.params, sets)?;
    runner(&params, options)
}
