//! Every simulation of a scenario logged: with an output folder (`--out-dir DIR`), each run
//! writes `DIR/<run id>.mcap` and `DIR/manifest.json` lists them: run id → log file → the
//! run's own parameters → its metrics, then the scenario's parameters and metrics.
//!
//! A scenario names each of its runs (`ScenarioOptions::run_log`) and records what it
//! measured in it (`ScenarioOptions::record_run`); the manifest is written once by the
//! scenario runner, also when a run fails (the manifest then lists the runs that completed and
//! the error), so a folder is never left without one.

use super::ScenarioOptions;
use crate::error::{Result, SimError};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// One run of a scenario, as the manifest lists it.
#[derive(Debug, Clone)]
pub struct RunEntry {
    id: String,
    parameters: Value,
    metrics: Value,
}

/// The runs of one scenario call, shared by its options.
pub type RunBook = Arc<Mutex<Vec<RunEntry>>>;

/// A run id safe as a file name: letters, digits, `-`, `_`, `.`, `=`; anything else becomes `_`.
fn file_stem(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl ScenarioOptions {
    /// Where run `id` logs: `DIR/<id>.mcap` with an output folder; the `--out` file for the
    /// scenario's primary run (`primary`); otherwise nowhere.
    pub(crate) fn run_log(&self, id: &str, primary: bool) -> Option<PathBuf> {
        match &self.out_dir {
            Some(dir) => Some(dir.join(format!("{}.mcap", file_stem(id)))),
            None if primary => self.out.clone(),
            None => None,
        }
    }

    /// Record what run `id` was (`parameters`: what sets it apart from the scenario's) and
    /// what it measured, for the manifest.
    pub(crate) fn record_run(&self, id: &str, parameters: Value, metrics: Value) {
        if let Some(book) = &self.runs {
            if let Ok(mut b) = book.lock() {
                b.push(RunEntry {
                    id: id.to_string(),
                    parameters,
                    metrics,
                });
            }
        }
    }
}

/// Write `dir/manifest.json` (through a temporary file, renamed onto it): the scenario, its
/// parameters, the topics its logs record (`null`: every topic), every recorded run, and its
/// metrics or the error that stopped it.
pub(crate) fn write_manifest(
    dir: &Path,
    scenario: &str,
    parameters: &Value,
    topics: Option<&crate::log::TopicFilter>,
    book: &RunBook,
    outcome: std::result::Result<&Value, &SimError>,
) -> Result<()> {
    let runs: Vec<Value> = book
        .lock()
        .map(|b| {
            b.iter()
                .map(|r| {
                    json!({
                        "id": r.id,
                        "log": format!("{}.mcap", file_stem(&r.id)),
                        "parameters": r.parameters,
                        "metrics": r.metrics,
                    })
                })
                .collect()
        })
        .unwrap_or_default();
    let (metrics, error) = match outcome {
        Ok(m) => (m.clone(), Value::Null),
        Err(e) => (Value::Null, json!(e.to_string())),
    };
    let manifest = json!({
        "scenario": scenario,
        "parameters": parameters,
        "topics": topics.map(crate::log::TopicFilter::names),
        "runs": runs,
        "metrics": metrics,
        "error": error,
    });
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| SimError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    crate::log::replace_file(&dir.join("manifest.json"), (text + "\n").as_bytes())
}

/// Create the output folder (and its parents) if it is missing; an empty path is refused
/// (it would mean the current directory, which nobody asks for by giving nothing).
pub(crate) fn prepare_dir(dir: &Path) -> Result<()> {
    if dir.as_os_str().is_empty() {
        return Err(crate::error::config(
            "the output directory is empty: give a directory (`.` for the current one)",
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| SimError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })
}

/// Add the keys of `extra` (an object) to `out` (an object).
pub(crate) fn merge(out: &mut Value, extra: Value) {
    if let (Some(o), Value::Object(e)) = (out.as_object_mut(), extra) {
        o.extend(e);
    }
}
