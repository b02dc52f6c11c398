//! The safety layer every controller applies to its torque: NaN/∞ guard, torque-rate limit,
//! saturation to the effort limits, and Cartesian error clipping.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::{math, JointVector, Vector6};

/// What to do when an input (state, reference, measurement) is NaN or infinite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NonFinitePolicy {
    /// Return a safe torque and flag it: gravity compensation plus the controller's joint
    /// damping if the joint state is finite, zero torque otherwise.
    #[default]
    SafeTorque,
    /// Return [`Error::NonFinite`].
    Error,
}

/// What the safety layer did in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "params", derive(serde::Serialize))]
pub struct SafetyFlags {
    /// At least one joint torque was clipped to its effort limit.
    pub saturated: bool,
    /// At least one joint torque change was limited by the rate limit.
    pub rate_limited: bool,
    /// The Cartesian error was clipped.
    pub error_clipped: bool,
    /// An input was NaN or infinite.
    pub non_finite_input: bool,
    /// The law produced a NaN or infinite torque (e.g. at a singularity) and it was replaced.
    pub non_finite_output: bool,
    /// The safe fallback torque was commanded instead of the law's.
    pub safe_torque: bool,
    /// An energy tank scaled the non-passive terms down.
    pub tank_limited: bool,
    /// A reaction has fired (this period or before; see [`Supervision`](super::Supervision)).
    pub reacted: bool,
    /// The reference is older than the watchdog's timeout.
    pub reference_stale: bool,
    /// The law is stopping: its torque ramps into (or is) the damping-only torque.
    pub stopping: bool,
    /// The stop has ended: ramp over and the arm at rest.
    pub stopped: bool,
}

impl SafetyFlags {
    /// `true` if anything at all was changed or flagged.
    #[must_use]
    pub fn any(&self) -> bool {
        self.saturated
            || self.rate_limited
            || self.error_clipped
            || self.non_finite_input
            || self.non_finite_output
            || self.safe_torque
            || self.tank_limited
            || self.reacted
            || self.reference_stale
            || self.stopping
            || self.stopped
    }
}

/// Limits shared by every controller, built only through validating constructors.
///
/// Every effort and rate limit is finite and ≥ 0, or `+∞` (explicitly unbounded); NaN,
/// negative and `−∞` limits are refused with [`Error::InvalidParameter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLimits {
    nv: usize,
    effort: JointVector,
    max_rate: JointVector,
    max_position_error: f64,
    max_orientation_error: f64,
    non_finite: NonFinitePolicy,
}

/// The safety layer's memory (the last commanded torque, for the rate limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyState {
    previous: JointVector,
    has_previous: bool,
}

impl Default for SafetyState {
    fn default() -> Self {
        SafetyState {
            previous: JointVector::zeros(),
            has_previous: false,
        }
    }
}

impl SafetyState {
    /// Forget the last torque (the next step is not rate limited).
    pub fn reset(&mut self) {
        self.has_previous = false;
    }
}

/// `true` for a limit that is finite and ≥ 0, or `+∞`.
fn valid_limit(x: f64) -> bool {
    x >= 0.0
}

impl SafetyLimits {
    /// The model's effort limits; no rate limit, no error clipping, safe-torque policy.
    ///
    /// A joint whose model limit is not a valid bound (NaN, negative) gets none here; the
    /// model loaders refuse such limits.
    #[must_use]
    pub fn from_model(model: &Model) -> Self {
        let mut effort = model.effort_limits();
        for e in effort.iter_mut() {
            if !valid_limit(*e) {
                *e = f64::INFINITY;
            }
        }
        SafetyLimits {
            effort,
            ..Self::unlimited(model.nv())
        }
    }

    /// No limits at all for `nv` joints.
    #[must_use]
    pub fn unlimited(nv: usize) -> Self {
        SafetyLimits {
            nv,
            effort: JointVector::repeat(f64::INFINITY),
            max_rate: JointVector::repeat(f64::INFINITY),
            max_position_error: f64::INFINITY,
            max_orientation_error: f64::INFINITY,
            non_finite: NonFinitePolicy::SafeTorque,
        }
    }

    fn per_joint(&self, what: &'static str, limits: &[f64]) -> Result<JointVector> {
        crate::error::check_len(what, limits, self.nv)?;
        if !limits.iter().all(|x| valid_limit(*x)) {
            return Err(Error::InvalidParameter {
                what,
                reason: "each limit must be finite and ≥ 0, or +∞ for none",
            });
        }
        let mut v = JointVector::repeat(f64::INFINITY);
        v.as_mut_slice()[..self.nv].copy_from_slice(limits);
        Ok(v)
    }

    /// The same limits with effort bounds `|τ_i| ≤ effort_i` [N·m or N], `nv` entries.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`]; [`Error::InvalidParameter`] for a NaN or negative bound.
    pub fn with_effort(mut self, effort: &[f64]) -> Result<Self> {
        self.effort = self.per_joint("effort", effort)?;
        Ok(self)
    }

    /// The same limits with per-joint torque-rate bounds [N·m/s], `nv` entries.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`]; [`Error::InvalidParameter`] for a NaN or negative bound.
    pub fn with_rate_limits(mut self, rates: &[f64]) -> Result<Self> {
        self.max_rate = self.per_joint("max_rate", rates)?;
        Ok(self)
    }

    /// The same limits with a torque-rate limit of `rate` [N·m/s] on every joint.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `rate` is not positive.
    pub fn with_rate_limit(mut self, rate: f64) -> Result<Self> {
        crate::valid::check_bound("max_rate", rate)?;
        self.max_rate = JointVector::repeat(rate);
        Ok(self)
    }

    /// The same limits with Cartesian error clipping \[m\], \[rad\] (`+∞`: none).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a bound is not positive.
    pub fn with_error_clipping(mut self, position: f64, orientation: f64) -> Result<Self> {
        crate::valid::check_bound("max_position_error", position)?;
        crate::valid::check_bound("max_orientation_error", orientation)?;
        self.max_position_error = position;
        self.max_orientation_error = orientation;
        Ok(self)
    }

    /// The same limits with another NaN policy.
    #[must_use]
    pub fn with_policy(mut self, policy: NonFinitePolicy) -> Self {
        self.non_finite = policy;
        self
    }

    /// Effort bounds [N·m or N], `nv` entries (`+∞`: none).
    #[must_use]
    pub fn effort(&self) -> &[f64] {
        &self.effort.as_slice()[..self.nv]
    }

    /// Torque-rate bounds [N·m/s], `nv` entries (`+∞`: none).
    #[must_use]
    pub fn max_rate(&self) -> &[f64] {
        &self.max_rate.as_slice()[..self.nv]
    }

    /// Largest Cartesian position error the laws act on \[m\] (`+∞`: no clipping).
    #[must_use]
    pub fn max_position_error(&self) -> f64 {
        self.max_position_error
    }

    /// Largest orientation error the laws act on \[rad\] (`+∞`: no clipping).
    #[must_use]
    pub fn max_orientation_error(&self) -> f64 {
        self.max_orientation_error
    }

    /// The NaN/∞ policy.
    #[must_use]
    pub fn policy(&self) -> NonFinitePolicy {
        self.non_finite
    }

    /// Number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Clip a linear-first Cartesian error `[e_p; e_o]` to the configured norms; returns
    /// `true` if it clipped.
    pub fn clip_error(&self, e: &mut Vector6) -> bool {
        let mut clipped = false;
        for (start, bound) in [
            (0, self.max_position_error),
            (3, self.max_orientation_error),
        ] {
            let n = math::sqrt(
                e[start] * e[start] + e[start + 1] * e[start + 1] + e[start + 2] * e[start + 2],
            );
            if n > bound {
                let s = bound / n;
                for i in start..start + 3 {
                    e[i] *= s;
                }
                clipped = true;
            }
        }
        clipped
    }

    /// Rate-limit, then saturate `tau` in place; remembers the result for the next step.
    /// (Saturation after the rate limit keeps both bounds: clipping to a box that contains
    /// the previous torque never increases the change.)
    pub fn apply(
        &self,
        state: &mut SafetyState,
        tau: &mut JointVector,
        dt: f64,
        flags: &mut SafetyFlags,
    ) {
        for i in 0..self.nv {
            if state.has_previous && self.max_rate[i].is_finite() {
                let step = self.max_rate[i] * dt;
                let lo = state.previous[i] - step;
                let hi = state.previous[i] + step;
                if tau[i] < lo || tau[i] > hi {
                    tau[i] = math::clamp(tau[i], lo, hi);
                    flags.rate_limited = true;
                }
            }
            let e = self.effort[i];
            if tau[i] > e || tau[i] < -e {
                tau[i] = math::clamp(tau[i], -e, e);
                flags.saturated = true;
            }
        }
        // Entries past `nv` are zero by construction (every torque starts from zeros).
        state.previous.as_mut_slice()[..self.nv].copy_from_slice(&tau.as_slice()[..self.nv]);
        state.has_previous = true;
    }
}
