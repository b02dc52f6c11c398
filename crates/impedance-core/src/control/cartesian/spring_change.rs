//! How S0's spring changes at run time: a spring set by [`CartesianImpedance::set_spring`] is
//! brought in as far as the energy tank pays for it and, with a stiffness time constant,
//! through a first-order filter, so the torque has no step; the Cartesian damping may follow
//! the stiffness at a kept damping ratio.

use super::{CartesianImpedance, Relative};
use crate::error::Result;
use crate::spring::SpatialSpring;
use crate::Matrix6;
use nalgebra::{Matrix3, Vector6};

/// The stiffness smoothing of an S0 law.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct SpringSmoothing {
    /// Time constant `τ` \[s\] of the approach (0: at once).
    pub time_constant: f64,
    /// With a kept damping ratio: the Cartesian damping and the spring's 6 × 6 diagonal at
    /// the call that asked for it.
    pub damping_reference: Option<(Matrix6, Vector6<f64>)>,
}

/// `a + (b − a)·s`, block by block (a convex combination of two springs is a spring).
fn lerp(a: &SpatialSpring, b: &SpatialSpring, s: f64) -> Result<SpatialSpring> {
    let l = |x: &Matrix3<f64>, y: &Matrix3<f64>| x + (y - x) * s;
    SpatialSpring::new(
        l(a.translational(), b.translational()),
        l(a.rotational(), b.rotational()),
        l(a.coupling(), b.coupling()),
    )
}

impl CartesianImpedance {
    /// Approach a spring set at run time ([`set_spring`](Self::set_spring)) through a
    /// first-order filter of time constant `time_constant` \[s\]: each step every block of the
    /// stiffness moves `K ← K + (K_d − K)·(1 − e^(−dt/τ))` (the tank paying each increment),
    /// so per step the spring's wrench changes by at most `(1 − e^(−dt/τ))` of the full jump's
    /// `|ΔK·x|` at a fixed pose error `x`. With `keep_damping_ratio` the Cartesian damping
    /// follows the stiffness: `D_c ← S D_c⁰ S` with `S = diag((K_ii / K⁰_ii)^¼)` over the six
    /// axes of the spring (linear first), `D_c⁰` and `K⁰` those at this call, so each diagonal
    /// entry scales by `√(K_ii / K⁰_ii)` and keeps its axis' ratio `ζ ∝ D/√K` (the congruence
    /// keeps `D_c` symmetric positive semi-definite); the joint damping `D_n` stays.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a negative or
    /// non-finite time constant.
    pub fn with_stiffness_smoothing(
        mut self,
        time_constant: f64,
        keep_damping_ratio: bool,
    ) -> Result<Self> {
        crate::valid::check_gains("stiffness_time_constant", [time_constant].iter())?;
        let k = self.gains.spring.stiffness();
        self.smoothing = SpringSmoothing {
            time_constant,
            damping_reference: keep_damping_ratio
                .then(|| (self.gains.cartesian_damping, k.diagonal())),
        };
        Ok(self)
    }

    /// The stiffness smoothing: its time constant \[s\] and whether the damping ratio is kept.
    #[must_use]
    pub fn stiffness_smoothing(&self) -> (f64, bool) {
        (
            self.smoothing.time_constant,
            self.smoothing.damping_reference.is_some(),
        )
    }

    /// Bring a pending spring in: through the smoothing filter, then as far as the tank pays
    /// for it (the spring energy at the pose error `x_dt`, desired axes `r_wd`, is linear in
    /// K); `true` if the tank held it back.
    #[inline]
    pub(super) fn blend_spring(
        &mut self,
        x_dt: &Relative,
        r_wd: &Matrix3<f64>,
        dt: f64,
    ) -> Result<bool> {
        let Some(target) = self.pending_spring else {
            return Ok(false);
        };
        let old = self.gains.spring;
        let tau = self.smoothing.time_constant;
        let new = if tau > 0.0 {
            let step = lerp(&old, &target, 1.0 - crate::math::exp(-dt / tau))?;
            // Within a part in 10⁹ of the target, take it (so the change ends).
            let (k, kd) = (step.stiffness(), target.stiffness());
            if (kd - k).amax() <= 1e-9 * (1.0 + kd.amax()) {
                target
            } else {
                step
            }
        } else {
            target
        };
        let energy = |s: &SpatialSpring| self.frames.energy(s, r_wd, &x_dt.r, &x_dt.p);
        let dv = energy(&new) - energy(&old);
        let beta = match &mut self.tank {
            Some(tank) if dv > 0.0 => tank.withdraw(dv) / dv,
            _ => 1.0,
        };
        if beta >= 1.0 {
            self.gains.spring = new;
            if new == target {
                self.pending_spring = None;
            }
        } else {
            self.gains.spring = lerp(&old, &new, beta)?;
        }
        if let (Some(tank), true) = (&mut self.tank, dv < 0.0) {
            // A softer spring releases stored energy: it returns to the tank.
            tank.deposit(-dv);
        }
        if let Some((d0, k0)) = &self.smoothing.damping_reference {
            let k = self.gains.spring.stiffness().diagonal();
            let s = Vector6::from_fn(|i, _| {
                if k0[i] > 0.0 {
                    crate::math::sqrt(crate::math::sqrt(k[i] / k0[i]))
                } else {
                    1.0
                }
            });
            self.gains.cartesian_damping = Matrix6::from_fn(|i, j| s[i] * d0[(i, j)] * s[j]);
        }
        Ok(beta < 1.0)
    }
}
