//! Pieces every law shares: safety limits, the energy tank, the sampled-gain check.

use super::flags_dict;
use crate::convert::{out_vec, per_joint, vector};
use crate::errors::{parameter, IntoPy};
use crate::model::PyModel;
use impedance_core::control::params::{Limits, Tank};
use impedance_core::control::{self, SafetyFlags, SafetyState};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Limits applied after every law: effort saturation, torque-rate limit, Cartesian error
/// clipping and the NaN policy, for `model`'s joints. Its keywords are the core's description
/// of the limits (a law's `limits` keyword takes this object or that dict).
#[pyclass(name = "SafetyLimits", module = "impedance_control._impedance")]
#[derive(Clone)]
pub struct PySafetyLimits {
    pub(crate) inner: control::SafetyLimits,
    state: SafetyState,
}

#[pymethods]
impl PySafetyLimits {
    #[new]
    #[pyo3(signature = (model, **params))]
    fn new(py: Python<'_>, model: &PyModel, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let limits: Limits = crate::params::description(py, "SafetyLimits", params)?;
        Ok(PySafetyLimits {
            inner: limits.build(&model.model).py()?,
            state: SafetyState::default(),
        })
    }

    /// Its keywords now, as a dict (what a law's `limits` keyword takes).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::params::to_dict(py, &Limits::of(&self.inner))
    }

    /// Rate-limit then saturate `tau` `(nv,)` (remembering it for the next call); returns the
    /// limited torque and the flags.
    #[pyo3(signature = (tau, *, dt))]
    fn apply<'py>(
        &mut self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(parameter("`dt` must be positive [s]"));
        }
        let t = vector(tau, "tau", Some(self.inner.nv()))?;
        if !t.as_slice().iter().all(|x| x.is_finite()) {
            return Err(crate::errors::raise(
                "NonFiniteError",
                "`tau` contains NaN or infinity",
            ));
        }
        let mut j = t.joint();
        let mut flags = SafetyFlags::default();
        self.inner.apply(&mut self.state, &mut j, dt, &mut flags);
        Ok((
            out_vec(py, &j.as_slice()[..self.inner.nv()]),
            flags_dict(py, &flags)?,
        ))
    }

    /// Forget the previous torque (rate limit).
    fn reset(&mut self) {
        self.state.reset();
    }

    /// Effort limits `(nv,)`.
    #[getter]
    fn effort<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out_vec(py, self.inner.effort())
    }

    /// Torque-rate limits `(nv,)` [N·m/s].
    #[getter]
    fn max_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out_vec(py, self.inner.max_rate())
    }
}

/// An energy tank guarding non-passive torque terms. Its keywords are the core's description
/// of a tank (a law's `tank` keyword takes this object or that dict).
#[pyclass(name = "EnergyTank", module = "impedance_control._impedance")]
#[derive(Clone)]
pub struct PyEnergyTank {
    pub(crate) inner: control::EnergyTank,
}

#[pymethods]
impl PyEnergyTank {
    #[new]
    #[pyo3(signature = (**params))]
    fn new(py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let tank: Tank = crate::params::description(py, "EnergyTank", params)?;
        Ok(PyEnergyTank {
            inner: tank.build().py()?,
        })
    }

    /// Its keywords, as a dict (what a law's `tank` keyword takes; `initial`, not the level now).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::params::to_dict(py, &Tank::of(&self.inner))
    }

    /// Current level [J].
    #[getter]
    fn energy(&self) -> f64 {
        self.inner.energy()
    }

    /// Scale the non-passive torque `tau_np` `(n,)` so that its power `q̇ᵀτ` never drains the
    /// tank below the floor, after adding `dissipated` [W]. Returns the scaled torque and a
    /// report (`energy`, `scale`, `power_out`, `power_in`).
    #[pyo3(signature = (qd, tau_np, *, dissipated, dt))]
    fn regulate<'py>(
        &mut self,
        py: Python<'py>,
        qd: &Bound<'py, PyAny>,
        tau_np: &Bound<'py, PyAny>,
        dissipated: f64,
        dt: f64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let qd = vector(qd, "qd", None)?;
        let tau = vector(tau_np, "tau_np", Some(qd.as_slice().len()))?;
        let mut t = tau.as_slice().to_vec();
        let r = self
            .inner
            .regulate(qd.as_slice(), &mut t, dissipated, dt)
            .py()?;
        let d = PyDict::new(py);
        d.set_item("energy", r.energy)?;
        d.set_item("scale", r.scale)?;
        d.set_item("power_out", r.power_out)?;
        d.set_item("power_in", r.power_in)?;
        Ok((out_vec(py, &t), d))
    }

    /// Back to the initial level.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// Stability and passivity of the sampled diagonal impedance `m ẍ + d ẋ + k x = f` (one entry
/// per axis: `m` [kg], `d` [N·s/m], `k` [N/m], each `(n,)` or a scalar) at step `dt` [s].
///
/// Returns a dict: `stable`, `passive` (Colgate's `d > k·dt/2` on every axis),
/// `spectral_radius`, `axes` (one dict per axis: `natural_frequency`, `damping_ratio`,
/// `spectral_radius`, `passivity_bound`, `passive`, `samples_per_period`) and `findings`
/// (sentences, most important first).
#[pyfunction]
#[pyo3(signature = (m, d, k, *, dt))]
pub fn check_gains<'py>(
    py: Python<'py>,
    m: &Bound<'py, PyAny>,
    d: &Bound<'py, PyAny>,
    k: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let len = |o: &Bound<'_, PyAny>, name: &str| -> PyResult<usize> {
        if o.extract::<f64>().is_ok() {
            Ok(1)
        } else {
            Ok(vector(o, name, None)?.as_slice().len())
        }
    };
    let n = len(m, "m")?.max(len(d, "d")?).max(len(k, "k")?);
    let (m, d, k) = (
        per_joint(m, "m", n)?,
        per_joint(d, "d", n)?,
        per_joint(k, "k", n)?,
    );
    let r = control::check_gains(m.as_slice(), d.as_slice(), k.as_slice(), dt).py()?;
    let out = PyDict::new(py);
    out.set_item("stable", r.stable)?;
    out.set_item("passive", r.passive)?;
    out.set_item("spectral_radius", r.spectral_radius())?;
    let axes = PyList::empty(py);
    for a in r.axes() {
        let x = PyDict::new(py);
        x.set_item("natural_frequency", a.natural_frequency)?;
        x.set_item("damping_ratio", a.damping_ratio)?;
        x.set_item("spectral_radius", a.spectral_radius)?;
        x.set_item("passivity_bound", a.passivity_bound)?;
        x.set_item("passive", a.passive)?;
        x.set_item("samples_per_period", a.samples_per_period)?;
        axes.append(x)?;
    }
    out.set_item("axes", axes)?;
    out.set_item(
        "findings",
        r.findings()
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>(),
    )?;
    Ok(out)
}
