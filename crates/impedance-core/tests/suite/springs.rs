//! Both spatial springs: wrench = −∇V on SE(3) (central differences), small-displacement
//! limit −K δx, port symmetry, V = 0 at coincidence and V > 0 near it, and the S0/S3
//! comparison for K_c = 0, and S0's wrench and energy against the paper's formulas written out.

// 3.14 below is a rotation just short of π on purpose, not an approximation of π.
#![allow(clippy::approx_constant)]

use crate::common;

use common::random_unit;
use impedance_core::random::SplitMix64;
use impedance_core::spatial::{exp_so3, skew, skew_part, transform_wrench, vee, Wrench};
use impedance_core::spring::{GeometricSpring, SpatialSpring};
use impedance_core::Error;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn spd(r: &mut SplitMix64, scale: f64) -> Matrix3<f64> {
    let a = Matrix3::from_fn(|_, _| r.normal());
    (a * a.transpose() + Matrix3::identity() * 0.3) * scale
}

fn sym(r: &mut SplitMix64, scale: f64) -> Matrix3<f64> {
    let a = Matrix3::from_fn(|_, _| r.normal());
    (a + a.transpose()) * (0.5 * scale)
}

fn pose(r: &mut SplitMix64, t: f64, angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(r.range(-t, t), r.range(-t, t), r.range(-t, t)),
        UnitQuaternion::from_scaled_axis(random_unit(r) * r.range(-angle, angle)),
    )
}

/// A random S0 spring with a coupling block small enough that K stays positive definite.
fn s0_spring(r: &mut SplitMix64, coupled: bool) -> SpatialSpring {
    loop {
        let kc = if coupled {
            sym(r, 3.0)
        } else {
            Matrix3::zeros()
        };
        if let Ok(s) = SpatialSpring::new(spd(r, 200.0), spd(r, 10.0), kc) {
            return s;
        }
    }
}

/// Body-twist perturbation of the tip: X_DT · exp(δ), δ = [δv; δω] in tip coordinates.
fn perturb_body(x: &Isometry3<f64>, d: &[f64; 6]) -> Isometry3<f64> {
    let r = x.rotation.to_rotation_matrix().into_inner() * exp_so3(&Vector3::new(d[3], d[4], d[5]));
    let p = x.translation.vector + x.rotation * Vector3::new(d[0], d[1], d[2]);
    Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_matrix(&r))
}

/// Rigid displacement of Σ_r about its own origin, world axes: p += δp, R = exp(δθ) R.
fn perturb_world(x: &Isometry3<f64>, d: &[f64; 6]) -> Isometry3<f64> {
    let r = exp_so3(&Vector3::new(d[3], d[4], d[5])) * x.rotation.to_rotation_matrix().into_inner();
    let p = x.translation.vector + Vector3::new(d[0], d[1], d[2]);
    Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_matrix(&r))
}

fn grad(f: impl Fn(&[f64; 6]) -> f64) -> [f64; 6] {
    let h = 1e-6;
    let mut g = [0.0; 6];
    for (i, gi) in g.iter_mut().enumerate() {
        let mut d = [0.0; 6];
        d[i] = h;
        let fp = f(&d);
        d[i] = -h;
        *gi = (fp - f(&d)) / (2.0 * h);
    }
    g
}

fn assert_neg_grad(w: &Wrench, g: &[f64; 6], scale: f64, what: &str) {
    let wv = w.to_vector6();
    for i in 0..6 {
        assert!(
            (wv[i] + g[i]).abs() < 1e-6 * scale,
            "{what}: component {i}: wrench {} vs −∇V {}",
            wv[i],
            -g[i]
        );
    }
}

/// Paper S0's wrench and energy written out literally with full 3 × 3 products, from the
/// spring's `K` blocks (`G = ½ tr(K) 1 − K`): what the library's shared-product form must equal.
fn s0_literal(s: &SpatialSpring, x: &Isometry3<f64>) -> (Wrench, f64) {
    let k = s.stiffness();
    let g = |a: usize, b: usize| {
        let m: Matrix3<f64> = k.fixed_view::<3, 3>(a, b).into_owned();
        Matrix3::identity() * (0.5 * m.trace()) - m
    };
    let (g_t, g_o, g_c) = (g(0, 0), g(3, 3), g(0, 3));
    let r = *x.rotation.to_rotation_matrix().matrix();
    let p = skew(&x.translation.vector);
    let rt = r.transpose();
    let m = -2.0 * skew_part(&(g_o * r))
        - skew_part(&(g_t * rt * p * p * r))
        - 2.0 * skew_part(&(g_c * p * r));
    let f = -(rt * skew_part(&(g_t * p)) * r)
        - skew_part(&(g_t * rt * p * r))
        - 2.0 * skew_part(&(g_c * r));
    let v = -0.25 * (p * g_t * p).trace() - 0.25 * (p * r * g_t * rt * p).trace() + g_o.trace()
        - (g_o * r).trace()
        + (g_c * rt * p).trace();
    (
        Wrench {
            force: vee(&f),
            torque: vee(&m),
        },
        v,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn s0_wrench_and_energy_equal_the_literal_formulas(seed in any::<u64>(), coupled in any::<bool>()) {
        let mut r = SplitMix64::new(seed);
        let s = s0_spring(&mut r, coupled);
        let x = pose(&mut r, 0.4, 3.0);
        let (w, v) = s0_literal(&s, &x);
        let got = s.wrench(&x);
        let scale = 1.0 + w.force.norm() + w.torque.norm();
        prop_assert!((got.force - w.force).norm() < 1e-12 * scale, "{:?} vs {:?}", got, w);
        prop_assert!((got.torque - w.torque).norm() < 1e-12 * scale, "{:?} vs {:?}", got, w);
        prop_assert!((s.energy(&x) - v).abs() < 1e-12 * (1.0 + v.abs()), "{} vs {}", s.energy(&x), v);
    }

    #[test]
    fn s0_wrench_is_minus_gradient(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let s = s0_spring(&mut r, true);
        let x = pose(&mut r, 0.4, 3.0);
        let g = grad(|d| s.energy(&perturb_body(&x, d)));
        assert_neg_grad(&s.wrench(&x), &g, 200.0, "S0");
    }

    #[test]
    fn s3_wrench_is_minus_gradient(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let s = GeometricSpring::new(spd(&mut r, 200.0), spd(&mut r, 10.0)).unwrap();
        let x_wr = pose(&mut r, 1.0, 3.0);
        let x_wd = x_wr * pose(&mut r, 0.4, 3.0);
        let g = grad(|d| s.energy(&perturb_world(&x_wr, d), &x_wd));
        assert_neg_grad(&s.wrench(&x_wr, &x_wd), &g, 200.0, "S3");
    }

    #[test]
    fn small_displacements_give_minus_k_dx(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let s = s0_spring(&mut r, true);
        let eps = 1e-6;
        let dp = random_unit(&mut r) * eps;
        let dth = random_unit(&mut r) * eps;
        let x = Isometry3::from_parts(Translation3::from(dp), UnitQuaternion::from_scaled_axis(dth));
        let dx = nalgebra::Vector6::new(dp.x, dp.y, dp.z, dth.x, dth.y, dth.z);
        let expect = -(s.stiffness() * dx);
        let w = s.wrench(&x).to_vector6();
        // Second-order terms are O(|K| ε²) ≈ 1e-9 relative to |K| ε.
        prop_assert!((w - expect).amax() < 1e-3 * expect.amax().max(1e-12));
        // The S3 spring has the same limit with K = diag(K_p, K_o).
        let s3 = GeometricSpring::new(*s.translational(), *s.rotational()).unwrap();
        let x_wr = pose(&mut r, 1.0, 3.0);
        let x_wd = x_wr * x;
        let w3 = s3.wrench(&x_wr, &x_wd);
        let rr = x_wr.rotation;
        let w3_local = Wrench { force: rr.inverse() * w3.force, torque: rr.inverse() * w3.torque }.to_vector6();
        let mut k = nalgebra::Matrix6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(s.translational());
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(s.rotational());
        // The sprung frame is displaced by −δx relative to the desired one.
        let expect3 = k * dx;
        prop_assert!((w3_local - expect3).amax() < 1e-3 * expect3.amax());
    }

    #[test]
    fn port_symmetry(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        // S0: V(X_DT) = V(X_TD) and the wrenches on the two ports balance.
        let s = s0_spring(&mut r, true);
        let x_wd = pose(&mut r, 1.0, 3.0);
        let x_wt = pose(&mut r, 1.0, 3.0);
        let x_dt = x_wd.inverse() * x_wt;
        prop_assert!((s.energy(&x_dt) - s.energy(&x_dt.inverse())).abs() < 1e-9 * s.energy(&x_dt).max(1.0));
        let on_t = transform_wrench(&x_wt, &s.wrench(&x_dt));
        let on_d = transform_wrench(&x_wd, &s.wrench(&x_dt.inverse()));
        prop_assert!((on_t + on_d).to_vector6().amax() < 1e-9 * on_t.to_vector6().amax().max(1.0));
        // S3: energy symmetric in (r, d); forces opposite; moments balance about a common point.
        let s3 = GeometricSpring::new(spd(&mut r, 200.0), spd(&mut r, 10.0)).unwrap();
        prop_assert!((s3.energy(&x_wt, &x_wd) - s3.energy(&x_wd, &x_wt)).abs() < 1e-9 * s3.energy(&x_wt, &x_wd).max(1.0));
        let a = s3.wrench(&x_wt, &x_wd);
        let b = s3.wrench(&x_wd, &x_wt);
        let moment_about_origin = |w: &Wrench, p: &Vector3<f64>| w.torque + p.cross(&w.force);
        prop_assert!((a.force + b.force).amax() < 1e-9 * a.force.amax().max(1.0));
        let net = moment_about_origin(&a, &x_wt.translation.vector) + moment_about_origin(&b, &x_wd.translation.vector);
        prop_assert!(net.amax() < 1e-8 * a.torque.amax().max(1.0));
    }

    #[test]
    fn energy_zero_at_coincidence_positive_near(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let s = s0_spring(&mut r, true);
        prop_assert!(s.energy(&Isometry3::identity()).abs() < 1e-12);
        let near = pose(&mut r, 1e-3, 1e-3);
        prop_assert!(s.energy(&near) > 0.0);
        // Without coupling V ≥ 0 everywhere.
        let s = s0_spring(&mut r, false);
        let far = pose(&mut r, 2.0, 3.14);
        prop_assert!(s.energy(&far) >= 0.0);
        let s3 = GeometricSpring::new(spd(&mut r, 200.0), spd(&mut r, 10.0)).unwrap();
        let x = pose(&mut r, 1.0, 3.0);
        prop_assert!(s3.energy(&x, &x).abs() < 1e-12);
        prop_assert!(s3.energy(&x, &(x * far)) >= 0.0);
    }

    /// For K_c = 0 the two springs have the same potential (both reduce to
    /// ½ Δpᵀ K′_p Δp + 2 sin²(θ/2) nᵀ K_o n, see NOTATION.md) and hence the same wrench, at any
    /// displacement.
    #[test]
    fn s0_and_s3_agree_without_coupling(seed in any::<u64>()) {
        let mut r = SplitMix64::new(seed);
        let (kt, ko) = (spd(&mut r, 200.0), spd(&mut r, 10.0));
        let s0 = SpatialSpring::new(kt, ko, Matrix3::zeros()).unwrap();
        let s3 = GeometricSpring::new(kt, ko).unwrap();
        let x_wd = pose(&mut r, 1.0, 3.0);
        let x_wt = x_wd * pose(&mut r, 1.0, 3.1);
        let x_dt = x_wd.inverse() * x_wt;
        prop_assert!((s0.energy(&x_dt) - s3.energy(&x_wt, &x_wd)).abs() < 1e-9 * s0.energy(&x_dt).max(1.0));
        let w0 = transform_wrench(&Isometry3::from_parts(Translation3::identity(), x_wt.rotation), &s0.wrench(&x_dt));
        let w3 = s3.wrench(&x_wt, &x_wd);
        prop_assert!((w0.to_vector6() - w3.to_vector6()).amax() < 1e-9 * w3.to_vector6().amax().max(1.0));
    }
}

/// Paper S3 prints K″_p = ½ S(Δp) R_d K_p R_dᵀ. That moment is not −∇V when R_d ≠ R_r and
/// K_p is anisotropic (it is when either condition fails); the R_r version we ship is.
#[test]
fn printed_s3_moment_is_not_the_gradient() {
    let mut r = SplitMix64::new(3);
    let kp = Matrix3::from_diagonal(&Vector3::new(100.0, 400.0, 900.0));
    let s = GeometricSpring::new(kp, Matrix3::identity() * 5.0).unwrap();
    let x_wr = pose(&mut r, 1.0, 3.0);
    let x_wd = x_wr
        * Isometry3::from_parts(
            Translation3::new(0.2, -0.1, 0.15),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.9, 0.3)),
        );
    let g = grad(|d| s.energy(&perturb_world(&x_wr, d), &x_wd));
    let shipped = s.wrench(&x_wr, &x_wd);
    assert_neg_grad(&shipped, &g, 900.0, "shipped R_r version");
    // Printed: replace ½ S(Δp) R_r K_p R_rᵀ Δp by ½ S(Δp) R_d K_p R_dᵀ Δp.
    let dp = x_wd.translation.vector - x_wr.translation.vector;
    let rr = x_wr.rotation.to_rotation_matrix().into_inner();
    let rd = x_wd.rotation.to_rotation_matrix().into_inner();
    let shipped_mu_p = 0.5 * skew(&dp) * rr * kp * rr.transpose() * dp;
    let printed_mu_p = 0.5 * skew(&dp) * rd * kp * rd.transpose() * dp;
    let printed = Wrench {
        force: shipped.force,
        torque: shipped.torque - shipped_mu_p + printed_mu_p,
    };
    let err = (printed.torque + Vector3::new(g[3], g[4], g[5])).amax();
    assert!(
        err > 1.0,
        "the printed moment differs from −∇V by {err} N·m"
    );
}

#[test]
fn stiffness_must_be_symmetric_psd() {
    let bad = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(matches!(
        SpatialSpring::new(bad, Matrix3::identity(), Matrix3::zeros()),
        Err(Error::NotSymmetric { what: "K_t" })
    ));
    let neg = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    assert!(matches!(
        SpatialSpring::new(Matrix3::identity(), neg, Matrix3::zeros()),
        Err(Error::NotPositiveSemidefinite { what: "K_o", .. })
    ));
    // Symmetric blocks but a coupling too strong for K to stay semi-definite.
    assert!(matches!(
        SpatialSpring::new(
            Matrix3::identity(),
            Matrix3::identity(),
            Matrix3::identity() * 2.0
        ),
        Err(Error::NotPositiveSemidefinite { what: "K", .. })
    ));
    assert!(matches!(
        SpatialSpring::new(Matrix3::identity(), Matrix3::identity(), bad),
        Err(Error::NotSymmetric { what: "K_c" })
    ));
    assert!(matches!(
        GeometricSpring::new(neg, Matrix3::identity()),
        Err(Error::NotPositiveSemidefinite { what: "K_p", .. })
    ));
    assert!(matches!(
        GeometricSpring::diagonal(Vector3::new(f64::NAN, 1.0, 1.0), Vector3::zeros()),
        Err(Error::NonFinite { .. })
    ));
    // Semi-definite (a zero axis) is allowed.
    assert!(SpatialSpring::diagonal(Vector3::new(500.0, 0.0, 500.0), Vector3::zeros()).is_ok());
}
