//! The description of paper S0's 1-DOF example law ([`OneDofImpedance`]).

use super::parts::Limits;
use super::{Described, Friction, LimitAvoidance};
use crate::control::OneDofImpedance;
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Paper S0's 1-DOF example: `F_c = K_c (x_d − x_m) − D_c ẋ_m` on joint 0 (no gravity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OneDof {
    /// Stiffness `K_c` \[N/m\].
    pub k_c: f64,
    /// Damping `D_c` \[N·s/m\].
    pub d_c: f64,
    /// Safety limits; default: none (S0's example has none).
    #[serde(default)]
    pub limits: Option<Limits>,
    /// Joint friction compensation (an object; `{}`: the URDF's friction); default none.
    #[serde(default)]
    pub friction: Option<Friction>,
    /// Joint-limit avoidance (an object; `{}`: the defaults); default none.
    #[serde(default)]
    pub limit_avoidance: Option<LimitAvoidance>,
}

impl Described for OneDofImpedance {
    super::law_header!(OneDof, "one_dof");

    fn from_params(model: &Model, p: &OneDof) -> Result<Self> {
        crate::valid::check_gains("k_c", [p.k_c].iter())?;
        crate::valid::check_gains("d_c", [p.d_c].iter())?;
        let mut law = OneDofImpedance::new(p.k_c, p.d_c)?;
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

    fn params(&self) -> OneDof {
        let limits = self.limits();
        let unlimited = crate::control::SafetyLimits::unlimited(limits.nv());
        OneDof {
            k_c: self.k_c,
            d_c: self.d_c,
            limits: (*limits != unlimited).then(|| Limits::of(limits)),
            friction: self.friction().map(Friction::of),
            limit_avoidance: self.limit_avoidance().map(LimitAvoidance::of),
        }
    }

    super::run_time_fields! {
        OneDof;
        fixed: ;
        run_time: k_c, d_c, limits, friction, limit_avoidance;
    }

    fn take_changes(&mut self, next: Self, now: &OneDof, new: &OneDof) -> Result<()> {
        (self.k_c, self.d_c) = (next.k_c, next.d_c);
        if now.limit_avoidance != new.limit_avoidance {
            self.set_limit_avoidance(next.limit_avoidance().copied());
        }
        if now.friction != new.friction {
            self.set_friction(next.friction().copied());
        }
        if now.limits != new.limits {
            self.set_limits(*next.limits());
        }
        Ok(())
    }
}
