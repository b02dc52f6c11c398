//! Shared helpers for the benchmarks.

use impedance_core::Model;
use std::path::PathBuf;

/// Path of one of our URDF files.
#[must_use]
pub fn urdf(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("urdf")
        .join(name)
}

/// Forward kinematics of every body and frame, then `frame`'s world-aligned Jacobian into
/// `jac`: the "FK + frame Jacobian" call that the criterion bench and the Pinocchio
/// comparison both time.
pub fn fk_plus_frame_jacobian(
    model: &Model,
    data: &mut impedance_core::Data,
    q: &[f64],
    frame: impedance_core::FrameId,
    jac: &mut impedance_core::Jacobian,
) {
    impedance_core::forward_kinematics(model, data, q).unwrap();
    impedance_core::frame_jacobian(
        model,
        data,
        q,
        frame,
        impedance_core::ReferenceFrame::WorldAligned,
        jac,
    )
    .unwrap();
}

/// The Kinova Gen3 model.
#[must_use]
pub fn gen3() -> Model {
    Model::from_urdf_file(urdf("kinova_gen3.urdf"), Some("ee")).expect("gen3 URDF loads")
}

/// Two configurations the benchmarks alternate between, so no kinematics cache is hit.
pub const GEN3_Q: [[f64; 7]; 2] = [
    // q_home of paper S0: [0, 15, 180, −130, 0, 55, 90]°.
    [
        0.0,
        0.2617993877991494,
        core::f64::consts::PI,
        -2.2689280275926285,
        0.0,
        0.9599310885968813,
        core::f64::consts::FRAC_PI_2,
    ],
    [0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2],
];

/// A joint velocity for the velocity-dependent benchmarks.
pub const GEN3_QD: [f64; 7] = [0.3, -0.2, 0.5, 0.1, -0.4, 0.6, -0.1];

/// The UR5 model.
#[must_use]
pub fn ur5() -> Model {
    Model::from_urdf_file(urdf("ur5.urdf"), Some("ee")).expect("ur5 URDF loads")
}

/// Two UR5 configurations away from singularities.
pub const UR5_Q: [[f64; 6]; 2] = [
    [0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
    [0.2, -1.0, 1.3, -1.7, -1.4, 0.3],
];

/// The Gen3 S0 step of the benches: a 500 N/m, 50 N·m/rad spring with 0.3 N·m·s/rad joint
/// damping, towards a target 5 cm beyond the tip at `GEN3_Q[0]`. Returns model, workspace,
/// law and reference.
#[must_use]
pub fn gen3_s0() -> (
    Model,
    impedance_core::Data,
    impedance_core::control::CartesianImpedance,
    impedance_core::control::PoseReference,
) {
    use impedance_core::control::{CartesianImpedance, CartesianImpedanceGains, PoseReference};
    let model = gen3();
    let mut data = impedance_core::Data::new(&model);
    let ee = model.ee_frame();
    let x0 = impedance_core::frame_placement(&model, &mut data, &GEN3_Q[0], ee).expect("home pose");
    let target = PoseReference::from(x0 * nalgebra::Isometry3::translation(0.05, 0.0, 0.0));
    let spring = impedance_core::spring::SpatialSpring::diagonal(
        nalgebra::Vector3::repeat(500.0),
        nalgebra::Vector3::repeat(50.0),
    )
    .expect("spring");
    let gains = CartesianImpedanceGains::new(spring, &[0.3; 7]).expect("gains");
    let s0 = CartesianImpedance::new(&model, ee, gains).expect("law");
    (model, data, s0, target)
}

/// The same S0 step as [`gen3_s0`] built through the C ABI: the law's handle, the reference
/// as C passes it, and the state arrays (call `imp_cartesian_update` with them).
pub struct AbiS0 {
    /// The law (free it with `imp_cartesian_free`; [`Drop`] does).
    pub law: *mut impedance_ffi::ImpCartesian,
    /// The target of [`gen3_s0`].
    pub reference: impedance_ffi::ImpPoseReference,
}

impl AbiS0 {
    /// Build it from `urdf/kinova_gen3.urdf`, as a C program would.
    ///
    /// # Panics
    /// If a call fails.
    #[must_use]
    pub fn new() -> Self {
        use impedance_ffi::*;
        let path = std::ffi::CString::new(urdf("kinova_gen3.urdf").to_str().expect("UTF-8 path"))
            .expect("no NUL");
        let ee = c"ee";
        let (_, _, _, target) = gen3_s0();
        let mut model = std::ptr::null_mut();
        let mut law = std::ptr::null_mut();
        // SAFETY: valid pointers; the handles are freed in `drop`.
        unsafe {
            assert_eq!(
                imp_model_from_urdf_file(path.as_ptr(), ee.as_ptr(), &mut model),
                ImpStatus::Ok
            );
            let params = c"{\"k_t\": 500, \"k_o\": 50, \"joint_damping\": 0.3}";
            assert_eq!(
                imp_cartesian_new(model, params.as_ptr(), &mut law),
                ImpStatus::Ok
            );
            imp_model_free(model);
        }
        let p = target.pose.translation.vector;
        let r = target.pose.rotation.coords;
        AbiS0 {
            law,
            reference: ImpPoseReference {
                pose: ImpPose {
                    position: [p.x, p.y, p.z],
                    quaternion: [r.x, r.y, r.z, r.w],
                },
                twist: ImpTwist::default(),
                acceleration: ImpTwist::default(),
            },
        }
    }
}

impl Default for AbiS0 {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for AbiS0 {
    fn drop(&mut self) {
        // SAFETY: made by `imp_cartesian_new`, freed once.
        unsafe { impedance_ffi::imp_cartesian_free(self.law) };
    }
}

/// The Kinova Gen3 at the simulator benchmarks' home pose, in a scene on `backend` with
/// `iterations` Rapier solver iterations; with `wall`, S0's skin 5 mm behind the tip (the tool
/// sphere in contact from the start). Returns the scene and the robot's model.
///
/// # Panics
/// If the built-in Gen3 cannot be built (a bug).
#[must_use]
pub fn gen3_sim(
    iterations: usize,
    wall: bool,
    backend: impedance_sim::Backend,
) -> (impedance_sim::Scene, Model) {
    use impedance_sim::{env::PenaltySurface, robots, RobotOptions, Scene, SceneConfig};
    let q_home: Vec<f64> = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let mut s = Scene::new(SceneConfig {
        solver_iterations: iterations,
        ..SceneConfig::default()
    })
    .expect("scene");
    let r = s
        .add_robot(
            robots::urdf("kinova_gen3").expect("gen3"),
            &RobotOptions {
                q0: q_home.clone(),
                ..RobotOptions::default()
            },
        )
        .expect("robot");
    let model = s.robots[r].model.clone();
    if wall {
        let mut d = impedance_core::Data::new(&model);
        let x = impedance_core::frame_placement(&model, &mut d, &q_home, model.ee_frame())
            .expect("tip");
        s.add_surface(
            PenaltySurface::skin(
                x.translation.vector - nalgebra::Vector3::new(0.005, 0.0, 0.0),
                -nalgebra::Vector3::x(),
            )
            .expect("skin"),
        );
    }
    s.set_backend(backend).expect("backend");
    (s, model)
}
