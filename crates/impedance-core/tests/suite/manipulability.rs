//! Yoshikawa's manipulability and its closed-form gradient against central finite differences
//! of `√det(J Jᵀ)` built from the frame Jacobian (an independent path), on random chains
//! (revolute and prismatic joints) and on our URDF robots.

use crate::common::{random_chain, random_q, H};
use impedance_core::random::SplitMix64;
use impedance_core::{manipulability, Data, Model};

/// `√det(J Jᵀ)` from the Jacobian, by nalgebra's determinant.
fn w_of(model: &Model, q: &[f64]) -> f64 {
    let j = crate::common::ee_jacobian(model, q);
    let jj = j * j.transpose();
    jj.determinant().max(0.0).sqrt()
}

fn check(model: &Model, q: &[f64]) -> f64 {
    let mut data = Data::new(model);
    let (w, g) = manipulability(model, &mut data, q, model.ee_frame()).unwrap();
    let w_ref = w_of(model, q);
    assert!(
        (w - w_ref).abs() <= 1e-9 * w_ref.max(1e-12),
        "w {w} against {w_ref}"
    );
    let mut worst = 0.0_f64;
    for i in 0..model.nv() {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += H;
        qm[i] -= H;
        let fd = (w_of(model, &qp) - w_of(model, &qm)) / (2.0 * H);
        let scale = g.iter().fold(w, |m, x| m.max(x.abs()));
        worst = worst.max((g[i] - fd).abs() / scale);
    }
    assert!(worst < 1e-6, "gradient off by {worst:e} (relative)");
    w
}

#[test]
fn the_gradient_matches_finite_differences() {
    let mut rng = SplitMix64::new(42);
    let mut seen = 0;
    for seed in 0..12 {
        let model = random_chain(100 + seed, 7);
        let q = random_q(&mut rng, 7, 1.2);
        if check(&model, &q) > 1e-6 {
            seen += 1;
        }
    }
    assert!(seen >= 8, "most random chains are not singular: {seen}");
    #[cfg(feature = "urdf")]
    for model in crate::common::urdf_models().iter().filter(|m| m.nv() >= 6) {
        let q = random_q(&mut rng, model.nv(), 1.0);
        assert!(check(model, &q) > 0.0, "{}", model.name());
    }
}

#[test]
fn a_chain_of_fewer_than_six_joints_has_no_manipulability_to_climb() {
    let model = random_chain(7, 4);
    let q = [0.1, 0.2, 0.3, 0.4];
    let (w, g) = manipulability(&model, &mut Data::new(&model), &q, model.ee_frame()).unwrap();
    assert_eq!(w, 0.0);
    assert!(g.iter().all(|x| *x == 0.0));
}
