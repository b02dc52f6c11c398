//! Paper S4: adaptive force tracking on a compliant base (Roveda et al. 2019).
//!
//! Outer loop, per force-controlled translational axis `i` (eqs. 4–6):
//! * `f^f = LPF(f^d)`, first order with bandwidth `ω_f`;
//! * `G_pf,i = α ∫ (1 − |f_i| / |f^d_i|) |f^f_i| dt` (eq. 4);
//! * `G_h,i = h₀ f_i / f^d_i` (eq. 5), `G_D,i = 2 √(K_r,i M_r,i) G_h,i`;
//! * `x⁰_i = x_i + G_pf,i e_f,i − K_r,i⁻¹ G_D,i ẋ_i + K_r,i⁻¹ f^f_i`, `e_f = f^f − f` (eq. 6).
//!
//! Inner loop: a Cartesian impedance with `K_r` and `D_r = 2 h_r √(K_r M_r)` pulling the tip to
//! `x⁰` (rotation and the other axes held). `f` is the force the tip exerts on the environment
//! (S4's Assumption 2: `f_r = −f_e = −f`), so `f^d = −15 N` pushes towards −x.
//!
//! Guards: eqs. 4–5 divide by `f^d`; where `|f^d_i|` is below `min_force` the gain `G_pf,i` is
//! held (no adaptation) and `G_h,i = h₀` (full added damping). `G_pf` is kept ≥ 0 (projection:
//! a negative gain would reverse the force correction).

use super::cartesian::{
    CartesianImpedance, CartesianImpedanceGains, CartesianOutput, PoseReference,
};
use super::filter::FirstOrderFilter;
use super::guard::{Fallback, Guard};
use super::law::{guarded_law, ControlLaw, Guarded, Screen, Step};
use super::output::RobotState;
use crate::control::TorqueParts;
use crate::error::{Error, Result};
use crate::model::{FrameId, Model};
use crate::spatial::{pose_from_parts, rotation_matrix};
use crate::spring::SpatialSpring;
use crate::valid::check_dt;
use crate::Data;
use crate::{frame_placement, math, Jacobian, Matrix6};
use nalgebra::{Isometry3, Vector3};

/// Parameters of [`AdaptiveForceTracking`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveForceParams {
    /// Deformation gain `α` [m/(N²·s)] (S4: 0.1, in the paper's units).
    pub alpha: f64,
    /// Target additional damping `h₀` (S4: 0.25).
    pub h0: f64,
    /// Reference-filter bandwidth `ω_f` [rad/s] (S4: 3.14, 6.28, 12.56).
    pub omega_f: f64,
    /// Translational impedance stiffness `K_r` [N/m].
    pub stiffness: Vector3<f64>,
    /// Apparent mass `M_r` \[kg\] (identified from the FRF, or Λ of the model).
    pub mass: Vector3<f64>,
    /// Impedance damping ratio `h_r` (S4: 0.5): `D_r = 2 h_r √(K_r M_r)`.
    pub damping_ratio: f64,
    /// Rotational stiffness [N·m/rad] and damping [N·m·s/rad] of the held orientation.
    pub rotational_stiffness: Vector3<f64>,
    /// See `rotational_stiffness`.
    pub rotational_damping: Vector3<f64>,
    /// Which translational axes track force (the others hold their position).
    pub force_axes: [bool; 3],
    /// `|f^d|` below which eqs. 4–5 are guarded \[N\].
    pub min_force: f64,
    /// Joint damping of the inner impedance [N·m·s/rad].
    pub joint_damping: f64,
}

impl AdaptiveForceParams {
    fn check(&self) -> Result<()> {
        use crate::valid::{check_divisors, check_gains};
        let what = "adaptive force tracking: α, h₀, ζ, joint damping, K_r and D_r of rotation";
        check_gains(
            what,
            [self.alpha, self.h0, self.damping_ratio, self.joint_damping]
                .iter()
                .chain(self.rotational_stiffness.iter())
                .chain(self.rotational_damping.iter()),
        )?;
        check_divisors(
            "adaptive force tracking: ω_f, min_force, K_r, M_r",
            [self.omega_f, self.min_force]
                .iter()
                .chain(self.stiffness.iter())
                .chain(self.mass.iter()),
        )
    }
}

/// The adaptive terms of one step (eqs. 4–6), per translational axis (world axes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdaptiveTerms {
    /// `f^d` \[N\].
    pub f_desired: Vector3<f64>,
    /// `f^f` \[N\].
    pub f_filtered: Vector3<f64>,
    /// `f` \[N\].
    pub f_measured: Vector3<f64>,
    /// `e_f = f^f − f` \[N\].
    pub e_f: Vector3<f64>,
    /// `G_pf` [m/N].
    pub g_pf: Vector3<f64>,
    /// `G_h`.
    pub g_h: Vector3<f64>,
    /// `G_D` [N·s/m].
    pub g_d: Vector3<f64>,
    /// `x⁰` \[m\].
    pub setpoint: Vector3<f64>,
}

/// Output of [`AdaptiveForceTracking::update`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveForceOutput {
    /// The adaptive terms.
    pub terms: AdaptiveTerms,
    /// The inner impedance's output, whose `torque` is the law's torque and its parts.
    pub inner: CartesianOutput,
}

impl AdaptiveForceOutput {
    /// Torque and its parts (those of the inner impedance).
    #[must_use]
    pub fn torque(&self) -> &TorqueParts {
        &self.inner.torque
    }
}

/// Paper S4's adaptive interaction controller.
#[derive(Debug, Clone)]
pub struct AdaptiveForceTracking {
    params: AdaptiveForceParams,
    frame: FrameId,
    inner: CartesianImpedance,
    filter: FirstOrderFilter,
    g_pf: Vector3<f64>,
    hold: Option<Isometry3<f64>>,
    /// The last set-point pose and terms, for held steps ([`ForceReference::held`]).
    last: Option<(Isometry3<f64>, AdaptiveTerms)>,
    jac: Jacobian,
}

impl AdaptiveForceTracking {
    /// Controller of `frame` of `model`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad parameters, [`Error::InvalidIndex`] for the frame.
    pub fn new(model: &Model, frame: FrameId, params: AdaptiveForceParams) -> Result<Self> {
        params.check()?;
        let spring = SpatialSpring::diagonal(params.stiffness, params.rotational_stiffness)?;
        let d = Vector3::from_fn(|i, _| {
            2.0 * params.damping_ratio * math::sqrt(params.stiffness[i] * params.mass[i])
        });
        let mut dc = Matrix6::zeros();
        for i in 0..3 {
            dc[(i, i)] = d[i];
            dc[(i + 3, i + 3)] = params.rotational_damping[i];
        }
        let gains = CartesianImpedanceGains::new(
            spring,
            &[params.joint_damping; crate::MAX_NV][..model.nv()],
        )?
        .with_cartesian_damping(dc)?;
        let mut filter = FirstOrderFilter::from_bandwidth(3, params.omega_f)?;
        filter.reset_to(&[0.0; 3])?;
        Ok(AdaptiveForceTracking {
            params,
            frame,
            inner: CartesianImpedance::new(model, frame, gains)?,
            filter,
            g_pf: Vector3::zeros(),
            hold: None,
            last: None,
            jac: Jacobian::zeros(),
        })
    }

    /// The controlled frame.
    #[must_use]
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// Parameters (with the feature `params`, `Described::params` gives the whole
    /// description: these, the frame and the limits).
    #[must_use]
    pub fn force_params(&self) -> &AdaptiveForceParams {
        &self.params
    }

    /// Hold this pose on the axes that do not track force (default: the pose at the first update).
    ///
    /// # Errors
    /// A pose that is not valid ([`crate::valid::check_pose`]); the held pose is then unchanged.
    pub fn set_hold_pose(&mut self, pose: Isometry3<f64>) -> Result<()> {
        crate::valid::check_pose("hold pose", &pose)?;
        self.hold = Some(pose);
        Ok(())
    }

    /// Eqs. (4)–(6) alone: from the measured tip position `x` \[m\], velocity `xd` [m/s],
    /// force `f` \[N\] and reference force `f_d` \[N\] (world axes), the new set-point.
    ///
    /// A step that is refused leaves the adaptation (force filter, `G_pf`) unchanged.
    ///
    /// # Errors
    /// Bad `dt`, non-finite inputs, a reference force beyond [`crate::valid::MAX_REFERENCE`],
    /// [`Error::Overflow`] for a step whose numbers do not fit in `f64`.
    pub fn adapt(
        &mut self,
        x: &Vector3<f64>,
        xd: &Vector3<f64>,
        f: &Vector3<f64>,
        f_d: &Vector3<f64>,
        dt: f64,
    ) -> Result<AdaptiveTerms> {
        check_dt(dt)?;
        // One branch-free pass over the twelve numbers (a chained iterator is not always
        // inlined: a call per step).
        let inputs = [
            x.x, x.y, x.z, xd.x, xd.y, xd.z, f.x, f.y, f.z, f_d.x, f_d.y, f_d.z,
        ];
        if !crate::error::all_finite(&inputs) {
            return Err(Error::NonFinite {
                what: "adaptive force inputs",
            });
        }
        crate::valid::check_magnitude("reference force", f_d.as_slice())?;
        let p = &self.params;
        // Previewed and copied first: a step whose numbers overflow leaves the adaptation as
        // it was.
        let mut ff = [0.0; 3];
        self.filter.preview(f_d.as_slice(), dt, &mut ff)?;
        let mut g_pf = self.g_pf;
        let f_filtered = Vector3::new(ff[0], ff[1], ff[2]);
        let mut t = AdaptiveTerms {
            f_desired: *f_d,
            f_filtered,
            f_measured: *f,
            ..Default::default()
        };
        for i in 0..3 {
            let guarded = math::abs(f_d[i]) < p.min_force;
            if !guarded {
                g_pf[i] += p.alpha
                    * (1.0 - math::abs(f[i]) / math::abs(f_d[i]))
                    * math::abs(f_filtered[i])
                    * dt;
                g_pf[i] = g_pf[i].max(0.0);
            }
            t.g_h[i] = if guarded { p.h0 } else { p.h0 * f[i] / f_d[i] };
            t.g_d[i] = 2.0 * math::sqrt(p.stiffness[i] * p.mass[i]) * t.g_h[i];
            t.e_f[i] = f_filtered[i] - f[i];
            t.setpoint[i] = x[i] + g_pf[i] * t.e_f[i] - t.g_d[i] * xd[i] / p.stiffness[i]
                + f_filtered[i] / p.stiffness[i];
        }
        crate::error::check_result("adaptive force set-point", t.setpoint.as_slice())?;
        crate::error::check_result("adaptive force gains", g_pf.as_slice())?;
        self.filter.commit(&ff);
        self.g_pf = g_pf;
        t.g_pf = g_pf;
        Ok(t)
    }

    /// One step that adapts: eqs. 4–6 give the new set-point, the inner impedance pulls to it.
    #[inline]
    fn track(
        &mut self,
        step: Step<'_, '_, ForceReference>,
        out: &mut AdaptiveForceOutput,
    ) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        let f_d = &reference.force;
        let nv = model.nv();
        let x_wt = frame_placement(model, data, state.q, self.frame)?;
        let hold = *self.hold.get_or_insert(x_wt);
        crate::algo::world_jacobian(model, data, state.q, self.frame, &mut self.jac)?;
        let mut xd = Vector3::zeros();
        for c in 0..nv {
            xd += self.jac.fixed_view::<3, 1>(0, c) * state.qd[c];
        }
        let terms = self.adapt(&x_wt.translation.vector, &xd, &state.wrench.force, f_d, dt)?;
        let mut p = hold.translation.vector;
        for i in 0..3 {
            if self.params.force_axes[i] {
                p[i] = terms.setpoint[i];
            }
        }
        let setpoint = pose_from_parts(&rotation_matrix(&hold), &p);
        self.last = Some((setpoint, terms));
        self.inner_towards(model, data, state, setpoint, dt, true, out)?;
        out.terms = terms;
        Ok(())
    }

    /// The inner impedance's step towards `setpoint`, reusing this step's Jacobian if
    /// `jacobian_is_current` (it was computed at `state.q`).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn inner_towards(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        setpoint: Isometry3<f64>,
        dt: f64,
        jacobian_is_current: bool,
        out: &mut AdaptiveForceOutput,
    ) -> Result<()> {
        let reference = PoseReference::from(setpoint);
        let step = Step {
            model,
            data,
            state,
            reference: &reference,
            dt,
        };
        let given = jacobian_is_current.then_some(&self.jac);
        self.inner.law_with(step, given, &mut out.inner)
    }

    /// One step of the inner impedance towards the last set-point, without adapting.
    #[inline]
    fn held(
        &mut self,
        step: Step<'_, '_, ForceReference>,
        out: &mut AdaptiveForceOutput,
    ) -> Result<()> {
        let (model, data, state, _, dt) = step.parts();
        let (setpoint, terms) = match self.last {
            Some(l) => l,
            None => {
                let x_wt = frame_placement(model, data, state.q, self.frame)?;
                let hold = *self.hold.get_or_insert(x_wt);
                (
                    hold,
                    AdaptiveTerms {
                        setpoint: hold.translation.vector,
                        ..AdaptiveTerms::default()
                    },
                )
            }
        };
        self.inner_towards(model, data, state, setpoint, dt, false, out)?;
        out.terms = terms;
        Ok(())
    }
}

/// The reference of [`AdaptiveForceTracking`]: the force the tip should exert on the
/// environment (world axes) \[N\], or a held step.
///
/// A held step (`hold = true`) runs the inner impedance towards the last set-point without
/// adapting (`G_pf`, the filter and the set-point stay; `force` is not read): for an inner loop
/// faster than the outer set-point updates, as on a robot whose own impedance controller
/// receives set-points at a lower rate. Before the first adapting step the set-point is the
/// current tip pose; a held step returns the terms of the last adapting step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ForceReference {
    /// `f^d` \[N\].
    pub force: Vector3<f64>,
    /// Hold the set-point (no adaptation) this step.
    pub hold: bool,
}

impl ForceReference {
    /// Track `force` \[N\].
    #[must_use]
    pub fn track(force: Vector3<f64>) -> Self {
        ForceReference { force, hold: false }
    }

    /// A held step.
    #[must_use]
    pub fn held() -> Self {
        ForceReference {
            force: Vector3::zeros(),
            hold: true,
        }
    }
}

impl From<Vector3<f64>> for ForceReference {
    fn from(force: Vector3<f64>) -> Self {
        Self::track(force)
    }
}

impl Screen for ForceReference {
    fn is_finite(&self) -> bool {
        self.hold || self.force.iter().all(|x| x.is_finite())
    }

    fn check_shape(&self) -> Result<()> {
        if self.hold {
            return Ok(());
        }
        crate::valid::check_magnitude("reference force", self.force.as_slice())
    }
}

impl Guarded for AdaptiveForceTracking {
    type Reference = ForceReference;
    type Output = AdaptiveForceOutput;

    /// The inner impedance's guard and fallback.
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        self.inner.guard()
    }

    fn guard_ref(&self) -> &Guard {
        self.inner.guard_ref()
    }

    fn rejected(&self, torque: TorqueParts) -> AdaptiveForceOutput {
        let inner = self.inner.rejected(torque);
        AdaptiveForceOutput {
            terms: AdaptiveTerms::default(),
            inner,
        }
    }

    /// `state.wrench.force` is the measured force the tip exerts on the environment.
    fn law(
        &mut self,
        step: Step<'_, '_, ForceReference>,
        out: &mut AdaptiveForceOutput,
    ) -> Result<()> {
        if step.reference.hold {
            self.held(step, out)
        } else {
            self.track(step, out)
        }
    }

    /// Restart: `G_pf = 0`, `f^f = 0`, hold pose taken again at the next update.
    fn reset_law(&mut self) {
        self.g_pf = Vector3::zeros();
        let _ = self.filter.reset_to(&[0.0; 3]);
        self.hold = None;
        self.last = None;
        self.inner.reset();
    }
}

guarded_law!(
    AdaptiveForceTracking,
    ForceReference,
    AdaptiveForceOutput,
    "adaptive_force_tracking"
);
