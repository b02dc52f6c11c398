//! Paper S0's 1-DOF example: a mass pulled to a set-point by a spring–damper controller,
//! `F_c = K_c (X_d − X_m) − D_c Ẋ_m`, and the seeded random disturbance it is tested with.

use super::guard::{Fallback, Guard};
use super::law::{guarded_law, Guarded, Step};
use super::{SafetyLimits, TorqueParts};
use crate::error::{Error, Result};
use crate::random::SplitMix64;
use crate::valid::check_dt;

/// The 1-DOF impedance law.
///
/// As a [`ControlLaw`](super::ControlLaw) it drives a one-joint model: the reference is `X_d` \[m\], the state's
/// `q[0]`, `qd[0]` are `X_m`, `Ẋ_m`, and the output's `stiffness` and `damping` parts are
/// `K_c (X_d − X_m)` and `−D_c Ẋ_m` (no gravity compensation: S0's example has none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDofImpedance {
    /// Stiffness `K_c` [N/m].
    pub k_c: f64,
    /// Damping `D_c` [N·s/m].
    pub d_c: f64,
    guard: Guard,
}

impl OneDofImpedance {
    /// Stiffness `k_c` [N/m] and damping `d_c` [N·s/m], both ≥ 0.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for negative or non-finite gains.
    pub fn new(k_c: f64, d_c: f64) -> Result<Self> {
        crate::valid::check_gains("k_c, d_c", [k_c, d_c].iter())?;
        Ok(OneDofImpedance {
            k_c,
            d_c,
            guard: Guard::new(SafetyLimits::unlimited(1)),
        })
    }

    /// Critically damped for mass `m` \[kg\]: `D_c = 2 √(K_c m)`.
    ///
    /// # Errors
    /// As [`new`](Self::new), and for `m ≤ 0`.
    pub fn critically_damped(k_c: f64, m: f64) -> Result<Self> {
        if !(m > 0.0) {
            return Err(Error::InvalidParameter {
                what: "m",
                reason: "must be positive [kg]",
            });
        }
        Self::new(k_c, 2.0 * crate::math::sqrt(k_c * m))
    }

    /// `F_c = K_c (x_d − x_m) − D_c ẋ_m` \[N\]; non-finite inputs give 0 N.
    #[must_use]
    pub fn force(&self, x_d: f64, x_m: f64, v_m: f64) -> f64 {
        let f = self.k_c * (x_d - x_m) - self.d_c * v_m;
        if f.is_finite() {
            f
        } else {
            0.0
        }
    }
}

impl Guarded for OneDofImpedance {
    /// The set-point `X_d` \[m\].
    type Reference = f64;
    type Output = TorqueParts;

    /// Falls back to `−D_c Ẋ_m` (no gravity compensation in S0's example).
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        (&mut self.guard, Fallback::uniform(self.d_c, false))
    }

    fn guard_ref(&self) -> &Guard {
        &self.guard
    }

    fn rejected(&self, torque: TorqueParts) -> TorqueParts {
        torque
    }

    fn law(&mut self, step: Step<'_, '_, f64>, torque: &mut TorqueParts) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        torque.clear(model.nv());
        torque.stiffness[0] = self.k_c * (reference - state.q[0]);
        torque.damping[0] = -(self.d_c * state.qd[0]);
        let fallback = Fallback::uniform(self.d_c, false);
        self.guard.finish(model, data, state, fallback, torque, dt);
        Ok(())
    }

    /// Forget the rate-limit history.
    fn reset_law(&mut self) {
        self.guard.reset();
    }
}

guarded_law!(OneDofImpedance, f64, TorqueParts, "one_dof_impedance");

/// A seeded, band-limited random force: Gaussian samples of standard deviation `std` \[N\],
/// each held for `hold` \[s\] (MATLAB's Random Number block feeding a zero-order hold).
/// The sequence depends only on the seed and the sample times, not on `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomDisturbance {
    rng: SplitMix64,
    seed: u64,
    std: f64,
    hold: f64,
    elapsed: f64,
    value: f64,
    started: bool,
}

impl RandomDisturbance {
    /// A disturbance with `seed`, standard deviation `std` \[N\] and hold time `hold` \[s\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for negative `std` or non-positive `hold`.
    pub fn new(seed: u64, std: f64, hold: f64) -> Result<Self> {
        if !(std >= 0.0 && std.is_finite() && hold > 0.0 && hold.is_finite()) {
            return Err(Error::InvalidParameter {
                what: "disturbance",
                reason: "std ≥ 0 and hold > 0 [s]",
            });
        }
        Ok(RandomDisturbance {
            rng: SplitMix64::new(seed),
            seed,
            std,
            hold,
            elapsed: 0.0,
            value: 0.0,
            started: false,
        })
    }

    /// Start the sequence again.
    pub fn reset(&mut self) {
        *self = RandomDisturbance {
            rng: SplitMix64::new(self.seed),
            elapsed: 0.0,
            value: 0.0,
            started: false,
            ..*self
        };
    }

    /// The force for the next `dt` \[s\].
    ///
    /// # Errors
    /// Bad `dt`.
    pub fn sample(&mut self, dt: f64) -> Result<f64> {
        check_dt(dt)?;
        if !self.started || self.elapsed >= self.hold - 1e-12 {
            self.value = self.std * self.rng.normal();
            self.elapsed = 0.0;
            self.started = true;
        }
        self.elapsed += dt;
        Ok(self.value)
    }
}
