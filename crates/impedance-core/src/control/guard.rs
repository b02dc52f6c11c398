//! The guard every control law goes through: the one input screen before the law and the one
//! finish after it.
//!
//! * [`Guard::screen`]: `dt`, the state's and the limits' lengths, the reference's dimensions
//!   and shape ([`Screen::check_shape`]: a unit quaternion, every number within
//!   [`crate::valid::MAX_REFERENCE`] — a typed error, the law untouched), then NaN/∞ anywhere
//!   in the state (q, q̇, measured wrench) or the reference. A non-finite input follows the
//!   limits' [`NonFinitePolicy`]: the flagged safe torque, or [`Error::NonFinite`] — the same
//!   for every input of every law.
//! * [`Guard::finish`]: the joint-side terms are added (friction compensation,
//!   [`FrictionCompensation`]; joint-limit avoidance, [`JointLimitAvoidance`]), a non-finite requested torque is replaced by the safe
//!   fallback, then the rate limit and the effort saturation are applied
//!   ([`SafetyLimits::apply`]).
//!
//! The safe fallback is `g(q) − D q̇` when the joint state is finite (zero otherwise), with the
//! law's own damping `D`; a law that is an add-on to another (the null-space posture) falls
//! back to `−D q̇` without gravity.

use super::friction::FrictionCompensation;
use super::joint_limits::JointLimitAvoidance;
use super::output::{RobotState, TorqueParts};
use super::safety::{NonFinitePolicy, SafetyLimits, SafetyState};
use super::supervision::Supervision;
use crate::error::{check_len, Error, Result};
use crate::model::{Data, Model};
use crate::valid::check_dt;
use crate::{gravity, JointVector};

/// What the input screen asks of a reference: its dimensions and whether it is finite.
pub trait Screen {
    /// `true` if every number the law will read is finite.
    fn is_finite(&self) -> bool;
    /// Check the reference's dimensions against a plant of `nv` joints (joint references).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`].
    fn check_dimensions(&self, _nv: usize) -> Result<()> {
        Ok(())
    }
    /// Check the reference's finite numbers against the rules of [`crate::valid`]: unit
    /// quaternions, magnitudes within [`crate::valid::MAX_REFERENCE`]. (A non-finite number
    /// is left to the NaN policy.)
    ///
    /// # Errors
    /// [`Error::InvalidParameter`].
    fn check_shape(&self) -> Result<()> {
        Ok(())
    }
    /// [`check_shape`](Self::check_shape), then [`is_finite`](Self::is_finite): one call, so a
    /// reference can do both in one pass over its numbers.
    ///
    /// # Errors
    /// As [`check_shape`](Self::check_shape).
    #[inline]
    fn check_shape_and_finite(&self) -> Result<bool> {
        self.check_shape()?;
        Ok(self.is_finite())
    }
}

/// The joint damping of a fallback [N·m·s/rad].
#[derive(Debug, Clone, Copy)]
pub(crate) enum Damping<'a> {
    /// Per joint.
    PerJoint(&'a JointVector),
    /// The same on every joint.
    Uniform(f64),
}

/// What a law falls back to when its inputs or its result are not finite.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fallback<'a> {
    /// Joint damping of the fallback.
    pub damping: Damping<'a>,
    /// Add gravity compensation `g(q)`.
    pub gravity: bool,
}

impl<'a> Fallback<'a> {
    /// `g(q) − D q̇` (with `gravity`) or `−D q̇`, `D` per joint.
    pub(crate) fn per_joint(damping: &'a JointVector, gravity: bool) -> Self {
        Fallback {
            damping: Damping::PerJoint(damping),
            gravity,
        }
    }

    /// The same with one damping on every joint.
    pub(crate) fn uniform(damping: f64, gravity: bool) -> Self {
        Fallback {
            damping: Damping::Uniform(damping),
            gravity,
        }
    }

    fn damping(&self, i: usize) -> f64 {
        match self.damping {
            Damping::PerJoint(d) => d[i],
            Damping::Uniform(d) => d,
        }
    }
}

/// A law's safety limits, the safety layer's memory, and the joint-side terms every law
/// can add before it (friction compensation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guard {
    limits: SafetyLimits,
    memory: SafetyState,
    friction: Option<FrictionCompensation>,
    limit_avoidance: Option<JointLimitAvoidance>,
    supervision: Option<Supervision>,
}

impl Guard {
    /// A guard applying `limits`.
    #[must_use]
    pub fn new(limits: SafetyLimits) -> Self {
        Guard {
            limits,
            memory: SafetyState::default(),
            friction: None,
            limit_avoidance: None,
            supervision: None,
        }
    }

    /// The supervision (observer, reactions, watchdog, stop), if any.
    #[must_use]
    pub fn supervision(&self) -> Option<&Supervision> {
        self.supervision.as_ref()
    }

    /// Add (or with `None` remove) the supervision, from the next step. The same setup as the
    /// one running keeps the running one's state (observer, fired reactions, stop).
    pub fn set_supervision(&mut self, supervision: Option<Supervision>) {
        match (&self.supervision, &supervision) {
            (Some(now), Some(new)) if now.same_setup(new) => {}
            _ => self.supervision = supervision,
        }
    }

    /// The supervision, to feed its watchdog or trigger its stop.
    pub fn supervision_mut(&mut self) -> Option<&mut Supervision> {
        self.supervision.as_mut()
    }

    /// The law's distance to its target this period \[m or rad\], for the reactions
    /// (computed only when there is a supervision).
    #[inline]
    pub(crate) fn note_distance(&mut self, distance: impl FnOnce() -> f64) {
        if let Some(s) = &mut self.supervision {
            s.note_distance(distance());
        }
    }

    /// The joint-limit avoidance, if any.
    #[must_use]
    pub fn limit_avoidance(&self) -> Option<&JointLimitAvoidance> {
        self.limit_avoidance.as_ref()
    }

    /// Add (or with `None` remove) joint-limit avoidance, from the next step.
    pub fn set_limit_avoidance(&mut self, avoidance: Option<JointLimitAvoidance>) {
        self.limit_avoidance = avoidance;
    }

    /// The friction compensation, if any.
    #[must_use]
    pub fn friction(&self) -> Option<&FrictionCompensation> {
        self.friction.as_ref()
    }

    /// Add (or with `None` remove) friction compensation, from the next step.
    pub fn set_friction(&mut self, friction: Option<FrictionCompensation>) {
        self.friction = friction;
    }

    /// The limits.
    #[must_use]
    pub fn limits(&self) -> &SafetyLimits {
        &self.limits
    }

    /// Replace the limits (the rate-limit history is kept).
    pub fn set_limits(&mut self, limits: SafetyLimits) {
        self.limits = limits;
    }

    /// Forget the last torque (the next step is not rate limited).
    pub fn reset(&mut self) {
        self.memory.reset();
        if let Some(s) = &mut self.supervision {
            s.reset();
        }
    }

    /// The input screen. `Ok(None)`: the inputs are fine, run the law. `Ok(Some(parts))`: an
    /// input is not finite and the policy is the safe torque — return these parts.
    ///
    /// # Errors
    /// Bad `dt`, wrong lengths, and [`Error::NonFinite`] under [`NonFinitePolicy::Error`].
    #[inline]
    pub(crate) fn screen<R: Screen + ?Sized>(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        reference: &R,
        fallback: Fallback<'_>,
        dt: f64,
    ) -> Result<Option<TorqueParts>> {
        match self.check(model, state, reference, dt)? {
            None => Ok(None),
            Some(what) => self
                .reject(what, model, data, state, fallback, dt)
                .map(Some),
        }
    }

    /// The screen's checks: `Ok(Some(what))` names the first non-finite input (the caller
    /// then [`reject`](Self::reject)s it). A small result, so the common path copies nothing.
    ///
    /// # Errors
    /// As [`screen`](Self::screen), but for the NaN policy.
    #[inline]
    pub(crate) fn check<R: Screen + ?Sized>(
        &self,
        model: &Model,
        state: &RobotState<'_>,
        reference: &R,
        dt: f64,
    ) -> Result<Option<&'static str>> {
        check_dt(dt)?;
        let nv = model.nv();
        check_len("q", state.q, nv)?;
        check_len("qd", state.qd, nv)?;
        if self.limits.nv() != nv {
            return Err(Error::DimensionMismatch {
                what: "safety limits",
                expected: nv,
                found: self.limits.nv(),
            });
        }
        if let Some(f) = &self.friction {
            if f.nv() != nv {
                return Err(joint_terms_mismatch("friction", nv, f.nv()));
            }
        }
        if let Some(a) = &self.limit_avoidance {
            if a.nv() != nv {
                return Err(joint_terms_mismatch("limit_avoidance", nv, a.nv()));
            }
        }
        reference.check_dimensions(nv)?;
        let reference_finite = reference.check_shape_and_finite()?;
        let all_finite = crate::error::all_finite;
        let state_finite = all_finite(state.q) & all_finite(state.qd);
        let wrench_finite = all_finite(state.wrench.to_vector6().as_slice());
        if state_finite & wrench_finite & reference_finite {
            return Ok(None);
        }
        // The first that is not, in this order.
        Ok(Some(if !state_finite {
            "state"
        } else if !wrench_finite {
            "measured wrench"
        } else {
            "reference"
        }))
    }

    /// The flagged, limited fallback torque for a non-finite input `what` (or the error, by
    /// policy). For laws that screen an input of their own after [`screen`](Self::screen).
    ///
    /// # Errors
    /// [`Error::NonFinite`] under [`NonFinitePolicy::Error`].
    pub(crate) fn reject(
        &mut self,
        what: &'static str,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        fallback: Fallback<'_>,
        dt: f64,
    ) -> Result<TorqueParts> {
        if self.limits.policy() == NonFinitePolicy::Error {
            return Err(Error::NonFinite { what });
        }
        let mut parts = TorqueParts::zeros(model.nv());
        parts.flags.non_finite_input = true;
        parts.flags.safe_torque = true;
        let mut tau = fallback_torque(model, data, state, fallback);
        self.limits
            .apply(&mut self.memory, &mut tau, dt, &mut parts.flags);
        parts.total = tau;
        Ok(parts)
    }

    /// The finish of every law: add the friction compensation to the feed-forward part (from
    /// the law's own torque, before gravity), replace a non-finite requested torque by the
    /// fallback, then rate-limit and saturate. `parts.total` receives the result.
    #[inline(always)]
    pub(crate) fn finish(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        fallback: Fallback<'_>,
        parts: &mut TorqueParts,
        dt: f64,
    ) {
        if self.friction.is_some() || self.limit_avoidance.is_some() {
            self.add_joint_terms(state, model.nv(), parts);
        }
        parts.sum_requested_into_total();
        if !crate::error::all_finite(&parts.total.as_slice()[..model.nv()]) {
            parts.flags.non_finite_output = true;
            parts.flags.safe_torque = true;
            parts.total = fallback_torque(model, data, state, fallback);
        }
        if self.supervision.is_some() {
            self.supervise(model, data, state, fallback, parts, dt);
        }
        self.limits
            .apply(&mut self.memory, &mut parts.total, dt, &mut parts.flags);
        if let Some(s) = &mut self.supervision {
            s.record(&parts.total);
        }
    }

    /// The supervision's period (out of the step's line): observer, watchdog, reactions,
    /// and the stop blended into the total with the law's damping-only fallback.
    #[inline(never)]
    fn supervise(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        fallback: Fallback<'_>,
        parts: &mut TorqueParts,
        dt: f64,
    ) {
        let Some(s) = &mut self.supervision else {
            return;
        };
        let stop_torque = |data: &mut Data, damping: Option<f64>| {
            let f = match damping {
                Some(d) => Fallback::uniform(d, fallback.gravity),
                None => fallback,
            };
            fallback_torque(model, data, state, f)
        };
        s.supervise(model, data, state, parts, stop_torque, dt);
    }

    /// Add the joint-side terms to the feed-forward part: the friction compensation (from the
    /// law's own torque before gravity), then the joint-limit avoidance. Out of the step's
    /// line, so a law without them pays only the test.
    #[inline(never)]
    fn add_joint_terms(&self, state: &RobotState<'_>, nv: usize, parts: &mut TorqueParts) {
        for i in 0..nv.min(state.q.len()).min(state.qd.len()) {
            let law = parts.stiffness[i] + parts.damping[i] + parts.feedforward[i];
            let mut extra = 0.0;
            if let Some(f) = &self.friction {
                extra += f.compensation(i, state.qd[i], law);
            }
            if let Some(a) = &self.limit_avoidance {
                extra += a.added(i, state.q[i], state.qd[i], law + extra);
            }
            parts.feedforward[i] += extra;
        }
    }

    /// Clip a linear-first Cartesian error to the limits; `true` if it clipped.
    pub(crate) fn clip_error(&self, e: &mut crate::Vector6) -> bool {
        self.limits.clip_error(e)
    }
}

/// `g(q) − D q̇` (or `−D q̇` without gravity) when the joint state is finite, zero otherwise.
fn fallback_torque(
    model: &Model,
    data: &mut Data,
    state: &RobotState<'_>,
    fallback: Fallback<'_>,
) -> JointVector {
    let nv = model.nv();
    let (q, qd) = (state.q, state.qd);
    let mut tau = JointVector::zeros();
    let finite = q.len() == nv && qd.len() == nv && q.iter().chain(qd).all(|x| x.is_finite());
    if finite {
        let g = if fallback.gravity {
            gravity(model, data, q).ok()
        } else {
            None
        };
        if fallback.gravity && g.is_none() {
            return tau;
        }
        for i in 0..nv {
            let gi = g.map_or(0.0, |g| g[i]);
            tau[i] = gi - fallback.damping(i) * qd[i];
        }
    }
    if !tau.iter().all(|x| x.is_finite()) {
        tau = JointVector::zeros();
    }
    tau
}

/// The error of a joint-side term for another number of joints (out of the step's line).
#[cold]
#[inline(never)]
pub(crate) fn joint_terms_mismatch(what: &'static str, expected: usize, found: usize) -> Error {
    Error::DimensionMismatch {
        what,
        expected,
        found,
    }
}
