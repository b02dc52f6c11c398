//! Control laws of papers S0–S4 and the safety layer they share.
//!
//! Every law implements [`ControlLaw`]: `update(&mut self, model, data, state, reference, dt)
//! -> Result<Output>` and `reset()`, with an associated reference type (what it tracks) and
//! output type (the torque parts of each arm it drives, plus the law's own terms, so a log can
//! show why a torque was commanded). Every law is allocation-free, takes `dt` explicitly and goes
//! through one [`Guard`]: the same input screen (lengths, `dt`, NaN/∞ under one
//! [`NonFinitePolicy`] for state, reference and measured wrench) and the same finish (fallback
//! torque, rate limit, saturation to validated [`SafetyLimits`]). A consumer (simulator,
//! bindings, a C ABI) drives any law through the trait and never writes its own screen.
//!
//! | law | paper | type |
//! |---|---|---|
//! | Cartesian impedance, gravity compensation, joint damping | S0 | [`CartesianImpedance`] |
//! | 1-DOF mass–spring–damper impedance with a random disturbance | S0 | [`OneDofImpedance`], [`RandomDisturbance`] |
//! | Hogan impedance with desired force over inverse dynamics | S1 | [`HoganImpedance`] |
//! | C-IC (admittance over IK over joint PID + gravity), its pieces, DLS IK | S2 | [`AdmittanceControl`] ([`AdmittanceFilter`], [`JointPid`], [`ik_3dof`]), [`DlsIk`] |
//! | external/internal impedance of two arms holding an object | S3 | [`CooperativeImpedance`] (+ [`grasp`], [`Clik`]) |
//! | adaptive force tracking on a compliant base | S4 | [`AdaptiveForceTracking`] |
//! | null-space posture for redundant arms | — | [`NullspacePosture`] |
//! | torque saturation, rate limit, error clipping, NaN guard | — | [`SafetyLimits`] |
//! | passivity guard | — | [`EnergyTank`] |
//! | sampled-impedance stability and passivity check | — | [`check_gains`] |
//!
//! **Measured wrenches** (the `wrench` of [`RobotState`]) are always the wrench the robot's
//! controlled frame exerts *on the environment*, in world axes, moment about that frame's
//! origin (papers S1, S3 and S4 all use this sign).

/// Getters of per-joint arrays (`JointVector` fields read as `&[f64]` of length `self.nv`),
/// each with its doc.
macro_rules! per_joint_getters {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {$(
        $(#[$doc])*
        #[must_use]
        pub fn $name(&self) -> &[f64] {
            &self.$name.as_slice()[..self.nv]
        }
    )*};
}
pub(crate) use per_joint_getters;

mod adaptive;
mod admittance;
mod cartesian;
mod cic;
mod clik;
mod cooperative;
mod dls;
mod filter;
mod friction;
mod gain_range;
mod gains;
pub mod grasp;
mod guard;
mod hogan;
mod ik;
mod joint_limits;
mod law;
mod nullspace;
mod object_impedance;
mod observer;
mod one_dof;
mod output;
#[cfg(feature = "params")]
pub mod params;
mod pid;
mod safety;
mod stiffness;
mod supervision;
mod tank;
mod trajectory;

pub use adaptive::{
    AdaptiveForceOutput, AdaptiveForceParams, AdaptiveForceTracking, AdaptiveTerms, ForceReference,
};
pub use admittance::AdmittanceFilter;
pub use cartesian::{
    AxisMode, CartesianImpedance, CartesianImpedanceGains, CartesianOutput, ForceGains,
    PoseReference, Selection, SpatialAdmittance, TaskDynamics, ToolWeight, WristAdmittance,
    WristSensor, DEFAULT_TASK_REGULARIZATION,
};
pub use cic::{AdmittanceControl, AdmittanceOutput, ThreeDofIk};
pub use clik::{Clik, ClikGains, ClikReference};
pub use cooperative::{
    ArmSetup, CooperativeConfig, CooperativeImpedance, CooperativeOutput, ObjectReference,
};
pub use dls::{damped_pseudo_inverse, DampedInverse};
pub use filter::{FirstOrderFilter, PoseFilter};
pub use friction::{
    FrictionCompensation, FrictionDirection, DEFAULT_FRICTION_EPSILON, DEFAULT_TORQUE_EPSILON,
};
pub use gain_range::{stiffness_range, StiffnessRange};
pub use gains::{check_gains, check_joint_damping, AxisReport, Finding, GainReport};
pub use guard::Guard;
pub use hogan::{reference_acceleration, HoganGains, HoganImpedance, HoganOutput, HoganReference};
pub use ik::{ik_3dof, DlsIk, Elbow, IkSolution};
pub use joint_limits::{JointLimitAvoidance, LimitProfile};
pub use law::{ControlLaw, DualArm, JointReference, LawOutput, Plant, Screen};
pub use nullspace::{NullspaceOutput, NullspacePosture};
pub use object_impedance::{ExternalImpedance, ImpedanceParams, InternalImpedance};
pub use observer::{external_wrench, MomentumObserver};
pub use one_dof::{OneDofImpedance, RandomDisturbance};
pub use output::{RobotState, TorqueParts};
pub use pid::{JointPid, JointPidGains, PidOutput};
pub use safety::{NonFinitePolicy, SafetyFlags, SafetyLimits, SafetyState};
pub use stiffness::StiffnessFrame;
pub use supervision::{
    Action, Condition, ForceSource, ObserverSetup, Reaction, StopRamp, Supervision, TorqueSource,
    Watchdog, WatchdogAction, MAX_REACTIONS,
};
pub use tank::{EnergyTank, TankReport};
pub use trajectory::{min_jerk, TrajectoryPoint, TransformTrajectory};
