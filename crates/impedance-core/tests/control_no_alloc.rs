//! A counting global allocator proves that no control law allocates in `update`.

mod common;

use common::random_model;
use impedance_core::control::grasp::decompose;
use impedance_core::control::{
    check_gains, AdaptiveForceTracking, AdmittanceFilter, ArmSetup, CartesianImpedance,
    CartesianImpedanceGains, Clik, ClikGains, CooperativeConfig, CooperativeImpedance, DlsIk,
    EnergyTank, HoganGains, HoganImpedance, HoganReference, ImpedanceParams, JointPid,
    JointPidGains, NullspacePosture, OneDofImpedance, PoseReference, RandomDisturbance, RobotState,
    TransformTrajectory,
};
use impedance_core::spatial::Wrench;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Vector6};
use nalgebra::{Isometry3, Matrix3, Vector3};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn every_update_is_allocation_free() {
    let model = random_model(101, 6);
    let model2 = random_model(102, 6);
    let ee = model.ee_frame();
    let mut data = Box::new(Data::new(&model));
    let mut data2 = Box::new(Data::new(&model2));
    let spring = SpatialSpring::diagonal(Vector3::repeat(300.0), Vector3::repeat(20.0)).unwrap();
    let mut s0 = CartesianImpedance::new(
        &model,
        ee,
        CartesianImpedanceGains::new(spring, &[0.5; 6]).unwrap(),
    )
    .unwrap()
    .with_tank(EnergyTank::new(1.0, 0.1, 5.0, 0.2).unwrap());
    let mut s1 = HoganImpedance::new(
        &model,
        ee,
        HoganGains::with_damping_ratio(Vector6::repeat(1.0), Vector6::repeat(100.0), 1.0).unwrap(),
    )
    .unwrap()
    .with_tank(EnergyTank::new(1.0, 0.1, 5.0, 0.2).unwrap());
    let mut pid = JointPid::new(
        &model,
        JointPidGains::new(&[10.0; 6], &[1.0; 6], &[1.0; 6]).unwrap(),
    )
    .unwrap();
    let params = common::adaptive_params();
    let mut s4 = AdaptiveForceTracking::new(&model, ee, params).unwrap();
    let mut adm = AdmittanceFilter::from_natural_frequency(4.5, 11.2, 1.0, 3).unwrap();
    let one = OneDofImpedance::new(100.0, 5.0).unwrap();
    let mut dist = RandomDisturbance::new(1, 2.0, 0.01).unwrap();
    let null = NullspacePosture::new(&model, ee, &[0.0; 6], &[1.0; 6], &[0.1; 6]).unwrap();
    let mut clik = Clik::new(&model, ee, ClikGains::paper()).unwrap();
    let ip = ImpedanceParams {
        mass: Vector6::repeat(2.0),
        damping: Vector6::repeat(100.0),
        stiffness: Vector6::repeat(300.0),
    };
    let setup = |m: &impedance_core::Model| ArmSetup {
        base: Isometry3::identity(),
        frame: m.ee_frame(),
        grasp: Isometry3::translation(0.0, 0.2, 0.0),
        pid: JointPidGains::new(&[100.0; 6], &[1.0; 6], &[5.0; 6]).unwrap(),
        clik: ClikGains::paper(),
        internal: ip,
    };
    let config = CooperativeConfig {
        object_mass: 1.4,
        object_inertia: Matrix3::identity() * 0.03,
        alpha: [1.5, 1.5],
        external: ip,
        gravity: Vector3::new(0.0, 0.0, -9.81),
        external_on: true,
        internal_on: true,
    };
    let mut coop =
        CooperativeImpedance::new([&model, &model2], [setup(&model), setup(&model2)], config)
            .unwrap();
    let q = [0.1, -0.4, 0.7, 1.2, -0.3, 0.5];
    let qd = [0.3, 0.1, -0.2, 0.4, 0.5, -0.6];
    let x = frame_placement(&model, &mut data, &q, ee).unwrap();
    let traj =
        TransformTrajectory::new(x, x * Isometry3::translation(0.05, 0.0, 0.0), 0.5, 2.0).unwrap();
    clik.reset_to(&q, &qd).unwrap();
    let w = Wrench {
        force: Vector3::new(1.0, 2.0, 3.0),
        torque: Vector3::new(0.1, 0.0, 0.0),
    };
    let ik = DlsIk::default();
    let before = common::allocations();
    for k in 0..5 {
        let t = 0.5 + 0.3 * k as f64;
        let p = traj.sample(t);
        let st = RobotState::new(&q, &qd).with_wrench(w);
        s0.update(&model, &mut data, &st, &PoseReference::from(p), 1e-3)
            .unwrap();
        s1.update(
            &model,
            &mut data,
            &st,
            &HoganReference::from(p).with_force(w),
            1e-3,
        )
        .unwrap();
        pid.update(&model, &mut data, &st, &[0.0; 6], &[0.0; 6], 1e-3)
            .unwrap();
        s4.update(&model, &mut data, &st, &Vector3::new(-15.0, 0.0, 0.0), 1e-3)
            .unwrap();
        s4.update_held(&model, &mut data, &st, 1e-3).unwrap();
        adm.update(&[1.0, 0.0, -1.0], 1e-3).unwrap();
        let _ = one.force(0.1, 0.0, 0.0) + dist.sample(1e-3).unwrap();
        null.update(&model, &mut data, &q, &qd).unwrap();
        clik.update(&model, &mut data, &p, 1e-3).unwrap();
        coop.update(
            [&model, &model2],
            [&mut data, &mut data2],
            [st, st],
            &p,
            1e-3,
        )
        .unwrap();
        let _ = decompose(
            &Vector3::x(),
            &-Vector3::x(),
            &Vector6::repeat(1.0),
            &Vector6::repeat(2.0),
        );
        let _ = check_gains(&[1.0, 2.0], &[3.0, 4.0], &[5.0, 6.0], 1e-3).unwrap();
        let _ = ik.solve(&model, &mut data, ee, &x, &q);
    }
    let after = common::allocations();
    assert_eq!(after - before, 0, "{} allocations", after - before);
}
