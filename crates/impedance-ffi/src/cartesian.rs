//! `ImpCartesian`: paper S0's Cartesian impedance, with its optional null-space posture,
//! energy tank and set-point filter.

use crate::handle::LawHandle;
use crate::laws::CReference;
use crate::status::{ffi_call, FfiError, FfiResult, ImpStatus};
use crate::types::{check_len, deref, deref_mut, slice, ImpPose, ImpTwist};
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, PoseReference, StiffnessFrame,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::valid;
use impedance_core::Matrix6;
use nalgebra::Matrix3;

/// The stiffness is expressed in the desired (tip) frame's axes (paper S0).
pub const IMP_STIFFNESS_FRAME_TIP: i32 = 0;
/// The stiffness is expressed in the base (world) axes.
pub const IMP_STIFFNESS_FRAME_BASE: i32 = 1;
/// The stiffness is expressed in a user frame fixed in the base (`quaternion` = `R_BU`).
pub const IMP_STIFFNESS_FRAME_USER: i32 = 2;

/// Which axes a Cartesian stiffness is expressed in.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpStiffnessFrame {
    /// `IMP_STIFFNESS_FRAME_TIP`, `_BASE` or `_USER`.
    pub kind: i32,
    /// For `_USER`: the user frame's orientation in the base, unit quaternion x, y, z, w.
    pub quaternion: [f64; 4],
}

/// A spatial stiffness: 3 × 3 blocks, row-major, `K_t` [N/m], `K_o` [N·m/rad], `K_c` [N/rad].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpStiffness {
    /// Translational block `K_t` [N/m].
    pub translational: [f64; 9],
    /// Rotational block `K_o` [N·m/rad].
    pub rotational: [f64; 9],
    /// Coupling block `K_c` [N/rad] (zero for none).
    pub coupling: [f64; 9],
}

/// The desired pose, twist and acceleration of the controlled frame (world axes): one sample
/// of a streamed reference.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpPoseReference {
    /// `X_WD`.
    pub pose: ImpPose,
    /// `V_WD` [m/s, rad/s] (read by the Cartesian damping and the feed-forward).
    pub twist: ImpTwist,
    /// `A_WD` [m/s², rad/s²] (read only with the feed-forward or in the "osc" mode; zero
    /// otherwise).
    pub acceleration: ImpTwist,
}

impl CReference for ImpPoseReference {
    type Core = PoseReference;
    unsafe fn to_core(&self) -> FfiResult<PoseReference> {
        Ok(PoseReference::new(
            self.pose.isometry()?,
            self.twist.to_twist(),
            self.acceleration.to_twist(),
        ))
    }
}

/// S0's Cartesian impedance law (opaque).
pub struct ImpCartesian(pub(crate) LawHandle<CartesianImpedance>);

impl ImpStiffness {
    pub(crate) fn spring(&self) -> FfiResult<SpatialSpring> {
        let m = |a: &[f64; 9]| Matrix3::from_row_slice(a);
        Ok(SpatialSpring::new(
            m(&self.translational),
            m(&self.rotational),
            m(&self.coupling),
        )?)
    }
}

impl ImpStiffnessFrame {
    pub(crate) fn to_frame(self) -> FfiResult<StiffnessFrame> {
        match self.kind {
            IMP_STIFFNESS_FRAME_TIP => Ok(StiffnessFrame::Tip),
            IMP_STIFFNESS_FRAME_BASE => Ok(StiffnessFrame::Base),
            IMP_STIFFNESS_FRAME_USER => {
                let q = valid::unit_quaternion("stiffness frame quaternion", self.quaternion)?;
                Ok(StiffnessFrame::User(q))
            }
            other => Err(FfiError::invalid(format!(
                "stiffness frame kind {other}: expected IMP_STIFFNESS_FRAME_TIP (0), _BASE (1) or _USER (2)"
            ))),
        }
    }
}

/// Request a new stiffness (in the law's stiffness frame); it takes effect at the next
/// update, paid by the tank if the law has one (spread over steps while the tank is low).
///
/// # Safety
/// `law` and `stiffness` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_stiffness(
    law: *mut ImpCartesian,
    stiffness: *const ImpStiffness,
) -> ImpStatus {
    ffi_call(|| {
        let spring = deref(stiffness, "stiffness")?.spring()?;
        deref_mut(law, "law")?.0.law.set_spring(spring);
        Ok(())
    })
}

/// Express the stiffness in `frame`'s axes, blending over `duration` [s] (paid by the tank
/// if any) so the torque does not jump; 0 switches at the next step.
///
/// # Safety
/// `law` and `frame` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_stiffness_frame(
    law: *mut ImpCartesian,
    frame: *const ImpStiffnessFrame,
    duration: f64,
) -> ImpStatus {
    ffi_call(|| {
        let f = deref(frame, "frame")?.to_frame()?;
        deref_mut(law, "law")?
            .0
            .law
            .set_stiffness_frame(f, duration)?;
        Ok(())
    })
}

/// Replace the joint damping (`nv` entries) and the diagonal Cartesian damping (6, linear
/// first) at once (damping is passive).
///
/// # Safety
/// `law` valid, `joint_damping` `nv` numbers, `cartesian_damping` 6 numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_damping(
    law: *mut ImpCartesian,
    joint_damping: *const f64,
    nv: usize,
    cartesian_damping: *const f64,
) -> ImpStatus {
    ffi_call(|| {
        let h = &mut deref_mut(law, "law")?.0;
        check_len("joint_damping", nv, h.model.nv())?;
        let d = slice(joint_damping, nv, "joint_damping")?;
        let c = slice(cartesian_damping, 6, "cartesian_damping")?;
        let gains = CartesianImpedanceGains::new(h.law.gains().spring, d)?.with_cartesian_damping(
            Matrix6::from_diagonal(&impedance_core::Vector6::from_column_slice(c)),
        )?;
        h.law
            .set_damping(gains.joint_damping, gains.cartesian_damping)?;
        Ok(())
    })
}

/// Move the null-space posture target to `q` (`nv` numbers); the law must have a posture.
///
/// # Safety
/// `law` valid, `q` `nv` numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_set_posture(
    law: *mut ImpCartesian,
    q: *const f64,
    nv: usize,
) -> ImpStatus {
    ffi_call(|| {
        let q = slice(q, nv, "q")?;
        deref_mut(law, "law")?.0.law.set_posture(q)?;
        Ok(())
    })
}

/// Energy in the tank after the last update [J], or `NAN` without a tank.
///
/// # Safety
/// `law` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_cartesian_tank_energy(law: *const ImpCartesian) -> f64 {
    law.as_ref()
        .and_then(|l| l.0.output().tank)
        .map_or(f64::NAN, |t| t.energy)
}
