//! Joint friction compensation ([`FrictionCompensation`]).

use crate::error::{check_len, Error, Result};
use crate::math::{exp, tanh};
use crate::model::Model;
use crate::valid::{check_divisors, check_gains};
use crate::JointVector;

/// Which way the friction compensation pushes a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionDirection {
    /// The joint's velocity: `d = tanh(q̇/ε)`; nothing at rest.
    Velocity,
    /// Near rest (`|q̇|` within a few `ε`), the direction of the law's own torque,
    /// `tanh(τ_law/τ_ε)`.
    Commanded {
        /// `τ_ε` \[N·m\]: below it the push fades with the law's torque.
        torque_epsilon: f64,
    },
}

/// The default `τ_ε` of [`FrictionDirection::Commanded`] \[N·m\].
pub const DEFAULT_TORQUE_EPSILON: f64 = 0.05;

/// Joint friction compensation: the feed-forward a law adds to cancel the friction of each
/// joint, in the one finish every law goes through ([`Guard`](super::Guard)).
///
/// Per joint `i` (velocity `q̇` \[rad/s\]):
///
/// ```text
/// τ_f = clamp( [F_c + (F_s − F_c)·exp(−(q̇/v_s)²)] · d + F_v·q̇ ,  ±τ_max )
/// ```
///
/// with Coulomb friction `F_c` \[N·m\], static friction `F_s` \[N·m\] (`F_s = F_c`: the plain
/// Coulomb + viscous law), Stribeck velocity `v_s` \[rad/s\], viscous friction `F_v`
/// \[N·m·s/rad\] and the direction `d ∈ [−1, 1]`:
///
/// * [`FrictionDirection::Velocity`]: `d = tanh(q̇/ε)` (`ε` \[rad/s\] smooths the sign).
///   At rest it adds nothing, so a joint held by static friction stays held: a spring pulling
///   less than `F_s` does not move it (the last millimetres of a move are left to the spring).
/// * [`FrictionDirection::Commanded`]: near rest the direction becomes that of the law's own
///   torque (the torque before gravity and this term):
///   `d = t + (1 − |t|)·tanh(τ_law/τ_ε)`, `t = tanh(q̇/ε)`. Moving (`|q̇|` a few `ε`) it is
///   the velocity's sign; at rest it pushes the way the law pulls, with up to `F_s`, so a
///   small spring force still breaks the joint free; creeping the way the law pulls it stays
///   whole (`d = ±1` whatever `q̇`: a blend weighted by `|q̇|/ε` would leave a quarter of
///   the friction uncompensated at `|q̇| ≈ ε/2`, where a slow arm creeps). It fades as the
///   law's torque falls below `τ_ε` \[N·m\] (at the target), so it does not push past it. Too
///   small a `τ_ε` for the arm can make it hunt around the target (the default,
///   [`DEFAULT_TORQUE_EPSILON`], suits a Franka FR3: on `franka-sim` it ends S0's 5 cm move
///   within 1 mm, EXPERIMENTS.md). In contact, where the environment and not friction holds
///   the law's torque, it goes on pushing with up to `F_s`, so the contact force can end
///   above the frictionless one (`impedance run kinova-wall --set joint_friction=0.5 --set
///   friction_compensation=commanded`: 6.06 N, against 4.96 N without friction and 2.83 N
///   uncompensated; by velocity 3.92 N).
///
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCompensation {
    nv: usize,
    coulomb: JointVector,
    stiction: JointVector,
    stribeck_velocity: JointVector,
    viscous: JointVector,
    epsilon: JointVector,
    max_torque: JointVector,
    direction: FrictionDirection,
}

/// The default `ε` \[rad/s\].
pub const DEFAULT_FRICTION_EPSILON: f64 = 0.01;

impl FrictionCompensation {
    /// Coulomb `F_c` \[N·m\] and viscous `F_v` \[N·m·s/rad\] friction per joint (`F_s = F_c`,
    /// `v_s` = 0.1 rad/s, `ε` = [`DEFAULT_FRICTION_EPSILON`], no clamp, by velocity).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for `viscous` of another length or more than
    /// [`MAX_NV`](crate::MAX_NV) joints; [`Error::InvalidParameter`] / [`Error::NonFinite`] for
    /// a negative or non-finite value.
    pub fn new(coulomb: &[f64], viscous: &[f64]) -> Result<Self> {
        let nv = coulomb.len();
        if nv > crate::MAX_NV {
            return Err(Error::DimensionMismatch {
                what: "coulomb",
                expected: crate::MAX_NV,
                found: nv,
            });
        }
        check_len("viscous", viscous, nv)?;
        check_gains("coulomb", coulomb)?;
        check_gains("viscous", viscous)?;
        let mut f = FrictionCompensation::none(nv);
        f.coulomb.as_mut_slice()[..nv].copy_from_slice(coulomb);
        f.viscous.as_mut_slice()[..nv].copy_from_slice(viscous);
        f.stiction = f.coulomb;
        Ok(f)
    }

    /// The model's own friction: each joint's URDF `<dynamics friction>` as `F_c` and
    /// `<dynamics damping>` as `F_v` (both checked finite and bounded by the URDF reader).
    #[must_use]
    pub fn from_model(model: &Model) -> Self {
        let mut f = FrictionCompensation::none(model.nv().min(crate::MAX_NV));
        for (i, j) in model.joints().iter().enumerate().take(crate::MAX_NV) {
            f.coulomb[i] = j.friction();
            f.viscous[i] = j.damping();
        }
        f.stiction = f.coulomb;
        f
    }

    /// No friction on `nv` joints, the other settings at their defaults.
    fn none(nv: usize) -> Self {
        FrictionCompensation {
            nv,
            coulomb: JointVector::zeros(),
            stiction: JointVector::zeros(),
            stribeck_velocity: JointVector::repeat(0.1),
            viscous: JointVector::zeros(),
            epsilon: JointVector::repeat(DEFAULT_FRICTION_EPSILON),
            max_torque: JointVector::repeat(f64::INFINITY),
            direction: FrictionDirection::Velocity,
        }
    }

    /// Static friction `F_s` \[N·m\] and Stribeck velocity `v_s` \[rad/s\] per joint.
    ///
    /// # Errors
    /// Lengths other than `nv`; a negative or non-finite `F_s`; a `v_s` not above 1e-12.
    pub fn with_stiction(mut self, stiction: &[f64], stribeck_velocity: &[f64]) -> Result<Self> {
        check_len("stiction", stiction, self.nv)?;
        check_len("stribeck_velocity", stribeck_velocity, self.nv)?;
        check_gains("stiction", stiction)?;
        check_divisors("stribeck_velocity", stribeck_velocity)?;
        self.stiction.as_mut_slice()[..self.nv].copy_from_slice(stiction);
        self.stribeck_velocity.as_mut_slice()[..self.nv].copy_from_slice(stribeck_velocity);
        Ok(self)
    }

    /// The smoothing velocity `ε` \[rad/s\] of the sign, per joint.
    ///
    /// # Errors
    /// A length other than `nv`; a value not above 1e-12 or not finite.
    pub fn with_epsilon(mut self, epsilon: &[f64]) -> Result<Self> {
        check_len("epsilon", epsilon, self.nv)?;
        check_divisors("epsilon", epsilon)?;
        self.epsilon.as_mut_slice()[..self.nv].copy_from_slice(epsilon);
        Ok(self)
    }

    /// The clamp `τ_max` \[N·m\] of each joint's compensation (`+∞`: none).
    ///
    /// # Errors
    /// A length other than `nv`; a negative or NaN value.
    pub fn with_max_torque(mut self, max_torque: &[f64]) -> Result<Self> {
        set_clamps(&mut self.max_torque, max_torque, self.nv)?;
        Ok(self)
    }

    /// Which way it pushes.
    ///
    /// # Errors
    /// A `torque_epsilon` not above 1e-12 or not finite.
    pub fn with_direction(mut self, direction: FrictionDirection) -> Result<Self> {
        if let FrictionDirection::Commanded { torque_epsilon } = direction {
            check_divisors("torque_epsilon", [torque_epsilon].iter())?;
        }
        self.direction = direction;
        Ok(self)
    }

    /// The number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    super::per_joint_getters!(
        /// `F_c` \[N·m\] per joint.
        coulomb,
        /// `F_s` \[N·m\] per joint.
        stiction,
        /// `v_s` \[rad/s\] per joint.
        stribeck_velocity,
        /// `F_v` \[N·m·s/rad\] per joint.
        viscous,
        /// `ε` \[rad/s\] per joint.
        epsilon,
        /// `τ_max` \[N·m\] per joint.
        max_torque,
    );

    /// Which way it pushes.
    #[must_use]
    pub fn direction(&self) -> FrictionDirection {
        self.direction
    }

    /// The friction torque of joint `i` (`i < nv`) moving at `qd` \[rad/s\] (the Stribeck
    /// curve with the sign `tanh(q̇/ε)`): what the model says the joint resists with.
    #[must_use]
    pub fn friction(&self, i: usize, qd: f64) -> f64 {
        self.torque(i, qd, tanh(qd / self.epsilon[i]))
    }

    /// The compensation of joint `i` (`i < nv`) at `qd` \[rad/s\] when the law asks for
    /// `tau_law` \[N·m\] (its torque before gravity and this term).
    #[must_use]
    #[inline]
    pub fn compensation(&self, i: usize, qd: f64, tau_law: f64) -> f64 {
        let eps = self.epsilon[i];
        let moving = tanh(qd / eps);
        let d = match self.direction {
            FrictionDirection::Velocity => moving,
            FrictionDirection::Commanded { torque_epsilon } => {
                moving + (1.0 - moving.abs()) * tanh(tau_law / torque_epsilon)
            }
        };
        self.torque(i, qd, d)
    }

    #[inline]
    fn torque(&self, i: usize, qd: f64, d: f64) -> f64 {
        let (fc, fs) = (self.coulomb[i], self.stiction[i]);
        let x = qd / self.stribeck_velocity[i];
        let level = if fs == fc {
            fc
        } else {
            fc + (fs - fc) * exp(-x * x)
        };
        let t = level * d + self.viscous[i] * qd;
        let max = self.max_torque[i];
        t.clamp(-max, max)
    }
}

/// `out[..nv]` ← `clamps` (`max_torque` of a joint-side term: ≥ 0 \[N·m\], `+∞` for none).
///
/// # Errors
/// A length other than `nv`; a negative or NaN value.
pub(super) fn set_clamps(out: &mut JointVector, clamps: &[f64], nv: usize) -> Result<()> {
    check_len("max_torque", clamps, nv)?;
    if clamps.iter().any(|t| t.is_nan() || *t < 0.0) {
        return Err(Error::InvalidParameter {
            what: "max_torque",
            reason: "must be ≥ 0 [N·m] (+∞: no clamp)",
        });
    }
    out.as_mut_slice()[..nv].copy_from_slice(clamps);
    Ok(())
}
