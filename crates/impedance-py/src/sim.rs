//! The simulator from Python: `Sim` for custom loops (the scenarios: `scenarios.rs`).

use crate::control::adaptive::PyAdaptiveForceTracking;
use crate::control::cartesian::{PyCartesianImpedance, PyHoganImpedance};
use crate::control::cooperative::PyCooperativeImpedance;
use crate::control::joint::{PyJointPid, PyNullspacePosture};
use crate::control::law::{run_in_sim, RunArgs};
use crate::convert::{out3, out6, out_pose, pose, vec_n, vector};
use crate::errors::{parameter, IntoPy};
use crate::interrupt::Watch;
use crate::model::PyModel;
use impedance_sim::env::PenaltySurface;
use impedance_sim::{Observation, RobotOptions, RunOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Vector3};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// Most steps one `Sim.run` records (each is kept in memory: ≈ 0.2 kB for a 7-DOF arm).
pub const MAX_RECORDED_STEPS: usize = 10_000_000;

/// A simulated robot for custom loops, built from our URDF (or `urdf` text), torque-driven,
/// with penalty surfaces to touch. `dt` [s] is the control period. The actuators deliver at
/// most the URDF effort limits (`actuator_saturation=False`: any finite torque). `physics`
/// chooses the engine that integrates the arm: `"core"` (the default: the core's own dynamics,
/// several times faster, and all a `Sim`'s penalty surfaces and pushes need) or `"rapier"`
/// (Rapier's multibody; the same results within the scenarios' tolerances, EXPERIMENTS.md
/// "Backends").
#[pyclass(name = "Sim", module = "impedance_control._impedance", unsendable)]
pub struct PySim {
    /// `None` once given to a `RealtimeLoop`.
    scene: Option<Scene>,
}

impl PySim {
    fn scene(&self) -> PyResult<&Scene> {
        self.scene.as_ref().ok_or_else(given_away)
    }

    fn scene_mut(&mut self) -> PyResult<&mut Scene> {
        self.scene.as_mut().ok_or_else(given_away)
    }

    /// Joints of the simulated robot.
    pub(crate) fn nv(&self) -> PyResult<usize> {
        Ok(self.scene()?.robots[0].nv())
    }

    /// The scene, taken out (a `RealtimeLoop` runs it in its thread; this `Sim` is then empty).
    pub(crate) fn take_scene(&mut self) -> PyResult<Scene> {
        self.scene.take().ok_or_else(given_away)
    }
}

fn given_away() -> PyErr {
    parameter("this Sim was given to a RealtimeLoop, which owns its scene now: make a new Sim")
}

#[pymethods]
impl PySim {
    #[new]
    #[pyo3(signature = (robot=None, *, urdf=None, q0=None, base=None, dt=0.001, substeps=1, solver_iterations=4, contact_frequency=300.0, gravity=None, urdf_damping=false, actuator_saturation=true, physics="core"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: Option<&str>,
        urdf: Option<&str>,
        q0: Option<&Bound<'_, PyAny>>,
        base: Option<&Bound<'_, PyAny>>,
        dt: f64,
        substeps: usize,
        solver_iterations: usize,
        contact_frequency: f64,
        gravity: Option<&Bound<'_, PyAny>>,
        urdf_damping: bool,
        actuator_saturation: bool,
        physics: &str,
    ) -> PyResult<Self> {
        let backend = crate::scenarios::physics_of(Some(physics))?.unwrap_or_default();
        let xml = match (robot, urdf) {
            (Some(name), None) => impedance_sim::robots::urdf(name).py()?.to_string(),
            (None, Some(x)) => x.to_string(),
            _ => {
                return Err(parameter(
                    "give exactly one of `robot` (a built-in name) or `urdf` (URDF text)",
                ))
            }
        };
        let g = match gravity {
            Some(g) => vec_n::<3>(g, "gravity")?,
            None => Vector3::new(0.0, 0.0, -9.81),
        };
        let mut scene = Scene::new(SceneConfig {
            dt,
            substeps,
            solver_iterations,
            contact_frequency,
            gravity: g,
        })
        .py()?;
        let q0 = match (q0, robot) {
            (Some(q), _) => vector(q, "q0", None)?.as_slice().to_vec(),
            // A built-in robot starts at its ready pose (inside its joint limits).
            (None, Some(name)) => impedance_sim::robots::ready_pose(name).py()?.to_vec(),
            (None, None) => Vec::new(),
        };
        let base = match base {
            Some(b) => pose(b, "base")?,
            None => Isometry3::identity(),
        };
        let user_urdf = urdf.is_some();
        scene
            .add_robot(
                &xml,
                &RobotOptions {
                    q0,
                    base,
                    urdf_damping,
                    actuator_saturation,
                    ..RobotOptions::default()
                },
            )
            .map_err(|e| match e {
                // Every problem with the given URDF's content is a `UrdfError`.
                impedance_sim::SimError::Core(c) if user_urdf => crate::errors::urdf(c),
                other => crate::errors::sim(other),
            })?;
        scene.set_backend(backend).py()?;
        Ok(PySim { scene: Some(scene) })
    }

    /// The robot's model (a new `Model`, in its base frame).
    #[getter]
    fn model(&self) -> PyResult<PyModel> {
        Ok(PyModel::wrap(self.scene()?.robots[0].model.clone()))
    }

    /// The engine that integrates the arm: `"core"` (the core's own dynamics; penalty
    /// surfaces only) or `"rapier"`.
    #[getter]
    fn physics(&self) -> PyResult<&'static str> {
        Ok(self.scene()?.backend().name())
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> PyResult<f64> {
        Ok(self.scene()?.time())
    }

    /// Control period [s].
    #[getter]
    fn dt(&self) -> PyResult<f64> {
        Ok(self.scene()?.config.dt)
    }

    /// Add a penalty surface (massless spring–damper) through `point` with outward `normal`
    /// (world) `(3,)`, `stiffness` [N/m], `damping` [N·s/m]: a square slab of half-size
    /// `half_size` [m] and depth `thickness` [m] behind its face. It pushes the colliders of
    /// the links in `pushes` (URDF link names; default every collider of the robot:
    /// `collider_links()` lists them). Returns its index. Raises `ParameterError` for an
    /// unknown link, and when a collider it pushes starts more than `max_initial_penetration`
    /// [m] inside it (a scene mistake that would fling the arm out: move the surface, make it
    /// smaller or thinner, or choose `pushes`).
    #[pyo3(signature = (*, point, normal, stiffness, damping=0.0, half_size=0.2, thickness=0.05, pushes=None, max_initial_penetration=0.01, name="surface"))]
    #[allow(clippy::too_many_arguments)]
    fn add_surface(
        &mut self,
        point: &Bound<'_, PyAny>,
        normal: &Bound<'_, PyAny>,
        stiffness: f64,
        damping: f64,
        half_size: f64,
        thickness: f64,
        pushes: Option<Vec<String>>,
        max_initial_penetration: f64,
        name: &str,
    ) -> PyResult<usize> {
        let mut s = PenaltySurface::new(
            name,
            vec_n::<3>(point, "point")?,
            vec_n::<3>(normal, "normal")?,
            half_size,
            stiffness,
            damping,
        )
        .and_then(|s| s.with_thickness(thickness))
        .py()?;
        let links = self.collider_links()?;
        if let Some(p) = pushes {
            if let Some(bad) = p.iter().find(|l| !links.contains(l)) {
                return Err(parameter(format!(
                    "surface `{name}`: link `{bad}` has no collider (links with colliders: {})",
                    links.join(", ")
                )));
            }
            s = s.pushing(p);
        }
        let i = self
            .scene_mut()?
            .add_surface_checked(s, max_initial_penetration)
            .py()?;
        Ok(i)
    }

    /// The URDF links that have colliders (what a surface can push), in the robot's order.
    fn collider_links(&self) -> PyResult<Vec<String>> {
        let mut out: Vec<String> = Vec::new();
        for c in self.scene()?.robots[0].colliders() {
            if !out.contains(&c.link) {
                out.push(c.link.clone());
            }
        }
        Ok(out)
    }

    /// Push the end effector with `force` `(3,)` [N] (world) from now on.
    fn set_external_force(&mut self, force: &Bound<'_, PyAny>) -> PyResult<()> {
        let f = vec_n::<3>(force, "force")?;
        self.scene_mut()?.set_external_force(0, f);
        Ok(())
    }

    /// The current state: `t`, `q`, `qd` `(nv,)`, `wrist` `(6,)` (the ideal contact wrench
    /// the laws read: the wrench the end effector exerts, summed from the contact forces the
    /// simulator applied — not a measurement; world axes, about the end effector), `flange`
    /// `(6,)` (the measuring wrist F/T sensor: the wrench across the last joint from the
    /// end-effector body's Newton–Euler balance, with the last link's weight and inertia),
    /// `ee_pose` `(4, 4)`, `contacts` (per surface, last period: `name`, `force` `(3,)` [N] on
    /// the surface, `normal_force` [N], `point` `(3,)` [m] (force-weighted contact point),
    /// `penetration` [m] (deepest), `in_contact`, and `colliders`: each collider that touched
    /// it, with its `link`, `force`, `point` and `penetration`).
    fn state<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let scene = self.scene_mut()?;
        let nv = scene.robots[0].nv();
        let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
        scene.sense(0, &mut q, &mut qd);
        let d = PyDict::new(py);
        d.set_item("t", scene.time())?;
        d.set_item("q", crate::convert::out_vec(py, &q))?;
        d.set_item("qd", crate::convert::out_vec(py, &qd))?;
        d.set_item("wrist", out6(py, &scene.wrist_wrench(0).to_vector6()))?;
        d.set_item("flange", out6(py, &scene.flange_wrench(0).to_vector6()))?;
        d.set_item("ee_pose", out_pose(py, &scene.ee_pose(0)))?;
        let contacts = PyList::empty(py);
        for s in scene.elements_of::<PenaltySurface>() {
            let c = s.reading();
            let x = PyDict::new(py);
            x.set_item("name", &s.name)?;
            x.set_item("force", out3(py, &c.force))?;
            x.set_item("normal_force", c.normal_force)?;
            x.set_item("point", out3(py, &c.point))?;
            x.set_item("penetration", c.penetration)?;
            x.set_item("in_contact", c.in_contact)?;
            let per = PyList::empty(py);
            for m in s.collider_contacts() {
                let y = PyDict::new(py);
                // `arm0/<link>` for the robot's colliders.
                let link = m.label.split_once('/').map_or(m.label.as_str(), |(_, l)| l);
                y.set_item("link", link)?;
                y.set_item("force", out3(py, &m.force))?;
                y.set_item("point", out3(py, &m.point))?;
                y.set_item("penetration", m.penetration)?;
                per.append(y)?;
            }
            x.set_item("colliders", per)?;
            contacts.append(x)?;
        }
        d.set_item("contacts", contacts)?;
        Ok(d)
    }

    /// Apply `tau` `(nv,)` [N·m or N] for one control period.
    fn step(&mut self, tau: &Bound<'_, PyAny>) -> PyResult<()> {
        let scene = self.scene_mut()?;
        let t = vector(tau, "tau", Some(scene.robots[0].nv()))?;
        scene.set_torques(0, t.as_slice()).py()?;
        scene.step();
        Ok(())
    }

    /// Run `controller` — any law: a `CartesianImpedance` or `HoganImpedance` towards `target`
    /// `(4, 4)` (Hogan with optional `desired_wrench` `(6,)`), a `JointPid` towards `q_d`
    /// `(nv,)`, an `AdaptiveForceTracking` with reference force `f_d` `(3,)`, a
    /// `NullspacePosture` towards its posture — for `steps` periods, in Rust, through the
    /// simulator's one law adapter. The law keeps its state afterwards. Returns `t` (steps,),
    /// `q`, `qd`, `tau` (steps, nv), `wrist` (steps, 6: the ideal contact wrench, as in
    /// `state`), `ee_position` (steps, 3) and
    /// `contact_force` (steps, 3: the sum over surfaces), and the run's health as 0-d arrays:
    /// `saturated_fraction` (of the periods that commanded an effort limit) and
    /// `peak_effort_use` (largest `|τ|/τ_max`); `out` writes an MCAP log. `steps` is at most
    /// 10⁷ (every step is recorded); Ctrl-C raises `KeyboardInterrupt` (the GIL is released
    /// while it runs). Raises `DivergedError` (with `log_path`) if the simulation blows up. A
    /// `CooperativeImpedance` needs two robots and raises `ParameterError` here (a `Sim` holds
    /// one).
    #[pyo3(signature = (controller, steps, *, target=None, desired_wrench=None, q_d=None, f_d=None, out=None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        controller: &Bound<'py, PyAny>,
        steps: usize,
        target: Option<&Bound<'py, PyAny>>,
        desired_wrench: Option<&Bound<'py, PyAny>>,
        q_d: Option<&Bound<'py, PyAny>>,
        f_d: Option<&Bound<'py, PyAny>>,
        out: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nv = self.scene()?.robots[0].nv();
        if steps == 0 || steps > MAX_RECORDED_STEPS {
            return Err(parameter(format!(
                "`steps` must be 1 … {MAX_RECORDED_STEPS} (every step is recorded in memory), got {steps}"
            )));
        }
        let args = RunArgs {
            target,
            desired_wrench,
            q_d,
            f_d,
        };
        let mut rec = Recording::default();
        let mut hook = |s: &Scene, _: &Observation, tau: &[Vec<f64>]| rec.push(s, tau);
        let watch = Watch::default();
        let log_path = out.clone();
        let health = impedance_sim::health::HealthTally::default();
        let opts = RunOptions {
            duration: steps as f64 * self.scene()?.config.dt,
            log: out,
            poll: Some(watch.poll()),
            health: Some(health.clone()),
            ..RunOptions::default()
        };
        let scene = self.scene_mut()?;
        macro_rules! any_law {
            ($($ty:ty),*) => {
                $(if let Ok(c) = controller.cast::<$ty>() {
                    let r = run_in_sim(&mut *c.borrow_mut(), &args, scene, &opts, &mut hook);
                    watch.finish(r).map_err(|e| with_log_path(py, e, log_path.as_deref()))?;
                } else)* if controller.cast::<PyCooperativeImpedance>().is_ok() {
                    return Err(parameter("a CooperativeImpedance drives two robots; a Sim holds one"));
                } else {
                    return Err(parameter("`controller` must be one of the laws: CartesianImpedance, HoganImpedance, JointPid, AdaptiveForceTracking, NullspacePosture"));
                }
            };
        }
        any_law!(
            PyCartesianImpedance,
            PyHoganImpedance,
            PyJointPid,
            PyAdaptiveForceTracking,
            PyNullspacePosture
        );
        let d = rec.into_dict(py, nv)?;
        // The run's health, as 0-d arrays (see `impedance_sim::health`).
        let h = health.lock().map(|h| *h).unwrap_or_default();
        let numpy = py.import("numpy")?;
        d.set_item(
            "saturated_fraction",
            numpy.call_method1("asarray", (h.saturated_fraction(),))?,
        )?;
        d.set_item(
            "peak_effort_use",
            numpy.call_method1("asarray", (h.peak_effort_use,))?,
        )?;
        Ok(d)
    }
}

/// `e` with attribute `log_path` (a `pathlib.Path`) when the run's log was written: a
/// diverged run's log is finalised and kept, and the exception says where it is.
fn with_log_path(py: Python<'_>, e: PyErr, path: Option<&std::path::Path>) -> PyErr {
    if let Some(p) = path.filter(|p| p.exists()) {
        let value = py
            .import("pathlib")
            .and_then(|m| m.getattr("Path"))
            .and_then(|c| c.call1((p.to_path_buf(),)));
        if let Ok(v) = value {
            let _ = e.value(py).setattr("log_path", v);
        }
    }
    e
}

#[derive(Default)]
struct Recording {
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    wrist: Vec<f64>,
    ee: Vec<f64>,
    contact: Vec<f64>,
}

impl Recording {
    fn push(&mut self, s: &Scene, tau: &[Vec<f64>]) {
        self.t.push(s.time());
        let nv = s.robots[0].nv();
        let at = self.q.len();
        self.q.resize(at + nv, 0.0);
        self.qd.resize(at + nv, 0.0);
        s.robots[0].read_state(&s.world, &mut self.q[at..], &mut self.qd[at..]);
        self.tau.extend_from_slice(&tau[0]);
        self.wrist
            .extend_from_slice(s.wrist_wrench(0).to_vector6().as_slice());
        self.ee
            .extend_from_slice(s.ee_pose(0).translation.vector.as_slice());
        let f = s
            .elements_of::<PenaltySurface>()
            .fold(Vector3::zeros(), |a, x| a + x.reading().force);
        self.contact.extend_from_slice(f.as_slice());
    }

    fn into_dict(self, py: Python<'_>, nv: usize) -> PyResult<Bound<'_, PyDict>> {
        let n = self.t.len();
        let table = |v: Vec<f64>, cols: usize| -> PyResult<_> {
            Array2::from_shape_vec((n, cols), v)
                .map(|a| a.into_pyarray(py))
                .map_err(|e| parameter(e.to_string()))
        };
        let d = PyDict::new(py);
        d.set_item("t", crate::convert::out_vec(py, &self.t))?;
        d.set_item("q", table(self.q, nv)?)?;
        d.set_item("qd", table(self.qd, nv)?)?;
        d.set_item("tau", table(self.tau, nv)?)?;
        d.set_item("wrist", table(self.wrist, 6)?)?;
        d.set_item("ee_position", table(self.ee, 3)?)?;
        d.set_item("contact_force", table(self.contact, 3)?)?;
        Ok(d)
    }
}
