//! S0's admittance from a wrist sensor:
//!
//! * the sensor model against a reading built by hand from a known contact wrench, the tool's
//!   weight and the offset (a point mass in the sensor frame, the controlled frame's body, the
//!   model's payload; a sensor away from the controlled frame);
//! * the SE(3) admittance against the analytic response of `m ẍ + d ẋ + k x = w` (an
//!   underdamped step on a translation and on a rotation axis), its rest at `w / k` on every
//!   axis of a user frame, and its stability at a step far beyond `√(m/k)`;
//! * the law: at rest with no wrench it is S0; with a wrench it tracks the frame the same
//!   admittance gives on its own; run-time changes keep the displacement; bad values are typed
//!   errors.
#![cfg(all(feature = "params", feature = "urdf"))]

use impedance_core::control::params::{self, Described, Gain, Sensor, SensorAdmittance, Tool};
use impedance_core::control::{
    CartesianImpedance, ControlLaw, PoseReference, RobotState, SpatialAdmittance, StiffnessFrame,
    ToolWeight, WristSensor,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{
    frame_placement, Data, Error, FrameId, Model, Payload, PayloadGravity, Vector6,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

const URDF: &str = include_str!("../../urdf/kinova_gen3.urdf");
const Q: [f64; 7] = [0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2];
const DT: f64 = 1e-3;

fn gen3() -> Model {
    Model::from_urdf_str(URDF, None).unwrap()
}

fn sensor_pose() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.01, -0.02, -0.03),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 1.1)),
    )
}

/// What the sensor at `X_WS` reads for a contact wrench `contact` (world, about `p_E`), a tool
/// of `mass` at `com` (world), and `offset`: by hand, the reverse of the compensation.
fn reading(
    x_we: &Isometry3<f64>,
    x_ws: &Isometry3<f64>,
    contact: &Wrench,
    mass: f64,
    com: &Vector3<f64>,
    offset: &Vector6,
    g: &Vector3<f64>,
) -> Wrench {
    let weight = g * mass;
    let (p_e, p_s) = (x_we.translation.vector, x_ws.translation.vector);
    // The sensor passes to the tool what it exerts on the environment less its weight.
    let f = contact.force - weight;
    let m_about_s = contact.torque + (p_e - p_s).cross(&contact.force) - (com - p_s).cross(&weight);
    let r_sw = x_ws.rotation.inverse();
    Wrench {
        force: r_sw * f + Vector3::new(offset[0], offset[1], offset[2]),
        torque: r_sw * m_about_s + Vector3::new(offset[3], offset[4], offset[5]),
    }
}

fn contact() -> Wrench {
    Wrench {
        force: Vector3::new(3.0, -4.0, 7.5),
        torque: Vector3::new(0.4, 0.25, -0.6),
    }
}

fn offset() -> Vector6 {
    Vector6::new(1.5, -2.0, 0.7, 0.12, -0.05, 0.09)
}

fn check_compensation(
    model: &Model,
    tool: ToolWeight,
    mass_com: impl Fn(&Model, &Data, &Isometry3<f64>) -> (f64, Vector3<f64>),
) {
    let ee = model.ee_frame();
    let mut data = Data::new(model);
    let x_we = frame_placement(model, &mut data, &Q, ee).unwrap();
    let x_ws = x_we * sensor_pose();
    let (mass, com) = mass_com(model, &data, &x_ws);
    assert!(mass > 0.1, "a tool that weighs something: {mass} kg");
    let r = reading(
        &x_we,
        &x_ws,
        &contact(),
        mass,
        &com,
        &offset(),
        &model.gravity(),
    );
    let s = WristSensor::new(sensor_pose(), offset(), tool).unwrap();
    let w = s.contact_wrench(model, &data, ee, &r).unwrap();
    let err = (w.to_vector6() - contact().to_vector6()).amax();
    assert!(err < 1e-12, "{tool:?}: {err:e}");
    // Without the tool's weight and the offset the reading is off by newtons.
    let bare = WristSensor::new(sensor_pose(), Vector6::zeros(), ToolWeight::None).unwrap();
    let w = bare.contact_wrench(model, &data, ee, &r).unwrap();
    assert!((w.to_vector6() - contact().to_vector6()).amax() > 1.0);
}

#[test]
fn the_sensor_model_removes_a_point_tool_and_the_offset() {
    let com_s = Vector3::new(0.02, 0.01, 0.08);
    check_compensation(
        &gen3(),
        ToolWeight::Point {
            mass: 0.9,
            com: com_s,
        },
        |_, _, x_ws| (0.9, (x_ws * nalgebra::Point3::from(com_s)).coords),
    );
}

#[test]
fn the_sensor_model_removes_the_controlled_frames_body() {
    check_compensation(&gen3(), ToolWeight::Body, |m, _, _| {
        // The end effector's body: the last joint's link (and its fixed children).
        let body = m.joints().last().unwrap();
        let mut data = Data::new(m);
        impedance_core::forward_kinematics(m, &mut data, &Q).unwrap();
        let x_b = data.body_pose(m.nv() - 1).unwrap();
        (
            body.inertia().mass,
            (x_b * nalgebra::Point3::from(body.inertia().com)).coords,
        )
    });
}

#[test]
fn the_sensor_model_removes_the_models_payload() {
    let mut model = gen3();
    let p = Payload::point_mass(1.2, Vector3::new(0.0, 0.03, 0.05));
    model
        .set_payload(model.ee_frame(), &p, PayloadGravity::Compensated)
        .unwrap();
    check_compensation(&model, ToolWeight::Payload, |m, _, _| {
        let x = frame_placement(m, &mut Data::new(m), &Q, m.ee_frame()).unwrap();
        (1.2, (x * nalgebra::Point3::from(p.com)).coords)
    });
}

/// `x(t)` of `m ẍ + d ẋ + k x = w` from rest at 0, underdamped.
fn analytic(m: f64, d: f64, k: f64, w: f64, t: f64) -> f64 {
    let wn = (k / m).sqrt();
    let z = d / (2.0 * (k * m).sqrt());
    assert!(z < 1.0);
    let wd = wn * (1.0 - z * z).sqrt();
    w / k * (1.0 - (-z * wn * t).exp() * ((wd * t).cos() + z * wn / wd * (wd * t).sin()))
}

#[test]
fn the_admittance_follows_the_second_order_response_on_translation_and_rotation() {
    let (m, d, k) = (2.0, 8.0, 200.0);
    let mass = Vector6::new(m, m, m, 0.05, 0.05, 0.05);
    let damping = Vector6::new(d, d, d, 0.2, 0.2, 0.2);
    let stiffness = Vector6::new(k, k, k, 5.0, 5.0, 5.0);
    let mut a = SpatialAdmittance::new(StiffnessFrame::Base, mass, damping, stiffness).unwrap();
    let reference = PoseReference::from(Isometry3::translation(0.3, 0.1, 0.5));
    let w = Wrench {
        force: Vector3::new(0.0, 4.0, 0.0),
        torque: Vector3::new(0.0, 0.0, 0.2),
    };
    let dt = 1e-4;
    let mut worst: f64 = 0.0;
    for n in 1..=20_000 {
        let c = a.step(&reference, &w, dt).unwrap();
        let t = f64::from(n) * dt;
        let y = c.pose.translation.vector.y - 0.1;
        let angle = c.pose.rotation.scaled_axis().z;
        worst = worst
            .max((y - analytic(m, d, k, 4.0, t)).abs() / (4.0 / k))
            .max((angle - analytic(0.05, 0.2, 5.0, 0.2, t)).abs() / (0.2 / 5.0));
        // The other axes stay at rest.
        let p = c.pose.translation.vector;
        assert!((p.x - 0.3).abs() < 1e-15 && (p.z - 0.5).abs() < 1e-15);
    }
    eprintln!("admittance vs the analytic response: worst {worst:e} of the step");
    // Backward Euler is first order: at dt = 0.1 ms the response is within 1 % of the step.
    assert!(worst < 0.01, "{worst}");
}

#[test]
fn at_rest_the_admittance_yields_w_over_k_on_every_axis_of_its_frame_at_any_step() {
    let r_wu = UnitQuaternion::from_scaled_axis(Vector3::new(0.5, -0.3, 0.8));
    let mass = Vector6::new(1.0, 2.0, 3.0, 0.05, 0.08, 0.1);
    let stiffness = Vector6::new(100.0, 200.0, 300.0, 5.0, 8.0, 10.0);
    let damping = SpatialAdmittance::critical(&mass, &stiffness, &Vector6::repeat(0.7));
    let w_u = Vector6::new(2.0, -3.0, 4.5, 0.05, -0.04, 0.03);
    let w = Wrench {
        force: r_wu * Vector3::new(w_u[0], w_u[1], w_u[2]),
        torque: r_wu * Vector3::new(w_u[3], w_u[4], w_u[5]),
    };
    // 1 ms, and 1 s: far beyond √(m/k) ≈ 0.1 s, where an explicit step would diverge.
    for dt in [1e-3, 1.0] {
        let mut a =
            SpatialAdmittance::new(StiffnessFrame::User(r_wu), mass, damping, stiffness).unwrap();
        let reference = PoseReference::from(Isometry3::identity());
        let mut c = reference;
        for _ in 0..(20.0 / dt) as usize {
            c = a.step(&reference, &w, dt).unwrap();
            assert!(c.pose.translation.vector.norm() < 1.0, "bounded at dt {dt}");
        }
        let p_u = r_wu.inverse() * c.pose.translation.vector;
        let e_u = r_wu.inverse() * c.pose.rotation.scaled_axis();
        for i in 0..3 {
            assert!(
                (p_u[i] - w_u[i] / stiffness[i]).abs() < 1e-6,
                "dt {dt} axis {i}"
            );
            // Small rotations: the log of the displacement is the torque over k (to 2nd order).
            let want = w_u[3 + i] / stiffness[3 + i];
            assert!(
                (e_u[i] - want).abs() < 1e-3 * want.abs().max(1e-3),
                "dt {dt} axis {}",
                3 + i
            );
        }
    }
}

fn s0(model: &Model, admittance: Option<SensorAdmittance>) -> CartesianImpedance {
    let mut p = params::Cartesian::new(1500.0, 60.0);
    p.joint_damping = Gain::Scalar(0.5);
    p.cartesian_damping = Some(Gain::Vector(vec![110.0, 110.0, 110.0, 3.5, 3.5, 3.5]));
    p.admittance = admittance;
    CartesianImpedance::from_params(model, &p).unwrap()
}

fn admittance() -> SensorAdmittance {
    let mut a = SensorAdmittance::new(
        Gain::Vector(vec![2.0, 2.0, 2.0, 0.05, 0.05, 0.05]),
        Gain::Vector(vec![200.0, 200.0, 200.0, 10.0, 10.0, 10.0]),
    );
    a.frame = Some(params::Axes::Named(params::AxesName::Base));
    a
}

#[test]
fn the_law_tracks_the_frame_the_admittance_gives() {
    let model = gen3();
    let mut data = Data::new(&model);
    let x = frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    let reference = PoseReference::new(
        x,
        Twist {
            linear: Vector3::new(0.05, 0.0, -0.02),
            angular: Vector3::zeros(),
        },
        Twist::default(),
    );
    let qd = [0.1, -0.2, 0.05, 0.0, 0.3, -0.1, 0.2];
    // No wrench, at rest on the reference: S0 (to rounding of the pose's round trip).
    let (mut plain, mut with) = (s0(&model, None), s0(&model, Some(admittance())));
    let st = RobotState::new(&Q, &qd);
    let a = plain
        .update(&model, &mut data, &st, &reference, DT)
        .unwrap();
    let b = with.update(&model, &mut data, &st, &reference, DT).unwrap();
    let err = a
        .torque
        .tau()
        .iter()
        .zip(b.torque.tau())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-9, "{err:e}");
    // A wrench on the tool: the law's compliant frame is the standalone admittance's, and the
    // law equals S0 given that frame as its reference.
    let (mut with, mut alone) = (
        s0(&model, Some(admittance())),
        admittance().build().unwrap(),
    );
    let push = Wrench {
        force: Vector3::new(0.0, -6.0, 2.0),
        torque: Vector3::new(0.1, 0.0, 0.0),
    };
    let mut plain = s0(&model, None);
    for _ in 0..50 {
        // The law's `wrench` input is what the tool exerts: the push on it is its negative.
        let exerted = Wrench {
            force: -push.force,
            torque: -push.torque,
        };
        let st = RobotState::new(&Q, &qd).with_wrench(exerted);
        let out = with.update(&model, &mut data, &st, &reference, DT).unwrap();
        let c = alone.admittance.step(&reference, &push, DT).unwrap();
        let law_c = *with.admittance().unwrap().compliant().unwrap();
        assert_eq!(law_c, c);
        let want = plain.update(&model, &mut data, &st, &c, DT).unwrap();
        assert_eq!(out.torque.tau(), want.torque.tau());
    }
    let d = with
        .admittance()
        .unwrap()
        .compliant()
        .unwrap()
        .pose
        .translation
        .vector
        - x.translation.vector;
    assert!(d.y < -1e-4 && d.z > 1e-5, "yields along the push: {d:?}");
    // A run-time change keeps the displacement; reset forgets it.
    let mut p = with.params();
    p.admittance.as_mut().unwrap().stiffness = Gain::Scalar(400.0);
    with.set_params(&model, &p).unwrap();
    let (disp, _, _) = with.admittance().unwrap().admittance.displacement();
    assert!(disp.norm() > 1e-4);
    with.reset();
    assert_eq!(
        with.admittance().unwrap().admittance.displacement().0,
        Vector3::zeros()
    );
    let again = CartesianImpedance::from_params(&model, &with.params()).unwrap();
    assert_eq!(again.params(), with.params());
}

#[test]
fn the_sensor_reading_reaches_the_force_axes_compensated() {
    // With a sensor, the selection's force loop reads the compensated wrench, not the raw one.
    let model = gen3();
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let x_we = frame_placement(&model, &mut data, &Q, ee).unwrap();
    let x_ws = x_we * sensor_pose();
    let r = reading(
        &x_we,
        &x_ws,
        &contact(),
        0.0,
        &Vector3::zeros(),
        &offset(),
        &model.gravity(),
    );
    let mut a = admittance();
    a.sensor = Some(Sensor {
        pose: Some(params::Pose::of(&sensor_pose())),
        offset: Gain::of_slice(offset().as_slice()),
        tool: Some(Tool::Named(params::ToolName::None)),
    });
    let mut law = s0(&model, Some(a));
    let st = RobotState::new(&Q, &[0.0; 7]).with_wrench(r);
    law.update(&model, &mut data, &st, &PoseReference::from(x_we), DT)
        .unwrap();
    let w = law.admittance().unwrap().contact_wrench();
    assert!((w.to_vector6() - contact().to_vector6()).amax() < 1e-12);
}

#[test]
fn bad_admittances_are_typed_errors() {
    let model = gen3();
    let build = |a: SensorAdmittance| {
        let mut p = params::Cartesian::new(1500.0, 60.0);
        p.admittance = Some(a);
        CartesianImpedance::from_params(&model, &p).map(|_| ())
    };
    // An axis without stiffness and only a ratio: no damping at all — refused.
    let e = build(SensorAdmittance::new(2.0, 0.0)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                what: "admittance.damping",
                ..
            }
        ),
        "{e:?}"
    );
    let mut ok = SensorAdmittance::new(2.0, 0.0);
    ok.damping = Some(Gain::Scalar(20.0));
    build(ok).unwrap();
    assert!(matches!(
        build(SensorAdmittance::new(0.0, 100.0)),
        Err(Error::InvalidParameter {
            what: "admittance mass",
            ..
        })
    ));
    assert!(matches!(
        build(SensorAdmittance::new(Gain::Vector(vec![1.0; 4]), 100.0)),
        Err(Error::DimensionMismatch {
            what: "admittance.mass",
            ..
        })
    ));
    let mut neg = SensorAdmittance::new(2.0, 100.0);
    neg.sensor = Some(Sensor {
        pose: None,
        offset: Gain::Scalar(0.0),
        tool: Some(Tool::Point {
            mass: -1.0,
            com: [0.0; 3],
        }),
    });
    assert!(build(neg).is_err());
    assert!(WristSensor::new(
        Isometry3::identity(),
        Vector6::repeat(f64::NAN),
        ToolWeight::None
    )
    .is_err());
    let mut a = SpatialAdmittance::new(
        StiffnessFrame::Tip,
        Vector6::repeat(1.0),
        Vector6::repeat(1.0),
        Vector6::repeat(1.0),
    )
    .unwrap();
    let r = PoseReference::from(Isometry3::identity());
    assert!(a.step(&r, &Wrench::default(), 0.0).is_err());
    let nan = Wrench {
        force: Vector3::repeat(f64::NAN),
        torque: Vector3::zeros(),
    };
    assert!(matches!(a.step(&r, &nan, DT), Err(Error::NonFinite { .. })));
    assert_eq!(a.displacement().0, Vector3::zeros(), "unchanged on error");
    let _ = FrameId(0);
}

#[test]
fn an_admittance_driven_by_the_observer_reads_its_estimate_of_the_step_before() {
    let model = gen3();
    let law_with = |source: params::ForceSourceName, supervised: bool, sensor: bool| {
        let mut a = admittance();
        a.force_source = source;
        if sensor {
            a.sensor = Some(Sensor {
                pose: None,
                offset: Gain::Scalar(0.0),
                tool: None,
            });
        }
        let mut p = params::Cartesian::new(1500.0, 60.0);
        p.joint_damping = Gain::Scalar(0.5);
        p.admittance = Some(a);
        if supervised {
            p.supervision = Some(params::Supervision::observing(50.0));
        }
        CartesianImpedance::from_params(&model, &p)
    };
    let observer = params::ForceSourceName::Observer;
    // Without an observer to read, or with a sensor model the estimate would not fit: refused.
    for (supervised, sensor) in [(false, false), (true, true)] {
        let e = law_with(observer, supervised, sensor)
            .map(|_| ())
            .unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    what: "admittance.force_source",
                    ..
                }
            ),
            "{e:?}"
        );
    }
    let mut observed = law_with(observer, true, false).unwrap();
    let mut sensed = law_with(params::ForceSourceName::Sensor, true, false).unwrap();
    let mut data = Data::new(&model);
    // The reference 2 cm off the tip: the law's torque, unbalanced at a constant state, is
    // what the observer reads.
    let mut x = frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    x.translation.vector.x += 0.02;
    let reference = PoseReference::from(x);
    let qd = [0.1, -0.2, 0.05, 0.0, 0.3, -0.1, 0.2];
    let mut step = |law: &mut CartesianImpedance, w: Wrench| {
        let st = RobotState::new(&Q, &qd).with_wrench(w);
        law.update(&model, &mut data, &st, &reference, DT).unwrap()
    };
    // The observer's first estimate is zero: the sensor-fed law gets a zero wrench then; after
    // it, whatever its wrench input, the observer-fed law acts as the sensor-fed one given the
    // estimate, bit for bit, and its compliant frame moves as the estimate pushes it.
    let pushed = Wrench {
        force: Vector3::new(4.0, -2.5, 6.0),
        torque: Vector3::new(0.3, -0.2, 0.5),
    };
    step(&mut observed, pushed);
    step(&mut sensed, Wrench::default());
    let mut seen: f64 = 0.0;
    for _ in 0..5 {
        let estimate = observed.supervision().unwrap().external_wrench().unwrap();
        seen = seen.max(estimate.force.norm());
        let a = step(&mut observed, pushed);
        let b = step(&mut sensed, estimate);
        assert_eq!(a.torque.tau(), b.torque.tau());
        let (ca, cb) = (
            observed.admittance().unwrap().compliant().unwrap(),
            sensed.admittance().unwrap().compliant().unwrap(),
        );
        assert_eq!(ca, cb);
        assert_eq!(
            observed.admittance().unwrap().contact_wrench(),
            &estimate,
            "the estimate is the contact the law and its readers see"
        );
    }
    assert!(
        seen > 0.1,
        "the observer sees the unbalanced torque: {seen}"
    );
    let moved = observed.admittance().unwrap().compliant().unwrap().pose;
    assert!((moved.translation.vector - x.translation.vector).norm() > 0.0);
    let p = observed.params();
    assert_eq!(p.admittance.unwrap().force_source, observer);
}
