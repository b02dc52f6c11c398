//! Composite-rigid-body algorithm (mass matrix) and forward dynamics.

use super::kinematics::ensure_kinematics;
use super::linalg::{cholesky, solve_lower, solve_upper_transposed};
use super::rnea::{motion_subspace_with, nonlinear_effects, update_inertias};
use super::spatial_inertia::{dot6, dot6_with, CentroidalInertia, SpatialInertia};
use crate::error::{check_finite, check_len, check_result, Result};
use crate::eval::{Eval, Plain};
use crate::model::pose::Pose;
use crate::model::Joint;
use crate::model::{Data, Model};
use crate::Vector6;
use crate::MAX_NV;
use nalgebra::Vector3;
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
    let m = mass.as_mut_slice();
    if model.chain {
        let kin = (&axis[..nv], &body[..nv]);
        chain_mass_matrix(joints, kin, &inertia[..nv], &mut subspace[..nv], m);
    } else {
        fill_subspaces::<Plain>(joints, (&axis[..nv], &body[..nv]), &mut subspace[..nv]);
        let s = &subspace[..nv];
        for c in 0..nv {
            m[c * MAX_NV..c * MAX_NV + nv].fill(0.0);
        }
        composite_inertias(joints, &inertia[..nv], &mut composite[..nv]);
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
        }
    }
    if model.prismatic {
        for c in 0..nv {
            check_result("mass matrix", &data.mass.column(c).as_slice()[..nv])?;
        }
    }
    Ok(())
}

/// Every subtree's composite inertia `Iᶜ_i` (world origin), children before parents.
pub(crate) fn composite_inertias(
    joints: &[Joint],
    inertia: &[CentroidalInertia],
    composite: &mut [SpatialInertia],
) {
    for (ci, bi) in composite.iter_mut().zip(inertia) {
        *ci = bi.spatial();
    }
    for i in (0..joints.len()).rev() {
        if let Some(p) = joints[i].parent {
            let c = composite[i];
            composite[p].add_assign(&c);
        }
    }
}

/// Every joint's motion subspace `S_i` in world coordinates.
#[inline(always)]
fn fill_subspaces<M: Eval>(
    joints: &[Joint],
    (axis, body): (&[Vector3<f64>], &[Pose]),
    subspace: &mut [Vector6],
) {
    for (i, j) in joints.iter().enumerate() {
        subspace[i] = motion_subspace_with::<M>(j.kind, &axis[i], &body[i].p);
    }
}

crate::eval::eval_dispatch! {
    fn chain_mass_matrix(
        joints: &[Joint],
        kin: (&[Vector3<f64>], &[Pose]),
        inertia: &[CentroidalInertia],
        subspace: &mut [Vector6],
        m: &mut [f64],
    ) = chain_columns;
}

/// A chain's mass matrix: every joint before `i` is its ancestor, so the subtree inertia is
/// a running sum and column `i` above the diagonal is one contiguous range.
#[inline(always)]
fn chain_columns<M: Eval>(
    joints: &[Joint],
    kin: (&[Vector3<f64>], &[Pose]),
    inertia: &[CentroidalInertia],
    subspace: &mut [Vector6],
    m: &mut [f64],
) {
    fill_subspaces::<M>(joints, kin, subspace);
    let s = &subspace[..joints.len()];
    let mut c = SpatialInertia::ZERO;
    for i in (0..s.len()).rev() {
        c.add_assign(&inertia[i].spatial_with::<M>());
        let f = c.apply_with::<M>(&s[i]);
        // Column i above the diagonal and, mirrored, row i left of it.
        let (left, right) = m.split_at_mut(i * MAX_NV);
        let column = &mut right[..MAX_NV];
        column[i] = dot6_with::<M>(&s[i], &f) + joints[i].armature;
        let rows = left.chunks_exact_mut(MAX_NV).zip(&mut column[..i]);
        for ((col_j, m_ji), sj) in rows.zip(&s[..i]) {
            *m_ji = dot6_with::<M>(sj, &f);
            col_j[i] = *m_ji;
        }
    }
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

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::algo::kinematics::body_poses;
    use crate::algo::rnea::world_inertias;
    use crate::model::{Inertia, JointKind, ModelBuilder};
    use crate::random::SplitMix64;
    use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion};
    use std::format;
    use std::vec::Vec;

    /// A 7-joint chain with every axis kind (x, −y, z, general), or all about +z (the
    /// kinematics' z-chain path), random placements and inertias.
    fn chain(r: &mut SplitMix64, all_z: bool) -> Model {
        let mut b = ModelBuilder::new("chain");
        let unit = |r: &mut SplitMix64| {
            Vector3::new(r.normal(), r.normal(), r.normal()).normalize() * r.range(0.2, 3.0)
        };
        for i in 0..7 {
            let mixed = [
                Vector3::x(),
                -Vector3::y(),
                Vector3::z(),
                unit(r).normalize(),
            ];
            let axis = if all_z { Vector3::z() } else { mixed[i % 4] };
            let t = Translation3::new(r.range(-0.3, 0.3), r.range(-0.3, 0.3), r.range(-0.3, 0.3));
            let place = Isometry3::from_parts(t, UnitQuaternion::from_scaled_axis(unit(r)));
            let parent = i.checked_sub(1);
            let j = b
                .add_joint(&format!("j{i}"), parent, JointKind::Revolute, axis, place)
                .unwrap();
            let rot = UnitQuaternion::from_scaled_axis(unit(r)).to_rotation_matrix();
            let d = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)) * r.range(0.5, 2.0);
            let i_c = rot.matrix() * d * rot.matrix().transpose();
            let com = Vector3::new(r.range(-0.1, 0.1), r.range(-0.1, 0.1), r.range(0.0, 0.3));
            let inertia = Inertia::new(r.range(0.2, 3.0), com, 0.5 * (i_c + i_c.transpose()));
            b.set_inertia(j, inertia.unwrap()).unwrap();
        }
        b.build().unwrap()
    }

    /// The mass matrix by kernel `E` alone: poses, world inertias, chain columns.
    fn mass_by<E: Eval>(model: &Model, q: &[f64]) -> Vec<f64> {
        let mut data = Data::new(model);
        let nv = model.nv;
        body_poses::<E>(model, &mut data, q);
        world_inertias::<E>(model, &mut data);
        let kin = (&data.axis[..nv], &data.body[..nv]);
        let (joints, inertia) = (&model.joints[..nv], &data.inertia[..nv]);
        chain_columns::<E>(
            joints,
            kin,
            inertia,
            &mut data.subspace[..nv],
            data.mass.as_mut_slice(),
        );
        (0..nv * nv).map(|k| data.mass[(k % nv, k / nv)]).collect()
    }

    /// `crba` runs the fused kernels where the CPU has FMA and the plain ones elsewhere —
    /// bit for bit — and the two agree to rounding (large angles included, which take the
    /// lanes' fallback).
    #[test]
    fn dispatch_runs_the_cpus_kernel_and_both_kernels_agree() {
        let mut r = SplitMix64::new(11);
        for case in 0..50 {
            let model = chain(&mut r, case % 2 == 0);
            assert!(model.chain && model.z_chain == (case % 2 == 0));
            let spread = if case % 10 == 9 { 3.0e5 } else { 4.0 };
            let q: Vec<f64> = (0..7).map(|_| r.range(-spread, spread)).collect();
            let (plain, fused) = (
                mass_by::<Plain>(&model, &q),
                mass_by::<crate::eval::Fused>(&model, &q),
            );
            let mut data = Data::new(&model);
            let got = crba(&model, &mut data, &q).unwrap();
            let got: Vec<f64> = (0..49).map(|k| got[(k % 7, k / 7)]).collect();
            #[cfg(target_arch = "x86_64")]
            let want = if crate::eval::fused_available() {
                &fused
            } else {
                &plain
            };
            #[cfg(not(target_arch = "x86_64"))]
            let want = &fused;
            assert_eq!(&got, want, "case {case}: crba did not run the CPU's kernel");
            let scale = plain.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
            for (a, b) in plain.iter().zip(&fused) {
                assert!((a - b).abs() <= 1e-13 * scale, "case {case}: {a} vs {b}");
            }
        }
    }
}
