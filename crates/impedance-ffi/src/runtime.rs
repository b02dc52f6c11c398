//! What every law handle accepts at run time besides its reference: a payload on its model
//! (`handle.rs`'s `set_payload` calls [`set_payload`] on the law's model).

use crate::status::FfiResult;
use crate::types::IMP_EE_FRAME;
use impedance_core::model::{Payload, PayloadGravity};
use impedance_core::{FrameId, Model};
use nalgebra::{Matrix3, Vector3};

/// A tool or payload at a frame: mass [kg], centre of mass [m] and inertia about it [kg·m²]
/// in that frame's axes (row-major 3 × 3).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpPayload {
    /// The frame it is attached to (`IMP_EE_FRAME`: the end effector).
    pub frame: usize,
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass in the frame [m].
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass, frame axes, row-major [kg·m²].
    pub inertia: [f64; 9],
    /// `true` if the robot's firmware compensates the payload's weight (libfranka `setLoad`,
    /// Kortex payload settings): it stays in the dynamics but not in our gravity torque.
    pub firmware_compensates_gravity: bool,
}

/// Set `payload` on `model` (null: remove any payload).
pub(crate) fn set_payload(model: &mut Model, payload: Option<&ImpPayload>) -> FfiResult {
    let Some(p) = payload else {
        model.clear_payload();
        return Ok(());
    };
    let frame = if p.frame == IMP_EE_FRAME {
        model.ee_frame()
    } else {
        FrameId(p.frame)
    };
    let payload = Payload {
        mass: p.mass,
        com: Vector3::from(p.com),
        inertia: Matrix3::from_row_slice(&p.inertia),
    };
    let gravity = if p.firmware_compensates_gravity {
        PayloadGravity::Firmware
    } else {
        PayloadGravity::Compensated
    };
    model.set_payload(frame, &payload, gravity)?;
    Ok(())
}
