//! Many runs of one scenario over a pool of threads, and the grids a sweep varies.
//!
//! [`run_batch`] runs each [`BatchRun`] (a parameter set and a seed) as [`super::run`] would,
//! on `jobs` threads; every run is deterministic from its parameters and seed, so the results
//! are those of the same runs one after another, in the order given, whatever the number of
//! threads. A run that fails (an invalid value, a divergence) is its row's error, never the
//! batch's. Metrics only by default; `out_dir` logs each run (`DIR/run-<index>.mcap`). A stop
//! (Ctrl-C, or a poll that returns true) ends the runs in flight, starts no more, and leaves
//! [`SimError::Interrupted`] in the rows not completed.
//!
//! [`Grid`] parses a sweep's axes (`k_t=50:500:10`, `joint_damping=1,2,5`) into their
//! Cartesian product.

use super::ScenarioOptions;
use crate::error::{Result, SimError};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// One run of a batch: `--set` pairs and an optional seed.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchRun {
    /// Parameter overrides, as `--set key=value` takes them.
    pub parameters: Vec<(String, String)>,
    /// Seed of the random sources (`None`: the scenario's default).
    pub seed: Option<u64>,
}

/// Called after each completed run with (runs done, runs in all).
pub type Progress = Arc<dyn Fn(usize, usize) + Send + Sync>;

/// Options of [`run_batch`].
#[derive(Clone, Default)]
pub struct BatchOptions {
    /// Threads (0: every core the machine reports).
    pub jobs: usize,
    /// Log each run here as `run-<index>.mcap` (`None`: metrics only).
    pub out_dir: Option<PathBuf>,
    /// With `out_dir`: log only these topics and those below them (default: every topic).
    pub topics: Option<crate::log::TopicFilter>,
    /// A named parameter set every run starts from.
    pub variant: Option<String>,
    /// Override each run's duration \[s\].
    pub duration: Option<f64>,
    /// Set to stop the batch (Ctrl-C).
    pub stop: Option<Arc<AtomicBool>>,
    /// Checked about every 50 ms by each running simulation; `true` stops the batch.
    pub poll: Option<crate::runner::Poll>,
    /// Told after every completed run.
    pub progress: Option<Progress>,
    /// Index of the first run, for the log names (a chunk of a larger sweep).
    pub first_index: usize,
    /// Every run on this backend (default: the scenario's).
    pub backend: Option<crate::plant::Backend>,
}

impl std::fmt::Debug for BatchOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BatchOptions")
            .field("jobs", &self.jobs)
            .field("out_dir", &self.out_dir)
            .field("topics", &self.topics)
            .field("variant", &self.variant)
            .field("duration", &self.duration)
            .finish_non_exhaustive()
    }
}

/// The threads `jobs` asks for (0: the machine's cores), never more than `runs`.
#[must_use]
pub fn threads(jobs: usize, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let n = if jobs == 0 { cores } else { jobs };
    n.clamp(1, runs.max(1))
}

/// Run every element of `runs` of scenario `name` (see the module notes); the results are in
/// the order of `runs`.
///
/// # Errors
/// [`SimError::UnknownScenario`] (before any run), [`SimError::Io`] when `out_dir` cannot be
/// made. Each run's own failure is its row's `Err`.
pub fn run_batch(
    name: &str,
    runs: &[BatchRun],
    options: &BatchOptions,
) -> Result<Vec<Result<Value>>> {
    super::find(name)?;
    if let Some(dir) = &options.out_dir {
        super::runs::prepare_dir(dir)?;
    }
    let stop = options.stop.clone().unwrap_or_default();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Value>>>> = Mutex::new(vec![None; runs.len()]);
    let worker = || loop {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        let i = next.fetch_add(1, Ordering::SeqCst);
        let Some(run) = runs.get(i) else { break };
        let scenario_options = ScenarioOptions {
            out: options
                .out_dir
                .as_ref()
                .map(|d| d.join(format!("run-{}.mcap", options.first_index + i))),
            variant: options.variant.clone(),
            topics: options.topics.clone(),
            duration: options.duration,
            seed: run.seed,
            stop: Some(stop.clone()),
            poll: options.poll.clone(),
            backend: options.backend,
            ..ScenarioOptions::default()
        };
        let r = super::run(name, &run.parameters, &scenario_options);
        if let Ok(mut v) = results.lock() {
            v[i] = Some(r);
        }
        let n = done.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some(p) = &options.progress {
            p(n, runs.len());
        }
    };
    std::thread::scope(|s| {
        for _ in 0..threads(options.jobs, runs.len()) {
            s.spawn(worker);
        }
    });
    let results = results
        .into_inner()
        .map_err(|_| crate::error::config("a batch worker panicked"))?;
    Ok(results
        .into_iter()
        .map(|r| r.unwrap_or(Err(SimError::Interrupted { log: None })))
        .collect())
}

/// One axis of a sweep: a parameter and its values (as `--set` text).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Parameter name.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<String>,
}

/// The axes of a sweep; their Cartesian product is its runs (the first axis varies slowest).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Grid {
    /// The axes, in the order given.
    pub axes: Vec<Axis>,
}

/// Most runs one grid may hold.
pub const MAX_GRID_RUNS: usize = 1_000_000;

fn bad(spec: &str, reason: &str) -> SimError {
    SimError::InvalidValue {
        key: "--grid".into(),
        value: spec.into(),
        reason: reason.into(),
    }
}

/// Format a grid value as the shortest text that reads back to it.
fn number_text(x: f64) -> String {
    let r = (x * 1e9).round() / 1e9;
    format!("{r}")
}

impl Axis {
    /// `key=start:stop:step` (inclusive of `stop` when it falls on the grid, to 1e-9 of a
    /// step) or `key=a,b,c` (any values `--set` takes).
    ///
    /// # Errors
    /// [`SimError::InvalidValue`] for a malformed spec, a non-positive step, an empty range.
    pub fn parse(spec: &str) -> Result<Axis> {
        let (key, values) = spec
            .split_once('=')
            .ok_or_else(|| bad(spec, "key=start:stop:step or key=a,b,c"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad(spec, "a parameter name before `=`"));
        }
        let parts: Vec<&str> = values.split(':').collect();
        let values = match parts.as_slice() {
            [a, b, step] => {
                let num = |s: &str| {
                    s.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| bad(spec, &format!("`{s}` is not a number")))
                };
                let (a, b, step) = (num(a)?, num(b)?, num(step)?);
                if !(step > 0.0) || b < a {
                    return Err(bad(spec, "start ≤ stop and a step > 0"));
                }
                let n = ((b - a) / step + 1e-9).floor() as usize + 1;
                if n > MAX_GRID_RUNS {
                    return Err(bad(spec, &format!("more than {MAX_GRID_RUNS} values")));
                }
                (0..n).map(|i| number_text(a + i as f64 * step)).collect()
            }
            [list] => list
                .split(',')
                .map(|v| v.trim().to_string())
                .filter(|v| !v.is_empty())
                .collect::<Vec<_>>(),
            _ => return Err(bad(spec, "key=start:stop:step or key=a,b,c")),
        };
        if values.is_empty() {
            return Err(bad(spec, "at least one value"));
        }
        Ok(Axis {
            key: key.to_string(),
            values,
        })
    }
}

impl Grid {
    /// Parse `--grid` specs ([`Axis::parse`]); a parameter may appear once.
    ///
    /// # Errors
    /// As [`Axis::parse`]; a repeated parameter; more than [`MAX_GRID_RUNS`] runs.
    pub fn parse<S: AsRef<str>>(specs: &[S]) -> Result<Grid> {
        let axes = specs
            .iter()
            .map(|s| Axis::parse(s.as_ref()))
            .collect::<Result<Vec<_>>>()?;
        Grid::from_axes(axes)
    }

    /// A grid of these axes.
    ///
    /// # Errors
    /// An axis without values or given twice; more than [`MAX_GRID_RUNS`] runs.
    pub fn from_axes(axes: Vec<Axis>) -> Result<Grid> {
        for (i, a) in axes.iter().enumerate() {
            if a.values.is_empty() {
                return Err(bad(&a.key, "at least one value"));
            }
            if axes[..i].iter().any(|x| x.key == a.key) {
                return Err(bad(&a.key, "each parameter once"));
            }
        }
        let g = Grid { axes };
        if g.len() > MAX_GRID_RUNS {
            return Err(bad(
                &format!("{} runs", g.len()),
                &format!("at most {MAX_GRID_RUNS} runs"),
            ));
        }
        Ok(g)
    }

    /// Runs in the grid (1 for no axes).
    #[must_use]
    pub fn len(&self) -> usize {
        self.axes
            .iter()
            .map(|a| a.values.len())
            .fold(1usize, usize::saturating_mul)
    }

    /// Whether it has no runs (never: an axis has at least one value).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter sets of every run, the first axis varying slowest.
    #[must_use]
    pub fn points(&self) -> Vec<Vec<(String, String)>> {
        let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
        for a in &self.axes {
            out = out
                .into_iter()
                .flat_map(|p| {
                    a.values.iter().map(move |v| {
                        let mut q = p.clone();
                        q.push((a.key.clone(), v.clone()));
                        q
                    })
                })
                .collect();
        }
        out
    }

    /// [`points`](Self::points), each after the `fixed` parameters (`--set`).
    ///
    /// # Errors
    /// A fixed parameter that is also an axis of the grid (which value wins would be a guess).
    pub fn points_with(&self, fixed: &[(String, String)]) -> Result<Vec<Vec<(String, String)>>> {
        if let Some((k, _)) = fixed
            .iter()
            .find(|(k, _)| self.axes.iter().any(|a| a.key == *k))
        {
            return Err(bad(
                k,
                "a parameter either fixed (--set) or swept (--grid), not both",
            ));
        }
        Ok(self
            .points()
            .into_iter()
            .map(|mut p| {
                p.splice(0..0, fixed.iter().cloned());
                p
            })
            .collect())
    }

    /// Every run of the grid, after the `fixed` parameters, with the same `seed` (common
    /// random numbers: runs differ by their parameters only).
    ///
    /// # Errors
    /// As [`points_with`](Self::points_with).
    pub fn runs_with(
        &self,
        fixed: &[(String, String)],
        seed: Option<u64>,
    ) -> Result<Vec<BatchRun>> {
        Ok(self
            .points_with(fixed)?
            .into_iter()
            .map(|parameters| BatchRun { parameters, seed })
            .collect())
    }

    /// Every run of the grid with the same `seed` (common random numbers: runs differ by their
    /// parameters only).
    #[must_use]
    pub fn runs(&self, seed: Option<u64>) -> Vec<BatchRun> {
        self.points()
            .into_iter()
            .map(|parameters| BatchRun { parameters, seed })
            .collect()
    }
}
