//! The description of a law's joint-limit avoidance ([`JointLimitAvoidance`]), a field of
//! every law's description.

use super::parts::Gain;
use crate::control::{JointLimitAvoidance, LimitProfile};
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn margin() -> Gain {
    Gain::Scalar(0.1)
}

fn stiffness() -> Gain {
    Gain::Scalar(100.0)
}

fn damping() -> Gain {
    Gain::Scalar(5.0)
}

/// How the push grows into the margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Profile {
    /// `s(x) = x`.
    Linear,
    /// `s(x) = (eˣ − 1)/(e − 1)`: gentle at the margin's edge, steep at the limit.
    #[default]
    Exponential,
}

/// Joint-limit avoidance: within `margin` of a position limit, a push `k·m·s(x)` away from it
/// (`x` the depth into the margin, 1 at the limit) and damping of motion toward it, clamped
/// to `±max_torque`, and the law's own torque toward the limit faded out by `min(x, 1)` (an
/// object; `{}`: every default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitAvoidance {
    /// Margin `m` \[rad or m\] inside each limit where the push acts, per joint; default 0.1.
    #[serde(default = "margin")]
    pub margin: Gain,
    /// Stiffness `k` \[N·m/rad\] per joint (the push at the limit is `k·m`); default 100.
    #[serde(default = "stiffness")]
    pub stiffness: Gain,
    /// Damping `c` \[N·m·s/rad\] of motion toward the limit, per joint; default 5.
    #[serde(default = "damping")]
    pub damping: Gain,
    /// `"exponential"` (default) or `"linear"`.
    #[serde(default)]
    pub profile: Profile,
    /// Clamp \[N·m\] per joint; default none (the safety layer's saturation bounds the total).
    #[serde(default)]
    pub max_torque: Option<Gain>,
}

impl Default for LimitAvoidance {
    fn default() -> Self {
        LimitAvoidance {
            margin: margin(),
            stiffness: stiffness(),
            damping: damping(),
            profile: Profile::Exponential,
            max_torque: None,
        }
    }
}

impl LimitAvoidance {
    /// The avoidance for `model`.
    ///
    /// # Errors
    /// As [`JointLimitAvoidance::new`], naming `limit_avoidance.<field>`.
    pub fn build(&self, model: &Model) -> Result<JointLimitAvoidance> {
        self.avoidance(model).map_err(|e| {
            let what = match e.what() {
                Some("margin") => "limit_avoidance.margin",
                Some("stiffness") => "limit_avoidance.stiffness",
                Some("damping") => "limit_avoidance.damping",
                Some("max_torque") => "limit_avoidance.max_torque",
                _ => return e,
            };
            e.named(what)
        })
    }

    fn avoidance(&self, model: &Model) -> Result<JointLimitAvoidance> {
        let nv = model.nv();
        let v = |g: &Gain, what| g.per_joint(what, nv);
        let (m, k, c) = (
            v(&self.margin, "margin")?,
            v(&self.stiffness, "stiffness")?,
            v(&self.damping, "damping")?,
        );
        let mut a = JointLimitAvoidance::new(
            model,
            &m.as_slice()[..nv],
            &k.as_slice()[..nv],
            &c.as_slice()[..nv],
        )?
        .with_profile(match self.profile {
            Profile::Linear => LimitProfile::Linear,
            Profile::Exponential => LimitProfile::Exponential,
        });
        if let Some(t) = &self.max_torque {
            a = a.with_max_torque(&v(t, "max_torque")?.as_slice()[..nv])?;
        }
        Ok(a)
    }

    /// The description of `a` (every value explicit).
    #[must_use]
    pub fn of(a: &JointLimitAvoidance) -> LimitAvoidance {
        LimitAvoidance {
            margin: Gain::of_slice(a.margin()),
            stiffness: Gain::of_slice(a.stiffness()),
            damping: Gain::of_slice(a.damping()),
            profile: match a.profile() {
                LimitProfile::Linear => Profile::Linear,
                LimitProfile::Exponential => Profile::Exponential,
            },
            max_torque: a
                .max_torque()
                .iter()
                .any(|t| t.is_finite())
                .then(|| Gain::of_slice(a.max_torque())),
        }
    }
}
