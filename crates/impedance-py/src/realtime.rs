//! `RealtimeLoop`: any single-arm law and a robot (our simulator or a Franka) stepping in a
//! Rust thread while Python sets the reference and the stiffness and reads telemetry; the loop
//! never takes the GIL (see `impedance_sim::realtime`; which law runs: `realtime_laws`).

use crate::control::cartesian::spring;
use crate::convert::{out_pose, out_vec, pose, scalar_or_vec, vector};
use crate::errors::{non_finite, parameter, IntoPy};
use crate::franka::PyFranka;
use crate::realtime_laws::{begin, each, hogan_at, law_of, Law, Running};
use crate::sim::PySim;
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ForceReference, JointReference, PoseReference,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::Vector6;
use impedance_sim::realtime::{
    Histogram, LoopOptions, LoopStats, RealtimeRobot, SimArm, StopCause,
};
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params, WallScene};
use nalgebra::{Isometry3, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A control law and a robot in a Rust thread, one law step per robot period, until
/// `stop()` or `max_steps` periods. `controller` is any single-arm law: `CartesianImpedance`
/// or `HoganImpedance` (steered with `set_target`, a pose, and `set_stiffness`), `JointPid` or
/// `NullspacePosture` (`set_joint_target`), `AdaptiveForceTracking` (`set_force_target`). The robot is simulated — paced at the scene's period
/// (`paced=True`) or as fast as possible — or a real one (`robot`, a `Franka`, whose own
/// 1 kHz clock paces the loop; the loop takes its connection). Without `sim` or `robot`, the
/// scene is paper S0's kinova-wall (the Gen3 before a soft skin) and `controller` a law for
/// the Gen3 (default: a `CartesianImpedance` with the scenario's gains, K_t = 125 N/m,
/// K_o = 10 N·m/rad, D = 5). With `sim` (your own `Sim`; the loop takes its scene, so the
/// `Sim` cannot be used afterwards) or `robot`, `controller` is required, for that robot (for
/// a Franka, built on `robot.model`). The law is copied. The reference starts where the robot
/// is (`home`, `(4, 4)`, the controlled frame's pose at the start, in the robot's base frame,
/// like targets and telemetry; joint laws: the joint positions there, the posture law: its
/// posture; S4: a held set-point); the setters take effect at the next period; `telemetry()`
/// reads the last one. Every command is held to the robot's limits (a Franka's: effort and
/// 1000 N·m/s). `stop()`, the end of `max_steps` or an error end in a calm stop: the torque
/// blends into damping only (plus gravity for a simulated robot) and the loop finishes when
/// the arm is still. The loop holds no GIL: Python may compute, allocate and collect garbage
/// at any rate meanwhile. Use it as a context manager, or call `stop()`, which returns the
/// loop's statistics. `reference_horizon` [s]: how long a moving target (`set_target` with
/// a `velocity` or an `acceleration`) is carried along its motion after it arrives, so a
/// stream slower than the loop moves smoothly between its samples (then it holds still where
/// it got to); 0 (the default): each target is held as it came.
#[pyclass(name = "RealtimeLoop", module = "impedance_control._impedance")]
pub struct PyRealtimeLoop {
    inner: Running,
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
    #[pyo3(signature = (*, controller=None, sim=None, robot=None, paced=true, max_steps=None, reference_horizon=0.0))]
    fn new(
        py: Python<'_>,
        controller: Option<&Bound<'_, PyAny>>,
        sim: Option<PyRefMut<'_, PySim>>,
        robot: Option<PyRefMut<'_, PyFranka>>,
        #[pyo3(from_py_with = crate::args::flag)] paced: bool,
        #[pyo3(from_py_with = crate::args::optional_count)] max_steps: Option<u64>,
        reference_horizon: f64,
    ) -> PyResult<Self> {
        if !(reference_horizon.is_finite() && reference_horizon >= 0.0) {
            return Err(parameter(
                "`reference_horizon` must be finite and ≥ 0 [s] (0: hold each target as it came)",
            ));
        }
        if max_steps == Some(0) {
            return Err(parameter(
                "`max_steps` must be positive (or None: until stop())",
            ));
        }
        let options = LoopOptions {
            max_steps,
            reference_horizon,
            ..LoopOptions::default()
        };
        let law = controller.map(law_of).transpose()?;
        let ((inner, home), goal, dt) = match (sim, robot) {
            (Some(_), Some(_)) => {
                return Err(parameter("give a RealtimeLoop `sim` or `robot`, not both"))
            }
            (None, Some(mut robot)) => {
                let (law, nv) = law.ok_or_else(|| {
                    parameter(
                        "a RealtimeLoop on a robot needs its `controller` (built on `robot.model`)",
                    )
                })?;
                check_joints(nv, robot.robot.as_ref().map_or(0, |r| r.model().nv()))?;
                let franka = robot.take()?;
                let dt = franka.dt();
                (py.detach(|| begin(franka, law, options)).py()?, None, dt)
            }
            (Some(mut sim), None) => {
                let (law, nv) = law.ok_or_else(|| {
                    parameter("a RealtimeLoop over your own Sim needs its `controller`")
                })?;
                check_joints(nv, sim.nv()?)?;
                let arm = SimArm::new(sim.take_scene()?, paced).py()?;
                let dt = arm.scene().config.dt;
                (begin(arm, law, options).py()?, None, dt)
            }
            (None, None) => {
                let p = Params::default();
                let w = wall_scene(&p).py()?;
                let law = match law {
                    Some((law, nv)) => {
                        check_joints(nv, w.scene.robots[0].nv())?;
                        law
                    }
                    None => Law::Cartesian(scenario_law(&w, &p)?),
                };
                let arm = SimArm::new(w.scene, paced).py()?;
                let dt = arm.scene().config.dt;
                (begin(arm, law, options).py()?, Some(w.goal), dt)
            }
        };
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

    /// Track `target` (`(4, 4)` homogeneous transform, finite) from the next period on
    /// (`CartesianImpedance`, `HoganImpedance`), moving with `velocity` `(6,)` `[v; ω]`
    /// [m/s, rad/s] and `acceleration` `(6,)` `[a; α]` [m/s², rad/s²] (world axes, default
    /// zero: at rest there; no desired force). A stream slower than the loop: with the
    /// loop's `reference_horizon` the target is carried along its motion between samples.
    /// The motion reaches S0 through its damping and, with `feedforward=True` or
    /// `mode="osc"`, its feed-forward. Every setter raises `ParameterError` once the loop has
    /// stopped (nothing would apply it).
    #[pyo3(signature = (target, *, velocity=None, acceleration=None))]
    fn set_target(
        &self,
        target: &Bound<'_, PyAny>,
        velocity: Option<&Bound<'_, PyAny>>,
        acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let x = finite_pose(target)?;
        let v = crate::control::twist_arg(velocity, "velocity")?;
        let a = crate::control::twist_arg(acceleration, "acceleration")?;
        if !v
            .to_vector6()
            .iter()
            .chain(a.to_vector6().iter())
            .all(|x| x.is_finite())
        {
            return Err(non_finite("velocity and acceleration must be finite"));
        }
        match &self.inner {
            Running::Cartesian(l) => l.set_reference(PoseReference::new(x, v, a)),
            Running::Hogan(l) => {
                let mut r = hogan_at(x);
                r.twist = v;
                r.acceleration = a;
                l.set_reference(r)
            }
            _ => return Err(wrong_setter("set_target")),
        }
        .py()
    }

    /// The pose (`(4, 4)`, finite) the loop switches to, from the next period, when a reaction
    /// of the law's `supervision` first fires (a `report` reaction: the law goes on tracking
    /// it; e.g. retreat on contact within one period, not at the policy's rate). From then on
    /// the loop keeps it and `set_target` raises (telemetry `switched`); a new loop starts
    /// afresh (`CartesianImpedance`, `HoganImpedance`).
    fn set_reaction_target(&self, target: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = finite_pose(target)?;
        match &self.inner {
            Running::Cartesian(l) => l.set_reaction_reference(PoseReference::from(x)),
            Running::Hogan(l) => l.set_reaction_reference(hogan_at(x)),
            _ => return Err(wrong_setter("set_reaction_target")),
        }
        .py()
    }

    /// Track joint positions `q_d` `(nv,)` [rad] (and velocities `qd_d`, default zero) from the
    /// next period on (`JointPid`, `NullspacePosture`).
    #[pyo3(signature = (q_d, *, qd_d=None))]
    fn set_joint_target(
        &self,
        q_d: &Bound<'_, PyAny>,
        qd_d: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let nv = each!(&self.inner, l => l.model().nv());
        let q = vector(q_d, "q_d", Some(nv))?;
        let qd = match qd_d {
            Some(v) => vector(v, "qd_d", Some(nv))?.as_slice().to_vec(),
            None => vec![0.0; nv],
        };
        if !q.as_slice().iter().chain(&qd).all(|v| v.is_finite()) {
            return Err(non_finite("`q_d` and `qd_d` must be finite"));
        }
        let r = JointReference::new(q.as_slice(), &qd).py()?;
        match &self.inner {
            Running::Pid(l) => l.set_reference(r),
            Running::Posture(l) => l.set_reference(r),
            _ => return Err(wrong_setter("set_joint_target")),
        }
        .py()
    }

    /// Track the contact force `f_d` `(3,)` [N] from the next period on
    /// (`AdaptiveForceTracking`).
    fn set_force_target(&self, f_d: &Bound<'_, PyAny>) -> PyResult<()> {
        let f = vector(f_d, "f_d", Some(3))?;
        let f = Vector3::from_column_slice(f.as_slice());
        if !f.iter().all(|v| v.is_finite()) {
            return Err(non_finite("`f_d` must be finite"));
        }
        match &self.inner {
            Running::Force(l) => l.set_reference(ForceReference::track(f)),
            _ => return Err(wrong_setter("set_force_target")),
        }
        .py()
    }

    /// Change the stiffness: `k_t` [N/m], `k_o` [N·m/rad], each `(3,)` diagonal or `(3, 3)`,
    /// and for `CartesianImpedance` an optional coupling `k_c` [N/rad]; paid by the
    /// controller's energy tank if it has one. `HoganImpedance` takes diagonals only (`(3,)`
    /// or a scalar each).
    #[pyo3(signature = (*, k_t, k_o, k_c=None))]
    fn set_stiffness(
        &self,
        k_t: &Bound<'_, PyAny>,
        k_o: &Bound<'_, PyAny>,
        k_c: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        match &self.inner {
            Running::Cartesian(l) => l.set_stiffness(spring(k_t, k_o, k_c)?),
            Running::Hogan(l) => {
                if k_c.is_some() {
                    return Err(parameter("HoganImpedance has no coupling stiffness `k_c`"));
                }
                let (t, o) = (
                    scalar_or_vec::<3>(k_t, "k_t")?,
                    scalar_or_vec::<3>(k_o, "k_o")?,
                );
                let d = Vector6::new(t[0], t[1], t[2], o[0], o[1], o[2]);
                if !d.iter().all(|k| k.is_finite() && *k >= 0.0) {
                    return Err(parameter("stiffness must be finite and non-negative"));
                }
                l.set_stiffness(d)
            }
            _ => return Err(wrong_setter("set_stiffness")),
        }
        .py()
    }

    /// The last published state: `t` [s], `steps`, `q`, `qd`, `tau` `(nv,)`,
    /// `tip_position` and `target_position` `(3,)`, `wrist` `(6,)` (the ideal contact
    /// wrench the law read, base axes), `missed_deadlines`, `safe_torque_steps` (periods
    /// in which the law commanded its safe fallback torque instead of its own),
    /// `max_jitter_us`, `running`, `switched` (a reaction switched to the
    /// `set_reaction_target` pose). Raises the loop's error (e.g. `DivergedError`) if one
    /// stopped it.
    fn telemetry<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (t, error) = each!(&self.inner, l => l.telemetry());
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
        d.set_item("safe_torque_steps", t.safe_torque_steps)?;
        d.set_item("max_jitter_us", t.max_jitter_us)?;
        d.set_item("stopping", t.stopping)?;
        d.set_item("running", t.running)?;
        d.set_item("switched", t.switched)?;
        Ok(d)
    }

    /// Stop the loop and return its statistics: `steps`, `missed_deadlines`, and
    /// `period_jitter_us` (`|period − dt|`), `lateness_us` (start after the deadline) and
    /// `control_us` (the law's update), each a dict of `p50`, `p99`, `p999`, `max` [µs],
    /// and `safe_torque_steps`. Raises the error that stopped the loop, if any. Calling it
    /// again returns the same.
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
        d.set_item("safe_torque_steps", stats.safe_torque_steps)?;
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

/// `target` as a pose, refused where not finite.
fn finite_pose(target: &Bound<'_, PyAny>) -> PyResult<nalgebra::Isometry3<f64>> {
    let x = pose(target, "target")?;
    if x.to_homogeneous().iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(non_finite("`target` must be finite"))
    }
}

/// The error for a setter the running law does not take.
fn wrong_setter(name: &str) -> PyErr {
    parameter(format!(
        "this controller is not steered with `{name}` (poses: set_target; joint laws: \
         set_joint_target; AdaptiveForceTracking: set_force_target)"
    ))
}

impl PyRealtimeLoop {
    fn stop_inner(&mut self, py: Python<'_>) -> PyResult<LoopStats> {
        if let Some(s) = &self.result {
            return Ok(s.clone());
        }
        let inner = &mut self.inner;
        let stats = py.detach(|| each!(inner, l => l.stop())).py()?;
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
