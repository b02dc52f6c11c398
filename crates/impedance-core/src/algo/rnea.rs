//! Recursive Newton–Euler: inverse dynamics, gravity, Coriolis/centrifugal terms.

use super::kinematics::{ensure_kinematics, origin};
use super::spatial_inertia::{cross_motion, cross_with, dot6, join, CentroidalInertia};
use crate::error::{check_finite, check_len, check_result, Result};
use crate::eval::{Eval, Plain};
use crate::model::{Data, JointKind, Model};
use crate::Vector6;
use nalgebra::Vector3;

/// Motion subspace of a joint with world axis `a` through the world point `o`, in world
/// coordinates at the world origin: `[o × a; a]` (revolute) or `[a; 0]` (prismatic).
#[inline(always)]
pub(crate) fn motion_subspace(kind: JointKind, a: &Vector3<f64>, o: &Vector3<f64>) -> Vector6 {
    motion_subspace_with::<Plain>(kind, a, o)
}

/// [`motion_subspace`] with its cross product evaluated by `M`.
#[inline(always)]
pub(crate) fn motion_subspace_with<M: Eval>(
    kind: JointKind,
    a: &Vector3<f64>,
    o: &Vector3<f64>,
) -> Vector6 {
    match kind {
        JointKind::Prismatic => join(a, &Vector3::zeros()),
        _ => join(&cross_with::<M>(o, a), a),
    }
}

/// Every body's mass, world centre of mass and world-axes inertia (cached with the
/// kinematics).
pub(crate) fn update_inertias(model: &Model, data: &mut Data) {
    if data.inertia_valid && data.inertia_key == model.inertia_key {
        return;
    }
    rotate_inertias(model, data);
    data.inertia_valid = true;
    data.inertia_key = model.inertia_key;
}

#[inline(always)]
pub(super) fn world_inertias<M: Eval>(model: &Model, data: &mut Data) {
    for i in 0..model.nv {
        let ine = &model.joints[i].inertia;
        let x = &data.body[i];
        data.inertia[i] = CentroidalInertia {
            m: ine.mass,
            c: x.transform_point_with::<M>(&ine.com),
            i: model.joints[i].inertia_factor.rotated_with::<M>(&x.r),
        };
    }
}

crate::eval::eval_dispatch! {
    fn rotate_inertias(model: &Model, data: &mut Data) = world_inertias;
}

/// Body `i` of RNEA's forward pass from its parent's spatial velocity and acceleration:
/// stores its motion subspace and the force its motion takes, returns its own `(v, a)`.
#[inline(always)]
fn forward_step(
    model: &Model,
    data: &mut Data,
    i: usize,
    v_p: &Vector6,
    a_p: &Vector6,
    (qd_i, qdd_i): (f64, f64),
) -> (Vector6, Vector6) {
    let s = motion_subspace(model.joints[i].kind, &data.axis[i], &data.body[i].p);
    data.subspace[i] = s;
    let sv = s * qd_i;
    let v = v_p + sv;
    let a = a_p + s * qdd_i + cross_motion(&v, &sv);
    data.f[i] = data.inertia[i].force(&v, &a);
    (v, a)
}

/// The RNEA passes. `qdd = None` means zero acceleration.
fn rnea_impl(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    with_gravity: bool,
) -> Result<()> {
    ensure_kinematics(model, data, q)?;
    let nv = model.nv;
    if let Some(qd) = qd {
        check_len("qd", qd, nv)?;
        check_finite("qd", qd)?;
    }
    if let Some(qdd) = qdd {
        check_len("qdd", qdd, nv)?;
        check_finite("qdd", qdd)?;
    }
    update_inertias(model, data);
    let a0 = if with_gravity {
        join(&(-model.gravity), &Vector3::zeros())
    } else {
        Vector6::zeros()
    };
    let joint_rates = |i: usize| (qd.map_or(0.0, |v| v[i]), qdd.map_or(0.0, |v| v[i]));
    if model.chain {
        // A chain's parent is the previous body: velocity and acceleration carry over in
        // registers, and the transmitted force is a running sum.
        let (mut v, mut a) = (Vector6::zeros(), a0);
        for i in 0..nv {
            (v, a) = forward_step(model, data, i, &v, &a, joint_rates(i));
        }
        let mut f = Vector6::zeros();
        for i in (0..nv).rev() {
            f += data.f[i];
            let qdd_i = joint_rates(i).1;
            data.tau[i] = dot6(&data.subspace[i], &f) + model.joints[i].armature * qdd_i;
        }
    } else {
        for i in 0..nv {
            let (v_p, a_p) = match model.joints[i].parent {
                Some(p) => (data.v[p], data.a[p]),
                None => (Vector6::zeros(), a0),
            };
            (data.v[i], data.a[i]) = forward_step(model, data, i, &v_p, &a_p, joint_rates(i));
        }
        for i in (0..nv).rev() {
            let qdd_i = joint_rates(i).1;
            data.tau[i] = dot6(&data.subspace[i], &data.f[i]) + model.joints[i].armature * qdd_i;
            if let Some(p) = model.joints[i].parent {
                let fi = data.f[i];
                data.f[p] += fi;
            }
        }
    }
    check_result("inverse dynamics", &data.tau.as_slice()[..nv])
}

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (all `nv`-long) [N·m or N].
///
/// Armature (if the model has any) is included as `armature ⊙ q̈`; URDF damping and
/// friction are not (they belong to the plant, see `impedance-sim`).
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch),
/// [`Error::NonFinite`](crate::Error::NonFinite).
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'d [f64]> {
    rnea_impl(model, data, q, Some(qd), Some(qdd), true)?;
    Ok(data.tau())
}

/// Nonlinear effects `C(q, q̇) q̇ + g(q)` [N·m or N].
///
/// # Errors
/// As [`rnea`].
pub fn nonlinear_effects<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d [f64]> {
    rnea_impl(model, data, q, Some(qd), None, true)?;
    Ok(data.tau())
}

/// Coriolis and centrifugal torques `C(q, q̇) q̇` [N·m or N].
///
/// # Errors
/// As [`rnea`].
pub fn coriolis<'d>(model: &Model, data: &'d mut Data, q: &[f64], qd: &[f64]) -> Result<&'d [f64]> {
    rnea_impl(model, data, q, Some(qd), None, false)?;
    Ok(data.tau())
}

/// Gravity torques `g(q)` [N·m or N]: the torques that hold the arm still.
///
/// Computed without the full RNEA: with subtree masses `m_i` and first moments `h_i = Σ m c`,
/// `g_i = a_i · ((h_i − m_i o_i) × (−g))` for a revolute joint and `a_i · (−m_i g)` for a
/// prismatic one. Equals `rnea(q, 0, 0)` (tested).
///
/// # Errors
/// As [`rnea`].
pub fn gravity<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d [f64]> {
    ensure_kinematics(model, data, q)?;
    let nv = model.nv;
    let minus_g = -model.gravity;
    // g_i from the subtree's mass m and first moment h.
    let torque = |data: &Data, i: usize, m: f64, h: &Vector3<f64>| {
        let a = data.axis[i];
        match model.joints[i].kind {
            JointKind::Prismatic => a.dot(&minus_g) * m,
            _ => a.dot(&(h - origin(data, i) * m).cross(&minus_g)),
        }
    };
    let moment = |data: &Data, i: usize| {
        let ine = model.gravity_inertia(i);
        (ine.mass, data.body[i].transform_point(&ine.com) * ine.mass)
    };
    if model.chain {
        // The subtree of a chain's body is the bodies after it: running sums.
        let (mut m, mut h) = (0.0, Vector3::zeros());
        for i in (0..nv).rev() {
            let (m_i, h_i) = moment(data, i);
            m += m_i;
            h += h_i;
            data.gravity[i] = torque(data, i, m, &h);
        }
    } else {
        for i in 0..nv {
            (data.subtree_mass[i], data.subtree_moment[i]) = moment(data, i);
        }
        for i in (0..nv).rev() {
            let (m, h) = (data.subtree_mass[i], data.subtree_moment[i]);
            data.gravity[i] = torque(data, i, m, &h);
            if let Some(p) = model.joints[i].parent {
                data.subtree_mass[p] += m;
                data.subtree_moment[p] += h;
            }
        }
    }
    if model.prismatic {
        check_result("gravity", &data.gravity.as_slice()[..nv])?;
    }
    Ok(data.gravity_torque())
}
