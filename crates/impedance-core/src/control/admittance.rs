//! Paper S2's outer loop: the admittance (mass–spring–damper) filter
//! `m ẍ + b ẋ + k x = f` (eq. 25), one per Cartesian axis.
//!
//! Integrated by the exact zero-order-hold discretisation of the linear ODE (matrix
//! exponential of `[[A, B], [0, 0]] dt`), so a held force gives the exact solution at every
//! sample whatever `dt` is.

use crate::error::{check_len, Error, Result};
use crate::valid::check_dt;
use nalgebra::Matrix3;

/// Most axes one filter holds (a full 6-DOF admittance).
pub const MAX_AXES: usize = 6;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Discrete {
    dt: f64,
    phi: [[f64; 2]; 2],
    gamma: [f64; 2],
}

/// `exp(a)` of a 3 × 3 matrix: scaling and squaring with a Taylor series (to round-off).
fn expm3(a: &Matrix3<f64>) -> Matrix3<f64> {
    let mut norm = a.abs().column_sum().max();
    let mut s = 0u32;
    while norm > 0.5 {
        norm *= 0.5;
        s += 1;
    }
    let scaled = a / f64::from(1u32 << s.min(31));
    let mut term = Matrix3::identity();
    let mut sum = Matrix3::identity();
    for k in 1..=20 {
        term = term * scaled / f64::from(k);
        sum += term;
    }
    for _ in 0..s {
        sum = sum * sum;
    }
    sum
}

/// A diagonal admittance filter: `x` is the compliant displacement to add to the reference
/// position, `f` the force acting *on the robot* along each axis (the negative of the measured
/// wrench of [`super::RobotState`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdmittanceFilter {
    n: usize,
    m: [f64; MAX_AXES],
    b: [f64; MAX_AXES],
    k: [f64; MAX_AXES],
    x: [f64; MAX_AXES],
    v: [f64; MAX_AXES],
    f_last: [f64; MAX_AXES],
    cache: [Discrete; MAX_AXES],
}

impl AdmittanceFilter {
    /// Per-axis mass `m > 0` \[kg\], damping `b ≥ 0` [N·s/m] and stiffness `k ≥ 0` [N/m].
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::InvalidParameter`], more than 6 axes.
    pub fn new(m: &[f64], b: &[f64], k: &[f64]) -> Result<Self> {
        let n = m.len();
        if n == 0 || n > MAX_AXES {
            return Err(Error::CapacityExceeded {
                what: "admittance axes",
                capacity: MAX_AXES,
            });
        }
        check_len("b", b, n)?;
        check_len("k", k, n)?;
        if (0..n).any(|i| {
            !(m[i] > 0.0
                && b[i] >= 0.0
                && k[i] >= 0.0
                && m[i].is_finite()
                && b[i].is_finite()
                && k[i].is_finite())
        }) {
            return Err(Error::InvalidParameter {
                what: "admittance",
                reason: "need m > 0, b ≥ 0, k ≥ 0 (finite)",
            });
        }
        let mut f = AdmittanceFilter {
            n,
            m: [1.0; MAX_AXES],
            b: [0.0; MAX_AXES],
            k: [0.0; MAX_AXES],
            x: [0.0; MAX_AXES],
            v: [0.0; MAX_AXES],
            f_last: [0.0; MAX_AXES],
            cache: [Discrete::default(); MAX_AXES],
        };
        f.m[..n].copy_from_slice(m);
        f.b[..n].copy_from_slice(b);
        f.k[..n].copy_from_slice(k);
        Ok(f)
    }

    /// The same `m`, `k = ω_n² m`, `b = 2 m ω_n ζ` on `axes` axes (S2 eqs. 26–28; S2 uses
    /// `ω_n = 4.5 rad/s`, `ζ = 11.2`, `m = 1`: `k = 20.25`, `b = 100.8`).
    ///
    /// # Errors
    /// As [`new`](Self::new), and `ω_n ≤ 0`, `ζ < 0`.
    pub fn from_natural_frequency(omega_n: f64, zeta: f64, m: f64, axes: usize) -> Result<Self> {
        if !(omega_n > 0.0 && zeta >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "omega_n, zeta",
                reason: "need ω_n > 0 and ζ ≥ 0",
            });
        }
        let k = omega_n * omega_n * m;
        let b = 2.0 * m * omega_n * zeta;
        let n = axes.clamp(1, MAX_AXES);
        Self::new(
            &[m; MAX_AXES][..n],
            &[b; MAX_AXES][..n],
            &[k; MAX_AXES][..n],
        )
    }

    /// Number of axes.
    #[must_use]
    pub fn axes(&self) -> usize {
        self.n
    }

    /// `(m, b, k)` of axis `i`.
    #[must_use]
    pub fn parameters(&self, i: usize) -> (f64, f64, f64) {
        (self.m[i], self.b[i], self.k[i])
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.x = [0.0; MAX_AXES];
        self.v = [0.0; MAX_AXES];
        self.f_last = [0.0; MAX_AXES];
    }

    /// Set the state (displacement \[m\], velocity [m/s]) — e.g. an impulse `v = I/m`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`].
    pub fn set_state(&mut self, x: &[f64], v: &[f64]) -> Result<()> {
        check_len("x", x, self.n)?;
        check_len("v", v, self.n)?;
        self.x[..self.n].copy_from_slice(x);
        self.v[..self.n].copy_from_slice(v);
        Ok(())
    }

    fn discretise(&mut self, i: usize, dt: f64) {
        if self.cache[i].dt == dt {
            return;
        }
        let (m, b, k) = (self.m[i], self.b[i], self.k[i]);
        let a = Matrix3::new(0.0, 1.0, 0.0, -k / m, -b / m, 1.0 / m, 0.0, 0.0, 0.0) * dt;
        let e = expm3(&a);
        self.cache[i] = Discrete {
            dt,
            phi: [[e[(0, 0)], e[(0, 1)]], [e[(1, 0)], e[(1, 1)]]],
            gamma: [e[(0, 2)], e[(1, 2)]],
        };
    }

    /// Advance by `dt` \[s\] with force `f` \[N\] (one per axis, held over the step); returns the
    /// displacement `x`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`], bad `dt`.
    pub fn update(&mut self, f: &[f64], dt: f64) -> Result<&[f64]> {
        check_dt(dt)?;
        check_len("f", f, self.n)?;
        crate::error::check_finite("f", f)?;
        for i in 0..self.n {
            self.discretise(i, dt);
            let d = &self.cache[i];
            let (x, v) = (self.x[i], self.v[i]);
            self.x[i] = d.phi[0][0] * x + d.phi[0][1] * v + d.gamma[0] * f[i];
            self.v[i] = d.phi[1][0] * x + d.phi[1][1] * v + d.gamma[1] * f[i];
            self.f_last[i] = f[i];
        }
        Ok(&self.x[..self.n])
    }

    /// Displacement \[m\].
    #[must_use]
    pub fn position(&self) -> &[f64] {
        &self.x[..self.n]
    }

    /// Velocity [m/s].
    #[must_use]
    pub fn velocity(&self) -> &[f64] {
        &self.v[..self.n]
    }

    /// Acceleration of axis `i` from the ODE with the last force [m/s²].
    #[must_use]
    pub fn acceleration(&self, i: usize) -> f64 {
        (self.f_last[i] - self.b[i] * self.v[i] - self.k[i] * self.x[i]) / self.m[i]
    }
}
