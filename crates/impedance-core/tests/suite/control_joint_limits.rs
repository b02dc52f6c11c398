//! Joint-limit avoidance: the push at points worked by hand (zero outside the margin, `k·m` at
//! the limit, growing beyond it, damping only toward the limit, the clamp), nothing for a
//! continuous joint, refusals, and a law's torque with it = without it + the push − the faded
//! part of its pull toward the limit.
#![cfg(feature = "params")]

use crate::common::random_model;
use impedance_core::control::params::{self, Described};
use impedance_core::control::{
    ControlLaw, JointLimitAvoidance, JointPid, JointReference, LimitProfile, RobotState,
};
use impedance_core::{Data, Error, Model};

/// A random 3-joint model whose first joint is limited.
fn model() -> (Model, f64, f64) {
    let m = random_model(5, 3);
    let l = m.joints()[0].limits();
    (m.clone(), l.lower, l.upper)
}

#[test]
fn the_push_at_points_worked_by_hand() {
    let (m, lo, hi) = model();
    assert!(
        lo.is_finite() && hi.is_finite(),
        "joint 0 of the random model is limited"
    );
    let a = JointLimitAvoidance::new(&m, &[0.2; 3], &[50.0; 3], &[4.0; 3])
        .unwrap()
        .with_max_torque(&[1e9; 3])
        .unwrap();
    let lin = a.with_profile(LimitProfile::Linear);
    let mid = 0.5 * (lo + hi);
    if hi - lo > 0.4 {
        assert_eq!(a.torque(0, mid, 0.0), 0.0);
    }
    assert_eq!(a.torque(0, lo + 0.2, -1.0), 0.0, "the margin's edge");
    // At the limit: k·m = 10 N·m away from it, both profiles.
    assert!((a.torque(0, lo, 0.0) - 10.0).abs() < 1e-12);
    assert!((lin.torque(0, lo, 0.0) - 10.0).abs() < 1e-12);
    assert!((a.torque(0, hi, 0.0) + 10.0).abs() < 1e-12);
    // Halfway into the margin: linear 5; exponential (e^0.5 − 1)/(e − 1)·10.
    assert!((lin.torque(0, lo + 0.1, 0.0) - 5.0).abs() < 1e-12);
    let e = std::f64::consts::E;
    assert!((a.torque(0, lo + 0.1, 0.0) - 10.0 * (0.5_f64.exp() - 1.0) / (e - 1.0)).abs() < 1e-12);
    // Beyond the limit it keeps growing.
    assert!(a.torque(0, lo - 0.1, 0.0) > a.torque(0, lo, 0.0));
    // Damping acts only toward the limit, scaled by the depth (½ here): 4·2·½ = 4 N·m.
    assert!((lin.torque(0, lo + 0.1, -2.0) - (5.0 + 4.0)).abs() < 1e-12);
    assert!((lin.torque(0, lo + 0.1, 2.0) - 5.0).abs() < 1e-12);
    // The clamp.
    let clamped = a.with_max_torque(&[3.0; 3]).unwrap();
    assert_eq!(clamped.torque(0, lo - 1.0, -10.0), 3.0);
    // Far past the limit the push stays finite.
    assert!(a.torque(0, lo - 1e6, 0.0).is_finite());
}

#[test]
fn bad_avoidance_is_refused_and_continuous_joints_get_nothing() {
    let (m, _, _) = model();
    assert!(matches!(
        JointLimitAvoidance::new(&m, &[0.0; 3], &[1.0; 3], &[1.0; 3]),
        Err(Error::InvalidParameter { what: "margin", .. })
    ));
    assert!(JointLimitAvoidance::new(&m, &[0.1; 2], &[1.0; 3], &[1.0; 3]).is_err());
    assert!(JointLimitAvoidance::new(&m, &[0.1; 3], &[-1.0; 3], &[1.0; 3]).is_err());
    let mut p = params::JointPid::new(10.0, 0.0, 1.0);
    p.limit_avoidance = Some(params::LimitAvoidance {
        margin: params::Gain::Scalar(-1.0),
        ..params::LimitAvoidance::default()
    });
    let e = JointPid::from_params(&m, &p).unwrap_err();
    assert_eq!(e.what(), Some("limit_avoidance.margin"), "{e:?}");
    for (i, j) in m.joints().iter().enumerate() {
        if !j.limits().lower.is_finite() && !j.limits().upper.is_finite() {
            let a = JointLimitAvoidance::new(&m, &[0.1; 3], &[1.0; 3], &[1.0; 3]).unwrap();
            assert_eq!(a.torque(i, 1e3, -5.0), 0.0);
        }
    }
}

#[test]
fn a_law_adds_exactly_the_push_and_set_params_takes_it_away() {
    let (m, lo, _) = model();
    let mut p = params::JointPid::new(10.0, 0.0, 1.0);
    let plain = JointPid::from_params(&m, &p).unwrap();
    p.limit_avoidance = Some(params::LimitAvoidance::default());
    let mut with = JointPid::from_params(&m, &p).unwrap();
    let a = *with.limit_avoidance().unwrap();
    let mut plain = plain;
    let (mut d1, mut d2) = (Data::new(&m), Data::new(&m));
    let q = [lo + 0.02, 0.1, 0.2];
    let qd = [-0.3, 0.0, 0.1];
    let r = JointReference::position(&[lo - 1.0, 0.0, 0.0]).unwrap();
    let s = RobotState::new(&q, &qd);
    let t1 = plain.update(&m, &mut d1, &s, &r, 1e-3).unwrap();
    let t2 = with.update(&m, &mut d2, &s, &r, 1e-3).unwrap();
    let law = t1.torque.stiffness[0] + t1.torque.damping[0] + t1.torque.feedforward[0];
    let push = a.added(0, q[0], qd[0], law);
    assert!(a.torque(0, q[0], qd[0]) > 1.0);
    // The law pulls toward the lower limit (its target is beyond it): that pull is faded by
    // the depth into the margin, x = (0.1 − 0.02)/0.1 = 0.8.
    assert!(law < 0.0);
    assert!((push - (a.torque(0, q[0], qd[0]) - 0.8 * law)).abs() < 1e-9);
    let unsaturated = t2.torque.tau()[0].abs() < m.joints()[0].limits().effort;
    if unsaturated {
        assert!((t2.torque.tau()[0] - (t1.torque.tau()[0] + push)).abs() < 1e-9);
    }
    let mut off = with.params();
    off.limit_avoidance = None;
    with.set_params(&m, &off).unwrap();
    assert!(with.limit_avoidance().is_none());
}
