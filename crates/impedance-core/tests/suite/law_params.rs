//! Each law's description (feature `params`): the law built from it is the law built by
//! hand, bit for bit over a run; `params()` gives back a description that builds the same law
//! and survives JSON; bad descriptions are refused with the core's typed errors.
#![cfg(feature = "params")]

use crate::common;

use common::{random_model, random_q};
use impedance_core::control::params::{
    self, Axes, AxesName, Described, FrameRef, Gain, LawParams, Limits, NonFinite, Tank,
};
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, CartesianImpedanceGains, ControlLaw, EnergyTank,
    ForceReference, HoganGains, HoganImpedance, HoganReference, JointPid, JointPidGains,
    JointReference, NullspacePosture, PoseFilter, PoseReference, RobotState, SafetyLimits,
    StiffnessFrame,
};
use impedance_core::random::SplitMix64;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Error, Matrix6, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

const STEPS: usize = 200;

/// The torques of `STEPS` steps of `law` on a moving state (deterministic in `seed`).
pub(crate) fn torques<L: ControlLaw<Plant = Model>>(
    model: &Model,
    law: &mut L,
    reference: &L::Reference,
    seed: u64,
) -> Vec<Vec<f64>>
where
    L::Output: impedance_core::control::LawOutput,
{
    let nv = model.nv();
    let mut r = SplitMix64::new(seed);
    let mut data = Data::new(model);
    (0..STEPS)
        .map(|_| {
            let q = random_q(&mut r, nv, 1.2);
            let qd = random_q(&mut r, nv, 0.5);
            let out = law
                .update(model, &mut data, &RobotState::new(&q, &qd), reference, 1e-3)
                .unwrap();
            impedance_core::control::LawOutput::torques(&out)[0].tau()[..nv].to_vec()
        })
        .collect()
}

/// `params()` of a law built from `p` builds the same law (same `params()`, same torques),
/// and the description survives JSON unchanged.
fn round_trips<L>(model: &Model, p: &L::Params, reference: &L::Reference)
where
    L: Described<Plant = Model> + ControlLaw<Plant = Model>,
    L::Output: impedance_core::control::LawOutput,
{
    let mut a = L::from_params(model, p).unwrap();
    let back = a.params();
    let mut b = L::from_params(model, &back).unwrap();
    assert_eq!(b.params(), back, "{}: params() is a fixed point", L::KIND);
    let json = serde_json::to_string(&back).unwrap();
    let read: L::Params = serde_json::from_str(&json).unwrap();
    assert_eq!(read, back, "{}: the description survives JSON", L::KIND);
    assert_eq!(
        torques(model, &mut a, reference, 3),
        torques(model, &mut b, reference, 3),
        "{}: the law rebuilt from params() commands the same torques",
        L::KIND
    );
}

pub(crate) fn setup() -> (Model, Isometry3<f64>) {
    let model = random_model(11, 7);
    let q = random_q(&mut SplitMix64::new(5), 7, 1.0);
    let x = frame_placement(&model, &mut Data::new(&model), &q, model.ee_frame()).unwrap();
    (model, x)
}

pub(crate) fn s0_description() -> params::Cartesian {
    let mut p = params::Cartesian::new(Gain::Vector(vec![300.0, 400.0, 500.0]), 20.0);
    p.k_c = Gain::Matrix(vec![
        vec![0.0, 1.0, 0.0],
        vec![1.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0],
    ]);
    p.joint_damping = Gain::Scalar(2.0);
    p.cartesian_damping = Some(Gain::Vector(vec![5.0, 5.0, 5.0, 0.5, 0.5, 0.5]));
    p.stiffness_frame = Some(Axes::Named(AxesName::Base));
    p.setpoint_time_constant = 0.02;
    p.tank = Some(Tank {
        initial: 2.0,
        floor: 0.1,
        max: 5.0,
        fade: 0.5,
    });
    p.posture = Some(vec![0.1; 7]);
    p.posture_stiffness = Some(Gain::Scalar(3.0));
    p.posture_damping = Some(Gain::Scalar(0.3));
    p.limits = Some(Limits {
        effort: Some(Gain::Scalar(50.0)),
        max_rate: Some(Gain::Scalar(1e4)),
        max_position_error: Some(0.05),
        max_orientation_error: None,
        non_finite: NonFinite::SafeTorque,
    });
    p
}

#[test]
fn s0_from_its_description_is_s0_built_by_hand() {
    let (model, x) = setup();
    let p = s0_description();
    let k_c = Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let spring = SpatialSpring::new(
        Matrix3::from_diagonal(&Vector3::new(300.0, 400.0, 500.0)),
        Matrix3::identity() * 20.0,
        k_c,
    )
    .unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[2.0; 7])
        .unwrap()
        .with_cartesian_damping(Matrix6::from_diagonal(&Vector6::new(
            5.0, 5.0, 5.0, 0.5, 0.5, 0.5,
        )))
        .unwrap();
    let limits = SafetyLimits::from_model(&model)
        .with_effort(&[50.0; 7])
        .unwrap()
        .with_rate_limits(&[1e4; 7])
        .unwrap()
        .with_error_clipping(0.05, f64::INFINITY)
        .unwrap();
    let mut by_hand = CartesianImpedance::new(&model, model.ee_frame(), gains)
        .unwrap()
        .with_stiffness_frame(StiffnessFrame::Base)
        .with_setpoint_filter(PoseFilter::new(0.02).unwrap())
        .with_tank(EnergyTank::new(2.0, 0.1, 5.0, 0.5).unwrap())
        .with_posture(&model, &[3.0; 7], &[0.3; 7], &[0.1; 7])
        .unwrap()
        .with_limits(limits);
    let mut described = CartesianImpedance::from_params(&model, &p).unwrap();
    let reference = PoseReference::from(x);
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 1),
        torques(&model, &mut described, &reference, 1)
    );
    round_trips::<CartesianImpedance>(&model, &p, &reference);
}

#[test]
fn s0_params_follow_run_time_changes() {
    let (model, _) = setup();
    let mut law = CartesianImpedance::from_params(&model, &s0_description()).unwrap();
    law.set_spring(SpatialSpring::diagonal(Vector3::repeat(700.0), Vector3::repeat(7.0)).unwrap());
    law.set_posture(&[0.2; 7]).unwrap();
    let p = law.params();
    assert_eq!(
        p.k_t.square::<3>("k_t").unwrap(),
        Matrix3::identity() * 700.0
    );
    assert_eq!(p.posture, Some(vec![0.2; 7]));
    let r = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    law.set_stiffness_frame(StiffnessFrame::User(r), 0.0)
        .unwrap();
    let Some(Axes::Quaternion(q)) = law.params().stiffness_frame else {
        panic!("a user frame is described by its quaternion")
    };
    assert_eq!(
        Axes::Quaternion(q).resolve().unwrap(),
        StiffnessFrame::User(r)
    );
    // Given as a rotation matrix, it is that rotation.
    let m = r.to_rotation_matrix();
    let rows = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    let StiffnessFrame::User(q) = Axes::Matrix(rows).resolve().unwrap() else {
        panic!("a rotation resolves to a user frame")
    };
    assert!(q.angle_to(&r) < 1e-12);
}

#[test]
fn s1_pid_s4_and_nullspace_from_their_descriptions_are_built_by_hand() {
    let (model, x) = setup();
    let nv = model.nv();

    let mut p = params::Hogan::new(
        Gain::Scalar(2.0),
        Gain::Vector(vec![400.0, 400.0, 400.0, 30.0, 30.0, 30.0]),
    );
    p.damping_ratio = Some(0.7);
    p.nullspace_damping = 2.0;
    let gains = HoganGains::with_damping_ratio(
        Vector6::repeat(2.0),
        Vector6::new(400.0, 400.0, 400.0, 30.0, 30.0, 30.0),
        0.7,
    )
    .unwrap();
    let mut by_hand = HoganImpedance::new(&model, model.ee_frame(), gains)
        .unwrap()
        .with_inverse_damping(0.02, 0.05, 2.0)
        .unwrap();
    let reference = HoganReference {
        pose: x,
        twist: Default::default(),
        acceleration: Default::default(),
        force: Default::default(),
    };
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 2),
        torques(
            &model,
            &mut HoganImpedance::from_params(&model, &p).unwrap(),
            &reference,
            2
        )
    );
    round_trips::<HoganImpedance>(&model, &p, &reference);

    let mut p = params::JointPid::new(100.0, Gain::Vector(vec![1.0; nv]), 5.0);
    p.integral_limit = Some(Gain::Scalar(3.0));
    p.derivative_on_measurement = true;
    let mut gains = JointPidGains::new(&[100.0; 7], &[1.0; 7], &[5.0; 7])
        .unwrap()
        .with_integral_limit(3.0)
        .unwrap();
    gains.derivative_on_measurement = true;
    let mut by_hand = JointPid::new(&model, gains).unwrap();
    let reference = JointReference::position(&[0.3; 7]).unwrap();
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 4),
        torques(
            &model,
            &mut JointPid::from_params(&model, &p).unwrap(),
            &reference,
            4
        )
    );
    round_trips::<JointPid>(&model, &p, &reference);

    let core = common::adaptive_params();
    let p = params::Adaptive {
        stiffness: Gain::of_slice(core.stiffness.as_slice()),
        mass: Gain::of_slice(core.mass.as_slice()),
        alpha: core.alpha,
        h0: core.h0,
        omega_f: core.omega_f,
        damping_ratio: core.damping_ratio,
        rotational_stiffness: Gain::of_slice(core.rotational_stiffness.as_slice()),
        rotational_damping: Gain::of_slice(core.rotational_damping.as_slice()),
        force_axes: core.force_axes,
        min_force: core.min_force,
        joint_damping: core.joint_damping,
        frame: Some(FrameRef::Index(model.ee_frame().0)),
        limits: None,
        friction: None,
        limit_avoidance: None,
        supervision: None,
    };
    let mut by_hand = AdaptiveForceTracking::new(&model, model.ee_frame(), core).unwrap();
    let reference = ForceReference::track(Vector3::new(5.0, 0.0, 0.0));
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 5),
        torques(
            &model,
            &mut AdaptiveForceTracking::from_params(&model, &p).unwrap(),
            &reference,
            5
        )
    );
    round_trips::<AdaptiveForceTracking>(&model, &p, &reference);

    let p = params::Nullspace {
        stiffness: Gain::Scalar(4.0),
        damping: Gain::Vector(vec![0.5; nv]),
        frame: None,
        regularization: 1e-6,
        manipulability_gain: 0.5,
        limits: None,
        friction: None,
        limit_avoidance: None,
        supervision: None,
    };
    let mut by_hand = NullspacePosture::new(&model, model.ee_frame(), &[4.0; 7], &[0.5; 7])
        .unwrap()
        .with_manipulability(0.5)
        .unwrap();
    by_hand.regularization = 1e-6;
    let reference = JointReference::position(&[0.2; 7]).unwrap();
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 6),
        torques(
            &model,
            &mut NullspacePosture::from_params(&model, &p).unwrap(),
            &reference,
            6
        )
    );
    round_trips::<NullspacePosture>(&model, &p, &reference);
}

#[test]
fn bad_descriptions_are_refused_with_typed_errors() {
    let (model, _) = setup();
    let mut p = params::Cartesian::new(100.0, 10.0);
    p.joint_damping = Gain::Vector(vec![1.0; 5]);
    assert!(matches!(
        p.validate(&model),
        Err(Error::DimensionMismatch {
            what: "joint_damping",
            expected: 7,
            found: 5
        })
    ));
    let mut p = params::Cartesian::new(Gain::Matrix(vec![vec![1.0, 2.0], vec![2.0, 1.0]]), 10.0);
    assert!(matches!(
        p.validate(&model),
        Err(Error::DimensionMismatch { what: "k_t", .. })
    ));
    p.k_t = Gain::Scalar(-1.0);
    assert!(p.validate(&model).is_err());
    p.k_t = Gain::Scalar(f64::NAN);
    assert!(matches!(p.validate(&model), Err(Error::NonFinite { .. })));
    let mut p = params::Cartesian::new(100.0, 10.0);
    p.posture_stiffness = Some(Gain::Scalar(1.0));
    assert!(matches!(
        p.validate(&model),
        Err(Error::InvalidParameter { .. })
    ));
    let mut p = params::Cartesian::new(100.0, 10.0);
    p.frame = Some(FrameRef::Name("no_such_frame".into()));
    assert!(matches!(
        p.validate(&model),
        Err(Error::UnknownFrame { .. })
    ));
    p.frame = Some(FrameRef::Index(10_000));
    assert!(matches!(
        p.validate(&model),
        Err(Error::InvalidIndex { .. })
    ));
    let mut p = params::Cartesian::new(100.0, 10.0);
    p.stiffness_frame = Some(Axes::Matrix(vec![
        vec![2.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 1.0],
    ]));
    assert!(matches!(
        p.validate(&model),
        Err(Error::InvalidParameter {
            what: "stiffness_frame",
            ..
        })
    ));
    p.stiffness_frame = None;
    p.setpoint_time_constant = -1.0;
    assert!(p.validate(&model).is_err());
    let mut p = params::Hogan::new(1.0, 100.0);
    p.damping = Some(Gain::Scalar(1.0));
    p.damping_ratio = Some(1.0);
    assert!(matches!(
        p.validate(&model),
        Err(Error::InvalidParameter { .. })
    ));
    let p = params::Hogan::new(0.0, 100.0);
    assert!(p.validate(&model).is_err());
    // An unknown key and a missing required key in JSON.
    let unknown = r#"{"k_t": 1.0, "k_o": 1.0, "k_q": 1.0}"#;
    assert!(serde_json::from_str::<params::Cartesian>(unknown).is_err());
    let missing = r#"{"k_t": 1.0}"#;
    assert!(serde_json::from_str::<params::Cartesian>(missing).is_err());
    let minimal = r#"{"k_t": 1.0, "k_o": 2.0}"#;
    assert_eq!(
        serde_json::from_str::<params::Cartesian>(minimal).unwrap(),
        params::Cartesian::new(1.0, 2.0)
    );
}

#[test]
fn s3_from_its_description_is_s3_built_by_hand_and_round_trips() {
    use impedance_core::control::{
        ArmSetup, ClikGains, CooperativeConfig, CooperativeImpedance, DualArm, ImpedanceParams,
        TrajectoryPoint,
    };
    use nalgebra::Translation3;
    let models = [random_model(81, 6), random_model(82, 6)];
    let dual = DualArm {
        arms: [models[0].clone(), models[1].clone()],
    };
    let (base, grasp) = (
        [
            Isometry3::translation(0.0, 0.5, 0.0),
            Isometry3::from_parts(
                Translation3::new(0.0, -0.5, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
            ),
        ],
        [
            Isometry3::translation(0.0, 0.2, 0.0),
            Isometry3::translation(0.0, -0.2, 0.0),
        ],
    );
    let internal = ImpedanceParams {
        mass: Vector6::repeat(2.0),
        damping: Vector6::repeat(100.0),
        stiffness: Vector6::repeat(300.0),
    };
    let setup = |k: usize| ArmSetup {
        base: base[k],
        frame: models[k].ee_frame(),
        grasp: grasp[k],
        pid: JointPidGains::new(&[100.0; 6], &[1.0; 6], &[5.0; 6]).unwrap(),
        clik: ClikGains::paper(),
        internal,
    };
    let config = CooperativeConfig {
        object_mass: 1.3792,
        object_inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123)),
        alpha: [1.5, 1.5],
        external: ImpedanceParams {
            mass: Vector6::zeros(),
            damping: Vector6::repeat(500.0),
            stiffness: Vector6::repeat(600.0),
        },
        gravity: Vector3::new(0.0, 0.0, -9.81),
        external_on: true,
        internal_on: true,
    };
    let mut by_hand =
        CooperativeImpedance::new([&models[0], &models[1]], [setup(0), setup(1)], config).unwrap();
    let rows = |x: &Isometry3<f64>| {
        let m = x.to_homogeneous();
        (0..4)
            .map(|i| (0..4).map(|j| m[(i, j)]).collect())
            .collect::<Vec<Vec<f64>>>()
    };
    let p = params::Cooperative {
        // A translation as a matrix (exact); a turned base as position and quaternion (exact:
        // a rotation matrix would come back through `from_rotation_matrix`, a few ulp off).
        bases: [
            params::Pose::Matrix(rows(&base[0])),
            params::Pose::of(&base[1]),
        ],
        grasps: [
            params::Pose::Matrix(rows(&grasp[0])),
            params::Pose::of(&grasp[1]),
        ],
        kp: Gain::Scalar(100.0),
        ki: Gain::Scalar(1.0),
        kd: Gain::Scalar(5.0),
        object_mass: 1.3792,
        object_inertia: Gain::Vector(vec![0.03, 0.03, 0.0123]),
        external_damping: Gain::Scalar(500.0),
        external_stiffness: Gain::Scalar(600.0),
        internal_mass: Gain::Scalar(2.0),
        internal_damping: Gain::Scalar(100.0),
        internal_stiffness: Gain::Scalar(300.0),
        alpha: [1.5, 1.5],
        integral_limit: None,
        clik: [150.0, 50.0, 192.0, 13.8],
        gravity: [0.0, 0.0, -9.81],
        external: true,
        internal: true,
        limits: None,
        friction: None,
        limit_avoidance: None,
        supervision: None,
    };
    let mut described = CooperativeImpedance::from_params(&dual, &p).unwrap();
    let back = described.params();
    let mut rebuilt = CooperativeImpedance::from_params(&dual, &back).unwrap();
    assert_eq!(rebuilt.params(), back);
    let json = serde_json::to_string(&back).unwrap();
    assert_eq!(
        serde_json::from_str::<params::Cooperative>(&json).unwrap(),
        back
    );
    let reference = TrajectoryPoint {
        pose: Isometry3::translation(0.4, 0.0, 0.3),
        twist: Default::default(),
        acceleration: Default::default(),
    };
    let run = |law: &mut CooperativeImpedance| {
        let mut datas = [Data::new(&models[0]), Data::new(&models[1])];
        let mut r = SplitMix64::new(9);
        (0..STEPS)
            .map(|_| {
                let q = [random_q(&mut r, 6, 1.0), random_q(&mut r, 6, 1.0)];
                let states = [
                    RobotState::new(&q[0], &[0.0; 6]),
                    RobotState::new(&q[1], &[0.0; 6]),
                ];
                let out = law
                    .update(&dual, &mut datas, &states, &reference, 1e-3)
                    .unwrap();
                [out.torques[0].tau().to_vec(), out.torques[1].tau().to_vec()]
            })
            .collect::<Vec<_>>()
    };
    let expected = run(&mut by_hand);
    assert_eq!(expected, run(&mut described));
    assert_eq!(expected, run(&mut rebuilt));
    // A change by name is the typed setter's; a construction-only one is refused by name.
    let mut off = described.params();
    off.external = false;
    described.set_params(&dual, &off).unwrap();
    by_hand.set_impedances(false, true);
    assert_eq!(described.params(), off);
    assert_eq!(run(&mut by_hand), run(&mut described));
    let mut heavier = off.clone();
    heavier.object_mass = 2.0;
    assert!(matches!(
        described.set_params(&dual, &heavier),
        Err(Error::InvalidParameter {
            what: "object_mass",
            ..
        })
    ));
    assert_eq!(described.params(), off);
    // A base that is not a rigid transform is refused, naming it.
    let mut bad = p.clone();
    let mut skewed = rows(&base[1]);
    skewed[0][0] = 2.0;
    bad.bases[1] = params::Pose::Matrix(skewed);
    assert!(matches!(
        bad.validate(&dual),
        Err(Error::InvalidParameter {
            what: "bases[1]",
            ..
        })
    ));
}

#[test]
fn s2_cic_and_the_s0_one_dof_law_from_their_descriptions_round_trip() {
    use impedance_core::control::{
        AdmittanceControl, AdmittanceFilter, Elbow, OneDofImpedance, ThreeDofIk,
    };
    let model = random_model(21, 3);
    let pid = JointPidGains::new(&[400.0; 3], &[10.0; 3], &[20.0; 3]).unwrap();
    let mut by_hand = AdmittanceControl::new(
        Some(AdmittanceFilter::new(&[2.0; 3], &[40.0, 50.0, 60.0], &[300.0; 3]).unwrap()),
        ThreeDofIk {
            links: [0.3, 0.25, 0.2],
            elbow: Elbow::Down,
        },
        JointPid::new(&model, pid).unwrap(),
    )
    .unwrap();
    let p = params::Cic {
        links: [0.3, 0.25, 0.2],
        elbow: params::ElbowName::Down,
        pid: params::JointPid::new(400.0, 10.0, 20.0),
        admittance: Some(params::Admittance {
            mass: Gain::Scalar(2.0),
            damping: Gain::Vector(vec![40.0, 50.0, 60.0]),
            stiffness: Gain::Scalar(300.0),
        }),
    };
    let reference = Vector3::new(0.3, 0.1, 0.2);
    assert_eq!(
        torques(&model, &mut by_hand, &reference, 7),
        torques(
            &model,
            &mut AdmittanceControl::from_params(&model, &p).unwrap(),
            &reference,
            7
        )
    );
    round_trips::<AdmittanceControl>(&model, &p, &reference);
    let mut no_filter = p.clone();
    no_filter.admittance = None;
    assert!(!AdmittanceControl::from_params(&model, &no_filter)
        .unwrap()
        .has_admittance());
    let mut two_joints = p.clone();
    two_joints.pid = params::JointPid::new(Gain::Vector(vec![1.0; 2]), 0.0, 0.0);
    assert!(matches!(
        two_joints.validate(&model),
        Err(Error::DimensionMismatch { what: "kp", .. })
    ));

    let p = params::OneDof {
        k_c: 500.0,
        d_c: 20.0,
        limits: None,
        friction: None,
        limit_avoidance: None,
    };
    let mut by_hand = OneDofImpedance::new(500.0, 20.0).unwrap();
    let reference = 0.05;
    let one = random_model(22, 1);
    assert_eq!(
        torques(&one, &mut by_hand, &reference, 8),
        torques(
            &one,
            &mut OneDofImpedance::from_params(&one, &p).unwrap(),
            &reference,
            8
        )
    );
    round_trips::<OneDofImpedance>(&one, &p, &reference);
    assert!(params::OneDof { k_c: -1.0, ..p }.validate(&one).is_err());
}
