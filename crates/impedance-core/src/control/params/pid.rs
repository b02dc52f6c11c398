//! The description of the joint PID with gravity compensation ([`JointPid`](crate::control::JointPid), paper S2's inner loop).

use super::parts::{Gain, Limits};
use super::{Described, Friction, LawParams, LimitAvoidance};
use crate::control::{self, JointPidGains};
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn on() -> bool {
    true
}

/// Joint PID with gravity compensation and anti-windup, `τ = K_P e + K_I ∫e + K_D ė + g(q)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointPid {
    /// Proportional gain `K_P` \[N·m/rad\]: one number for every joint or one per joint.
    pub kp: Gain,
    /// Integral gain `K_I` \[N·m/(rad·s)\]: one number for every joint or one per joint.
    pub ki: Gain,
    /// Derivative gain `K_D` \[N·m·s/rad\]: one number for every joint or one per joint.
    pub kd: Gain,
    /// Anti-windup bound on `|K_I ∫e|` \[N·m\] per joint; default none.
    #[serde(default)]
    pub integral_limit: Option<Gain>,
    /// Derivative on the measurement (`−K_D q̇`) instead of on the error; default off.
    #[serde(default)]
    pub derivative_on_measurement: bool,
    /// Add `g(q)`; default on.
    #[serde(default = "on")]
    pub gravity_compensation: bool,
    /// Safety limits; default: the model's effort limits.
    #[serde(default)]
    pub limits: Option<Limits>,
    /// Joint friction compensation (an object; `{}`: the URDF's friction); default none.
    #[serde(default)]
    pub friction: Option<Friction>,
    /// Joint-limit avoidance (an object; `{}`: the defaults); default none.
    #[serde(default)]
    pub limit_avoidance: Option<LimitAvoidance>,
}

impl JointPid {
    /// Gains `kp`, `ki`, `kd`, everything else at its default.
    #[must_use]
    pub fn new(kp: impl Into<Gain>, ki: impl Into<Gain>, kd: impl Into<Gain>) -> Self {
        JointPid {
            kp: kp.into(),
            ki: ki.into(),
            kd: kd.into(),
            integral_limit: None,
            derivative_on_measurement: false,
            gravity_compensation: true,
            limits: None,
            friction: None,
            limit_avoidance: None,
        }
    }

    /// The gains for an `nv`-joint model.
    ///
    /// # Errors
    /// As [`JointPidGains::new`] and [`JointPidGains::with_integral_limits`].
    pub fn gains(&self, nv: usize) -> Result<JointPidGains> {
        let v = |g: &Gain, what| g.per_joint(what, nv);
        let (kp, ki, kd) = (v(&self.kp, "kp")?, v(&self.ki, "ki")?, v(&self.kd, "kd")?);
        for (what, g) in [("kp", &kp), ("ki", &ki), ("kd", &kd)] {
            crate::valid::check_gains(what, g.as_slice()[..nv].iter())?;
        }
        let mut gains = JointPidGains::new(
            &kp.as_slice()[..nv],
            &ki.as_slice()[..nv],
            &kd.as_slice()[..nv],
        )?;
        if let Some(l) = &self.integral_limit {
            gains = gains.with_integral_limits(&v(l, "integral_limit")?.as_slice()[..nv])?;
        }
        gains.derivative_on_measurement = self.derivative_on_measurement;
        gains.gravity_compensation = self.gravity_compensation;
        Ok(gains)
    }
}

impl LawParams for JointPid {
    type Law = control::JointPid;
}

impl Described for control::JointPid {
    type Plant = Model;
    type Params = JointPid;
    const KIND: &'static str = "joint_pid";

    fn from_params(model: &Model, p: &JointPid) -> Result<Self> {
        let mut law = control::JointPid::new(model, p.gains(model.nv())?)?;
        if let Some(l) = &p.limits {
            law = law.with_limits(l.build(model)?);
        }
        if let Some(fr) = &p.friction {
            law = law.with_friction(fr.build(model)?);
        }
        if let Some(la) = &p.limit_avoidance {
            law = law.with_limit_avoidance(la.build(model)?);
        }
        Ok(law)
    }

    fn params(&self) -> JointPid {
        let g = self.gains();
        let v = |x: &crate::JointVector| Gain::of_slice(&x.as_slice()[..g.nv()]);
        let limit = &g.integral_limit.as_slice()[..g.nv()];
        JointPid {
            kp: v(&g.kp),
            ki: v(&g.ki),
            kd: v(&g.kd),
            integral_limit: limit
                .iter()
                .any(|x| x.is_finite())
                .then(|| Gain::of_slice(limit)),
            derivative_on_measurement: g.derivative_on_measurement,
            gravity_compensation: g.gravity_compensation,
            limits: Some(Limits::of(self.limits())),
            friction: self.friction().map(Friction::of),
            limit_avoidance: self.limit_avoidance().map(LimitAvoidance::of),
        }
    }

    super::run_time_fields! {
        JointPid;
        fixed: ;
        run_time: kp, ki, kd, integral_limit, derivative_on_measurement, gravity_compensation,
            limits, friction, limit_avoidance;
    }

    fn take_changes(&mut self, next: Self, now: &JointPid, new: &JointPid) -> Result<()> {
        if now.limit_avoidance != new.limit_avoidance {
            self.set_limit_avoidance(next.limit_avoidance().copied());
        }
        if now.friction != new.friction {
            self.set_friction(next.friction().copied());
        }
        if now.limits != new.limits {
            self.set_limits(*next.limits());
        }
        // Every other field is part of the gains, replaced whole (the integral is kept).
        if next.gains() != self.gains() {
            self.set_gains(*next.gains())?;
        }
        Ok(())
    }
}
