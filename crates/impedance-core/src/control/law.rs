//! The one interface of every control law ([`ControlLaw`]), what it is driven with
//! ([`Plant`], [`Screen`]) and what it returns ([`LawOutput`]).
//!
//! A consumer — the simulator, the Python bindings, a C ABI, a real-time loop — drives any law
//! the same way: build it from its gains, then call [`ControlLaw::update`] once per period with
//! the plant's model and workspace, the measured state, the law's reference and `dt`. Every
//! law goes through the same [`Guard`](super::Guard): one input screen and one finish.

pub use super::guard::Screen;
use super::guard::{Fallback, Guard};
use super::output::{RobotState, TorqueParts};
use crate::error::{Error, Result};
use crate::model::{Data, Model};
use crate::spatial::Twist;
use crate::JointVector;
use nalgebra::Isometry3;

/// What a law drives: one arm ([`Model`]) or the two arms of paper S3 ([`DualArm`]).
pub trait Plant {
    /// The reusable workspace every algorithm writes into.
    type Data;
    /// The measured state of one control step.
    type State<'a>;
    /// Number of arms.
    const ARMS: usize;
    /// Degrees of freedom of arm `arm` (0 for an arm that does not exist).
    fn arm_nv(&self, arm: usize) -> usize;
    /// A fresh workspace for this plant.
    fn new_data(&self) -> Self::Data;
    /// The plant's state from one state per arm (`states.len() == ARMS`).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for another number of arms.
    fn state<'a>(states: &[RobotState<'a>]) -> Result<Self::State<'a>>;
}

impl Plant for Model {
    type Data = Data;
    type State<'a> = RobotState<'a>;
    const ARMS: usize = 1;

    fn arm_nv(&self, arm: usize) -> usize {
        if arm == 0 {
            self.nv()
        } else {
            0
        }
    }

    fn new_data(&self) -> Data {
        Data::new(self)
    }

    fn state<'a>(states: &[RobotState<'a>]) -> Result<RobotState<'a>> {
        match states {
            [s] => Ok(*s),
            _ => Err(Error::DimensionMismatch {
                what: "arm states",
                expected: 1,
                found: states.len(),
            }),
        }
    }
}

/// The two arms of a cooperative cell (paper S3), each model in its own base frame.
#[derive(Debug, Clone)]
pub struct DualArm {
    /// Arm 1 and arm 2.
    pub arms: [Model; 2],
}

impl Plant for DualArm {
    type Data = [Data; 2];
    type State<'a> = [RobotState<'a>; 2];
    const ARMS: usize = 2;

    fn arm_nv(&self, arm: usize) -> usize {
        self.arms.get(arm).map_or(0, Model::nv)
    }

    fn new_data(&self) -> [Data; 2] {
        [Data::new(&self.arms[0]), Data::new(&self.arms[1])]
    }

    fn state<'a>(states: &[RobotState<'a>]) -> Result<[RobotState<'a>; 2]> {
        match states {
            [a, b] => Ok([*a, *b]),
            _ => Err(Error::DimensionMismatch {
                what: "arm states",
                expected: 2,
                found: states.len(),
            }),
        }
    }
}

/// The shape rule of a reference made of a pose and twists (or accelerations, wrenches as
/// 6-vectors): [`crate::valid::check_pose_shape`] and [`crate::valid::check_magnitude`].
pub(crate) fn check_pose_and(pose: &Isometry3<f64>, sixes: &[crate::Vector6]) -> Result<()> {
    crate::valid::check_pose_shape("reference pose", pose)?;
    for v in sixes {
        crate::valid::check_magnitude("reference", v.as_slice())?;
    }
    Ok(())
}

pub(crate) use crate::valid::pose_is_finite;

/// `true` if every twist (or acceleration) is finite.
pub(crate) fn twists_are_finite(twists: &[&Twist]) -> bool {
    twists
        .iter()
        .all(|t| crate::error::all_finite(t.to_vector6().as_slice()))
}

impl Screen for f64 {
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }

    fn check_shape(&self) -> Result<()> {
        crate::valid::check_magnitude("reference", &[*self])
    }
}

impl Screen for nalgebra::Vector3<f64> {
    fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }

    fn check_shape(&self) -> Result<()> {
        crate::valid::check_magnitude("reference", self.as_slice())
    }
}

/// What every law's output offers: the torque parts of each arm it drives.
pub trait LawOutput {
    /// One entry per arm.
    fn torques(&self) -> &[TorqueParts];
}

impl LawOutput for TorqueParts {
    fn torques(&self) -> &[TorqueParts] {
        core::slice::from_ref(self)
    }
}

/// `LawOutput` for the outputs of single-arm laws, from the path to their torque parts.
macro_rules! single_arm_outputs {
    ($($ty:ty => $($field:ident).+;)*) => {
        $(impl LawOutput for $ty {
            fn torques(&self) -> &[TorqueParts] {
                core::slice::from_ref(&self.$($field).+)
            }
        })*
    };
}

single_arm_outputs! {
    super::CartesianOutput => torque;
    super::HoganOutput => torque;
    super::PidOutput => torque;
    super::AdaptiveForceOutput => inner.torque;
    super::NullspaceOutput => torque;
    super::AdmittanceOutput => pid.torque;
}

/// The inputs of one step on one arm.
pub(crate) struct Step<'a, 'b, R> {
    pub model: &'a Model,
    pub data: &'a mut Data,
    pub state: &'a RobotState<'b>,
    pub reference: &'a R,
    pub dt: f64,
}

impl<'a, 'b, R> Step<'a, 'b, R> {
    /// `(model, data, state, reference, dt)`.
    pub(crate) fn parts(self) -> (&'a Model, &'a mut Data, &'a RobotState<'b>, &'a R, f64) {
        (self.model, self.data, self.state, self.reference, self.dt)
    }
}

/// What a single-arm law gives the one guarded step ([`guarded_step`]); [`guarded_law!`]
/// turns it into the law's [`ControlLaw`] implementation.
pub(crate) trait Guarded {
    /// As [`ControlLaw::Reference`].
    type Reference: Screen;
    /// As [`ControlLaw::Output`].
    type Output: LawOutput;
    /// The law's guard and what it falls back to.
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>);
    /// The law's guard.
    fn guard_ref(&self) -> &Guard;
    /// The output for screened-out inputs: the guard's safe torque, no law terms (with zero
    /// torques, the blank output of [`ControlLaw::blank_output`]).
    fn rejected(&self, torque: TorqueParts) -> Self::Output;
    /// The law on screened inputs, written into `out` (it ends in [`Guard::finish`]).
    fn law(&mut self, step: Step<'_, '_, Self::Reference>, out: &mut Self::Output) -> Result<()>;
    /// As [`ControlLaw::reset`].
    fn reset_law(&mut self);
}

/// Screen, then run the law or write its safe output: the one shape of every single-arm step.
#[inline]
pub(crate) fn guarded_step<L: Guarded>(
    law: &mut L,
    step: Step<'_, '_, L::Reference>,
    out: &mut L::Output,
) -> Result<()> {
    let (guard, fallback) = law.guard();
    if let Some(what) = guard.check(step.model, step.state, step.reference, step.dt)? {
        let torque = guard.reject(what, step.model, step.data, step.state, fallback, step.dt)?;
        *out = law.rejected(torque);
        return Ok(());
    }
    law.law(step, out)
}

/// The three methods of a joint-side term of the guard (`with_…`, `set_…`, and its getter), for
/// every law [`guarded_law!`] makes.
macro_rules! joint_term_methods {
    ($what:literal, $link:literal, $ty:ident, $with:ident, $set:ident, $get:ident) => {
        #[doc = concat!("Add ", $what, " (see ", $link, "), in the one finish before the safety layer.")]
        #[must_use]
        pub fn $with(mut self, term: $crate::control::$ty) -> Self {
            self.$set(Some(term));
            self
        }

        #[doc = concat!("Add, replace or (`None`) remove the ", $what, " while the law runs.")]
        pub fn $set(&mut self, term: Option<$crate::control::$ty>) {
            $crate::control::law::Guarded::guard(self).0.$set(term);
        }

        #[doc = concat!("The ", $what, ", if any.")]
        #[must_use]
        pub fn $get(&self) -> Option<&$crate::control::$ty> {
            $crate::control::law::Guarded::guard_ref(self).$get()
        }
    };
}
pub(crate) use joint_term_methods;

/// `impl ControlLaw` for a single-arm [`Guarded`] law (with the same reference and output
/// types) named `$name`, and its `with_limits` and `limits`.
macro_rules! guarded_law {
    ($ty:ty, $reference:ty, $output:ty, $name:literal) => {
        impl $crate::control::ControlLaw for $ty {
            type Plant = $crate::Model;
            type Reference = $reference;
            type Output = $output;
            const NAME: &'static str = $name;

            #[inline]
            fn update_into(
                &mut self,
                model: &$crate::Model,
                data: &mut $crate::Data,
                state: &$crate::control::RobotState<'_>,
                reference: &Self::Reference,
                dt: f64,
                out: &mut Self::Output,
            ) -> $crate::Result<()> {
                let step = $crate::control::law::Step {
                    model,
                    data,
                    state,
                    reference,
                    dt,
                };
                $crate::control::law::guarded_step(self, step, out)
            }

            fn blank_output(&self, model: &$crate::Model) -> Self::Output {
                $crate::control::law::Guarded::rejected(
                    self,
                    $crate::control::TorqueParts::zeros(model.nv()),
                )
            }

            fn reset(&mut self) {
                $crate::control::law::Guarded::reset_law(self);
            }

            fn supervision_mut(&mut self) -> Option<&mut $crate::control::Supervision> {
                $crate::control::law::Guarded::guard(self).0.supervision_mut()
            }
        }

        impl $ty {
            /// Replace the safety limits.
            #[must_use]
            pub fn with_limits(mut self, limits: $crate::control::SafetyLimits) -> Self {
                self.set_limits(limits);
                self
            }

            /// Replace the safety limits while the law runs (from the next step; the
            /// rate-limit history is kept, so a lower rate limit holds from the last torque).
            pub fn set_limits(&mut self, limits: $crate::control::SafetyLimits) {
                $crate::control::law::Guarded::guard(self)
                    .0
                    .set_limits(limits);
            }

            $crate::control::law::joint_term_methods!(
                "joint friction compensation",
                "[`FrictionCompensation`](crate::control::FrictionCompensation)",
                FrictionCompensation,
                with_friction,
                set_friction,
                friction
            );
            $crate::control::law::joint_term_methods!(
                "joint-limit avoidance",
                "[`JointLimitAvoidance`](crate::control::JointLimitAvoidance)",
                JointLimitAvoidance,
                with_limit_avoidance,
                set_limit_avoidance,
                limit_avoidance
            );
            $crate::control::law::joint_term_methods!(
                "supervision",
                "[`Supervision`](crate::control::Supervision): contact observer, reactions, watchdog, stop",
                Supervision,
                with_supervision,
                set_supervision,
                supervision
            );

            /// The safety limits.
            #[must_use]
            pub fn limits(&self) -> &$crate::control::SafetyLimits {
                $crate::control::law::Guarded::guard_ref(self).limits()
            }
        }
    };
}
pub(crate) use guarded_law;

/// The one interface of every control law.
///
/// `update` screens the inputs (lengths, `dt`, NaN/∞ by the law's
/// [`NonFinitePolicy`](super::NonFinitePolicy)), computes the law, and finishes through the
/// safety layer (fallback torque for a non-finite result, rate limit, saturation); `reset`
/// forgets the law's memory (integrators, filters, tank, rate-limit history).
pub trait ControlLaw {
    /// What the law drives: [`Model`] for one arm, [`DualArm`] for S3.
    type Plant: Plant + ?Sized;
    /// What the law tracks (a pose, a joint position, a force, an object trajectory).
    type Reference: Screen;
    /// What one step returns: the torques and the law's own terms.
    type Output: LawOutput;
    /// A short snake_case name (`"cartesian_impedance"`), for logs and foreign interfaces.
    const NAME: &'static str;

    /// One control step of `dt` \[s\], written into `out`: the form for a real-time loop,
    /// which keeps one output (from [`blank_output`](Self::blank_output)) and reuses it, so a
    /// step neither allocates nor copies its few-kB output. Every field of `out` is rewritten;
    /// after an error its contents are unspecified.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for wrong lengths, [`Error::InvalidParameter`] for a bad
    /// `dt`, [`Error::NonFinite`] for NaN/∞ inputs under [`NonFinitePolicy::Error`]
    /// (otherwise a flagged safe torque is returned), model errors.
    ///
    /// [`NonFinitePolicy::Error`]: super::NonFinitePolicy::Error
    fn update_into(
        &mut self,
        model: &Self::Plant,
        data: &mut <Self::Plant as Plant>::Data,
        state: &<Self::Plant as Plant>::State<'_>,
        reference: &Self::Reference,
        dt: f64,
        out: &mut Self::Output,
    ) -> Result<()>;

    /// An output for `model` with zero torques and no law terms, for
    /// [`update_into`](Self::update_into).
    fn blank_output(&self, model: &Self::Plant) -> Self::Output;

    /// One control step of `dt` \[s\], returning its output (by value: a copy of a few kB
    /// at capacity 64; [`update_into`](Self::update_into) avoids it).
    ///
    /// # Errors
    /// As [`update_into`](Self::update_into).
    fn update(
        &mut self,
        model: &Self::Plant,
        data: &mut <Self::Plant as Plant>::Data,
        state: &<Self::Plant as Plant>::State<'_>,
        reference: &Self::Reference,
        dt: f64,
    ) -> Result<Self::Output> {
        let mut out = self.blank_output(model);
        self.update_into(model, data, state, reference, dt, &mut out)?;
        Ok(out)
    }

    /// Forget everything the law remembers between steps.
    fn reset(&mut self);

    /// The law's running [`Supervision`](super::Supervision), if it has one (the single-arm
    /// laws can; `None` otherwise).
    fn supervision_mut(&mut self) -> Option<&mut super::Supervision> {
        None
    }

    /// A new reference has arrived: the supervision's watchdog starts its clock again
    /// (nothing without a supervision).
    fn feed_reference(&mut self) {
        if let Some(s) = self.supervision_mut() {
            s.feed();
        }
    }

    /// Ramp into the supervision's damping-only stop now; `false`, and nothing happens,
    /// without a supervision.
    fn stop(&mut self) -> bool {
        match self.supervision_mut() {
            Some(s) => {
                s.stop();
                true
            }
            None => false,
        }
    }
}

/// A joint-space reference: positions and velocities, `nv` entries each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference {
    nv: usize,
    /// Desired positions `q_d` [rad or m].
    pub q: JointVector,
    /// Desired velocities `q̇_d` [rad/s or m/s].
    pub qd: JointVector,
}

impl JointReference {
    /// `q_d` and `q̇_d` (same length, at most [`crate::MAX_NV`]).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::CapacityExceeded`].
    pub fn new(q: &[f64], qd: &[f64]) -> Result<Self> {
        if q.len() > crate::MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "joints",
                capacity: crate::MAX_NV,
            });
        }
        crate::error::check_len("qd_d", qd, q.len())?;
        let mut r = JointReference {
            nv: q.len(),
            q: JointVector::zeros(),
            qd: JointVector::zeros(),
        };
        r.q.as_mut_slice()[..q.len()].copy_from_slice(q);
        r.qd.as_mut_slice()[..q.len()].copy_from_slice(qd);
        Ok(r)
    }

    /// `q_d` at rest (`q̇_d = 0`).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn position(q: &[f64]) -> Result<Self> {
        Self::new(q, &[0.0; crate::MAX_NV][..q.len().min(crate::MAX_NV)])
    }

    /// Number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Replace `q_d` and `q̇_d` in place (no allocation; same length as before).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`].
    pub fn set(&mut self, q: &[f64], qd: &[f64]) -> Result<()> {
        crate::error::check_len("q_d", q, self.nv)?;
        crate::error::check_len("qd_d", qd, self.nv)?;
        self.q.as_mut_slice()[..self.nv].copy_from_slice(q);
        self.qd.as_mut_slice()[..self.nv].copy_from_slice(qd);
        Ok(())
    }
}

impl Screen for JointReference {
    fn is_finite(&self) -> bool {
        self.q.as_slice()[..self.nv]
            .iter()
            .chain(&self.qd.as_slice()[..self.nv])
            .all(|x| x.is_finite())
    }

    fn check_dimensions(&self, nv: usize) -> Result<()> {
        if self.nv == nv {
            Ok(())
        } else {
            Err(Error::DimensionMismatch {
                what: "joint reference",
                expected: nv,
                found: self.nv,
            })
        }
    }

    fn check_shape(&self) -> Result<()> {
        crate::valid::check_magnitude("joint reference", &self.q.as_slice()[..self.nv])?;
        crate::valid::check_magnitude("joint reference", &self.qd.as_slice()[..self.nv])
    }
}
