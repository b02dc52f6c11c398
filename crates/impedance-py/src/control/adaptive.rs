//! Paper S4's adaptive force tracking.

use super::law::{step, PyLaw, RunArgs};
use super::runtime::PyPayload;
use super::support::{limits_for, PySafetyLimits};
use super::{output, wrench_arg, PyControlOutput};
use crate::convert::{out3, pose, scalar_or_vec, vec_n};
use crate::errors::IntoPy;
use crate::model::PyModel;
use impedance_core::control::{
    self, AdaptiveForceOutput, AdaptiveForceParams, ControlLaw, ForceReference,
};
use impedance_core::spatial::Wrench;
use impedance_core::{Data, Model};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Paper S4's adaptive interaction controller (eqs. 4–6) over a Cartesian impedance.
///
/// `stiffness` `K_r` [N/m] and `mass` `M_r` [kg] per translational axis (scalars or `(3,)`),
/// `damping_ratio` `h_r` (`D_r = 2 h_r √(K_r M_r)`), `alpha` [m/(N²·s)] (SI: S4's α = 0.1 is
/// 1e-4 here if read in millimetres, see EXPERIMENTS.md), `h0`, `omega_f` [rad/s];
/// `force_axes` picks the axes that track force (the others hold the first pose seen);
/// the orientation is held with `rotational_stiffness` (default 100 N·m/rad) and
/// `rotational_damping` (default 10 N·m·s/rad).
#[pyclass(
    name = "AdaptiveForceTracking",
    module = "impedance_control._impedance"
)]
pub struct PyAdaptiveForceTracking {
    pub(crate) model: Model,
    pub(crate) data: Data,
    pub(crate) law: control::AdaptiveForceTracking,
}

#[pymethods]
impl PyAdaptiveForceTracking {
    #[new]
    #[pyo3(signature = (model, *, stiffness, mass, alpha, h0, omega_f, damping_ratio=0.5, rotational_stiffness=None, rotational_damping=None, force_axes=(true, false, false), min_force=0.5, joint_damping=0.0, frame=None, limits=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: &PyModel,
        stiffness: &Bound<'_, PyAny>,
        mass: &Bound<'_, PyAny>,
        alpha: f64,
        h0: f64,
        omega_f: f64,
        damping_ratio: f64,
        rotational_stiffness: Option<&Bound<'_, PyAny>>,
        rotational_damping: Option<&Bound<'_, PyAny>>,
        force_axes: (bool, bool, bool),
        min_force: f64,
        joint_damping: f64,
        frame: Option<&Bound<'_, PyAny>>,
        limits: Option<PyRef<'_, PySafetyLimits>>,
    ) -> PyResult<Self> {
        let m = model.model.clone();
        let params = AdaptiveForceParams {
            alpha,
            h0,
            omega_f,
            stiffness: scalar_or_vec::<3>(stiffness, "stiffness")?,
            mass: scalar_or_vec::<3>(mass, "mass")?,
            damping_ratio,
            rotational_stiffness: rotational_stiffness.map_or(Ok(Vector3::repeat(100.0)), |k| {
                scalar_or_vec::<3>(k, "rotational_stiffness")
            })?,
            rotational_damping: rotational_damping.map_or(Ok(Vector3::repeat(10.0)), |d| {
                scalar_or_vec::<3>(d, "rotational_damping")
            })?,
            force_axes: [force_axes.0, force_axes.1, force_axes.2],
            min_force,
            joint_damping,
        };
        let frame = crate::args::frame(&m, frame)?;
        let mut law = control::AdaptiveForceTracking::new(&m, frame, params).py()?;
        if let Some(l) = limits_for(limits, m.nv())? {
            law = law.with_limits(l);
        }
        Ok(PyAdaptiveForceTracking {
            data: Data::new(&m),
            model: m,
            law,
        })
    }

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

    /// Attach a `Payload` to the law's model (`None`: remove it).
    #[pyo3(signature = (payload))]
    fn set_payload(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = crate::control::runtime::payload_arg)] payload: Option<
            PyRef<'_, PyPayload>,
        >,
    ) -> PyResult<()> {
        super::runtime::set_payload(py, &mut self.model, payload)
    }

    /// Restart the adaptation (`G_pf = 0`, filter at 0, hold pose taken again).
    fn reset(&mut self) {
        self.law.reset();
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
    type Law = control::AdaptiveForceTracking;
    fn parts(&mut self) -> (&Model, &mut Data, &mut Self::Law) {
        (&self.model, &mut self.data, &mut self.law)
    }
    fn run_reference(&self, args: &RunArgs<'_, '_>) -> PyResult<ForceReference> {
        Ok(ForceReference::track(vec_n::<3>(
            RunArgs::need(args.f_d, "f_d")?,
            "f_d",
        )?))
    }
}
