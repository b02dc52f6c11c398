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

use crate::error::{Error, Result};
use nalgebra::{Matrix3, Matrix6, SymmetricEigen};

/// Relative tolerance used for symmetry and semi-definiteness checks.
pub(crate) const STIFFNESS_TOL: f64 = 1e-9;

macro_rules! check_psd_fn {
    ($name:ident, $ty:ty) => {
        /// Check that `k` is finite, symmetric and positive semi-definite.
        pub(crate) fn $name(what: &'static str, k: &$ty) -> Result<()> {
            if !k.iter().all(|x| x.is_finite()) {
                return Err(Error::NonFinite { what });
            }
            let scale = k.amax().max(1.0);
            if (k - k.transpose()).amax() > STIFFNESS_TOL * scale {
                return Err(Error::NotSymmetric { what });
            }
            let min = SymmetricEigen::new(0.5 * (k + k.transpose()))
                .eigenvalues
                .min();
            if min < -STIFFNESS_TOL * scale {
                return Err(Error::NotPositiveSemidefinite {
                    what,
                    min_eigenvalue: min,
                });
            }
            Ok(())
        }
    };
}

check_psd_fn!(check_psd3, Matrix3<f64>);
check_psd_fn!(check_psd6, Matrix6<f64>);
