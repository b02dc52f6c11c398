//! Second-order closed-loop inverse kinematics (paper S3 eq. 8, after Caccavale, Chiaverini &
//! Siciliano 1997): joint references `q_r, q̇_r` that track a task-space reference.

use super::dls::damped_pseudo_inverse;
use super::trajectory::TrajectoryPoint;
use crate::error::{check_len, Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::quaternion_error;
use crate::valid::check_dt;
use crate::{
    frame_jacobian_dot_times_v, frame_placement, Jacobian, JointVector, ReferenceFrame, Vector6,
};

/// CLIK gains: `k_Pp` [1/s²], `k_Po` [1/s²], `k_Vp` [1/s], `k_Vo` [1/s] (S3 uses 150, 50, 192,
/// 13.8), and the damping of the pseudo-inverse near singularities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClikGains {
    /// Position gain.
    pub k_pp: f64,
    /// Orientation gain.
    pub k_po: f64,
    /// Linear-velocity gain.
    pub k_vp: f64,
    /// Angular-velocity gain.
    pub k_vo: f64,
    /// Singular-value threshold below which the inverse is damped.
    pub threshold: f64,
    /// Largest damping.
    pub max_damping: f64,
}

impl ClikGains {
    /// S3's gains: `k_Pp = 150`, `k_Po = 50`, `k_Vp = 192`, `k_Vo = 13.8`.
    #[must_use]
    pub fn paper() -> Self {
        ClikGains {
            k_pp: 150.0,
            k_po: 50.0,
            k_vp: 192.0,
            k_vo: 13.8,
            threshold: 0.02,
            max_damping: 0.05,
        }
    }
}

/// The reference of one CLIK step: the pose, twist and acceleration of the end effector
/// (in the arm's base frame).
pub type ClikReference = TrajectoryPoint;

/// Second-order CLIK: `q̈_r = J⁻¹(q_r) ([p̈_r + k_Vp(ṗ_r − ṗ_c) + k_Pp(p_r − p_c);
/// ω̇_r + k_Vo(ω_r − ω_c) + k_Po ε_rc] − J̇ q̇_r)`, with Σ_c the frame given by the direct
/// kinematics of `q_r`, `ε_rc` the vector part of `Q_c⁻¹ ∗ Q_r` in base axes (eq. 9), then
/// `q̇_r += q̈_r dt`, `q_r += q̇_r dt`.
#[derive(Debug, Clone)]
pub struct Clik {
    gains: ClikGains,
    frame: FrameId,
    q: JointVector,
    qd: JointVector,
    qdd: JointVector,
    initialized: bool,
    jac: Jacobian,
}

impl Clik {
    /// CLIK for `frame` of `model`.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::InvalidParameter`] for negative gains.
    pub fn new(model: &Model, frame: FrameId, gains: ClikGains) -> Result<Self> {
        model.frame(frame)?;
        if [gains.k_pp, gains.k_po, gains.k_vp, gains.k_vo]
            .iter()
            .any(|g| !(*g >= 0.0))
        {
            return Err(Error::InvalidParameter {
                what: "CLIK gains",
                reason: "must be non-negative",
            });
        }
        Ok(Clik {
            gains,
            frame,
            q: JointVector::zeros(),
            qd: JointVector::zeros(),
            qdd: JointVector::zeros(),
            initialized: false,
            jac: Jacobian::zeros(),
        })
    }

    /// Start the joint references at `q`, `qd` (normally the measured state).
    ///
    /// # Errors
    /// Non-finite values.
    pub fn reset_to(&mut self, q: &[f64], qd: &[f64]) -> Result<()> {
        crate::error::check_finite("q", q)?;
        crate::error::check_finite("qd", qd)?;
        self.q = JointVector::zeros();
        self.qd = JointVector::zeros();
        self.q.as_mut_slice()[..q.len()].copy_from_slice(q);
        self.qd.as_mut_slice()[..qd.len()].copy_from_slice(qd);
        self.initialized = true;
        Ok(())
    }

    /// `true` once started.
    #[must_use]
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }

    /// One step; returns `(q_r, q̇_r)` (`nv` each).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if not started, bad `dt`, model errors.
    pub fn update(
        &mut self,
        model: &Model,
        data: &mut Data,
        reference: &ClikReference,
        dt: f64,
    ) -> Result<(&[f64], &[f64])> {
        check_dt(dt)?;
        if !self.initialized {
            return Err(Error::InvalidParameter {
                what: "CLIK",
                reason: "call reset_to(q, qd) first",
            });
        }
        let nv = model.nv();
        let q = &self.q.as_slice()[..nv];
        let qd = &self.qd.as_slice()[..nv];
        check_len("q_r", q, nv)?;
        let x_c = frame_placement(model, data, q, self.frame)?;
        crate::algo::world_jacobian(model, data, q, self.frame, &mut self.jac)?;
        let jdqd = frame_jacobian_dot_times_v(
            model,
            data,
            q,
            qd,
            self.frame,
            ReferenceFrame::WorldAligned,
        )?;
        let mut v_c = Vector6::zeros();
        for c in 0..nv {
            v_c += self.jac.column(c) * qd[c];
        }
        let g = &self.gains;
        let e_p = reference.pose.translation.vector - x_c.translation.vector;
        let (_, eps_c) = quaternion_error(&x_c.rotation, &reference.pose.rotation);
        let e_o = x_c.rotation * eps_c;
        let (a, w) = (reference.acceleration, reference.twist);
        let lin = a.linear + (w.linear - v_c.fixed_rows::<3>(0)) * g.k_vp + e_p * g.k_pp;
        let ang = a.angular + (w.angular - v_c.fixed_rows::<3>(3)) * g.k_vo + e_o * g.k_po;
        let task = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z) - jdqd;
        let inv = damped_pseudo_inverse(&self.jac, nv, g.threshold, g.max_damping)?;
        self.qdd = inv.apply(&task);
        for i in 0..nv {
            self.qd[i] += self.qdd[i] * dt;
            self.q[i] += self.qd[i] * dt;
        }
        if !self.q.iter().chain(self.qd.iter()).all(|x| x.is_finite()) {
            self.initialized = false;
            return Err(Error::NonFinite {
                what: "CLIK joint reference (diverged; restart with reset_to)",
            });
        }
        Ok((&self.q.as_slice()[..nv], &self.qd.as_slice()[..nv]))
    }
}
