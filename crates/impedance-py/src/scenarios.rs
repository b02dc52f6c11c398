//! The papers' scenarios from Python: list, describe, the CLI, runs, sweeps, and MCAP logs.

use crate::errors::{parameter, IntoPy};
use crate::interrupt::Watch;
use impedance_sim::scenarios::{self, ScenarioOptions};
use pyo3::prelude::*;
use std::path::PathBuf;

/// Names of the papers' scenarios.
#[pyfunction]
pub fn scenarios_list() -> Vec<String> {
    scenarios::registry()
        .iter()
        .map(|s| s.name().to_string())
        .collect()
}

/// A scenario's description: `name`, `paper`, `summary`, `duration` and `params` (a list of
/// `{key, default, help}`, generated from the scenario's parameter struct), `variants`
/// (each `name`, `summary`, `params`: its overrides) and `backends` (the engines it runs on,
/// its default first: `physics=`) — `impedance describe NAME --json`.
#[pyfunction]
pub fn describe<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let s = scenarios::find(name).py()?;
    let text = scenarios::description(s).to_string();
    py.import("json")?.call_method1("loads", (text,))
}

/// Gain guidance for a scenario's Cartesian impedance (`impedance check-gains`): per axis the
/// law's mass, damping and stiffness at the start pose and the stiffness the loop rate allows
/// at that damping, with the sampled check's verdict. `params`: `(key, value)` pairs as
/// `--set` takes them.
#[pyfunction]
pub fn gain_guidance<'py>(
    py: Python<'py>,
    name: &str,
    params: Vec<(String, String)>,
) -> PyResult<Bound<'py, PyAny>> {
    let v = scenarios::gain_guidance::guidance(name, &params).py()?;
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

/// The `impedance` command line (the same code as the Rust binary): `argv` without the program
/// name; writes to the process's standard output and error; returns the exit code (0 success,
/// 1 run failure, 2 usage error). Ctrl-C stops a running scenario (the log is finalised).
#[pyfunction]
pub fn cli(py: Python<'_>, argv: Vec<String>) -> PyResult<u8> {
    use std::io::IsTerminal;
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let watch = Watch::default();
    let poll = watch.poll();
    let code = py.detach(move || {
        let (mut out, mut err) = (std::io::stdout(), std::io::stderr());
        let progress = err.is_terminal();
        let mut io = impedance_sim::cli::Io {
            out: &mut out,
            err: &mut err,
            stop,
            poll: Some(poll),
            progress,
        };
        impedance_franka::cli::main(&argv, &mut io)
    });
    watch.finish(Ok(code))
}

/// Run scenario `name` with parameter overrides `params` (values as the CLI's `--set` takes
/// them), from its named parameter set `variant` if given; logs the primary run to `out` or
/// every run to the folder `out_dir` (with `manifest.json`), only the topics `topics` and those
/// below them if given; `physics` the engine that integrates the arms (`"core"`, `"rapier"`;
/// `None`: the scenario's default, the metrics' `backend`); returns the metrics as JSON text.
/// The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (name, params, *, out=None, out_dir=None, variant=None, duration=None, seed=None, topics=None, physics=None))]
#[allow(clippy::too_many_arguments)]
pub fn run_scenario(
    py: Python<'_>,
    name: &str,
    params: Vec<(String, String)>,
    out: Option<PathBuf>,
    out_dir: Option<PathBuf>,
    variant: Option<String>,
    duration: Option<f64>,
    #[pyo3(from_py_with = crate::args::optional_count)] seed: Option<u64>,
    topics: Option<Vec<String>>,
    physics: Option<&str>,
) -> PyResult<String> {
    let backend = physics_of(physics)?;
    let topics = topics
        .map(|t| impedance_sim::log::TopicFilter::new(&t))
        .transpose()
        .py()?;
    if let Some(d) = duration {
        if !(d > 0.0 && d.is_finite()) {
            return Err(parameter("`duration` must be positive [s]"));
        }
    }
    let watch = Watch::default();
    let options = ScenarioOptions {
        out,
        out_dir,
        variant,
        duration,
        seed,
        topics,
        poll: Some(watch.poll()),
        backend,
        ..ScenarioOptions::default()
    };
    let name = name.to_string();
    let metrics = py.detach(move || scenarios::run(&name, &params, &options));
    Ok(watch.finish(metrics.py())?.to_string())
}

/// Topics in the order they first appear, each `(topic, log times [s], its messages as one
/// JSON array)`, and the note on a truncated file.
type LogRead = (Vec<(String, Vec<f64>, String)>, Option<String>);

/// The messages of an MCAP log written by the simulator, grouped by topic, and `None` or, for
/// a truncated file (a killed run), a note on what was recovered. One JSON array per topic
/// lets Python decode a topic in one call, and only the topics it looks up.
#[pyfunction]
pub fn read_log(py: Python<'_>, path: PathBuf) -> PyResult<LogRead> {
    let contents = py.detach(|| impedance_sim::log::read_log(&path)).py()?;
    let note = contents.recovery_note();
    Ok((py.detach(move || by_topic(contents.messages)), note))
}

fn by_topic(messages: Vec<impedance_sim::log::LoggedMessage>) -> Vec<(String, Vec<f64>, String)> {
    let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut topics: Vec<(String, Vec<f64>, String)> = Vec::new();
    for m in messages {
        let k = *index.entry(m.topic).or_insert_with_key(|topic| {
            topics.push((topic.clone(), Vec::new(), String::from("[")));
            topics.len() - 1
        });
        let (_, times, text) = &mut topics[k];
        if !times.is_empty() {
            text.push(',');
        }
        times.push(m.time);
        text.push_str(&m.data.to_string());
    }
    for (_, _, text) in &mut topics {
        text.push(']');
    }
    topics
}

/// A sweep's or batch's `topics` (only with a `log_dir`).
fn log_topics(
    topics: Option<Vec<String>>,
    logged: bool,
) -> PyResult<Option<impedance_sim::log::TopicFilter>> {
    match topics {
        Some(_) if !logged => Err(crate::errors::parameter(
            "`topics` chooses what `log_dir` logs: give `log_dir` too",
        )),
        Some(t) => impedance_sim::log::TopicFilter::new(&t).map(Some).py(),
        None => Ok(None),
    }
}

/// A sweep's axes: `(key, values)` each, values as `--set` text; or `(key, [spec])` with
/// `spec` = `"start:stop:step"` (see `impedance sweep --help`).
type Axes = Vec<(String, Vec<String>)>;

/// One run's outcome across the boundary: (metrics as JSON text, status, error message).
type RunOutcome = (Option<String>, Option<String>, Option<String>);

fn grid_of(axes: Axes) -> PyResult<impedance_sim::scenarios::batch::Grid> {
    use impedance_sim::scenarios::batch::{Axis, Grid};
    let mut parsed = Vec::new();
    for (key, values) in axes {
        parsed.push(match values.as_slice() {
            [spec] if spec.contains(':') => Axis::parse(&format!("{key}={spec}")).py()?,
            _ => Axis { key, values },
        });
    }
    Grid::from_axes(parsed).py()
}

/// `physics`: the engine that integrates the arms (`"core"`, `"rapier"`; `None`: the
/// scenario's default), as `ParameterError` when it is neither.
pub(crate) fn physics_of(physics: Option<&str>) -> PyResult<Option<impedance_sim::Backend>> {
    physics
        .map(|p| {
            impedance_sim::Backend::parse(p).map_err(|_| {
                parameter(format!(
                    "`physics` must be \"core\" or \"rapier\", got {p:?}"
                ))
            })
        })
        .transpose()
}

fn check_duration(duration: Option<f64>) -> PyResult<()> {
    match duration {
        Some(d) if !(d > 0.0 && d.is_finite()) => Err(parameter("`duration` must be positive [s]")),
        _ => Ok(()),
    }
}

/// Run `runs` of scenario `name` on the Rust pool in a thread of its own while this (the
/// calling) thread waits with the GIL released and checks Python's signals every 50 ms, as
/// only it can; Ctrl-C stops the runs in flight and raises `KeyboardInterrupt`.
fn wait_for_batch(
    py: Python<'_>,
    name: &str,
    runs: Vec<impedance_sim::scenarios::batch::BatchRun>,
    mut options: impedance_sim::scenarios::batch::BatchOptions,
) -> PyResult<Vec<impedance_sim::Result<serde_json::Value>>> {
    use std::sync::atomic::{AtomicBool, Ordering};
    scenarios::find(name).py()?;
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    options.stop = Some(stop.clone());
    let name = name.to_string();
    let worker = std::thread::spawn(move || {
        impedance_sim::scenarios::batch::run_batch(&name, &runs, &options)
    });
    loop {
        py.detach(|| {
            let until = std::time::Instant::now() + std::time::Duration::from_millis(50);
            while !worker.is_finished() && std::time::Instant::now() < until {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
        });
        if let Err(e) = py.check_signals() {
            stop.store(true, Ordering::SeqCst);
            let _ = py.detach(|| worker.join());
            return Err(e);
        }
        if worker.is_finished() {
            break;
        }
    }
    worker
        .join()
        .map_err(|_| parameter("a sweep worker panicked"))?
        .py()
}

fn progress_bar() -> impedance_sim::scenarios::batch::Progress {
    let started = std::time::Instant::now();
    std::sync::Arc::new(move |done: usize, total: usize| {
        let rate = done as f64 / started.elapsed().as_secs_f64().max(1e-9);
        eprint!(
            "\r  {done}/{total} runs  {rate:.1} runs/s  ETA {:.0} s   {}",
            (total - done) as f64 / rate.max(1e-9),
            if done == total { "\n" } else { "" }
        );
    })
}

fn table_text(
    table: &impedance_sim::scenarios::sweep::SweepTable,
) -> PyResult<(Vec<String>, String)> {
    let rows = serde_json::to_string(&table.rows).map_err(|e| parameter(e.to_string()))?;
    Ok((table.columns.clone(), rows))
}

/// Run every combination of `axes` of scenario `name` on `jobs` threads (0: every core), each
/// with `seed` and the fixed `params`; returns the table as `(columns, rows as JSON text)`.
/// The GIL is released while it runs; Ctrl-C stops the runs in flight and raises
/// `KeyboardInterrupt`. A failing run is a row (`status`, `error`), never an exception.
/// `log_dir` logs each run (`topics`: only those topics and those below them); `physics`
/// runs every run on that engine (`"core"`, `"rapier"`; `None`: the scenario's default).
#[pyfunction]
#[pyo3(signature = (name, axes, *, params=Vec::new(), jobs=0, seed=None, duration=None, variant=None, log_dir=None, topics=None, progress=false, physics=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    name: &str,
    axes: Axes,
    params: Vec<(String, String)>,
    #[pyo3(from_py_with = crate::args::size)] jobs: usize,
    #[pyo3(from_py_with = crate::args::optional_count)] seed: Option<u64>,
    duration: Option<f64>,
    variant: Option<String>,
    log_dir: Option<PathBuf>,
    topics: Option<Vec<String>>,
    #[pyo3(from_py_with = crate::args::flag)] progress: bool,
    physics: Option<&str>,
) -> PyResult<(Vec<String>, String)> {
    use impedance_sim::scenarios::batch::BatchOptions;
    check_duration(duration)?;
    scenarios::find(name).py()?;
    let grid = grid_of(axes)?;
    let runs = grid.runs_with(&params, seed).py()?;
    let options = BatchOptions {
        jobs,
        topics: log_topics(topics, log_dir.is_some())?,
        out_dir: log_dir,
        variant,
        duration,
        progress: progress.then(progress_bar),
        backend: physics_of(physics)?,
        ..BatchOptions::default()
    };
    let results = wait_for_batch(py, name, runs, options)?;
    table_text(&impedance_sim::scenarios::sweep::SweepTable::new(
        &grid, &results,
    ))
}

/// Every run's parameters of the grid `axes` (the first axis slowest), each after the fixed
/// `params`: what `batch` takes, for splitting a sweep into chunks.
#[pyfunction]
#[pyo3(signature = (axes, *, params=Vec::new()))]
pub fn sweep_points(
    axes: Axes,
    params: Vec<(String, String)>,
) -> PyResult<Vec<Vec<(String, String)>>> {
    grid_of(axes)?.points_with(&params).py()
}

/// Run `runs` (parameter lists) of scenario `name` on `jobs` threads, each with `seed`;
/// returns per run `(metrics JSON, None, None)` or `(None, status, error)`. Logs, with
/// `log_dir` (`topics`: only those and those below them), are named from `first_index` on.
/// One chunk of a distributed sweep; `physics` as `sweep`'s.
#[pyfunction]
#[pyo3(signature = (name, runs, *, jobs=0, seed=None, duration=None, variant=None, log_dir=None, topics=None, first_index=0, physics=None))]
#[allow(clippy::too_many_arguments)]
pub fn batch(
    py: Python<'_>,
    name: &str,
    runs: Vec<Vec<(String, String)>>,
    #[pyo3(from_py_with = crate::args::size)] jobs: usize,
    #[pyo3(from_py_with = crate::args::optional_count)] seed: Option<u64>,
    duration: Option<f64>,
    variant: Option<String>,
    log_dir: Option<PathBuf>,
    topics: Option<Vec<String>>,
    #[pyo3(from_py_with = crate::args::size)] first_index: usize,
    physics: Option<&str>,
) -> PyResult<Vec<RunOutcome>> {
    use impedance_sim::scenarios::batch::{BatchOptions, BatchRun};
    check_duration(duration)?;
    let runs = runs
        .into_iter()
        .map(|parameters| BatchRun { parameters, seed })
        .collect();
    let options = BatchOptions {
        jobs,
        topics: log_topics(topics, log_dir.is_some())?,
        out_dir: log_dir,
        variant,
        duration,
        first_index,
        backend: physics_of(physics)?,
        ..BatchOptions::default()
    };
    let results = wait_for_batch(py, name, runs, options)?;
    Ok(results
        .iter()
        .map(|r| match impedance_sim::scenarios::sweep::outcome(r) {
            Ok(v) => (Some(v.to_string()), None, None),
            Err((status, message)) => (None, Some(status), Some(message)),
        })
        .collect())
}

/// The table of the grid `axes` from its runs' `outcomes` (as `batch` returns them, in grid
/// order): `(columns, rows as JSON text)`.
#[pyfunction]
pub fn sweep_table(axes: Axes, outcomes: Vec<RunOutcome>) -> PyResult<(Vec<String>, String)> {
    let grid = grid_of(axes)?;
    if outcomes.len() != grid.len() {
        return Err(parameter(format!(
            "{} outcomes for a grid of {} runs",
            outcomes.len(),
            grid.len()
        )));
    }
    let mut parsed = Vec::with_capacity(outcomes.len());
    for (metrics, status, error) in outcomes {
        parsed.push(match metrics {
            Some(text) => Ok(serde_json::from_str(&text).map_err(|e| parameter(e.to_string()))?),
            None => Err((
                status.unwrap_or_else(|| "failed".into()),
                error.unwrap_or_default(),
            )),
        });
    }
    table_text(&impedance_sim::scenarios::sweep::SweepTable::from_outcomes(
        &grid, &parsed,
    ))
}
