//! Null-space posture control for redundant arms with the dynamically consistent projector
//! (Khatib 1987): `τ = (I − Jᵀ J̄ᵀ) τ₀`, `J̄ = M⁻¹ Jᵀ Λ`, `Λ = (J M⁻¹ Jᵀ)⁻¹`,
//! `τ₀ = K_n (q_n − q) + D_n (q̇_n − q̇) + k_m ∇_q w(q)`, the last a manipulability task
//! climbing Yoshikawa's `w = √det(J Jᵀ)` ([`manipulability`](crate::manipulability); gain
//! `k_m`, 0 by default) away from singularities. The projected torque produces no task-space
//! acceleration (`J M⁻¹ τ = 0`, tested), so it can be added to any task-space law.
//!
//! It is a [`ControlLaw`] like the others: its reference is the posture ([`JointReference`]),
//! and it goes through the same guard. Being an add-on, it falls back to `−D_n q̇` (no
//! gravity) on non-finite inputs, and its default limits are the model's effort limits.

use super::guard::{Fallback, Guard};
use super::law::{guarded_law, Guarded, JointReference, Step};
use super::{RobotState, SafetyLimits, TorqueParts};
use crate::algo::crba_into_data;
use crate::algo::linalg::{cholesky, solve_lower, solve_upper_transposed, Chol6};
use crate::error::{check_len, Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::{Jacobian, JointMatrix, JointVector, Matrix6, Vector6, MAX_NV};

/// Output of [`NullspacePosture`]'s update: `torque.stiffness` is the projected spring,
/// `torque.damping` the projected damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullspaceOutput {
    /// Torque and its parts.
    pub torque: TorqueParts,
    /// The posture torque before projection, `τ₀`.
    pub raw: JointVector,
    /// The manipulability `w = √det(J Jᵀ)` at `q` (computed only with a manipulability task;
    /// 0 otherwise).
    pub manipulability: f64,
}

/// Joint-space posture spring–damper projected into the null space of a task frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullspacePosture {
    frame: FrameId,
    nv: usize,
    stiffness: JointVector,
    damping: JointVector,
    /// Regularisation `λ²` added to `J M⁻¹ Jᵀ` near singularities.
    pub regularization: f64,
    /// The manipulability task's gain `k_m` \[N·m\] per unit of `w` (0: none).
    manipulability_gain: f64,
    guard: Guard,
}

/// The projector `I − Jᵀ Λ J M⁻¹` at one configuration, factorised once.
struct Projector {
    nv: usize,
    jac: Jacobian,
    chol: JointMatrix,
    lambda: Matrix6,
}

impl Projector {
    fn new(
        model: &Model,
        data: &mut Data,
        frame: FrameId,
        q: &[f64],
        regularization: f64,
    ) -> Result<Self> {
        let nv = model.nv();
        let mut jac = Jacobian::zeros();
        crate::algo::world_jacobian(model, data, q, frame, &mut jac)?;
        crba_into_data(model, data, q)?;
        let mut chol = JointMatrix::zeros();
        cholesky("mass matrix", &data.mass, nv, &mut chol)?;
        let mut p = Projector {
            nv,
            jac,
            chol,
            lambda: Matrix6::zeros(),
        };
        // M⁻¹ Jᵀ column by column, then Λ = (J M⁻¹ Jᵀ + λ² I)⁻¹.
        let mut minv_jt = [[0.0; MAX_NV]; 6];
        for (r, col) in minv_jt.iter_mut().enumerate() {
            for c in 0..nv {
                col[c] = p.jac[(r, c)];
            }
            p.solve(&mut col[..nv]);
        }
        let mut a = Matrix6::identity() * regularization;
        for r in 0..6 {
            for c in 0..6 {
                a[(r, c)] += (0..nv).map(|k| p.jac[(r, k)] * minv_jt[c][k]).sum::<f64>();
            }
        }
        p.lambda = Chol6::new(&a)
            .ok_or(Error::Singular {
                what: "J M⁻¹ Jᵀ"
            })?
            .inverse();
        Ok(p)
    }

    fn solve(&self, b: &mut [f64]) {
        solve_lower(&self.chol, self.nv, b);
        solve_upper_transposed(&self.chol, self.nv, b);
    }

    fn apply(&self, tau0: &JointVector) -> JointVector {
        let nv = self.nv;
        let mut y = [0.0; MAX_NV];
        y[..nv].copy_from_slice(&tau0.as_slice()[..nv]);
        self.solve(&mut y[..nv]);
        let jy = Vector6::from_fn(|r, _| (0..nv).map(|k| self.jac[(r, k)] * y[k]).sum());
        let w = self.lambda * jy;
        let mut tau = *tau0;
        for i in 0..nv {
            tau[i] -= self.jac.column(i).dot(&w);
        }
        tau
    }
}

impl NullspacePosture {
    /// Stiffness `K_n` [N·m/rad] and damping `D_n` [N·m·s/rad] per joint, projected into the
    /// null space of `frame`; the model's effort limits.
    ///
    /// # Errors
    /// Dimension errors, negative or non-finite gains, unknown frame.
    pub fn new(model: &Model, frame: FrameId, stiffness: &[f64], damping: &[f64]) -> Result<Self> {
        model.frame(frame)?;
        let nv = model.nv();
        check_len("stiffness", stiffness, nv)?;
        check_len("damping", damping, nv)?;
        crate::valid::check_gains("posture gains", stiffness.iter().chain(damping))?;
        let v = |s: &[f64]| {
            let mut x = JointVector::zeros();
            x.as_mut_slice()[..nv].copy_from_slice(s);
            x
        };
        Ok(NullspacePosture {
            frame,
            nv,
            stiffness: v(stiffness),
            damping: v(damping),
            regularization: 1e-8,
            manipulability_gain: 0.0,
            guard: Guard::new(SafetyLimits::from_model(model)),
        })
    }

    /// Add the manipulability task `k_m ∇_q w(q)` to the posture torque before its projection
    /// (`gain` \[N·m per unit of `w`\], ≥ 0; 0: none). It climbs `w` in the task's null space,
    /// away from the singularities where the task loses a direction; `w` mixes metres and
    /// radians (the linear and angular rows of `J`), so the gain is set for the arm at hand.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite gain.
    pub fn with_manipulability(mut self, gain: f64) -> Result<Self> {
        crate::valid::check_gains("manipulability_gain", [gain].iter())?;
        self.manipulability_gain = gain;
        Ok(self)
    }

    /// `k_m` \[N·m per unit of `w`\] (0: no manipulability task).
    #[must_use]
    pub fn manipulability_gain(&self) -> f64 {
        self.manipulability_gain
    }

    /// The controlled frame.
    #[must_use]
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// `K_n` [N·m/rad], `nv` entries.
    #[must_use]
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness.as_slice()[..self.nv]
    }

    /// `D_n` [N·m·s/rad], `nv` entries.
    #[must_use]
    pub fn damping(&self) -> &[f64] {
        &self.damping.as_slice()[..self.nv]
    }

    /// `(I − Jᵀ Λ J M⁻¹) τ₀` for any `τ₀` at `q`.
    ///
    /// # Errors
    /// Dimension errors, non-finite `q` or `τ₀`, a singular mass matrix.
    pub fn project(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        tau0: &JointVector,
    ) -> Result<JointVector> {
        check_len("q", q, model.nv())?;
        crate::error::check_finite("q", q)?;
        crate::error::check_finite("tau0", &tau0.as_slice()[..model.nv()])?;
        Ok(Projector::new(model, data, self.frame, q, self.regularization)?.apply(tau0))
    }
}

impl NullspacePosture {
    /// Add the projected posture spring and damper towards `reference` (and the
    /// manipulability task, into the spring part) to `torque`'s stiffness and damping parts
    /// (no screen, no finish: the caller's law does both); returns the unprojected `τ₀` and
    /// the manipulability (0 without its task).
    pub(crate) fn add_projected(
        &self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        reference: &JointReference,
        torque: &mut TorqueParts,
    ) -> Result<(JointVector, f64)> {
        let nv = model.nv();
        let (mut spring, mut damper) = (JointVector::zeros(), JointVector::zeros());
        for i in 0..nv {
            spring[i] = self.stiffness[i] * (reference.q[i] - state.q[i]);
            damper[i] = self.damping[i] * (reference.qd[i] - state.qd[i]);
        }
        let mut w = 0.0;
        if self.manipulability_gain > 0.0 {
            let (m, grad) = crate::algo::manipulability(model, data, state.q, self.frame)?;
            w = m;
            spring += grad * self.manipulability_gain;
        }
        let projector = Projector::new(model, data, self.frame, state.q, self.regularization)?;
        torque.stiffness += projector.apply(&spring);
        torque.damping += projector.apply(&damper);
        Ok((spring + damper, w))
    }
}

impl Guarded for NullspacePosture {
    type Reference = JointReference;
    type Output = NullspaceOutput;

    /// An add-on falls back to `−D_n q̇`, no gravity.
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        (&mut self.guard, Fallback::per_joint(&self.damping, false))
    }

    fn guard_ref(&self) -> &Guard {
        &self.guard
    }

    fn rejected(&self, torque: TorqueParts) -> NullspaceOutput {
        NullspaceOutput {
            torque,
            raw: JointVector::zeros(),
            manipulability: 0.0,
        }
    }

    /// The projected posture torque towards the posture `q_n`, `q̇_n` of the reference.
    fn law(&mut self, step: Step<'_, '_, JointReference>, out: &mut NullspaceOutput) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        out.torque.clear(model.nv());
        (out.raw, out.manipulability) =
            self.add_projected(model, data, state, reference, &mut out.torque)?;
        let fallback = Fallback::per_joint(&self.damping, false);
        self.guard
            .finish(model, data, state, fallback, &mut out.torque, dt);
        Ok(())
    }

    /// Forget the rate-limit history.
    fn reset_law(&mut self) {
        self.guard.reset();
    }
}

guarded_law!(
    NullspacePosture,
    JointReference,
    NullspaceOutput,
    "nullspace_posture"
);
