//! The description of paper S0's Cartesian impedance ([`CartesianImpedance`]).

use super::parts::{renamed, Axes, FrameRef, Gain, Tank};
use super::selection::SelectedAxes;
use super::wrist::SensorAdmittance;
use super::Described;
use crate::control::DEFAULT_TASK_REGULARIZATION;
use crate::control::{
    CartesianImpedance, CartesianImpedanceGains, NullspacePosture, PoseFilter, TaskDynamics,
};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spring::SpatialSpring;
use alloc::vec::Vec;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn zero() -> Gain {
    Gain::Scalar(0.0)
}

fn on() -> bool {
    true
}

fn regularization() -> f64 {
    DEFAULT_TASK_REGULARIZATION
}

/// How S0 maps its spring and dampers to torque ([`TaskDynamics`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TaskMode {
    /// `τ = Jᵀ (W_K + W_D) + …`: paper S0.
    #[default]
    Impedance,
    /// Operational-space control: `τ = Jᵀ Λ_ε (M_d⁻¹ (W_K + W_D) + a_D − J̇ q̇) + c + …`.
    Osc,
}

super::guarding::guard_fields! {
/// Paper S0's Cartesian impedance: `τ = Jᵀ W(X_DT) + g(q) − D_n q̇ (− Jᵀ D_c ΔV)`, the spatial
/// spring of `k_t`, `k_o`, `k_c` between the desired frame D and the tip T.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Cartesian {
    /// Translational stiffness `K_t` \[N/m\]: one number, a diagonal (3,) or a 3 × 3 matrix.
    pub k_t: Gain,
    /// Rotational stiffness `K_o` \[N·m/rad\]: one number, a diagonal (3,) or a 3 × 3 matrix.
    pub k_o: Gain,
    /// Coupling stiffness `K_c` \[N/rad\] (symmetric 3 × 3, diagonal or number); default 0.
    #[serde(default = "zero")]
    pub k_c: Gain,
    /// Joint damping `D_n` \[N·m·s/rad\]: one number for every joint or one per joint; default 0.
    #[serde(default = "zero")]
    pub joint_damping: Gain,
    /// Cartesian damping `D_c` on the tip twist relative to the desired twist \[N·s/m,
    /// N·m·s/rad\], linear first: a number, a diagonal (6,) or a 6 × 6 matrix; default none.
    #[serde(default)]
    pub cartesian_damping: Option<Gain>,
    /// The controlled frame (index or name); default: the model's end effector.
    #[serde(default)]
    pub frame: Option<FrameRef>,
    /// Add `g(q)` (off when the robot's firmware compensates gravity); default on.
    #[serde(default = "on")]
    pub gravity_compensation: bool,
    /// The axes the stiffness is given in (`"tip"`, `"base"` or a user frame); default tip.
    #[serde(default)]
    pub stiffness_frame: Option<Axes>,
    /// Time constant of the first-order set-point filter \[s\]; 0 (the default): no filter.
    #[serde(default)]
    pub setpoint_time_constant: f64,
    /// An energy tank that pays for stiffness increases; default none.
    #[serde(default)]
    pub tank: Option<Tank>,
    /// Time constant \[s\] of the first-order approach to a stiffness set at run time (no
    /// torque step); 0 (the default): at the next step.
    #[serde(default)]
    pub stiffness_time_constant: f64,
    /// Keep each axis' damping ratio when the stiffness changes at run time (the Cartesian
    /// damping scaled by `√(K/K⁰)` per axis); default off (the damping stays).
    #[serde(default)]
    pub keep_damping_ratio: bool,
    /// Null-space posture target `q_n` \[rad\], one per joint; default: no posture.
    #[serde(default)]
    pub posture: Option<Vec<f64>>,
    /// Null-space posture stiffness \[N·m/rad\] per joint (needs `posture`); default 0.
    #[serde(default)]
    pub posture_stiffness: Option<Gain>,
    /// Null-space posture damping \[N·m·s/rad\] per joint (needs `posture`); default 0.
    #[serde(default)]
    pub posture_damping: Option<Gain>,
    /// Gain `k_m` of the null-space manipulability task `k_m ∇_q √det(J Jᵀ)`, added to the
    /// posture torque before its projection \[N·m per unit of manipulability\] (needs
    /// `posture`, whose stiffness may be 0); default 0 (none).
    #[serde(default)]
    pub manipulability_gain: f64,
    /// `"impedance"` (paper S0, the default) or `"osc"`: operational-space control, the spring
    /// and dampers acting through the task inertia on the apparent mass `osc_mass`, every axis
    /// decoupled (it always feeds the reference's acceleration forward).
    #[serde(default)]
    pub mode: TaskMode,
    /// Feed the reference's acceleration forward through the task inertia, `Jᵀ Λ_ε (a_D −
    /// J̇ q̇) + c(q, q̇)`, for a streamed reference; default off.
    #[serde(default)]
    pub feedforward: bool,
    /// The apparent mass `M_d` of the `"osc"` mode \[kg, kg·m²\], linear first: a number or
    /// six (needed by, and only with, `"osc"`).
    #[serde(default)]
    pub osc_mass: Option<Gain>,
    /// `ε` added to `J M⁻¹ Jᵀ` before its inverse `Λ_ε` \[1/kg, 1/(kg·m²)\], ≥ 0: caps the task
    /// inertia near singularities (with `feedforward` or `"osc"`); default 10⁻³.
    #[serde(default = "regularization")]
    pub task_regularization: f64,
    /// Selected axes: each of six axes compliant, force-controlled (closed-loop force
    /// tracking of a setpoint in N) or free — hybrid force/motion; default none (every axis
    /// compliant).
    #[serde(default)]
    pub selection: Option<SelectedAxes>,
    /// An admittance from the measured wrench (through a wrist sensor's reading, its offset and
    /// tool weight removed): the reference displaced by a mass–damper–spring on SE(3), the
    /// spring above tracking it; default none.
    #[serde(default)]
    pub admittance: Option<SensorAdmittance>,
}
}

impl Cartesian {
    /// Stiffnesses `k_t` \[N/m\] and `k_o` \[N·m/rad\], everything else at its default.
    #[must_use]
    pub fn new(k_t: impl Into<Gain>, k_o: impl Into<Gain>) -> Self {
        Cartesian {
            k_t: k_t.into(),
            k_o: k_o.into(),
            k_c: zero(),
            joint_damping: zero(),
            cartesian_damping: None,
            frame: None,
            gravity_compensation: true,
            stiffness_frame: None,
            setpoint_time_constant: 0.0,
            tank: None,
            stiffness_time_constant: 0.0,
            keep_damping_ratio: false,
            posture: None,
            posture_stiffness: None,
            posture_damping: None,
            manipulability_gain: 0.0,
            mode: TaskMode::Impedance,
            feedforward: false,
            osc_mass: None,
            task_regularization: DEFAULT_TASK_REGULARIZATION,
            selection: None,
            admittance: None,
            limits: None,
            friction: None,
            limit_avoidance: None,
            supervision: None,
        }
    }

    /// The spring of `k_t`, `k_o` and `k_c`.
    ///
    /// # Errors
    /// As [`SpatialSpring::new`].
    pub fn spring(&self) -> Result<SpatialSpring> {
        SpatialSpring::new(
            self.k_t.square::<3>("k_t")?,
            self.k_o.square::<3>("k_o")?,
            self.k_c.square::<3>("k_c")?,
        )
        .map_err(|e| {
            // The assembled K fails only through the coupling (the blocks passed first).
            renamed(
                e,
                &[("K_t", "k_t"), ("K_o", "k_o"), ("K_c", "k_c"), ("K", "k_c")],
            )
        })
    }
}

impl Cartesian {
    /// The task dynamics of `mode`, `feedforward`, `osc_mass` and `task_regularization`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `osc_mass` without `"osc"` or `"osc"` without it, an
    /// `"osc"` with `feedforward` off (it always feeds forward), a `task_regularization`
    /// changed with neither, and bad values.
    pub fn task_dynamics(&self) -> Result<Option<TaskDynamics>> {
        let eps = self.task_regularization;
        let task = match (self.mode, &self.osc_mass) {
            (TaskMode::Osc, Some(m)) => {
                if !self.feedforward {
                    return Err(Error::InvalidParameter {
                        what: "feedforward",
                        reason:
                            "the \"osc\" mode always feeds the acceleration forward (leave it on)",
                    });
                }
                Some(TaskDynamics::operational_space(
                    m.diagonal::<6>("osc_mass")?,
                    eps,
                )?)
            }
            (TaskMode::Osc, None) => {
                return Err(Error::InvalidParameter {
                    what: "osc_mass",
                    reason: "the \"osc\" mode needs its apparent mass [kg, kg·m²]",
                })
            }
            (TaskMode::Impedance, Some(_)) => {
                return Err(Error::InvalidParameter {
                    what: "osc_mass",
                    reason: "only the \"osc\" mode has an apparent mass",
                })
            }
            (TaskMode::Impedance, None) if self.feedforward => {
                Some(TaskDynamics::feedforward(eps)?)
            }
            (TaskMode::Impedance, None) => None,
        };
        if task.is_none() && eps != DEFAULT_TASK_REGULARIZATION {
            return Err(Error::InvalidParameter {
                what: "task_regularization",
                reason: "has no effect without `feedforward` or the \"osc\" mode",
            });
        }
        Ok(task)
    }
}

impl Described for CartesianImpedance {
    super::law_header!(Cartesian, "cartesian");

    fn from_params(model: &Model, p: &Cartesian) -> Result<Self> {
        let nv = model.nv();
        let damping = p.joint_damping.per_joint("joint_damping", nv)?;
        let mut gains = CartesianImpedanceGains::new(p.spring()?, &damping.as_slice()[..nv])?;
        if let Some(d) = &p.cartesian_damping {
            gains = gains.with_cartesian_damping(d.square::<6>("cartesian_damping")?)?;
        }
        let frame = FrameRef::resolve(p.frame.as_ref(), model)?;
        let mut law = CartesianImpedance::new(model, frame, gains)?
            .with_gravity_compensation(p.gravity_compensation);
        if let Some(axes) = &p.stiffness_frame {
            law = law.with_stiffness_frame(axes.resolve()?);
        }
        if p.setpoint_time_constant != 0.0 {
            let filter = PoseFilter::new(p.setpoint_time_constant)
                .map_err(|e| e.named("setpoint_time_constant"))?;
            law = law.with_setpoint_filter(filter);
        }
        if let Some(t) = &p.tank {
            law = law.with_tank(t.build()?);
        }
        if p.stiffness_time_constant != 0.0 || p.keep_damping_ratio {
            law = law.with_stiffness_smoothing(p.stiffness_time_constant, p.keep_damping_ratio)?;
        }
        match &p.posture {
            Some(q_n) => {
                let per_joint =
                    |g: &Option<Gain>, what| g.as_ref().unwrap_or(&zero()).per_joint(what, nv);
                if q_n.len() != nv {
                    return Err(Error::DimensionMismatch {
                        what: "posture",
                        expected: nv,
                        found: q_n.len(),
                    });
                }
                crate::error::check_finite("posture", q_n)?;
                let k = per_joint(&p.posture_stiffness, "posture_stiffness")?;
                let d = per_joint(&p.posture_damping, "posture_damping")?;
                law = law
                    .with_posture(model, &k.as_slice()[..nv], &d.as_slice()[..nv], q_n)
                    .map_err(|e| match e {
                        Error::InvalidParameter {
                            what: "posture gains",
                            reason,
                        } => Error::InvalidParameter {
                            what: "posture_stiffness/posture_damping",
                            reason,
                        },
                        other => other,
                    })?;
            }
            None if p.posture_stiffness.is_some() || p.posture_damping.is_some() => {
                return Err(Error::InvalidParameter {
                    what: "posture_stiffness/posture_damping",
                    reason: "need a `posture`",
                })
            }
            None => {}
        }
        if p.manipulability_gain != 0.0 {
            law = law.with_manipulability(p.manipulability_gain)?;
        }
        law = law.with_task_dynamics(p.task_dynamics()?);
        law = law.with_selection(p.selection.as_ref().map(SelectedAxes::build).transpose()?);
        law = law.with_admittance(
            p.admittance
                .as_ref()
                .map(SensorAdmittance::build)
                .transpose()?,
        );
        super::guarding::build(&mut law, model, p)?;
        check_force_source(&law)?;
        Ok(law)
    }

    fn params(&self) -> Cartesian {
        let (limits, friction, limit_avoidance, supervision) = super::guarding::describe(self);
        let nv = self.limits().nv();
        let spring = self.target_spring();
        let gains = self.gains();
        let posture = self.posture_law();
        Cartesian {
            k_t: Gain::of_matrix(spring.translational()),
            k_o: Gain::of_matrix(spring.rotational()),
            k_c: Gain::of_matrix(spring.coupling()),
            joint_damping: Gain::of_slice(&gains.joint_damping.as_slice()[..nv]),
            cartesian_damping: (gains.cartesian_damping != crate::Matrix6::zeros())
                .then(|| Gain::of_matrix(&gains.cartesian_damping)),
            frame: Some(FrameRef::Index(self.frame().0)),
            gravity_compensation: self.gravity_compensation(),
            stiffness_frame: Some(Axes::of(self.stiffness_frame())),
            setpoint_time_constant: self
                .setpoint_filter()
                .map_or(0.0, PoseFilter::time_constant),
            tank: self.tank().map(Tank::of),
            stiffness_time_constant: self.stiffness_smoothing().0,
            keep_damping_ratio: self.stiffness_smoothing().1,
            posture: self.posture().map(<[f64]>::to_vec),
            posture_stiffness: posture.map(|l| Gain::of_slice(l.stiffness())),
            posture_damping: posture.map(|l| Gain::of_slice(l.damping())),
            manipulability_gain: posture.map_or(0.0, NullspacePosture::manipulability_gain),
            mode: match self.task_dynamics() {
                Some(TaskDynamics::OperationalSpace { .. }) => TaskMode::Osc,
                _ => TaskMode::Impedance,
            },
            feedforward: self.task_dynamics().is_some(),
            osc_mass: match self.task_dynamics() {
                Some(TaskDynamics::OperationalSpace { mass, .. }) => {
                    Some(Gain::of_slice(mass.as_slice()))
                }
                _ => None,
            },
            task_regularization: self
                .task_dynamics()
                .map_or(DEFAULT_TASK_REGULARIZATION, TaskDynamics::regularization),
            selection: self.selection().map(SelectedAxes::of),
            admittance: self.admittance().map(SensorAdmittance::of),
            limits,
            friction,
            limit_avoidance,
            supervision,
        }
    }

    super::run_time_fields! {
        Cartesian;
        fixed: frame, gravity_compensation, setpoint_time_constant, tank, posture_stiffness,
            posture_damping, stiffness_time_constant, keep_damping_ratio, manipulability_gain,
            mode, feedforward,
            osc_mass, task_regularization;
        run_time: k_t, k_o, k_c, joint_damping, cartesian_damping, stiffness_frame, posture,
            selection, admittance, limits, friction, limit_avoidance, supervision;
        // A posture can be moved, not added or removed.
        also: |now, new| (now.posture.is_some() != new.posture.is_some()).then_some("posture");
    }

    fn take_changes(&mut self, next: Self, now: &Cartesian, new: &Cartesian) -> Result<()> {
        if (&now.k_t, &now.k_o, &now.k_c) != (&new.k_t, &new.k_o, &new.k_c) {
            self.set_spring(*next.target_spring());
        }
        if (&now.joint_damping, &now.cartesian_damping)
            != (&new.joint_damping, &new.cartesian_damping)
        {
            let g = next.gains();
            self.set_damping(g.joint_damping, g.cartesian_damping)?;
        }
        if now.stiffness_frame != new.stiffness_frame {
            self.set_stiffness_frame(next.stiffness_frame(), 0.0)?;
        }
        if let (true, Some(q_n)) = (now.posture != new.posture, next.posture()) {
            self.set_posture(q_n)?;
        }
        if now.selection != new.selection {
            self.set_selection(next.selection().copied());
        }
        if now.admittance != new.admittance {
            self.set_admittance(next.admittance().copied());
        }
        super::guarding::take(self, &next);
        Ok(())
    }
}

/// A selection or an admittance reading the observer needs the supervision's observer, of the
/// law's frame.
fn check_force_source(law: &CartesianImpedance) -> Result<()> {
    use crate::control::ForceSource::Observer;
    let frame = law
        .supervision()
        .and_then(crate::control::Supervision::observer_setup)
        .map(|o| o.frame);
    for (what, source) in [
        (
            "selection.force_source",
            law.selection().map(crate::control::Selection::source),
        ),
        (
            "admittance.force_source",
            law.admittance()
                .map(crate::control::WristAdmittance::source),
        ),
    ] {
        if source != Some(Observer) {
            continue;
        }
        match frame {
            Some(f) if f == law.frame() => {}
            Some(_) => {
                return Err(Error::InvalidParameter {
                    what,
                    reason:
                        "the supervision's observer estimates another frame's wrench than the law's",
                })
            }
            None => {
                return Err(Error::InvalidParameter {
                    what,
                    reason: "\"observer\" needs a `supervision` with an `observer`",
                })
            }
        }
    }
    Ok(())
}
