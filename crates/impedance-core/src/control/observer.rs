//! A contact observer without a wrist sensor: the generalized-momentum observer of De Luca
//! et al. (external joint torques from the commanded torque, `q`, `q̇` and the model) and the
//! wrench at a frame that explains them.
//!
//! With the momentum `p = M(q) q̇`, the dynamics `M q̈ + C q̇ + g = τ + τ_ext` give
//! `ṗ = τ + Cᵀ q̇ − g + τ_ext` (because `Ṁ = C + Cᵀ`). The residual
//!
//! `r(t) = K_O · (p(t) − p(0) − ∫₀ᵗ (τ + Cᵀ q̇ − g + r) ds)`
//!
//! then obeys `ṙ = K_O (τ_ext − r)`: a first-order estimate of `τ_ext` with time constant
//! `1/K_O` \[s\], using no acceleration. The integral is a sum over the control periods with
//! the torque commanded in the period before (`dt` explicit). Unmodelled friction, a wrong
//! payload or saturation the plant applies but the law does not know all appear in `r`.

use super::guard::joint_terms_mismatch;
use crate::algo::linalg::Chol6;
use crate::error::{check_len, Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::Wrench;
use crate::{frame_jacobian, generalized_momentum, gravity, Jacobian, JointVector, ReferenceFrame};
use crate::{Vector6, MAX_NV};

/// The generalized-momentum observer (module docs): its gain and its memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentumObserver {
    nv: usize,
    gain: f64,
    started: bool,
    /// `p(0)`.
    momentum0: JointVector,
    /// `∫ (τ + Cᵀ q̇ − g + r) ds`.
    integral: JointVector,
    /// `r`, the estimate of `τ_ext`.
    residual: JointVector,
}

impl MomentumObserver {
    /// An observer of `nv` joints with gain `K_O` \[1/s\] (the estimate's bandwidth; its time
    /// constant is `1/K_O`; keep `K_O·dt` well below 1).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a gain outside [`crate::valid::check_divisors`]' range,
    /// [`Error::CapacityExceeded`] for more than [`MAX_NV`] joints.
    pub fn new(nv: usize, gain: f64) -> Result<Self> {
        if nv > MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "joints",
                capacity: MAX_NV,
            });
        }
        crate::valid::check_divisors("gain", &[gain])?;
        Ok(MomentumObserver {
            nv,
            gain,
            started: false,
            momentum0: JointVector::zeros(),
            integral: JointVector::zeros(),
            residual: JointVector::zeros(),
        })
    }

    /// Number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The gain `K_O` \[1/s\].
    #[must_use]
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// Forget the memory: the next update starts the integral again (`r = 0`).
    pub fn reset(&mut self) {
        self.started = false;
        self.integral = JointVector::zeros();
        self.residual = JointVector::zeros();
    }

    /// The estimate of the external joint torques `τ_ext` \[N·m or N\] (`nv` entries; zero
    /// before the first update).
    #[must_use]
    pub fn external_torque(&self) -> &[f64] {
        &self.residual.as_slice()[..self.nv]
    }

    /// One period: `tau` is the joint torque the robot applied during the period that ends
    /// now \[N·m or N\] (what was commanded, without what the firmware adds when the model has
    /// no gravity), at the state `q`, `qd` of now; `dt` \[s\] is that period. The first call
    /// only records `p(0)`.
    ///
    /// # Errors
    /// Wrong lengths, non-finite inputs, a bad `dt` (the observer is then unchanged).
    pub fn update(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        dt: f64,
    ) -> Result<&[f64]> {
        let nv = self.nv;
        if model.nv() != nv {
            return Err(joint_terms_mismatch("observer", model.nv(), nv));
        }
        crate::valid::check_dt(dt)?;
        check_len("tau", tau, nv)?;
        crate::error::check_finite("tau", tau)?;
        // p = M q̇ and Cᵀ q̇ in one O(n) pass (no mass or Coriolis matrix), then g.
        let (p, ct_qd) = generalized_momentum(model, data, q, qd)?;
        let g = gravity(model, data, q)?;
        if !self.started {
            self.momentum0 = p;
            self.started = true;
            return Ok(self.external_torque());
        }
        for i in 0..nv {
            self.integral[i] += (tau[i] + ct_qd[i] - g[i] + self.residual[i]) * dt;
            self.residual[i] = self.gain * (p[i] - self.momentum0[i] - self.integral[i]);
        }
        Ok(self.external_torque())
    }
}

/// The wrench the robot's `frame` exerts on the environment (world axes, moment about the
/// frame's origin) [N, N·m] that best explains the external joint torques `tau_ext`:
/// `F = −(J Jᵀ + λ² I)⁻¹ J τ_ext`, with `J` the frame's world-aligned Jacobian and `λ`
/// (`damping`, ≥ 0, in J's units) regularising near a singularity. It is exact when the
/// whole external load acts at the frame and `J` has full row rank.
///
/// # Errors
/// Wrong lengths, a bad frame, [`Error::Singular`] when `J Jᵀ + λ² I` cannot be factored.
pub fn external_wrench(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    tau_ext: &[f64],
    damping: f64,
) -> Result<Wrench> {
    let nv = model.nv();
    check_len("tau_ext", tau_ext, nv)?;
    if !(damping >= 0.0 && damping.is_finite()) {
        return Err(Error::InvalidParameter {
            what: "damping",
            reason: "must be finite and non-negative",
        });
    }
    let mut jac = Jacobian::zeros();
    frame_jacobian(
        model,
        data,
        q,
        frame,
        ReferenceFrame::WorldAligned,
        &mut jac,
    )?;
    let mut a = super::dls::jjt(&jac, nv);
    let mut b = Vector6::zeros();
    for r in 0..6 {
        a[(r, r)] += damping * damping;
        b[r] = (0..nv).map(|k| jac[(r, k)] * tau_ext[k]).sum();
    }
    let chol = Chol6::new(&a).ok_or(Error::Singular {
        what: "J Jᵀ of the observer's frame",
    })?;
    let f = -chol.solve(&b);
    Ok(Wrench::from_vector6(&f))
}
