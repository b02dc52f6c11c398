//! `identify_friction`: friction identification from Python, on a simulated robot or on a
//! connected Franka.

use crate::errors::{parameter, IntoPy};
use crate::franka::PyFranka;
use crate::interrupt::Watch;
use impedance_sim::identify::{
    identify_friction as identify, FrictionExperiment, IdentifiedFriction, JointFit,
};
use impedance_sim::robot::RobotOptions;
use impedance_sim::{Scene, SceneConfig};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Identify the joint friction of `robot`: one of our robots by name, simulated from its
/// ready pose with `plant_friction` (a dict `{coulomb, stiction, stribeck_velocity, viscous}`
/// of `(nv,)` lists: the plant's true friction; default the URDF's), or a connected `Franka`
/// from where it stands, through its torque interface (what `impedance identify friction
/// franka HOST` runs; the Franka's defaults: speeds 0.05, 0.1, 0.2, 0.4 rad/s, segments of at
/// most 1 s; no `plant_friction`). Each joint of `joints` (default all) is driven out and back
/// at each of `speeds` [rad/s] by a joint PID, and the Stribeck curve
/// `sgn(q̇)·[F_c + (F_s − F_c)·exp(−(q̇/v_s)²)] + F_v·q̇` is fitted to the friction torques.
/// Returns `{"friction": {coulomb, stiction, stribeck_velocity, viscous}}` (the `friction`
/// keyword every law takes) and `"joints"`: per joint driven, its samples `qd`, `tau`, the fit's
/// `rms` [N·m] and the segments `dropped` as stick-slip. Ctrl-C interrupts it (a Franka is then
/// damped to rest). Robot faults raise `RobotError`; the Franka stays usable afterwards.
#[pyfunction]
#[pyo3(signature = (robot, *, plant_friction=None, joints=None, speeds=None))]
pub(crate) fn identify_friction<'py>(
    py: Python<'py>,
    robot: &Bound<'py, PyAny>,
    plant_friction: Option<&Bound<'py, PyAny>>,
    joints: Option<Vec<usize>>,
    speeds: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(franka) = robot.cast::<PyFranka>() {
        if plant_friction.is_some() {
            return Err(parameter(
                "`plant_friction` is for a simulated robot: a Franka's friction is its own",
            ));
        }
        let mut experiment = impedance_franka::identify::franka_experiment();
        if let Some(j) = joints {
            experiment.joints = j;
        }
        if let Some(s) = speeds {
            experiment.speeds = s;
        }
        let mut arm = franka.borrow_mut().take()?;
        let watch = Watch::default();
        let poll = watch.poll();
        let (arm, result) = py.detach(move || {
            let mut stop = || (poll.0)();
            let r = impedance_franka::identify::identify_friction_realtime(
                &mut arm,
                &experiment,
                &mut stop,
            );
            (arm, r)
        });
        franka.borrow_mut().robot = Some(arm);
        let (found, fits) = watch.finish(result.py())?;
        return identified(py, &found, &fits);
    }
    let robot: String = robot
        .extract()
        .map_err(|_| parameter("`robot` must be a robot's name (str) or a Franka"))?;
    let robot = robot.as_str();
    let xml = impedance_sim::robots::urdf(robot).py()?;
    let q0 = impedance_sim::robots::ready_pose(robot).py()?;
    let friction = match plant_friction {
        Some(f) => {
            let f: IdentifiedFriction = pythonize::depythonize(f)
                .map_err(|e| parameter(format!("`plant_friction`: {e}")))?;
            f.joints().py()?
        }
        None => Vec::new(),
    };
    let options = RobotOptions {
        q0: q0.to_vec(),
        friction,
        ..RobotOptions::default()
    };
    let mut scene = Scene::new(SceneConfig::default()).py()?;
    scene.add_robot(xml, &options).py()?;
    let mut experiment = FrictionExperiment {
        joints: joints.unwrap_or_else(|| (0..scene.robots[0].nv()).collect()),
        ..FrictionExperiment::default()
    };
    if let Some(s) = speeds {
        experiment.speeds = s;
    }
    let watch = Watch::default();
    let poll = watch.poll();
    let result = py.detach(move || {
        let mut stop = || (poll.0)();
        identify(&mut scene, 0, &experiment, &mut stop)
    });
    let (found, fits) = watch.finish(result.py())?;
    identified(py, &found, &fits)
}

/// The result dict: `friction` and, per joint driven, its samples and fit.
fn identified<'py>(
    py: Python<'py>,
    found: &IdentifiedFriction,
    fits: &[JointFit],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item(
        "friction",
        pythonize::pythonize(py, found).map_err(|e| parameter(e.to_string()))?,
    )?;
    let per_joint = PyDict::new(py);
    for f in fits {
        let d = PyDict::new(py);
        d.set_item("qd", f.qd.clone())?;
        d.set_item("tau", f.tau.clone())?;
        d.set_item("rms", f.fit.rms)?;
        d.set_item("dropped", f.dropped.clone())?;
        per_joint.set_item(f.joint, d)?;
    }
    out.set_item("joints", per_joint)?;
    Ok(out)
}
