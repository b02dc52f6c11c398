//! Joint-limit avoidance on our plant: every single-arm law driven toward a joint's limit (the
//! Gen3's joint 2 narrowed to [0.2, 0.6] rad; the target needs 1.0) stays off the plant's hard
//! stop with avoidance stronger than the law at the limit, and without it is driven into it.

use crate::common;
use impedance_core::control::params::{self, Described};
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, ControlLaw, ForceReference, HoganImpedance,
    HoganReference, JointPid, JointReference, LawOutput, NullspacePosture, PoseReference,
    RobotState,
};
use impedance_core::{frame_placement, Data, Model};
use impedance_sim::robot::RobotOptions;
use impedance_sim::{Scene, SceneConfig};

const Q: [f64; 7] = [0.1, 0.4, 3.0, -2.0, 0.3, 0.9, 1.2];
const UPPER: f64 = 0.6;

fn urdf() -> String {
    common::urdf("kinova_gen3.urdf").replacen(
        r#"<limit lower="-2.24" upper="2.24" effort="39""#,
        &format!(r#"<limit lower="0.2" upper="{UPPER}" effort="39""#),
        1,
    )
}

/// The largest joint-2 angle \[rad\] while `law` runs 3 s toward `reference` on our plant.
fn highest<L: ControlLaw<Plant = Model>>(law: L, reference: &L::Reference) -> f64
where
    L::Output: LawOutput,
{
    highest_in(SceneConfig::default(), law, reference)
}

fn highest_in<L: ControlLaw<Plant = Model>>(
    config: SceneConfig,
    mut law: L,
    reference: &L::Reference,
) -> f64
where
    L::Output: LawOutput,
{
    let mut scene = Scene::new(config).unwrap();
    let xml = urdf();
    scene
        .add_robot(
            &xml,
            &RobotOptions {
                q0: Q.to_vec(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    let mut top = f64::NEG_INFINITY;
    for _ in 0..3000 {
        scene.sense(0, &mut q, &mut qd);
        top = top.max(q[1]);
        let out = law
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &qd),
                reference,
                1e-3,
            )
            .unwrap();
        scene.set_torques(0, out.torques()[0].tau()).unwrap();
        scene.step();
    }
    top
}

/// `p` with avoidance on (stronger than the laws at the limit: 300 N·m) or off.
fn with_avoidance<P: serde::Serialize + serde::de::DeserializeOwned>(p: &P, on: bool) -> P {
    let mut v = serde_json::to_value(p).unwrap();
    if on {
        v["limit_avoidance"] =
            serde_json::json!({ "margin": 0.2, "stiffness": 1500, "damping": 50 });
    }
    serde_json::from_value(v).unwrap()
}

#[test]
fn every_single_arm_law_stays_off_a_joint_limit_it_is_driven_toward() {
    let model = Model::from_urdf_str(&urdf(), None).unwrap();
    let mut beyond = Q;
    beyond[1] = 1.0;
    let target =
        frame_placement(&model, &mut Data::new(&model), &beyond, model.ee_frame()).unwrap();
    let q_d = JointReference::position(&beyond).unwrap();
    let touches = |top: f64| top >= UPPER - 1e-3;

    let s0 = serde_json::from_value::<params::Cartesian>(
        serde_json::json!({ "k_t": 600, "k_o": 30, "joint_damping": 1, "cartesian_damping": 40 }),
    )
    .unwrap();
    let pid = params::JointPid::new(50.0, 0.0, 5.0);
    let s1 = params::Hogan::new(
        2.0,
        params::Gain::Vector(vec![300.0, 300.0, 300.0, 20.0, 20.0, 20.0]),
    );
    let hogan_ref = HoganReference {
        pose: target,
        twist: Default::default(),
        acceleration: Default::default(),
        force: Default::default(),
    };
    for on in [false, true] {
        let tops = [
            (
                "S0",
                highest(
                    CartesianImpedance::from_params(&model, &with_avoidance(&s0, on)).unwrap(),
                    &PoseReference::from(target),
                ),
            ),
            (
                "PID",
                highest(
                    JointPid::from_params(&model, &with_avoidance(&pid, on)).unwrap(),
                    &q_d,
                ),
            ),
            (
                "S1",
                highest(
                    HoganImpedance::from_params(&model, &with_avoidance(&s1, on)).unwrap(),
                    &hogan_ref,
                ),
            ),
        ];
        for (name, top) in tops {
            eprintln!("{name}, avoidance {on}: joint 2 up to {top:.4} rad (limit {UPPER})");
            assert_eq!(
                touches(top),
                !on,
                "{name}: avoidance {on}, joint 2 up to {top} rad"
            );
        }
    }
    // The null-space posture and S4 driven toward it with avoidance: off the stop too.
    let nullspace = params::Nullspace {
        stiffness: params::Gain::Scalar(50.0),
        damping: params::Gain::Scalar(5.0),
        frame: None,
        regularization: 1e-6,
        manipulability_gain: 0.0,
        limits: None,
        friction: None,
        limit_avoidance: None,
        supervision: None,
    };
    // (The posture law is an add-on: no gravity compensation of its own, so it runs here
    // without gravity; alone, it moves joint 2 only as far as its null space lets it.)
    let weightless = SceneConfig {
        gravity: nalgebra::Vector3::zeros(),
        ..SceneConfig::default()
    };
    let law = NullspacePosture::from_params(&model, &with_avoidance(&nullspace, true)).unwrap();
    let top = highest_in(weightless, law, &q_d);
    assert!(!touches(top), "null space: {top}");
    let s4 = AdaptiveForceTracking::new(&model, model.ee_frame(), common_adaptive())
        .unwrap()
        .params();
    let top = highest(
        AdaptiveForceTracking::from_params(&model, &with_avoidance(&s4, true)).unwrap(),
        &ForceReference::track(nalgebra::Vector3::new(0.0, 0.0, -20.0)),
    );
    assert!(!touches(top), "S4: {top}");
}

fn common_adaptive() -> impedance_core::control::AdaptiveForceParams {
    impedance_core::control::AdaptiveForceParams {
        alpha: 1e-4,
        h0: 0.25,
        omega_f: 6.0,
        stiffness: nalgebra::Vector3::repeat(500.0),
        mass: nalgebra::Vector3::repeat(5.0),
        damping_ratio: 0.7,
        rotational_stiffness: nalgebra::Vector3::repeat(50.0),
        rotational_damping: nalgebra::Vector3::repeat(5.0),
        force_axes: [false, false, true],
        min_force: 0.1,
        joint_damping: 0.5,
    }
}
