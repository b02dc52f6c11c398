//! Gain guidance: the stiffness range one sampled axis can take at a given damping and loop
//! period, from the same zero-order-hold model as [`check_gains`](super::check_gains).
//!
//! With `h = dt`, the sampled closed loop `x⁺ = A x` has `tr A = 2 − k h²/2m − d h/m` and
//! `det A = 1 − d h/m + k h²/2m`; by Jury's test both eigenvalues are inside the unit circle
//! iff `det A < 1`, `1 − tr A + det A > 0` and `1 + tr A + det A > 0`, that is
//! `0 < k < 2d/h` and `d < 2m/h`. Colgate's passivity bound `d > k h/2` is the same upper
//! limit: in this model the sampled spring is stable exactly as long as it is passive, and a
//! spring without damping is neither at any rate. Two softer limits: at least 10 samples per
//! damped period (`ω_d = √(k/m − d²/4m²) ≤ 2π/10h`) and no overshoot (`ζ ≥ 1`, `k ≤ d²/4m`).

use crate::error::{Error, Result};
use crate::valid::check_dt;

/// The stiffness range of one axis (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessRange {
    /// Stable and passive for `0 < k <` this \[N/m or N·m/rad\] (`2d/dt`; 0 when the damping
    /// itself is too large for the rate, `d ≥ 2m/dt`).
    pub stable_below: f64,
    /// At least 10 samples per damped oscillation up to this stiffness.
    pub well_sampled_up_to: f64,
    /// No overshoot (damping ratio ≥ 1) up to this stiffness, `d²/4m`.
    pub overshoot_free_up_to: f64,
    /// The damping is too large for the loop rate: `d ≥ 2m/dt` is unstable for every `k`.
    pub damping_too_large: bool,
}

/// The stiffness range of an axis of mass (or inertia) `m` > 0 and damping `d` ≥ 0, sampled
/// every `dt` \[s\].
///
/// # Errors
/// [`Error::InvalidParameter`] for `m ≤ 0`, `d < 0` or non-finite values, bad `dt`.
pub fn stiffness_range(m: f64, d: f64, dt: f64) -> Result<StiffnessRange> {
    check_dt(dt)?;
    if !(m > 0.0 && m.is_finite() && d >= 0.0 && d.is_finite()) {
        return Err(Error::InvalidParameter {
            what: "mass/damping",
            reason: "the mass must be > 0 and the damping ≥ 0, both finite",
        });
    }
    let damping_too_large = d >= 2.0 * m / dt;
    let w = core::f64::consts::TAU / (10.0 * dt);
    Ok(StiffnessRange {
        stable_below: if damping_too_large { 0.0 } else { 2.0 * d / dt },
        well_sampled_up_to: m * w * w + d * d / (4.0 * m),
        overshoot_free_up_to: d * d / (4.0 * m),
        damping_too_large,
    })
}
