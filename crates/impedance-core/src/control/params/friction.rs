//! The description of a law's joint friction compensation ([`FrictionCompensation`]), a
//! field of every single-arm law's description.

use super::parts::Gain;
use crate::control::{FrictionCompensation, FrictionDirection, DEFAULT_FRICTION_EPSILON};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::JointVector;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn stribeck() -> Gain {
    Gain::Scalar(0.1)
}

fn epsilon() -> Gain {
    Gain::Scalar(DEFAULT_FRICTION_EPSILON)
}

fn torque_epsilon() -> f64 {
    crate::control::DEFAULT_TORQUE_EPSILON
}

/// Which way the compensation pushes a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// The joint's velocity, `tanh(q̇/ε)`: nothing at rest.
    #[default]
    Velocity,
    /// Near rest, the direction of the law's own torque, `tanh(τ_law/τ_ε)`.
    Commanded,
}

/// Joint friction compensation, `τ_f = clamp([F_c + (F_s − F_c)·exp(−(q̇/v_s)²)]·d + F_v·q̇,
/// ±τ_max)` per joint, added before the safety layer (an object; `{}`: the URDF's
/// `<dynamics friction damping>`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Coulomb friction `F_c` \[N·m\] per joint; default: the URDF's `<dynamics friction>`.
    #[serde(default)]
    pub coulomb: Option<Gain>,
    /// Viscous friction `F_v` \[N·m·s/rad\] per joint; default: the URDF's `<dynamics damping>`.
    #[serde(default)]
    pub viscous: Option<Gain>,
    /// Static friction `F_s` \[N·m\] per joint; default: `F_c` (no Stribeck dip).
    #[serde(default)]
    pub stiction: Option<Gain>,
    /// Stribeck velocity `v_s` \[rad/s\] per joint; default 0.1.
    #[serde(default = "stribeck")]
    pub stribeck_velocity: Gain,
    /// Velocity `ε` \[rad/s\] smoothing the sign, `tanh(q̇/ε)`, per joint; default 0.01.
    #[serde(default = "epsilon")]
    pub epsilon: Gain,
    /// Clamp `τ_max` \[N·m\] of each joint's compensation; default none.
    #[serde(default)]
    pub max_torque: Option<Gain>,
    /// `"velocity"` (default; nothing at rest) or `"commanded"` (near rest, the way the law
    /// pulls).
    #[serde(default)]
    pub direction: Direction,
    /// With `"commanded"`: the law's torque `τ_ε` \[N·m\] below which the push at rest fades;
    /// default 0.05.
    #[serde(default = "torque_epsilon")]
    pub torque_epsilon: f64,
}

impl Default for Friction {
    fn default() -> Self {
        Friction {
            coulomb: None,
            viscous: None,
            stiction: None,
            stribeck_velocity: stribeck(),
            epsilon: epsilon(),
            max_torque: None,
            direction: Direction::Velocity,
            torque_epsilon: torque_epsilon(),
        }
    }
}

impl Friction {
    /// The compensation for `model`.
    ///
    /// # Errors
    /// As [`FrictionCompensation`]'s constructors, naming the field.
    pub fn build(&self, model: &Model) -> Result<FrictionCompensation> {
        self.compensation(model).map_err(within_friction)
    }

    fn compensation(&self, model: &Model) -> Result<FrictionCompensation> {
        let nv = model.nv();
        let urdf = FrictionCompensation::from_model(model);
        // A field's value per joint, or `default` where it is not given.
        let pick = |g: &Option<Gain>, what, default: &[f64]| -> Result<JointVector> {
            match g {
                Some(g) => g.per_joint(what, nv),
                None => {
                    let mut v = JointVector::zeros();
                    v.as_mut_slice()[..nv].copy_from_slice(&default[..nv]);
                    Ok(v)
                }
            }
        };
        let coulomb = pick(&self.coulomb, "coulomb", urdf.coulomb())?;
        let viscous = pick(&self.viscous, "viscous", urdf.viscous())?;
        let stiction = pick(&self.stiction, "stiction", &coulomb.as_slice()[..nv])?;
        let max = pick(
            &self.max_torque,
            "max_torque",
            &[f64::INFINITY; crate::MAX_NV],
        )?;
        let stribeck = self.stribeck_velocity.per_joint("stribeck_velocity", nv)?;
        let epsilon = self.epsilon.per_joint("epsilon", nv)?;
        let direction = match self.direction {
            Direction::Velocity => FrictionDirection::Velocity,
            Direction::Commanded => FrictionDirection::Commanded {
                torque_epsilon: self.torque_epsilon,
            },
        };
        fn s(x: &JointVector, nv: usize) -> &[f64] {
            &x.as_slice()[..nv]
        }
        FrictionCompensation::new(s(&coulomb, nv), s(&viscous, nv))?
            .with_stiction(s(&stiction, nv), s(&stribeck, nv))?
            .with_epsilon(s(&epsilon, nv))?
            .with_max_torque(s(&max, nv))?
            .with_direction(direction)
    }

    /// The description of `f` (every value explicit).
    #[must_use]
    pub fn of(f: &FrictionCompensation) -> Friction {
        let (direction, torque_epsilon) = match f.direction() {
            FrictionDirection::Velocity => (Direction::Velocity, torque_epsilon()),
            FrictionDirection::Commanded { torque_epsilon } => {
                (Direction::Commanded, torque_epsilon)
            }
        };
        Friction {
            coulomb: Some(Gain::of_slice(f.coulomb())),
            viscous: Some(Gain::of_slice(f.viscous())),
            stiction: Some(Gain::of_slice(f.stiction())),
            stribeck_velocity: Gain::of_slice(f.stribeck_velocity()),
            epsilon: Gain::of_slice(f.epsilon()),
            max_torque: f
                .max_torque()
                .iter()
                .any(|t| t.is_finite())
                .then(|| Gain::of_slice(f.max_torque())),
            direction,
            torque_epsilon,
        }
    }
}

/// An error about a field of [`Friction`] named as the law's field `friction.<field>` (so the
/// front ends find the law's field and its doc).
fn within_friction(e: Error) -> Error {
    let what = match e.what() {
        Some("coulomb") => "friction.coulomb",
        Some("viscous") => "friction.viscous",
        Some("stiction") => "friction.stiction",
        Some("stribeck_velocity") => "friction.stribeck_velocity",
        Some("epsilon") => "friction.epsilon",
        Some("max_torque") => "friction.max_torque",
        Some("torque_epsilon") => "friction.torque_epsilon",
        _ => return e,
    };
    e.named(what)
}
