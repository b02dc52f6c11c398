//! The safety layer every controller applies to its torque: NaN/∞ guard, torque-rate limit,
//! saturation to the effort limits, and Cartesian error clipping.

use crate::error::{Error, Result};
use crate::model::{Data, Model};
use crate::{gravity, math, JointVector, Vector6};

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
    }
}

/// Limits shared by every controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLimits {
    nv: usize,
    /// `|τ_i| ≤ effort_i` [N·m or N] (`+∞`: no limit).
    pub effort: JointVector,
    /// `|τ_i(k) − τ_i(k−1)| ≤ max_rate_i · dt` [N·m/s] (`+∞`: no limit).
    pub max_rate: JointVector,
    /// Largest Cartesian position error the laws act on \[m\] (`+∞`: no clipping).
    pub max_position_error: f64,
    /// Largest orientation error the laws act on \[rad\] (`+∞`: no clipping).
    pub max_orientation_error: f64,
    /// NaN/∞ handling.
    pub non_finite: NonFinitePolicy,
}

/// The safety layer's memory (the last commanded torque, for the rate limit).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SafetyState {
    previous: JointVector,
    has_previous: bool,
}

impl SafetyState {
    /// Forget the last torque (the next step is not rate limited).
    pub fn reset(&mut self) {
        self.has_previous = false;
    }
}

impl SafetyLimits {
    /// The model's effort limits; no rate limit, no error clipping, safe-torque policy.
    #[must_use]
    pub fn from_model(model: &Model) -> Self {
        SafetyLimits {
            nv: model.nv(),
            effort: model.effort_limits(),
            max_rate: JointVector::repeat(f64::INFINITY),
            max_position_error: f64::INFINITY,
            max_orientation_error: f64::INFINITY,
            non_finite: NonFinitePolicy::SafeTorque,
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

    /// The same limits with a torque-rate limit of `rate` [N·m/s] on every joint.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `rate` is not positive.
    pub fn with_rate_limit(mut self, rate: f64) -> Result<Self> {
        if !(rate > 0.0) {
            return Err(Error::InvalidParameter {
                what: "max_rate",
                reason: "must be positive [N·m/s]",
            });
        }
        self.max_rate = JointVector::repeat(rate);
        Ok(self)
    }

    /// The same limits with Cartesian error clipping \[m\], \[rad\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a bound is not positive.
    pub fn with_error_clipping(mut self, position: f64, orientation: f64) -> Result<Self> {
        if !(position > 0.0 && orientation > 0.0) {
            return Err(Error::InvalidParameter {
                what: "error clipping",
                reason: "bounds must be positive",
            });
        }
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
        for i in self.nv..tau.len() {
            tau[i] = 0.0;
        }
        state.previous = *tau;
        state.has_previous = true;
    }

    /// The safe fallback: `g(q) − D q̇` when the joint state is finite, zero otherwise.
    pub(crate) fn fallback(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        damping: &JointVector,
    ) -> JointVector {
        let mut tau = JointVector::zeros();
        let finite =
            q.len() == self.nv && qd.len() == self.nv && q.iter().chain(qd).all(|x| x.is_finite());
        if finite {
            if let Ok(g) = gravity(model, data, q) {
                for i in 0..self.nv {
                    tau[i] = g[i] - damping[i] * qd[i];
                }
            }
        }
        if !tau.iter().all(|x| x.is_finite()) {
            tau = JointVector::zeros();
        }
        tau
    }

    /// The end of every control law: replace a non-finite requested torque by the fallback,
    /// then rate-limit and saturate. `parts.total` receives the result.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn finish(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        damping: &JointVector,
        state: &mut SafetyState,
        parts: &mut super::TorqueParts,
        dt: f64,
    ) {
        let mut tau = parts.requested();
        if !tau.iter().all(|x| x.is_finite()) {
            parts.flags.non_finite_output = true;
            parts.flags.safe_torque = true;
            tau = self.fallback(model, data, q, qd, damping);
        }
        self.apply(state, &mut tau, dt, &mut parts.flags);
        parts.total = tau;
    }

    /// Handle a non-finite input according to the policy: `Err` for [`NonFinitePolicy::Error`],
    /// otherwise the flagged, limited fallback torque.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn reject_input(
        &self,
        what: &'static str,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        damping: &JointVector,
        state: &mut SafetyState,
        dt: f64,
    ) -> Result<super::TorqueParts> {
        if self.non_finite == NonFinitePolicy::Error {
            return Err(Error::NonFinite { what });
        }
        let mut parts = super::TorqueParts::zeros(self.nv);
        parts.flags.non_finite_input = true;
        parts.flags.safe_torque = true;
        let mut tau = self.fallback(model, data, q, qd, damping);
        let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
        self.apply(state, &mut tau, dt, &mut parts.flags);
        parts.total = tau;
        Ok(parts)
    }
}
