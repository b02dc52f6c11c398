//! The papers' experiments as runnable scenarios (`impedance run NAME`).
//!
//! Each scenario is a [`Scenario`] object in [`registry`]: its parameters are one typed struct
//! (serde, with a JSON schema) whose defaults are its paper's values (documented in
//! `EXPERIMENTS.md`) and whose field docs carry the units; `describe` is generated from it. It
//! runs one or more simulations and returns a metrics object whose keys are stable.
//! `--set key=value` overrides a parameter ([`params::parse`], the one place that parses
//! them); unknown keys and bad values are errors that list what is valid.

pub mod batch;
mod beyhan_wall;
mod compliant_base;
mod dual_arm;
mod figure_eight;
mod frf_mass;
pub mod gain_guidance;
mod hybrid_press;
pub mod kinova_wall;
mod one_dof;
pub mod params;
pub mod runs;
pub(crate) mod setup;
pub mod signals;
pub mod sweep;
mod ur5_tracking;
mod wrist_admittance;

pub use params::{ParamDoc, ScenarioParams};
pub use runs::{RunBook, RunEntry};

use crate::error::{Result, SimError};
use crate::runner::RunOptions;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A scenario: what it reproduces, its typed parameters and how it runs.
pub trait Scenario: Sync {
    /// Name on the command line.
    fn name(&self) -> &'static str;
    /// Which paper it reproduces.
    fn paper(&self) -> &'static str;
    /// One line.
    fn summary(&self) -> &'static str;
    /// Default simulated duration of each run \[s\].
    fn duration(&self) -> f64;
    /// Its parameters, defaults and help, generated from the parameter struct.
    fn params(&self) -> Vec<ParamDoc>;
    /// Its named parameter sets (`--variant NAME`), e.g. closer to a paper's set-up.
    fn variants(&self) -> &'static [Variant];
    /// The backends it runs on, its default (the fastest) first.
    fn backends(&self) -> &'static [crate::plant::Backend];
    /// Run with the `--set` overrides `sets`; returns the metrics object.
    ///
    /// # Errors
    /// Unknown keys, bad values, simulation errors.
    fn run(
        &self,
        sets: &[(String, String)],
        options: &ScenarioOptions,
    ) -> Result<serde_json::Value>;
}

/// A named parameter set of a scenario: `--set` overrides applied before the user's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Name (`--variant NAME`).
    pub name: &'static str,
    /// What it is for, in one line.
    pub summary: &'static str,
    /// Its overrides, as `--set key=value` would give them.
    pub sets: &'static [(&'static str, &'static str)],
}

/// A scenario whose parameters are the struct `P`.
pub(crate) struct Spec<P> {
    pub name: &'static str,
    pub paper: &'static str,
    pub summary: &'static str,
    pub duration: f64,
    pub variants: &'static [Variant],
    /// The backends it runs on, the default first.
    pub backends: &'static [crate::plant::Backend],
    pub run: fn(&P, &ScenarioOptions) -> Result<serde_json::Value>,
}

impl<P: ScenarioParams> Scenario for Spec<P> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn paper(&self) -> &'static str {
        self.paper
    }
    fn summary(&self) -> &'static str {
        self.summary
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn params(&self) -> Vec<ParamDoc> {
        params::describe::<P>()
    }
    fn variants(&self) -> &'static [Variant] {
        self.variants
    }
    fn backends(&self) -> &'static [crate::plant::Backend] {
        self.backends
    }
    fn run(
        &self,
        sets: &[(String, String)],
        options: &ScenarioOptions,
    ) -> Result<serde_json::Value> {
        let mut all: Vec<(String, String)> = Vec::new();
        if let Some(name) = &options.variant {
            let v = self
                .variants
                .iter()
                .find(|v| v.name == name)
                .ok_or_else(|| SimError::InvalidValue {
                    key: "--variant".into(),
                    value: name.clone(),
                    reason: format!(
                        "a variant of {} ({})",
                        self.name,
                        if self.variants.is_empty() {
                            "it has none".to_string()
                        } else {
                            self.variants
                                .iter()
                                .map(|v| v.name)
                                .collect::<Vec<_>>()
                                .join(", ")
                        }
                    ),
                })?;
            all.extend(v.sets.iter().map(|(k, x)| (k.to_string(), x.to_string())));
        }
        all.extend(sets.iter().cloned());
        let p = params::parse::<P>(&all)?;
        let backend = options.backend.unwrap_or(self.backends[0]);
        if !self.backends.contains(&backend) {
            return Err(SimError::InvalidValue {
                key: "--backend".into(),
                value: backend.name().into(),
                reason: format!(
                    "a backend {} runs on ({})",
                    self.name,
                    self.backends
                        .iter()
                        .map(|b| b.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
        let runs = match (&options.out, &options.out_dir) {
            (Some(_), Some(_)) => {
                return Err(crate::error::config(
                    "give one of `--out FILE.mcap` (the primary run) and `--out-dir DIR` (every run), not both",
                ))
            }
            (_, Some(dir)) => {
                runs::prepare_dir(dir)?;
                Some(RunBook::default())
            }
            _ => None,
        };
        // One stop flag for every run of the scenario, so a poll that fires in one run stops
        // the rest; an interrupted scenario is an error, not metrics of a partial run.
        let stop = options.stop.clone().unwrap_or_default();
        let tally = crate::health::HealthTally::default();
        let options = ScenarioOptions {
            stop: Some(stop.clone()),
            health: Some(tally.clone()),
            runs: runs.clone(),
            backend: Some(backend),
            ..options.clone()
        };
        let result = (self.run)(&p, &options);
        // A stopped scenario is an interruption, whatever its runs returned.
        let result = if stop.load(std::sync::atomic::Ordering::SeqCst) {
            Err(SimError::Interrupted {
                log: options.out.clone().or_else(|| options.out_dir.clone()),
            })
        } else {
            result.map(|mut metrics| {
                // Every scenario's metrics end with the health of all its runs and its warnings.
                let health = tally.lock().map(|h| *h).unwrap_or_default();
                if let Some(m) = metrics.as_object_mut() {
                    m.insert("variant".into(), serde_json::json!(options.variant));
                    m.insert("backend".into(), serde_json::json!(backend.name()));
                    m.insert("health".into(), health.to_json());
                    m.insert("warnings".into(), serde_json::json!(health.warnings()));
                }
                metrics
            })
        };
        if let (Some(dir), Some(book)) = (&options.out_dir, &runs) {
            runs::write_manifest(
                dir,
                self.name,
                &params::to_json(&p),
                options.topics.as_ref(),
                book,
                result.as_ref(),
            )?;
        }
        result
    }
}

/// Options common to every scenario run.
#[derive(Debug, Clone, Default)]
pub struct ScenarioOptions {
    /// MCAP log of the scenario's primary run.
    pub out: Option<PathBuf>,
    /// Folder for the logs of every run (`<run id>.mcap`) and `manifest.json` (see
    /// [`runs`]); exclusive with `out`.
    pub out_dir: Option<PathBuf>,
    /// Where the runs are recorded for the manifest (set by the scenario runner).
    pub runs: Option<RunBook>,
    /// A named parameter set of the scenario ([`Scenario::variants`]) to start from.
    pub variant: Option<String>,
    /// Override the duration of each run \[s\].
    pub duration: Option<f64>,
    /// Seed of the random sources (disturbances, noise).
    pub seed: Option<u64>,
    /// Show progress on stderr.
    pub progress: bool,
    /// Stop flag (Ctrl-C).
    pub stop: Option<Arc<AtomicBool>>,
    /// Called about every 50 ms of wall time; `true` stops the scenario (see [`crate::runner::Poll`]).
    pub poll: Option<crate::runner::Poll>,
    /// Where the runs add their health (set by the scenario; see [`crate::health`]).
    pub health: Option<crate::health::HealthTally>,
    /// Append the commanded torques of every run here, run after run (see
    /// [`RunOptions::record_torques`]; `kinova-wall` and `ur5-tracking` do one run).
    pub record_torques: Option<crate::runner::TorqueRecord>,
    /// Serve every run live (real-time paced) to Foxglove (see [`crate::live`]).
    pub live: Option<crate::live::LiveServer>,
    /// Log only these topics and those below them (default: every topic).
    pub topics: Option<crate::log::TopicFilter>,
    /// Integrate the arms with this backend (`--backend`; default: the scenario's fastest,
    /// [`Scenario::backends`]' first).
    pub backend: Option<crate::plant::Backend>,
}

impl ScenarioOptions {
    /// Run options for one simulation of `duration` \[s\], logging to `log` if given.
    pub(crate) fn run_options(&self, duration: f64, log: Option<PathBuf>) -> RunOptions {
        RunOptions {
            duration: self.duration.unwrap_or(duration),
            log,
            progress: self.progress,
            stop: self.stop.clone(),
            poll: self.poll.clone(),
            health: self.health.clone(),
            record_torques: self.record_torques.clone(),
            live: self.live.clone(),
            topics: self.topics.clone(),
            backend: self.backend,
            ..RunOptions::default()
        }
    }
}

/// Every scenario, in the order `list` shows them.
#[must_use]
pub fn registry() -> [&'static dyn Scenario; 10] {
    [
        &one_dof::SCENARIO,
        &kinova_wall::SCENARIO,
        &ur5_tracking::SCENARIO,
        &beyhan_wall::SCENARIO,
        &dual_arm::SCENARIO,
        &compliant_base::SCENARIO,
        &frf_mass::SCENARIO,
        &figure_eight::SCENARIO,
        &hybrid_press::SCENARIO,
        &wrist_admittance::SCENARIO,
    ]
}

/// Look a scenario up by name.
///
/// # Errors
/// [`SimError::UnknownScenario`] listing the valid names.
pub fn find(name: &str) -> Result<&'static dyn Scenario> {
    registry()
        .into_iter()
        .find(|s| s.name() == name)
        .ok_or_else(|| SimError::UnknownScenario {
            name: name.into(),
            valid: registry().iter().map(|s| s.name().to_string()).collect(),
        })
}

/// A scenario's description as JSON (`impedance describe NAME --json`, Python's
/// `describe`): `name`, `paper`, `summary`, `duration` \[s\], `params` (each `key`, `default`,
/// `help`) and `variants` (each `name`, `summary`, `params`: its `--set` overrides).
#[must_use]
pub fn description(s: &dyn Scenario) -> serde_json::Value {
    let params: Vec<_> = s
        .params()
        .into_iter()
        .map(|p| serde_json::json!({"key": p.key, "default": p.default, "help": p.help}))
        .collect();
    let variants: Vec<_> = s
        .variants()
        .iter()
        .map(|v| {
            let sets: serde_json::Map<String, serde_json::Value> = v
                .sets
                .iter()
                .map(|(k, x)| ((*k).to_string(), (*x).into()))
                .collect();
            serde_json::json!({"name": v.name, "summary": v.summary, "params": sets})
        })
        .collect();
    serde_json::json!({
        "name": s.name(), "paper": s.paper(), "summary": s.summary(),
        "duration": s.duration(), "params": params, "variants": variants,
        "backends": s.backends().iter().map(|b| b.name()).collect::<Vec<_>>(),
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
    find(name)?.run(sets, options)
}
