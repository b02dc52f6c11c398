//! Each law described once (feature `params`): a typed parameter struct per law holding every
//! gain, limit and option, with its defaults, units and ranges in its doc comments (serde +
//! JSON Schema), built into the law by [`Described::from_params`] and given back by
//! [`Described::params`]. The Python classes, the `.pyi` stubs, the C ABI's by-name
//! constructor and `impedance describe` all follow from these structs; none of them repeats a
//! parameter.
//!
//! The ranges are not written twice either: building the law runs the core's own checks
//! ([`crate::valid`]), so [`LawParams::validate`] is "does the law build?".
//!
//! | law | description |
//! |---|---|
//! | [`CartesianImpedance`](super::CartesianImpedance) (S0) | [`Cartesian`] |
//! | [`HoganImpedance`](super::HoganImpedance) (S1) | [`Hogan`] |
//! | [`JointPid`](super::JointPid) (S2's inner loop) | [`JointPid`] |
//! | [`AdaptiveForceTracking`](super::AdaptiveForceTracking) (S4) | [`Adaptive`] |
//! | [`NullspacePosture`](super::NullspacePosture) | [`Nullspace`] |
//! | [`CooperativeImpedance`](super::CooperativeImpedance) (S3, two arms) | [`Cooperative`] |
//! | [`AdmittanceControl`](super::AdmittanceControl) (S2's C-IC) | [`Cic`] |
//! | [`OneDofImpedance`](super::OneDofImpedance) (S0's 1-DOF example) | [`OneDof`] |

mod adaptive;
mod cartesian;
mod cic;
mod cooperative;
mod hogan;
mod nullspace;
mod parts;
mod pid;

pub use adaptive::Adaptive;
pub use cartesian::Cartesian;
pub use cic::{Admittance, Cic, ElbowName, OneDof};
pub use cooperative::Cooperative;
pub use hogan::Hogan;
pub use nullspace::Nullspace;
pub use parts::{Axes, AxesName, FrameRef, Gain, Limits, NonFinite, Pose, Tank};
pub use pid::JointPid;

use crate::error::Result;
#[cfg(doc)]
use crate::model::Model;
use core::fmt::Debug;
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// A law built from its description, and the description it was built from (with the run-time
/// changes since: a new stiffness, a moved posture).
pub trait Described: Sized {
    /// What the law drives: a [`Model`], or the two arms of the dual-arm law.
    type Plant;
    /// The law's description.
    type Params: LawParams<Law = Self>;
    /// The name front ends know the law by (`"cartesian"`, `"hogan"`, …).
    const KIND: &'static str;

    /// Build the law for `model` from `params`.
    ///
    /// # Errors
    /// The core's error for the first invalid parameter (it names the parameter).
    fn from_params(plant: &Self::Plant, params: &Self::Params) -> Result<Self>;

    /// The law's parameters now. `from_params` of them builds a law that behaves the same from
    /// a reset.
    fn params(&self) -> Self::Params;
}

/// What every law's description is.
pub trait LawParams: Serialize + DeserializeOwned + JsonSchema + Clone + PartialEq + Debug {
    /// The law it describes.
    type Law: Described<Params = Self>;

    /// Check every parameter against `plant` (lengths, ranges), by building the law.
    ///
    /// # Errors
    /// As [`Described::from_params`].
    fn validate(&self, plant: &<Self::Law as Described>::Plant) -> Result<()> {
        Self::Law::from_params(plant, self).map(|_| ())
    }
}
