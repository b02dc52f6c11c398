//! Closed-form checks of the linear laws: the 1-DOF impedance (S0), the admittance filter
//! (S2 eq. 25) against the exact solution of the linear ODE (step and impulse, ≤ 1e-6), the
//! ω_n/ζ design, S2's three damping ratios, Hogan's eq. (1) on a double integrator (S1),
//! rate-independent filters, the gain check, the energy tank and a hand-worked S4 example.

use impedance_core::control::{
    check_gains, reference_acceleration, AdaptiveForceParams, AdaptiveForceTracking,
    AdmittanceFilter, EnergyTank, Finding, FirstOrderFilter, HoganGains, OneDofImpedance,
    PoseFilter, RandomDisturbance,
};
use impedance_core::{Model, Vector6};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Exact response of `m ẍ + b ẋ + k x = f` from `x(0) = 0`, `ẋ(0) = v0` with a constant `f`
/// (k > 0): the step part `f/k · (1 − …)` plus the free response to `v0`.
fn exact(m: f64, b: f64, k: f64, f: f64, v0: f64, t: f64) -> f64 {
    let wn = (k / m).sqrt();
    let z = b / (2.0 * (k * m).sqrt());
    let xs = f / k;
    if z < 1.0 {
        let wd = wn * (1.0 - z * z).sqrt();
        let e = (-z * wn * t).exp();
        xs * (1.0 - e * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()))
            + v0 / wd * e * (wd * t).sin()
    } else if z > 1.0 {
        let s = (z * z - 1.0).sqrt();
        let (r1, r2) = (-wn * (z - s), -wn * (z + s));
        xs * (1.0 + (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r1 - r2))
            + v0 * ((r1 * t).exp() - (r2 * t).exp()) / (r1 - r2)
    } else {
        let e = (-wn * t).exp();
        xs * (1.0 - e * (1.0 + wn * t)) + v0 * t * e
    }
}

#[test]
fn admittance_step_and_impulse_match_the_exact_solution() {
    // S2's outer loop (m = 1, k = 20.25, b = 100.8) and an under-damped and a critical case.
    for (m, b, k) in [
        (1.0, 100.8, 20.25),
        (1.0, 6.3, 20.25),
        (2.0, 2.0 * (2.0f64 * 50.0).sqrt(), 50.0),
    ] {
        for dt in [1e-3, 7e-3] {
            let mut step = AdmittanceFilter::new(&[m], &[b], &[k]).unwrap();
            let mut imp = AdmittanceFilter::new(&[m], &[b], &[k]).unwrap();
            // An impulse I = 0.3 N·s gives v(0) = I/m.
            imp.set_state(&[0.0], &[0.3 / m]).unwrap();
            let mut worst: f64 = 0.0;
            for n in 1..=(3.0 / dt) as usize {
                let t = n as f64 * dt;
                let xs = step.update(&[2.0], dt).unwrap()[0];
                let xi = imp.update(&[0.0], dt).unwrap()[0];
                worst = worst.max((xs - exact(m, b, k, 2.0, 0.0, t)).abs());
                worst = worst.max((xi - exact(m, b, k, 0.0, 0.3 / m, t)).abs());
            }
            assert!(worst < 1e-6, "m={m} b={b} k={k} dt={dt}: {worst:e}");
        }
    }
}

#[test]
fn natural_frequency_design_gives_the_requested_poles() {
    // S2 eqs. 26–28: ω_n = 4.5, ζ = 11.2, m = 1 → k = 20.25, b = 100.8.
    let f = AdmittanceFilter::from_natural_frequency(4.5, 11.2, 1.0, 3).unwrap();
    let (m, b, k) = f.parameters(0);
    assert!((k - 20.25).abs() < 1e-12 && (b - 100.8).abs() < 1e-12 && m == 1.0);
    for (wn, z) in [(4.5, 0.7), (4.5, 2.2), (10.0, 1.0)] {
        let (m, b, k) = AdmittanceFilter::from_natural_frequency(wn, z, 1.3, 1)
            .unwrap()
            .parameters(0);
        // Poles of m s² + b s + k: product k/m = ω_n², sum −b/m = −2ζω_n.
        assert!((k / m - wn * wn).abs() < 1e-12);
        assert!((b / m - 2.0 * z * wn).abs() < 1e-12);
    }
}

#[test]
fn s2_damping_ratios_overshoot_or_not() {
    let peak = |z: f64| {
        let mut f = AdmittanceFilter::from_natural_frequency(4.5, z, 1.0, 1).unwrap();
        let xs = 1.0 / (4.5f64 * 4.5);
        (0..20_000)
            .map(|_| f.update(&[1.0], 1e-3).unwrap()[0])
            .fold(0.0, f64::max)
            / xs
    };
    assert!(peak(0.7) > 1.04, "ζ = 0.7 overshoots by ≈ 4.6 %");
    assert!(peak(2.2) <= 1.0 + 1e-12);
    assert!(peak(11.2) <= 1.0 + 1e-12);
}

/// RK4 of `m ẍ = F(x, ẋ)`.
fn rk4(m: f64, x: &mut f64, v: &mut f64, dt: f64, f: impl Fn(f64, f64) -> f64) {
    let acc = |x: f64, v: f64| f(x, v) / m;
    let (k1x, k1v) = (*v, acc(*x, *v));
    let (k2x, k2v) = (
        *v + 0.5 * dt * k1v,
        acc(*x + 0.5 * dt * k1x, *v + 0.5 * dt * k1v),
    );
    let (k3x, k3v) = (
        *v + 0.5 * dt * k2v,
        acc(*x + 0.5 * dt * k2x, *v + 0.5 * dt * k2v),
    );
    let (k4x, k4v) = (*v + dt * k3v, acc(*x + dt * k3x, *v + dt * k3v));
    *x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    *v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

#[test]
fn one_dof_impedance_matches_the_exact_solution() {
    // m ẍ = K_c (X_d − x) − D_c ẋ  ⇔  m ẍ + D_c ẋ + K_c x = K_c X_d: a step of size K_c X_d.
    let m = 2.0;
    for (k, d) in [(200.0, 10.0), (200.0, 60.0), (50.0, 20.0)] {
        let law = OneDofImpedance::new(k, d).unwrap();
        let x_d = 0.1;
        let (mut x, mut v) = (0.0, 0.0);
        let dt = 1e-4;
        let mut worst: f64 = 0.0;
        for n in 1..=20_000 {
            rk4(m, &mut x, &mut v, dt, |x, v| law.force(x_d, x, v));
            worst = worst.max((x - exact(m, d, k, k * x_d, 0.0, n as f64 * dt)).abs());
        }
        assert!(worst < 1e-6, "K_c = {k}, D_c = {d}: {worst:e}");
    }
    assert!(OneDofImpedance::new(-1.0, 1.0).is_err());
    assert_eq!(
        OneDofImpedance::new(1.0, 1.0)
            .unwrap()
            .force(f64::NAN, 0.0, 0.0),
        0.0
    );
}

#[test]
fn disturbance_is_seeded_and_held() {
    let mut a = RandomDisturbance::new(7, 5.0, 0.01).unwrap();
    let mut b = RandomDisturbance::new(7, 5.0, 0.01).unwrap();
    let va: Vec<f64> = (0..1000).map(|_| a.sample(1e-3).unwrap()).collect();
    let vb: Vec<f64> = (0..1000).map(|_| b.sample(1e-3).unwrap()).collect();
    assert_eq!(va, vb);
    // Held for 10 samples of 1 ms.
    assert!(va[..10].iter().all(|x| *x == va[0]) && va[10] != va[0]);
    let var = va.iter().map(|x| x * x).sum::<f64>() / va.len() as f64;
    assert!(
        (var.sqrt() - 5.0).abs() < 1.5,
        "std ≈ 5 N, got {}",
        var.sqrt()
    );
}

#[test]
fn hogan_double_integrator_reproduces_eq1() {
    // Plant: ẍ = ẍ_r (a perfect inverse-dynamics inner loop, S1 Fig. 1 with G = I).
    // Closed loop: M_d ë + B_d ė + K_d e = f_d − f_e with e = x − x_d, x_d constant (eq. 1 with
    // its right-hand side read as the force on the robot; see hogan.rs).
    let gains = HoganGains::new(
        Vector6::repeat(2.0),
        Vector6::repeat(16.0),
        Vector6::repeat(200.0),
    )
    .unwrap();
    let x_d = Vector6::new(0.3, 0.35, 0.4, 0.0, 0.0, 0.0);
    let f_e = Vector6::new(5.0, 0.0, -3.0, 0.2, 0.0, 0.0);
    let f_d = Vector6::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let dt = 1e-4;
    for axis in 0..6 {
        let (mut x, mut v) = (x_d[axis], 0.0);
        let mut worst: f64 = 0.0;
        for n in 1..=10_000 {
            rk4(1.0, &mut x, &mut v, dt, |x, v| {
                let mut e = Vector6::zeros();
                let mut ed = Vector6::zeros();
                e[axis] = x_d[axis] - x;
                ed[axis] = -v;
                reference_acceleration(&gains, &e, &ed, &Vector6::zeros(), &f_d, &f_e)[axis]
            });
            let ex = exact(2.0, 16.0, 200.0, f_d[axis] - f_e[axis], 0.0, n as f64 * dt);
            worst = worst.max(((x - x_d[axis]) - ex).abs());
        }
        assert!(worst < 1e-6, "axis {axis}: {worst:e}");
    }
    // With f_e = f_d the steady state has zero error.
    let (mut x, mut v) = (0.25, 0.0);
    for _ in 0..200_000 {
        rk4(1.0, &mut x, &mut v, dt, |x, v| {
            let e = Vector6::new(x_d[0] - x, 0.0, 0.0, 0.0, 0.0, 0.0);
            let ed = Vector6::new(-v, 0.0, 0.0, 0.0, 0.0, 0.0);
            reference_acceleration(&gains, &e, &ed, &Vector6::zeros(), &f_d, &f_d)[0]
        });
    }
    assert!((x - x_d[0]).abs() < 1e-9, "{}", x - x_d[0]);
}

#[test]
fn first_order_filters_do_not_depend_on_the_loop_rate() {
    // y(t) = 1 − e^{−t/τ} for a unit step from 0, at any rate.
    for dt in [1e-3f64, 1e-4, 3.3e-3] {
        let mut f = FirstOrderFilter::new(2, 0.05).unwrap();
        f.reset_to(&[0.0, 0.0]).unwrap();
        let n = (0.099 / dt).round() as usize;
        for _ in 0..n {
            f.update(&[1.0, -2.0], dt).unwrap();
        }
        let t = n as f64 * dt;
        assert!((f.output()[0] - (1.0 - (-t / 0.05).exp())).abs() < 1e-12);
        assert!((f.output()[1] + 2.0 * (1.0 - (-t / 0.05).exp())).abs() < 1e-12);
    }
    // The pose filter: the same fraction of the way along the geodesic.
    let a = Isometry3::identity();
    let b = Isometry3::from_parts(
        Translation3::new(0.2, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 1.0)),
    );
    let run = |dt: f64| {
        let mut f = PoseFilter::new(0.1).unwrap();
        f.update(&a, dt).unwrap();
        let mut x = a;
        for _ in 0..(0.1 / dt).round() as usize {
            x = f.update(&b, dt).unwrap();
        }
        x
    };
    let (x1, x2) = (run(1e-3), run(1e-4));
    let frac = 1.0 - (-1.0f64).exp();
    assert!(
        (x1.translation.x - 0.2 * frac).abs() < 1e-12
            && (x2.translation.x - 0.2 * frac).abs() < 1e-12
    );
    assert!(
        (x1.rotation.angle() - frac).abs() < 1e-12 && (x2.rotation.angle() - frac).abs() < 1e-12
    );
}

#[test]
fn gain_check_finds_instability_and_non_passivity() {
    // Undamped: marginally stable continuous, unstable when sampled (ρ > 1), not passive.
    let r = check_gains(&[1.0], &[0.0], &[100.0], 1e-3).unwrap();
    assert!(!r.stable && !r.passive, "{:?}", r.findings());
    // Well damped at 1 kHz: stable, passive (d = 20 > k dt / 2 = 0.05), no overshoot finding.
    let r = check_gains(&[1.0], &[20.0], &[100.0], 1e-3).unwrap();
    assert!(
        r.stable && r.passive && r.findings().is_empty(),
        "{:?}",
        r.findings()
    );
    // Too stiff for the rate: k dt²/m = 4.4 > 4 ⇒ unstable.
    let r = check_gains(&[1.0], &[1.0], &[4.4e6], 1e-3).unwrap();
    assert!(!r.stable);
    assert!(r
        .findings()
        .iter()
        .any(|f| matches!(f, Finding::Unstable { .. })));
    assert!(r.require_stable("test").is_err());
    // Passivity boundary: d just below / above k dt / 2.
    assert!(
        !check_gains(&[1.0], &[0.49], &[1000.0], 1e-3)
            .unwrap()
            .passive
    );
    assert!(
        check_gains(&[1.0], &[0.51], &[1000.0], 1e-3)
            .unwrap()
            .passive
    );
    // ζ = 0.7 overshoots 4.6 %.
    let r = check_gains(&[1.0], &[6.3], &[20.25], 1e-3).unwrap();
    let over = r.findings().iter().find_map(|f| {
        if let Finding::Overshoots { overshoot, .. } = f {
            Some(*overshoot)
        } else {
            None
        }
    });
    assert!((over.unwrap() - 0.046).abs() < 0.001);
    assert!(!format!("{}", r.findings()[0]).is_empty());
    assert!(
        check_gains(&[-1.0], &[0.0], &[1.0], 1e-3)
            .unwrap()
            .findings()[0]
            == Finding::NotPositive { axis: 0 }
    );
}

#[test]
fn energy_tank_pays_and_never_drops_below_its_floor() {
    let mut tank = EnergyTank::new(1.0, 0.2, 5.0, 0.3).unwrap();
    let qd = [1.0, -0.5];
    // Demands 10 W: the tank pays 0.8 J at most, then scales the torque to zero.
    let mut spent = 0.0;
    for _ in 0..1000 {
        let mut tau = [6.0, -8.0]; // q̇·τ = 6 + 4 = 10 W
        let r = tank.regulate(&qd, &mut tau, 0.0, 1e-3).unwrap();
        assert!(r.energy >= 0.2 - 1e-15);
        spent += r.power_out * 1e-3;
        assert!(r.scale <= 1.0 && r.scale >= 0.0);
    }
    assert!((spent - 0.8).abs() < 1e-9, "spent {spent}");
    // Dissipation refills it.
    let mut none = [0.0, 0.0];
    let r = tank.regulate(&qd, &mut none, 100.0, 1e-2).unwrap();
    assert!((r.energy - 1.2).abs() < 1e-12);
    assert!(EnergyTank::new(1.0, 2.0, 5.0, 0.0).is_err());
}

/// S4 eqs. 4–6 worked by hand for one step from rest.
///
/// α = 0.1, h₀ = 0.25, ω_f = 10 rad/s, K_r = 1000 N/m, M_r = 10 kg, dt = 0.01 s,
/// f^d = −15 N, f = −0.5 N, x = 0.2 m, ẋ = −0.01 m/s, f^f(0) = 0:
/// * f^f = −15 (1 − e^{−0.1}) = −1.4274387 N;
/// * G_pf = 0.1 · (1 − 0.5/15) · 1.4274387 · 0.01 = 1.3798574e-3 m/N;
/// * G_h = 0.25 · (−0.5)/(−15) = 8.3333e-3; G_D = 2 √(1000·10) · G_h = 1.6666667 N·s/m;
/// * e_f = −1.4274387 + 0.5 = −0.9274387 N;
/// * x⁰ = 0.2 + 1.3798574e-3 · (−0.9274387) − 1.6666667 · (−0.01)/1000 − 1.4274387/1000
///   = 0.2 − 1.2797322e-3 + 1.6666667e-5 − 1.4274387e-3 = 0.19730949 m.
#[test]
fn s4_adaptive_law_worked_example() {
    let model = two_link();
    let params = AdaptiveForceParams {
        alpha: 0.1,
        h0: 0.25,
        omega_f: 10.0,
        stiffness: Vector3::repeat(1000.0),
        mass: Vector3::repeat(10.0),
        damping_ratio: 0.5,
        rotational_stiffness: Vector3::repeat(10.0),
        rotational_damping: Vector3::repeat(1.0),
        force_axes: [true, false, false],
        min_force: 1e-3,
        joint_damping: 0.0,
    };
    let mut a = AdaptiveForceTracking::new(&model, model.ee_frame(), params).unwrap();
    let t = a
        .adapt(
            &Vector3::new(0.2, 0.0, 0.0),
            &Vector3::new(-0.01, 0.0, 0.0),
            &Vector3::new(-0.5, 0.0, 0.0),
            &Vector3::new(-15.0, 0.0, 0.0),
            0.01,
        )
        .unwrap();
    assert!((t.f_filtered.x + 1.427_438_7).abs() < 1e-7);
    assert!((t.g_pf.x - 1.379_857_4e-3).abs() < 1e-9);
    assert!((t.g_d.x - 1.666_666_7).abs() < 1e-6);
    assert!(
        (t.setpoint.x - 0.197_309_49).abs() < 1e-8,
        "{}",
        t.setpoint.x
    );
    // f^d = 0 on y and z: G_pf held at 0, G_h = h₀, no division by zero.
    assert_eq!(t.g_pf.y, 0.0);
    assert_eq!(t.g_h.y, 0.25);
    assert!(t.setpoint.iter().all(|x| x.is_finite()));
}

fn two_link() -> Model {
    use impedance_core::model::{Inertia, JointKind, ModelBuilder};
    use nalgebra::Matrix3;
    let mut b = ModelBuilder::new("two_link");
    let j1 = b
        .add_joint(
            "j1",
            None,
            JointKind::Revolute,
            Vector3::z(),
            Isometry3::identity(),
        )
        .unwrap();
    b.set_inertia(
        j1,
        Inertia::new(1.0, Vector3::new(0.2, 0.0, 0.0), Matrix3::identity() * 0.01).unwrap(),
    )
    .unwrap();
    let j2 = b
        .add_joint(
            "j2",
            Some(j1),
            JointKind::Revolute,
            Vector3::z(),
            Isometry3::translation(0.4, 0.0, 0.0),
        )
        .unwrap();
    b.set_inertia(
        j2,
        Inertia::new(1.0, Vector3::new(0.2, 0.0, 0.0), Matrix3::identity() * 0.01).unwrap(),
    )
    .unwrap();
    b.add_frame("ee", Some(j2), &Isometry3::translation(0.4, 0.0, 0.0))
        .unwrap();
    b.build().unwrap()
}

/// The stiffness range's bounds against the sampled check itself, just inside and just
/// outside each bound, over masses, dampings and rates.
#[test]
fn the_stiffness_range_agrees_with_the_sampled_check() {
    use impedance_core::control::{check_gains, stiffness_range, Finding};
    for (m, d, dt) in [
        (2.0, 56.6, 1e-3),
        (0.05, 2.0, 1e-3),
        (10.0, 5.0, 4e-3),
        (1.0, 0.3, 1e-2),
    ] {
        let r = stiffness_range(m, d, dt).unwrap();
        assert!(!r.damping_too_large);
        let report = |k: f64| check_gains(&[m], &[d], &[k], dt).unwrap();
        let inside = report(r.stable_below * (1.0 - 1e-6));
        let outside = report(r.stable_below * (1.0 + 1e-6));
        assert!(inside.stable && inside.passive, "{m} {d} {dt}: inside");
        assert!(!outside.stable && !outside.passive, "{m} {d} {dt}: outside");
        // The softer limits, as the check words them.
        let coarse = |k: f64| {
            report(k)
                .findings()
                .iter()
                .any(|f| matches!(f, Finding::CoarseSampling { .. }))
        };
        let overshoots = |k: f64| {
            report(k)
                .findings()
                .iter()
                .any(|f| matches!(f, Finding::Overshoots { .. }))
        };
        if r.well_sampled_up_to < r.stable_below {
            assert!(
                !coarse(r.well_sampled_up_to * (1.0 - 1e-6))
                    && coarse(r.well_sampled_up_to * (1.0 + 1e-6))
            );
        }
        assert!(
            !overshoots(r.overshoot_free_up_to * (1.0 - 1e-6))
                && overshoots(r.overshoot_free_up_to * (1.0 + 1e-6))
        );
    }
    // Damping beyond 2m/dt: no stiffness is stable.
    let r = stiffness_range(1.0, 2500.0, 1e-3).unwrap();
    assert!(r.damping_too_large && r.stable_below == 0.0);
    assert!(
        !check_gains(&[1.0], &[2500.0], &[100.0], 1e-3)
            .unwrap()
            .stable
    );
    assert!(stiffness_range(0.0, 1.0, 1e-3).is_err());
}
