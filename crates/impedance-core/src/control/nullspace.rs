//! Null-space posture control for redundant arms with the dynamically consistent projector
//! (Khatib 1987): `τ = (I − Jᵀ J̄ᵀ) τ₀`, `J̄ = M⁻¹ Jᵀ Λ`, `Λ = (J M⁻¹ Jᵀ)⁻¹`,
//! `τ₀ = K_n (q_n − q) − D_n q̇`. The projected torque produces no task-space acceleration
//! (`J M⁻¹ τ = 0`, tested), so it can be added to any task-space law.

use crate::algo::crba_into_data;
use crate::algo::linalg::{cholesky, solve_lower, solve_upper_transposed, Chol6};
use crate::error::{check_len, Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::{
    frame_jacobian, Jacobian, JointMatrix, JointVector, Matrix6, ReferenceFrame, Vector6, MAX_NV,
};

/// Output of [`NullspacePosture::update`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullspaceOutput {
    /// Number of meaningful entries.
    pub nv: usize,
    /// The projected torque `(I − Jᵀ J̄ᵀ) τ₀`.
    pub tau: JointVector,
    /// The posture torque before projection, `τ₀`.
    pub raw: JointVector,
}

/// Joint-space posture spring–damper projected into the null space of a task frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullspacePosture {
    frame: FrameId,
    /// Posture `q_n` \[rad\].
    pub posture: JointVector,
    /// `K_n` [N·m/rad].
    pub stiffness: JointVector,
    /// `D_n` [N·m·s/rad].
    pub damping: JointVector,
    /// Regularisation `λ²` added to `J M⁻¹ Jᵀ` near singularities.
    pub regularization: f64,
}

impl NullspacePosture {
    /// Posture `q_n`, stiffness and damping per joint.
    ///
    /// # Errors
    /// Dimension errors, negative gains, unknown frame.
    pub fn new(
        model: &Model,
        frame: FrameId,
        posture: &[f64],
        stiffness: &[f64],
        damping: &[f64],
    ) -> Result<Self> {
        model.frame(frame)?;
        let nv = model.nv();
        check_len("posture", posture, nv)?;
        check_len("stiffness", stiffness, nv)?;
        check_len("damping", damping, nv)?;
        if stiffness.iter().chain(damping).any(|g| !(*g >= 0.0))
            || !posture.iter().all(|x| x.is_finite())
        {
            return Err(Error::InvalidParameter {
                what: "posture gains",
                reason: "must be non-negative and finite",
            });
        }
        let v = |s: &[f64]| {
            let mut x = JointVector::zeros();
            x.as_mut_slice()[..nv].copy_from_slice(s);
            x
        };
        Ok(NullspacePosture {
            frame,
            posture: v(posture),
            stiffness: v(stiffness),
            damping: v(damping),
            regularization: 1e-8,
        })
    }

    /// The projected posture torque at `q`, `qd`.
    ///
    /// # Errors
    /// Dimension errors, a singular mass matrix.
    pub fn update(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
    ) -> Result<NullspaceOutput> {
        let nv = model.nv();
        check_len("q", q, nv)?;
        check_len("qd", qd, nv)?;
        crate::error::check_finite("qd", qd)?;
        let mut raw = JointVector::zeros();
        for i in 0..nv {
            raw[i] = self.stiffness[i] * (self.posture[i] - q[i]) - self.damping[i] * qd[i];
        }
        let tau = self.project(model, data, q, &raw)?;
        Ok(NullspaceOutput { nv, tau, raw })
    }

    /// `(I − Jᵀ Λ J M⁻¹) τ₀` for any `τ₀`.
    ///
    /// # Errors
    /// As [`update`](Self::update).
    pub fn project(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        tau0: &JointVector,
    ) -> Result<JointVector> {
        let nv = model.nv();
        let mut jac = Jacobian::zeros();
        frame_jacobian(
            model,
            data,
            q,
            self.frame,
            ReferenceFrame::WorldAligned,
            &mut jac,
        )?;
        crba_into_data(model, data, q)?;
        let mut l = JointMatrix::zeros();
        cholesky("mass matrix", &data.mass, nv, &mut l)?;
        let solve = |b: &mut [f64]| {
            solve_lower(&l, nv, b);
            solve_upper_transposed(&l, nv, b);
        };
        // y = M⁻¹ τ₀, and M⁻¹ Jᵀ column by column.
        let mut y = [0.0; MAX_NV];
        y[..nv].copy_from_slice(&tau0.as_slice()[..nv]);
        solve(&mut y[..nv]);
        let mut minv_jt = [[0.0; MAX_NV]; 6];
        for (r, col) in minv_jt.iter_mut().enumerate() {
            for c in 0..nv {
                col[c] = jac[(r, c)];
            }
            solve(&mut col[..nv]);
        }
        let mut a = Matrix6::identity() * self.regularization;
        for r in 0..6 {
            for c in 0..6 {
                a[(r, c)] += (0..nv).map(|k| jac[(r, k)] * minv_jt[c][k]).sum::<f64>();
            }
        }
        let lambda = Chol6::new(&a)
            .ok_or(Error::Singular {
                what: "J M⁻¹ Jᵀ"
            })?
            .inverse();
        let jy = Vector6::from_fn(|r, _| (0..nv).map(|k| jac[(r, k)] * y[k]).sum());
        let w = lambda * jy;
        let mut tau = *tau0;
        for i in 0..nv {
            tau[i] -= jac.column(i).dot(&w);
        }
        Ok(tau)
    }
}
