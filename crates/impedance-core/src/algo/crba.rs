//! Composite-rigid-body algorithm (mass matrix) and forward dynamics.

use super::kinematics::ensure_kinematics;
use super::linalg::{cholesky, solve_lower, solve_upper_transposed};
use super::rnea::{motion_subspace, nonlinear_effects, update_inertias};
use super::spatial_inertia::{dot6, SpatialInertia};
use crate::error::{check_finite, check_len, check_result, Result};
use crate::model::{Data, Model};
use crate::MAX_NV;
use nalgebra::{Const, DMatrixView, U1};

/// Joint-space mass matrix `M(q)` (`nv × nv`, full and symmetric), armature included.
///
/// In world coordinates the composite inertia `Iᶜ_i` of a subtree needs no transform, so
/// `M_ii = S_i · Iᶜ_i S_i` and `M_ji = S_j · Iᶜ_i S_i` for every ancestor `j` of `i`.
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch),
/// [`Error::NonFinite`](crate::Error::NonFinite).
pub fn crba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> Result<DMatrixView<'d, f64, U1, Const<MAX_NV>>> {
    compute_mass_matrix(model, data, q)?;
    Ok(data.mass_matrix())
}

pub(crate) fn compute_mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    ensure_kinematics(model, data, q)?;
    update_inertias(model, data);
    let nv = model.nv.min(MAX_NV);
    let joints = &model.joints[..nv];
    let Data {
        body,
        axis,
        inertia,
        composite,
        subspace,
        mass,
        ..
    } = data;
    for i in 0..nv {
        subspace[i] = motion_subspace(joints[i].kind, &axis[i], &body[i].p);
    }
    let s = &subspace[..nv];
    let m = mass.as_mut_slice();
    if model.chain {
        // Every joint before `i` is its ancestor: the subtree inertia is a running sum and
        // column `i` above the diagonal is one contiguous range.
        let mut c = SpatialInertia::ZERO;
        for i in (0..nv).rev() {
            c.add_assign(&inertia[i].spatial());
            composite[i] = c;
            let f = c.apply(&s[i]);
            m[i * MAX_NV + i] = dot6(&s[i], &f) + joints[i].armature;
            for (j, sj) in s[..i].iter().enumerate() {
                let mji = dot6(sj, &f);
                m[i * MAX_NV + j] = mji;
                m[j * MAX_NV + i] = mji;
            }
        }
    } else {
        for c in 0..nv {
            m[c * MAX_NV..c * MAX_NV + nv].fill(0.0);
        }
        for (ci, bi) in composite[..nv].iter_mut().zip(&inertia[..nv]) {
            *ci = bi.spatial();
        }
        for i in (0..nv).rev() {
            let c = composite[i];
            let f = c.apply(&s[i]);
            m[i * MAX_NV + i] = dot6(&s[i], &f) + joints[i].armature;
            let mut k = joints[i].parent;
            while let Some(j) = k {
                let mji = dot6(&s[j], &f);
                m[i * MAX_NV + j] = mji;
                m[j * MAX_NV + i] = mji;
                k = joints[j].parent;
            }
            if let Some(p) = joints[i].parent {
                composite[p].add_assign(&c);
            }
        }
    }
    if model.prismatic {
        for c in 0..nv {
            check_result("mass matrix", &data.mass.column(c).as_slice()[..nv])?;
        }
    }
    Ok(())
}

/// Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` (CRBA + Cholesky), `nv`-long.
///
/// # Errors
/// As [`crba`], plus [`Error::Singular`](crate::Error::Singular) if `M` is not positive
/// definite (a massless chain).
pub fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    let nv = model.nv;
    check_len("tau", tau, nv)?;
    check_finite("tau", tau)?;
    nonlinear_effects(model, data, q, qd)?;
    let mut rhs = [0.0; MAX_NV];
    for i in 0..nv {
        rhs[i] = tau[i] - data.tau[i];
    }
    compute_mass_matrix(model, data, q)?;
    let (mass, chol) = (&data.mass, &mut data.chol);
    cholesky("mass matrix", mass, nv, chol)?;
    solve_lower(&data.chol, nv, &mut rhs[..nv]);
    solve_upper_transposed(&data.chol, nv, &mut rhs[..nv]);
    check_result("forward dynamics", &rhs[..nv])?;
    data.qdd.as_mut_slice()[..nv].copy_from_slice(&rhs[..nv]);
    Ok(data.qdd())
}
