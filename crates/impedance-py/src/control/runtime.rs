//! What a robot changes at run time, shared by the law classes: a payload on the law's model
//! and the axes of a Cartesian stiffness.

use crate::convert::{square_or_diag, vec_n};
use crate::errors::{parameter, IntoPy};
use impedance_core::control::params::Axes;
use impedance_core::control::StiffnessFrame;
use impedance_core::model::{Payload, PayloadGravity};
use impedance_core::Model;
use nalgebra::Matrix3;
use pyo3::prelude::*;

/// A tool or payload: `mass` [kg], centre of mass `com` `(3,)` [m] and `inertia` `(3,)`
/// diagonal or `(3, 3)` about it [kg·m²] (default zero), in the axes of `frame` (a frame name
/// or index; default: the end effector). `firmware_compensates_gravity=True` for robots whose
/// controller compensates a configured load (libfranka's `setLoad`, Kortex): the payload stays
/// in the model's inertia but its weight leaves our gravity compensation. Give it to a law's
/// or a model's `set_payload`.
#[pyclass(name = "Payload", module = "impedance_control._impedance", frozen)]
pub struct PyPayload {
    payload: Payload,
    frame: Option<Py<PyAny>>,
    gravity: PayloadGravity,
}

#[pymethods]
impl PyPayload {
    #[new]
    #[pyo3(signature = (*, mass, com, inertia=None, frame=None, firmware_compensates_gravity=false))]
    fn new(
        #[pyo3(from_py_with = crate::args::real)] mass: f64,
        com: &Bound<'_, PyAny>,
        inertia: Option<&Bound<'_, PyAny>>,
        frame: Option<Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::args::flag)] firmware_compensates_gravity: bool,
    ) -> PyResult<Self> {
        Ok(PyPayload {
            payload: Payload {
                mass,
                com: vec_n::<3>(com, "com")?,
                inertia: match inertia {
                    Some(i) => square_or_diag::<3>(i, "inertia")?,
                    None => Matrix3::zeros(),
                },
            },
            frame: frame.map(Bound::unbind),
            gravity: if firmware_compensates_gravity {
                PayloadGravity::Firmware
            } else {
                PayloadGravity::Compensated
            },
        })
    }

    /// Mass [kg].
    #[getter]
    fn mass(&self) -> f64 {
        self.payload.mass
    }

    /// Whether the robot's firmware compensates the payload's weight.
    #[getter]
    fn firmware_compensates_gravity(&self) -> bool {
        self.gravity == PayloadGravity::Firmware
    }
}

/// Set `payload` on `model` (`None`: remove any payload); the model is unchanged on error.
pub(crate) fn set_payload(
    py: Python<'_>,
    model: &mut Model,
    payload: Option<PyRef<'_, PyPayload>>,
) -> PyResult<()> {
    let Some(p) = payload else {
        model.clear_payload();
        return Ok(());
    };
    let frame = crate::args::frame(model, p.frame.as_ref().map(|f| f.bind(py)))?;
    model.set_payload(frame, &p.payload, p.gravity).py()
}

/// A stiffness frame from `"tip"`, `"base"`, or a user frame's orientation in the base (a
/// `(3, 3)` rotation, a `(4, 4)` pose, a quaternion): the description's `Axes` and its rule.
pub(crate) fn stiffness_frame(obj: &Bound<'_, PyAny>) -> PyResult<StiffnessFrame> {
    let axes: Axes = crate::params::value(obj, "stiffness_frame")?;
    axes.resolve().py()
}

/// A [`PyPayload`] argument, or `None` for no payload (`#[pyo3(from_py_with = …)]`).
pub fn payload_arg<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<PyRef<'py, PyPayload>>> {
    if obj.is_none() {
        return Ok(None);
    }
    obj.extract::<PyRef<'py, PyPayload>>()
        .map(Some)
        .map_err(|_| {
            parameter(format!(
                "expected a Payload or None, got {}",
                crate::args::type_name(obj)
            ))
        })
}
