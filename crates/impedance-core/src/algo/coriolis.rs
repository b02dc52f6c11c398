//! The Coriolis matrix `C(q, q̇)` with `Ṁ − 2C` skew-symmetric.

use super::crba::{composite_inertias, compute_mass_matrix};
use super::kinematics::ensure_kinematics;
use super::rnea::update_inertias;
use super::spatial_inertia::{
    cross_force_bar_matrix, cross_force_matrix, cross_motion, cross_motion_matrix,
};
use crate::error::{check_finite, check_len, Result};
use crate::model::{Data, Model};
use crate::{Matrix6, Vector6, MAX_NV};
use nalgebra::{Const, DMatrixView, U1};

/// Coriolis matrix `C(q, q̇)` (`nv × nv`) such that `C q̇` are the Coriolis and centrifugal
/// torques and `Ṁ = C + Cᵀ` (so `Ṁ − 2C` is skew-symmetric).
///
/// Uses the body-level factorisation of Echeandia & Wensing (2021):
/// `C = Σ_i J_iᵀ (I_i J̇_i + B_i J_i)` with
/// `B_i = ½ ((V_i ×*) I_i + ((I_i V_i) ×̄*) − I_i (V_i ×))`, accumulated over subtrees in
/// world coordinates: for `a` an ancestor-or-self of `d`,
/// `C_da = S_d · (Iᶜ_d Ṡ_a + Bᶜ_d S_a)` and `C_ad = S_a · (Iᶜ_d Ṡ_d + Bᶜ_d S_d)`,
/// `Ṡ_j = V_j × S_j`.
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch),
/// [`Error::NonFinite`](crate::Error::NonFinite).
pub fn coriolis_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<DMatrixView<'d, f64, U1, Const<MAX_NV>>> {
    ensure_kinematics(model, data, q)?;
    let nv = model.nv;
    check_len("qd", qd, nv)?;
    check_finite("qd", qd)?;
    update_inertias(model, data);
    // Motion subspaces (shared with CRBA), composite inertias and body velocities.
    compute_mass_matrix(model, data, q)?;
    let joints = &model.joints[..nv];
    composite_inertias(joints, &data.inertia[..nv], &mut data.composite[..nv]);
    let mut s = [Vector6::zeros(); MAX_NV];
    let mut s_dot = [Vector6::zeros(); MAX_NV];
    for i in 0..nv {
        s[i] = data.subspace[i];
        let v_p = model.joints[i]
            .parent
            .map_or(Vector6::zeros(), |p| data.v[p]);
        data.v[i] = v_p + s[i] * qd[i];
        s_dot[i] = cross_motion(&data.v[i], &s[i]);
        let ine = data.inertia[i].spatial();
        let im = ine.matrix();
        let iv = ine.apply(&data.v[i]);
        data.b_composite[i] = 0.5
            * (cross_force_matrix(&data.v[i]) * im + cross_force_bar_matrix(&iv)
                - im * cross_motion_matrix(&data.v[i]));
    }
    for i in (0..nv).rev() {
        if let Some(p) = model.joints[i].parent {
            let b = data.b_composite[i];
            data.b_composite[p] += b;
        }
    }
    // Only the n × n block is read (`coriolis_matrix()` is that view).
    data.coriolis.view_mut((0, 0), (nv, nv)).fill(0.0);
    for d in 0..nv {
        let ic = data.composite[d];
        let bc: Matrix6 = data.b_composite[d];
        let own = ic.apply(&s_dot[d]) + bc * s[d];
        let mut k = Some(d);
        while let Some(a) = k {
            data.coriolis[(d, a)] = s[d].dot(&(ic.apply(&s_dot[a]) + bc * s[a]));
            if a != d {
                data.coriolis[(a, d)] = s[a].dot(&own);
            }
            k = model.joints[a].parent;
        }
    }
    for c in 0..nv {
        crate::error::check_result("Coriolis matrix", &data.coriolis.column(c).as_slice()[..nv])?;
    }
    Ok(data.coriolis_matrix())
}
