//! A counting global allocator proves that no control law allocates in `update`.

mod common;

use common::random_model;
use impedance_core::control::grasp::decompose;
use impedance_core::control::StiffnessFrame;
use impedance_core::control::{
    check_gains, AdaptiveForceTracking, AdmittanceFilter, ArmSetup, CartesianImpedance,
    CartesianImpedanceGains, Clik, ClikGains, CooperativeConfig, CooperativeImpedance, DlsIk,
    EnergyTank, HoganGains, HoganImpedance, HoganReference, ImpedanceParams, JointPid,
    JointPidGains, NullspacePosture, OneDofImpedance, PoseReference, RandomDisturbance, RobotState,
    TransformTrajectory,
};
use impedance_core::control::{
    AdmittanceControl, ControlLaw, DualArm, Elbow, ForceReference, JointReference, ThreeDofIk,
};
use impedance_core::spatial::Wrench;
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Payload, PayloadGravity, Vector6};
use nalgebra::{Isometry3, Matrix3, Vector3};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn every_update_is_allocation_free() {
    let model = random_model(101, 6);
    let model2 = random_model(102, 6);
    let ee = model.ee_frame();
    let mut data = Box::new(Data::new(&model));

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
    let mut one = OneDofImpedance::new(100.0, 5.0).unwrap();
    let mut dist = RandomDisturbance::new(1, 2.0, 0.01).unwrap();
    let mut null = NullspacePosture::new(&model, ee, &[1.0; 6], &[0.1; 6]).unwrap();
    let zero_ref = JointReference::position(&[0.0; 6]).unwrap();
    let slider = random_model(103, 1);
    let mut slider_data = Box::new(Data::new(&slider));
    let arm3 = random_model(104, 3);
    let mut arm3_data = Box::new(Data::new(&arm3));
    let ik3 = ThreeDofIk {
        links: [0.2, 0.3, 0.3],
        elbow: Elbow::Up,
    };
    let pid3 = JointPid::new(
        &arm3,
        JointPidGains::new(&[10.0; 3], &[1.0; 3], &[1.0; 3]).unwrap(),
    )
    .unwrap();
    let adm3 = AdmittanceFilter::from_natural_frequency(4.5, 11.2, 1.0, 3).unwrap();
    let mut cic = AdmittanceControl::new(Some(adm3), ik3, pid3).unwrap();
    let (q3, p3) = ([0.1, 0.6, -1.2], Vector3::new(0.34, 0.0, 0.44));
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
    let dual = DualArm {
        arms: [model.clone(), model2.clone()],
    };
    let mut dual_data = Box::new([Data::new(&model), Data::new(&model2)]);
    // What a robot changes between steps: payload, stiffness frame, posture, S1 stiffness.
    let mut s0_posture = CartesianImpedance::new(
        &model,
        ee,
        CartesianImpedanceGains::new(spring, &[0.5; 6]).unwrap(),
    )
    .unwrap()
    .with_tank(EnergyTank::new(1.0, 0.1, 5.0, 0.2).unwrap())
    .with_posture(&model, &[1.0; 6], &[0.1; 6], &[0.0; 6])
    .unwrap();
    // S0's task-space features on: feed-forward, selected axes, a wrist admittance.
    let selection = impedance_core::control::Selection::new(
        StiffnessFrame::Base,
        [impedance_core::control::AxisMode::Force; 6],
        Vector6::repeat(2.0),
        impedance_core::control::ForceGains {
            proportional: Vector6::repeat(0.1),
            integral: Vector6::repeat(5.0),
            integral_limit: Vector6::repeat(3.0),
            contact_threshold: Vector6::zeros(),
        },
    )
    .unwrap();
    let admittance = impedance_core::control::WristAdmittance::new(
        Some(
            impedance_core::control::WristSensor::new(
                Isometry3::translation(0.0, 0.0, 0.02),
                Vector6::repeat(0.1),
                impedance_core::control::ToolWeight::Body,
            )
            .unwrap(),
        ),
        impedance_core::control::SpatialAdmittance::new(
            StiffnessFrame::Tip,
            Vector6::repeat(2.0),
            Vector6::repeat(40.0),
            Vector6::repeat(200.0),
        )
        .unwrap(),
    );
    let mut s0_task = CartesianImpedance::new(
        &model,
        ee,
        CartesianImpedanceGains::new(spring, &[0.5; 6]).unwrap(),
    )
    .unwrap()
    .with_task_dynamics(Some(
        impedance_core::control::TaskDynamics::feedforward(1e-3).unwrap(),
    ))
    .with_selection(Some(selection))
    .with_admittance(Some(admittance));
    let mut loaded = model.clone();
    let payload = Payload::point_mass(0.5, Vector3::new(0.0, 0.0, 0.05));
    let before = common::allocations();
    for k in 0..5 {
        let t = 0.5 + 0.3 * k as f64;
        let p = traj.sample(t).unwrap();
        let st = RobotState::new(&q, &qd).with_wrench(w);
        s0.update(&model, &mut data, &st, &PoseReference::from(p), 1e-3)
            .unwrap();
        s0_task
            .update(&model, &mut data, &st, &PoseReference::from(p), 1e-3)
            .unwrap();
        s0_task
            .set_force_setpoint(Vector6::repeat(k as f64))
            .unwrap();
        let frame = if k % 2 == 0 {
            StiffnessFrame::Base
        } else {
            StiffnessFrame::Tip
        };
        s0_posture.set_stiffness_frame(frame, 0.002).unwrap();
        s0_posture.set_posture(&[0.01 * k as f64; 6]).unwrap();
        loaded
            .set_payload(ee, &payload, PayloadGravity::Compensated)
            .unwrap();
        s0_posture
            .update(&loaded, &mut data, &st, &PoseReference::from(p), 1e-3)
            .unwrap();
        s1.set_stiffness(Vector6::repeat(100.0 + k as f64)).unwrap();
        s1.update(
            &model,
            &mut data,
            &st,
            &HoganReference::from(p).with_force(w),
            1e-3,
        )
        .unwrap();
        pid.update(&model, &mut data, &st, &zero_ref, 1e-3).unwrap();
        s4.update(
            &model,
            &mut data,
            &st,
            &Vector3::new(-15.0, 0.0, 0.0).into(),
            1e-3,
        )
        .unwrap();
        s4.update(&model, &mut data, &st, &ForceReference::held(), 1e-3)
            .unwrap();
        adm.update(&[1.0, 0.0, -1.0], 1e-3).unwrap();
        let _ = one.force(0.1, 0.0, 0.0) + dist.sample(1e-3).unwrap();
        one.update(
            &slider,
            &mut slider_data,
            &RobotState::new(&[0.0], &[0.1]),
            &0.1,
            1e-3,
        )
        .unwrap();
        cic.update(
            &arm3,
            &mut arm3_data,
            &RobotState::new(&q3, &[0.0; 3]),
            &p3,
            1e-3,
        )
        .unwrap();
        null.update(
            &model,
            &mut data,
            &RobotState::new(&q, &qd),
            &zero_ref,
            1e-3,
        )
        .unwrap();
        clik.update(&model, &mut data, &p, 1e-3).unwrap();
        coop.update(&dual, &mut dual_data, &[st, st], &p, 1e-3)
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
