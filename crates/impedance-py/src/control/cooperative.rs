//! Paper S3's cooperative (dual-arm) impedance.

use super::{output, state, state_args, twist_arg, PyControlOutput};
use crate::convert::{out6, out_pose, pose, vec_n};
use crate::errors::IntoPy;
use crate::model::PyModel;
use impedance_core::control::params::Described;
use impedance_core::control::{self, ControlLaw, DualArm, TrajectoryPoint};
use impedance_core::spatial::Wrench;
use impedance_core::Data;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Paper S3's controller for two arms holding one object: external (object) impedance
/// eq. (22), internal impedance eq. (24) per arm, second-order CLIK and joint PID with gravity
/// compensation, for `models` (a pair, each in its own base frame). Its keywords (units,
/// defaults) are the core's description of the law (`params`).
#[pyclass(name = "CooperativeImpedance", module = "impedance_control._impedance")]
pub struct PyCooperativeImpedance {
    plant: DualArm,
    datas: [Data; 2],
    law: control::CooperativeImpedance,
}

#[pymethods]
impl PyCooperativeImpedance {
    #[new]
    #[pyo3(signature = (models, **params))]
    fn new(
        py: Python<'_>,
        models: (PyRef<'_, PyModel>, PyRef<'_, PyModel>),
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let plant = DualArm {
            arms: [models.0.model.clone(), models.1.model.clone()],
        };
        let law = crate::params::build(py, "CooperativeImpedance", &plant, params)?;
        Ok(PyCooperativeImpedance {
            datas: [Data::new(&plant.arms[0]), Data::new(&plant.arms[1])],
            plant,
            law,
        })
    }

    /// The law's parameters now (its keywords but `models`): a dict that
    /// `CooperativeImpedance(models, **law.params)` takes back.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::params::to_dict(py, &self.law.params())
    }

    /// Change the running law by keyword, keeping its state, as every law's `set_params`
    /// does: a keyword only construction sets raises `ParameterError` naming it.
    #[pyo3(signature = (**changes))]
    fn set_params(&mut self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let class = "CooperativeImpedance";
        crate::params::set(py, class, &self.plant, &mut self.law, changes)
    }

    /// One step. `q`, `qd`, `wrenches`: pairs (one per arm) of `(nv,)`, `(nv,)` and `(6,)` —
    /// the wrench each end effector exerts on the object, world axes, moment about the end
    /// effector. `object_pose` `(4, 4)` (and optional `object_twist`, `object_acceleration`
    /// `(6,)`) is the desired object trajectory. Returns one output per arm; both carry the
    /// shared terms `h_external`, `h_internal` (6,), `object_reference`, `object_pose` (4, 4),
    /// and their own `arm_reference` (4, 4).
    #[pyo3(signature = (q, qd, wrenches, object_pose, *, dt, object_twist=None, object_acceleration=None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        py: Python<'_>,
        q: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        qd: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        wrenches: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        object_pose: &Bound<'_, PyAny>,
        dt: f64,
        object_twist: Option<&Bound<'_, PyAny>>,
        object_acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(PyControlOutput, PyControlOutput)> {
        let (q0, qd0) = state_args(&q.0, &qd.0, self.plant.arms[0].nv())?;
        let (q1, qd1) = state_args(&q.1, &qd.1, self.plant.arms[1].nv())?;
        let w = [
            Wrench::from_vector6(&vec_n::<6>(&wrenches.0, "wrenches[0]")?),
            Wrench::from_vector6(&vec_n::<6>(&wrenches.1, "wrenches[1]")?),
        ];
        let reference = TrajectoryPoint {
            pose: pose(object_pose, "object_pose")?,
            twist: twist_arg(object_twist, "object_twist")?,
            acceleration: twist_arg(object_acceleration, "object_acceleration")?,
        };
        let states = [state(&q0, &qd0, w[0]), state(&q1, &qd1, w[1])];
        let out = self
            .law
            .update(&self.plant, &mut self.datas, &states, &reference, dt)
            .py()?;
        let arm = |k: usize| -> PyResult<PyControlOutput> {
            let terms = PyDict::new(py);
            terms.set_item("h_external", out6(py, &out.decomposition.external))?;
            terms.set_item("h_internal", out6(py, &out.decomposition.internal))?;
            terms.set_item("object_reference", out_pose(py, &out.object_reference.pose))?;
            terms.set_item("object_pose", out_pose(py, &out.object_pose))?;
            terms.set_item("arm_reference", out_pose(py, &out.arm_references[k].pose))?;
            output(py, &out.torques[k], terms)
        };
        Ok((arm(0)?, arm(1)?))
    }

    /// Switch the external and internal impedances on or off.
    #[pyo3(signature = (*, external, internal))]
    fn set_impedances(&mut self, external: bool, internal: bool) {
        self.law.set_impedances(external, internal);
    }

    /// Restart at the next update.
    fn reset(&mut self) {
        self.law.reset();
    }

    /// A new reference has arrived: the watchdogs of both arms' `supervision` start their
    /// clocks again (nothing without a supervision).
    fn feed_reference(&mut self) {
        self.law.feed_reference();
    }

    /// Begin both arms' supervised damping-only stops now (the cell stops as one: a reaction
    /// of either arm stops both). Raises `ParameterError` when neither arm has a supervision.
    fn stop(&mut self) -> PyResult<()> {
        if self.law.stop() {
            Ok(())
        } else {
            Err(crate::errors::parameter(
                "stop: neither arm has a supervision (pass `supervision=` to build it)",
            ))
        }
    }
}
