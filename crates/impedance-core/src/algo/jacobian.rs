//! Frame Jacobians and the Jacobian time derivative times `q̇`.

use super::kinematics::{ensure_kinematics, frame_pose, origin};
use crate::error::{check_finite, check_len, check_result, Result};
use crate::model::pose::mul3v;
use crate::model::{Data, FrameId, JointKind, Model};
use crate::{Jacobian, Vector6};
use nalgebra::Vector3;

/// In which axes a frame Jacobian (or a frame velocity/acceleration) is expressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceFrame {
    /// Velocity of the frame origin and angular velocity, both in world (root) axes
    /// (Pinocchio `LOCAL_WORLD_ALIGNED`).
    #[default]
    WorldAligned,
    /// The same twist expressed in the frame's own axes (Pinocchio `LOCAL`).
    Local,
}

/// [`frame_jacobian`] in world-aligned axes, the laws' Jacobian.
///
/// # Errors
/// As [`frame_jacobian`].
#[inline]
pub(crate) fn world_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    jac: &mut Jacobian,
) -> Result<()> {
    jacobian_in::<false>(model, data, q, frame, jac)
}

/// Geometric Jacobian of `frame` at configuration `q`, written into `jac` (6 × `MAX_NV`;
/// the first `nv` columns are meaningful, the rest are zeroed). Rows are linear first:
/// `[v; ω] = J q̇`, with `v` the velocity of the frame origin.
///
/// Column `k` for a revolute ancestor joint is `[a_k × (p_F − o_k); a_k]`, for a prismatic
/// one `[a_k; 0]` (world axes; rotated into the frame for [`ReferenceFrame::Local`]).
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch),
/// [`Error::NonFinite`](crate::Error::NonFinite),
/// [`Error::InvalidIndex`](crate::Error::InvalidIndex).
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
    jac: &mut Jacobian,
) -> Result<()> {
    match reference {
        ReferenceFrame::WorldAligned => jacobian_in::<false>(model, data, q, frame, jac),
        ReferenceFrame::Local => jacobian_in::<true>(model, data, q, frame, jac),
    }
}

/// [`frame_jacobian`] in the frame's own axes (`LOCAL`) or world-aligned ones: one copy per
/// axes, so the laws' world-aligned Jacobian is compiled for them alone.
#[inline(always)]
fn jacobian_in<const LOCAL: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    jac: &mut Jacobian,
) -> Result<()> {
    let f = model.frame(frame)?;
    ensure_kinematics(model, data, q)?;
    let x_wf = frame_pose(data, f);
    let rt = x_wf.r.transpose();
    let out = jac.as_mut_slice();
    // Only the model's columns: the rest of a law's Jacobian stays as made (zero).
    out[..6 * model.nv].fill(0.0);
    let mut k = f.parent;
    while let Some(i) = k {
        let a = data.axis[i];
        let (v, w) = match model.joints[i].kind {
            JointKind::Prismatic => (a, Vector3::zeros()),
            _ => (a.cross(&(x_wf.p - origin(data, i))), a),
        };
        let (v, w) = if LOCAL {
            (mul3v(&rt, &v), mul3v(&rt, &w))
        } else {
            (v, w)
        };
        let col = &mut out[6 * i..6 * i + 6];
        col[0] = v.x;
        col[1] = v.y;
        col[2] = v.z;
        col[3] = w.x;
        col[4] = w.y;
        col[5] = w.z;
        k = model.joints[i].parent;
    }
    if model.prismatic {
        check_result("Jacobian", &out[..6 * model.nv])
    } else {
        Ok(())
    }
}

/// `J̇(q, q̇)·q̇` of `frame`, linear first (`nv`-long `q`, `qd`).
///
/// * [`ReferenceFrame::WorldAligned`]: the classical acceleration of the frame origin and
///   the angular acceleration when `q̈ = 0`, world axes (Pinocchio's `dJ_lwa·q̇`).
/// * [`ReferenceFrame::Local`]: `d/dt(J_local)·q̇`, i.e. `R_WFᵀ (a − ω × v; α)`.
///
/// # Errors
/// As [`frame_jacobian`].
pub fn frame_jacobian_dot_times_v(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
) -> Result<Vector6> {
    let f = model.frame(frame)?;
    ensure_kinematics(model, data, q)?;
    check_len("qd", qd, model.nv)?;
    check_finite("qd", qd)?;
    let x_wf = frame_pose(data, f);
    let Some(b) = f.parent else {
        return Ok(Vector6::zeros());
    };
    // Angular velocity and origin velocity of every body (forward pass).
    let (omega, vel, body, axis) = (
        &mut *data.omega,
        &mut *data.origin_velocity,
        &*data.body,
        &*data.axis,
    );
    for i in 0..=b {
        let j = &model.joints[i];
        let (w_p, v_p, o_p) = match j.parent {
            Some(p) => (omega[p], vel[p], body[p].p),
            None => (Vector3::zeros(), Vector3::zeros(), body[i].p),
        };
        let a = axis[i];
        let v_o = v_p + w_p.cross(&(body[i].p - o_p));
        match j.kind {
            JointKind::Prismatic => {
                omega[i] = w_p;
                vel[i] = v_o + a * qd[i];
            }
            _ => {
                omega[i] = w_p + a * qd[i];
                vel[i] = v_o;
            }
        }
    }
    let v_f = vel[b] + omega[b].cross(&(x_wf.p - body[b].p));
    let (mut lin, mut ang) = (Vector3::zeros(), Vector3::zeros());
    let mut k = Some(b);
    while let Some(i) = k {
        let a = axis[i];
        let a_dot = omega[i].cross(&a);
        match model.joints[i].kind {
            JointKind::Prismatic => lin += a_dot * qd[i],
            _ => {
                lin += (a_dot.cross(&(x_wf.p - body[i].p)) + a.cross(&(v_f - vel[i]))) * qd[i];
                ang += a_dot * qd[i];
            }
        }
        k = model.joints[i].parent;
    }
    let out = match reference {
        ReferenceFrame::WorldAligned => Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z),
        ReferenceFrame::Local => {
            let l = x_wf.r.tr_mul(&(lin - omega[b].cross(&v_f)));
            let w = x_wf.r.tr_mul(&ang);
            Vector6::new(l.x, l.y, l.z, w.x, w.y, w.z)
        }
    };
    check_result("J̇ q̇", out.as_slice())?;
    Ok(out)
}
