//! Identities every algorithm must satisfy, on random trees (revolute, continuous,
//! prismatic, general axes, branches, armature) and, with feature `urdf`, on our robots:
//! RNEA = M q̈ + C q̇ + g; CRBA columns from RNEA; M symmetric positive definite;
//! J q̇ and J̇ q̇ against finite differences of FK; Ṁ − 2C skew-symmetric; gravity = RNEA(q,0,0);
//! forward dynamics inverts RNEA; Λ = (J M⁻¹ Jᵀ)⁻¹.

use crate::common;

use common::*;
use impedance_core::random::SplitMix64;
use impedance_core::spatial::log_so3;
use impedance_core::{
    coriolis, coriolis_matrix, crba, forward_dynamics, frame_jacobian, frame_jacobian_dot_times_v,
    frame_placement, generalized_momentum, gravity, operational_space_inertia, rnea, Data,
    Jacobian, Model, ReferenceFrame,
};
use nalgebra::DMatrix;

fn mass(model: &Model, data: &mut Data, q: &[f64]) -> DMatrix<f64> {
    let m = crba(model, data, q).unwrap();
    DMatrix::from_fn(model.nv(), model.nv(), |r, c| m[(r, c)])
}

fn jac(model: &Model, data: &mut Data, q: &[f64], reference: ReferenceFrame) -> DMatrix<f64> {
    let mut j = Jacobian::zeros();
    frame_jacobian(model, data, q, model.ee_frame(), reference, &mut j).unwrap();
    DMatrix::from_fn(6, model.nv(), |r, c| j[(r, c)])
}

fn check_identities(model: &Model, seed: u64) {
    let nv = model.nv();
    let mut r = SplitMix64::new(seed);
    let mut data = Data::new(model);
    for _ in 0..8 {
        let q = random_q(&mut r, nv, 2.5);
        let qd = random_q(&mut r, nv, 1.5);
        let qdd = random_q(&mut r, nv, 2.0);
        let m = mass(model, &mut data, &q);
        let scale = m.amax().max(1.0);
        // M symmetric positive definite.
        assert!((&m - m.transpose()).amax() < 1e-12 * scale, "M symmetric");
        assert!(m.clone().cholesky().is_some(), "M positive definite");
        // RNEA = M q̈ + C q̇ + g, with C from both the vector and the matrix.
        let tau = rnea(model, &mut data, &q, &qd, &qdd).unwrap().to_vec();
        let g = gravity(model, &mut data, &q).unwrap().to_vec();
        let cqd = coriolis(model, &mut data, &q, &qd).unwrap().to_vec();
        let c = {
            let c = coriolis_matrix(model, &mut data, &q, &qd).unwrap();
            DMatrix::from_fn(nv, nv, |a, b| c[(a, b)])
        };
        let mq = &m * nalgebra::DVector::from_column_slice(&qdd);
        let cq = &c * nalgebra::DVector::from_column_slice(&qd);
        // The momentum pass: p = M q̇, Cᵀ q̇ from the matrix and ∂T/∂q by central differences
        // of T = ½ q̇ᵀ M(q) q̇.
        let (p, ct_qd) = generalized_momentum(model, &mut data, &q, &qd).unwrap();
        let qd_v = nalgebra::DVector::from_column_slice(&qd);
        let (mp, ctq) = (&m * &qd_v, c.transpose() * &qd_v);
        let pscale = mp.amax().max(ctq.amax()).max(1.0);
        let energy = |data: &mut Data, q: &[f64]| 0.5 * qd_v.dot(&(mass(model, data, q) * &qd_v));
        for k in 0..nv {
            assert!((p[k] - mp[k]).abs() < 1e-10 * pscale, "p = M q̇ [{k}]");
            assert!((ct_qd[k] - ctq[k]).abs() < 1e-10 * pscale, "Cᵀ q̇ [{k}]");
            let h = 1e-6;
            let (mut up, mut down) = (q.clone(), q.clone());
            up[k] += h;
            down[k] -= h;
            let dt_dq = (energy(&mut data, &up) - energy(&mut data, &down)) / (2.0 * h);
            assert!(
                (ct_qd[k] - dt_dq).abs() < 1e-6 * pscale,
                "Cᵀ q̇ [{k}] = {} vs ∂T/∂q = {dt_dq}",
                ct_qd[k]
            );
        }
        for i in 0..nv {
            let tscale = tau.iter().fold(1.0f64, |a, b| a.max(b.abs()));
            assert!(
                (tau[i] - (mq[i] + cqd[i] + g[i])).abs() < 1e-10 * tscale,
                "rnea identity"
            );
            assert!(
                (cq[i] - cqd[i]).abs() < 1e-10 * tscale,
                "C q̇ matrix vs vector"
            );
        }
        // Gravity equals RNEA(q, 0, 0).
        let zeros = vec![0.0; nv];
        let g2 = rnea(model, &mut data, &q, &zeros, &zeros).unwrap().to_vec();
        assert!(
            max_abs(g.iter().zip(&g2).map(|(a, b)| a - b))
                < 1e-12 * scale.max(max_abs(g.iter().copied()))
        );
        // CRBA columns from RNEA: M e_k = rnea(q, 0, e_k) − g.
        for k in 0..nv {
            let mut e = vec![0.0; nv];
            e[k] = 1.0;
            let col = rnea(model, &mut data, &q, &zeros, &e).unwrap().to_vec();
            for i in 0..nv {
                assert!(
                    (col[i] - g[i] - m[(i, k)]).abs() < 1e-11 * scale,
                    "CRBA column {k}"
                );
            }
        }
        // Ṁ − 2C skew-symmetric, Ṁ by central differences along q̇.
        let mp = mass(model, &mut data, &axpy(&q, H, &qd));
        let mm = mass(model, &mut data, &axpy(&q, -H, &qd));
        let mdot = (mp - mm) / (2.0 * H);
        let n = &mdot - 2.0 * &c;
        assert!(
            (&n + n.transpose()).amax() < FD_TOL * scale.max(mdot.amax()),
            "Ṁ − 2C skew"
        );
        // Forward dynamics inverts RNEA.
        let qdd2 = forward_dynamics(model, &mut data, &q, &qd, &tau)
            .unwrap()
            .to_vec();
        assert!(
            max_abs(qdd.iter().zip(&qdd2).map(|(a, b)| a - b)) < 1e-8,
            "forward dynamics"
        );
        // J q̇ against finite differences of FK, both reference frames.
        let ee = model.ee_frame();
        let xp = frame_placement(model, &mut data, &axpy(&q, H, &qd), ee).unwrap();
        let xm = frame_placement(model, &mut data, &axpy(&q, -H, &qd), ee).unwrap();
        let x0 = frame_placement(model, &mut data, &q, ee).unwrap();
        let v_fd = (xp.translation.vector - xm.translation.vector) / (2.0 * H);
        let rp = xp.rotation.to_rotation_matrix().into_inner();
        let rm = xm.rotation.to_rotation_matrix().into_inner();
        let w_fd = log_so3(&(rp * rm.transpose())) / (2.0 * H);
        let qdv = nalgebra::DVector::from_column_slice(&qd);
        let jw = jac(model, &mut data, &q, ReferenceFrame::WorldAligned);
        let tw = &jw * &qdv;
        let tscale = tw.amax().max(1.0);
        for k in 0..3 {
            assert!((tw[k] - v_fd[k]).abs() < FD_TOL * tscale, "J q̇ linear");
            assert!((tw[k + 3] - w_fd[k]).abs() < FD_TOL * tscale, "J q̇ angular");
        }
        let jl = jac(model, &mut data, &q, ReferenceFrame::Local);
        let r0 = x0.rotation.to_rotation_matrix().into_inner();
        let tl = &jl * &qdv;
        for k in 0..3 {
            let v_local = (r0.transpose() * v_fd)[k];
            assert!(
                (tl[k] - v_local).abs() < FD_TOL * tscale,
                "J_local q̇ linear"
            );
        }
        // J̇ q̇ against central differences of J q̇ along q(t) = q + t q̇.
        for reference in [ReferenceFrame::WorldAligned, ReferenceFrame::Local] {
            let jp = jac(model, &mut data, &axpy(&q, H, &qd), reference);
            let jm = jac(model, &mut data, &axpy(&q, -H, &qd), reference);
            let fd = (jp - jm) * &qdv / (2.0 * H);
            let ours =
                frame_jacobian_dot_times_v(model, &mut data, &q, &qd, ee, reference).unwrap();
            let s = fd.amax().max(1.0);
            for k in 0..6 {
                assert!(
                    (ours[k] - fd[k]).abs() < FD_TOL * s,
                    "J̇ q̇ {reference:?} row {k}: {} vs {}",
                    ours[k],
                    fd[k]
                );
            }
        }
        // Λ = (J M⁻¹ Jᵀ)⁻¹ when J has full row rank.
        if nv >= 6 {
            let a = &jw * m.clone().try_inverse().unwrap() * jw.transpose();
            if let Some(inv) = a.clone().try_inverse() {
                let sv = a.clone().singular_values();
                if sv.min() > 1e-6 * sv.max() {
                    let l = operational_space_inertia(
                        model,
                        &mut data,
                        &q,
                        ee,
                        ReferenceFrame::WorldAligned,
                    )
                    .unwrap();
                    let ls = inv.amax().max(1.0);
                    for i in 0..6 {
                        for j in 0..6 {
                            assert!((l[(i, j)] - inv[(i, j)]).abs() < 1e-8 * ls, "Λ");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn identities_on_random_trees() {
    for (seed, nv) in [(1, 1), (2, 3), (3, 6), (4, 7), (5, 9), (6, 12), (7, 16)] {
        let model = random_model(seed, nv);
        check_identities(&model, seed + 100);
    }
}

#[cfg(feature = "urdf")]
#[test]
fn identities_on_our_robots() {
    for (k, model) in urdf_models().iter().enumerate() {
        check_identities(model, 7 + k as u64);
    }
}

#[test]
fn jacobian_of_a_too_small_model_is_singular_for_lambda() {
    let model = random_model(11, 3);
    let mut data = Data::new(&model);
    let r = operational_space_inertia(
        &model,
        &mut data,
        &[0.1, 0.2, 0.3],
        model.ee_frame(),
        ReferenceFrame::WorldAligned,
    );
    assert!(
        matches!(r, Err(impedance_core::Error::Singular { .. })),
        "{r:?}"
    );
}

#[test]
fn wrong_lengths_and_nan_are_typed_errors() {
    use impedance_core::Error;
    let model = random_model(12, 4);
    let mut data = Data::new(&model);
    assert!(matches!(
        gravity(&model, &mut data, &[0.0; 3]),
        Err(Error::DimensionMismatch {
            what: "q",
            expected: 4,
            found: 3
        })
    ));
    assert!(matches!(
        gravity(&model, &mut data, &[0.0, f64::NAN, 0.0, 0.0]),
        Err(Error::NonFinite { what: "q" })
    ));
    assert!(matches!(
        rnea(&model, &mut data, &[0.0; 4], &[0.0; 4], &[0.0; 5]),
        Err(Error::DimensionMismatch { what: "qdd", .. })
    ));
    let other = random_model(13, 4);
    assert!(matches!(
        gravity(&other, &mut data, &[0.0; 4]),
        Err(Error::InvalidParameter { what: "data", .. })
    ));
}
