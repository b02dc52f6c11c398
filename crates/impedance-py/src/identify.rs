//! `identify_friction`: the simulator's friction identification from Python.

use crate::errors::{parameter, IntoPy};
use crate::interrupt::Watch;
use impedance_sim::identify::{
    identify_friction as identify, FrictionExperiment, IdentifiedFriction,
};
use impedance_sim::robot::RobotOptions;
use impedance_sim::{Scene, SceneConfig};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Identify the joint friction of one of our robots, simulated from its ready pose with
/// `plant_friction` (a dict `{coulomb, stiction, stribeck_velocity, viscous}` of `(nv,)` lists:
/// the plant's true friction; default the URDF's): each joint of `joints` (default all) is
/// driven out and back at each of `speeds` [rad/s] by a joint PID, and the Stribeck curve
/// `sgn(q̇)·[F_c + (F_s − F_c)·exp(−(q̇/v_s)²)] + F_v·q̇` is fitted to the friction torques.
/// Returns `{"friction": {coulomb, stiction, stribeck_velocity, viscous}}` (the `friction`
/// keyword every law takes) and `"joints"`: per joint driven, its samples `qd`, `tau`, the fit's
/// `rms` [N·m] and the segments `dropped` as stick-slip. Ctrl-C interrupts it.
#[pyfunction]
#[pyo3(signature = (robot, *, plant_friction=None, joints=None, speeds=None))]
pub(crate) fn identify_friction<'py>(
    py: Python<'py>,
    robot: &str,
    plant_friction: Option<&Bound<'py, PyAny>>,
    joints: Option<Vec<usize>>,
    speeds: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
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
    let out = PyDict::new(py);
    out.set_item(
        "friction",
        pythonize::pythonize(py, &found).map_err(|e| parameter(e.to_string()))?,
    )?;
    let per_joint = PyDict::new(py);
    for f in &fits {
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
