//! The generalized momentum `p = M(q) q̇` and the term `Cᵀ(q, q̇) q̇` of its rate, in one
//! O(n) pass without the mass or Coriolis matrix (what a momentum observer needs each period).
//!
//! With the subtree momenta `H_k = Σ_{i ⪰ k} I_i V_i` (world coordinates, the bodies in the
//! subtree of joint `k`), `p_k = S_k · H_k + a_k q̇_k` (`a_k` the armature), and
//! `(Cᵀ q̇)_k = ∂T/∂q_k = −(S_k × V_λ(k)) · H_k`, `V_λ(k)` the velocity of joint `k`'s parent
//! body: turning joint `k` by `dθ` at fixed `q̇` moves its subtree rigidly, changing each
//! body's `V_i − V_λ(k)` by `S_k × (V_i − V_λ(k)) dθ` and its world inertia by
//! `(S_k ×*) I_i − I_i (S_k ×)`, whose sum in the kinetic energy `T` is that one product.
//! `Cᵀ q̇ = Ṁ q̇ − C q̇` holds for every `C` with `Ṁ = C + Cᵀ`, so it does not depend on
//! which factorisation [`coriolis_matrix`](super::coriolis_matrix) uses.

use super::kinematics::ensure_kinematics;
use super::rnea::{motion_subspace, update_inertias};
use super::spatial_inertia::cross_motion;
use crate::error::{check_finite, check_len, check_result, Result};
use crate::model::{Data, Model};
use crate::{JointVector, Vector6, MAX_NV};

/// `p = M(q) q̇` \[N·m·s or N·s\] and `Cᵀ(q, q̇) q̇` \[N·m or N\] (module docs), `nv` entries
/// each (the rest zero).
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch),
/// [`Error::NonFinite`](crate::Error::NonFinite).
pub fn generalized_momentum(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<(JointVector, JointVector)> {
    ensure_kinematics(model, data, q)?;
    let nv = model.nv;
    check_len("qd", qd, nv)?;
    check_finite("qd", qd)?;
    update_inertias(model, data);
    let mut s = [Vector6::zeros(); MAX_NV];
    let mut v = [Vector6::zeros(); MAX_NV];
    let mut turn = [Vector6::zeros(); MAX_NV];
    let mut h = [Vector6::zeros(); MAX_NV];
    for i in 0..nv {
        let joint = &model.joints[i];
        s[i] = motion_subspace(joint.kind, &data.axis[i], &data.body[i].p);
        let v_parent = joint.parent.map_or(Vector6::zeros(), |p| v[p]);
        v[i] = v_parent + s[i] * qd[i];
        turn[i] = cross_motion(&s[i], &v_parent);
        h[i] = data.inertia[i].spatial().apply(&v[i]);
    }
    for i in (0..nv).rev() {
        if let Some(p) = model.joints[i].parent {
            let hi = h[i];
            h[p] += hi;
        }
    }
    let (mut p, mut ct_qd) = (JointVector::zeros(), JointVector::zeros());
    for k in 0..nv {
        p[k] = s[k].dot(&h[k]) + model.joints[k].armature * qd[k];
        ct_qd[k] = -turn[k].dot(&h[k]);
    }
    check_result("generalized momentum", &p.as_slice()[..nv])?;
    check_result("Cᵀ q̇", &ct_qd.as_slice()[..nv])?;
    Ok((p, ct_qd))
}
