//! `ImpHogan`: paper S1's Hogan impedance over inverse dynamics, with its optional tank on
//! the desired force.

use crate::handle::LawHandle;
use crate::laws::CReference;
use crate::status::{ffi_call, FfiResult, ImpStatus};
use crate::types::{deref_mut, ImpPose, ImpTwist, ImpWrench};
use impedance_core::control::{HoganImpedance, HoganReference};
use impedance_core::Vector6;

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

impl CReference for ImpHoganReference {
    type Core = HoganReference;
    unsafe fn to_core(&self) -> FfiResult<HoganReference> {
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
