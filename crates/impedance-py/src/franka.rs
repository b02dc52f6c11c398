//! `Franka`: a Franka robot (FR3, Panda) over FCI, as a robot for `RealtimeLoop(robot=...)`
//! (see `impedance_franka`).

use crate::errors::{parameter, IntoPy};
use crate::model::PyModel;
use impedance_franka::{Franka, FrankaOptions, Realtime};
use impedance_sim::realtime::RealtimeRobot;
use pyo3::prelude::*;

/// A connected Franka at `address` (`"HOST"` or `"HOST:PORT"`; FCI's port is 1337). Its
/// `model` is the robot's own (the URDF it serves, or `urdf`, a path, with the frame
/// `impedance_ee` at the flange's `F_T_EE`), without gravity: the robot compensates it, so a
/// law built on this model never adds it twice. `realtime`: `"auto"` (ignore real-time
/// scheduling on loopback, enforce it elsewhere), `"enforce"` or `"ignore"`. Connection and
/// robot errors raise `RobotError` (its `fault` says which). Give it to
/// `RealtimeLoop(robot=..., controller=...)`, which then owns the connection.
#[pyclass(name = "Franka", module = "impedance_control._impedance")]
pub struct PyFranka {
    pub(crate) robot: Option<Franka>,
    address: String,
}

impl PyFranka {
    /// The robot, taken out (a `RealtimeLoop` runs it in its thread).
    pub(crate) fn take(&mut self) -> PyResult<Franka> {
        self.robot.take().ok_or_else(given_away)
    }

    fn robot(&self) -> PyResult<&Franka> {
        self.robot.as_ref().ok_or_else(given_away)
    }
}

fn given_away() -> PyErr {
    parameter("this Franka was given to a RealtimeLoop, which owns its connection now")
}

#[pymethods]
impl PyFranka {
    #[new]
    #[pyo3(signature = (address, *, realtime="auto", urdf=None))]
    fn new(
        py: Python<'_>,
        address: &str,
        realtime: &str,
        urdf: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        let realtime = match realtime {
            "auto" => Realtime::Auto,
            "enforce" => Realtime::Enforce,
            "ignore" => Realtime::Ignore,
            other => {
                return Err(parameter(format!(
                    "`realtime` must be \"auto\", \"enforce\" or \"ignore\", not {other:?}"
                )))
            }
        };
        let urdf = match urdf {
            Some(p) => Some(std::fs::read_to_string(&p).map_err(|e| {
                crate::errors::raise("MissingFileError", format!("`{}`: {e}", p.display()))
            })?),
            None => None,
        };
        let options = FrankaOptions { realtime, urdf };
        let robot = py.detach(|| Franka::connect(address, &options)).py()?;
        Ok(PyFranka {
            robot: Some(robot),
            address: address.to_string(),
        })
    }

    /// The address connected to.
    #[getter]
    fn address(&self) -> String {
        self.address.clone()
    }

    /// The robot's model, without gravity (build the controller on it).
    #[getter]
    fn model(&self) -> PyResult<PyModel> {
        Ok(PyModel::wrap(self.robot()?.model().clone()))
    }

    /// The control period [s].
    #[getter]
    fn dt(&self) -> PyResult<f64> {
        Ok(self.robot()?.dt())
    }

    fn __repr__(&self) -> String {
        format!("Franka({:?})", self.address)
    }
}
