//! A sweep's results as one table: a row per run (its grid parameters, its scalar metrics —
//! nested ones as `a.b`, lists as JSON text —, its status and error), and CSV out of it.

use super::batch::Grid;
use crate::error::{Result, SimError};
use serde_json::Value;

/// Rows of a sweep: one per run, in grid order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// Column names: the grid's parameters, then the metrics (first seen first), then
    /// `status` (`ok`, `invalid`, `diverged`, `interrupted`, `failed`) and `error`.
    pub columns: Vec<String>,
    /// Cells, `Value::Null` where a run has no such metric.
    pub rows: Vec<Vec<Value>>,
}

/// What a run's error says of it, as the `status` column.
#[must_use]
pub fn status(e: &SimError) -> &'static str {
    match e {
        SimError::InvalidValue { .. }
        | SimError::UnknownKey { .. }
        | SimError::InvalidConfig { .. }
        | SimError::Core(_) => "invalid",
        SimError::Diverged { .. } => "diverged",
        SimError::Interrupted { .. } => "interrupted",
        _ => "failed",
    }
}

fn leaves(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&key, x, out);
            }
        }
        Value::Array(_) => out.push((prefix.to_string(), Value::String(v.to_string()))),
        other => out.push((prefix.to_string(), other.clone())),
    }
}

/// One run's outcome as a row takes it: its metrics, or its `status` and error message.
pub type Outcome = std::result::Result<Value, (String, String)>;

/// The [`Outcome`] of a run's result.
pub fn outcome(r: &Result<Value>) -> Outcome {
    match r {
        Ok(v) => Ok(v.clone()),
        Err(e) => Err((status(e).to_string(), e.to_string())),
    }
}

impl SweepTable {
    /// The table of `grid`'s runs and their `results` (as [`super::batch::run_batch`]
    /// returns them). A run's `parameters` and `paper` entries are left out (the grid's
    /// columns say what varied; the rest is the scenario's `describe`).
    #[must_use]
    pub fn new(grid: &Grid, results: &[Result<Value>]) -> SweepTable {
        let outcomes: Vec<Outcome> = results.iter().map(outcome).collect();
        SweepTable::from_outcomes(grid, &outcomes)
    }

    /// [`new`](Self::new) from outcomes gathered elsewhere (e.g. from a cluster's tasks), in
    /// grid order.
    #[must_use]
    pub fn from_outcomes(grid: &Grid, results: &[Outcome]) -> SweepTable {
        let points = grid.points();
        let mut columns: Vec<String> = grid.axes.iter().map(|a| a.key.clone()).collect();
        let n_params = columns.len();
        let mut per_run: Vec<Vec<(String, Value)>> = Vec::with_capacity(results.len());
        for r in results {
            let mut cells = Vec::new();
            if let Ok(Value::Object(m)) = r {
                for (k, v) in m {
                    if k != "parameters" && k != "paper" {
                        leaves(k, v, &mut cells);
                    }
                }
            }
            for (k, _) in &cells {
                if !columns[n_params..].contains(k) {
                    columns.push(k.clone());
                }
            }
            per_run.push(cells);
        }
        columns.push("status".into());
        columns.push("error".into());
        let rows = results
            .iter()
            .zip(points.iter().chain(std::iter::repeat(&Vec::new())))
            .zip(per_run)
            .map(|((r, point), cells)| {
                let mut row = vec![Value::Null; columns.len()];
                for (i, (_, v)) in point.iter().enumerate() {
                    row[i] = v
                        .parse::<f64>()
                        .ok()
                        .and_then(|x| serde_json::Number::from_f64(x).map(Value::Number))
                        .unwrap_or_else(|| Value::String(v.clone()));
                }
                for (k, v) in cells {
                    if let Some(i) = columns.iter().position(|c| *c == k) {
                        row[i] = v;
                    }
                }
                let n = columns.len();
                match r {
                    Ok(_) => row[n - 2] = Value::String("ok".into()),
                    Err((status, message)) => {
                        row[n - 2] = Value::String(status.clone());
                        row[n - 1] = Value::String(message.clone());
                    }
                }
                row
            })
            .collect();
        SweepTable { columns, rows }
    }

    /// The table as CSV (RFC 4180 quoting; empty cells for missing values).
    #[must_use]
    pub fn to_csv(&self) -> String {
        fn cell(v: &Value) -> String {
            let s = match v {
                Value::Null => String::new(),
                Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            if s.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s
            }
        }
        let mut out = String::new();
        let header: Vec<String> = self
            .columns
            .iter()
            .map(|c| cell(&Value::String(c.clone())))
            .collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in &self.rows {
            out.push_str(&r.iter().map(cell).collect::<Vec<_>>().join(","));
            out.push('\n');
        }
        out
    }
}
