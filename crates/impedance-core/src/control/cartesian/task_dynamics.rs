//! The task dynamics S0 may add: the feed-forward of a streamed reference (its acceleration
//! through the task inertia) and the operational-space mode, where the spring and dampers
//! act through the arm's task inertia on a chosen apparent mass.
//!
//! Both use the tip's world-aligned Jacobian `J` (linear first), the mass matrix `M(q)`
//! (armature included), `J̇ q̇`, the Coriolis and centrifugal torques `c(q, q̇) = C(q, q̇) q̇`
//! and the regularised task inertia `Λ_ε = (J M⁻¹ Jᵀ + ε I)⁻¹`.

use super::CartesianImpedance;
use crate::algo::linalg::{cholesky, solve_lower, solve_upper_transposed, Chol6};
use crate::algo::{crba_into_data, inverse_task_inertia};
use crate::control::output::{RobotState, TorqueParts};
use crate::error::{Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::Twist;
use crate::Vector6;
use crate::{coriolis, frame_jacobian_dot_times_v, Jacobian, JointVector, ReferenceFrame};
use nalgebra::Vector3;

/// The default regularisation `ε` of the task inertia \[1/kg, 1/(kg·m²)\].
pub const DEFAULT_TASK_REGULARIZATION: f64 = 1e-3;

/// What S0 adds to its spring and dampers (none: paper S0 as printed).
///
/// * `Feedforward`: `τ += Jᵀ Λ_ε (a_D − J̇ q̇) + c(q, q̇) + D_n q̇_D`, with `a_D` the reference's
///   acceleration at the tip point and `q̇_D = J̄ V_D = M⁻¹ Jᵀ Λ_ε V_D` the joint velocity of
///   the reference's twist through the dynamically consistent inverse, so the joint damping
///   acts on `q̇ − q̇_D`, the motion relative to the reference (not on the motion itself: on
///   a moving target it would drag). With a perfect model and no joint damping the tip then
///   obeys `Λ_ε (ẍ − a_D) = W_K + W_D + W_ext` (in the limit `ε → 0`): the impedance acts on
///   the tracking error instead of dragging the tip behind a moving target. The reference's
///   twist enters the Cartesian damping `W_D = −D_c (V_T − V_D)` as without feed-forward.
/// * `OperationalSpace`: `τ = Jᵀ Λ_ε (M_d⁻¹ (W_K + W_D) + a_D − J̇ q̇) + c + g − D_n (q̇ − q̇_D)`
///   (Khatib's operational-space control; `W_K + W_D` plays `K e + D ė` with the law's spring and
///   Cartesian damping): with a perfect model every axis closes to
///   `M_d ë = W_K + W_D` — the six axes decoupled, each with the apparent mass `M_d` instead of
///   the arm's configuration-dependent `Λ(q)`. External forces still act through `Λ`.
///
/// `ε` regularises `Λ` near singularities (where `J M⁻¹ Jᵀ` loses rank, `Λ` would grow without
/// bound): it caps the task inertia at `1/ε` and changes it by a relative `ε/λ` where the
/// eigenvalue `λ` of `J M⁻¹ Jᵀ` is large (Gen3: `λ ≈ 0.2–0.5 /kg` in translation, so
/// `ε = 10⁻³` changes `Λ` by ≤ 0.5 %). A null-space posture acts in joint space as without
/// task dynamics. An energy tank books the spring's and dampers'
/// dissipation only; the shaped inertia of the operational-space mode is outside its
/// passivity guarantee.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TaskDynamics {
    /// Impedance with the reference's acceleration fed forward.
    Feedforward {
        /// `ε` \[1/kg, 1/(kg·m²)\], ≥ 0.
        regularization: f64,
    },
    /// Operational-space control.
    OperationalSpace {
        /// The apparent mass `M_d` per axis, linear first \[kg, kg·m²\], > 0.
        mass: Vector6,
        /// `ε` \[1/kg, 1/(kg·m²)\], ≥ 0.
        regularization: f64,
    },
}

impl TaskDynamics {
    /// The feed-forward with regularisation `ε` \[1/kg\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite `ε`.
    pub fn feedforward(regularization: f64) -> Result<Self> {
        crate::valid::check_gains("regularization", [regularization].iter())?;
        Ok(TaskDynamics::Feedforward { regularization })
    }

    /// The operational-space mode with apparent mass `M_d` (linear first) \[kg, kg·m²\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless every `M_d > 0` and `ε ≥ 0`, all finite.
    pub fn operational_space(mass: Vector6, regularization: f64) -> Result<Self> {
        crate::valid::check_divisors("osc_mass", mass.iter())?;
        crate::valid::check_gains("regularization", [regularization].iter())?;
        Ok(TaskDynamics::OperationalSpace {
            mass,
            regularization,
        })
    }

    /// `ε` \[1/kg, 1/(kg·m²)\].
    #[must_use]
    pub fn regularization(&self) -> f64 {
        match *self {
            TaskDynamics::Feedforward { regularization }
            | TaskDynamics::OperationalSpace { regularization, .. } => regularization,
        }
    }

    /// Add the task dynamics to `torque`, whose stiffness and damping parts hold
    /// `Jᵀ W_K` and `Jᵀ W_D − D_n q̇`: the feed-forward `Jᵀ Λ_ε (a − J̇ q̇) + c + D_n q̇_D`
    /// joins the feed-forward part; in the operational-space mode the stiffness and damping
    /// parts become `Jᵀ Λ_ε M_d⁻¹ W_K` and `Jᵀ Λ_ε M_d⁻¹ W_D − D_n q̇`. `v` and `a` are the
    /// desired twist and acceleration of the tip point (world axes, linear first).
    ///
    /// # Errors
    /// [`Error::Singular`] when `J M⁻¹ Jᵀ + ε I` is not positive definite or nearly singular
    /// (a Cholesky pivot below 10⁻⁷ of the largest: only with `ε ≈ 0` near a singularity) or
    /// `M` is singular; model errors.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn add(
        &self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        frame: FrameId,
        jac: &Jacobian,
        (v, a): (&Vector6, &Vector6),
        wrenches: (&Vector6, &Vector6),
        d_n: &JointVector,
        torque: &mut TorqueParts,
    ) -> Result<()> {
        let nv = model.nv();
        let (q, qd) = (state.q, state.qd);
        crba_into_data(model, data, q)?;
        cholesky("mass matrix", &data.mass, nv, &mut data.chol)?;
        let mut a_inv = inverse_task_inertia(data, jac, nv);
        for i in 0..6 {
            a_inv[(i, i)] += self.regularization();
        }
        // Nearly singular (a pivot below 10⁻⁷ of the largest, as `operational_space_inertia`
        // refuses): only at ε ≈ 0 near a singularity, where Λ — and the torque — would be
        // the rounding error's (10¹⁶ N·m on the stretched Gen3 at ε = 0).
        let lambda = Chol6::new(&a_inv)
            .filter(|c| c.min_diagonal() > 1e-7 * c.max_diagonal())
            .ok_or(Error::Singular {
                what: "J M⁻¹ Jᵀ + ε I",
            })?;
        let jdqd =
            frame_jacobian_dot_times_v(model, data, q, qd, frame, ReferenceFrame::WorldAligned)?;
        let f_ff = lambda.solve(&(a - jdqd));
        // q̇_D = M⁻¹ Jᵀ Λ_ε V_D, through the factor of M.
        let lv = lambda.solve(v);
        let mut qd_d = [0.0; crate::MAX_NV];
        for (i, x) in qd_d.iter_mut().enumerate().take(nv) {
            *x = jac.column(i).dot(&lv);
        }
        solve_lower(&data.chol, nv, &mut qd_d[..nv]);
        solve_upper_transposed(&data.chol, nv, &mut qd_d[..nv]);
        let c = coriolis(model, data, q, qd)?;
        for i in 0..nv {
            torque.feedforward[i] += jac.column(i).dot(&f_ff) + c[i] + d_n[i] * qd_d[i];
        }
        if let TaskDynamics::OperationalSpace { mass, .. } = self {
            let (w_k, w_d) = wrenches;
            let f_k = lambda.solve(&w_k.component_div(mass));
            let f_d = lambda.solve(&w_d.component_div(mass));
            for i in 0..nv {
                let col = jac.column(i);
                torque.stiffness[i] = col.dot(&f_k);
                torque.damping[i] = col.dot(&f_d) - d_n[i] * qd[i];
            }
        }
        crate::error::check_result("task dynamics", &torque.feedforward.as_slice()[..nv])
    }
}

/// The desired twist and acceleration of the tip point `p_T` as a point of the desired frame
/// D (world axes, linear first): `[v_D + ω × r; ω]` and `[a_D + α × r + ω × (ω × r); α]`,
/// `r = p_T − p_D`.
pub(super) fn tip_motion(
    twist: &Twist,
    acceleration: &Twist,
    r: &Vector3<f64>,
) -> (Vector6, Vector6) {
    let w = twist.angular;
    let v = twist.linear + w.cross(r);
    let a = acceleration.linear + acceleration.angular.cross(r) + w.cross(&w.cross(r));
    let al = acceleration.angular;
    (
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z),
        Vector6::new(a.x, a.y, a.z, al.x, al.y, al.z),
    )
}

impl CartesianImpedance {
    /// Add task dynamics (the feed-forward of a streamed reference, or the operational-space
    /// mode; see [`TaskDynamics`]); `None` (the default) is paper S0 as printed.
    #[must_use]
    pub fn with_task_dynamics(mut self, task: Option<TaskDynamics>) -> Self {
        self.task = task;
        self
    }

    /// The task dynamics, if any.
    #[must_use]
    pub fn task_dynamics(&self) -> Option<&TaskDynamics> {
        self.task.as_ref()
    }
}
