//! An energy tank: a passivity guard for non-passive control terms (variable stiffness,
//! desired-force feed-forward, set-point adaptation).
//!
//! The tank stores the energy the controller's damping dissipates and pays for the energy
//! the non-passive terms inject (`P = q̇ · τ_np`). When the level approaches its floor the
//! non-passive torque fades out (scale β ∈ [0, 1]), and β is capped so that the level never
//! drops below the floor: the controlled robot then cannot generate energy it did not
//! dissipate first (Ferraguti et al. 2013; Shahriari et al. 2017).

use crate::error::{Error, Result};
use crate::math;
use crate::valid::check_dt;

/// Energy-tank state and parameters \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyTank {
    energy: f64,
    initial: f64,
    floor: f64,
    max: f64,
    fade: f64,
}

/// What the tank did in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TankReport {
    /// Tank level after the step \[J\].
    pub energy: f64,
    /// Factor applied to the non-passive torque, in [0, 1].
    pub scale: f64,
    /// Power the non-passive terms drew after scaling \[W\] (negative: they returned energy).
    pub power_out: f64,
    /// Dissipated power added to the tank \[W\].
    pub power_in: f64,
}

impl EnergyTank {
    /// A tank starting at `initial` \[J\], never below `floor`, never above `max`; the
    /// non-passive terms fade linearly over the `fade` \[J\] above the floor.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `0 ≤ floor ≤ initial ≤ max`, `fade ≥ 0`, all finite.
    pub fn new(initial: f64, floor: f64, max: f64, fade: f64) -> Result<Self> {
        let ok = [initial, floor, max, fade].iter().all(|x| x.is_finite())
            && floor >= 0.0
            && floor <= initial
            && initial <= max
            && fade >= 0.0;
        if !ok {
            return Err(Error::InvalidParameter {
                what: "energy tank",
                reason: "need 0 ≤ floor ≤ initial ≤ max and fade ≥ 0 [J]",
            });
        }
        Ok(EnergyTank {
            energy: initial,
            initial,
            floor,
            max,
            fade,
        })
    }

    /// Current level \[J\].
    #[must_use]
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// Floor \[J\].
    #[must_use]
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The level it starts from (and returns to on reset) \[J\].
    #[must_use]
    pub fn initial(&self) -> f64 {
        self.initial
    }

    /// The level it never exceeds \[J\].
    #[must_use]
    pub fn max(&self) -> f64 {
        self.max
    }

    /// The energy above the floor over which the guarded terms fade \[J\].
    #[must_use]
    pub fn fade(&self) -> f64 {
        self.fade
    }

    /// Take up to `energy` \[J\] out of the tank without going below the floor; returns what
    /// was taken.
    pub fn withdraw(&mut self, energy: f64) -> f64 {
        if !(energy > 0.0) {
            return 0.0;
        }
        let taken = energy.min(self.energy - self.floor).max(0.0);
        self.energy -= taken;
        taken
    }

    /// Put `energy` \[J\] into the tank (capped at the maximum).
    pub fn deposit(&mut self, energy: f64) {
        if energy > 0.0 && energy.is_finite() {
            self.energy = (self.energy + energy).min(self.max);
        }
    }

    /// Refill to the initial level.
    pub fn reset(&mut self) {
        self.energy = self.initial;
    }

    /// Scale the non-passive torque `tau_np` (in place) so the tank pays for it, and book
    /// the `dissipated` power \[W\] (≥ 0) of the passive damping into the tank.
    ///
    /// # Errors
    /// Bad `dt`, length mismatch, or non-finite inputs.
    pub fn regulate(
        &mut self,
        qd: &[f64],
        tau_np: &mut [f64],
        dissipated: f64,
        dt: f64,
    ) -> Result<TankReport> {
        check_dt(dt)?;
        crate::error::check_len("tau_np", tau_np, qd.len())?;
        if !(dissipated.is_finite()) || !qd.iter().chain(tau_np.iter()).all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "energy tank input",
            });
        }
        let power_in = dissipated.max(0.0);
        let p: f64 = qd.iter().zip(tau_np.iter()).map(|(v, t)| v * t).sum();
        let mut scale = 1.0;
        if p > 0.0 {
            let fade = if self.fade > 0.0 {
                math::clamp((self.energy - self.floor) / self.fade, 0.0, 1.0)
            } else {
                1.0
            };
            let affordable = (self.energy - self.floor + dt * power_in) / (dt * p);
            scale = fade.min(affordable).clamp(0.0, 1.0);
        }
        for t in tau_np.iter_mut() {
            *t *= scale;
        }
        let power_out = p * scale;
        self.energy = (self.energy + dt * (power_in - power_out))
            .min(self.max)
            .max(self.floor);
        Ok(TankReport {
            energy: self.energy,
            scale,
            power_out,
            power_in,
        })
    }
}
