//! Paper S4's adaptive force tracking.

use super::law::{law_class, step, PyLaw, RunArgs};
use super::{output, wrench_arg, PyControlOutput};
use crate::convert::{out3, pose, vec_n};
use crate::errors::IntoPy;
use impedance_core::control::{self, AdaptiveForceOutput, ForceReference};
use impedance_core::spatial::Wrench;
use pyo3::prelude::*;
use pyo3::types::PyDict;

law_class! {
    /// Paper S4's adaptive interaction controller (eqs. 4–6) over a Cartesian impedance: the
    /// set-point of the force-tracking axes moves so that the measured force follows the
    /// reference; the other axes hold the first pose seen. Its keywords (units, defaults; SI,
    /// so S4's α = 0.1 is 1e-4 if read in millimetres, see EXPERIMENTS.md) are the core's
    /// description of the law (`params`).
    PyAdaptiveForceTracking("AdaptiveForceTracking", control::AdaptiveForceTracking)
}

#[pymethods]
impl PyAdaptiveForceTracking {
    /// One step: `q`, `qd` `(nv,)`, reference force `f_d` `(3,)` [N] the tip should exert on
    /// the environment (model root axes), measured `wrench` `(6,)`. Terms (`(3,)` each):
    /// `f_desired`, `f_filtered`, `f_measured`, `e_f`, `g_pf`, `g_h`, `g_d`, `setpoint`.
    #[pyo3(signature = (q, qd, f_d, *, dt, wrench=None))]
    fn update(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        f_d: &Bound<'_, PyAny>,
        dt: f64,
        wrench: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControlOutput> {
        let f_d = vec_n::<3>(f_d, "f_d")?;
        let out = step(
            self,
            q,
            qd,
            wrench_arg(wrench)?,
            &ForceReference::track(f_d),
            dt,
        )?;
        adaptive_output(py, &out)
    }

    /// One step of the inner impedance towards the last `update`'s set-point, without adapting
    /// (`G_pf`, the force filter and the set-point stay): for an inner loop that runs faster
    /// than the outer law. `q`, `qd` `(nv,)`; the terms are those of the last `update`.
    #[pyo3(signature = (q, qd, *, dt))]
    fn update_held(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<PyControlOutput> {
        let out = step(self, q, qd, Wrench::default(), &ForceReference::held(), dt)?;
        adaptive_output(py, &out)
    }

    /// Hold the pose `hold` `(4, 4)` on the axes that do not track force.
    fn set_hold_pose(&mut self, hold: &Bound<'_, PyAny>) -> PyResult<()> {
        self.law.set_hold_pose(pose(hold, "hold")?).py()
    }
}

/// The torque parts and S4's terms (`(3,)` each) of one step.
fn adaptive_output(py: Python<'_>, out: &AdaptiveForceOutput) -> PyResult<PyControlOutput> {
    let t = &out.terms;
    let terms = PyDict::new(py);
    for (k, v) in [
        ("f_desired", &t.f_desired),
        ("f_filtered", &t.f_filtered),
        ("f_measured", &t.f_measured),
        ("e_f", &t.e_f),
        ("g_pf", &t.g_pf),
        ("g_h", &t.g_h),
        ("g_d", &t.g_d),
        ("setpoint", &t.setpoint),
    ] {
        terms.set_item(k, out3(py, v))?;
    }
    output(py, out.torque(), terms)
}

impl PyLaw for PyAdaptiveForceTracking {
    fn run_reference(&self, args: &RunArgs<'_, '_>) -> PyResult<ForceReference> {
        Ok(ForceReference::track(vec_n::<3>(
            RunArgs::need(args.f_d, "f_d")?,
            "f_d",
        )?))
    }
}
