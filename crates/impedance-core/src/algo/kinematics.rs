//! Forward kinematics with a cache keyed on `q`.

use crate::error::{check_finite, check_len, Error, Result};
use crate::eval::{Eval, BLOCK};
use crate::model::pose::Pose;
use crate::model::{Data, FrameId, JointKind, Model};
use crate::model::{Frame, FrameKind};
use crate::spatial::exp_so3;
use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::model::Joint;

/// Columns `a`, `b` of `R` (those spanning the plane of a unit-axis rotation) after turning
/// by the angle of sine `s` and cosine `c`: `a c + b s` and `b c − a s`.
#[inline(always)]
fn turn<M: Eval>(r: &Matrix3<f64>, a: usize, b: usize, (s, c): (f64, f64)) -> [Vector3<f64>; 2] {
    let (ca, cb) = (r.column(a), r.column(b));
    [
        Vector3::from_fn(|k, _| M::mad(cb[k], s, ca[k] * c)),
        Vector3::from_fn(|k, _| M::mad(-ca[k], s, cb[k] * c)),
    ]
}

/// `R · R_axis(θ)` for a joint, using the unit-axis shortcuts ([`turn`]).
#[inline(always)]
fn rotate<M: Eval>(r: &Matrix3<f64>, j: &Joint, q: f64, sc: (f64, f64)) -> Matrix3<f64> {
    use crate::model::joint::AxisKind;
    match j.axis_kind {
        AxisKind::Z => {
            let [x, y] = turn::<M>(r, 0, 1, sc);
            Matrix3::from_columns(&[x, y, r.column(2).into_owned()])
        }
        AxisKind::X => {
            let [y, z] = turn::<M>(r, 1, 2, sc);
            Matrix3::from_columns(&[r.column(0).into_owned(), y, z])
        }
        AxisKind::Y => {
            let [z, x] = turn::<M>(r, 2, 0, sc);
            Matrix3::from_columns(&[x, r.column(1).into_owned(), z])
        }
        AxisKind::General => r * exp_so3(&(j.axis * q)),
    }
}

/// The joint axis in world coordinates, `R_WB · axis` (a column of `R_WB` for a unit axis).
#[inline(always)]
fn world_axis(r: &Matrix3<f64>, j: &Joint) -> Vector3<f64> {
    use crate::model::joint::AxisKind;
    match j.axis_kind {
        AxisKind::X => r.column(0) * j.axis_sign,
        AxisKind::Y => r.column(1) * j.axis_sign,
        AxisKind::Z => r.column(2) * j.axis_sign,
        AxisKind::General => crate::model::pose::mul3v(r, &j.axis),
    }
}

/// Make the body poses in `data` those of configuration `q` (no-op if already cached).
pub(crate) fn ensure_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    data.check_model(model)?;
    let nv = model.nv;
    check_len("q", q, nv)?;
    if data.kinematics_valid
        && data.q[..nv]
            .iter()
            .zip(q)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    {
        return Ok(());
    }
    check_finite("q", q)?;
    body_poses_dispatch(model, data, q);
    // Only a prismatic joint can carry a body out of range (see `model::bounds`).
    if model.prismatic
        && !data.body[..nv]
            .iter()
            .all(|b| b.p.iter().all(|x| x.is_finite()))
    {
        data.kinematics_valid = false;
        return Err(Error::Overflow {
            what: "forward kinematics",
        });
    }
    data.q[..nv].copy_from_slice(q);
    data.kinematics_valid = true;
    data.frames_valid = false;
    data.inertia_valid = false;
    Ok(())
}

/// Every body's pose and world joint axis, parents first.
#[inline(always)]
pub(super) fn body_poses<M: Eval>(model: &Model, data: &mut Data, q: &[f64]) {
    if model.z_chain && M::CHAIN_IN_REGISTERS {
        return z_chain_poses::<M>(model, data, q);
    }
    let nv = model.nv;
    let mut prev = Pose::IDENTITY;
    // A block of joints' sines at a time, before the block's chain of dependent products.
    for (b, (js, qs)) in model.joints[..nv]
        .chunks(BLOCK)
        .zip(q.chunks(BLOCK))
        .enumerate()
    {
        let mut angle = [0.0; BLOCK];
        for ((a, j), q) in angle.iter_mut().zip(js).zip(qs) {
            *a = j.axis_sign * q;
        }
        let (sin, cos) = M::sin_cos_block(&angle, js.len());
        for (l, j) in js.iter().enumerate() {
            let i = BLOCK * b + l;
            // A chain's parent is the previous body, still in registers: reading it back
            // from `data` would wait on the store.
            let mut x = match j.parent {
                Some(p) if M::CHAIN_IN_REGISTERS && p + 1 == i => {
                    prev.compose_with::<M>(&j.placement)
                }
                Some(p) => data.body[p].compose_with::<M>(&j.placement),
                None => j.placement,
            };
            match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    x.r = rotate::<M>(&x.r, j, q[i], (sin[l], cos[l]));
                }
                JointKind::Prismatic => x.p += x.r * (j.axis * q[i]),
            }
            data.axis[i] = world_axis(&x.r, j);
            data.body[i] = x;
            prev = x;
        }
    }
}

/// [`body_poses`] of a chain of revolute joints about +z (kernels with `CHAIN_IN_REGISTERS`):
/// each body is its parent's pose, the joint's placement and a turn of the first two columns.
#[inline(always)]
fn z_chain_poses<M: Eval>(model: &Model, data: &mut Data, q: &[f64]) {
    let nv = model.nv;
    let mut prev = Pose::IDENTITY;
    for (b, (js, qs)) in model.joints[..nv]
        .chunks(BLOCK)
        .zip(q.chunks(BLOCK))
        .enumerate()
    {
        // A full block is one load; the last may be short.
        let angle: [f64; BLOCK] = qs
            .try_into()
            .unwrap_or_else(|_| core::array::from_fn(|l| qs.get(l).copied().unwrap_or(0.0)));
        let (sin, cos) = M::sin_cos_block(&angle, js.len());
        for (l, j) in js.iter().enumerate() {
            let i = BLOCK * b + l;
            let x = if i == 0 {
                j.placement
            } else {
                prev.compose_with::<M>(&j.placement)
            };
            let [c0, c1] = turn::<M>(&x.r, 0, 1, (sin[l], cos[l]));
            let r = Matrix3::from_columns(&[c0, c1, x.r.column(2).into_owned()]);
            let x = Pose { r, p: x.p };
            data.axis[i] = r.column(2).into_owned();
            data.body[i] = x;
            prev = x;
        }
    }
}

crate::eval::eval_dispatch! {
    fn body_poses_dispatch(
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) = body_poses;
}

/// Pose of `frame` from the cached body poses.
#[inline]
pub(crate) fn frame_pose(data: &Data, frame: &Frame) -> Pose {
    match (frame.parent, frame.kind) {
        (Some(b), FrameKind::Body) => data.body[b],
        (Some(b), _) => data.body[b].compose(&frame.placement),
        (None, _) => frame.placement,
    }
}

/// Forward kinematics: the pose of every body and every frame for configuration `q` (`nv`).
///
/// Read them back with [`Data::body_pose`] and [`Data::frame_pose`].
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `q.len() != nv`,
/// [`Error::NonFinite`](crate::Error::NonFinite), or a `Data` made for another model.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    ensure_kinematics(model, data, q)?;
    if !data.frames_valid {
        for (k, f) in model.frames().iter().enumerate() {
            data.frames[k] = frame_pose(data, f);
        }
        data.frames_valid = true;
    }
    Ok(())
}

/// Pose `X_WF` of one frame for configuration `q` (`nv`).
///
/// # Errors
/// As [`forward_kinematics`], plus [`Error::InvalidIndex`](crate::Error::InvalidIndex).
pub fn frame_placement(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
) -> Result<Isometry3<f64>> {
    let f = model.frame(frame)?;
    ensure_kinematics(model, data, q)?;
    Ok(frame_pose(data, f).to_isometry())
}

/// World position of the origin of body `i` (cached kinematics).
#[inline(always)]
pub(crate) fn origin(data: &Data, i: usize) -> Vector3<f64> {
    data.body[i].p
}
