//! Joint PID with gravity compensation (paper S2 eq. 18, paper S3 eq. 10):
//! `τ = K_P (q_d − q) + K_I ∫(q_d − q) dt + K_D (q̇_d − q̇) + g(q)`.

use super::guard::{Fallback, Guard};
use super::law::{guarded_law, Guarded, JointReference, Step};
use super::safety::SafetyLimits;
use super::TorqueParts;
use crate::error::{check_len, Error, Result};
use crate::model::Model;
use crate::{gravity, JointVector, MAX_NV};

/// Gains of [`JointPid`], one entry per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPidGains {
    nv: usize,
    /// `K_P` [N·m/rad].
    pub kp: JointVector,
    /// `K_I` [N·m/(rad·s)].
    pub ki: JointVector,
    /// `K_D` [N·m·s/rad].
    pub kd: JointVector,
    /// Anti-windup: `|K_I ∫e| ≤ integral_limit` [N·m] (`+∞`: none).
    pub integral_limit: JointVector,
    /// Derivative on the measurement (`−K_D q̇`) instead of on the error: no kick when `q̇_d`
    /// jumps.
    pub derivative_on_measurement: bool,
    /// Add `g(q)` (S2's "PID with gravity compensation"; `K_G = 1` in torque units).
    pub gravity_compensation: bool,
}

impl JointPidGains {
    /// From per-joint `K_P`, `K_I`, `K_D` (all ≥ 0, same length); gravity compensation on.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::InvalidParameter`].
    pub fn new(kp: &[f64], ki: &[f64], kd: &[f64]) -> Result<Self> {
        let nv = kp.len();
        if nv > MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "joints",
                capacity: MAX_NV,
            });
        }
        check_len("ki", ki, nv)?;
        check_len("kd", kd, nv)?;
        crate::valid::check_gains("PID gains", kp.iter().chain(ki).chain(kd))?;
        let v = |s: &[f64]| {
            let mut x = JointVector::zeros();
            x.as_mut_slice()[..nv].copy_from_slice(s);
            x
        };
        Ok(JointPidGains {
            nv,
            kp: v(kp),
            ki: v(ki),
            kd: v(kd),
            integral_limit: JointVector::repeat(f64::INFINITY),
            derivative_on_measurement: false,
            gravity_compensation: true,
        })
    }

    /// Pole placement for joints modelled as inertias `J_i` [kg·m²] (e.g. `M_ii` plus
    /// armature): the closed loop `J s³ + K_D s² + K_P s + K_I` gets the three real poles
    /// `poles` \[1/s\], the same for every joint: `K_D = −J Σp`, `K_P = J Σ pᵢpⱼ`,
    /// `K_I = −J p₁p₂p₃`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless every pole is negative and every inertia positive.
    pub fn pole_placement(inertia: &[f64], poles: [f64; 3]) -> Result<Self> {
        if poles.iter().any(|p| !(*p < 0.0)) || inertia.iter().any(|j| !(*j > 0.0)) {
            return Err(Error::InvalidParameter {
                what: "pole placement",
                reason: "poles must be negative and inertias positive",
            });
        }
        let [a, b, c] = poles;
        let sum = a + b + c;
        let pairs = a * b + a * c + b * c;
        let prod = a * b * c;
        let n = inertia.len();
        let mut kp = [0.0; MAX_NV];
        let mut ki = [0.0; MAX_NV];
        let mut kd = [0.0; MAX_NV];
        for i in 0..n.min(MAX_NV) {
            kd[i] = -inertia[i] * sum;
            kp[i] = inertia[i] * pairs;
            ki[i] = -inertia[i] * prod;
        }
        Self::new(&kp[..n], &ki[..n], &kd[..n])
    }

    /// The same gains with an anti-windup bound [N·m] on every joint.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative bound.
    pub fn with_integral_limit(mut self, limit: f64) -> Result<Self> {
        if !(limit >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "integral_limit",
                reason: "must be non-negative [N·m]",
            });
        }
        self.integral_limit = JointVector::repeat(limit);
        Ok(self)
    }

    /// As [`with_integral_limit`](Self::with_integral_limit), one bound per joint.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`]; [`Error::InvalidParameter`] for a negative or NaN bound.
    pub fn with_integral_limits(mut self, limits: &[f64]) -> Result<Self> {
        check_len("integral_limit", limits, self.nv)?;
        if !limits.iter().all(|l| *l >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "integral_limit",
                reason: "must be non-negative [N·m]",
            });
        }
        self.integral_limit.as_mut_slice()[..self.nv].copy_from_slice(limits);
        Ok(self)
    }

    /// Number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }
}

/// Output of a [`JointPid`] step: `stiffness` = P, `damping` = D, `feedforward` = I,
/// `gravity` = g(q).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput {
    /// Torque and its parts.
    pub torque: TorqueParts,
    /// Position error `q_d − q`.
    pub error: JointVector,
    /// The integral `∫(q_d − q) dt` after anti-windup.
    pub integral: JointVector,
}

/// Joint-space PID with gravity compensation and anti-windup.
#[derive(Debug, Clone)]
pub struct JointPid {
    gains: JointPidGains,
    integral: JointVector,
    guard: Guard,
    saturated_sign: JointVector,
}

impl JointPid {
    /// A PID for `model` with its effort limits.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the gains are for another number of joints.
    pub fn new(model: &Model, gains: JointPidGains) -> Result<Self> {
        if gains.nv != model.nv() {
            return Err(Error::DimensionMismatch {
                what: "PID gains",
                expected: model.nv(),
                found: gains.nv,
            });
        }
        Ok(JointPid {
            gains,
            integral: JointVector::zeros(),
            guard: Guard::new(SafetyLimits::from_model(model)),
            saturated_sign: JointVector::zeros(),
        })
    }

    /// Gains.
    #[must_use]
    pub fn gains(&self) -> &JointPidGains {
        &self.gains
    }

    /// Replace the gains from the next step on (the integral is kept; the law has no tank,
    /// so a stiffer `K_P` takes effect at once).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for gains of another number of joints.
    pub fn set_gains(&mut self, gains: JointPidGains) -> Result<()> {
        if gains.nv != self.gains.nv {
            return Err(Error::DimensionMismatch {
                what: "PID gains",
                expected: self.gains.nv,
                found: gains.nv,
            });
        }
        self.gains = gains;
        Ok(())
    }
}

impl Guarded for JointPid {
    type Reference = JointReference;
    type Output = PidOutput;

    /// Falls back to gravity plus the derivative gain as damping.
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        (&mut self.guard, Fallback::per_joint(&self.gains.kd, true))
    }

    fn guard_ref(&self) -> &Guard {
        &self.guard
    }

    fn rejected(&self, torque: TorqueParts) -> PidOutput {
        PidOutput {
            torque,
            error: JointVector::zeros(),
            integral: self.integral,
        }
    }

    /// The law on screened inputs (`q_d`, `q̇_d` of the reference).
    ///
    /// Anti-windup: the integral stops growing on a joint whose last torque was saturated in
    /// the direction the error pushes (conditional integration), and `|K_I ∫e|` is clamped to
    /// `integral_limit`.
    #[inline]
    fn law(&mut self, step: Step<'_, '_, JointReference>, out: &mut PidOutput) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        let nv = model.nv();
        let (q_d, qd_d) = (&reference.q, &reference.qd);
        let g = &self.gains;
        out.torque.clear(nv);
        let (torque, error) = (&mut out.torque, &mut out.error);
        for i in 0..nv {
            let e = q_d[i] - state.q[i];
            error[i] = e;
            let pushes_into_saturation =
                self.saturated_sign[i] != 0.0 && self.saturated_sign[i] * e > 0.0;
            if !pushes_into_saturation {
                self.integral[i] += e * dt;
            }
            if g.ki[i] > 0.0 && g.integral_limit[i].is_finite() {
                let bound = g.integral_limit[i] / g.ki[i];
                self.integral[i] = self.integral[i].clamp(-bound, bound);
            }
            torque.stiffness[i] = g.kp[i] * e;
            torque.feedforward[i] = g.ki[i] * self.integral[i];
            torque.damping[i] = if g.derivative_on_measurement {
                -g.kd[i] * state.qd[i]
            } else {
                g.kd[i] * (qd_d[i] - state.qd[i])
            };
        }
        if g.gravity_compensation {
            let grav = gravity(model, data, state.q)?;
            torque.gravity.as_mut_slice()[..nv].copy_from_slice(grav);
        }
        self.guard.note_distance(|| {
            crate::math::sqrt(error.as_slice()[..nv].iter().map(|e| e * e).sum::<f64>())
        });
        self.guard.finish(
            model,
            data,
            state,
            Fallback::per_joint(&g.kd, true),
            torque,
            dt,
        );
        for i in 0..nv {
            let diff = torque.requested_at(i) - torque.total[i];
            self.saturated_sign[i] = if diff.abs() > 1e-12 {
                diff.signum()
            } else {
                0.0
            };
        }
        out.integral.as_mut_slice()[..nv].copy_from_slice(&self.integral.as_slice()[..nv]);
        Ok(())
    }

    /// Clear the integral and the rate-limit history.
    fn reset_law(&mut self) {
        self.integral = JointVector::zeros();
        self.saturated_sign = JointVector::zeros();
        self.guard.reset();
    }
}

guarded_law!(JointPid, JointReference, PidOutput, "joint_pid");
