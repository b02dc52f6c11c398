//! S0's optional null-space posture: Khatib's dynamically consistent projector
//! ([`NullspacePosture`]) towards a joint posture, with an optional manipulability task, its
//! torque joining the law's before the one safety finish.

use super::CartesianImpedance;
use crate::control::law::{JointReference, Screen};
use crate::control::NullspacePosture;
use crate::error::{Error, Result};
use crate::model::Model;

/// The optional null-space posture of [`CartesianImpedance`] and its target.
#[derive(Debug, Clone)]
pub(super) struct Posture {
    pub(super) law: NullspacePosture,
    pub(super) reference: JointReference,
}

impl CartesianImpedance {
    /// Add a null-space posture (Khatib's dynamically consistent projector, see
    /// [`NullspacePosture`]) with stiffness \[N·m/rad\] and damping \[N·m·s/rad\] per joint,
    /// towards `q_n`; its torque joins the law's before the one safety finish.
    ///
    /// # Errors
    /// As [`NullspacePosture::new`] and [`set_posture`](Self::set_posture).
    pub fn with_posture(
        mut self,
        model: &Model,
        stiffness: &[f64],
        damping: &[f64],
        q_n: &[f64],
    ) -> Result<Self> {
        let law = NullspacePosture::new(model, self.frame, stiffness, damping)?;
        let reference = JointReference::position(q_n)?;
        reference.check_dimensions(model.nv())?;
        self.posture = Some(Posture { law, reference });
        self.set_posture(q_n)?;
        Ok(self)
    }

    /// Move the null-space posture target to `q_n` \[rad\] (no allocation).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] without a posture ([`with_posture`](Self::with_posture)),
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`].
    pub fn set_posture(&mut self, q_n: &[f64]) -> Result<()> {
        let p = self.posture.as_mut().ok_or(Error::InvalidParameter {
            what: "posture",
            reason: "this law has no null-space posture (build it with with_posture)",
        })?;
        crate::error::check_finite("posture", q_n)?;
        crate::valid::check_magnitude("posture", q_n)?;
        let zeros = [0.0; crate::MAX_NV];
        p.reference.set(q_n, &zeros[..q_n.len().min(crate::MAX_NV)])
    }

    /// The null-space posture target, if the law has one.
    #[must_use]
    pub fn posture(&self) -> Option<&[f64]> {
        self.posture
            .as_ref()
            .map(|p| &p.reference.q.as_slice()[..p.reference.nv()])
    }

    /// Its null-space posture law, if any (the target is [`posture`](Self::posture)).
    #[must_use]
    pub fn posture_law(&self) -> Option<&NullspacePosture> {
        self.posture.as_ref().map(|p| &p.law)
    }

    /// Add the manipulability task `k_m ∇_q w(q)` to the posture torque before its projection
    /// (see [`NullspacePosture::with_manipulability`]; `gain` \[N·m per unit of `w`\]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] without a posture ([`with_posture`](Self::with_posture)) or
    /// for a negative or non-finite gain.
    pub fn with_manipulability(mut self, gain: f64) -> Result<Self> {
        let p = self.posture.take().ok_or(Error::InvalidParameter {
            what: "manipulability_gain",
            reason: "the manipulability task joins a null-space posture (add a `posture`; its stiffness may be 0)",
        })?;
        let law = p.law.with_manipulability(gain);
        self.posture = Some(Posture {
            law: law?,
            reference: p.reference,
        });
        Ok(self)
    }
}
