//! Set-point filters whose behaviour does not depend on the loop rate.
//!
//! A first-order low-pass `τ ẏ = u − y` discretised exactly for a held input:
//! `y ← y + (1 − e^{−dt/τ}) (u − y)`. Running it at 1 kHz or 10 kHz gives the same response
//! at the same times (tested), unlike the common `y += k (u − y)` with a per-sample `k`.

use crate::error::{Error, Result};
use crate::spatial::{exp_so3, log_so3, pose_from_parts, rotation_matrix};
use crate::valid::check_dt;
use crate::{math, JointVector, MAX_NV};
use nalgebra::Isometry3;

/// One filter step of one channel: `y + a (u − y)`.
#[inline]
fn next(y: f64, u: f64, a: f64) -> f64 {
    y + a * (u - y)
}

fn blend(time_constant: f64, dt: f64) -> f64 {
    if time_constant <= 0.0 {
        1.0
    } else {
        1.0 - math::exp(-dt / time_constant)
    }
}

fn check_tc(tc: f64) -> Result<()> {
    if tc.is_finite() && tc >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            what: "time_constant",
            reason: "must be finite and non-negative [s]",
        })
    }
}

/// First-order low-pass filter of up to [`MAX_NV`] channels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderFilter {
    time_constant: f64,
    n: usize,
    y: JointVector,
    initialized: bool,
}

impl FirstOrderFilter {
    /// `n` channels with time constant `time_constant` \[s\] (0: pass-through). The first
    /// input initialises the state (no start-up transient).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative time constant or `n > MAX_NV`.
    pub fn new(n: usize, time_constant: f64) -> Result<Self> {
        check_tc(time_constant)?;
        if n > MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "filter channels",
                capacity: MAX_NV,
            });
        }
        Ok(FirstOrderFilter {
            time_constant,
            n,
            y: JointVector::zeros(),
            initialized: false,
        })
    }

    /// From a bandwidth ω [rad/s] (`time_constant = 1/ω`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `omega` is not positive.
    pub fn from_bandwidth(n: usize, omega: f64) -> Result<Self> {
        if !(omega > 0.0 && omega.is_finite()) {
            return Err(Error::InvalidParameter {
                what: "omega",
                reason: "must be positive [rad/s]",
            });
        }
        Self::new(n, 1.0 / omega)
    }

    /// Start from `y0` instead of the first input.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`].
    pub fn reset_to(&mut self, y0: &[f64]) -> Result<()> {
        crate::error::check_len("y0", y0, self.n)?;
        self.y.as_mut_slice()[..self.n].copy_from_slice(y0);
        self.initialized = true;
        Ok(())
    }

    /// Forget the state.
    pub fn reset(&mut self) {
        self.initialized = false;
        self.y = JointVector::zeros();
    }

    /// Filter one sample; returns the output (`n` entries). A sample that is refused leaves
    /// the state unchanged.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`], bad `dt`, [`Error::Overflow`] for
    /// a step that does not fit in `f64`.
    pub fn update(&mut self, u: &[f64], dt: f64) -> Result<&[f64]> {
        check_dt(dt)?;
        crate::error::check_len("u", u, self.n)?;
        crate::error::check_finite("u", u)?;
        if !self.initialized {
            self.y.as_mut_slice()[..self.n].copy_from_slice(u);
            self.initialized = true;
        } else {
            // Checked before it is stored: a sample whose step overflows leaves the state as
            // it was (the same arithmetic twice, never a copy of the capacity-sized state).
            let a = blend(self.time_constant, dt);
            if !(0..self.n).all(|i| next(self.y[i], u[i], a).is_finite()) {
                return Err(Error::Overflow {
                    what: "filter state",
                });
            }
            for i in 0..self.n {
                self.y[i] = next(self.y[i], u[i], a);
            }
        }
        Ok(&self.y.as_slice()[..self.n])
    }

    /// What [`update`](Self::update) with `u` would make the output, into `out` (`n`
    /// entries), without changing the filter; [`commit`](Self::commit) stores it. For a law
    /// that must check more than the filter before it changes any state.
    ///
    /// # Errors
    /// As [`update`](Self::update).
    pub(crate) fn preview(&self, u: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
        check_dt(dt)?;
        crate::error::check_len("u", u, self.n)?;
        crate::error::check_len("out", out, self.n)?;
        crate::error::check_finite("u", u)?;
        if self.initialized {
            let a = blend(self.time_constant, dt);
            for i in 0..self.n {
                out[i] = next(self.y[i], u[i], a);
            }
        } else {
            out.copy_from_slice(u);
        }
        crate::error::check_result("filter state", out)
    }

    /// Store an output from [`preview`](Self::preview).
    pub(crate) fn commit(&mut self, y: &[f64]) {
        self.y.as_mut_slice()[..self.n].copy_from_slice(y);
        self.initialized = true;
    }

    /// The current output.
    #[must_use]
    pub fn output(&self) -> &[f64] {
        &self.y.as_slice()[..self.n]
    }
}

/// First-order filter of a pose set-point: the position low-passes, the orientation moves
/// along the geodesic by the same fraction each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseFilter {
    time_constant: f64,
    x: Isometry3<f64>,
    initialized: bool,
}

impl PoseFilter {
    /// Time constant \[s\] (0: pass-through).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative time constant.
    pub fn new(time_constant: f64) -> Result<Self> {
        check_tc(time_constant)?;
        Ok(PoseFilter {
            time_constant,
            x: Isometry3::identity(),
            initialized: false,
        })
    }

    /// Forget the state (the next input passes straight through).
    pub fn reset(&mut self) {
        self.initialized = false;
    }

    /// Its time constant \[s\].
    #[must_use]
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }

    /// Filter one pose sample. A sample that is refused leaves the state unchanged, so the
    /// next valid sample is filtered as if the refused ones had not come.
    ///
    /// # Errors
    /// Bad `dt`; a set-point that is not a valid pose ([`crate::valid::check_pose`]:
    /// [`Error::NonFinite`], [`Error::InvalidParameter`]); [`Error::Overflow`].
    pub fn update(&mut self, target: &Isometry3<f64>, dt: f64) -> Result<Isometry3<f64>> {
        check_dt(dt)?;
        crate::valid::check_pose("pose set-point", target)?;
        if !self.initialized {
            self.x = *target;
            self.initialized = true;
            return Ok(self.x);
        }
        let a = blend(self.time_constant, dt);
        let p =
            self.x.translation.vector + (target.translation.vector - self.x.translation.vector) * a;
        let r = rotation_matrix(&self.x);
        let rel = log_so3(&(r.transpose() * rotation_matrix(target)));
        let r_new = r * exp_so3(&(rel * a));
        let x = pose_from_parts(&r_new, &p);
        crate::valid::check_pose("filtered pose set-point", &x).map_err(|_| Error::Overflow {
            what: "pose set-point filter",
        })?;
        self.x = x;
        Ok(self.x)
    }
}
