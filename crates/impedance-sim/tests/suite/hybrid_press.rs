//! `hybrid-press` on our simulator: S0 with x force-controlled presses Rapier's wall with
//! 10 N while sliding along y, through joint friction the law does not compensate — against
//! the same press without the force loop's integral and the press by stiffness.

use crate::common::scenario;
use serde_json::Value;

fn run(set: &[(&str, &str)]) -> Value {
    scenario("hybrid-press", set).unwrap()
}

fn num(m: &Value, k: &str) -> f64 {
    m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"))
}

#[test]
fn the_force_axis_holds_its_setpoint_while_the_others_track_the_slide() {
    let closed = run(&[]);
    let open = run(&[("force_integral", "0")]);
    let stiff = run(&[("force_control", "false")]);
    for (name, m) in [("closed", &closed), ("open", &open), ("stiffness", &stiff)] {
        eprintln!(
            "hybrid-press {name}: force error rms {:.4} N, max {:.4} N, after the slide {:.4} N, peak {:.2} N, path {:.3} mm",
            num(m, "rms_force_error_n"),
            num(m, "max_force_error_n"),
            num(m, "mean_force_after_slide_n"),
            num(m, "peak_force_n"),
            num(m, "max_path_error_m") * 1e3
        );
        assert_eq!(m["contact_lost"], Value::Bool(false), "{name}");
    }
    // Closed loop: within 0.2 N of 10 N all through the slide, 0.01 N after it.
    assert!(num(&closed, "max_force_error_n") < 0.2);
    assert!((num(&closed, "mean_force_after_slide_n") - 10.0).abs() < 0.01);
    // Without the integral the friction keeps the force off by tenths of a newton; the press by
    // stiffness is off by more (its force rests on the joint friction and the wall's place).
    assert!(num(&open, "rms_force_error_n") > 5.0 * num(&closed, "rms_force_error_n"));
    assert!((num(&open, "mean_force_after_slide_n") - 10.0).abs() > 0.2);
    assert!(num(&stiff, "rms_force_error_n") > 5.0 * num(&closed, "rms_force_error_n"));
    // The motion axes track the slide within the friction's share of the spring (0.2 N·m per
    // joint against 400 N/m: millimetres).
    assert!(num(&closed, "max_path_error_m") < 0.01);
}

#[test]
fn without_friction_force_and_path_are_exact_and_the_threshold_stops_the_wind_up() {
    let m = run(&[("joint_friction", "0")]);
    assert!(num(&m, "max_force_error_n") < 0.01, "{m}");
    assert!(num(&m, "max_path_error_m") < 1e-4, "{m}");
    // With the integral running on the approach through free space it winds up and the tip
    // strikes the wall harder.
    let with = num(&run(&[]), "peak_force_n");
    let without = num(&run(&[("contact_threshold", "0")]), "peak_force_n");
    assert!(
        without > with + 5.0,
        "peak {without} N without the threshold, {with} N with"
    );
}

#[test]
fn closed_on_the_observer_the_force_axis_is_as_good_as_the_estimate() {
    // Frictionless, the momentum observer's estimate is the contact's: within 0.05 N of 10 N.
    let clean = run(&[("force_source", "observer"), ("joint_friction", "0")]);
    assert!(num(&clean, "max_force_error_n") < 0.05, "{clean}");
    // With 0.2 N·m of joint friction the observer reads the friction as contact too: the loop
    // holds its estimate, not the wall's force — off by tenths of a newton, unlike the sensor.
    let rough = run(&[("force_source", "observer")]);
    let sensed = run(&[]);
    assert!(
        (num(&rough, "mean_force_after_slide_n") - 10.0).abs() > 0.1,
        "{rough}"
    );
    assert!(num(&rough, "rms_force_error_n") > 5.0 * num(&sensed, "rms_force_error_n"));
}
