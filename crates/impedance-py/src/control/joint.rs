//! Joint-level laws: S2's joint PID with gravity compensation and its admittance outer loop,
//! and the null-space posture.

use super::law::{law_class, step, Held, PyLaw, RunArgs};
use super::{output, PyControlOutput};
use crate::convert::{out_vec, per_joint, per_joint_or, vector};
use crate::errors::IntoPy;
use crate::model::PyModel;
use impedance_core::control::params::Described;
use impedance_core::control::{self, ControlLaw, JointPidGains, JointReference};
use impedance_core::spatial::Wrench;
use impedance_core::{Data, JointVector, Model};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A float64 numpy vector owned by Python.
type Array<'py> = Bound<'py, PyArray1<f64>>;

law_class! {
    /// Joint PID with gravity compensation and anti-windup (paper S2's inner loop),
    /// `τ = K_P e + K_I ∫e + K_D ė + g(q)`. Its keywords (units, defaults) are the core's
    /// description of the law (`params`).
    PyJointPid("JointPid", control::JointPid)
}

#[pymethods]
impl PyJointPid {
    /// Gains by pole placement: each joint as the inertia `M_ii(q)` (armature included) gets
    /// the closed-loop poles `poles` (three negative reals [1/s]); the other keywords are the
    /// constructor's (not `kp`, `ki`, `kd`).
    #[staticmethod]
    #[pyo3(signature = (model, *, q, poles, **params))]
    fn pole_placement(
        py: Python<'_>,
        model: &mut PyModel,
        q: &Bound<'_, PyAny>,
        poles: (f64, f64, f64),
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let nv = model.model.nv();
        let q = vector(q, "q", Some(nv))?;
        let m = impedance_core::crba(&model.model, &mut model.data, q.as_slice()).py()?;
        let inertia: Vec<f64> = (0..nv).map(|i| m[(i, i)]).collect();
        let gains = JointPidGains::pole_placement(&inertia, [poles.0, poles.1, poles.2]).py()?;
        let all = PyDict::new(py);
        if let Some(p) = params {
            all.update(p.as_mapping())?;
        }
        for (key, k) in [("kp", &gains.kp), ("ki", &gains.ki), ("kd", &gains.kd)] {
            if all.contains(key)? {
                return Err(crate::errors::parameter(format!(
                    "`{key}` comes from the poles; give the other keywords only"
                )));
            }
            all.set_item(key, k.as_slice()[..nv].to_vec())?;
        }
        let law = crate::params::build(py, "JointPid", &model.model, Some(&all))?;
        Ok(PyJointPid {
            data: Data::new(&model.model),
            model: model.model.clone(),
            law,
        })
    }

    /// One step towards `q_d` (and `qd_d`, default zero) `(nv,)`. Parts: `stiffness` = P,
    /// `damping` = D, `feedforward` = I, `gravity` = g(q). Terms: `error`, `integral` `(nv,)`.
    #[pyo3(signature = (q, qd, q_d, *, dt, qd_d=None))]
    fn update(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        q_d: &Bound<'_, PyAny>,
        dt: f64,
        qd_d: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControlOutput> {
        let nv = self.model.nv();
        let q_d = vector(q_d, "q_d", Some(nv))?;
        let qd_d = per_joint_or(qd_d, "qd_d", nv, 0.0)?;
        let reference = JointReference::new(q_d.as_slice(), qd_d.as_slice()).py()?;
        let out = step(self, q, qd, Wrench::default(), &reference, dt)?;
        let terms = PyDict::new(py);
        terms.set_item("error", out_vec(py, &out.error.as_slice()[..nv]))?;
        terms.set_item("integral", out_vec(py, &out.integral.as_slice()[..nv]))?;
        output(py, &out.torque, terms)
    }

    /// `(kp, ki, kd)` arrays `(nv,)`.
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> (Array<'py>, Array<'py>, Array<'py>) {
        let g = self.law.gains();
        let nv = self.model.nv();
        let v = |x: &JointVector| out_vec(py, &x.as_slice()[..nv]);
        (v(&g.kp), v(&g.ki), v(&g.kd))
    }
}

/// Paper S2's C-IC admittance filter `m ẍ + b ẋ + k x = f` per axis (exact zero-order-hold
/// discretisation): `m` [kg], `b` [N·s/m], `k` [N/m] as `(n,)` arrays (n ≤ 6) or scalars with
/// `axes`. `f` is the force acting *on the robot*; `x` the compliant displacement to add to
/// the reference position.
#[pyclass(name = "AdmittanceFilter", module = "impedance_control._impedance")]
pub struct PyAdmittanceFilter {
    inner: control::AdmittanceFilter,
}

#[pymethods]
impl PyAdmittanceFilter {
    #[new]
    #[pyo3(signature = (*, m, b, k, axes=None))]
    fn new(
        m: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        k: &Bound<'_, PyAny>,
        axes: Option<usize>,
    ) -> PyResult<Self> {
        let n = match axes {
            Some(n) => n,
            None => [m, b, k]
                .iter()
                .filter_map(|o| {
                    if o.extract::<f64>().is_ok() {
                        None
                    } else {
                        vector(o, "m", None).ok().map(|v| v.as_slice().len())
                    }
                })
                .max()
                .unwrap_or(1),
        };
        let (m, b, k) = (
            per_joint(m, "m", n)?,
            per_joint(b, "b", n)?,
            per_joint(k, "k", n)?,
        );
        Ok(PyAdmittanceFilter {
            inner: control::AdmittanceFilter::new(m.as_slice(), b.as_slice(), k.as_slice()).py()?,
        })
    }

    /// S2's parametrisation: `k = ω_n² m`, `b = 2 m ω_n ζ` on `axes` axes.
    #[staticmethod]
    #[pyo3(signature = (*, omega_n, zeta, m=1.0, axes=3))]
    fn from_natural_frequency(omega_n: f64, zeta: f64, m: f64, axes: usize) -> PyResult<Self> {
        Ok(PyAdmittanceFilter {
            inner: control::AdmittanceFilter::from_natural_frequency(omega_n, zeta, m, axes)
                .py()?,
        })
    }

    /// Advance by `dt` under the force `f` `(n,)`; returns the displacement `x` `(n,)`.
    #[pyo3(signature = (f, *, dt))]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        f: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let f = vector(f, "f", Some(self.inner.axes()))?;
        Ok(out_vec(py, self.inner.update(f.as_slice(), dt).py()?))
    }

    /// Displacement `(n,)`.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out_vec(py, self.inner.position())
    }

    /// Velocity `(n,)`.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out_vec(py, self.inner.velocity())
    }

    /// Number of axes.
    #[getter]
    fn axes(&self) -> usize {
        self.inner.axes()
    }

    /// Set the state `x`, `v` `(n,)`.
    fn set_state(&mut self, x: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.inner.axes();
        self.inner
            .set_state(
                vector(x, "x", Some(n))?.as_slice(),
                vector(v, "v", Some(n))?.as_slice(),
            )
            .py()
    }

    /// Back to rest at zero.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// A joint posture spring–damper `τ₀ = K_n (q_n − q) − D_n q̇` projected into the null space
/// of a task frame with the dynamically consistent projector `I − Jᵀ Λ J M⁻¹`, towards
/// `posture` `(nv,)` [rad] (its reference). Its other keywords (units, defaults) are the
/// core's description of the law (`params`).
#[pyclass(name = "NullspacePosture", module = "impedance_control._impedance")]
pub struct PyNullspacePosture {
    pub(crate) model: Model,
    data: Data,
    pub(crate) law: control::NullspacePosture,
    pub(crate) posture: JointReference,
}

#[pymethods]
impl PyNullspacePosture {
    #[new]
    #[pyo3(signature = (model, *, posture, **params))]
    fn new(
        py: Python<'_>,
        model: &PyModel,
        posture: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let m = &model.model;
        let law = crate::params::build(py, "NullspacePosture", m, params)?;
        let posture = vector(posture, "posture", Some(m.nv()))?;
        Ok(PyNullspacePosture {
            data: Data::new(m),
            model: m.clone(),
            law,
            posture: JointReference::position(posture.as_slice()).py()?,
        })
    }

    /// The law's parameters now (its keywords but `posture`, its reference).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::params::to_dict(py, &self.law.params())
    }

    /// Change the running law by keyword, keeping its state, as every law's `set_params`
    /// does: a keyword only construction sets raises `ParameterError` naming it.
    #[pyo3(signature = (**changes))]
    fn set_params(&mut self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let class = "NullspacePosture";
        crate::params::set(py, class, &self.model, &mut self.law, changes)
    }

    /// One step at `q`, `qd` `(nv,)`: the projected posture torque (`tau`, after the safety
    /// layer; parts `stiffness` and `damping` are the projected spring and damper). Terms:
    /// `raw` `(nv,)`, the posture torque before projection.
    #[pyo3(signature = (q, qd, *, dt))]
    fn update(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<PyControlOutput> {
        let nv = self.model.nv();
        let posture = self.posture;
        let out = step(self, q, qd, Wrench::default(), &posture, dt)?;
        let terms = PyDict::new(py);
        terms.set_item("raw", out_vec(py, &out.raw.as_slice()[..nv]))?;
        output(py, &out.torque, terms)
    }

    /// Forget the safety layer's memory.
    fn reset(&mut self) {
        self.law.reset();
    }

    /// Project any joint torque `tau0` `(nv,)` into the null space at `q`.
    fn project<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        tau0: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let nv = self.model.nv();
        let q = vector(q, "q", Some(nv))?;
        let t = vector(tau0, "tau0", Some(nv))?.joint();
        if !t.iter().all(|x| x.is_finite()) {
            return Err(crate::errors::raise(
                "NonFiniteError",
                "`tau0` contains NaN or infinity",
            ));
        }
        let out = self
            .law
            .project(&self.model, &mut self.data, q.as_slice(), &t)
            .py()?;
        Ok(out_vec(py, &out.as_slice()[..nv]))
    }
}

impl PyLaw for PyJointPid {
    fn run_reference(&self, args: &RunArgs<'_, '_>) -> PyResult<JointReference> {
        let q_d = vector(
            RunArgs::need(args.q_d, "q_d")?,
            "q_d",
            Some(self.model.nv()),
        )?;
        JointReference::position(q_d.as_slice()).py()
    }
}

impl Held for PyNullspacePosture {
    type Law = control::NullspacePosture;
    fn parts(&mut self) -> (&Model, &mut Data, &mut Self::Law) {
        (&self.model, &mut self.data, &mut self.law)
    }
}

impl PyLaw for PyNullspacePosture {
    fn run_reference(&self, _: &RunArgs<'_, '_>) -> PyResult<JointReference> {
        Ok(self.posture)
    }
}
