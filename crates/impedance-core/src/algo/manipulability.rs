//! Yoshikawa's manipulability `w(q) = √det(J Jᵀ)` of a frame (world-aligned Jacobian, linear
//! first) and its exact gradient `∂w/∂q`.
//!
//! `∂w/∂q_i = w · tr((J Jᵀ)⁻¹ (∂J/∂q_i) Jᵀ) = w · Σ_k ((J Jᵀ)⁻¹ J_k) · ∂J_k/∂q_i`, with the
//! Jacobian's derivative in closed form along the frame's chain (`a` axes, `o` joint origins,
//! `p` the frame origin, all world axes): a revolute joint `i` turns every column below it,
//! `∂J_k/∂q_i = a_i × J_k` (both halves), and moves the frame for the columns at or above it,
//! `∂J_k/∂q_i = [a_k × (a_i × (p − o_i)); 0]` for a revolute `k` (0 for a prismatic one); a
//! prismatic joint `i` changes only the revolute columns at or above it, `[a_k × a_i; 0]`.

use super::jacobian::world_jacobian;
use super::kinematics::{frame_pose, origin};
use super::linalg::Chol6;
use crate::error::Result;
use crate::model::{Data, FrameId, JointKind, Model};
use crate::{Jacobian, JointVector, Matrix6, Vector6, MAX_NV};
use nalgebra::Vector3;

/// `(w, ∂w/∂q)` of `frame` at `q`: the manipulability √det(J Jᵀ) of its world-aligned 6 × nv
/// Jacobian and its gradient (`nv` entries; the rest zero). At a singular configuration
/// (`J Jᵀ` not positive definite, fewer than six joints included) `w = 0` and the gradient is
/// zero: the measure has no gradient there to climb.
///
/// # Errors
/// As [`frame_jacobian`](crate::frame_jacobian).
pub fn manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
) -> Result<(f64, JointVector)> {
    let nv = model.nv;
    let mut jac = Jacobian::zeros();
    world_jacobian(model, data, q, frame, &mut jac)?;
    let mut grad = JointVector::zeros();
    let mut a = Matrix6::zeros();
    for k in 0..nv {
        let c = jac.fixed_view::<6, 1>(0, k);
        a += c * c.transpose();
    }
    let Some(chol) = Chol6::new(&a) else {
        return Ok((0.0, grad));
    };
    let w = chol.sqrt_det();
    // B_k = (J Jᵀ)⁻¹ J_k, and the chain from the root down to the frame.
    let col = |k: usize| -> Vector6 { jac.fixed_view::<6, 1>(0, k).into_owned() };
    let mut b = [Vector6::zeros(); MAX_NV];
    for (k, bk) in b.iter_mut().enumerate().take(nv) {
        *bk = chol.solve(&col(k));
    }
    let f = model.frame(frame)?;
    let p = frame_pose(data, f).p;
    let mut path = [0usize; MAX_NV];
    let mut n = 0;
    let mut j = f.parent;
    while let Some(i) = j {
        path[n] = i;
        n += 1;
        j = model.joints[i].parent;
    }
    let path = &mut path[..n];
    path.reverse();
    let lin = |v: Vector3<f64>| Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
    for (di, &i) in path.iter().enumerate() {
        let a_i = data.axis[i];
        let revolute_i = model.joints[i].kind != JointKind::Prismatic;
        let moves_p = a_i.cross(&(p - origin(data, i)));
        let mut g = 0.0;
        for (dk, &k) in path.iter().enumerate() {
            let a_k = data.axis[k];
            let revolute_k = model.joints[k].kind != JointKind::Prismatic;
            let d_jk = match (revolute_i, dk > di, revolute_k) {
                // Below a revolute joint every column turns with it.
                (true, true, _) => {
                    let c = col(k);
                    let (l, w) = (
                        Vector3::new(c[0], c[1], c[2]),
                        Vector3::new(c[3], c[4], c[5]),
                    );
                    let (dl, dw) = (a_i.cross(&l), a_i.cross(&w));
                    Vector6::new(dl.x, dl.y, dl.z, dw.x, dw.y, dw.z)
                }
                // At or above it only the frame origin moves.
                (true, false, true) => lin(a_k.cross(&moves_p)),
                (false, false, true) => lin(a_k.cross(&a_i)),
                _ => continue,
            };
            g += b[k].dot(&d_jk);
        }
        grad[i] = w * g;
    }
    crate::error::check_result("manipulability gradient", &grad.as_slice()[..nv])?;
    Ok((w, grad))
}
