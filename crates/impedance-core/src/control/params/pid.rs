//! The description of the joint PID with gravity compensation ([`JointPid`](crate::control::JointPid), paper S2's inner loop).

use super::parts::Gain;
use super::Described;
use crate::control::{self, JointPidGains};
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn on() -> bool {
    true
}

super::guarding::guard_fields! {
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
}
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
            supervision: None,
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

impl Described for control::JointPid {
    super::law_header!(JointPid, "joint_pid");

    fn from_params(model: &Model, p: &JointPid) -> Result<Self> {
        let mut law = control::JointPid::new(model, p.gains(model.nv())?)?;
        super::guarding::build(&mut law, model, p)?;
        Ok(law)
    }

    fn params(&self) -> JointPid {
        let (limits, friction, limit_avoidance, supervision) = super::guarding::describe(self);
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
            limits,
            friction,
            limit_avoidance,
            supervision,
        }
    }

    super::run_time_fields! {
        JointPid;
        fixed: ;
        run_time: kp, ki, kd, integral_limit, derivative_on_measurement, gravity_compensation,
            limits, friction, limit_avoidance, supervision;
    }

    fn take_changes(&mut self, next: Self, _: &JointPid, _: &JointPid) -> Result<()> {
        super::guarding::take(self, &next);
        // Every other field is part of the gains, replaced whole (the integral is kept).
        if next.gains() != self.gains() {
            self.set_gains(*next.gains())?;
        }
        Ok(())
    }
}
