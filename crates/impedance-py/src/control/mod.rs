//! The control laws of the five papers and their shared pieces, for Python.

pub mod adaptive;
pub mod cartesian;
pub mod cooperative;
pub mod joint;
pub mod law;
pub mod runtime;
pub mod support;

use crate::convert::{out_vec, vector};
use impedance_core::control::{RobotState, SafetyFlags, TorqueParts};
use impedance_core::spatial::{Twist, Wrench};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What a controller's `update` returns: the commanded torque, its parts and the law's own
/// terms (all new numpy arrays).
///
/// `tau` is after the safety layer; `stiffness + damping + gravity + feedforward` is what the
/// law asked for before saturation and rate limiting.
#[pyclass(
    name = "ControlOutput",
    module = "impedance_control._impedance",
    frozen
)]
pub struct PyControlOutput {
    /// Commanded torque `(nv,)` [N·m or N].
    #[pyo3(get)]
    tau: Py<PyArray1<f64>>,
    /// Elastic part `(nv,)`.
    #[pyo3(get)]
    stiffness: Py<PyArray1<f64>>,
    /// Damping part `(nv,)`.
    #[pyo3(get)]
    damping: Py<PyArray1<f64>>,
    /// Gravity compensation `(nv,)`.
    #[pyo3(get)]
    gravity: Py<PyArray1<f64>>,
    /// Feed-forward part `(nv,)` (desired force, inertial terms, PID integral, …).
    #[pyo3(get)]
    feedforward: Py<PyArray1<f64>>,
    /// Safety flags: `saturated`, `rate_limited`, `error_clipped`, `non_finite_input`,
    /// `non_finite_output`, `safe_torque`, `tank_limited`, and the supervision's `reacted`,
    /// `reference_stale`, `stopping`, `stopped`.
    #[pyo3(get)]
    flags: Py<PyDict>,
    /// The law's own terms (pose error, spring energy, adaptive gains, …).
    #[pyo3(get)]
    terms: Py<PyDict>,
}

#[pymethods]
impl PyControlOutput {
    fn __repr__(&self, py: Python<'_>) -> String {
        let tau = self
            .tau
            .bind(py)
            .repr()
            .map_or_else(|_| "?".into(), |r| r.to_string());
        let keys: Vec<String> = self
            .terms
            .bind(py)
            .keys()
            .iter()
            .map(|k| k.to_string())
            .collect();
        format!("ControlOutput(tau={tau}, terms=[{}])", keys.join(", "))
    }
}

/// The safety flags as a dict of their fields (`saturated`, `rate_limited`, …).
pub(crate) fn flags_dict<'py>(py: Python<'py>, f: &SafetyFlags) -> PyResult<Bound<'py, PyDict>> {
    Ok(crate::params::to_dict(py, f)?.cast_into::<PyDict>()?)
}

/// Build the output from the torque parts and the law's terms.
pub(crate) fn output(
    py: Python<'_>,
    t: &TorqueParts,
    terms: Bound<'_, PyDict>,
) -> PyResult<PyControlOutput> {
    let n = t.nv;
    let v = |x: &impedance_core::JointVector| out_vec(py, &x.as_slice()[..n]).unbind();
    Ok(PyControlOutput {
        tau: v(&t.total),
        stiffness: v(&t.stiffness),
        damping: v(&t.damping),
        gravity: v(&t.gravity),
        feedforward: v(&t.feedforward),
        flags: flags_dict(py, &t.flags)?.unbind(),
        terms: terms.unbind(),
    })
}

/// A twist `(6,)` `[v; ω]` argument named `name` (world axes), zero if `None`.
pub(crate) fn twist_arg(t: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Twist> {
    Ok(match t {
        Some(t) => Twist::from_vector6(&crate::convert::vec_n::<6>(t, name)?),
        None => Twist::default(),
    })
}

/// A wrench `(6,)` `[f; τ]` argument named `name`, zero if `None`.
pub(crate) fn wrench_named(w: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Wrench> {
    Ok(match w {
        Some(w) => Wrench::from_vector6(&crate::convert::vec_n::<6>(w, name)?),
        None => Wrench::default(),
    })
}

/// The measured wrench the controlled frame exerts on the environment (world axes).
pub(crate) fn wrench_arg(w: Option<&Bound<'_, PyAny>>) -> PyResult<Wrench> {
    wrench_named(w, "wrench")
}

/// `(q, qd)` of `nv` entries.
pub(crate) fn state_args(
    q: &Bound<'_, PyAny>,
    qd: &Bound<'_, PyAny>,
    nv: usize,
) -> PyResult<(crate::convert::Buf, crate::convert::Buf)> {
    Ok((vector(q, "q", Some(nv))?, vector(qd, "qd", Some(nv))?))
}

/// A robot state borrowing `q`, `qd`.
pub(crate) fn state<'a>(
    q: &'a crate::convert::Buf,
    qd: &'a crate::convert::Buf,
    w: Wrench,
) -> RobotState<'a> {
    RobotState::new(q.as_slice(), qd.as_slice()).with_wrench(w)
}
