//! The description of paper S1's Hogan impedance ([`HoganImpedance`]).

use super::parts::{FrameRef, Gain, Tank};
use super::Described;
use crate::control::{HoganGains, HoganImpedance};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::valid::{check_divisors, check_gains};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn threshold() -> f64 {
    0.02
}

fn max_damping() -> f64 {
    0.05
}

fn nullspace_damping() -> f64 {
    1.0
}

super::guarding::guard_fields! {
/// Paper S1's Hogan impedance over inverse dynamics, closing `M_d ë + B_d ė + K_d e = f_d −
/// f_e` per axis (linear first, world axes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Hogan {
    /// Desired inertia `M_d` \[kg, kg·m²\] (> 0): one number or (6,), linear first.
    pub mass: Gain,
    /// Desired stiffness `K_d` \[N/m, N·m/rad\]: one number or (6,), linear first.
    pub stiffness: Gain,
    /// Desired damping `B_d` \[N·s/m, N·m·s/rad\]: one number or (6,); give it or
    /// `damping_ratio`, not both.
    #[serde(default)]
    pub damping: Option<Gain>,
    /// Damping ratio `ζ` on every axis, `B_d = 2 ζ √(M_d K_d)`; default 1 when `damping` is
    /// not given.
    #[serde(default)]
    pub damping_ratio: Option<f64>,
    /// Refuse gains whose sampled impedance is unstable at this time step \[s\]; default: no
    /// check.
    #[serde(default)]
    pub dt: Option<f64>,
    /// The controlled frame (index or name); default: the model's end effector.
    #[serde(default)]
    pub frame: Option<FrameRef>,
    /// Damped pseudo-inverse: the smallest singular value of J below which damping starts
    /// \[m or rad\]; default 0.02.
    #[serde(default = "threshold")]
    pub inverse_threshold: f64,
    /// Damped pseudo-inverse: the largest damping `λ` \[m or rad\]; default 0.05.
    #[serde(default = "max_damping")]
    pub inverse_max_damping: f64,
    /// Joint damping of a redundant arm's null space \[N·m·s/rad\]; default 1.
    #[serde(default = "nullspace_damping")]
    pub nullspace_damping: f64,
    /// An energy tank that pays for the desired-force feed-forward and stiffness increases;
    /// default none.
    #[serde(default)]
    pub tank: Option<Tank>,
    /// Time constant \[s\] of the first-order approach to a stiffness set at run time (no
    /// torque step); 0 (the default): at the next step.
    #[serde(default)]
    pub stiffness_time_constant: f64,
    /// Keep each axis' damping ratio when the stiffness changes at run time (`B = 2ζ√(M K)`);
    /// default off (the damping stays).
    #[serde(default)]
    pub keep_damping_ratio: bool,
}
}

impl Hogan {
    /// Inertia `mass` and stiffness `stiffness`, critically damped, everything else at its
    /// default.
    #[must_use]
    pub fn new(mass: impl Into<Gain>, stiffness: impl Into<Gain>) -> Self {
        Hogan {
            mass: mass.into(),
            stiffness: stiffness.into(),
            damping: None,
            damping_ratio: None,
            dt: None,
            frame: None,
            inverse_threshold: threshold(),
            inverse_max_damping: max_damping(),
            nullspace_damping: nullspace_damping(),
            tank: None,
            stiffness_time_constant: 0.0,
            keep_damping_ratio: false,
            limits: None,
            friction: None,
            limit_avoidance: None,
            supervision: None,
        }
    }

    /// The gains.
    ///
    /// # Errors
    /// As [`HoganGains::new`]; [`Error::InvalidParameter`] for both `damping` and
    /// `damping_ratio`.
    pub fn gains(&self) -> Result<HoganGains> {
        let md = self.mass.diagonal::<6>("mass")?;
        let kd = self.stiffness.diagonal::<6>("stiffness")?;
        check_divisors("mass", md.iter())?;
        check_gains("stiffness", kd.iter())?;
        if let Some(d) = &self.damping {
            check_gains("damping", d.diagonal::<6>("damping")?.iter())?;
        }
        if let Some(z) = self.damping_ratio {
            check_gains("damping_ratio", [z].iter())?;
        }
        match (&self.damping, self.damping_ratio) {
            (Some(d), None) => HoganGains::new(md, d.diagonal::<6>("damping")?, kd),
            (None, z) => HoganGains::with_damping_ratio(md, kd, z.unwrap_or(1.0)),
            (Some(_), Some(_)) => Err(Error::InvalidParameter {
                what: "damping/damping_ratio",
                reason: "give `damping` or `damping_ratio`, not both",
            }),
        }
    }
}

impl Described for HoganImpedance {
    super::law_header!(Hogan, "hogan");

    fn from_params(model: &Model, p: &Hogan) -> Result<Self> {
        let gains = p.gains()?;
        check_gains("inverse_threshold", [p.inverse_threshold].iter())?;
        check_gains("inverse_max_damping", [p.inverse_max_damping].iter())?;
        check_gains("nullspace_damping", [p.nullspace_damping].iter())?;
        let frame = FrameRef::resolve(p.frame.as_ref(), model)?;
        let mut law = match p.dt {
            Some(dt) => HoganImpedance::new_checked(model, frame, gains, dt)?,
            None => HoganImpedance::new(model, frame, gains)?,
        }
        .with_inverse_damping(
            p.inverse_threshold,
            p.inverse_max_damping,
            p.nullspace_damping,
        )?;
        if let Some(t) = &p.tank {
            law = law.with_tank(t.build()?);
        }
        if p.stiffness_time_constant != 0.0 || p.keep_damping_ratio {
            law = law.with_stiffness_smoothing(p.stiffness_time_constant, p.keep_damping_ratio)?;
        }
        super::guarding::build(&mut law, model, p)?;
        Ok(law)
    }

    fn params(&self) -> Hogan {
        let (limits, friction, limit_avoidance, supervision) = super::guarding::describe(self);
        let g = self.gains();
        let (threshold, max_damping, nullspace_damping) = self.inverse_damping();
        Hogan {
            mass: Gain::of_slice(g.mass.as_slice()),
            stiffness: Gain::of_slice(self.target_stiffness().as_slice()),
            damping: Some(Gain::of_slice(g.damping.as_slice())),
            damping_ratio: None,
            dt: None,
            frame: Some(FrameRef::Index(self.frame().0)),
            inverse_threshold: threshold,
            inverse_max_damping: max_damping,
            nullspace_damping,
            tank: self.tank().map(Tank::of),
            stiffness_time_constant: self.stiffness_smoothing().0,
            keep_damping_ratio: self.stiffness_smoothing().1,
            limits,
            friction,
            limit_avoidance,
            supervision,
        }
    }

    super::run_time_fields! {
        Hogan;
        fixed: mass, damping, damping_ratio, dt, frame, inverse_threshold, inverse_max_damping,
            nullspace_damping, tank, stiffness_time_constant, keep_damping_ratio;
        run_time: stiffness, limits, friction, limit_avoidance, supervision;
    }

    fn take_changes(&mut self, next: Self, now: &Hogan, new: &Hogan) -> Result<()> {
        if now.stiffness != new.stiffness {
            self.set_stiffness(next.target_stiffness())?;
        }
        super::guarding::take(self, &next);
        Ok(())
    }
}
