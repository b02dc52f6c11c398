//! Stability and passivity of a sampled impedance: [`check_gains`].
//!
//! Each axis is a mass `m` \[kg\] driven by a spring–damper law `F = −k x − d ẋ` evaluated every
//! `dt` and held in between (zero-order hold). Exactly discretised:
//!
//! `x⁺ = (1 − k dt²/2m) x + (dt − d dt²/2m) ẋ`,  `ẋ⁺ = −(k dt/m) x + (1 − d dt/m) ẋ`.
//!
//! The loop is stable iff both eigenvalues of that 2 × 2 matrix lie inside the unit circle.
//! Colgate & Schenkel (1997): a sampled spring `k` is passive only if the damping exceeds
//! `k dt / 2` (the energy the zero-order hold generates per sample).

use crate::error::{Error, Result};
use crate::math;
use crate::valid::check_dt;
use core::fmt;

/// Most axes one report holds.
pub const MAX_AXES: usize = crate::MAX_NV;
const MAX_FINDINGS: usize = 3 * MAX_AXES;

/// The analysis of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisReport {
    /// Undamped natural frequency `√(k/m)` [rad/s].
    pub natural_frequency: f64,
    /// Damping ratio `d / (2√(k m))`.
    pub damping_ratio: f64,
    /// Largest eigenvalue magnitude of the sampled closed loop (< 1: stable).
    pub spectral_radius: f64,
    /// Colgate's bound `k dt / 2` [N·s/m].
    pub passivity_bound: f64,
    /// `d > k dt / 2`.
    pub passive: bool,
    /// Samples per (damped) oscillation period (`∞` if it does not oscillate).
    pub samples_per_period: f64,
}

/// A plain-language finding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Finding {
    /// A mass, damping or stiffness is not positive (or negative where zero is allowed).
    NotPositive {
        /// Axis index.
        axis: usize,
    },
    /// The sampled loop is unstable.
    Unstable {
        /// Axis index.
        axis: usize,
        /// Spectral radius.
        spectral_radius: f64,
    },
    /// Colgate's passivity bound is violated.
    NotPassive {
        /// Axis index.
        axis: usize,
        /// The damping [N·s/m].
        damping: f64,
        /// The bound `k dt / 2` [N·s/m].
        bound: f64,
    },
    /// Fewer than 10 samples per oscillation period: the sampled response differs visibly
    /// from the continuous one.
    CoarseSampling {
        /// Axis index.
        axis: usize,
        /// Samples per period.
        samples: f64,
    },
    /// Under-damped: the step response overshoots.
    Overshoots {
        /// Axis index.
        axis: usize,
        /// Damping ratio.
        damping_ratio: f64,
        /// Overshoot of the continuous step response, fraction of the step.
        overshoot: f64,
    },
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Finding::NotPositive { axis } => write!(f, "axis {axis}: mass must be positive and damping and stiffness non-negative"),
            Finding::Unstable { axis, spectral_radius } => write!(
                f,
                "axis {axis}: unstable at this time step (spectral radius {spectral_radius:.4}); lower the stiffness or damping, or sample faster"
            ),
            Finding::NotPassive { axis, damping, bound } => write!(
                f,
                "axis {axis}: not passive when sampled: damping {damping:.4} N·s/m is below k·dt/2 = {bound:.4} N·s/m (Colgate); contact with stiff objects may chatter"
            ),
            Finding::CoarseSampling { axis, samples } => write!(
                f,
                "axis {axis}: only {samples:.1} samples per oscillation period; the sampled response will differ from the designed one"
            ),
            Finding::Overshoots { axis, damping_ratio, overshoot } => write!(
                f,
                "axis {axis}: under-damped (ζ = {damping_ratio:.3}); a step overshoots by {:.1} %",
                overshoot * 100.0
            ),
        }
    }
}

/// The result of [`check_gains`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainReport {
    n: usize,
    axes: [AxisReport; MAX_AXES],
    nfind: usize,
    findings: [Finding; MAX_FINDINGS],
    /// Every axis is stable when sampled.
    pub stable: bool,
    /// Every axis satisfies Colgate's passivity bound.
    pub passive: bool,
}

impl GainReport {
    /// Per-axis analysis.
    #[must_use]
    pub fn axes(&self) -> &[AxisReport] {
        &self.axes[..self.n]
    }

    /// Findings, most important first within each axis.
    #[must_use]
    pub fn findings(&self) -> &[Finding] {
        &self.findings[..self.nfind]
    }

    /// Largest spectral radius over the axes.
    #[must_use]
    pub fn spectral_radius(&self) -> f64 {
        self.axes()
            .iter()
            .map(|a| a.spectral_radius)
            .fold(0.0, f64::max)
    }

    /// `Ok` if stable, else [`Error::UnstableGains`] naming `what`.
    ///
    /// # Errors
    /// [`Error::UnstableGains`].
    pub fn require_stable(&self, what: &'static str) -> Result<()> {
        if self.stable {
            Ok(())
        } else {
            Err(Error::UnstableGains {
                what,
                spectral_radius: self.spectral_radius(),
            })
        }
    }
}

/// Spectral radius of a real 2 × 2 matrix `[[a, b], [c, d]]`.
fn spectral_radius_2x2(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let tr = a + d;
    let det = a * d - b * c;
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        let s = math::sqrt(disc);
        math::abs(tr / 2.0 + s).max(math::abs(tr / 2.0 - s))
    } else {
        // Complex pair: |λ|² = det.
        math::sqrt(det.max(0.0))
    }
}

/// Analyse a diagonal impedance `m ẍ + d ẋ + k x = f` (one entry per axis: mass [kg or
/// kg·m²], damping [N·s/m or N·m·s/rad], stiffness [N/m or N·m/rad]) sampled every `dt` \[s\].
///
/// # Errors
/// [`Error::DimensionMismatch`] if the slices differ in length, more than `MAX_AXES` axes, bad `dt`.
pub fn check_gains(m: &[f64], d: &[f64], k: &[f64], dt: f64) -> Result<GainReport> {
    check_dt(dt)?;
    if d.len() != m.len() || k.len() != m.len() {
        return Err(Error::DimensionMismatch {
            what: "m, d, k",
            expected: m.len(),
            found: d.len().min(k.len()),
        });
    }
    if m.len() > MAX_AXES {
        return Err(Error::CapacityExceeded {
            what: "axes",
            capacity: MAX_AXES,
        });
    }
    let mut r = GainReport {
        n: m.len(),
        axes: [AxisReport::default(); MAX_AXES],
        nfind: 0,
        findings: [Finding::NotPositive { axis: 0 }; MAX_FINDINGS],
        stable: true,
        passive: true,
    };
    let push = |r: &mut GainReport, f: Finding| {
        if r.nfind < MAX_FINDINGS {
            r.findings[r.nfind] = f;
            r.nfind += 1;
        }
    };
    for i in 0..m.len() {
        let (mi, di, ki) = (m[i], d[i], k[i]);
        if !(mi > 0.0
            && di >= 0.0
            && ki >= 0.0
            && mi.is_finite()
            && di.is_finite()
            && ki.is_finite())
        {
            push(&mut r, Finding::NotPositive { axis: i });
            r.stable = false;
            r.passive = false;
            r.axes[i].spectral_radius = f64::INFINITY;
            continue;
        }
        let wn = math::sqrt(ki / mi);
        let zeta = if ki > 0.0 {
            di / (2.0 * math::sqrt(ki * mi))
        } else {
            f64::INFINITY
        };
        let rho = spectral_radius_2x2(
            1.0 - ki * dt * dt / (2.0 * mi),
            dt - di * dt * dt / (2.0 * mi),
            -ki * dt / mi,
            1.0 - di * dt / mi,
        );
        let bound = ki * dt / 2.0;
        let passive = di > bound;
        let wd = if zeta < 1.0 {
            wn * math::sqrt(1.0 - zeta * zeta)
        } else {
            0.0
        };
        let samples = if wd > 0.0 {
            core::f64::consts::TAU / (wd * dt)
        } else {
            f64::INFINITY
        };
        r.axes[i] = AxisReport {
            natural_frequency: wn,
            damping_ratio: zeta,
            spectral_radius: rho,
            passivity_bound: bound,
            passive,
            samples_per_period: samples,
        };
        // Marginal stability (ρ = 1, e.g. k = 0 with an integrator) counts as stable; a ρ
        // that overflowed (NaN) does not.
        if !(rho <= 1.0 + 1e-12) {
            r.stable = false;
            push(
                &mut r,
                Finding::Unstable {
                    axis: i,
                    spectral_radius: rho,
                },
            );
        }
        if !passive && ki > 0.0 {
            r.passive = false;
            push(
                &mut r,
                Finding::NotPassive {
                    axis: i,
                    damping: di,
                    bound,
                },
            );
        }
        if samples < 10.0 {
            push(&mut r, Finding::CoarseSampling { axis: i, samples });
        }
        if zeta < 1.0 && ki > 0.0 {
            let overshoot =
                math::exp(-zeta * core::f64::consts::PI / math::sqrt(1.0 - zeta * zeta));
            push(
                &mut r,
                Finding::Overshoots {
                    axis: i,
                    damping_ratio: zeta,
                    overshoot,
                },
            );
        }
    }
    Ok(r)
}

/// Stability margin `2 − λ_max(M⁻¹ D) dt` of explicit joint damping `D` (diagonal, `nv`
/// entries) sampled every `dt` at configuration `q`; the damping alone is unstable when it is
/// negative (each mode of `M q̈ = −D q̇` held over a sample decays only if `λ dt < 2`).
///
/// # Errors
/// [`Error::UnstableGains`] for a negative margin; model and dimension errors.
pub fn check_joint_damping(
    model: &crate::Model,
    data: &mut crate::Data,
    q: &[f64],
    damping: &crate::JointVector,
    dt: f64,
) -> Result<f64> {
    check_dt(dt)?;
    let nv = model.nv();
    crate::crba(model, data, q)?;
    let mut l = crate::JointMatrix::zeros();
    crate::algo::linalg::cholesky("mass matrix", &data.mass, nv, &mut l)?;
    // B = L⁻¹ D L⁻ᵀ: column j of L⁻¹ √D, then B = C Cᵀ.
    let mut c = crate::JointMatrix::zeros();
    for j in 0..nv {
        let mut col = [0.0; crate::MAX_NV];
        col[j] = math::sqrt(damping[j].max(0.0));
        crate::algo::linalg::solve_lower(&l, nv, &mut col[..nv]);
        for i in 0..nv {
            c[(i, j)] = col[i];
        }
    }
    let b = c * c.transpose();
    crate::error::check_result("joint damping", b.as_slice())?;
    let lambda_max = nalgebra::SymmetricEigen::new(b).eigenvalues.max();
    let margin = 2.0 - lambda_max * dt;
    // NaN (an eigenvalue that did not converge) is refused like a negative margin.
    if !(margin >= 0.0) {
        return Err(Error::UnstableGains {
            what: "joint damping",
            spectral_radius: (1.0 - lambda_max * dt).abs(),
        });
    }
    Ok(margin)
}
