//! S0's selected axes (hybrid force/motion), against closed forms built from the law's own
//! spring wrench without a selection and the end effector's Jacobian from `frame_jacobian`:
//!
//! * every axis compliant is S0, bit for bit;
//! * a force axis replaces the spring's component by `F_d + k_p (F_d − F_m) + I` (base, tip
//!   and user frames), a free axis leaves nothing of the spring or the Cartesian damping;
//! * the Cartesian damping on a force axis acts on the tip's own velocity;
//! * the integral: its rate `k_i e`, its bound, the contact threshold, the hold after a
//!   saturated step; its reset; run-time changes keep the integral of a kept force axis;
//! * bad gains and setpoints are typed errors.
#![cfg(all(feature = "params", feature = "urdf"))]

use impedance_core::control::params::{self, AxisKind, Described, Gain, SelectedAxes};
use impedance_core::control::{
    AxisMode, CartesianImpedance, CartesianOutput, ControlLaw, PoseReference, RobotState,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{frame_placement, Data, Error, Matrix6, Model, Vector6};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

const URDF: &str = include_str!("../../urdf/kinova_gen3.urdf");
const Q: [f64; 7] = [0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2];
const QD: [f64; 7] = [0.3, -0.2, 0.4, 0.1, -0.5, 0.2, 0.3];
const DT: f64 = 1e-3;
const I: AxisKind = AxisKind::Impedance;

fn gen3() -> Model {
    Model::from_urdf_str(URDF, None).unwrap()
}

/// S0 with an anisotropic spring, joint damping, optional Cartesian damping `d`, no effort
/// bound (unless `effort`), and the selection `s`.
fn s0(model: &Model, d: f64, s: Option<SelectedAxes>, effort: f64) -> CartesianImpedance {
    let mut p = params::Cartesian::new(Gain::Vector(vec![300.0, 500.0, 400.0]), 25.0);
    p.joint_damping = Gain::Scalar(0.3);
    if d > 0.0 {
        p.cartesian_damping = Some(Gain::Vector(vec![d, 1.3 * d, 0.8 * d, 2.0, 2.5, 1.5]));
    }
    p.selection = s;
    p.limits = Some(params::Limits {
        effort: Some(Gain::Scalar(effort)),
        ..params::Limits::default()
    });
    CartesianImpedance::from_params(model, &p).unwrap()
}

/// A reference off the tip (so the spring pulls on every axis) with a twist.
fn reference(model: &Model) -> PoseReference {
    let x = frame_placement(model, &mut Data::new(model), &Q, model.ee_frame()).unwrap();
    let mut pose = x;
    pose.translation.vector += Vector3::new(0.03, -0.02, 0.025);
    pose.rotation =
        UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.05, 0.08)) * pose.rotation;
    let twist = Twist {
        linear: Vector3::new(0.2, -0.1, 0.15),
        angular: Vector3::new(0.3, 0.2, -0.4),
    };
    PoseReference::new(pose, twist, Twist::default())
}

fn measured() -> Wrench {
    Wrench {
        force: Vector3::new(4.0, -2.5, 6.0),
        torque: Vector3::new(0.3, -0.2, 0.5),
    }
}

fn step(model: &Model, law: &mut CartesianImpedance, w: Wrench) -> CartesianOutput {
    let state = RobotState::new(&Q, &QD).with_wrench(w);
    law.update(model, &mut Data::new(model), &state, &reference(model), DT)
        .unwrap()
}

fn selection(modes: [AxisKind; 6], frame: Option<params::Axes>) -> SelectedAxes {
    let mut s = SelectedAxes::new(modes);
    s.frame = frame;
    s.force = Gain::Vector(vec![7.0, -3.0, 5.0, 0.4, -0.2, 0.3]);
    s.force_proportional = Gain::Scalar(0.5);
    s.force_integral = Gain::Scalar(0.0);
    s
}

/// `Jᵀ w` at `Q`.
fn jt(model: &Model, w: &Vector6) -> Vec<f64> {
    let j = crate::common::ee_jacobian(model, &Q);
    (0..model.nv()).map(|c| j.column(c).dot(w)).collect()
}

/// `v` with both halves rotated by `r`.
fn rot6(r: &Matrix3<f64>, v: &Vector6) -> Vector6 {
    let (l, a) = (r * v.fixed_rows::<3>(0), r * v.fixed_rows::<3>(3));
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

fn close(a: &[f64], b: &[f64], tol: f64) -> f64 {
    let err = crate::common::max_abs(a.iter().zip(b).map(|(x, y)| x - y));
    assert!(err < tol, "{a:?} vs {b:?}: {err:e}");
    err
}

#[test]
fn every_axis_compliant_is_s0_bit_for_bit() {
    let model = gen3();
    let mut plain = s0(&model, 40.0, None, f64::INFINITY);
    let mut all = s0(&model, 40.0, Some(selection([I; 6], None)), f64::INFINITY);
    for _ in 0..3 {
        let (a, b) = (
            step(&model, &mut plain, measured()),
            step(&model, &mut all, measured()),
        );
        assert_eq!(a.torque.tau(), b.torque.tau());
        assert_eq!(a.wrench_world, b.wrench_world);
    }
}

/// In frame F (`r_wf`): the selected law's torque is plain S0's with the spring's components
/// on the force and free axes removed and the force command added, `Jᵀ (W_sel − W)`.
fn check_against_closed_form(
    frame: Option<params::Axes>,
    r_wf: impl Fn(&PoseReference) -> Matrix3<f64>,
) {
    let model = gen3();
    let modes = [AxisKind::Force, I, AxisKind::Free, I, AxisKind::Force, I];
    let mut plain = s0(&model, 0.0, None, f64::INFINITY);
    let mut sel = s0(&model, 0.0, Some(selection(modes, frame)), f64::INFINITY);
    let (a, b) = (
        step(&model, &mut plain, measured()),
        step(&model, &mut sel, measured()),
    );
    let r = r_wf(&reference(&model));
    let w_f = rot6(&r.transpose(), &a.wrench_world.to_vector6());
    let m_f = rot6(&r.transpose(), &measured().to_vector6());
    let f_d = [7.0, -3.0, 5.0, 0.4, -0.2, 0.3];
    let mut want_f = w_f;
    for (i, k) in modes.iter().enumerate() {
        match k {
            AxisKind::Impedance => {}
            AxisKind::Free => want_f[i] = 0.0,
            AxisKind::Force => want_f[i] = f_d[i] + 0.5 * (f_d[i] - m_f[i]),
        }
    }
    let want = rot6(&r, &want_f);
    let dtau = jt(&model, &(want - a.wrench_world.to_vector6()));
    let expected: Vec<f64> = a
        .torque
        .tau()
        .iter()
        .zip(&dtau)
        .map(|(x, d)| x + d)
        .collect();
    close(b.torque.tau(), &expected, 1e-9);
    close(
        b.wrench_world.to_vector6().as_slice(),
        want.as_slice(),
        1e-9,
    );
    // The selection matters: the force axes' command differs from the spring's by newtons.
    assert!((want - a.wrench_world.to_vector6()).norm() > 1.0);
}

#[test]
fn force_and_free_axes_in_the_base_frame_match_the_closed_form() {
    check_against_closed_form(Some(params::Axes::Named(params::AxesName::Base)), |_| {
        Matrix3::identity()
    });
}

#[test]
fn force_and_free_axes_in_the_tip_frame_turn_with_the_desired_orientation() {
    check_against_closed_form(None, |r| *r.pose.rotation.to_rotation_matrix().matrix());
}

#[test]
fn force_and_free_axes_in_a_user_frame_match_the_closed_form() {
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.7, 1.1));
    let c = q.coords;
    check_against_closed_form(
        Some(params::Axes::Quaternion([c.x, c.y, c.z, c.w])),
        move |_| *q.to_rotation_matrix().matrix(),
    );
}

#[test]
fn the_cartesian_damping_of_a_force_axis_acts_on_the_tips_own_velocity() {
    let model = gen3();
    let base = Some(params::Axes::Named(params::AxesName::Base));
    let modes = [AxisKind::Force, I, I, I, I, AxisKind::Free];
    // Zero force command (setpoint 0, k_p 0): what the selection leaves of the damping shows.
    let mut s = selection(modes, base);
    s.force = Gain::Scalar(0.0);
    s.force_proportional = Gain::Scalar(0.0);
    let (mut plain, mut sel) = (
        s0(&model, 40.0, None, f64::INFINITY),
        s0(&model, 40.0, Some(s), f64::INFINITY),
    );
    let (a, b) = (
        step(&model, &mut plain, Wrench::default()),
        step(&model, &mut sel, Wrench::default()),
    );
    // D_c is diagonal here: the spring's and damping's x and ωz components are replaced.
    let j = crate::common::ee_jacobian(&model, &Q);
    let v_tip: Vector6 = (0..7).map(|c| j.column(c) * QD[c]).sum();
    let d_c = Matrix6::from_diagonal(&Vector6::new(40.0, 52.0, 32.0, 2.0, 2.5, 1.5));
    // Plain S0's damping along x acts on v_tip,x − v_D,x at the tip point; the selected law's on v_tip,x.
    let mut want = b.wrench_world.to_vector6();
    want[0] = -(d_c * v_tip)[0];
    want[5] = 0.0;
    close(
        b.wrench_world.to_vector6().as_slice(),
        want.as_slice(),
        1e-12,
    );
    let w_plain = a.wrench_world.to_vector6();
    for i in 1..5 {
        assert!(
            (w_plain[i] - b.wrench_world.to_vector6()[i]).abs() < 1e-9,
            "axis {i}"
        );
    }
    assert!(
        (w_plain[0] - want[0]).abs() > 1.0,
        "the reference's twist no longer damps x"
    );
}

fn integral_law(model: &Model, threshold: f64, effort: f64) -> CartesianImpedance {
    let mut s = SelectedAxes::new([I, I, AxisKind::Force, I, I, I]);
    s.frame = Some(params::Axes::Named(params::AxesName::Base));
    s.force = Gain::Vector(vec![0.0, 0.0, 10.0, 0.0, 0.0, 0.0]);
    s.force_integral = Gain::Scalar(20.0);
    s.force_integral_limit = Gain::Scalar(3.0);
    s.force_contact_threshold = Gain::Scalar(threshold);
    s0(model, 0.0, Some(s), effort)
}

fn pressing(f_z: f64) -> Wrench {
    Wrench {
        force: Vector3::new(0.0, 0.0, f_z),
        torque: Vector3::zeros(),
    }
}

#[test]
fn the_integral_grows_at_its_rate_up_to_its_bound() {
    let model = gen3();
    let mut law = integral_law(&model, 0.0, f64::INFINITY);
    // e = 10 − 4 = 6 N: I grows by k_i e dt = 0.12 N a step until the bound 3 N.
    for n in 1..=40 {
        step(&model, &mut law, pressing(4.0));
        let i = law.selection().unwrap().integral()[2];
        let want = (0.12 * f64::from(n)).min(3.0);
        assert!((i - want).abs() < 1e-12, "step {n}: {i} vs {want}");
    }
    // Threshold 0 integrates whatever the measured force: pulling away from the surface too.
    let mut away = integral_law(&model, 0.0, f64::INFINITY);
    step(&model, &mut away, pressing(-2.0));
    assert!((away.selection().unwrap().integral()[2] - 0.24).abs() < 1e-12);
    // An error of the other sign winds it back.
    step(&model, &mut law, pressing(16.0));
    assert!((law.selection().unwrap().integral()[2] - (3.0 - 0.12)).abs() < 1e-12);
    // reset forgets it.
    law.reset();
    assert_eq!(law.selection().unwrap().integral()[2], 0.0);
}

#[test]
fn below_the_contact_threshold_the_integral_holds() {
    let model = gen3();
    let mut law = integral_law(&model, 1.0, f64::INFINITY);
    for _ in 0..10 {
        step(&model, &mut law, pressing(0.5));
    }
    assert_eq!(
        law.selection().unwrap().integral()[2],
        0.0,
        "no wind-up in free space"
    );
    step(&model, &mut law, pressing(1.0));
    assert!((law.selection().unwrap().integral()[2] - 20.0 * 9.0 * DT).abs() < 1e-12);
    // A negative setpoint: contact is a measured force ≤ −threshold.
    let mut s = SelectedAxes::new([I, I, AxisKind::Force, I, I, I]);
    s.frame = Some(params::Axes::Named(params::AxesName::Base));
    s.force = Gain::Vector(vec![0.0, 0.0, -10.0, 0.0, 0.0, 0.0]);
    s.force_contact_threshold = Gain::Scalar(1.0);
    let mut neg = s0(&model, 0.0, Some(s), f64::INFINITY);
    step(&model, &mut neg, pressing(2.0));
    assert_eq!(neg.selection().unwrap().integral()[2], 0.0);
    step(&model, &mut neg, pressing(-2.0));
    assert!(neg.selection().unwrap().integral()[2] < 0.0);
}

#[test]
fn after_a_saturated_step_the_integral_holds() {
    let model = gen3();
    // 1 N·m of effort: the spring and the gravity saturate every step.
    let mut law = integral_law(&model, 0.0, 1.0);
    let out = step(&model, &mut law, pressing(4.0));
    assert!(out.torque.flags.saturated);
    let first = law.selection().unwrap().integral()[2];
    assert!(
        (first - 0.12).abs() < 1e-12,
        "the first step integrates: {first}"
    );
    for _ in 0..5 {
        step(&model, &mut law, pressing(4.0));
    }
    assert_eq!(law.selection().unwrap().integral()[2], first);
}

#[test]
fn a_run_time_change_keeps_the_integral_of_a_kept_force_axis() {
    let model = gen3();
    let mut law = integral_law(&model, 0.0, f64::INFINITY);
    for _ in 0..5 {
        step(&model, &mut law, pressing(4.0));
    }
    let mut p = law.params();
    let s = p.selection.as_mut().unwrap();
    s.force = Gain::Vector(vec![0.0, 0.0, 12.0, 0.0, 0.0, 0.0]);
    s.modes[0] = AxisKind::Force;
    law.set_params(&model, &p).unwrap();
    let sel = law.selection().unwrap();
    assert!(
        (sel.integral()[2] - 0.6).abs() < 1e-12,
        "kept: {}",
        sel.integral()[2]
    );
    assert_eq!(sel.modes()[0], AxisMode::Force);
    assert_eq!(sel.setpoint()[2], 12.0);
    // The description round-trips.
    let again = CartesianImpedance::from_params(&model, &law.params()).unwrap();
    assert_eq!(again.params(), law.params());
    // Removing the selection at run time gives plain S0 back.
    let mut p = law.params();
    p.selection = None;
    law.set_params(&model, &p).unwrap();
    assert!(law.selection().is_none());
    // The setpoint alone, through the law.
    let mut with = integral_law(&model, 0.0, f64::INFINITY);
    with.set_force_setpoint(Vector6::new(0.0, 0.0, 3.0, 0.0, 0.0, 0.0))
        .unwrap();
    assert_eq!(with.selection().unwrap().setpoint()[2], 3.0);
}

#[test]
fn bad_force_parameters_are_typed_errors() {
    let model = gen3();
    let build = |f: &dyn Fn(&mut SelectedAxes)| {
        let mut s = SelectedAxes::new([AxisKind::Force, I, I, I, I, I]);
        f(&mut s);
        let mut p = params::Cartesian::new(300.0, 20.0);
        p.selection = Some(s);
        CartesianImpedance::from_params(&model, &p).map(|_| ())
    };
    for (what, f) in [
        (
            "force_integral",
            &(|s: &mut SelectedAxes| s.force_integral = Gain::Scalar(-1.0))
                as &dyn Fn(&mut SelectedAxes),
        ),
        ("force_proportional", &|s: &mut SelectedAxes| {
            s.force_proportional = Gain::Scalar(f64::NAN)
        }),
        ("force_integral_limit", &|s: &mut SelectedAxes| {
            s.force_integral_limit = Gain::Scalar(-2.0)
        }),
        ("force_contact_threshold", &|s: &mut SelectedAxes| {
            s.force_contact_threshold = Gain::Scalar(f64::INFINITY)
        }),
    ] {
        match build(f) {
            Err(Error::InvalidParameter { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        }
    }
    assert!(matches!(
        build(&|s| s.force = Gain::Scalar(f64::NAN)),
        Err(Error::NonFinite {
            what: "force_setpoint"
        })
    ));
    assert!(matches!(
        build(&|s| s.force = Gain::Vector(vec![1.0; 5])),
        Err(Error::DimensionMismatch { what: "force", .. })
    ));
    let mut plain = s0(&model, 0.0, None, f64::INFINITY);
    assert!(matches!(
        plain.set_force_setpoint(Vector6::zeros()),
        Err(Error::InvalidParameter {
            what: "force_setpoint",
            ..
        })
    ));
    let mut law = integral_law(&model, 0.0, f64::INFINITY);
    assert!(law.set_force_setpoint(Vector6::repeat(f64::NAN)).is_err());
    assert_eq!(
        law.selection().unwrap().setpoint()[2],
        10.0,
        "unchanged on error"
    );
}

#[test]
fn a_force_axis_closed_on_the_observer_reads_its_estimate_of_the_step_before() {
    let model = gen3();
    let law_with = |source: params::ForceSourceName, supervised: bool| {
        let mut s = selection(
            [AxisKind::Force, I, I, I, I, I],
            Some(params::Axes::Named(params::AxesName::Base)),
        );
        s.force_integral = Gain::Scalar(20.0);
        s.force_source = source;
        let mut p = params::Cartesian::new(Gain::Vector(vec![300.0, 500.0, 400.0]), 25.0);
        p.joint_damping = Gain::Scalar(0.3);
        p.selection = Some(s);
        if supervised {
            p.supervision = Some(params::Supervision::observing(50.0));
        }
        CartesianImpedance::from_params(&model, &p)
    };
    // Without an observer to read, refused.
    assert!(matches!(
        law_with(params::ForceSourceName::Observer, false),
        Err(Error::InvalidParameter {
            what: "selection.force_source",
            ..
        })
    ));
    let mut observed = law_with(params::ForceSourceName::Observer, true).unwrap();
    let mut sensed = law_with(params::ForceSourceName::Sensor, true).unwrap();
    // Both see the same first step; then the observer-fed law, whatever its wrench input, acts
    // as the sensor-fed one given the observer's estimate as its wrench.
    // (The observer's first estimate is zero: the sensor-fed law gets a zero wrench then.)
    step(&model, &mut observed, measured());
    step(&model, &mut sensed, Wrench::default());
    let mut seen: f64 = 0.0;
    for _ in 0..5 {
        let estimate = observed.supervision().unwrap().external_wrench().unwrap();
        seen = seen.max(estimate.force.norm());
        let a = step(&model, &mut observed, Wrench::default());
        let b = step(&model, &mut sensed, estimate);
        assert_eq!(a.torque.tau(), b.torque.tau());
        assert_eq!(
            observed.selection().unwrap().integral(),
            sensed.selection().unwrap().integral()
        );
    }
    assert!(
        seen > 0.1,
        "the observer sees the unbalanced torque: {seen}"
    );
    let p = observed.params();
    assert_eq!(
        p.selection.unwrap().force_source,
        params::ForceSourceName::Observer
    );
}
