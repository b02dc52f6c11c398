//! The ABI computes what the Rust laws compute, bit for bit — with a payload, a stiffness
//! frame, a posture, and run-time stiffness changes — and its setters take effect.

use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, HoganGains, HoganImpedance,
    HoganReference, PoseReference, RobotState, StiffnessFrame,
};
use impedance_core::model::{Payload, PayloadGravity};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Model, Vector6};
use impedance_ffi::*;
use nalgebra::{Isometry3, Matrix3, Vector3};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../urdf/kinova_gen3.urdf");
const Q: [f64; 7] = [0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2];
const QD: [f64; 7] = [0.1, -0.2, 0.3, 0.0, 0.1, -0.1, 0.2];

fn ok(s: ImpStatus) {
    assert_eq!(s, ImpStatus::Ok, "{:?}", unsafe {
        std::ffi::CStr::from_ptr(imp_last_error_message())
    });
}

fn abi_model() -> *mut ImpModel {
    let path = std::ffi::CString::new(URDF).unwrap();
    let mut m = std::ptr::null_mut();
    ok(unsafe { imp_model_from_urdf_file(path.as_ptr(), std::ptr::null(), &mut m) });
    m
}

/// A target 3 cm off the tip at `Q`, turned 0.4 rad about z.
fn target(model: &Model) -> Isometry3<f64> {
    let x = frame_placement(model, &mut Data::new(model), &Q, model.ee_frame()).unwrap();
    let turn = nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4);
    Isometry3::from_parts(
        (x.translation.vector + Vector3::new(0.03, -0.01, 0.02)).into(),
        turn * x.rotation,
    )
}

fn pose(x: &Isometry3<f64>) -> ImpPose {
    let (p, r) = (x.translation.vector, x.rotation.coords);
    ImpPose {
        position: [p.x, p.y, p.z],
        quaternion: [r.x, r.y, r.z, r.w],
    }
}

fn state() -> ImpState {
    ImpState {
        q: Q.as_ptr(),
        qd: QD.as_ptr(),
        nv: 7,
        wrench: ImpWrench::default(),
    }
}

fn bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|x| x.to_bits()).collect()
}

/// One 1 ms step of an ABI S0 at `state()` towards `r`, its torque into `tau`.
///
/// # Safety
/// `law` valid.
unsafe fn s0_update(law: *mut ImpCartesian, r: &ImpPoseReference, tau: &mut [f64; 7]) {
    ok(imp_cartesian_update(
        law,
        &state(),
        r,
        1e-3,
        tau.as_mut_ptr(),
        7,
        std::ptr::null_mut(),
    ));
}

#[test]
fn s0_with_payload_base_frame_and_posture_is_the_rust_law_bit_for_bit() {
    let mut model = Model::from_urdf_file(URDF, None).unwrap();
    let x_wd = target(&model);
    let k = (Vector3::new(300.0, 500.0, 200.0), Vector3::repeat(20.0));
    let payload = Payload {
        mass: 0.8,
        com: Vector3::new(0.0, 0.01, 0.06),
        inertia: Matrix3::from_diagonal(&Vector3::new(0.002, 0.002, 0.001)),
    };
    model
        .set_payload(model.ee_frame(), &payload, PayloadGravity::Compensated)
        .unwrap();
    let gains = CartesianImpedanceGains::new(SpatialSpring::diagonal(k.0, k.1).unwrap(), &[1.5; 7])
        .unwrap();
    let mut rust = CartesianImpedance::new(&model, model.ee_frame(), gains)
        .unwrap()
        .with_stiffness_frame(StiffnessFrame::Base)
        .with_posture(&model, &[5.0; 7], &[0.5; 7], &[0.0; 7])
        .unwrap();
    let mut data = Data::new(&model);
    let rs = RobotState::new(&Q, &QD);
    let expected = rust
        .update(&model, &mut data, &rs, &PoseReference::from(x_wd), 1e-3)
        .unwrap();

    let m = abi_model();
    let mut tau = [0.0; 7];
    unsafe {
        let params = std::ffi::CString::new(format!(
            r#"{{"k_t": {:?}, "k_o": {:?}, "joint_damping": 1.5, "stiffness_frame": "base",
                "posture": [0, 0, 0, 0, 0, 0, 0], "posture_stiffness": 5, "posture_damping": 0.5}}"#,
            k.0.as_slice(),
            k.1.as_slice()
        ))
        .unwrap();
        let mut law = std::ptr::null_mut();
        ok(imp_cartesian_new(m, params.as_ptr(), &mut law));
        let p = ImpPayload {
            frame: IMP_EE_FRAME,
            mass: 0.8,
            com: [0.0, 0.01, 0.06],
            inertia: [0.002, 0.0, 0.0, 0.0, 0.002, 0.0, 0.0, 0.0, 0.001],
            firmware_compensates_gravity: false,
        };
        ok(imp_cartesian_set_payload(law, &p));
        let r = ImpPoseReference {
            pose: pose(&x_wd),
            twist: ImpTwist::default(),
            acceleration: ImpTwist::default(),
        };
        s0_update(law, &r, &mut tau);
        assert_eq!(bits(&tau), bits(expected.torque.tau()));
        // Removing the payload changes the gravity part back.
        ok(imp_cartesian_set_payload(law, std::ptr::null()));
        let mut parts = Box::new(std::mem::zeroed::<ImpTorqueParts>());
        ok(imp_cartesian_update(
            law,
            &state(),
            &r,
            1e-3,
            tau.as_mut_ptr(),
            7,
            &mut *parts,
        ));
        let bare = Model::from_urdf_file(URDF, None).unwrap();
        let g = impedance_core::gravity(&bare, &mut Data::new(&bare), &Q)
            .unwrap()
            .to_vec();
        assert_eq!(bits(&parts.gravity[..7]), bits(&g));
        imp_cartesian_free(law);
        imp_model_free(m);
    }
}

#[test]
fn s1_stiffness_set_through_the_abi_typed_or_by_name_is_the_rust_set_stiffness() {
    let model = Model::from_urdf_file(URDF, None).unwrap();
    let x_wd = target(&model);
    let gains = HoganGains::new(
        Vector6::repeat(2.0),
        Vector6::repeat(40.0),
        Vector6::repeat(200.0),
    )
    .unwrap();
    let mut rust = HoganImpedance::new(&model, model.ee_frame(), gains).unwrap();
    let mut data = Data::new(&model);
    let rs = RobotState::new(&Q, &QD);
    let reference = HoganReference {
        pose: x_wd,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Default::default(),
    };
    let first = rust
        .update(&model, &mut data, &rs, &reference, 1e-3)
        .unwrap();
    rust.set_stiffness(Vector6::repeat(600.0)).unwrap();
    let second = rust
        .update(&model, &mut data, &rs, &reference, 1e-3)
        .unwrap();
    rust.set_stiffness(Vector6::repeat(900.0)).unwrap();
    let third = rust
        .update(&model, &mut data, &rs, &reference, 1e-3)
        .unwrap();
    let m = abi_model();
    let mut tau = [0.0; 7];
    unsafe {
        let params =
            std::ffi::CString::new(r#"{"mass": 2, "damping": 40, "stiffness": 200}"#).unwrap();
        let mut law = std::ptr::null_mut();
        ok(imp_hogan_new(m, params.as_ptr(), &mut law));
        let r = ImpHoganReference {
            pose: pose(&x_wd),
            twist: ImpTwist::default(),
            acceleration: ImpTwist::default(),
            force: ImpWrench::default(),
        };
        ok(imp_hogan_set_reference(law, &r));
        ok(imp_hogan_update(
            law,
            &state(),
            std::ptr::null(),
            1e-3,
            tau.as_mut_ptr(),
            7,
            std::ptr::null_mut(),
        ));
        assert_eq!(bits(&tau), bits(first.torque.tau()));
        ok(imp_hogan_set_stiffness(law, [600.0; 6].as_ptr()));
        ok(imp_hogan_update(
            law,
            &state(),
            std::ptr::null(),
            1e-3,
            tau.as_mut_ptr(),
            7,
            std::ptr::null_mut(),
        ));
        assert_eq!(bits(&tau), bits(second.torque.tau()));
        assert_ne!(bits(first.torque.tau()), bits(second.torque.tau()));
        assert_eq!(
            imp_hogan_set_stiffness(law, [-1.0; 6].as_ptr()),
            ImpStatus::InvalidArgument
        );
        // By name: a refused change (a construction-only key beside a run-time one) changes
        // nothing and names the key; the run-time one alone is the typed setter's.
        let message = || {
            std::ffi::CStr::from_ptr(imp_last_error_message())
                .to_string_lossy()
                .into_owned()
        };
        let refused = std::ffi::CString::new(r#"{"stiffness": 900, "mass": 3}"#).unwrap();
        assert_eq!(
            imp_hogan_set_params(law, refused.as_ptr()),
            ImpStatus::InvalidArgument
        );
        assert!(message().contains("`mass`"), "{}", message());
        let changes = std::ffi::CString::new(r#"{"stiffness": 900}"#).unwrap();
        ok(imp_hogan_set_params(law, changes.as_ptr()));
        ok(imp_hogan_update(
            law,
            &state(),
            std::ptr::null(),
            1e-3,
            tau.as_mut_ptr(),
            7,
            std::ptr::null_mut(),
        ));
        assert_eq!(bits(&tau), bits(third.torque.tau()));
        imp_hogan_free(law);
        imp_model_free(m);
    }
}

/// S0's task dynamics through the ABI: the feed-forward and the osc mode from the JSON
/// description, a moving reference (twist and acceleration in `ImpPoseReference`), bit for
/// bit the Rust law's torque.
#[test]
fn s0_task_dynamics_with_a_moving_reference_are_the_rust_law_bit_for_bit() {
    use impedance_core::control::params::{self, Described, Gain, TaskMode};
    let model = Model::from_urdf_file(URDF, None).unwrap();
    let x_wd = target(&model);
    let (v, a) = (
        Twist {
            linear: Vector3::new(0.05, -0.1, 0.02),
            angular: Vector3::new(0.0, 0.1, -0.2),
        },
        Twist {
            linear: Vector3::new(-0.3, 0.2, 0.1),
            angular: Vector3::new(0.5, 0.0, 0.1),
        },
    );
    let m = abi_model();
    for (mode, json_mode) in [
        (TaskMode::Impedance, ""),
        (
            TaskMode::Osc,
            r#", "mode": "osc", "osc_mass": [2, 2, 2, 0.05, 0.05, 0.05]"#,
        ),
    ] {
        let mut p = params::Cartesian::new(400.0, 20.0);
        p.joint_damping = Gain::Scalar(0.5);
        p.cartesian_damping = Some(Gain::Vector(vec![56.0, 56.0, 56.0, 2.0, 2.0, 2.0]));
        p.feedforward = true;
        p.mode = mode;
        if mode == TaskMode::Osc {
            p.osc_mass = Some(Gain::Vector(vec![2.0, 2.0, 2.0, 0.05, 0.05, 0.05]));
        }
        let mut rust = CartesianImpedance::from_params(&model, &p).unwrap();
        let expected = rust
            .update(
                &model,
                &mut Data::new(&model),
                &RobotState::new(&Q, &QD),
                &PoseReference::new(x_wd, v, a),
                1e-3,
            )
            .unwrap();
        let mut tau = [0.0; 7];
        unsafe {
            let params = std::ffi::CString::new(format!(
                r#"{{"k_t": 400, "k_o": 20, "joint_damping": 0.5,
                    "cartesian_damping": [56, 56, 56, 2, 2, 2], "feedforward": true{json_mode}}}"#
            ))
            .unwrap();
            let mut law = std::ptr::null_mut();
            ok(imp_cartesian_new(m, params.as_ptr(), &mut law));
            let twist = |t: &Twist| ImpTwist {
                linear: [t.linear.x, t.linear.y, t.linear.z],
                angular: [t.angular.x, t.angular.y, t.angular.z],
            };
            let r = ImpPoseReference {
                pose: pose(&x_wd),
                twist: twist(&v),
                acceleration: twist(&a),
            };
            s0_update(law, &r, &mut tau);
            imp_cartesian_free(law);
        }
        assert_eq!(bits(&tau), bits(expected.torque.tau()), "{mode:?}");
    }
    unsafe { imp_model_free(m) };
}

/// S0's selected axes and its wrist admittance through the ABI, from the JSON description:
/// a sensor reading in `ImpState.wrench` (its axes, with an offset and a tool's weight),
/// five steps, bit for bit the Rust law's torque at each (the integral and the admittance's
/// state carried inside the handle as in the Rust law).
#[test]
fn s0_selection_and_wrist_admittance_are_the_rust_law_bit_for_bit() {
    use impedance_core::control::params::{Cartesian, Described};
    let model = Model::from_urdf_file(URDF, None).unwrap();
    let x_wd = target(&model);
    let json = r#"{"k_t": 800, "k_o": 30, "joint_damping": 0.5,
        "cartesian_damping": [60, 60, 60, 2, 2, 2], "feedforward": true,
        "selection": {"modes": ["impedance", "impedance", "force", "impedance", "free", "impedance"],
                      "frame": "base", "force": [0, 0, 8, 0, 0, 0], "force_integral": 15,
                      "force_proportional": 0.3},
        "admittance": {"mass": [2, 2, 2, 0.05, 0.05, 0.05], "stiffness": [300, 300, 300, 10, 10, 10],
                       "damping_ratio": 0.8,
                       "sensor": {"offset": [1.0, -0.5, 0.3, 0.02, 0.0, -0.01],
                                  "tool": {"mass": 0.7, "com": [0.0, 0.01, 0.05]}}}}"#;
    let p: Cartesian = serde_json::from_str(json).unwrap();
    let mut rust = CartesianImpedance::from_params(&model, &p).unwrap();
    let mut data = Data::new(&model);
    let reading = Wrench {
        force: Vector3::new(2.0, -3.0, 9.0),
        torque: Vector3::new(0.1, -0.2, 0.05),
    };
    let m = abi_model();
    unsafe {
        let params = std::ffi::CString::new(json).unwrap();
        let mut law = std::ptr::null_mut();
        ok(imp_cartesian_new(m, params.as_ptr(), &mut law));
        let r = ImpPoseReference {
            pose: pose(&x_wd),
            twist: ImpTwist::default(),
            acceleration: ImpTwist::default(),
        };
        let mut st = state();
        st.wrench = ImpWrench {
            force: [reading.force.x, reading.force.y, reading.force.z],
            torque: [reading.torque.x, reading.torque.y, reading.torque.z],
        };
        for step in 0..5 {
            let expected = rust
                .update(
                    &model,
                    &mut data,
                    &RobotState::new(&Q, &QD).with_wrench(reading),
                    &PoseReference::from(x_wd),
                    1e-3,
                )
                .unwrap();
            let mut tau = [0.0; 7];
            ok(imp_cartesian_update(
                law,
                &st,
                &r,
                1e-3,
                tau.as_mut_ptr(),
                7,
                std::ptr::null_mut(),
            ));
            assert_eq!(bits(&tau), bits(expected.torque.tau()), "step {step}");
        }
        imp_cartesian_free(law);
        imp_model_free(m);
    }
    assert!(rust.selection().unwrap().integral()[2] != 0.0);
    assert!(
        rust.admittance()
            .unwrap()
            .admittance
            .displacement()
            .0
            .norm()
            > 0.0
    );
}
