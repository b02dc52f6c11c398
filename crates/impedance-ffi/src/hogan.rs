//! `ImpHogan`: paper S1's Hogan impedance over inverse dynamics, with its optional tank on
//! the desired force.

use crate::handle::{self, LawHandle};
use crate::model::{free, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{deref_mut, ImpPose, ImpState, ImpTorqueParts, ImpTwist, ImpWrench};
use impedance_core::control::{HoganImpedance, HoganReference};
use impedance_core::Vector6;
use std::ffi::c_char;

/// S1's reference: pose, twist, acceleration and the wrench the tip should exert (world).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpHoganReference {
    /// `x_d` as `X_WD`.
    pub pose: ImpPose,
    /// `ẋ_d` [m/s, rad/s].
    pub twist: ImpTwist,
    /// `ẍ_d` [m/s², rad/s²].
    pub acceleration: ImpTwist,
    /// `f_d` [N, N·m].
    pub force: ImpWrench,
}

impl ImpHoganReference {
    fn to_reference(self) -> FfiResult<HoganReference> {
        Ok(HoganReference {
            pose: self.pose.isometry()?,
            twist: self.twist.to_twist(),
            acceleration: self.acceleration.to_twist(),
            force: self.force.to_wrench(),
        })
    }
}

/// S1's Hogan impedance law (opaque).
pub struct ImpHogan(pub(crate) LawHandle<HoganImpedance>);

handle::ffi_law!(
    ImpHogan,
    HoganImpedance,
    ImpHoganReference,
    |r: &ImpHoganReference| r.to_reference()
);

/// Build an S1 law for `model` (copied) from its parameters as a JSON object, e.g.
/// `{"mass": 2, "stiffness": [400, 400, 400, 30, 30, 30], "damping_ratio": 1}` (the keys, units and defaults: the parameter list at the end of this header,
/// or `impedance describe hogan`); `*out` is freed with `imp_hogan_free`.
///
/// # Safety
/// `model`, `params_json` (NUL-terminated UTF-8) and `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_new(
    model: *const ImpModel,
    params_json: *const c_char,
    out: *mut *mut ImpHogan,
) -> ImpStatus {
    handle::new(model, params_json, out)
}

/// The law's parameters now as a JSON object `imp_hogan_new` takes back (see
/// `imp_cartesian_params`).
///
/// # Safety
/// `law`, `len` valid; `buf` null or `cap` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_params(
    law: *const ImpHogan,
    buf: *mut c_char,
    cap: usize,
    len: *mut usize,
) -> ImpStatus {
    handle::params(law, buf, cap, len)
}

/// Free an S1 law (null is a no-op).
///
/// # Safety
/// `law` null or from `imp_hogan_new`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_free(law: *mut ImpHogan) {
    free(law);
}

/// One control period (see `imp_cartesian_update`).
///
/// # Safety
/// Pointers valid as documented.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_update(
    law: *mut ImpHogan,
    state: *const ImpState,
    reference: *const ImpHoganReference,
    dt: f64,
    tau: *mut f64,
    tau_len: usize,
    parts: *mut ImpTorqueParts,
) -> ImpStatus {
    handle::update(law, state, reference, dt, tau, tau_len, parts)
}

/// Set the reference of the updates that are given none (a reference given to an update is
/// used for that update only).
///
/// # Safety
/// `law` and `reference` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_reference(
    law: *mut ImpHogan,
    reference: *const ImpHoganReference,
) -> ImpStatus {
    handle::set_reference(law, reference)
}

/// Request a new stiffness `K_d` (6 numbers, ≥ 0), from the next update on, paid by the tank
/// if the law has one.
///
/// # Safety
/// `law` valid, `stiffness` 6 numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_stiffness(
    law: *mut ImpHogan,
    stiffness: *const f64,
) -> ImpStatus {
    ffi_call(|| {
        let k = crate::types::slice(stiffness, 6, "stiffness")?;
        deref_mut(law, "law")?
            .0
            .law
            .set_stiffness(Vector6::from_column_slice(k))?;
        Ok(())
    })
}

/// Attach a payload to the law's model (null: remove it).
///
/// # Safety
/// `law` valid, `payload` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_set_payload(
    law: *mut ImpHogan,
    payload: *const ImpPayload,
) -> ImpStatus {
    handle::set_payload(law, payload)
}

/// Forget the law's memory (tank level, rate-limit history).
///
/// # Safety
/// `law` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_hogan_reset(law: *mut ImpHogan) -> ImpStatus {
    handle::reset(law)
}
