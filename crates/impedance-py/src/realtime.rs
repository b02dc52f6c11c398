//! `RealtimeLoop`: S0's law and the simulator stepping in a Rust thread at 1 kHz while
//! Python sets the target and the stiffness and reads telemetry; the loop never takes the
//! GIL (see `impedance_sim::realtime`).

use crate::control::cartesian::{spring, PyCartesianImpedance};
use crate::convert::{out_pose, out_vec, pose};
use crate::errors::{non_finite, parameter, IntoPy};
use crate::sim::PySim;
use impedance_core::control::{CartesianImpedance, CartesianImpedanceGains, PoseReference};
use impedance_core::spring::SpatialSpring;
use impedance_core::Data;
use impedance_sim::realtime::{Histogram, LoopOptions, LoopStats, RealtimeLoop, SimArm};
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params, WallScene};
use nalgebra::{Isometry3, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A Cartesian impedance and a simulated robot in a Rust thread, paced at the scene's period
/// (`paced=True`) or as fast as possible, until `stop()` or `max_steps` periods. Without
/// `sim`, the scene is paper S0's kinova-wall (the Gen3 before a soft skin) and `controller`
/// a `CartesianImpedance` for the Gen3 (default: the scenario's gains, K_t = 125 N/m,
/// K_o = 10 N·m/rad, D = 5). With `sim` (your own `Sim`; the loop takes its scene, so the
/// `Sim` cannot be used afterwards), `controller` is required, for that robot. The law is
/// copied. The target starts at `home` (`(4, 4)`, the controlled frame's pose at the start, in
/// the robot's base frame, like targets and telemetry); `set_target` and `set_stiffness`
/// take effect at the next period; `telemetry()` reads the last one. The loop holds no GIL: Python may compute,
/// allocate and collect garbage at any rate meanwhile. Use it as a context manager, or call
/// `stop()`, which returns the loop's period statistics.
#[pyclass(name = "RealtimeLoop", module = "impedance_control._impedance")]
pub struct PyRealtimeLoop {
    inner: RealtimeLoop<CartesianImpedance>,
    home: Isometry3<f64>,
    goal: Option<Isometry3<f64>>,
    dt: f64,
    result: Option<LoopStats>,
}

fn check_joints(law: usize, robot: usize) -> PyResult<()> {
    if law == robot {
        Ok(())
    } else {
        Err(parameter(format!(
            "the controller is for {law} joints, the robot has {robot}"
        )))
    }
}

fn scenario_law(w: &WallScene, p: &Params) -> PyResult<CartesianImpedance> {
    let model = &w.scene.robots[0].model;
    let spring = SpatialSpring::diagonal(Vector3::repeat(p.k_t), Vector3::repeat(p.k_o)).py()?;
    let gains = CartesianImpedanceGains::new(spring, &vec![p.joint_damping; model.nv()]).py()?;
    CartesianImpedance::new(model, model.ee_frame(), gains).py()
}

#[pymethods]
impl PyRealtimeLoop {
    #[new]
    #[pyo3(signature = (*, controller=None, sim=None, paced=true, max_steps=None))]
    fn new(
        controller: Option<PyRef<'_, PyCartesianImpedance>>,
        sim: Option<PyRefMut<'_, PySim>>,
        paced: bool,
        max_steps: Option<u64>,
    ) -> PyResult<Self> {
        if max_steps == Some(0) {
            return Err(parameter(
                "`max_steps` must be positive (or None: until stop())",
            ));
        }
        let (mut scene, law, goal) = match sim {
            Some(mut sim) => {
                let c = controller.ok_or_else(|| {
                    parameter("a RealtimeLoop over your own Sim needs its `controller`")
                })?;
                let nv = sim.nv()?;
                check_joints(c.model.nv(), nv)?;
                (sim.take_scene()?, c.law.clone(), None)
            }
            None => {
                let p = Params::default();
                let w = wall_scene(&p).py()?;
                let law = match controller {
                    Some(c) => {
                        check_joints(c.model.nv(), w.scene.robots[0].nv())?;
                        c.law.clone()
                    }
                    None => scenario_law(&w, &p)?,
                };
                (w.scene, law, Some(w.goal))
            }
        };
        let model = scene.robots[0].model.clone();
        let (mut q, mut qd) = (vec![0.0; model.nv()], vec![0.0; model.nv()]);
        scene.sense(0, &mut q, &mut qd);
        let home = impedance_core::frame_placement(&model, &mut Data::new(&model), &q, law.frame())
            .py()?;
        let dt = scene.config.dt;
        let options = LoopOptions {
            max_steps,
            ..LoopOptions::default()
        };
        let robot = SimArm::new(scene, paced).py()?;
        let inner = RealtimeLoop::start(robot, law, PoseReference::from(home), options).py()?;
        Ok(PyRealtimeLoop {
            inner,
            home,
            goal,
            dt,
            result: None,
        })
    }

    /// The tip pose at home `(4, 4)` (the first target).
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        out_pose(py, &self.home)
    }

    /// The kinova-wall scenario's goal, 5 cm inside the skin `(4, 4)` (`None` for your own
    /// `Sim`).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray2<f64>>> {
        self.goal.as_ref().map(|g| out_pose(py, g))
    }

    /// The control period [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Track `target` (`(4, 4)` homogeneous transform, finite) from the next period on.
    fn set_target(&self, target: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = pose(target, "target")?;
        if !x.to_homogeneous().iter().all(|v| v.is_finite()) {
            return Err(non_finite("`target` must be finite"));
        }
        self.inner.set_reference(PoseReference::from(x));
        Ok(())
    }

    /// Change the stiffness: `k_t` [N/m], `k_o` [N·m/rad], optional `k_c` [N/rad], each `(3,)`
    /// diagonal or `(3, 3)`; paid by the controller's energy tank if it has one.
    #[pyo3(signature = (*, k_t, k_o, k_c=None))]
    fn set_stiffness(
        &self,
        k_t: &Bound<'_, PyAny>,
        k_o: &Bound<'_, PyAny>,
        k_c: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        self.inner.set_stiffness(spring(k_t, k_o, k_c)?);
        Ok(())
    }

    /// The last published state: `t` [s], `steps`, `q`, `qd`, `tau` `(nv,)`,
    /// `tip_position` and `target_position` `(3,)`, `wrist` `(6,)` (the ideal contact
    /// wrench the law read, base axes), `missed_deadlines`,
    /// `max_jitter_us`, `running`. Raises the loop's error (e.g. `DivergedError`) if one
    /// stopped it.
    fn telemetry<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (t, error) = self.inner.telemetry();
        if error.is_some() {
            self.stop_inner(py)?;
        }
        let d = PyDict::new(py);
        d.set_item("t", t.t)?;
        d.set_item("steps", t.steps)?;
        d.set_item("q", out_vec(py, &t.q[..t.nv]))?;
        d.set_item("qd", out_vec(py, &t.qd[..t.nv]))?;
        d.set_item("tau", out_vec(py, &t.tau[..t.nv]))?;
        d.set_item("tip_position", out_vec(py, &t.tip))?;
        d.set_item("target_position", out_vec(py, &t.target))?;
        d.set_item("wrist", out_vec(py, &t.wrench))?;
        d.set_item("missed_deadlines", t.missed_deadlines)?;
        d.set_item("max_jitter_us", t.max_jitter_us)?;
        d.set_item("running", t.running)?;
        Ok(d)
    }

    /// Stop the loop and return its statistics: `steps`, `missed_deadlines`, and
    /// `period_jitter_us` (`|period − dt|`), `lateness_us` (start after the deadline) and
    /// `control_us` (the law's update), each a dict of `p50`, `p99`, `p999`, `max` [µs].
    /// Raises the error that stopped the loop, if any. Calling it again returns the same.
    fn stop<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let stats = self.stop_inner(py)?;
        let d = PyDict::new(py);
        d.set_item("steps", stats.steps)?;
        d.set_item("missed_deadlines", stats.missed_deadlines)?;
        d.set_item("period_jitter_us", quantiles(py, &stats.jitter)?)?;
        d.set_item("lateness_us", quantiles(py, &stats.lateness)?)?;
        d.set_item("control_us", quantiles(py, &stats.control)?)?;
        Ok(d)
    }

    /// The running loop (`with RealtimeLoop() as loop:`).
    fn __enter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// Stop the loop and join its thread when the `with` block ends (also on an exception).
    #[pyo3(signature = (*_args))]
    fn __exit__(
        &mut self,
        py: Python<'_>,
        _args: &Bound<'_, pyo3::types::PyTuple>,
    ) -> PyResult<bool> {
        self.stop_inner(py)?;
        Ok(false)
    }
}

impl PyRealtimeLoop {
    fn stop_inner(&mut self, py: Python<'_>) -> PyResult<LoopStats> {
        if let Some(s) = &self.result {
            return Ok(s.clone());
        }
        let inner = &mut self.inner;
        let stats = py.detach(|| inner.stop()).py()?;
        self.result = Some(stats.clone());
        Ok(stats)
    }
}

fn quantiles<'py>(py: Python<'py>, h: &Histogram) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("p50", h.quantile(0.5))?;
    d.set_item("p99", h.quantile(0.99))?;
    d.set_item("p999", h.quantile(0.999))?;
    d.set_item("max", h.max())?;
    d.set_item("count", h.count())?;
    Ok(d)
}
