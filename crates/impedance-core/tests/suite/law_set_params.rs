//! Run-time changes by name (`Described::set_params`): a changed run-time field does what the
//! law's typed setter does (bit for bit, over a run with the law's state carried through), a
//! changed construction-only field is refused naming it, and a refused change changes nothing.
#![cfg(feature = "params")]

use crate::law_params::{s0_description, setup, torques};
use impedance_core::control::params::{self, Axes, AxesName, Described, Gain, Limits, Tank};
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, ControlLaw, ForceReference, HoganImpedance,
    HoganReference, JointPid, JointReference, NullspacePosture, PoseReference, SafetyLimits,
    StiffnessFrame,
};
use impedance_core::{Error, Matrix6, Model, Vector6};

/// Two laws from `p`, run alike; one is given its own `params()` back: both go on alike.
fn unchanged_by_its_own_params<L>(model: &Model, p: &L::Params, reference: &L::Reference)
where
    L: Described<Plant = Model> + ControlLaw<Plant = Model>,
    L::Output: impedance_core::control::LawOutput,
{
    let (mut a, mut b) = (
        L::from_params(model, p).unwrap(),
        L::from_params(model, p).unwrap(),
    );
    torques(model, &mut a, reference, 1);
    torques(model, &mut b, reference, 1);
    let now = a.params();
    a.set_params(model, &now).unwrap();
    assert_eq!(a.params(), now, "{}", L::KIND);
    assert_eq!(
        torques(model, &mut a, reference, 2),
        torques(model, &mut b, reference, 2),
        "{}: set_params(params()) changes nothing",
        L::KIND
    );
}

fn hogan_description() -> params::Hogan {
    let mut p = params::Hogan::new(2.0, Gain::Scalar(300.0));
    p.tank = Some(Tank {
        initial: 0.05,
        floor: 0.01,
        max: 1.0,
        fade: 0.0,
    });
    p
}

fn hogan_reference() -> HoganReference {
    HoganReference {
        pose: setup().1,
        twist: Default::default(),
        acceleration: Default::default(),
        force: Default::default(),
    }
}

#[test]
fn every_law_is_unchanged_by_its_own_params() {
    let (model, x) = setup();
    unchanged_by_its_own_params::<CartesianImpedance>(
        &model,
        &s0_description(),
        &PoseReference::from(x),
    );
    unchanged_by_its_own_params::<HoganImpedance>(&model, &hogan_description(), &hogan_reference());
    let pid = params::JointPid::new(100.0, 1.0, 5.0);
    let q_d = JointReference::position(&[0.3; 7]).unwrap();
    unchanged_by_its_own_params::<JointPid>(&model, &pid, &q_d);
    let nullspace = params::Nullspace {
        stiffness: Gain::Scalar(4.0),
        damping: Gain::Scalar(0.5),
        frame: None,
        regularization: 1e-6,
        manipulability_gain: 0.0,
        limits: None,
        friction: None,
        limit_avoidance: None,
        supervision: None,
    };
    unchanged_by_its_own_params::<NullspacePosture>(&model, &nullspace, &q_d);
    let adaptive =
        AdaptiveForceTracking::new(&model, model.ee_frame(), crate::common::adaptive_params())
            .unwrap()
            .params();
    let f_d = ForceReference::track(nalgebra::Vector3::new(5.0, 0.0, 0.0));
    unchanged_by_its_own_params::<AdaptiveForceTracking>(&model, &adaptive, &f_d);
}

#[test]
fn s0_changes_by_name_are_its_typed_setters() {
    let (model, x) = setup();
    let reference = PoseReference::from(x);
    let p = s0_description();
    let mut by_name = CartesianImpedance::from_params(&model, &p).unwrap();
    let mut typed = CartesianImpedance::from_params(&model, &p).unwrap();
    let first = torques(&model, &mut by_name, &reference, 1);
    assert_eq!(first, torques(&model, &mut typed, &reference, 1));

    let mut changed = by_name.params();
    changed.k_t = Gain::Scalar(900.0); // stiffer: paid by the tank
    changed.k_c = Gain::Scalar(0.0);
    changed.joint_damping = Gain::Scalar(4.0);
    changed.cartesian_damping = None;
    changed.stiffness_frame = Some(Axes::Named(AxesName::Tip));
    changed.posture = Some(vec![0.3; 7]);
    changed.limits = Some(Limits {
        effort: Some(Gain::Scalar(30.0)),
        ..changed.limits.clone().unwrap()
    });
    by_name.set_params(&model, &changed).unwrap();

    typed.set_spring(changed.spring().unwrap());
    typed
        .set_damping(impedance_core::JointVector::repeat(4.0), Matrix6::zeros())
        .unwrap();
    typed.set_stiffness_frame(StiffnessFrame::Tip, 0.0).unwrap();
    typed.set_posture(&[0.3; 7]).unwrap();
    let limits = (*typed.limits()).with_effort(&[30.0; 7]).unwrap();
    typed.set_limits(limits);

    let by_name_torques = torques(&model, &mut by_name, &reference, 2);
    assert_eq!(by_name_torques, torques(&model, &mut typed, &reference, 2));
    assert_eq!(by_name.params(), typed.params());
    assert_eq!(
        by_name.params().k_t.square::<3>("k_t").unwrap(),
        nalgebra::Matrix3::identity() * 900.0
    );
    // The new limit holds.
    let peak = by_name_torques
        .iter()
        .flatten()
        .fold(0.0_f64, |m, t| m.max(t.abs()));
    assert!(
        peak <= 30.0 + 1e-9,
        "peak torque {peak} under a 30 N·m limit"
    );
    // Against the old description the run differs (the change did something).
    assert_ne!(by_name_torques, first);
}

#[test]
fn construction_only_changes_are_refused_and_change_nothing() {
    let (model, x) = setup();
    let reference = PoseReference::from(x);
    let p = s0_description();
    let mut law = CartesianImpedance::from_params(&model, &p).unwrap();
    let mut twin = CartesianImpedance::from_params(&model, &p).unwrap();
    torques(&model, &mut law, &reference, 1);
    torques(&model, &mut twin, &reference, 1);
    let now = law.params();

    type Change = fn(&mut params::Cartesian);
    let refused: [(&str, Change); 7] = [
        ("frame", |c| c.frame = Some(params::FrameRef::Index(0))),
        ("gravity_compensation", |c| c.gravity_compensation = false),
        ("setpoint_time_constant", |c| c.setpoint_time_constant = 0.5),
        ("tank", |c| c.tank = None),
        ("posture_stiffness", |c| {
            c.posture_stiffness = Some(Gain::Scalar(9.0));
        }),
        ("posture_damping", |c| {
            c.posture_damping = Some(Gain::Scalar(9.0))
        }),
        ("posture", |c| {
            (c.posture, c.posture_stiffness, c.posture_damping) = (None, None, None);
        }),
    ];
    for (field, change) in refused {
        let mut c = now.clone();
        c.k_t = Gain::Scalar(1000.0); // a run-time change beside it is not taken either
        change(&mut c);
        match law.set_params(&model, &c) {
            Err(Error::InvalidParameter { what, .. }) => assert_eq!(what, field),
            other => panic!("{field}: expected a refusal naming it, got {other:?}"),
        }
        assert_eq!(law.params(), now, "{field}: nothing changed");
    }
    // A bad value of a run-time field: the core's error naming it; nothing changed.
    let mut c = now.clone();
    c.posture = Some(vec![0.3; 7]);
    c.k_t = Gain::Scalar(-1.0);
    let e = law.set_params(&model, &c);
    assert!(
        matches!(e, Err(Error::NotPositiveSemidefinite { what: "k_t", .. })),
        "{e:?}"
    );
    c.k_t = now.k_t.clone();
    c.posture = Some(vec![0.3; 5]);
    assert!(matches!(
        law.set_params(&model, &c),
        Err(Error::DimensionMismatch {
            what: "posture",
            ..
        })
    ));
    assert_eq!(law.params(), now);
    assert_eq!(
        torques(&model, &mut law, &reference, 2),
        torques(&model, &mut twin, &reference, 2),
        "the refused changes left the law's state alone"
    );

    // The other laws name theirs too.
    let mut hogan = HoganImpedance::from_params(&model, &hogan_description()).unwrap();
    let mut c = hogan.params();
    c.mass = Gain::Scalar(3.0);
    assert!(matches!(
        hogan.set_params(&model, &c),
        Err(Error::InvalidParameter { what: "mass", .. })
    ));
    let mut nullspace = NullspacePosture::from_params(
        &model,
        &params::Nullspace {
            stiffness: Gain::Scalar(4.0),
            damping: Gain::Scalar(0.5),
            frame: None,
            regularization: 1e-6,
            manipulability_gain: 0.0,
            limits: None,
            friction: None,
            limit_avoidance: None,
            supervision: None,
        },
    )
    .unwrap();
    let mut c = nullspace.params();
    c.stiffness = Gain::Scalar(5.0);
    assert!(matches!(
        nullspace.set_params(&model, &c),
        Err(Error::InvalidParameter {
            what: "stiffness",
            ..
        })
    ));
    c.stiffness = Gain::Scalar(4.0);
    c.regularization = 1e-4;
    nullspace.set_params(&model, &c).unwrap();
    assert_eq!(nullspace.regularization, 1e-4);
}

#[test]
fn s1_stiffness_by_name_is_paid_by_its_tank_and_pid_gains_keep_the_integral() {
    let (model, _) = setup();
    let reference = hogan_reference();
    let p = hogan_description();
    let mut by_name = HoganImpedance::from_params(&model, &p).unwrap();
    let mut typed = HoganImpedance::from_params(&model, &p).unwrap();
    torques(&model, &mut by_name, &reference, 1);
    torques(&model, &mut typed, &reference, 1);
    let mut c = by_name.params();
    c.stiffness = Gain::Vector(vec![3000.0, 3000.0, 3000.0, 30.0, 30.0, 30.0]);
    by_name.set_params(&model, &c).unwrap();
    typed
        .set_stiffness(Vector6::new(3000.0, 3000.0, 3000.0, 30.0, 30.0, 30.0))
        .unwrap();
    assert_eq!(
        torques(&model, &mut by_name, &reference, 2),
        torques(&model, &mut typed, &reference, 2)
    );
    // The small tank spread the increase: the law may still be on its way to it, and says
    // where it is going.
    assert_eq!(by_name.params().stiffness, c.stiffness);

    let q_d = JointReference::position(&[0.3; 7]).unwrap();
    let mut p = params::JointPid::new(100.0, 20.0, 5.0);
    p.limits = Some(Limits::of(&SafetyLimits::from_model(&model)));
    let mut by_name = JointPid::from_params(&model, &p).unwrap();
    let mut typed = JointPid::from_params(&model, &p).unwrap();
    torques(&model, &mut by_name, &q_d, 3);
    torques(&model, &mut typed, &q_d, 3);
    let mut c = by_name.params();
    (c.kp, c.kd, c.derivative_on_measurement) = (Gain::Scalar(200.0), Gain::Scalar(9.0), true);
    by_name.set_params(&model, &c).unwrap();
    let mut gains = *typed.gains();
    for i in 0..7 {
        (gains.kp[i], gains.kd[i]) = (200.0, 9.0);
    }
    gains.derivative_on_measurement = true;
    typed.set_gains(gains).unwrap();
    assert_eq!(
        torques(&model, &mut by_name, &q_d, 4),
        torques(&model, &mut typed, &q_d, 4),
        "the integral is carried through the change, as set_gains carries it"
    );
    assert_eq!(by_name.params(), typed.params());
}

#[test]
fn s2_cic_retunes_its_inner_pid_and_the_one_dof_law_its_spring() {
    use impedance_core::control::{AdmittanceControl, OneDofImpedance};
    let model = crate::common::random_model(21, 3);
    let p = params::Cic {
        links: [0.3, 0.25, 0.2],
        elbow: params::ElbowName::Down,
        pid: params::JointPid::new(400.0, 10.0, 20.0),
        admittance: None,
    };
    let reference = nalgebra::Vector3::new(0.3, 0.1, 0.2);
    unchanged_by_its_own_params::<AdmittanceControl>(&model, &p, &reference);
    let mut by_name = AdmittanceControl::from_params(&model, &p).unwrap();
    let mut typed = AdmittanceControl::from_params(&model, &p).unwrap();
    torques(&model, &mut by_name, &reference, 1);
    torques(&model, &mut typed, &reference, 1);
    let mut c = by_name.params();
    c.pid.kp = Gain::Scalar(800.0);
    by_name.set_params(&model, &c).unwrap();
    let mut gains = *typed.pid().gains();
    for i in 0..3 {
        gains.kp[i] = 800.0;
    }
    typed.pid_mut().set_gains(gains).unwrap();
    assert_eq!(
        torques(&model, &mut by_name, &reference, 2),
        torques(&model, &mut typed, &reference, 2)
    );
    let mut c = by_name.params();
    c.elbow = params::ElbowName::Up;
    assert!(matches!(
        by_name.set_params(&model, &c),
        Err(Error::InvalidParameter { what: "elbow", .. })
    ));

    let one = crate::common::random_model(22, 1);
    let p = params::OneDof {
        k_c: 500.0,
        d_c: 20.0,
        limits: None,
        friction: None,
        limit_avoidance: None,
    };
    unchanged_by_its_own_params::<OneDofImpedance>(&one, &p, &0.05);
    let mut law = OneDofImpedance::from_params(&one, &p).unwrap();
    law.set_params(
        &one,
        &params::OneDof {
            k_c: 900.0,
            ..p.clone()
        },
    )
    .unwrap();
    assert_eq!(
        torques(&one, &mut law, &0.05, 3),
        torques(
            &one,
            &mut OneDofImpedance::new(900.0, 20.0).unwrap(),
            &0.05,
            3
        )
    );
}
