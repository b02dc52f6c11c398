//! Spatial springs: potential-energy-based 6-DOF stiffness.
//!
//! * [`SpatialSpring`]: the co-stiffness spring of Stramigioli / Fasse–Broenink used by paper S0
//!   (full 6 × 6 stiffness including a symmetric coupling block `K_c`).
//! * [`GeometricSpring`]: the geometrically consistent quaternion spring of paper S3
//!   (eqs. 14–19, `K_c = 0`).
//!
//! Both derive their wrench from a potential `V`, so the wrench equals `−∇V` for rigid
//! displacements of the sprung frame (tested by finite differences on SE(3)), and both reduce
//! to `−K·δx` for small displacements. For `K_c = 0` the two potentials are the same function
//! of the relative pose (see `NOTATION.md` § Springs for the proof), so the two springs agree
//! at any displacement.

mod geometric;
mod spatial;

pub use geometric::GeometricSpring;
pub use spatial::SpatialSpring;

pub(crate) use crate::valid::{check_psd3, check_psd6};
