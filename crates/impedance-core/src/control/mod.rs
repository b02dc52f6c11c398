//! Control laws of papers S0–S4 and the safety layer they share.
//!
//! Every law is allocation-free and takes `dt` explicitly. The common shape is
//! `update(&mut self, model, data, state, reference, dt) -> Result<Output>`, `reset()`, named
//! gain constructors, and an output that carries the total torque *and* its parts so a log
//! can show why a torque was commanded.
//!
//! | law | paper | type |
//! |---|---|---|
//! | Cartesian impedance, gravity compensation, joint damping | S0 | [`CartesianImpedance`] |
//! | 1-DOF mass–spring–damper impedance with a random disturbance | S0 | [`OneDofImpedance`], [`RandomDisturbance`] |
//! | Hogan impedance with desired force over inverse dynamics | S1 | [`HoganImpedance`] |
//! | admittance filter, joint PID + gravity, analytic and DLS IK | S2 | [`AdmittanceFilter`], [`JointPid`], [`ik_3dof`], [`DlsIk`] |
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

mod adaptive;
mod admittance;
mod cartesian;
mod clik;
mod cooperative;
mod dls;
mod filter;
mod gains;
pub mod grasp;
mod hogan;
mod ik;
mod nullspace;
mod object_impedance;
mod one_dof;
mod output;
mod pid;
mod safety;
mod tank;
mod trajectory;

pub use adaptive::{
    AdaptiveForceOutput, AdaptiveForceParams, AdaptiveForceTracking, AdaptiveTerms,
};
pub use admittance::AdmittanceFilter;
pub use cartesian::{CartesianImpedance, CartesianImpedanceGains, CartesianOutput, PoseReference};
pub use clik::{Clik, ClikGains, ClikReference};
pub use cooperative::{
    ArmSetup, CooperativeConfig, CooperativeImpedance, CooperativeOutput, ObjectReference,
};
pub use dls::{damped_pseudo_inverse, DampedInverse};
pub use filter::{FirstOrderFilter, PoseFilter};
pub use gains::{check_gains, check_joint_damping, AxisReport, Finding, GainReport};
pub use hogan::{reference_acceleration, HoganGains, HoganImpedance, HoganOutput, HoganReference};
pub use ik::{ik_3dof, DlsIk, Elbow, IkSolution};
pub use nullspace::{NullspaceOutput, NullspacePosture};
pub use object_impedance::{ExternalImpedance, ImpedanceParams, InternalImpedance};
pub use one_dof::{OneDofImpedance, RandomDisturbance};
pub use output::{RobotState, TorqueParts};
pub use pid::{JointPid, JointPidGains, PidOutput};
pub use safety::{NonFinitePolicy, SafetyFlags, SafetyLimits, SafetyState};
pub use tank::{EnergyTank, TankReport};
pub use trajectory::{min_jerk, TrajectoryPoint, TransformTrajectory};
