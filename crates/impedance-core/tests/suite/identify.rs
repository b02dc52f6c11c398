//! The friction fit recovers a Stribeck curve from samples on it (exactly without noise,
//! within 2 % with ±0.02 N·m of it), and refuses samples that cannot separate its terms.

use impedance_core::identify::{fit_friction, FrictionFit};
use impedance_core::random::SplitMix64;
use impedance_core::Error;

const TRUTH: FrictionFit = FrictionFit {
    coulomb: 1.2,
    stiction: 2.0,
    stribeck_velocity: 0.08,
    viscous: 0.7,
    rms: 0.0,
};

fn speeds() -> Vec<f64> {
    let up: Vec<f64> = [0.01, 0.02, 0.04, 0.06, 0.1, 0.15, 0.25, 0.4, 0.7, 1.0].to_vec();
    up.iter().copied().chain(up.iter().map(|v| -v)).collect()
}

#[test]
fn the_fit_recovers_a_stribeck_curve() {
    let qd = speeds();
    let tau: Vec<f64> = qd.iter().map(|v| TRUTH.torque(*v)).collect();
    let f = fit_friction(&qd, &tau).unwrap();
    for (got, want) in [
        (f.coulomb, TRUTH.coulomb),
        (f.stiction, TRUTH.stiction),
        (f.stribeck_velocity, TRUTH.stribeck_velocity),
        (f.viscous, TRUTH.viscous),
    ] {
        assert!((got - want).abs() < 1e-6 * want, "{f:?}");
    }
    assert!(f.rms < 1e-9);
    let mut r = SplitMix64::new(7);
    let noisy: Vec<f64> = tau.iter().map(|t| t + r.range(-0.02, 0.02)).collect();
    let f = fit_friction(&qd, &noisy).unwrap();
    for (got, want) in [
        (f.coulomb, TRUTH.coulomb),
        (f.stiction, TRUTH.stiction),
        (f.stribeck_velocity, TRUTH.stribeck_velocity),
        (f.viscous, TRUTH.viscous),
    ] {
        assert!((got - want).abs() < 0.02 * want, "{f:?}");
    }
}

#[test]
fn samples_that_cannot_separate_the_terms_are_refused() {
    let bad = |qd: &[f64], tau: &[f64]| {
        matches!(
            fit_friction(qd, tau),
            Err(Error::InvalidParameter { .. } | Error::DimensionMismatch { .. })
        )
    };
    assert!(bad(&[0.1, -0.1, 0.2], &[1.0, -1.0, 1.1]));
    assert!(bad(&[0.1, -0.1, 0.2, 0.0], &[1.0, -1.0, 1.1, 0.0]));
    assert!(bad(&[0.1, -0.1, 0.1, -0.1], &[1.0, -1.0, 1.0, -1.0]));
    assert!(bad(&[0.1, -0.1, 0.2, f64::NAN], &[1.0, -1.0, 1.1, 1.0]));
    assert!(bad(&[0.1, -0.1, 0.2, 0.4], &[1.0, -1.0]));
}
