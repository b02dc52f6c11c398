//! A tool or payload attached to a frame at run time, and whether our gravity compensation
//! or the robot's firmware carries its weight.
//!
//! [`Model::set_payload`] merges the payload's inertia into the body the frame is welded to,
//! so every algorithm (kinematics aside) sees it: the mass matrix, RNEA, the Coriolis terms,
//! Λ, and `gravity`. With [`PayloadGravity::Firmware`] the payload stays in the dynamics but
//! [`gravity`](crate::gravity) — what the laws compensate — leaves its weight out, for robots
//! whose controller already compensates a configured load (libfranka's `setLoad`, Kortex's
//! payload settings). It is done in place, without allocation, so it can be called between
//! two control steps; a [`Data`](super::Data) stays valid across it.

use super::inertia::Inertia;
use super::{FrameId, Model};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};

/// A rigid payload: mass, centre of mass and inertia, in the axes of the frame it is attached
/// to (typically the flange or tool frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass \[kg\] (≥ 0, at most [`MAX_MASS`](super::bounds::MAX_MASS)).
    pub mass: f64,
    /// Centre of mass in the frame \[m\].
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, frame axes [kg·m²] (symmetric, positive
    /// semi-definite, triangle inequality).
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass \[kg\] at `com` \[m\] (frame coordinates).
    #[must_use]
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Self {
        Payload {
            mass,
            com,
            inertia: Matrix3::zeros(),
        }
    }
}

/// Who compensates the payload's weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PayloadGravity {
    /// Our gravity compensation includes the payload's weight.
    #[default]
    Compensated,
    /// The robot's firmware compensates it: [`gravity`](crate::gravity) leaves the payload's
    /// weight out (the payload stays in the mass matrix and the inverse dynamics).
    Firmware,
}

/// The payload a model carries and the body inertia it replaced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PayloadSlot {
    pub frame: FrameId,
    pub payload: Payload,
    pub gravity: PayloadGravity,
    /// The body the frame is welded to.
    pub body: usize,
    /// That body's inertia without the payload.
    pub bare: Inertia,
}

impl Model {
    /// Attach `payload` to frame `frame` (replacing any payload set before).
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] for an unknown frame, [`Error::InvalidParameter`] for a frame
    /// on the fixed base, [`Error::NegativeMass`], [`Error::InvalidInertia`],
    /// [`Error::NonFinite`], [`Error::OutOfRange`] (bounds of [`super::bounds`]). On error
    /// the model is unchanged.
    pub fn set_payload(
        &mut self,
        frame: FrameId,
        payload: &Payload,
        gravity: PayloadGravity,
    ) -> Result<()> {
        let f = *self.frame(frame)?;
        let body = f.parent.ok_or(Error::InvalidParameter {
            what: "payload frame",
            reason: "is on the fixed base: a payload must be carried by a moving body",
        })?;
        let link = self.joints[body].link;
        let checked = Inertia::new(payload.mass, payload.com, payload.inertia)
            .map_err(|e| e.for_link(link))?;
        super::bounds::check_inertia(link, &checked)?;
        let bare = self.bare_inertia(body);
        let merged = bare.merged(&checked.transformed(&f.placement));
        super::bounds::check_inertia(link, &merged)?;
        self.joints[body].set_inertia(merged);
        self.payload = Some(PayloadSlot {
            frame,
            payload: *payload,
            gravity,
            body,
            bare,
        });
        self.inertia_key = payload_key(payload, gravity);
        Ok(())
    }

    /// Remove the payload (no-op without one).
    pub fn clear_payload(&mut self) {
        if let Some(slot) = self.payload.take() {
            self.joints[slot.body].set_inertia(slot.bare);
        }
        self.inertia_key = 0;
    }

    /// The payload, its frame and who compensates its weight, if one is set.
    #[must_use]
    pub fn payload(&self) -> Option<(FrameId, Payload, PayloadGravity)> {
        self.payload.map(|s| (s.frame, s.payload, s.gravity))
    }

    /// Body `i`'s inertia without any payload.
    pub(crate) fn bare_inertia(&self, i: usize) -> Inertia {
        match &self.payload {
            Some(s) if s.body == i => s.bare,
            _ => self.joints[i].inertia,
        }
    }

    /// The inertia of body `i` whose weight [`gravity`](crate::gravity) compensates.
    #[inline]
    pub(crate) fn gravity_inertia(&self, i: usize) -> &Inertia {
        match &self.payload {
            Some(s) if s.body == i && s.gravity == PayloadGravity::Firmware => &s.bare,
            _ => &self.joints[i].inertia,
        }
    }
}

/// A key of the payload's numbers (0: none), so a `Data`'s cached world inertias are
/// recomputed after a change.
fn payload_key(p: &Payload, g: PayloadGravity) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    let numbers = [p.mass]
        .into_iter()
        .chain(p.com.iter().copied())
        .chain(p.inertia.iter().copied())
        .chain([f64::from(g as u8)]);
    for x in numbers {
        h = (h ^ x.to_bits())
            .wrapping_mul(0x0100_0000_01b3)
            .rotate_left(17);
    }
    h | 1
}
