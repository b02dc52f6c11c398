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
/// friction torque at each, signed as the velocity). The Stribeck curve is kept only where it
/// is physical (no negative term, `F_s ≥ F_c`), rests on at least eight samples, and its residual is below 0.8 of the plain
/// Coulomb + viscous curve's; otherwise the plain curve (non-negative terms, `F_s = F_c`) is
/// returned: a few noisy speeds cannot tell a dip apart.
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
    let stribeck = FrictionFit {
        coulomb: c[0],
        stiction: c[0] + c[1],
        stribeck_velocity: vs,
        viscous: c[2],
        rms: sqrt(sse / qd.len() as f64),
    };
    // The plain curve, unless the Stribeck dip is physical (no negative term) and explains
    // the samples clearly better (a dip fitted to noise has a fifth of the residual at most
    // by chance over few speeds).
    let plain = coulomb_viscous(qd, tau);
    let physical = [stribeck.coulomb, stribeck.viscous]
        .iter()
        .all(|x| *x >= 0.0)
        && stribeck.stiction >= stribeck.coulomb;
    // Four terms from fewer than eight samples fit anything exactly.
    Ok(
        if physical && qd.len() >= 8 && stribeck.rms < 0.8 * plain.rms {
            stribeck
        } else {
            plain
        },
    )
}

/// The Coulomb + viscous curve `F_c·sign(q̇) + F_v·q̇` by least squares, both terms held
/// non-negative (a negative one is set to zero and the other refitted); `F_s = F_c`, and
/// `v_s` is 0.1 rad/s (unused without a dip).
fn coulomb_viscous(qd: &[f64], tau: &[f64]) -> FrictionFit {
    let (mut s11, mut s12, mut s22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (v, t) in qd.iter().zip(tau) {
        let d = v.signum();
        s11 += d * d;
        s12 += d * v;
        s22 += v * v;
        b1 += d * t;
        b2 += v * t;
    }
    let det = s11 * s22 - s12 * s12;
    let (mut fc, mut fv) = if det > 0.0 {
        ((s22 * b1 - s12 * b2) / det, (s11 * b2 - s12 * b1) / det)
    } else {
        (b1 / s11, 0.0)
    };
    if fv < 0.0 {
        (fc, fv) = (b1 / s11, 0.0);
    }
    if fc < 0.0 {
        (fc, fv) = (0.0, (b2 / s22).max(0.0));
    }
    let sse: f64 = qd
        .iter()
        .zip(tau)
        .map(|(v, t)| {
            let r = fc * v.signum() + fv * v - t;
            r * r
        })
        .sum();
    FrictionFit {
        coulomb: fc,
        stiction: fc,
        stribeck_velocity: 0.1,
        viscous: fv,
        rms: sqrt(sse / qd.len() as f64),
    }
}
