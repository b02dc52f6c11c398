//! What the real-time loop needs of a single-arm law beyond [`ControlLaw`]: the frame it
//! controls (for telemetry), the Cartesian target its reference stands for, and a run-time
//! stiffness change. Implemented for every single-arm law of the core: S0, S1, joint PID, S4
//! and the null-space posture.

use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, ControlLaw, ForceReference, HoganImpedance,
    HoganReference, JointPid, JointPidGains, JointReference, NullspacePosture, PoseReference,
    Screen,
};
use impedance_core::spatial::Twist;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, FrameId, Model, Result, Vector6};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// A single-arm law the real-time loop can run ([`RealtimeLoop`](super::RealtimeLoop)).
pub trait LoopLaw: ControlLaw<Plant = Model, Reference = Self::Target> + Send + 'static {
    /// The law's reference (the mailbox carries the latest one).
    type Target: Copy + Send + Screen + 'static;
    /// What [`set_stiffness`](Self::set_stiffness) takes (`Infallible` for laws without a
    /// run-time stiffness).
    type Stiffness: Send + 'static;
    /// The frame the law controls (the model's end-effector for joint-space laws).
    fn controlled_frame(&self, model: &Model) -> FrameId;
    /// The pose `reference` asks of the controlled frame, where it names one (joint
    /// references: the frame's pose at `q_d`).
    ///
    /// # Errors
    /// Model errors.
    fn target_pose(
        &self,
        model: &Model,
        data: &mut Data,
        reference: &Self::Target,
    ) -> Result<Option<Isometry3<f64>>>;
    /// Change the stiffness between periods (without allocation).
    ///
    /// # Errors
    /// A stiffness the law refuses.
    fn set_stiffness(&mut self, stiffness: Self::Stiffness) -> Result<()>;
    /// The reference `elapsed` \[s\] after it arrived, carried along its own motion for at
    /// most `horizon` \[s\] (the loop's
    /// [`reference_horizon`](super::LoopOptions::reference_horizon)) and still after that
    /// (where it got to, twist and acceleration zero); a reference without motion (the
    /// default for every law) is itself.
    fn carried(reference: &Self::Target, _elapsed: f64, _horizon: f64) -> Self::Target {
        *reference
    }
}

/// `(X_WD, V_WD)` `tau` \[s\] on from a pose moving with twist `v` and constant acceleration
/// `a` (world axes): `p + v τ + a τ²/2`, `R ← exp(ω τ + α τ²/2) R`, `v + a τ`, `ω + α τ`.
/// Exact for a constant acceleration and a rotation about a fixed axis.
fn carry(pose: &Isometry3<f64>, v: &Twist, a: &Twist, tau: f64) -> (Isometry3<f64>, Twist) {
    let h = 0.5 * tau * tau;
    let p = pose.translation.vector + v.linear * tau + a.linear * h;
    let turn = UnitQuaternion::from_scaled_axis(v.angular * tau + a.angular * h);
    (
        Isometry3::from_parts(Translation3::from(p), turn * pose.rotation),
        Twist {
            linear: v.linear + a.linear * tau,
            angular: v.angular + a.angular * tau,
        },
    )
}

/// The `target_pose` of a law tracking a joint reference: its controlled frame's pose at
/// `q_d`.
macro_rules! joint_target {
    () => {
        fn target_pose(
            &self,
            model: &Model,
            data: &mut Data,
            r: &JointReference,
        ) -> Result<Option<Isometry3<f64>>> {
            let frame = self.controlled_frame(model);
            frame_placement(model, data, &r.q.as_slice()[..r.nv()], frame).map(Some)
        }
    };
}

/// `LoopLaw` for a law whose reference carries the target pose (`pose`) and whose frame is
/// its own.
macro_rules! pose_law {
    ($law:ty, $target:ty, $stiffness:ty, |$l:ident, $k:ident| $set:expr) => {
        impl LoopLaw for $law {
            type Target = $target;
            type Stiffness = $stiffness;

            fn controlled_frame(&self, _model: &Model) -> FrameId {
                self.frame()
            }

            fn target_pose(
                &self,
                _model: &Model,
                _data: &mut Data,
                r: &$target,
            ) -> Result<Option<Isometry3<f64>>> {
                Ok(Some(r.pose))
            }

            fn set_stiffness(&mut self, $k: $stiffness) -> Result<()> {
                let $l = self;
                $set
            }

            /// Carried along its twist and acceleration (a still reference is itself).
            fn carried(r: &$target, elapsed: f64, horizon: f64) -> $target {
                let still = r.twist.to_vector6() == Vector6::zeros()
                    && r.acceleration.to_vector6() == Vector6::zeros();
                if still || elapsed <= 0.0 {
                    return *r;
                }
                let tau = elapsed.min(horizon);
                let (pose, twist) = carry(&r.pose, &r.twist, &r.acceleration, tau);
                let mut out = *r;
                out.pose = pose;
                if elapsed > horizon {
                    out.twist = Twist::default();
                    out.acceleration = Twist::default();
                } else {
                    out.twist = twist;
                }
                out
            }
        }
    };
}

pose_law!(
    CartesianImpedance,
    PoseReference,
    SpatialSpring,
    |law, spring| {
        law.set_spring(spring);
        Ok(())
    }
);
// S1's stiffness: the diagonal, linear first [N/m, N·m/rad] (through its tank if it has one).
pose_law!(HoganImpedance, HoganReference, Vector6, |law, k| {
    HoganImpedance::set_stiffness(law, k)
});

impl LoopLaw for JointPid {
    type Target = JointReference;
    type Stiffness = JointPidGains;

    fn controlled_frame(&self, model: &Model) -> FrameId {
        model.ee_frame()
    }

    joint_target!();

    fn set_stiffness(&mut self, gains: JointPidGains) -> Result<()> {
        self.set_gains(gains)
    }
}

/// The items of a `LoopLaw` without a run-time stiffness, controlling its own frame.
macro_rules! without_stiffness {
    () => {
        type Stiffness = core::convert::Infallible;

        fn controlled_frame(&self, _model: &Model) -> FrameId {
            self.frame()
        }

        fn set_stiffness(&mut self, never: core::convert::Infallible) -> Result<()> {
            match never {}
        }
    };
}

impl LoopLaw for NullspacePosture {
    type Target = JointReference;
    without_stiffness!();
    joint_target!();
}

impl LoopLaw for AdaptiveForceTracking {
    type Target = ForceReference;
    without_stiffness!();

    /// S4 tracks a force; its set-point is its own state, not the reference's.
    fn target_pose(
        &self,
        _model: &Model,
        _data: &mut Data,
        _r: &ForceReference,
    ) -> Result<Option<Isometry3<f64>>> {
        Ok(None)
    }
}
