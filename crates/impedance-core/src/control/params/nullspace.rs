//! The description of the null-space posture ([`NullspacePosture`]).

use super::parts::{FrameRef, Gain};
use super::Described;
use crate::control::NullspacePosture;
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn regularization() -> f64 {
    1e-8
}

super::guarding::guard_fields! {
/// A joint posture spring–damper `τ₀ = K_n (q_n − q) − D_n q̇` projected into the null space
/// of a task frame (`I − Jᵀ Λ J M⁻¹`); the posture `q_n` is its reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Nullspace {
    /// Posture stiffness `K_n` \[N·m/rad\]: one number for every joint or one per joint.
    pub stiffness: Gain,
    /// Posture damping `D_n` \[N·m·s/rad\]: one number for every joint or one per joint.
    pub damping: Gain,
    /// The task frame whose null space the torque stays in (index or name); default: the
    /// model's end effector.
    #[serde(default)]
    pub frame: Option<FrameRef>,
    /// Regularisation `λ²` added to `J M⁻¹ Jᵀ` near singularities \[m²/kg\]; default 1e-8.
    #[serde(default = "regularization")]
    pub regularization: f64,
    /// Gain `k_m` of the manipulability task `k_m ∇_q √det(J Jᵀ)`, added to the posture
    /// torque before the projection \[N·m per unit of manipulability\]; default 0 (none).
    #[serde(default)]
    pub manipulability_gain: f64,
}
}

impl Described for NullspacePosture {
    super::law_header!(Nullspace, "nullspace");

    fn from_params(model: &Model, p: &Nullspace) -> Result<Self> {
        let nv = model.nv();
        let k = p.stiffness.per_joint("stiffness", nv)?;
        let d = p.damping.per_joint("damping", nv)?;
        crate::valid::check_gains("stiffness", k.as_slice()[..nv].iter())?;
        crate::valid::check_gains("damping", d.as_slice()[..nv].iter())?;
        let frame = FrameRef::resolve(p.frame.as_ref(), model)?;
        let mut law =
            NullspacePosture::new(model, frame, &k.as_slice()[..nv], &d.as_slice()[..nv])?;
        crate::valid::check_gains("regularization", [p.regularization].iter())?;
        law.regularization = p.regularization;
        law = law.with_manipulability(p.manipulability_gain)?;
        super::guarding::build(&mut law, model, p)?;
        Ok(law)
    }

    fn params(&self) -> Nullspace {
        let (limits, friction, limit_avoidance, supervision) = super::guarding::describe(self);
        Nullspace {
            stiffness: Gain::of_slice(self.stiffness()),
            damping: Gain::of_slice(self.damping()),
            frame: Some(FrameRef::Index(self.frame().0)),
            regularization: self.regularization,
            manipulability_gain: self.manipulability_gain(),
            limits,
            friction,
            limit_avoidance,
            supervision,
        }
    }

    super::run_time_fields! {
        Nullspace;
        fixed: stiffness, damping, frame, manipulability_gain;
        run_time: regularization, limits, friction, limit_avoidance, supervision;
    }

    fn take_changes(&mut self, next: Self, _: &Nullspace, _: &Nullspace) -> Result<()> {
        self.regularization = next.regularization;
        super::guarding::take(self, &next);
        Ok(())
    }
}
