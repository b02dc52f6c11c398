//! Joint-limit avoidance ([`JointLimitAvoidance`]).

use super::friction::set_clamps;
use crate::error::{check_len, Result};
use crate::math::exp;
use crate::model::Model;
use crate::valid::{check_divisors, check_gains};
use crate::JointVector;

/// How the push grows into the margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitProfile {
    /// `s(x) = x`.
    Linear,
    /// `s(x) = (eˣ − 1)/(e − 1)`.
    Exponential,
}

/// Joint-limit avoidance: a repulsive torque within a margin of each joint's position limits,
/// added in the one finish every law goes through ([`Guard`](super::Guard)).
///
/// For joint `i` with limits `[q_min, q_max]`, margin `m` \[rad\], stiffness `k` \[N·m/rad\]
/// and damping `c` \[N·m·s/rad\], with `x = (m − (q − q_min))/m` the depth into the lower
/// margin (0 at its edge, 1 at the limit, more beyond it):
///
/// ```text
/// τ = k·m·s(x) + c·max(−q̇, 0)·min(x, 1)      for x > 0 (and the mirror at q_max)
/// s(x) = x                         (linear)
/// s(x) = (eˣ − 1)/(e − 1)          (exponential: gentle at the edge, steep at the limit)
/// ```
///
/// so the push is zero outside the margin, `k·m` at the limit and growing beyond it, and the
/// damping acts only on motion toward the limit. Within the margin the law's own torque toward
/// the limit (gravity compensation aside) is faded out by `min(x, 1)`, all of it at the limit
/// ([`JointLimitAvoidance::added`]): however hard the law pulls, at the limit only the push is
/// left, so a law cannot drive the joint through it. The sum is clamped to `±τ_max` (default none:
/// a clamp at the effort limit would let a law pushing harder than that cross the limit; the
/// safety layer's saturation bounds the total either way). A joint without finite limits
/// (continuous) gets nothing.
///
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimitAvoidance {
    nv: usize,
    lower: JointVector,
    upper: JointVector,
    margin: JointVector,
    stiffness: JointVector,
    damping: JointVector,
    max_torque: JointVector,
    profile: LimitProfile,
}

impl JointLimitAvoidance {
    /// For `model`'s position limits: `margin` \[rad or m\] (> 0), `stiffness` \[N·m/rad\]
    /// and `damping` \[N·m·s/rad\] per joint; exponential; no clamp.
    ///
    /// # Errors
    /// Lengths other than `nv`; a margin not above 1e-12 or non-finite; a negative or
    /// non-finite gain.
    pub fn new(model: &Model, margin: &[f64], stiffness: &[f64], damping: &[f64]) -> Result<Self> {
        let nv = model.nv();
        check_len("margin", margin, nv)?;
        check_len("stiffness", stiffness, nv)?;
        check_len("damping", damping, nv)?;
        check_divisors("margin", margin)?;
        check_gains("stiffness", stiffness)?;
        check_gains("damping", damping)?;
        let mut a = JointLimitAvoidance {
            nv,
            lower: JointVector::repeat(f64::NEG_INFINITY),
            upper: JointVector::repeat(f64::INFINITY),
            margin: JointVector::repeat(1.0),
            stiffness: JointVector::zeros(),
            damping: JointVector::zeros(),
            max_torque: JointVector::repeat(f64::INFINITY),
            profile: LimitProfile::Exponential,
        };
        for (i, j) in model.joints().iter().enumerate().take(nv) {
            let l = j.limits();
            (a.lower[i], a.upper[i]) = (l.lower, l.upper);
        }
        a.margin.as_mut_slice()[..nv].copy_from_slice(margin);
        a.stiffness.as_mut_slice()[..nv].copy_from_slice(stiffness);
        a.damping.as_mut_slice()[..nv].copy_from_slice(damping);
        Ok(a)
    }

    /// How the push grows.
    #[must_use]
    pub fn with_profile(mut self, profile: LimitProfile) -> Self {
        self.profile = profile;
        self
    }

    /// The clamp `τ_max` \[N·m\] per joint (`+∞`: none).
    ///
    /// # Errors
    /// A length other than `nv`; a negative or NaN value.
    pub fn with_max_torque(mut self, max_torque: &[f64]) -> Result<Self> {
        set_clamps(&mut self.max_torque, max_torque, self.nv)?;
        Ok(self)
    }

    /// The number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    super::per_joint_getters!(
        /// The margin \[rad or m\] per joint.
        margin,
        /// The stiffness \[N·m/rad\] per joint.
        stiffness,
        /// The damping \[N·m·s/rad\] per joint.
        damping,
        /// The clamp \[N·m\] per joint.
        max_torque,
    );

    /// The profile.
    #[must_use]
    pub fn profile(&self) -> LimitProfile {
        self.profile
    }

    fn shape(&self, x: f64) -> f64 {
        match self.profile {
            LimitProfile::Linear => x,
            // (x capped so far past a limit the push stays finite, at its clamp)
            LimitProfile::Exponential => (exp(x.min(50.0)) - 1.0) / (core::f64::consts::E - 1.0),
        }
    }

    /// The push of joint `i` (`i < nv`) at `q`, `qd`: spring and damping away from the limit.
    #[must_use]
    #[inline]
    pub fn torque(&self, i: usize, q: f64, qd: f64) -> f64 {
        let (m, k, c) = (self.margin[i], self.stiffness[i], self.damping[i]);
        let mut t = 0.0;
        let below = (m - (q - self.lower[i])) / m;
        if below > 0.0 {
            t += k * m * self.shape(below) + c * (-qd).max(0.0) * below.min(1.0);
        }
        let above = (m - (self.upper[i] - q)) / m;
        if above > 0.0 {
            t -= k * m * self.shape(above) + c * qd.max(0.0) * above.min(1.0);
        }
        let max = self.max_torque[i];
        t.clamp(-max, max)
    }

    /// What joint `i` (`i < nv`) adds to a law's torque at `q`, `qd` when the law asks for
    /// `tau_law` (before gravity): the [push](Self::torque), and, within the margin, the part
    /// of `tau_law` toward the limit faded out — by `min(x, 1)`, all of it at the limit — so the
    /// push need not out-muscle the law (gravity compensation is left whole).
    #[must_use]
    #[inline]
    pub fn added(&self, i: usize, q: f64, qd: f64, tau_law: f64) -> f64 {
        let m = self.margin[i];
        let below = (m - (q - self.lower[i])) / m;
        let above = (m - (self.upper[i] - q)) / m;
        let fade = if below > 0.0 && tau_law < 0.0 {
            -tau_law * below.min(1.0)
        } else if above > 0.0 && tau_law > 0.0 {
            -tau_law * above.min(1.0)
        } else {
            0.0
        };
        self.torque(i, q, qd) + fade
    }
}
