//! The C ABI of impedance: the control laws of the core (S0 Cartesian impedance with its
//! null-space posture and energy tank, S1 Hogan impedance, joint PID, S4 adaptive force
//! tracking), a robot model from URDF, pose trajectories, and our simulator standing in for a
//! robot. The header `include/impedance.h` is generated from this crate by cbindgen (a test
//! fails when the committed header differs); `include/impedance.hpp` wraps it for C++17.
//!
//! # Conventions
//! * Every function that can fail returns an [`ImpStatus`]; on a code other than
//!   `IMP_STATUS_OK`, [`imp_last_error_message`] says why (per thread). No panic crosses the
//!   boundary: one is caught and reported as `IMP_STATUS_INTERNAL`.
//! * Handles are opaque pointers made by `imp_*_new*` and freed by `imp_*_free` (null is
//!   accepted by every `free`). A law copies the model it is built from.
//! * Arrays are `(pointer, length)` pairs checked against the model's `nv`; spatial vectors
//!   are linear first; quaternions are `[x, y, z, w]`; SI units.
//! * `imp_*_update` does not allocate (the law writes into an output it keeps; the torque
//!   and its parts are copied into the caller's arrays). Errors allocate their message.
//!
//! # Threads
//! A handle has no internal lock: use each one from one thread at a time (a real-time loop
//! owns its law; hand references to it through your own lock-free buffer, e.g.
//! `realtime_tools::RealtimeBuffer` in ros2_control). Different handles may be used on
//! different threads at once. The last-error message is thread-local.
#![allow(clippy::missing_safety_doc)]
// every unsafe function documents its contract in `# Safety`
// The doc comments are also the C header's comments: units stay in plain [brackets].
#![allow(rustdoc::broken_intra_doc_links)]

mod adaptive;
mod cartesian;
mod handle;
mod hogan;
mod joint;
mod laws;
mod model;
mod runtime;
mod sim;
mod status;
mod trajectory;
mod types;

pub use adaptive::*;
pub use cartesian::*;
pub use hogan::*;
pub use joint::*;
pub use laws::*;
pub use model::*;
pub use runtime::ImpPayload;
pub use sim::*;
pub use status::{imp_last_error_message, imp_status_name, ImpStatus};
pub use trajectory::*;
pub use types::*;

/// The library's version, `"major.minor.patch"` (static, NUL-terminated).
#[no_mangle]
pub extern "C" fn imp_version() -> *const std::ffi::c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}
