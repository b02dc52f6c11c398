//! Cartesian laws: S0's spatial-spring impedance and S1's Hogan impedance.

use super::law::{law_class, step, PyLaw, RunArgs};
use super::runtime;
use super::{output, twist_arg, wrench_arg, PyControlOutput};
use crate::convert::{out6, out_pose, pose, reference_pose, square_or_diag, vec_n, vector};
use crate::errors::IntoPy;
use impedance_core::control::{self, HoganReference, PoseReference};
use impedance_core::spring::SpatialSpring;
use nalgebra::Matrix3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

law_class! {
    /// Paper S0's Cartesian impedance, `τ = Jᵀ W(X_DT) + g(q) − D_n q̇ (− Jᵀ D_c ΔV)`: the spatial
    /// spring between the desired frame and the tip, gravity compensation and joint damping. Its
    /// keywords (units, defaults) are the core's description of the law (`params`).
    PyCartesianImpedance("CartesianImpedance", control::CartesianImpedance)
}

#[pymethods]
impl PyCartesianImpedance {
    /// One step: joint state `q`, `qd` `(nv,)`, desired pose `target` `(4, 4)` (`X_WD`),
    /// optional `target_velocity` `(6,)` `[v; ω]` (used by the Cartesian damping and the
    /// feed-forward), optional `target_acceleration` `(6,)` `[a; α]` (used only with
    /// `feedforward=True` or `mode="osc"`) and the measured `wrench` `(6,)` `[f; m]` the tip
    /// exerts on the environment (world axes, moment about the tip; read by the force axes of a
    /// `selection`). Terms: `pose_error` (6,), `spring_energy`, `tip_pose` (4, 4), `wrench_tip`
    /// (6,), `wrench_world` (6,); with a `selection` `force_integral` (6,) (its frame's axes);
    /// with an `admittance` `compliant_pose` (4, 4) (the displaced reference the spring tracks)
    /// and `contact_wrench` (6,) (what the tool exerts, world axes, the sensor's reading
    /// compensated). With an admittance's `sensor` the `wrench` is that sensor's reading (its
    /// axes, moment about its origin).
    #[pyo3(signature = (q, qd, target, *, dt, target_velocity=None, target_acceleration=None, wrench=None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
        dt: f64,
        target_velocity: Option<&Bound<'_, PyAny>>,
        target_acceleration: Option<&Bound<'_, PyAny>>,
        wrench: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControlOutput> {
        let reference = PoseReference::new(
            reference_pose(target, "target")?,
            twist_arg(target_velocity, "target_velocity")?,
            twist_arg(target_acceleration, "target_acceleration")?,
        );
        let out = step(self, q, qd, wrench_arg(wrench)?, &reference, dt)?;
        let terms = PyDict::new(py);
        terms.set_item("pose_error", out6(py, &out.pose_error))?;
        terms.set_item("spring_energy", out.spring_energy)?;
        terms.set_item("tip_pose", out_pose(py, &out.tip_pose))?;
        terms.set_item("wrench_tip", out6(py, &out.wrench_tip.to_vector6()))?;
        terms.set_item("wrench_world", out6(py, &out.wrench_world.to_vector6()))?;
        if let Some(t) = out.tank {
            terms.set_item("tank_energy", t.energy)?;
            terms.set_item("tank_scale", t.scale)?;
        }
        if let Some(s) = self.law.selection() {
            terms.set_item("force_integral", out6(py, s.integral()))?;
        }
        if let Some(a) = self.law.admittance() {
            if let Some(c) = a.compliant() {
                terms.set_item("compliant_pose", out_pose(py, &c.pose))?;
            }
            terms.set_item("contact_wrench", out6(py, &a.contact_wrench().to_vector6()))?;
        }
        output(py, &out.torque, terms)
    }

    /// Move the force setpoints `force` `(6,)` [N, N·m] of the `selection`'s force axes (in
    /// its frame's axes; the integral is kept).
    fn set_force_setpoint(&mut self, force: &Bound<'_, PyAny>) -> PyResult<()> {
        let f = vec_n::<6>(force, "force")?;
        self.law.set_force_setpoint(f).py()
    }

    /// Express the stiffness in `frame`'s axes: `"tip"` (S0's, the default), `"base"`, or a
    /// user frame's orientation in the base (`(3, 3)` rotation or `(4, 4)` pose), blended from
    /// the current axes over `duration` [s] (paid by the tank if any; 0: at the next step).
    #[pyo3(signature = (frame, *, duration=0.0))]
    fn set_stiffness_frame(&mut self, frame: &Bound<'_, PyAny>, duration: f64) -> PyResult<()> {
        self.law
            .set_stiffness_frame(runtime::stiffness_frame(frame)?, duration)
            .py()
    }

    /// Move the null-space posture target to `q` `(nv,)` [rad] (the law needs a `posture`).
    fn set_posture(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = vector(q, "q", Some(self.model.nv()))?;
        self.law.set_posture(q.as_slice()).py()
    }

    /// Change the stiffness (applied at the next step; paid from the tank if there is one).
    #[pyo3(signature = (*, k_t, k_o, k_c=None))]
    fn set_stiffness(
        &mut self,
        k_t: &Bound<'_, PyAny>,
        k_o: &Bound<'_, PyAny>,
        k_c: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        self.law.set_spring(spring(k_t, k_o, k_c)?);
        Ok(())
    }

    /// The largest stable joint damping margin check at `q` for step `dt`: raises
    /// `UnstableGainsError` if the explicit joint damping would diverge, else returns the
    /// largest damping [N·m·s/rad] that stays stable there.
    #[pyo3(signature = (q, *, dt))]
    fn check_joint_damping(&mut self, q: &Bound<'_, PyAny>, dt: f64) -> PyResult<f64> {
        let q = crate::convert::vector(q, "q", Some(self.model.nv()))?;
        self.law
            .check_joint_damping(&self.model, &mut self.data, q.as_slice(), dt)
            .py()
    }
}

law_class! {
    /// Paper S1's Hogan impedance over inverse dynamics, closing `M_d ë + B_d ė + K_d e = f_d −
    /// f_e` per axis. Its keywords (units, defaults) are the core's description of the law
    /// (`params`).
    PyHoganImpedance("HoganImpedance", control::HoganImpedance)
}

#[pymethods]
impl PyHoganImpedance {
    /// One step: `q`, `qd` `(nv,)`, desired pose `target` `(4, 4)`, optional
    /// `target_velocity` and `target_acceleration` `(6,)` (world axes), the desired wrench
    /// `desired_wrench` and the measured `wrench` `(6,)` the tip exerts on the environment.
    /// Terms: `task_acceleration`, `pose_error`, `velocity_error` (6,), `inverse_damping`,
    /// `min_singular_value`, `tip_pose` (4, 4).
    #[pyo3(signature = (q, qd, target, *, dt, target_velocity=None, target_acceleration=None, desired_wrench=None, wrench=None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
        dt: f64,
        target_velocity: Option<&Bound<'_, PyAny>>,
        target_acceleration: Option<&Bound<'_, PyAny>>,
        desired_wrench: Option<&Bound<'_, PyAny>>,
        wrench: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControlOutput> {
        let force = crate::control::wrench_named(desired_wrench, "desired_wrench")?;
        let reference = HoganReference {
            pose: reference_pose(target, "target")?,
            twist: twist_arg(target_velocity, "target_velocity")?,
            acceleration: twist_arg(target_acceleration, "target_acceleration")?,
            force,
        };
        let out = step(self, q, qd, wrench_arg(wrench)?, &reference, dt)?;
        let terms = PyDict::new(py);
        terms.set_item("task_acceleration", out6(py, &out.task_acceleration))?;
        terms.set_item("pose_error", out6(py, &out.pose_error))?;
        terms.set_item("velocity_error", out6(py, &out.velocity_error))?;
        terms.set_item("inverse_damping", out.damping)?;
        terms.set_item("min_singular_value", out.min_singular_value)?;
        terms.set_item("tip_pose", out_pose(py, &out.tip_pose))?;
        output(py, &out.torque, terms)
    }

    /// Request a new stiffness `K_d` `(6,)` (≥ 0, linear first), from the next step on;
    /// with a tank, an increase is paid from it.
    fn set_stiffness(&mut self, stiffness: &Bound<'_, PyAny>) -> PyResult<()> {
        self.law
            .set_stiffness(vec_n::<6>(stiffness, "stiffness")?)
            .py()
    }
}

impl PyLaw for PyCartesianImpedance {
    fn run_reference(&self, args: &RunArgs<'_, '_>) -> PyResult<PoseReference> {
        Ok(PoseReference::from(pose(
            RunArgs::need(args.target, "target")?,
            "target",
        )?))
    }
}

impl PyLaw for PyHoganImpedance {
    fn run_reference(&self, args: &RunArgs<'_, '_>) -> PyResult<HoganReference> {
        let force = crate::control::wrench_named(args.desired_wrench, "desired_wrench")?;
        let pose = pose(RunArgs::need(args.target, "target")?, "target")?;
        Ok(HoganReference {
            pose,
            twist: Default::default(),
            acceleration: Default::default(),
            force,
        })
    }
}

/// A spatial spring from `k_t`, `k_o` and optional `k_c` (each `(3,)` diagonal or `(3, 3)`).
pub(crate) fn spring(
    k_t: &Bound<'_, PyAny>,
    k_o: &Bound<'_, PyAny>,
    k_c: Option<&Bound<'_, PyAny>>,
) -> PyResult<SpatialSpring> {
    let kc = match k_c {
        Some(k) => square_or_diag::<3>(k, "k_c")?,
        None => Matrix3::zeros(),
    };
    SpatialSpring::new(
        square_or_diag::<3>(k_t, "k_t")?,
        square_or_diag::<3>(k_o, "k_o")?,
        kc,
    )
    .py()
}
