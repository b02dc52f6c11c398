//! The plain-data structs of the ABI and their conversions to the core's types.

use crate::status::{FfiError, FfiResult};
use impedance_core::control::{RobotState, TorqueParts};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::valid;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// Largest number of joints a model may have (the core's capacity).
pub const IMP_MAX_NV: usize = 64;
const _: () = assert!(IMP_MAX_NV == impedance_core::MAX_NV);

/// Pass as a frame index to mean the model's end-effector frame (`SIZE_MAX` in C; the header
/// defines it after its includes, as cbindgen cannot write `usize::MAX`).
pub const IMP_EE_FRAME: usize = usize::MAX;

/// A pose `X_WF`: position [m] and unit quaternion, order x, y, z, w.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpPose {
    /// Position of the frame's origin [m].
    pub position: [f64; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub quaternion: [f64; 4],
}

/// A twist: linear velocity [m/s] first, then angular velocity [rad/s] (world axes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImpTwist {
    /// [m/s] (or [m/s²] for an acceleration).
    pub linear: [f64; 3],
    /// [rad/s] (or [rad/s²]).
    pub angular: [f64; 3],
}

/// A wrench: force [N] first, then moment [N·m] (world axes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImpWrench {
    /// [N].
    pub force: [f64; 3],
    /// [N·m].
    pub torque: [f64; 3],
}

/// The measured state of one control step. `q` and `qd` point to `nv` numbers each.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpState {
    /// Joint positions [rad or m].
    pub q: *const f64,
    /// Joint velocities [rad/s or m/s].
    pub qd: *const f64,
    /// Length of `q` and `qd` (the model's `nv`).
    pub nv: usize,
    /// The wrench the controlled frame exerts on the environment (world axes, moment about
    /// the frame's origin); zero if there is no force sensor.
    pub wrench: ImpWrench,
}

/// What the safety layer did this step.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImpSafetyFlags {
    /// Some torque was clipped to its effort limit.
    pub saturated: bool,
    /// Some torque was rate limited.
    pub rate_limited: bool,
    /// The Cartesian error was clipped.
    pub error_clipped: bool,
    /// An input was NaN or infinite.
    pub non_finite_input: bool,
    /// The law produced a non-finite torque and it was replaced.
    pub non_finite_output: bool,
    /// The safe fallback torque was commanded instead of the law's.
    pub safe_torque: bool,
    /// An energy tank limited the step.
    pub tank_limited: bool,
    /// A supervision reaction has fired (this period or before).
    pub reacted: bool,
    /// The reference is older than the watchdog's timeout.
    pub reference_stale: bool,
    /// The law is stopping: its torque ramps into (or is) the damping-only torque.
    pub stopping: bool,
    /// The stop has ended: ramp over and the arm at rest.
    pub stopped: bool,
}

/// The commanded torque and its parts, `nv` meaningful entries each [N·m or N] (entries past
/// `nv` are never written: zero the struct once if you read them).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpTorqueParts {
    /// Number of meaningful entries.
    pub nv: usize,
    /// Commanded torque (after the safety layer).
    pub total: [f64; IMP_MAX_NV],
    /// Elastic part.
    pub stiffness: [f64; IMP_MAX_NV],
    /// Damping part.
    pub damping: [f64; IMP_MAX_NV],
    /// Gravity compensation.
    pub gravity: [f64; IMP_MAX_NV],
    /// Feed-forward (desired force, inertial terms, integral).
    pub feedforward: [f64; IMP_MAX_NV],
    /// What the safety layer did.
    pub flags: ImpSafetyFlags,
}

/// A length error unless `len == expected`.
pub(crate) fn check_len(what: &str, len: usize, expected: usize) -> FfiResult {
    if len == expected {
        Ok(())
    } else {
        Err(FfiError::new(
            crate::ImpStatus::DimensionMismatch,
            format!("`{what}` has {len} entries, expected {expected}"),
        ))
    }
}

/// `nv` numbers at `ptr` (a null pointer is an error naming `what`).
///
/// # Safety
/// `ptr` must point to `len` readable numbers.
pub(crate) unsafe fn slice<'a>(ptr: *const f64, len: usize, what: &str) -> FfiResult<&'a [f64]> {
    if ptr.is_null() {
        if len == 0 {
            return Ok(&[]);
        }
        return Err(FfiError::null(what));
    }
    Ok(std::slice::from_raw_parts(ptr, len))
}

/// `len` writable numbers at `ptr`.
///
/// # Safety
/// `ptr` must point to `len` writable numbers.
pub(crate) unsafe fn slice_mut<'a>(
    ptr: *mut f64,
    len: usize,
    what: &str,
) -> FfiResult<&'a mut [f64]> {
    if ptr.is_null() {
        return Err(FfiError::null(what));
    }
    Ok(std::slice::from_raw_parts_mut(ptr, len))
}

/// `&*ptr` or a null-pointer error.
///
/// # Safety
/// `ptr` must be null or valid.
pub(crate) unsafe fn deref<'a, T>(ptr: *const T, what: &str) -> FfiResult<&'a T> {
    ptr.as_ref().ok_or_else(|| FfiError::null(what))
}

/// `&mut *ptr` or a null-pointer error.
///
/// # Safety
/// `ptr` must be null or valid.
pub(crate) unsafe fn deref_mut<'a, T>(ptr: *mut T, what: &str) -> FfiResult<&'a mut T> {
    ptr.as_mut().ok_or_else(|| FfiError::null(what))
}

impl ImpPose {
    /// The pose as an isometry. A finite quaternion follows the one rule
    /// ([`valid::unit_quaternion`]: of unit norm within 1e-12 it is taken bit for bit, another
    /// non-zero one is normalised without overflow, a zero one is an error); a non-finite one
    /// is kept so that the law's NaN policy sees it.
    pub(crate) fn isometry(&self) -> FfiResult<Isometry3<f64>> {
        let [x, y, z, w] = self.quaternion;
        let rotation = if self.quaternion.iter().all(|c| c.is_finite()) {
            valid::unit_quaternion("pose quaternion", self.quaternion)?
        } else {
            UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
        };
        let [px, py, pz] = self.position;
        Ok(Isometry3::from_parts(
            Translation3::new(px, py, pz),
            rotation,
        ))
    }

    pub(crate) fn from_isometry(x: &Isometry3<f64>) -> Self {
        let p = x.translation.vector;
        let q = x.rotation.coords;
        ImpPose {
            position: [p.x, p.y, p.z],
            quaternion: [q.x, q.y, q.z, q.w],
        }
    }
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn a3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl ImpTwist {
    pub(crate) fn to_twist(self) -> Twist {
        Twist {
            linear: v3(&self.linear),
            angular: v3(&self.angular),
        }
    }

    pub(crate) fn from_twist(t: &Twist) -> Self {
        ImpTwist {
            linear: a3(&t.linear),
            angular: a3(&t.angular),
        }
    }
}

impl ImpWrench {
    pub(crate) fn to_wrench(self) -> Wrench {
        Wrench {
            force: v3(&self.force),
            torque: v3(&self.torque),
        }
    }

    pub(crate) fn from_wrench(w: &Wrench) -> Self {
        ImpWrench {
            force: a3(&w.force),
            torque: a3(&w.torque),
        }
    }
}

impl ImpState {
    /// The core's state (lengths are checked by the law's screen).
    ///
    /// # Safety
    /// `q` and `qd` must point to `nv` numbers each.
    pub(crate) unsafe fn robot_state(&self) -> FfiResult<RobotState<'_>> {
        if self.nv > IMP_MAX_NV {
            return Err(FfiError::new(
                crate::ImpStatus::DimensionMismatch,
                format!("state.nv = {} exceeds IMP_MAX_NV = {IMP_MAX_NV}", self.nv),
            ));
        }
        let q = slice(self.q, self.nv, "state.q")?;
        let qd = slice(self.qd, self.nv, "state.qd")?;
        Ok(RobotState::new(q, qd).with_wrench(self.wrench.to_wrench()))
    }
}

impl ImpTorqueParts {
    pub(crate) fn write(&mut self, t: &TorqueParts) {
        let n = t.nv.min(IMP_MAX_NV);
        self.nv = n;
        for (dst, src) in [
            (&mut self.total, &t.total),
            (&mut self.stiffness, &t.stiffness),
            (&mut self.damping, &t.damping),
            (&mut self.gravity, &t.gravity),
            (&mut self.feedforward, &t.feedforward),
        ] {
            dst[..n].copy_from_slice(&src.as_slice()[..n]);
        }
        let f = &t.flags;
        self.flags = ImpSafetyFlags {
            saturated: f.saturated,
            rate_limited: f.rate_limited,
            error_clipped: f.error_clipped,
            non_finite_input: f.non_finite_input,
            non_finite_output: f.non_finite_output,
            safe_torque: f.safe_torque,
            tank_limited: f.tank_limited,
            reacted: f.reacted,
            reference_stale: f.reference_stale,
            stopping: f.stopping,
            stopped: f.stopped,
        };
    }
}
