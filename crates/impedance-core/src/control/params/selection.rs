//! The description of S0's selected axes ([`Selection`]): which of the six axes of a frame
//! are compliant, force-controlled or free, the force setpoints and the force loop's gains.

use super::parts::{Axes, Gain};
use super::supervision::ForceSource as Source;
use crate::control::{AxisMode, ForceGains, ForceSource, Selection};
use crate::error::Result;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn zero() -> Gain {
    Gain::Scalar(0.0)
}

fn sensor() -> Source {
    Source::Sensor
}

fn integral() -> Gain {
    Gain::Scalar(DEFAULT_FORCE_INTEGRAL)
}

fn integral_limit() -> Gain {
    Gain::Scalar(DEFAULT_FORCE_INTEGRAL_LIMIT)
}

/// The default integral gain of a force axis \[1/s\].
pub const DEFAULT_FORCE_INTEGRAL: f64 = 10.0;
/// The default bound of a force axis' integral term \[N, N·m\].
pub const DEFAULT_FORCE_INTEGRAL_LIMIT: f64 = 20.0;

/// What one axis does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// S0's spring and Cartesian damping.
    Impedance,
    /// Closed-loop force tracking of `force` (proportional + integral with anti-windup).
    Force,
    /// No spring, no Cartesian damping, no force: the axis moves as pushed.
    Free,
}

/// Hybrid force/motion: each of the six axes (linear first) of `frame` compliant, force-
/// controlled or free. A force axis commands `F_d + k_p (F_d − F_m) + I`, `İ = k_i (F_d − F_m)`,
/// `|I| ≤ integral_limit`, not integrated after a saturated step; `F_m` is the measured wrench
/// (the law's `wrench` input, what the tip exerts on the environment).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SelectedAxes {
    /// The six axes' modes, linear first: `"impedance"`, `"force"` or `"free"`.
    pub modes: [AxisKind; 6],
    /// The axes they are given in: `"tip"` (the desired frame's, the default), `"base"` or a
    /// user frame (as `stiffness_frame`).
    #[serde(default)]
    pub frame: Option<Axes>,
    /// Force setpoints `F_d` \[N, N·m\] the tip exerts on the environment, in `frame`'s axes: a
    /// number for every axis or six (only the force axes read them); default 0.
    #[serde(default = "zero")]
    pub force: Gain,
    /// Proportional gain `k_p` on the force error (dimensionless, ≥ 0): a number or six;
    /// default 0.
    #[serde(default = "zero")]
    pub force_proportional: Gain,
    /// Integral gain `k_i` \[1/s\], ≥ 0: a number or six; default 10.
    #[serde(default = "integral")]
    pub force_integral: Gain,
    /// Bound of the integral term `|I|` \[N, N·m\], ≥ 0: a number or six; default 20.
    #[serde(default = "integral_limit")]
    pub force_integral_limit: Gain,
    /// Contact threshold \[N, N·m\], ≥ 0: the integral advances only while the measured force
    /// reaches it on the setpoint's side (no wind-up on the approach); a number or six;
    /// default 0 (always).
    #[serde(default = "zero")]
    pub force_contact_threshold: Gain,
    /// Where the force axes read the measured force: `"sensor"` (the law's `wrench` input, the
    /// default) or `"observer"` (the supervision's contact observer, its estimate of the step
    /// before — for a robot without a wrist sensor; needs a `supervision` with an `observer` of
    /// the law's frame).
    #[serde(default = "sensor")]
    pub force_source: Source,
}

impl SelectedAxes {
    /// Every axis compliant except those given, in the tip's axes, with the default gains.
    #[must_use]
    pub fn new(modes: [AxisKind; 6]) -> Self {
        SelectedAxes {
            modes,
            frame: None,
            force: zero(),
            force_proportional: zero(),
            force_integral: integral(),
            force_integral_limit: integral_limit(),
            force_contact_threshold: zero(),
            force_source: sensor(),
        }
    }

    /// The selection it describes.
    ///
    /// # Errors
    /// As [`Selection::new`], [`Axes::resolve`] and [`Gain::diagonal`].
    pub fn build(&self) -> Result<Selection> {
        let frame = match &self.frame {
            Some(a) => a.resolve().map_err(|e| e.named("selection.frame"))?,
            None => crate::control::StiffnessFrame::Tip,
        };
        let modes = self.modes.map(|m| match m {
            AxisKind::Impedance => AxisMode::Impedance,
            AxisKind::Force => AxisMode::Force,
            AxisKind::Free => AxisMode::Free,
        });
        let gains = ForceGains {
            proportional: self
                .force_proportional
                .diagonal::<6>("force_proportional")?,
            integral: self.force_integral.diagonal::<6>("force_integral")?,
            integral_limit: self
                .force_integral_limit
                .diagonal::<6>("force_integral_limit")?,
            contact_threshold: self
                .force_contact_threshold
                .diagonal::<6>("force_contact_threshold")?,
        };
        let source = match self.force_source {
            Source::Sensor => ForceSource::Sensor,
            Source::Observer => ForceSource::Observer,
        };
        Ok(
            Selection::new(frame, modes, self.force.diagonal::<6>("force")?, gains)?
                .with_source(source),
        )
    }

    /// The description of `s`.
    #[must_use]
    pub fn of(s: &Selection) -> SelectedAxes {
        let g = s.gains();
        SelectedAxes {
            modes: s.modes().map(|m| match m {
                AxisMode::Impedance => AxisKind::Impedance,
                AxisMode::Force => AxisKind::Force,
                AxisMode::Free => AxisKind::Free,
            }),
            frame: Some(Axes::of(s.frame())),
            force: Gain::of_slice(s.setpoint().as_slice()),
            force_proportional: Gain::of_slice(g.proportional.as_slice()),
            force_integral: Gain::of_slice(g.integral.as_slice()),
            force_integral_limit: Gain::of_slice(g.integral_limit.as_slice()),
            force_contact_threshold: Gain::of_slice(g.contact_threshold.as_slice()),
            force_source: match s.source() {
                ForceSource::Sensor => Source::Sensor,
                ForceSource::Observer => Source::Observer,
            },
        }
    }
}
