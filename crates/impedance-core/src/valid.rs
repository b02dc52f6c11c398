//! What counts as a valid input, stated once for the whole workspace: a gain matrix, a
//! quaternion and a pose, a time step, a bound, a reference's magnitude.
//!
//! The core's constructors and laws check their inputs with these functions, and the Python
//! bindings and the C ABI convert their arguments with them, so a parameter added later
//! inherits the same rules:
//!
//! * **matrix** ([`check_psd3`], [`check_psd6`]): every entry finite first, none beyond
//!   [`MAX_GAIN`]; then symmetry and the eigenvalues of the matrix scaled by its largest
//!   entry, so that no sum overflows (a huge negative stiffness is refused like a small one,
//!   never passed as NaN eigenvalues);
//! * **gain** ([`check_gains`], [`check_divisors`]): a scalar gain is finite, ≥ 0 and at most
//!   [`MAX_GAIN`]; one a law divides by (a desired inertia, a model stiffness) is at least
//!   [`MIN_DIVISOR`] too — a gain that would overflow the torque of every period is refused
//!   when it is set, never turned into a law stuck on its safe torque;
//! * **quaternion** ([`unit_quaternion`]): four finite components, not all zero, normalised
//!   after scaling by the largest component (a component of 1e308 normalises, never
//!   overflows); one already of unit norm within 1e-12 is kept bit for bit;
//! * **pose** ([`check_pose`]): a finite translation and a unit quaternion (within
//!   [`UNIT_TOL`]), every number within [`MAX_REFERENCE`];
//! * **dt** ([`check_dt`]): finite, positive, at most [`MAX_DT`];
//! * **bound** ([`check_bound`]): positive, or `+∞` for none; NaN, `−∞` and negative bounds
//!   are refused, never read as "no bound";
//! * **reference** ([`check_magnitude`]): a law's reference (position, velocity, force,
//!   joint target) is within [`MAX_REFERENCE`] in SI units, so that a filter or an
//!   integrator fed by it cannot be driven to numbers it needs millions of periods to forget.

use crate::error::{Error, Result};
use crate::math;
use nalgebra::{Isometry3, Matrix3, Matrix6, Quaternion, SMatrix, SymmetricEigen, UnitQuaternion};

/// Relative tolerance of the symmetry and semi-definiteness checks (of the matrix scaled so
/// that its largest entry is 1, or of the matrix itself when every entry is below 1).
pub const MATRIX_TOL: f64 = 1e-9;

/// How far from 1 a pose's quaternion norm may be.
pub const UNIT_TOL: f64 = 1e-6;

/// Longest time step a law, filter or gain check accepts \[s\].
pub const MAX_DT: f64 = 1.0;

/// Largest magnitude of any number of a law's reference, in SI units (\[m\], \[rad\],
/// \[m/s\], \[N\], \[N·m\], …).
pub const MAX_REFERENCE: f64 = 1e6;

/// Largest magnitude of a gain or gain-matrix entry, in SI units (\[N/m\], \[N·m/rad\],
/// \[N·s/m\], \[kg\], …): far above any physical impedance, far enough below `f64`'s range
/// that a gain times a valid reference ([`MAX_REFERENCE`]) never overflows.
pub const MAX_GAIN: f64 = 1e12;

/// Smallest value of a gain a law divides by (a desired inertia, a model stiffness or mass):
/// its inverse stays within [`MAX_GAIN`].
pub const MIN_DIVISOR: f64 = 1e-12;

const GAIN_REASON: &str = "must be finite, ≥ 0 and at most 1e12 (valid::MAX_GAIN)";
const DIVISOR_REASON: &str =
    "must be finite, at least 1e-12 (valid::MIN_DIVISOR) and at most 1e12 (valid::MAX_GAIN)";

/// Check scalar gains: each finite, ≥ 0 and at most [`MAX_GAIN`].
///
/// # Errors
/// [`Error::InvalidParameter`] naming `what`.
pub fn check_gains<'a>(what: &'static str, gains: impl IntoIterator<Item = &'a f64>) -> Result<()> {
    if gains.into_iter().all(|g| *g >= 0.0 && *g <= MAX_GAIN) {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            what,
            reason: GAIN_REASON,
        })
    }
}

/// Check gains a law divides by: each finite, in [[`MIN_DIVISOR`], [`MAX_GAIN`]].
///
/// # Errors
/// [`Error::InvalidParameter`] naming `what`.
pub fn check_divisors<'a>(
    what: &'static str,
    gains: impl IntoIterator<Item = &'a f64>,
) -> Result<()> {
    if gains
        .into_iter()
        .all(|g| *g >= MIN_DIVISOR && *g <= MAX_GAIN)
    {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            what,
            reason: DIVISOR_REASON,
        })
    }
}

/// Check that a 3 × 3 `k` is finite, symmetric and positive semi-definite.
///
/// # Errors
/// [`Error::NonFinite`]; [`Error::InvalidParameter`] for an entry beyond [`MAX_GAIN`];
/// [`Error::NotSymmetric`], [`Error::NotPositiveSemidefinite`] (its smallest eigenvalue in
/// the matrix's own units).
pub fn check_psd3(what: &'static str, k: &Matrix3<f64>) -> Result<()> {
    check_psd(what, k, |m| SymmetricEigen::new(*m).eigenvalues.min())
}

/// As [`check_psd3`] for a 6 × 6 `k`.
///
/// # Errors
/// As [`check_psd3`].
pub fn check_psd6(what: &'static str, k: &Matrix6<f64>) -> Result<()> {
    check_psd(what, k, |m| SymmetricEigen::new(*m).eigenvalues.min())
}

/// The rule of [`check_psd3`] with `min_eigenvalue` of a symmetric matrix.
fn check_psd<const N: usize>(
    what: &'static str,
    k: &SMatrix<f64, N, N>,
    min_eigenvalue: impl Fn(&SMatrix<f64, N, N>) -> f64,
) -> Result<()> {
    let (unit, scale) = scaled_symmetric(what, k)?;
    let min = min_eigenvalue(&(0.5 * (unit + unit.transpose())));
    // NaN eigenvalues (never expected of a finite matrix scaled to 1) are refused too.
    if !(min >= -MATRIX_TOL) {
        return Err(Error::NotPositiveSemidefinite {
            what,
            min_eigenvalue: min * scale,
        });
    }
    Ok(())
}

/// Check that `k` is finite, within [`MAX_GAIN`] and symmetric (no sign requirement).
///
/// # Errors
/// [`Error::NonFinite`], [`Error::InvalidParameter`], [`Error::NotSymmetric`].
pub fn check_symmetric<const N: usize>(what: &'static str, k: &SMatrix<f64, N, N>) -> Result<()> {
    scaled_symmetric(what, k).map(|_| ())
}

/// The first half of the matrix rule: every entry finite, none beyond [`MAX_GAIN`], then
/// symmetry of `k` scaled so that its largest entry is at most 1 (no sum of it can
/// overflow). The scaled matrix and the scale.
fn scaled_symmetric<const N: usize>(
    what: &'static str,
    k: &SMatrix<f64, N, N>,
) -> Result<(SMatrix<f64, N, N>, f64)> {
    if !k.iter().all(|x| x.is_finite()) {
        return Err(Error::NonFinite { what });
    }
    let big = k.amax();
    if big > MAX_GAIN {
        return Err(Error::InvalidParameter {
            what,
            reason: "an entry is larger than 1e12 (valid::MAX_GAIN)",
        });
    }
    let scale = big.max(1.0);
    let unit = k / scale;
    if (unit - unit.transpose()).amax() > MATRIX_TOL {
        return Err(Error::NotSymmetric { what });
    }
    Ok((unit, scale))
}

/// The unit quaternion of `[x, y, z, w]`: finite, not zero, normalised without overflow; one
/// of unit norm within 1e-12 is kept as it is, bit for bit.
///
/// # Errors
/// [`Error::NonFinite`]; [`Error::InvalidParameter`] for a zero quaternion.
pub fn unit_quaternion(what: &'static str, xyzw: [f64; 4]) -> Result<UnitQuaternion<f64>> {
    let [x, y, z, w] = xyzw;
    if !xyzw.iter().all(|c| c.is_finite()) {
        return Err(Error::NonFinite { what });
    }
    let q = Quaternion::new(w, x, y, z);
    let n2 = q.norm_squared();
    if n2.is_finite() && math::abs(n2 - 1.0) <= 1e-12 {
        return Ok(UnitQuaternion::new_unchecked(q));
    }
    let scale = xyzw.iter().fold(0.0_f64, |m, c| m.max(math::abs(*c)));
    let scaled = q / scale;
    let n = scaled.norm();
    // `scale` is 0 for the zero quaternion; a denormal one may leave `n` at zero or NaN.
    if !(scale > 0.0 && n > 0.0 && n.is_finite()) {
        return Err(Error::InvalidParameter {
            what,
            reason: "a quaternion must not be zero (expected a unit quaternion x, y, z, w)",
        });
    }
    Ok(UnitQuaternion::new_unchecked(scaled / n))
}

/// Check that a pose is finite, its quaternion of unit norm (within [`UNIT_TOL`]) and its
/// translation within [`MAX_REFERENCE`].
///
/// # Errors
/// [`Error::NonFinite`], [`Error::InvalidParameter`].
pub fn check_pose(what: &'static str, pose: &Isometry3<f64>) -> Result<()> {
    if !pose_is_finite(pose) {
        return Err(Error::NonFinite { what });
    }
    check_pose_shape(what, pose)
}

/// Check a finite pose's shape: a quaternion of unit norm (within [`UNIT_TOL`]) and a
/// translation within [`MAX_REFERENCE`]. A pose with a non-finite number passes (the laws'
/// NaN policy decides what happens to it).
///
/// # Errors
/// [`Error::InvalidParameter`].
pub fn check_pose_shape(what: &'static str, pose: &Isometry3<f64>) -> Result<()> {
    if !pose_is_finite(pose) {
        return Ok(());
    }
    check_unit(what, pose)?;
    check_magnitude(what, pose.translation.vector.as_slice())
}

/// `true` if every number of `pose` is finite.
pub(crate) fn pose_is_finite(pose: &Isometry3<f64>) -> bool {
    let (p, q) = (&pose.translation.vector, &pose.rotation.coords);
    crate::error::all_finite(&[p.x, p.y, p.z, q.x, q.y, q.z, q.w])
}

fn check_unit(what: &'static str, pose: &Isometry3<f64>) -> Result<()> {
    let c = &pose.rotation.coords;
    // Finite components above 1e154 would overflow the squared norm: test the largest first.
    let big = c.amax();
    if big > 2.0 || math::abs(c.norm_squared() - 1.0) > 2.0 * UNIT_TOL {
        return Err(Error::InvalidParameter {
            what,
            reason: "the pose's quaternion must have unit norm (within 1e-6)",
        });
    }
    Ok(())
}

/// Check that every finite entry of `s` is within [`MAX_REFERENCE`] (non-finite entries are
/// left to the NaN policy).
///
/// # Errors
/// [`Error::InvalidParameter`].
pub fn check_magnitude(what: &'static str, s: &[f64]) -> Result<()> {
    // On the magnitude's bits (sign cleared) a finite number beyond MAX_REFERENCE lies
    // strictly between MAX_REFERENCE's bits and +∞'s: one wrapping unsigned comparison per
    // number, branch-free (it runs on every reference of every control period).
    const SIGN: u64 = 1 << 63;
    const INFINITY: u64 = 0x7ff0_0000_0000_0000;
    let low = MAX_REFERENCE.to_bits() + 1;
    let beyond = s.iter().fold(false, |any, x| {
        let m = x.to_bits() & !SIGN;
        any | (m.wrapping_sub(low) < INFINITY - low)
    });
    if beyond {
        return Err(Error::InvalidParameter {
            what,
            reason: "an entry is larger than 1e6 in SI units (valid::MAX_REFERENCE)",
        });
    }
    Ok(())
}

/// Check a time step: finite, positive and at most [`MAX_DT`] \[s\].
///
/// # Errors
/// [`Error::InvalidParameter`] naming `dt`.
#[inline]
pub fn check_dt(dt: f64) -> Result<()> {
    if dt > 0.0 && dt <= MAX_DT {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            what: "dt",
            reason: "must be positive, finite and at most 1 s (valid::MAX_DT) [s]",
        })
    }
}

/// Check a bound: positive, or `+∞` for none.
///
/// # Errors
/// [`Error::InvalidParameter`] for NaN, `−∞`, zero or a negative bound.
pub fn check_bound(what: &'static str, x: f64) -> Result<()> {
    if x > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            what,
            reason: "must be positive, or +∞ for none (NaN, −∞ and negative bounds are refused)",
        })
    }
}
