//! The plain-data structs of the ABI and their conversions to the core's types.

use crate::status::{FfiError, FfiResult};
use impedance_core::control::{EnergyTank, NonFinitePolicy, RobotState, SafetyLimits, TorqueParts};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{valid, Model};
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

/// What to do with NaN/∞ inputs.
pub const IMP_NAN_POLICY_SAFE_TORQUE: i32 = 0;
/// Return `IMP_STATUS_NON_FINITE` on NaN/∞ inputs.
pub const IMP_NAN_POLICY_ERROR: i32 = 1;

/// Safety limits of a law. Pass a null `ImpSafetyLimits*` for the model's effort limits.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpSafetyLimits {
    /// Effort limit per joint [N·m or N] (`nv` entries; `INFINITY` = none), or null for the
    /// model's limits.
    pub effort: *const f64,
    /// Torque rate limit per joint [N·m/s] (`nv` entries), or null for none.
    pub max_rate: *const f64,
    /// Length of `effort` / `max_rate` when given.
    pub nv: usize,
    /// Largest position error the spring sees [m] (`INFINITY` or 0 = no clipping; NaN, −∞
    /// and negative values are refused).
    pub max_position_error: f64,
    /// Largest orientation error [rad] (`INFINITY` or 0 = no clipping; NaN, −∞ and negative
    /// values are refused).
    pub max_orientation_error: f64,
    /// `IMP_NAN_POLICY_SAFE_TORQUE` or `IMP_NAN_POLICY_ERROR`.
    pub nan_policy: i32,
}

/// An energy tank guarding stiffness increases [J].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpTank {
    /// Initial energy [J].
    pub initial: f64,
    /// Energy below which nothing is withdrawn [J].
    pub floor: f64,
    /// Most energy the tank holds [J].
    pub max: f64,
    /// Energy band above the floor over which withdrawals fade out [J].
    pub fade: f64,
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
        };
    }
}

/// The limits `limits` describes for `model` (null: the model's effort limits).
///
/// # Safety
/// `limits` null or valid, with arrays of `nv` numbers.
pub(crate) unsafe fn safety_limits(
    model: &Model,
    limits: *const ImpSafetyLimits,
) -> FfiResult<SafetyLimits> {
    let mut out = SafetyLimits::from_model(model);
    let Some(l) = limits.as_ref() else {
        return Ok(out);
    };
    let nv = model.nv();
    if (!l.effort.is_null() || !l.max_rate.is_null()) && l.nv != nv {
        return Err(FfiError::new(
            crate::ImpStatus::DimensionMismatch,
            format!("limits.nv = {} but the model has {nv} joints", l.nv),
        ));
    }
    if !l.effort.is_null() {
        out = out.with_effort(slice(l.effort, nv, "limits.effort")?)?;
    }
    if !l.max_rate.is_null() {
        out = out.with_rate_limits(slice(l.max_rate, nv, "limits.max_rate")?)?;
    }
    // 0 and +∞ mean no clipping; NaN, −∞ and negative bounds are refused by the core.
    let clip = |x: f64| if x == 0.0 { f64::INFINITY } else { x };
    out = out.with_error_clipping(clip(l.max_position_error), clip(l.max_orientation_error))?;
    out = out.with_policy(match l.nan_policy {
        IMP_NAN_POLICY_SAFE_TORQUE => NonFinitePolicy::SafeTorque,
        IMP_NAN_POLICY_ERROR => NonFinitePolicy::Error,
        other => {
            return Err(FfiError::invalid(format!(
                "limits.nan_policy = {other}: expected IMP_NAN_POLICY_SAFE_TORQUE (0) or IMP_NAN_POLICY_ERROR (1)"
            )))
        }
    });
    Ok(out)
}

/// The tank `tank` describes (null: none).
///
/// # Safety
/// `tank` null or valid.
pub(crate) unsafe fn energy_tank(tank: *const ImpTank) -> FfiResult<Option<EnergyTank>> {
    match tank.as_ref() {
        None => Ok(None),
        Some(t) => Ok(Some(EnergyTank::new(t.initial, t.floor, t.max, t.fade)?)),
    }
}
