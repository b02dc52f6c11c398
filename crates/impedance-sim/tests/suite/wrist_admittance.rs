//! `wrist-admittance` on our simulator: the admittance driven by the measuring flange sensor
//! (contact, the last link's weight and inertial forces, read in the sensor's axes with an
//! offset), compensated with the law's model, against the same reading taken as it is.

use crate::common::scenario;
use serde_json::Value;

fn num(m: &Value, k: &str) -> f64 {
    m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"))
}

#[test]
fn the_compensated_flange_reading_yields_push_over_stiffness_and_holds_still_before() {
    let m = scenario("wrist-admittance", &[]).unwrap();
    let raw = scenario("wrist-admittance", &[("compensate", "false")]).unwrap();
    for (name, m) in [("compensated", &m), ("raw", &raw)] {
        eprintln!(
            "wrist-admittance {name}: drift before the push {:.4} mm, pushed {:.4} mm (expected {:.4}), off the axis {:.4} mm",
            num(m, "drift_before_push_m") * 1e3,
            num(m, "displacement_pushed_m") * 1e3,
            num(m, "expected_displacement_m") * 1e3,
            num(m, "off_axis_pushed_m") * 1e3
        );
    }
    // At rest under the 5 N push: the admittance's 200 N/m in series with S0's 1500 N/m, to 0.5 %.
    let (d, want) = (
        num(&m, "displacement_pushed_m"),
        num(&m, "expected_displacement_m"),
    );
    assert!((d - want).abs() < 5e-3 * want, "{d} vs {want}");
    assert!(num(&m, "off_axis_pushed_m") < 1e-4);
    // Before the push the arm holds its pose (the link's inertial forces aside: < 0.2 mm).
    assert!(num(&m, "drift_before_push_m") < 2e-4);
    // Taken as it is, the link's weight and the offset push the arm by centimetres.
    assert!(num(&raw, "drift_before_push_m") > 5e-3);
    assert!(num(&raw, "off_axis_pushed_m") > 5e-3);
}
