//! The one pattern every law's Python class follows: the class holds its model, a reusable
//! `Data` and the core law; [`PyLaw`] exposes them, [`step`] runs one update through the core's
//! [`ControlLaw`], and [`run_in_sim`] drives any of them in a `Sim` (through the simulator's one
//! adapter, `LawController`).

use super::state_args;
use crate::errors::IntoPy;
use impedance_core::control::{ControlLaw, RobotState};
use impedance_core::spatial::Wrench;
use impedance_core::{Data, Model};
use impedance_sim::law::{constant, LawController, LoggedLaw};
use pyo3::prelude::*;

/// A Python class wrapping a single-arm core law: its model, workspace and law
/// (`law_class!` makes it).
pub(crate) trait Held {
    /// The core law.
    type Law: LoggedLaw<Plant = Model> + Clone;
    /// Model, workspace and law.
    fn parts(&mut self) -> (&Model, &mut Data, &mut Self::Law);
}

/// A single-arm law class as `Sim.run` drives it.
pub(crate) trait PyLaw: Held {
    /// The reference a `Sim.run` holds it at, from `Sim.run`'s keyword arguments.
    fn run_reference(
        &self,
        args: &RunArgs<'_, '_>,
    ) -> PyResult<<Self::Law as ControlLaw>::Reference>;
}

/// A single-arm law's class: the struct (`model`, `data`, `law`), and the methods every such
/// class has, from the law's description — the constructor taking its keywords, `params`,
/// `set_params`, `set_payload`, `reset`, `feed_reference`, `stop` — in a `#[pymethods]` block of their own; the class's own methods
/// (`update`, its run-time setters) are in its file.
macro_rules! law_class {
    ($(#[$doc:meta])* $ty:ident($class:literal, $law:ty)) => {
        $(#[$doc])*
        #[pyo3::pyclass(name = $class, module = "impedance_control._impedance")]
        pub struct $ty {
            pub(crate) model: impedance_core::Model,
            pub(crate) data: impedance_core::Data,
            pub(crate) law: $law,
        }

        #[pyo3::pymethods]
        impl $ty {
            #[new]
            #[pyo3(signature = (model, **params))]
            fn new(
                py: pyo3::Python<'_>,
                model: &crate::model::PyModel,
                params: Option<&pyo3::Bound<'_, pyo3::types::PyDict>>,
            ) -> pyo3::PyResult<Self> {
                let law = crate::params::build(py, $class, &model.model, params)?;
                Ok($ty {
                    data: impedance_core::Data::new(&model.model),
                    model: model.model.clone(),
                    law,
                })
            }

            /// The law's parameters now (its keywords, with run-time changes): a dict the
            /// constructor takes back (`Law(model, **law.params)`).
            #[getter]
            fn params<'py>(
                &self,
                py: pyo3::Python<'py>,
            ) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::PyAny>> {
                use impedance_core::control::params::Described;
                crate::params::to_dict(py, &self.law.params())
            }

            /// Change the running law by keyword (`law.set_params(k_t=800.0)`), keeping its
            /// state: each keyword replaces its value in `params` (`None`: the default), and
            /// each changed run-time field goes through the law's own run-time change (a
            /// stiffness paid by the tank, a posture moved, the limits replaced). A keyword
            /// only construction sets raises `ParameterError` naming it; nothing changes on
            /// an error. Not for a tight loop (it builds a law); a law's typed setters
            /// (`set_stiffness`, …) are.
            #[pyo3(signature = (**changes))]
            fn set_params(
                &mut self,
                py: pyo3::Python<'_>,
                changes: Option<&pyo3::Bound<'_, pyo3::types::PyDict>>,
            ) -> pyo3::PyResult<()> {
                crate::params::set(py, $class, &self.model, &mut self.law, changes)
            }

            /// Attach a `Payload` to the law's model (`None`: remove it).
            #[pyo3(signature = (payload))]
            fn set_payload(
                &mut self,
                py: pyo3::Python<'_>,
                #[pyo3(from_py_with = crate::control::runtime::payload_arg)] payload: Option<
                    pyo3::PyRef<'_, crate::control::runtime::PyPayload>,
                >,
            ) -> pyo3::PyResult<()> {
                crate::control::runtime::set_payload(py, &mut self.model, payload)
            }

            /// Forget the law's memory: filters, tank level, integrals, the adaptation,
            /// pending changes, the safety layer's rate-limit history, the supervision's
            /// observer, reactions, watchdog clock and stop.
            fn reset(&mut self) {
                impedance_core::control::ControlLaw::reset(&mut self.law);
            }

            /// A new reference has arrived: the watchdog of the law's `supervision` starts
            /// its clock again (nothing without a supervision). Call it whenever the policy
            /// delivers a reference; a reference older than the watchdog's `timeout` [s] is
            /// held or stopped on (flags `reference_stale`, `stopping`).
            fn feed_reference(&mut self) {
                impedance_core::control::ControlLaw::feed_reference(&mut self.law);
            }

            /// Begin the damping-only stop of the law's `supervision` now: the torque ramps
            /// over its `ramp_time` [s] into `g(q) − D q̇` (flags `stopping`, then `stopped`
            /// at rest); `reset` ends it. Raises `ParameterError` without a supervision.
            fn stop(&mut self) -> pyo3::PyResult<()> {
                if impedance_core::control::ControlLaw::stop(&mut self.law) {
                    Ok(())
                } else {
                    Err(crate::errors::parameter(
                        "stop: the law has no supervision (pass `supervision=` to build it)",
                    ))
                }
            }
        }

        impl crate::control::law::Held for $ty {
            type Law = $law;
            fn parts(
                &mut self,
            ) -> (&impedance_core::Model, &mut impedance_core::Data, &mut $law) {
                (&self.model, &mut self.data, &mut self.law)
            }
        }
    };
}
pub(crate) use law_class;

/// `Sim.run`'s reference arguments.
pub(crate) struct RunArgs<'a, 'py> {
    pub target: Option<&'a Bound<'py, PyAny>>,
    pub desired_wrench: Option<&'a Bound<'py, PyAny>>,
    pub q_d: Option<&'a Bound<'py, PyAny>>,
    pub f_d: Option<&'a Bound<'py, PyAny>>,
}

impl<'a, 'py> RunArgs<'a, 'py> {
    /// The argument `what`, which this law needs.
    pub fn need(o: Option<&'a Bound<'py, PyAny>>, what: &str) -> PyResult<&'a Bound<'py, PyAny>> {
        o.ok_or_else(|| crate::errors::parameter(format!("this controller needs `{what}`")))
    }
}

/// One update of `w`'s law at `q`, `qd` `(nv,)` with measured `wrench`.
pub(crate) fn step<W: PyLaw>(
    w: &mut W,
    q: &Bound<'_, PyAny>,
    qd: &Bound<'_, PyAny>,
    wrench: Wrench,
    reference: &<W::Law as ControlLaw>::Reference,
    dt: f64,
) -> PyResult<<W::Law as ControlLaw>::Output> {
    let (model, data, law) = w.parts();
    let (q, qd) = state_args(q, qd, model.nv())?;
    let state = RobotState::new(q.as_slice(), qd.as_slice()).with_wrench(wrench);
    law.update(model, data, &state, reference, dt).py()
}

/// Drive `sim`'s robot with `w`'s law (its own model, at a constant reference) for `options`;
/// the law's state after the run is written back into `w`.
pub(crate) fn run_in_sim<W: PyLaw>(
    w: &mut W,
    args: &RunArgs<'_, '_>,
    scene: &mut impedance_sim::Scene,
    options: &impedance_sim::RunOptions,
    hook: &mut impedance_sim::runner::StepHook<'_>,
) -> PyResult<()>
where
    <W::Law as ControlLaw>::Reference: Clone + 'static,
    <W::Law as ControlLaw>::Output: Clone,
{
    let reference = w.run_reference(args)?;
    let (model, _, law) = w.parts();
    let (model, law) = (model.clone(), law.clone());
    let mut ctl = LawController::new(scene, law, constant(reference))
        .py()?
        .with_plant(model)
        .py()?;
    // The run holds no Python object (the scene, the law and the hook are plain Rust), so it
    // runs with the GIL released; Ctrl-C reaches it through `options.poll`.
    let job = GilFree((&mut *scene, &mut ctl, &mut *hook));
    let result = Python::attach(|py| {
        py.detach(move || {
            let job = job;
            let GilFree((scene, ctl, hook)) = job;
            impedance_sim::run(scene, ctl, options, Some(hook))
        })
    });
    *w.parts().2 = ctl.into_law();
    result.py().map(|_| ())
}

/// Rust values that hold no Python object, moved into `Python::detach` (which runs them on
/// this same thread, without the GIL).
struct GilFree<T>(T);

// SAFETY: `detach` runs its closure synchronously on the calling thread, so nothing crosses a
// thread; `Send` is asked for only to keep GIL-bound Python objects out of GIL-free code, and
// the wrapped scene, controller and hook contain none (they are the simulator's Rust types and
// the recording buffers).
#[allow(unsafe_code)]
unsafe impl<T> Send for GilFree<T> {}
