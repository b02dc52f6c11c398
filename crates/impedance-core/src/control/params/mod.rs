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
mod friction;
mod guarding;
mod hogan;
mod limit_avoidance;
mod nullspace;
mod one_dof;
mod parts;
mod pid;
mod selection;
mod supervision;
mod wrist;

pub use adaptive::Adaptive;
pub use cartesian::{Cartesian, TaskMode};
pub use cic::{Admittance, Cic, ElbowName};
pub use cooperative::Cooperative;
pub use friction::{Direction as FrictionDirectionName, Friction};
pub use hogan::Hogan;
pub use limit_avoidance::{LimitAvoidance, Profile as LimitProfileName};
pub use nullspace::Nullspace;
pub use one_dof::OneDof;
pub use parts::{Axes, AxesName, FrameRef, Gain, Limits, NonFinite, Pose, Tank};
pub use pid::JointPid;
pub use selection::{AxisKind, SelectedAxes, DEFAULT_FORCE_INTEGRAL, DEFAULT_FORCE_INTEGRAL_LIMIT};
pub use supervision::{
    ForceSource as ForceSourceName, Observer, Reaction as ReactionParams, Stop, Supervision, Then,
    TorqueSource as TorqueSourceName, Watchdog as WatchdogParams, When,
};
pub use wrist::{Sensor, SensorAdmittance, Tool, ToolName};

use crate::error::{Error, Result};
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

    /// Change the running law to `params` (its [`params`](Self::params) with some fields
    /// changed), keeping its state (filters, tank level, integrals, rate-limit history).
    ///
    /// The whole description is checked first, by building a law from it; a changed field
    /// that only construction sets (a frame, a tank, a mass) is refused by name; then each
    /// changed run-time field goes through the law's own run-time method, as a typed setter
    /// would: a stiffness is requested and paid by the tank, a damping replaced, a posture
    /// target moved, the safety limits replaced. Nothing changes on an error.
    ///
    /// It builds a law and allocates: change parameters between control periods, or from the
    /// control thread with the typed setters (`set_spring`, `set_stiffness`, …), which do not.
    ///
    /// # Errors
    /// As [`from_params`](Self::from_params); [`Error::InvalidParameter`] naming a changed
    /// construction-only field.
    fn set_params(&mut self, plant: &Self::Plant, params: &Self::Params) -> Result<()> {
        let next = Self::from_params(plant, params)?;
        let (now, new) = (self.params(), next.params());
        if let Some(field) = Self::fixed_change(&now, &new) {
            return Err(Error::InvalidParameter {
                what: field,
                reason: "only a new law can change it (it is set when the law is built)",
            });
        }
        self.take_changes(next, &now, &new)
    }

    /// The fields [`set_params`](Self::set_params) changes; the others only construction sets.
    const RUN_TIME: &'static [&'static str];

    /// The first field only construction sets that differs between `now` and `new` (both
    /// [`params`](Self::params) of a law, so written alike).
    fn fixed_change(now: &Self::Params, new: &Self::Params) -> Option<&'static str>;

    /// Take from `next` (built from `new`) each run-time field that differs between `now` (this
    /// law's) and `new`, through this law's run-time methods. `next` passed every check.
    ///
    /// # Errors
    /// A run-time method's (none is expected: `next` was built from the same values).
    fn take_changes(&mut self, next: Self, now: &Self::Params, new: &Self::Params) -> Result<()>;
}

/// The associated items of a single-arm law's `impl Described`: its plant (a [`Model`]), its
/// description and its kind — `law_header!(Description, "kind");`.
macro_rules! law_header {
    ($params:ty, $kind:literal) => {
        type Plant = crate::model::Model;
        type Params = $params;
        const KIND: &'static str = $kind;
    };
}
pub(crate) use law_header;

/// Each description names its law (one line per law, here).
macro_rules! describes {
    ($($params:ty => $law:ty),* $(,)?) => {$(
        impl LawParams for $params {
            type Law = $law;
        }
    )*};
}

describes!(
    Cartesian => crate::control::CartesianImpedance,
    Hogan => crate::control::HoganImpedance,
    JointPid => crate::control::JointPid,
    Adaptive => crate::control::AdaptiveForceTracking,
    Nullspace => crate::control::NullspacePosture,
    Cooperative => crate::control::CooperativeImpedance,
    Cic => crate::control::AdmittanceControl,
    OneDof => crate::control::OneDofImpedance,
);

/// A law's `RUN_TIME` and `fixed_change`, from the split of its description's fields:
/// `run_time_fields! { Type; fixed: a, b; run_time: c, d; }` (and optionally `also: |now,
/// new| …;`, a rule checked first). Every field of `Type` must be listed on one side or the
/// other (a new field fails to compile until it is), so none is changed at run time by
/// omission.
macro_rules! run_time_fields {
    ($ty:ident; fixed: $($fixed:ident),*; run_time: $($runtime:ident),*;
     $(also: |$a:ident, $b:ident| $also:expr;)?) => {
        const RUN_TIME: &'static [&'static str] = &[$(stringify!($runtime)),*];

        fn fixed_change(now: &$ty, new: &$ty) -> Option<&'static str> {
            let $ty { $($fixed: _,)* $($runtime: _,)* } = now;
            let _ = new; // (a law with no construction-only field compares nothing)
            let first: Option<&'static str> = None;
            $(let first = first.or_else(|| {
                let ($a, $b) = (now, new);
                $also
            });)?
            first$(.or_else(|| (now.$fixed != new.$fixed).then_some(stringify!($fixed))))*
        }
    };
}
pub(crate) use run_time_fields;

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
