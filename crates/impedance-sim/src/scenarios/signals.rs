//! Signal analysis the scenarios share: step-response figures, the −3 dB bandwidth of a step
//! response, and the H1 frequency-response estimator (cross-spectrum over auto-spectrum).

use core::f64::consts::PI;

/// Figures of a step response of size `target` applied at `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFigures {
    /// `100 · max(0, (peak − target)/target)` with the peak taken along the step's sign [%].
    pub overshoot_pct: f64,
    /// Time from 10 % to 90 % of `target` \[s\] (NaN if never reached).
    pub rise_time_s: f64,
    /// Mean `|y − target|` over the samples with `t ≥ t_end − 1 s` [same unit as y].
    pub steady_error: f64,
}

/// Step figures of `y(t)` (aligned slices) for a step from 0 to `target` at `t0`.
#[must_use]
pub fn step_figures(t: &[f64], y: &[f64], t0: f64, target: f64) -> StepFigures {
    let s = target.signum();
    let after: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .filter(|(ti, _)| **ti >= t0)
        .map(|(ti, yi)| (*ti, yi * s))
        .collect();
    let goal = target.abs();
    let peak = after
        .iter()
        .map(|(_, v)| *v)
        .fold(f64::NEG_INFINITY, f64::max);
    let first = |level: f64| {
        after
            .iter()
            .find(|(_, v)| *v >= level)
            .map_or(f64::NAN, |(ti, _)| *ti)
    };
    let t_end = t.last().copied().unwrap_or(0.0);
    let tail: Vec<f64> = after
        .iter()
        .filter(|(ti, _)| *ti >= t_end - 1.0)
        .map(|(_, v)| (v - goal).abs())
        .collect();
    StepFigures {
        overshoot_pct: 100.0 * ((peak - goal) / goal).max(0.0),
        rise_time_s: first(0.9 * goal) - first(0.1 * goal),
        steady_error: tail.iter().sum::<f64>() / tail.len().max(1) as f64,
    }
}

/// The discrete-time frequency response at `f_hz` of the system whose response to a step of
/// size `target` at `t0` is `y(t)`: the DFT of the response's increments (the impulse
/// response) divided by the step, `H(f) = Σ_k (y_k − y_{k−1}) e^{−j2πf(t_k − t0)} / target`.
fn step_response_gain(t: &[f64], y: &[f64], t0: f64, target: f64, f_hz: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    let mut prev = None;
    for (ti, yi) in t.iter().zip(y) {
        if *ti < t0 {
            prev = Some(*yi);
            continue;
        }
        let dy = yi - prev.unwrap_or(0.0);
        prev = Some(*yi);
        let w = 2.0 * PI * f_hz * (ti - t0);
        re += dy * w.cos();
        im -= dy * w.sin();
    }
    re.hypot(im) / target.abs()
}

/// The −3 dB bandwidth \[Hz\] of the step response `y(t)` (step of `target` at `t0`): the lowest
/// frequency on a 0.005 Hz grid up to `f_max` where `|H|` falls below `|H(0)|/√2`, refined by
/// linear interpolation; `f_max` if it never does. Exact for the sampled system when the
/// response has settled by the end of the record.
#[must_use]
pub fn step_bandwidth_hz(t: &[f64], y: &[f64], t0: f64, target: f64, f_max: f64) -> f64 {
    let h0 = step_response_gain(t, y, t0, target, 0.0);
    let limit = h0 / 2f64.sqrt();
    let df = 0.005;
    let mut f_prev = 0.0;
    let mut g_prev = h0;
    let mut f = df;
    while f <= f_max {
        let g = step_response_gain(t, y, t0, target, f);
        if g < limit {
            return f_prev + (g_prev - limit) / (g_prev - g) * (f - f_prev);
        }
        (f_prev, g_prev) = (f, g);
        f += df;
    }
    f_max
}

/// One bin of an estimated frequency response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrfPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Real part of `H`.
    pub re: f64,
    /// Imaginary part of `H`.
    pub im: f64,
}

impl FrfPoint {
    /// `|H|`.
    #[must_use]
    pub fn gain(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// H1 estimate `H1(f) = S_uy(f) / S_uu(f)` of the frequency response from `u` to `y` (sampled
/// every `dt`), for the DFT bins in `(0, f_max]`, with one average over the whole record and a
/// rectangular window: a chirp's spectrum is not stationary, so Welch segments would bias the
/// estimate, and a record that ends with input and response at rest has no leakage.
#[must_use]
pub fn h1_estimate(u: &[f64], y: &[f64], dt: f64, f_max: f64) -> Vec<FrfPoint> {
    let n = u.len().min(y.len());
    let bins = ((f_max * n as f64 * dt).floor() as usize).min(n / 2);
    (1..=bins)
        .map(|k| {
            let (mut ur, mut ui, mut yr, mut yi) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..n {
                let (sn, c) = (-2.0 * PI * ((k * i) % n) as f64 / n as f64).sin_cos();
                ur += u[i] * c;
                ui += u[i] * sn;
                yr += y[i] * c;
                yi += y[i] * sn;
            }
            // S_uy = conj(U)·Y, S_uu = |U|².
            let suu = (ur * ur + ui * ui).max(1e-300);
            FrfPoint {
                f_hz: k as f64 / (n as f64 * dt),
                re: (ur * yr + ui * yi) / suu,
                im: (ur * yi - ui * yr) / suu,
            }
        })
        .collect()
}

/// The natural frequency \[Hz\] of a response that behaves as a mass–spring–damper driven
/// through its spring, read where its phase crosses −90° (quadrature), interpolated linearly
/// in phase between the bins that bracket it; `None` if the phase never reaches −90°.
/// Independent of the damping; a pure delay τ shifts it by about `ζ ω_n τ` (relative).
#[must_use]
pub fn quadrature_frequency(points: &[FrfPoint]) -> Option<f64> {
    let phase = |p: &FrfPoint| p.im.atan2(p.re);
    let target = -core::f64::consts::FRAC_PI_2;
    points.windows(2).find_map(|w| {
        let (a, b) = (phase(&w[0]), phase(&w[1]));
        (a > target && b <= target && a - b < PI)
            .then(|| w[0].f_hz + (a - target) / (a - b) * (w[1].f_hz - w[0].f_hz))
    })
}

/// The DC gain: `|H|` averaged over the bins below `f_max` \[Hz\].
#[must_use]
pub fn low_frequency_gain(points: &[FrfPoint], f_max: f64) -> f64 {
    let g: Vec<f64> = points
        .iter()
        .filter(|p| p.f_hz <= f_max)
        .map(FrfPoint::gain)
        .collect();
    g.iter().sum::<f64>() / g.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled first-order lag `y_k = y_{k-1} + a (1 − y_{k-1})`: its step response has no
    /// overshoot and a −3 dB bandwidth of ω/2π.
    #[test]
    fn first_order_step_has_the_filter_bandwidth() {
        let (dt, omega) = (1e-3_f64, 12.56_f64);
        let a = 1.0 - (-omega * dt).exp();
        let t: Vec<f64> = (0..8000).map(|k| k as f64 * dt).collect();
        let mut y = vec![0.0; t.len()];
        for k in 1..t.len() {
            y[k] = if t[k] >= 0.5 {
                y[k - 1] + a * (-15.0 - y[k - 1])
            } else {
                0.0
            };
        }
        let bw = step_bandwidth_hz(&t, &y, 0.5, -15.0, 10.0);
        assert!((bw - omega / (2.0 * PI)).abs() < 0.01, "{bw}");
        let s = step_figures(&t, &y, 0.5, -15.0);
        assert!(s.overshoot_pct < 1e-9 && s.steady_error < 1e-6);
        // 10–90 % rise of a first-order lag: ln 9 / ω.
        assert!(
            (s.rise_time_s - 9f64.ln() / omega).abs() < 2.0 * dt,
            "{}",
            s.rise_time_s
        );
    }

    /// H1 of a mass–spring–damper driven through its spring by a 0–5.5 Hz chirp (then held
    /// at rest), and the quadrature read-out, recover its natural frequency and DC gain. A fine
    /// step keeps the integrator's own frequency error (≈ 0.5 % at 1 ms) out of the check.
    #[test]
    fn h1_and_fit_recover_a_known_natural_frequency() {
        let (dt, k, m, zeta) = (1e-4, 2500.0, 7.0, 0.5);
        let c = 2.0 * zeta * f64::sqrt(k * m);
        let (n, rest) = (200_000, 30_000);
        let (mut x, mut v) = (0.0, 0.0);
        let (mut u, mut y) = (Vec::new(), Vec::new());
        let rate = 5.5 / (n as f64 * dt);
        for i in 0..n + rest {
            let t = i as f64 * dt;
            let r = if i < n {
                0.01 * (PI * rate * t * t).sin()
            } else {
                0.0
            };
            v += (k * (r - x) - c * v) / m * dt;
            x += v * dt;
            u.push(r);
            y.push(x);
        }
        let h = h1_estimate(&u, &y, dt, 5.5);
        let f_n = (k / m).sqrt() / (2.0 * PI);
        // Near f_n the phase is −90° and |H| = 1/(2ζ).
        let near = h
            .iter()
            .min_by(|a, b| (a.f_hz - f_n).abs().total_cmp(&(b.f_hz - f_n).abs()))
            .unwrap();
        assert!((near.gain() - 1.0 / (2.0 * zeta)).abs() < 0.02, "{near:?}");
        assert!(
            near.im < 0.0 && near.re.abs() < 0.05 * near.im.abs(),
            "{near:?}"
        );
        let f_q = quadrature_frequency(&h).unwrap();
        assert!((f_q - f_n).abs() / f_n < 0.003, "{f_q} vs {f_n}");
        assert!((low_frequency_gain(&h, 0.3) - 1.0).abs() < 0.01);
        // The mass follows: M = K/(2π f_n)².
        let m_est = k / (2.0 * PI * f_q).powi(2);
        assert!((m_est - m).abs() / m < 0.01, "{m_est}");
        // A 1 ms delay on the output moves it by about ζ ω_n τ ≈ 1 %, as documented.
        let lag = 10; // samples of 0.1 ms
        let delayed: Vec<f64> = std::iter::repeat_n(0.0, lag)
            .chain(y[..y.len() - lag].iter().copied())
            .collect();
        let f_d = quadrature_frequency(&h1_estimate(&u, &delayed, dt, 5.5)).unwrap();
        let shift = (f_q - f_d) / f_q;
        assert!(
            shift > 0.0 && shift < 1.5 * zeta * 2.0 * PI * f_n * 1e-3,
            "{shift}"
        );
    }
}
