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
