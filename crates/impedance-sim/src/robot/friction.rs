//! Joint friction in the plant: per joint, dry friction whose level follows the Stribeck curve
//! `F_c + (F_s − F_c)·exp(−(q̇/v_s)²)` and viscous friction `F_v·q̇`.
//!
//! Both are Rapier's own per-DoF terms, integrated implicitly: the dry part is its joint
//! friction constraint (MuJoCo's `frictionloss`: an impulse bounded by the level, so a joint
//! at rest stays at rest until the torque on it exceeds `F_s` — stiction with no chatter), the
//! viscous part its per-DoF damping. The level is set from each joint's velocity before every
//! substep, which gives the dip from `F_s` to `F_c` once the joint slides.

use crate::error::{config, Result};
use crate::robot::RobotOptions;
use impedance_core::Model;
use serde::{Deserialize, Serialize};

/// The friction of one simulated joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointFriction {
    /// Coulomb (sliding) friction `F_c` \[N·m or N\].
    pub coulomb: f64,
    /// Static friction `F_s` \[N·m or N\] (≥ 0; `F_s = F_c`: no Stribeck dip).
    pub stiction: f64,
    /// Stribeck velocity `v_s` \[rad/s or m/s\] (> 0).
    pub stribeck_velocity: f64,
    /// Viscous friction `F_v` \[N·m·s/rad or N·s/m\].
    pub viscous: f64,
}

impl JointFriction {
    /// No friction.
    pub const NONE: JointFriction = JointFriction {
        coulomb: 0.0,
        stiction: 0.0,
        stribeck_velocity: 0.1,
        viscous: 0.0,
    };

    /// Coulomb friction `coulomb` (also the static level) and viscous friction `viscous`.
    #[must_use]
    pub fn coulomb_viscous(coulomb: f64, viscous: f64) -> Self {
        JointFriction {
            coulomb,
            stiction: coulomb,
            viscous,
            ..JointFriction::NONE
        }
    }

    /// The dry-friction level at velocity `qd` \[N·m or N\].
    #[must_use]
    pub fn level(&self, qd: f64) -> f64 {
        let x = qd / self.stribeck_velocity;
        self.coulomb + (self.stiction - self.coulomb) * (-x * x).exp()
    }

    /// The friction torque resisting a joint that slides at `qd` (`qd ≠ 0`) \[N·m or N\].
    #[must_use]
    pub fn torque(&self, qd: f64) -> f64 {
        self.level(qd) * qd.signum() + self.viscous * qd
    }

    fn check(&self, joint: usize) -> Result<()> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if ok(self.coulomb)
            && ok(self.stiction)
            && ok(self.viscous)
            && self.stribeck_velocity.is_finite()
            && self.stribeck_velocity > 1e-9
        {
            Ok(())
        } else {
            Err(config(format!(
                "friction of joint {joint}: coulomb, stiction and viscous must be finite and \
                 ≥ 0, stribeck_velocity finite and > 0 (got {self:?})"
            )))
        }
    }

    /// Whether its level depends on the velocity (a Stribeck dip), so it is set every substep.
    pub(crate) fn varies(&self) -> bool {
        self.stiction != self.coulomb
    }
}

/// The friction of each of `model`'s joints: `options.friction` if given, else the URDF's
/// `<dynamics friction>` (with [`RobotOptions::urdf_friction`]) and `<dynamics damping>` (with
/// [`RobotOptions::urdf_damping`]).
///
/// # Errors
/// A list of another length than the model's joints, or a bad value.
pub(crate) fn plant_friction(model: &Model, options: &RobotOptions) -> Result<Vec<JointFriction>> {
    if !options.friction.is_empty() {
        if options.friction.len() != model.nv() {
            return Err(config(format!(
                "friction lists {} joints; the robot has {}",
                options.friction.len(),
                model.nv()
            )));
        }
        for (i, f) in options.friction.iter().enumerate() {
            f.check(i)?;
        }
        return Ok(options.friction.clone());
    }
    Ok(model
        .joints()
        .iter()
        .map(|j| {
            let coulomb = if options.urdf_friction {
                j.friction()
            } else {
                0.0
            };
            let viscous = if options.urdf_damping {
                j.damping()
            } else {
                0.0
            };
            JointFriction::coulomb_viscous(coulomb, viscous)
        })
        .collect())
}
