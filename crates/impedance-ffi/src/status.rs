//! Status codes, the thread-local last-error message, and the wrapper that keeps panics on
//! the Rust side of the boundary.

use impedance_core::Error as CoreError;
use impedance_sim::SimError;
use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What every call returns. `IMP_STATUS_OK` is 0; on any other code,
/// `imp_last_error_message()` says what went wrong (on the calling thread).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImpStatus {
    /// Success.
    Ok = 0,
    /// A required pointer was null.
    NullPointer = 1,
    /// An argument is out of its domain (a bad `dt`, a negative gain, invalid UTF-8, an
    /// unknown name or index).
    InvalidArgument = 2,
    /// An array has the wrong length for the model.
    DimensionMismatch = 3,
    /// A NaN or infinite input under the error policy (limits `"non_finite": "error"`).
    NonFinite = 4,
    /// The URDF could not be read, or a model number (inertia, payload, limit) is invalid.
    Model = 5,
    /// A numerical failure: a singular matrix, an overflowing state.
    Numerical = 6,
    /// Gains refused by a stability check.
    UnstableGains = 7,
    /// The simulation diverged (non-finite or runaway joint state).
    Diverged = 8,
    /// Any other simulator error.
    Simulator = 9,
    /// A bug: the library panicked (caught; the handle should be freed).
    Internal = 10,
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// An error on its way to C: its status and message.
#[derive(Debug)]
pub(crate) struct FfiError {
    pub status: ImpStatus,
    pub message: String,
}

pub(crate) type FfiResult<T = ()> = Result<T, FfiError>;

impl FfiError {
    pub(crate) fn new(status: ImpStatus, message: impl Into<String>) -> Self {
        FfiError {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn null(what: &str) -> Self {
        Self::new(
            ImpStatus::NullPointer,
            format!("`{what}` is a null pointer"),
        )
    }

    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        Self::new(ImpStatus::InvalidArgument, message)
    }
}

impl From<CoreError> for FfiError {
    fn from(e: CoreError) -> Self {
        let status = match &e {
            CoreError::DimensionMismatch { .. } | CoreError::CapacityExceeded { .. } => {
                ImpStatus::DimensionMismatch
            }
            CoreError::NonFinite { .. } => ImpStatus::NonFinite,
            CoreError::Singular { .. } | CoreError::Overflow { .. } => ImpStatus::Numerical,
            CoreError::UnstableGains { .. } => ImpStatus::UnstableGains,
            CoreError::UrdfTooLarge { .. }
            | CoreError::NotAFile { .. }
            | CoreError::FileNotFound { .. }
            | CoreError::UrdfParse { .. }
            | CoreError::UnsupportedJoint { .. }
            | CoreError::MissingInertial { .. }
            | CoreError::KinematicLoop { .. }
            | CoreError::InvalidTree { .. }
            | CoreError::DuplicateName { .. }
            | CoreError::NameTooLong { .. }
            | CoreError::NegativeMass { .. }
            | CoreError::InvalidInertia { .. }
            | CoreError::InvalidLimits { .. }
            | CoreError::InvalidAxis { .. }
            | CoreError::OutOfRange { .. } => ImpStatus::Model,
            _ => ImpStatus::InvalidArgument,
        };
        FfiError::new(status, e.to_string())
    }
}

impl From<SimError> for FfiError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Core(c) => c.into(),
            SimError::Diverged { .. } => FfiError::new(ImpStatus::Diverged, e.to_string()),
            other => FfiError::new(ImpStatus::Simulator, other.to_string()),
        }
    }
}

fn set_last_error(message: &str) {
    // Interior NUL bytes cannot be in a C string: replace them.
    let c = CString::new(message.replace('\0', "\u{fffd}")).unwrap_or_default();
    LAST_ERROR.with(|slot| *slot.borrow_mut() = c);
}

/// Run `f`, turning its error or a panic into a status code and the thread's last error.
/// A successful call leaves the last error as it was (so it never allocates).
pub(crate) fn ffi_call(f: impl FnOnce() -> FfiResult) -> ImpStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => ImpStatus::Ok,
        Ok(Err(e)) => {
            set_last_error(&e.message);
            e.status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            set_last_error(&format!("internal error (please report): {what}"));
            ImpStatus::Internal
        }
    }
}

/// The message of the last failed call on this thread (UTF-8, NUL-terminated; empty if no
/// call has failed). Valid until the next failing call on this thread; never null.
#[no_mangle]
pub extern "C" fn imp_last_error_message() -> *const c_char {
    LAST_ERROR.with(|slot| slot.borrow().as_ptr())
}

/// A short constant name of `status` (`"IMP_STATUS_OK"`, …); never null.
#[no_mangle]
pub extern "C" fn imp_status_name(status: i32) -> *const c_char {
    let s: &'static [u8] = match status {
        0 => b"IMP_STATUS_OK\0",
        1 => b"IMP_STATUS_NULL_POINTER\0",
        2 => b"IMP_STATUS_INVALID_ARGUMENT\0",
        3 => b"IMP_STATUS_DIMENSION_MISMATCH\0",
        4 => b"IMP_STATUS_NON_FINITE\0",
        5 => b"IMP_STATUS_MODEL\0",
        6 => b"IMP_STATUS_NUMERICAL\0",
        7 => b"IMP_STATUS_UNSTABLE_GAINS\0",
        8 => b"IMP_STATUS_DIVERGED\0",
        9 => b"IMP_STATUS_SIMULATOR\0",
        10 => b"IMP_STATUS_INTERNAL\0",
        _ => b"IMP_STATUS_UNKNOWN\0",
    };
    s.as_ptr().cast()
}
