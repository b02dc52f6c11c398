//! Joint friction compensation: the formula at points worked by hand, its refusals, and the
//! law's torque with it = the law's torque without it + the compensation of the law's own
//! torque, for every single-arm law (through the one finish), with the description carrying
//! it and `set_params` changing it.
#![cfg(feature = "params")]

use crate::common::random_q;
use crate::law_params::{s0_description, setup};
use impedance_core::control::params::{self, Described, Friction, Gain, LawParams};
use impedance_core::control::{
    CartesianImpedance, ControlLaw, FrictionCompensation, FrictionDirection, JointPid,
    JointReference, LawOutput, PoseReference, RobotState,
};
use impedance_core::random::SplitMix64;
use impedance_core::{Data, Error, Model};

fn stribeck() -> FrictionCompensation {
    FrictionCompensation::new(&[2.0, 1.0], &[0.5, 0.0])
        .unwrap()
        .with_stiction(&[3.0, 1.0], &[0.2, 0.1])
        .unwrap()
        .with_epsilon(&[0.01, 0.01])
        .unwrap()
}

#[test]
fn the_stribeck_curve_at_points_worked_by_hand() {
    let f = stribeck();
    // At rest, by velocity: nothing.
    assert_eq!(f.compensation(0, 0.0, 10.0), 0.0);
    // Fast (q̇ ≫ v_s, ε): F_c + F_v q̇.
    let fast = f.compensation(0, 2.0, 0.0);
    assert!((fast - (2.0 + 0.5 * 2.0)).abs() < 1e-12, "{fast}");
    assert!((f.compensation(0, -2.0, 0.0) + (2.0 + 0.5 * 2.0)).abs() < 1e-12);
    // At q̇ = v_s: F_c + (F_s − F_c)/e, times tanh(v_s/ε) ≈ 1, plus F_v v_s.
    let want = (2.0 + 1.0 * (-1.0_f64).exp()) * (0.2_f64 / 0.01).tanh() + 0.5 * 0.2;
    assert!((f.compensation(0, 0.2, 0.0) - want).abs() < 1e-12);
    // F_s = F_c: no dip, the Coulomb + viscous law.
    assert!((f.compensation(1, 0.05, 0.0) - (0.05_f64 / 0.01).tanh()).abs() < 1e-12);
    assert_eq!(f.friction(0, 2.0), f.compensation(0, 2.0, -50.0));
    // The clamp.
    let clamped = stribeck().with_max_torque(&[1.5, 1.5]).unwrap();
    assert_eq!(clamped.compensation(0, 2.0, 0.0), 1.5);
    assert_eq!(clamped.compensation(0, -2.0, 0.0), -1.5);
    // Commanded: at rest it pushes the way the law pulls, up to F_s, fading with its torque.
    let c = stribeck()
        .with_direction(FrictionDirection::Commanded {
            torque_epsilon: 0.5,
        })
        .unwrap();
    assert!((c.compensation(0, 0.0, 100.0) - 3.0).abs() < 1e-12);
    assert!((c.compensation(0, 0.0, -100.0) + 3.0).abs() < 1e-12);
    assert_eq!(c.compensation(0, 0.0, 0.0), 0.0);
    let half = c.compensation(0, 0.0, 0.25);
    assert!((half - 3.0 * 0.5_f64.tanh()).abs() < 1e-12);
    // Moving at many ε it is the velocity law again.
    assert_eq!(c.compensation(0, 0.5, -100.0), f.compensation(0, 0.5, 0.0));
    // Creeping (q̇ = ε/2) the way the law pulls: the whole push, d = 1 (the Stribeck level
    // at q̇ = 0.005, plus F_v q̇) …
    let level = 2.0 + 1.0 * (-(0.005_f64 / 0.2).powi(2)).exp();
    let creep = c.compensation(0, 0.005, 100.0);
    assert!((creep - (level + 0.5 * 0.005)).abs() < 1e-12, "{creep}");
    // … and against it, d = t − (1 − t) with t = tanh(1/2): the law's way wins.
    let t = 0.5_f64.tanh();
    let against = c.compensation(0, 0.005, -100.0);
    assert!(
        (against - (level * (2.0 * t - 1.0) + 0.5 * 0.005)).abs() < 1e-12,
        "{against}"
    );
    // The default τ_ε.
    assert_eq!(
        params::Friction::default().torque_epsilon,
        impedance_core::control::DEFAULT_TORQUE_EPSILON
    );
}

#[test]
fn bad_friction_is_refused_naming_it() {
    assert!(matches!(
        FrictionCompensation::new(&[1.0, -1.0], &[0.0, 0.0]),
        Err(Error::InvalidParameter {
            what: "coulomb",
            ..
        })
    ));
    assert!(matches!(
        FrictionCompensation::new(&[1.0], &[0.0, 0.0]),
        Err(Error::DimensionMismatch {
            what: "viscous",
            ..
        })
    ));
    assert!(stribeck().with_stiction(&[1.0, 1.0], &[0.0, 0.1]).is_err());
    assert!(stribeck().with_epsilon(&[f64::NAN, 0.1]).is_err());
    assert!(stribeck().with_max_torque(&[-1.0, 1.0]).is_err());
    assert!(stribeck()
        .with_direction(FrictionDirection::Commanded {
            torque_epsilon: 0.0
        })
        .is_err());
    // In a description, the error names `friction.<field>` (so front ends find `friction`).
    let (model, _) = setup();
    let mut p = s0_description();
    p.friction = Some(Friction {
        coulomb: Some(Gain::Scalar(-1.0)),
        ..Friction::default()
    });
    let e = p.validate(&model).unwrap_err();
    assert_eq!(e.what(), Some("friction.coulomb"), "{e:?}");
    // A law whose friction has another number of joints is refused at the step.
    let mut law = CartesianImpedance::from_params(&model, &params::Cartesian::new(100.0, 10.0))
        .unwrap()
        .with_friction(FrictionCompensation::new(&[1.0; 3], &[0.0; 3]).unwrap());
    let q = [0.1; 7];
    let r = PoseReference::from(setup().1);
    assert!(matches!(
        law.update(
            &model,
            &mut Data::new(&model),
            &RobotState::new(&q, &q),
            &r,
            1e-3
        ),
        Err(Error::DimensionMismatch {
            what: "friction",
            ..
        })
    ));
}

/// Torques of `law` with and without `friction` over a run agree but for the compensation of
/// the law's own torque (stiffness + damping + feed-forward parts without it).
fn adds_exactly_its_compensation<L>(model: &Model, p: &L::Params, reference: &L::Reference)
where
    L: Described<Plant = Model> + ControlLaw<Plant = Model> + Clone,
    L::Output: LawOutput,
{
    // No saturation, so the sum is exact.
    let mut json = serde_json::to_value(p).unwrap();
    json["limits"] = serde_json::json!({ "effort": 1e9 });
    let plain = L::from_params(model, &serde_json::from_value(json.clone()).unwrap()).unwrap();
    let mut with = json.clone();
    with["friction"] = serde_json::json!({
        "coulomb": 1.5, "viscous": 0.3, "stiction": 2.0, "direction": "commanded"
    });
    let with: L::Params = serde_json::from_value(with).unwrap();
    let (mut a, mut b) = (plain, L::from_params(model, &with).unwrap());
    let f = FrictionCompensation::new(&vec![1.5; model.nv()], &vec![0.3; model.nv()])
        .unwrap()
        .with_stiction(&vec![2.0; model.nv()], &vec![0.1; model.nv()])
        .unwrap()
        .with_direction(FrictionDirection::Commanded {
            torque_epsilon: impedance_core::control::DEFAULT_TORQUE_EPSILON,
        })
        .unwrap();
    let (mut da, mut db) = (Data::new(model), Data::new(model));
    let mut r = SplitMix64::new(4);
    let mut pushed = 0.0_f64;
    for _ in 0..100 {
        let q = random_q(&mut r, model.nv(), 1.0);
        let qd = random_q(&mut r, model.nv(), 0.05); // around ε: both blends
        let s = RobotState::new(&q, &qd);
        let oa = a.update(model, &mut da, &s, reference, 1e-3).unwrap();
        let ob = b.update(model, &mut db, &s, reference, 1e-3).unwrap();
        let (ta, tb) = (&oa.torques()[0], &ob.torques()[0]);
        for (i, v) in qd.iter().enumerate() {
            let law = ta.stiffness[i] + ta.damping[i] + ta.feedforward[i];
            let comp = f.compensation(i, *v, law);
            assert!(
                (tb.tau()[i] - (ta.tau()[i] + comp)).abs() < 1e-9,
                "{}: joint {i}: {} vs {} + {comp}",
                L::KIND,
                tb.tau()[i],
                ta.tau()[i]
            );
            pushed = pushed.max(comp.abs());
        }
    }
    assert!(
        pushed > 1.0,
        "{}: the compensation acted ({pushed})",
        L::KIND
    );
    // It round-trips, and set_params takes it off again.
    assert_eq!(
        L::from_params(model, &b.params()).unwrap().params(),
        b.params()
    );
    let mut off = b.params();
    let mut v = serde_json::to_value(&off).unwrap();
    v["friction"] = serde_json::Value::Null;
    off = serde_json::from_value(v).unwrap();
    b.set_params(model, &off).unwrap();
    assert_eq!(b.params(), a.params());
}

#[test]
fn every_law_adds_exactly_its_compensation_through_the_one_finish() {
    let (model, x) = setup();
    let mut s0 = s0_description();
    s0.tank = None;
    adds_exactly_its_compensation::<CartesianImpedance>(&model, &s0, &PoseReference::from(x));
    let pid = params::JointPid::new(100.0, 1.0, 5.0);
    let q_d = JointReference::position(&[0.3; 7]).unwrap();
    adds_exactly_its_compensation::<JointPid>(&model, &pid, &q_d);
    let hogan = params::Hogan::new(2.0, 300.0);
    adds_exactly_its_compensation::<impedance_core::control::HoganImpedance>(
        &model,
        &hogan,
        &impedance_core::control::HoganReference {
            pose: x,
            twist: Default::default(),
            acceleration: Default::default(),
            force: Default::default(),
        },
    );
}

#[test]
#[cfg(feature = "urdf")]
fn an_empty_friction_object_is_the_urdfs() {
    let link = |n: &str| {
        format!(
            r#"<link name="{n}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
        )
    };
    let joint = |j: usize| {
        format!(
            r#"<joint name="j{j}" type="revolute"><parent link="l{j}"/><child link="l{}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/><dynamics damping="{}" friction="{}"/></joint>"#,
            j + 1,
            0.2 * j as f64,
            1.0 + j as f64
        )
    };
    let urdf = format!(
        r#"<robot name="r">{}{}{}{}{}{}{}</robot>"#,
        link("l0"),
        link("l1"),
        link("l2"),
        link("l3"),
        joint(0),
        joint(1),
        joint(2)
    );
    let model = Model::from_urdf_str(&urdf, None).unwrap();
    let f = Friction::default().build(&model).unwrap();
    assert_eq!(f.coulomb(), &[1.0, 2.0, 3.0]);
    assert_eq!(f.viscous(), &[0.0, 0.2, 0.4]);
    assert_eq!(f.stiction(), f.coulomb());
    let back = Friction::of(&f);
    assert_eq!(back.build(&model).unwrap(), f);
    assert_eq!(back.direction, params::FrictionDirectionName::Velocity);
}
