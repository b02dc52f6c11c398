//! Operational-space inertia `Λ = (J M⁻¹ Jᵀ)⁻¹`.

use super::crba::compute_mass_matrix;
use super::jacobian::{frame_jacobian, ReferenceFrame};
use super::linalg::{cholesky, solve_lower, Chol6};
use crate::error::{Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::{Jacobian, Matrix6, MAX_NV};

/// Operational-space (task) inertia `Λ(q) = (J M⁻¹ Jᵀ)⁻¹` (6 × 6) of `frame`, with `J` the
/// frame Jacobian in the given reference axes.
///
/// # Errors
/// [`Error::Singular`] when `J` has rank < 6 (fewer than 6 DOF, or a singular
/// configuration) or `M` is singular; plus the errors of [`frame_jacobian`].
pub fn operational_space_inertia(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
) -> Result<Matrix6> {
    let nv = model.nv;
    let mut jac = Jacobian::zeros();
    frame_jacobian(model, data, q, frame, reference, &mut jac)?;
    compute_mass_matrix(model, data, q)?;
    cholesky("mass matrix", &data.mass, nv, &mut data.chol)?;
    let a = inverse_task_inertia(data, &jac, nv);
    // Reject near-rank-deficient J (the reference data uses cond(J) < 1e4, i.e. a ratio of
    // eigenvalues of J M⁻¹ Jᵀ above ~1e-8 scaled by M).
    let chol = Chol6::new(&a).ok_or(Error::Singular {
        what: "J M⁻¹ Jᵀ"
    })?;
    if !(chol.min_diagonal() > 1e-7 * chol.max_diagonal()) {
        return Err(Error::Singular {
            what: "J M⁻¹ Jᵀ"
        });
    }
    data.lambda = chol.inverse();
    crate::error::check_result("operational-space inertia", data.lambda.as_slice())?;
    Ok(data.lambda)
}

/// `J M⁻¹ Jᵀ` (6 × 6) from the Cholesky factor of `M` in `data.chol` (`nv` joints): with
/// `Y = L⁻¹ Jᵀ`, one column per task row, `J M⁻¹ Jᵀ = Yᵀ Y`.
pub(crate) fn inverse_task_inertia(data: &Data, jac: &Jacobian, nv: usize) -> Matrix6 {
    let mut y = [[0.0; MAX_NV]; 6];
    for (r, yr) in y.iter_mut().enumerate() {
        for c in 0..nv {
            yr[c] = jac[(r, c)];
        }
        solve_lower(&data.chol, nv, &mut yr[..nv]);
    }
    let mut a = Matrix6::zeros();
    for r in 0..6 {
        for c in r..6 {
            let v: f64 = (0..nv).map(|k| y[r][k] * y[c][k]).sum();
            a[(r, c)] = v;
            a[(c, r)] = v;
        }
    }
    a
}
