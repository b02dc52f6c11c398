//! Identification from measurements: a joint's friction curve from constant-velocity samples.
//!
//! [`fit_friction`] fits `τ = sgn(q̇)·[F_c + (F_s − F_c)·exp(−(q̇/v_s)²)] + F_v·q̇` to pairs
//! `(q̇, τ)` — the velocity of a joint moving steadily and the torque friction took from it —
//! by least squares: for a given `v_s` the model is linear in `(F_c, F_s − F_c, F_v)` (a 3 × 3
//! normal system), and `v_s` is the one-dimensional minimum of the residual, found on a
//! logarithmic grid and refined by golden-section search. No allocation.

use crate::error::{Error, Result};
use crate::math::{exp, sqrt};
use nalgebra::{Matrix3, Vector3};

/// A fitted friction curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionFit {
    /// Coulomb friction `F_c` \[N·m\].
    pub coulomb: f64,
    /// Static friction `F_s` \[N·m\].
    pub stiction: f64,
    /// Stribeck velocity `v_s` \[rad/s\].
    pub stribeck_velocity: f64,
    /// Viscous friction `F_v` \[N·m·s/rad\].
    pub viscous: f64,
    /// Root-mean-square residual of the fit \[N·m\].
    pub rms: f64,
}

impl FrictionFit {
    /// The fitted friction torque at `qd` \[rad/s\] (`qd ≠ 0`).
    #[must_use]
    pub fn torque(&self, qd: f64) -> f64 {
        let x = qd / self.stribeck_velocity;
        let level = self.coulomb + (self.stiction - self.coulomb) * exp(-x * x);
        level * qd.signum() + self.viscous * qd
    }
}

/// The linear fit for a given `v_s`: `(F_c, F_s − F_c, F_v)` and the sum of squared residuals.
fn linear_fit(qd: &[f64], tau: &[f64], vs: f64) -> Option<(Vector3<f64>, f64)> {
    let basis = |v: f64| {
        let x = v / vs;
        Vector3::new(v.signum(), v.signum() * exp(-x * x), v)
    };
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    for (v, t) in qd.iter().zip(tau) {
        let phi = basis(*v);
        a += phi * phi.transpose();
        b += phi * *t;
    }
    let c = a.cholesky()?.solve(&b);
    let sse = qd
        .iter()
        .zip(tau)
        .map(|(v, t)| {
            let r = basis(*v).dot(&c) - t;
            r * r
        })
        .sum();
    Some((c, sse))
}

/// Fit the Stribeck friction curve to samples `qd` \[rad/s\] (non-zero) and `tau` \[N·m\] (the
/// friction torque at each, signed as the velocity).
///
/// # Errors
/// [`Error::DimensionMismatch`] for slices of different lengths; [`Error::InvalidParameter`]
/// for fewer than four samples, a zero or non-finite one, or samples that cannot separate the
/// curve's terms (speeds spanning less than 1.5:1).
pub fn fit_friction(qd: &[f64], tau: &[f64]) -> Result<FrictionFit> {
    crate::error::check_len("tau", tau, qd.len())?;
    let bad = |reason| Error::InvalidParameter {
        what: "friction samples",
        reason,
    };
    if qd.len() < 4 {
        return Err(bad("need at least four (velocity, torque) samples"));
    }
    if !qd.iter().chain(tau).all(|x| x.is_finite()) || qd.contains(&0.0) {
        return Err(bad("every sample must be finite, at a non-zero velocity"));
    }
    let (lo, hi) = qd.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v.abs()), hi.max(v.abs()))
    });
    if hi <= lo * 1.5 {
        return Err(bad("the samples need speeds over a range (at least 1.5:1)"));
    }
    // The residual as a function of log v_s over [lo/10, 10 hi].
    let sse = |log_vs: f64| linear_fit(qd, tau, exp(log_vs)).map_or(f64::INFINITY, |f| f.1);
    let (a, b) = (crate::math::ln(lo / 10.0), crate::math::ln(hi * 10.0));
    const GRID: usize = 120;
    let at = |k: usize| a + (b - a) * k as f64 / GRID as f64;
    let best = (0..=GRID)
        .map(|k| (k, sse(at(k))))
        .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
    if !best.1.is_finite() {
        return Err(bad(
            "the samples cannot separate Coulomb, Stribeck and viscous friction",
        ));
    }
    let (mut x0, mut x1) = (at(best.0.saturating_sub(1)), at((best.0 + 1).min(GRID)));
    let g = (sqrt(5.0) - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
        if sse(c) < sse(d) {
            x1 = d;
        } else {
            x0 = c;
        }
    }
    let vs = exp(0.5 * (x0 + x1));
    let (c, sse) = linear_fit(qd, tau, vs)
        .ok_or_else(|| bad("the samples cannot separate Coulomb, Stribeck and viscous friction"))?;
    Ok(FrictionFit {
        coulomb: c[0],
        stiction: c[0] + c[1],
        stribeck_velocity: vs,
        viscous: c[2],
        rms: sqrt(sse / qd.len() as f64),
    })
}
