//! Forward kinematics with a cache keyed on `q`.

use crate::error::{check_finite, check_len, Error, Result};
use crate::math;
use crate::model::pose::Pose;
use crate::model::{Data, FrameId, JointKind, Model};
use crate::model::{Frame, FrameKind};
use crate::spatial::exp_so3;
use crate::MAX_NV;
use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::model::Joint;

/// `R · R_axis(θ)` for a joint, using the unit-axis shortcuts.
#[inline(always)]
fn rotate(r: &Matrix3<f64>, j: &Joint, q: f64, sc: (f64, f64)) -> Matrix3<f64> {
    use crate::model::joint::AxisKind;
    match j.axis_kind {
        AxisKind::Z => {
            let (s, c) = sc;
            let (c0, c1) = (r.column(0).into_owned(), r.column(1).into_owned());
            let mut out = *r;
            out.set_column(0, &(c0 * c + c1 * s));
            out.set_column(1, &(c1 * c - c0 * s));
            out
        }
        AxisKind::X => {
            let (s, c) = sc;
            let (c1, c2) = (r.column(1).into_owned(), r.column(2).into_owned());
            let mut out = *r;
            out.set_column(1, &(c1 * c + c2 * s));
            out.set_column(2, &(c2 * c - c1 * s));
            out
        }
        AxisKind::Y => {
            let (s, c) = sc;
            let (c0, c2) = (r.column(0).into_owned(), r.column(2).into_owned());
            let mut out = *r;
            out.set_column(0, &(c0 * c - c2 * s));
            out.set_column(2, &(c0 * s + c2 * c));
            out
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
    // The sines in a pass of their own, before the chain of dependent products: fewer
    // instructions inline, but ≈ 7 % slower measured (the calls then wait on the chain).
    let mut sc = [(0.0, 1.0); MAX_NV];
    for i in 0..nv {
        sc[i] = math::sin_cos(model.joints[i].axis_sign * q[i]);
    }
    for i in 0..nv {
        let j = &model.joints[i];
        let mut x = match j.parent {
            Some(p) => data.body[p].compose(&j.placement),
            None => j.placement,
        };
        match j.kind {
            JointKind::Revolute | JointKind::Continuous => x.r = rotate(&x.r, j, q[i], sc[i]),
            JointKind::Prismatic => x.p += x.r * (j.axis * q[i]),
        }
        data.axis[i] = world_axis(&x.r, j);
        data.body[i] = x;
    }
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
