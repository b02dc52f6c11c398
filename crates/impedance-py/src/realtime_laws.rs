//! Which law a Python `RealtimeLoop` runs: any single-arm law class (S0, S1, joint PID,
//! null-space posture, S4), copied out of its Python object, and the running loop of that law
//! (`impedance_sim::realtime::RealtimeLoop<L>` for each `L`), dispatched by [`each!`].

use crate::control::adaptive::PyAdaptiveForceTracking;
use crate::control::cartesian::{PyCartesianImpedance, PyHoganImpedance};
use crate::control::joint::{PyJointPid, PyNullspacePosture};
use crate::errors::parameter;
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, ForceReference, HoganImpedance, HoganReference,
    JointPid, JointReference, NullspacePosture, PoseReference,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{Data, Model};
use impedance_sim::realtime::{LoopLaw, LoopOptions, Reading, RealtimeLoop, RealtimeRobot};
use nalgebra::Isometry3;
use pyo3::prelude::*;

/// A law copied from its Python class (made once per loop and moved into its thread, so the
/// variants' sizes do not matter).
#[allow(clippy::large_enum_variant)]
pub(crate) enum Law {
    Cartesian(CartesianImpedance),
    Hogan(HoganImpedance),
    Pid(JointPid),
    Posture(NullspacePosture, JointReference),
    Force(AdaptiveForceTracking),
}

/// The running loop of a [`Law`].
pub(crate) enum Running {
    Cartesian(RealtimeLoop<CartesianImpedance>),
    Hogan(RealtimeLoop<HoganImpedance>),
    Pid(RealtimeLoop<JointPid>),
    Posture(RealtimeLoop<NullspacePosture>),
    Force(RealtimeLoop<AdaptiveForceTracking>),
}

/// `$body` with `$l` bound to whichever loop `$running` holds.
macro_rules! each {
    ($running:expr, $l:ident => $body:expr) => {
        match $running {
            $crate::realtime_laws::Running::Cartesian($l) => $body,
            $crate::realtime_laws::Running::Hogan($l) => $body,
            $crate::realtime_laws::Running::Pid($l) => $body,
            $crate::realtime_laws::Running::Posture($l) => $body,
            $crate::realtime_laws::Running::Force($l) => $body,
        }
    };
}
pub(crate) use each;

/// The law of a Python controller object and the number of joints it was built for.
pub(crate) fn law_of(controller: &Bound<'_, PyAny>) -> PyResult<(Law, usize)> {
    if let Ok(c) = controller.extract::<PyRef<'_, PyCartesianImpedance>>() {
        return Ok((Law::Cartesian(c.law.clone()), c.model.nv()));
    }
    if let Ok(c) = controller.extract::<PyRef<'_, PyHoganImpedance>>() {
        return Ok((Law::Hogan(c.law.clone()), c.model.nv()));
    }
    if let Ok(c) = controller.extract::<PyRef<'_, PyJointPid>>() {
        return Ok((Law::Pid(c.law.clone()), c.model.nv()));
    }
    if let Ok(c) = controller.extract::<PyRef<'_, PyNullspacePosture>>() {
        return Ok((Law::Posture(c.law, c.posture), c.model.nv()));
    }
    if let Ok(c) = controller.extract::<PyRef<'_, PyAdaptiveForceTracking>>() {
        return Ok((Law::Force(c.law.clone()), c.model.nv()));
    }
    Err(parameter(
        "`controller` must be a CartesianImpedance, HoganImpedance, JointPid, NullspacePosture \
         or AdaptiveForceTracking",
    ))
}

/// A Hogan reference at rest at `pose`, with no desired force.
pub(crate) fn hogan_at(pose: Isometry3<f64>) -> HoganReference {
    HoganReference {
        pose,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Wrench::default(),
    }
}

/// Start `law` on `robot` from where it is now; the loop and the controlled frame's pose then
/// (`home`). First references: the pose there (S0, S1), the joint positions there (PID), the
/// class's posture (null space), a held set-point (S4).
pub(crate) fn begin<R: RealtimeRobot>(
    mut robot: R,
    law: Law,
    options: LoopOptions,
) -> impedance_sim::Result<(Running, Isometry3<f64>)> {
    let model = robot.model().clone();
    let nv = model.nv();
    let mut now = Reading::new(nv);
    robot.read_now(&mut now)?;
    let q = &now.q[..nv];
    Ok(match law {
        Law::Cartesian(l) => {
            let home = home(&model, &l, q)?;
            let r = RealtimeLoop::start(robot, l, PoseReference::from(home), options)?;
            (Running::Cartesian(r), home)
        }
        Law::Hogan(l) => {
            let home = home(&model, &l, q)?;
            let r = RealtimeLoop::start(robot, l, hogan_at(home), options)?;
            (Running::Hogan(r), home)
        }
        Law::Pid(l) => {
            let home = home(&model, &l, q)?;
            let r = RealtimeLoop::start(robot, l, JointReference::position(q)?, options)?;
            (Running::Pid(r), home)
        }
        Law::Posture(l, posture) => {
            let home = home(&model, &l, q)?;
            (
                Running::Posture(RealtimeLoop::start(robot, l, posture, options)?),
                home,
            )
        }
        Law::Force(l) => {
            let home = home(&model, &l, q)?;
            let r = RealtimeLoop::start(robot, l, ForceReference::held(), options)?;
            (Running::Force(r), home)
        }
    })
}

fn home<L: LoopLaw>(model: &Model, law: &L, q: &[f64]) -> impedance_core::Result<Isometry3<f64>> {
    impedance_core::frame_placement(model, &mut Data::new(model), q, law.controlled_frame(model))
}
