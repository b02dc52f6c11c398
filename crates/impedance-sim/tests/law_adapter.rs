//! The simulator's one law adapter: any core law drives the runner, its per-period control
//! path (sense → control → actuate) allocates nothing (counting allocator), and driving a law
//! through the adapter gives exactly the torques of calling the law by hand.

use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, JointPid, JointPidGains,
    JointReference, NullspacePosture, PoseReference, RobotState,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data};
use impedance_sim::law::{constant, LawController};
use impedance_sim::runner::{Controller, Observation};
use impedance_sim::{RobotOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of each thread (the tests run in parallel).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn gen3_scene() -> (Scene, Vec<f64>) {
    let q0: Vec<f64> = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let xml = impedance_sim::robots::urdf("kinova_gen3").unwrap();
    scene
        .add_robot(
            xml,
            &RobotOptions {
                q0: q0.clone(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    (scene, q0)
}

fn observation(scene: &Scene) -> Observation {
    Observation::for_scene(scene)
}

fn s0(scene: &Scene) -> (CartesianImpedance, Isometry3<f64>) {
    let model = &scene.robots[0].model;
    let ee = model.ee_frame();
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let law = CartesianImpedance::new(
        model,
        ee,
        CartesianImpedanceGains::new(spring, &[1.0; 7]).unwrap(),
    )
    .unwrap();
    let q = [0.0, 0.26, 3.0, -2.27, 0.0, 0.96, 1.5];
    let x = frame_placement(model, &mut Data::new(model), &q, ee).unwrap();
    (law, x * Isometry3::translation(0.05, 0.0, 0.0))
}

#[test]
fn the_control_path_allocates_nothing() {
    let (mut scene, _) = gen3_scene();
    let (law, target) = s0(&scene);
    let mut ctl = LawController::new(&scene, law, constant(PoseReference::from(target))).unwrap();
    let mut obs = observation(&scene);
    let mut tau = vec![vec![0.0; 7]];
    for step in 0..300 {
        let before = allocations();
        obs.sense(&mut scene);
        ctl.control(&obs, &mut tau).unwrap();
        scene.set_torques(0, &tau[0]).unwrap();
        let after = allocations();
        // The first period stores the first output; every later one must not allocate.
        if step > 0 {
            assert_eq!(after - before, 0, "period {step} allocated");
        }
        scene.step();
    }
}

#[test]
fn the_adapter_commands_what_the_law_computes() {
    let (mut scene, _) = gen3_scene();
    let (law, target) = s0(&scene);
    let mut by_hand = law.clone();
    let model = scene.robots[0].model.clone();
    let mut data = Data::new(&model);
    let mut ctl = LawController::new(&scene, law, constant(PoseReference::from(target))).unwrap();
    let mut obs = observation(&scene);
    let mut tau = vec![vec![0.0; 7]];
    for _ in 0..200 {
        obs.t = scene.time();
        let r0 = &mut obs.robots[0];
        scene.sense(0, &mut r0.q, &mut r0.qd);
        obs.robots[0].wrist = scene.wrist_wrench(0);
        ctl.control(&obs, &mut tau).unwrap();
        let r = &obs.robots[0];
        let want = by_hand
            .update(
                &model,
                &mut data,
                &RobotState::new(&r.q, &r.qd).with_wrench(r.wrist),
                &PoseReference::from(target),
                obs.dt,
            )
            .unwrap();
        assert_eq!(tau[0].as_slice(), want.torque.tau(), "bit for bit");
        scene.set_torques(0, &tau[0]).unwrap();
        scene.step();
    }
    assert_eq!(
        ctl.target(0),
        Some(target),
        "/ee/target is the law's reference pose"
    );
}

#[test]
fn every_single_arm_law_runs_in_the_runner() {
    let (mut scene, q0) = gen3_scene();
    let model = scene.robots[0].model.clone();
    let pid = JointPid::new(
        &model,
        JointPidGains::new(&[60.0; 7], &[0.0; 7], &[4.0; 7]).unwrap(),
    )
    .unwrap();
    let mut ctl = LawController::new(
        &scene,
        pid,
        constant(JointReference::position(&q0).unwrap()),
    )
    .unwrap();
    let report = impedance_sim::run(
        &mut scene,
        &mut ctl,
        &impedance_sim::RunOptions {
            duration: 0.3,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    assert_eq!(report.steps, 300);
    let posture = NullspacePosture::new(&model, model.ee_frame(), &[2.0; 7], &[0.5; 7]).unwrap();
    let mut ctl = LawController::new(
        &scene,
        posture,
        constant(JointReference::position(&q0).unwrap()),
    )
    .unwrap();
    let mut obs = observation(&scene);
    let r0 = &mut obs.robots[0];
    scene.sense(0, &mut r0.q, &mut r0.qd);
    let mut tau = vec![vec![0.0; 7]];
    ctl.control(&obs, &mut tau).unwrap();
    assert!(tau[0].iter().all(|t| t.is_finite()));
    // A plant of another size is refused, not mis-driven.
    let other = impedance_core::Model::from_urdf_str(
        impedance_sim::robots::urdf("ur5").unwrap(),
        Some("ee"),
    )
    .unwrap();
    let pid = JointPid::new(
        &other,
        JointPidGains::new(&[1.0; 6], &[0.0; 6], &[0.0; 6]).unwrap(),
    )
    .unwrap();
    assert!(LawController::new(
        &scene,
        pid.clone(),
        constant(JointReference::position(&[0.0; 6]).unwrap())
    )
    .unwrap()
    .with_plant(other)
    .is_err());
}
