//! The description of paper S4's adaptive force tracking ([`AdaptiveForceTracking`]).

use super::parts::{FrameRef, Gain};
use super::Described;
use crate::control::{AdaptiveForceParams, AdaptiveForceTracking};
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn half() -> f64 {
    0.5
}

fn rotational_stiffness() -> Gain {
    Gain::Scalar(100.0)
}

fn rotational_damping() -> Gain {
    Gain::Scalar(10.0)
}

fn x_only() -> [bool; 3] {
    [true, false, false]
}

super::guarding::guard_fields! {
/// Paper S4's adaptive force tracking (eqs. 4–6) over a Cartesian impedance: the set-point
/// of the force-tracking axes moves so that the measured force follows the reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Adaptive {
    /// Translational impedance stiffness `K_r` \[N/m\] (> 0): one number or (3,).
    pub stiffness: Gain,
    /// Apparent mass `M_r` \[kg\] (> 0): one number or (3,).
    pub mass: Gain,
    /// Deformation gain `α` \[m/(N²·s)\] (S4's 0.1 is in the paper's units, see
    /// EXPERIMENTS.md).
    pub alpha: f64,
    /// Target additional damping `h₀` (S4: 0.25).
    pub h0: f64,
    /// Reference-filter bandwidth `ω_f` \[rad/s\] (S4: 3.14, 6.28, 12.56).
    pub omega_f: f64,
    /// Impedance damping ratio `h_r`, `D_r = 2 h_r √(K_r M_r)`; default 0.5 (S4's).
    #[serde(default = "half")]
    pub damping_ratio: f64,
    /// Stiffness of the held orientation \[N·m/rad\]: one number or (3,); default 100.
    #[serde(default = "rotational_stiffness")]
    pub rotational_stiffness: Gain,
    /// Damping of the held orientation \[N·m·s/rad\]: one number or (3,); default 10.
    #[serde(default = "rotational_damping")]
    pub rotational_damping: Gain,
    /// Which translational axes (world x, y, z) track force; the others hold the pose;
    /// default x only.
    #[serde(default = "x_only")]
    pub force_axes: [bool; 3],
    /// `|f^d|` below which eqs. 4–5 are guarded \[N\]; default 0.5.
    #[serde(default = "half")]
    pub min_force: f64,
    /// Joint damping of the inner impedance \[N·m·s/rad\]; default 0.
    #[serde(default)]
    pub joint_damping: f64,
    /// The controlled frame (index or name); default: the model's end effector.
    #[serde(default)]
    pub frame: Option<FrameRef>,
}
}

impl Adaptive {
    /// The core's parameter block.
    ///
    /// # Errors
    /// [`crate::Error::DimensionMismatch`] for a gain that is not a number or (3,).
    pub fn force_params(&self) -> Result<AdaptiveForceParams> {
        use crate::valid::{check_divisors, check_gains};
        for (what, x) in [
            ("alpha", self.alpha),
            ("h0", self.h0),
            ("damping_ratio", self.damping_ratio),
            ("joint_damping", self.joint_damping),
        ] {
            check_gains(what, [x].iter())?;
        }
        check_divisors("omega_f", [self.omega_f].iter())?;
        check_divisors("min_force", [self.min_force].iter())?;
        check_divisors(
            "stiffness",
            self.stiffness.diagonal::<3>("stiffness")?.iter(),
        )?;
        check_divisors("mass", self.mass.diagonal::<3>("mass")?.iter())?;
        let rotational = |g: &Gain, what| g.diagonal::<3>(what);
        check_gains(
            "rotational_stiffness",
            rotational(&self.rotational_stiffness, "rotational_stiffness")?.iter(),
        )?;
        check_gains(
            "rotational_damping",
            rotational(&self.rotational_damping, "rotational_damping")?.iter(),
        )?;
        Ok(AdaptiveForceParams {
            alpha: self.alpha,
            h0: self.h0,
            omega_f: self.omega_f,
            stiffness: self.stiffness.diagonal::<3>("stiffness")?,
            mass: self.mass.diagonal::<3>("mass")?,
            damping_ratio: self.damping_ratio,
            rotational_stiffness: self
                .rotational_stiffness
                .diagonal::<3>("rotational_stiffness")?,
            rotational_damping: self
                .rotational_damping
                .diagonal::<3>("rotational_damping")?,
            force_axes: self.force_axes,
            min_force: self.min_force,
            joint_damping: self.joint_damping,
        })
    }
}

impl Described for AdaptiveForceTracking {
    super::law_header!(Adaptive, "adaptive");

    fn from_params(model: &Model, p: &Adaptive) -> Result<Self> {
        let frame = FrameRef::resolve(p.frame.as_ref(), model)?;
        let mut law = AdaptiveForceTracking::new(model, frame, p.force_params()?)?;
        super::guarding::build(&mut law, model, p)?;
        Ok(law)
    }

    fn params(&self) -> Adaptive {
        let (limits, friction, limit_avoidance, supervision) = super::guarding::describe(self);
        let f = self.force_params();
        let v = |x: &nalgebra::Vector3<f64>| Gain::of_slice(x.as_slice());
        Adaptive {
            stiffness: v(&f.stiffness),
            mass: v(&f.mass),
            alpha: f.alpha,
            h0: f.h0,
            omega_f: f.omega_f,
            damping_ratio: f.damping_ratio,
            rotational_stiffness: v(&f.rotational_stiffness),
            rotational_damping: v(&f.rotational_damping),
            force_axes: f.force_axes,
            min_force: f.min_force,
            joint_damping: f.joint_damping,
            frame: Some(FrameRef::Index(self.frame().0)),
            limits,
            friction,
            limit_avoidance,
            supervision,
        }
    }

    super::run_time_fields! {
        Adaptive;
        fixed: stiffness, mass, alpha, h0, omega_f, damping_ratio, rotational_stiffness,
            rotational_damping, force_axes, min_force, joint_damping, frame;
        run_time: limits, friction, limit_avoidance, supervision;
    }

    fn take_changes(&mut self, next: Self, _: &Adaptive, _: &Adaptive) -> Result<()> {
        super::guarding::take(self, &next);
        Ok(())
    }
}
