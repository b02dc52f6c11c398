//! Paper S3's cooperative (dual-arm) impedance.

use super::support::{limits_for, PySafetyLimits};
use super::{output, state, state_args, twist_arg, PyControlOutput};
use crate::convert::{out6, out_pose, per_joint, pose, scalar_or_vec, square_or_diag, vec_n};
use crate::errors::IntoPy;
use crate::model::PyModel;
use impedance_core::control::{
    self, ArmSetup, ClikGains, ControlLaw, CooperativeConfig, DualArm, ImpedanceParams,
    JointPidGains, TrajectoryPoint,
};
use impedance_core::spatial::Wrench;
use impedance_core::{Data, Vector6};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Paper S3's controller for two arms holding one object: external (object) impedance
/// eq. (22), internal impedance eq. (24) per arm, second-order CLIK and joint PID with gravity
/// compensation. Each arm's model is in its own base frame; `bases` are `X_WB` and `grasps`
/// `X_OE` (the controllers' belief, `(4, 4)` each). Impedance parameters are `(6,)` diagonals
/// (linear first) or scalars; PID gains scalars or `(nv,)` (the same for both arms).
#[pyclass(name = "CooperativeImpedance", module = "impedance_control._impedance")]
pub struct PyCooperativeImpedance {
    plant: DualArm,
    datas: [Data; 2],
    law: control::CooperativeImpedance,
}

#[pymethods]
impl PyCooperativeImpedance {
    #[new]
    #[pyo3(signature = (
        models, *, bases, grasps, kp, ki, kd, object_mass, object_inertia,
        external_damping, external_stiffness, internal_mass, internal_damping, internal_stiffness,
        alpha=(1.5, 1.5), integral_limit=None, clik=(150.0, 50.0, 192.0, 13.8),
        gravity=None, external=true, internal=true, limits=None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        models: (PyRef<'_, PyModel>, PyRef<'_, PyModel>),
        bases: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        grasps: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        kp: &Bound<'_, PyAny>,
        ki: &Bound<'_, PyAny>,
        kd: &Bound<'_, PyAny>,
        object_mass: f64,
        object_inertia: &Bound<'_, PyAny>,
        external_damping: &Bound<'_, PyAny>,
        external_stiffness: &Bound<'_, PyAny>,
        internal_mass: &Bound<'_, PyAny>,
        internal_damping: &Bound<'_, PyAny>,
        internal_stiffness: &Bound<'_, PyAny>,
        alpha: (f64, f64),
        integral_limit: Option<f64>,
        clik: (f64, f64, f64, f64),
        gravity: Option<&Bound<'_, PyAny>>,
        external: bool,
        internal: bool,
        limits: Option<(PyRef<'_, PySafetyLimits>, PyRef<'_, PySafetyLimits>)>,
    ) -> PyResult<Self> {
        let ms = [models.0.model.clone(), models.1.model.clone()];
        let internal_params = ImpedanceParams {
            mass: scalar_or_vec::<6>(internal_mass, "internal_mass")?,
            damping: scalar_or_vec::<6>(internal_damping, "internal_damping")?,
            stiffness: scalar_or_vec::<6>(internal_stiffness, "internal_stiffness")?,
        };
        let (b, g) = (
            [pose(&bases.0, "bases[0]")?, pose(&bases.1, "bases[1]")?],
            [pose(&grasps.0, "grasps[0]")?, pose(&grasps.1, "grasps[1]")?],
        );
        let clik = ClikGains {
            k_pp: clik.0,
            k_po: clik.1,
            k_vp: clik.2,
            k_vo: clik.3,
            ..ClikGains::paper()
        };
        let setup = |k: usize| -> PyResult<ArmSetup> {
            let nv = ms[k].nv();
            let mut pid = JointPidGains::new(
                per_joint(kp, "kp", nv)?.as_slice(),
                per_joint(ki, "ki", nv)?.as_slice(),
                per_joint(kd, "kd", nv)?.as_slice(),
            )
            .py()?;
            if let Some(l) = integral_limit {
                pid = pid.with_integral_limit(l).py()?;
            }
            Ok(ArmSetup {
                base: b[k],
                frame: ms[k].ee_frame(),
                grasp: g[k],
                pid,
                clik,
                internal: internal_params,
            })
        };
        let config = CooperativeConfig {
            object_mass,
            object_inertia: square_or_diag::<3>(object_inertia, "object_inertia")?,
            alpha: [alpha.0, alpha.1],
            external: ImpedanceParams {
                mass: Vector6::zeros(),
                damping: scalar_or_vec::<6>(external_damping, "external_damping")?,
                stiffness: scalar_or_vec::<6>(external_stiffness, "external_stiffness")?,
            },
            gravity: match gravity {
                Some(g) => vec_n::<3>(g, "gravity")?,
                None => Vector3::new(0.0, 0.0, -9.81),
            },
            external_on: external,
            internal_on: internal,
        };
        let mut law =
            control::CooperativeImpedance::new([&ms[0], &ms[1]], [setup(0)?, setup(1)?], config)
                .py()?;
        if let Some((a, b)) = limits {
            let (a, b) = (
                limits_for(Some(a), ms[0].nv())?,
                limits_for(Some(b), ms[1].nv())?,
            );
            if let (Some(a), Some(b)) = (a, b) {
                law = law.with_limits([a, b]);
            }
        }
        Ok(PyCooperativeImpedance {
            datas: [Data::new(&ms[0]), Data::new(&ms[1])],
            plant: DualArm { arms: ms },
            law,
        })
    }

    /// One step. `q`, `qd`, `wrenches`: pairs (one per arm) of `(nv,)`, `(nv,)` and `(6,)` —
    /// the wrench each end effector exerts on the object, world axes, moment about the end
    /// effector. `object_pose` `(4, 4)` (and optional `object_twist`, `object_acceleration`
    /// `(6,)`) is the desired object trajectory. Returns one output per arm; both carry the
    /// shared terms `h_external`, `h_internal` (6,), `object_reference`, `object_pose` (4, 4),
    /// and their own `arm_reference` (4, 4).
    #[pyo3(signature = (q, qd, wrenches, object_pose, *, dt, object_twist=None, object_acceleration=None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        py: Python<'_>,
        q: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        qd: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        wrenches: (Bound<'_, PyAny>, Bound<'_, PyAny>),
        object_pose: &Bound<'_, PyAny>,
        dt: f64,
        object_twist: Option<&Bound<'_, PyAny>>,
        object_acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(PyControlOutput, PyControlOutput)> {
        let (q0, qd0) = state_args(&q.0, &qd.0, self.plant.arms[0].nv())?;
        let (q1, qd1) = state_args(&q.1, &qd.1, self.plant.arms[1].nv())?;
        let w = [
            Wrench::from_vector6(&vec_n::<6>(&wrenches.0, "wrenches[0]")?),
            Wrench::from_vector6(&vec_n::<6>(&wrenches.1, "wrenches[1]")?),
        ];
        let reference = TrajectoryPoint {
            pose: pose(object_pose, "object_pose")?,
            twist: twist_arg(object_twist, "object_twist")?,
            acceleration: twist_arg(object_acceleration, "object_acceleration")?,
        };
        let states = [state(&q0, &qd0, w[0]), state(&q1, &qd1, w[1])];
        let out = self
            .law
            .update(&self.plant, &mut self.datas, &states, &reference, dt)
            .py()?;
        let arm = |k: usize| -> PyResult<PyControlOutput> {
            let terms = PyDict::new(py);
            terms.set_item("h_external", out6(py, &out.decomposition.external))?;
            terms.set_item("h_internal", out6(py, &out.decomposition.internal))?;
            terms.set_item("object_reference", out_pose(py, &out.object_reference.pose))?;
            terms.set_item("object_pose", out_pose(py, &out.object_pose))?;
            terms.set_item("arm_reference", out_pose(py, &out.arm_references[k].pose))?;
            output(py, &out.torques[k], terms)
        };
        Ok((arm(0)?, arm(1)?))
    }

    /// Switch the external and internal impedances on or off.
    #[pyo3(signature = (*, external, internal))]
    fn set_impedances(&mut self, external: bool, internal: bool) {
        self.law.set_impedances(external, internal);
    }

    /// Restart at the next update.
    fn reset(&mut self) {
        self.law.reset();
    }
}
