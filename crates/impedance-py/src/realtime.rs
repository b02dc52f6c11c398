//! `RealtimeLoop`: S0's law and the simulator stepping in a Rust thread at 1 kHz while
//! Python sets the target and the stiffness and reads telemetry; the loop never takes the
//! GIL (see `impedance_sim::realtime`).

use crate::control::cartesian::{spring, PyCartesianImpedance};
use crate::convert::{out_pose, out_vec, pose};
use crate::errors::{non_finite, parameter, IntoPy};
use crate::franka::PyFranka;
use crate::sim::PySim;
use impedance_core::control::{CartesianImpedance, CartesianImpedanceGains, PoseReference};
use impedance_core::spring::SpatialSpring;
use impedance_core::Data;
use impedance_sim::realtime::{
    Histogram, LoopOptions, LoopStats, Reading, RealtimeLoop, RealtimeRobot, SimArm, StopCause,
};
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params, WallScene};
use nalgebra::{Isometry3, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A Cartesian impedance and a robot in a Rust thread, one law step per robot period, until
/// `stop()` or `max_steps` periods. The robot is simulated — paced at the scene's period
/// (`paced=True`) or as fast as possible — or a real one (`robot`, a `Franka`, whose own
/// 1 kHz clock paces the loop; the loop takes its connection). Without `sim` or `robot`, the
/// scene is paper S0's kinova-wall (the Gen3 before a soft skin) and `controller` a
/// `CartesianImpedance` for the Gen3 (default: the scenario's gains, K_t = 125 N/m,
/// K_o = 10 N·m/rad, D = 5). With `sim` (your own `Sim`; the loop takes its scene, so the
/// `Sim` cannot be used afterwards) or `robot`, `controller` is required, for that robot (for
/// a Franka, built on `robot.model`). The law is copied. The target starts at `home` (`(4, 4)`,
/// the controlled frame's pose at the start, in the robot's base frame, like targets and
/// telemetry); `set_target` and `set_stiffness` take effect at the next period; `telemetry()`
/// reads the last one. Every command is held to the robot's limits (a Franka's: effort and
/// 1000 N·m/s). `stop()`, the end of `max_steps` or an error end in a calm stop: the torque
/// blends into damping only (plus gravity for a simulated robot) and the loop finishes when
/// the arm is still. The loop holds no GIL: Python may compute, allocate and collect garbage
/// at any rate meanwhile. Use it as a context manager, or call `stop()`, which returns the
/// loop's statistics.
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
    #[pyo3(signature = (*, controller=None, sim=None, robot=None, paced=true, max_steps=None))]
    fn new(
        py: Python<'_>,
        controller: Option<PyRef<'_, PyCartesianImpedance>>,
        sim: Option<PyRefMut<'_, PySim>>,
        robot: Option<PyRefMut<'_, PyFranka>>,
        paced: bool,
        max_steps: Option<u64>,
    ) -> PyResult<Self> {
        if max_steps == Some(0) {
            return Err(parameter(
                "`max_steps` must be positive (or None: until stop())",
            ));
        }
        let options = LoopOptions {
            max_steps,
            ..LoopOptions::default()
        };
        match (sim, robot) {
            (Some(_), Some(_)) => Err(parameter("give a RealtimeLoop `sim` or `robot`, not both")),
            (None, Some(mut robot)) => {
                let c = controller.ok_or_else(|| {
                    parameter(
                        "a RealtimeLoop on a robot needs its `controller` (built on `robot.model`)",
                    )
                })?;
                check_joints(
                    c.model.nv(),
                    robot.robot.as_ref().map_or(0, |r| r.model().nv()),
                )?;
                let law = c.law.clone();
                let franka = robot.take()?;
                py.detach(|| begin(franka, law, None, options)).py()
            }
            (Some(mut sim), None) => {
                let c = controller.ok_or_else(|| {
                    parameter("a RealtimeLoop over your own Sim needs its `controller`")
                })?;
                let nv = sim.nv()?;
                check_joints(c.model.nv(), nv)?;
                let arm = SimArm::new(sim.take_scene()?, paced).py()?;
                begin(arm, c.law.clone(), None, options).py()
            }
            (None, None) => {
                let p = Params::default();
                let w = wall_scene(&p).py()?;
                let law = match controller {
                    Some(c) => {
                        check_joints(c.model.nv(), w.scene.robots[0].nv())?;
                        c.law.clone()
                    }
                    None => scenario_law(&w, &p)?,
                };
                let arm = SimArm::new(w.scene, paced).py()?;
                begin(arm, law, Some(w.goal), options).py()
            }
        }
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
        d.set_item("stopping", t.stopping)?;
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
        d.set_item("stop_steps", stats.stop_steps)?;
        d.set_item("stopped_still", stats.stopped_still)?;
        d.set_item(
            "cause",
            match stats.cause {
                StopCause::Running => "running",
                StopCause::Requested => "requested",
                StopCause::Finished => "finished",
                StopCause::Error => "error",
            },
        )?;
        d.set_item("limited_steps", stats.limited_steps)?;
        d.set_item("peak_torque_rate_nm_s", stats.peak_torque_rate)?;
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

/// Start `law` on `robot` from where it is now (the first target: its tip pose).
fn begin<R: RealtimeRobot>(
    mut robot: R,
    law: CartesianImpedance,
    goal: Option<Isometry3<f64>>,
    options: LoopOptions,
) -> impedance_sim::Result<PyRealtimeLoop> {
    let model = robot.model().clone();
    let nv = model.nv();
    let mut now = Reading::new(nv);
    robot.read_now(&mut now)?;
    let home =
        impedance_core::frame_placement(&model, &mut Data::new(&model), &now.q[..nv], law.frame())?;
    let dt = robot.dt();
    let inner = RealtimeLoop::start(robot, law, PoseReference::from(home), options)?;
    Ok(PyRealtimeLoop {
        inner,
        home,
        goal,
        dt,
        result: None,
    })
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
