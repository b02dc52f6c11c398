//! `figure-eight` on our simulator (Rapier's Gen3, not the core's model): the streamed
//! reference's feed-forward and the operational-space mode against plain S0 on the same path,
//! and the scenario's switches checked.

use crate::common::scenario;

fn worst(set: &[(&str, &str)]) -> f64 {
    let m = scenario("figure-eight", set).unwrap();
    m["max_tracking_error_m"].as_f64().unwrap()
}

#[test]
fn the_feedforward_and_the_osc_mode_track_the_figure_eight() {
    let plain = worst(&[]);
    let ff = worst(&[("feedforward", "true")]);
    let osc = worst(&[("feedforward", "true"), ("mode", "osc")]);
    eprintln!(
        "figure-eight worst error: plain {:.3} mm, feed-forward {:.4} mm, osc {:.4} mm",
        plain * 1e3,
        ff * 1e3,
        osc * 1e3
    );
    // Plain S0 lags the moving target by centimetres (its spring must pull the tip along);
    // with the reference's acceleration fed forward the tip stays within 0.1 mm of it.
    assert!(plain > 0.02, "plain S0 {plain:e} m");
    assert!(
        ff < 1e-4 && osc < 1e-4,
        "feed-forward {ff:e} m, osc {osc:e} m"
    );
    // A still path (size 0) is held exactly in every mode.
    assert!(worst(&[("size", "0"), ("feedforward", "true"), ("mode", "osc")]) < 1e-9);
}

#[test]
fn the_osc_mode_without_the_feedforward_is_refused() {
    let e = scenario("figure-eight", &[("mode", "osc")]).unwrap_err();
    assert!(e.to_string().contains("feedforward"), "{e}");
}

/// `impedance check-gains`' verdict against the law's own refusal: ur5-tracking's S1 checks
/// its sampled loop when it is built, so the scenario refuses exactly the gains the guidance
/// calls unstable on some axis.
#[test]
fn the_gain_guidance_calls_unstable_what_the_law_refuses() {
    use impedance_sim::scenarios::gain_guidance::guidance;
    let mut both = [0usize; 2];
    for (zeta, k) in [
        (1.0, 500.0),
        (0.01, 2000.0),
        (0.01, 300.0),
        (0.05, 20000.0),
        (0.5, 1e6),
    ] {
        let sets = vec![
            ("damping_ratio".to_string(), zeta.to_string()),
            ("stiffness".to_string(), k.to_string()),
        ];
        let g = guidance("ur5-tracking", &sets).unwrap();
        let stable = g["axes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|a| a["stable"] == true);
        let below = g["axes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|a| a["stiffness"].as_f64() < a["stable_below"].as_f64());
        assert_eq!(
            stable, below,
            "ζ {zeta}, k {k}: the range and the verdict agree"
        );
        let refs = [
            ("damping_ratio", sets[0].1.as_str()),
            ("stiffness", sets[1].1.as_str()),
        ];
        let run = crate::common::scenario("ur5-tracking", &refs);
        let refused = matches!(&run, Err(e) if e.to_string().contains("unstable"));
        assert_eq!(
            refused,
            !stable,
            "ζ {zeta}, k {k}: {:?}",
            run.as_ref().err()
        );
        both[usize::from(stable)] += 1;
    }
    assert!(
        both[0] > 0 && both[1] > 0,
        "both verdicts are exercised: {both:?}"
    );
    let e = guidance("dual-arm", &[]).unwrap_err();
    assert!(e.to_string().contains("no Cartesian impedance"), "{e}");
    assert!(guidance("kinova-wall", &[("controller".into(), "joint-pd".into())]).is_err());
}
