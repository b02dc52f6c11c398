//! One control step of each law: S0, S1, S4 on the Kinova Gen3; S1 and S3 (per arm) on the UR5.
//! Every iteration alternates between two configurations (no kinematics cache hit).

use criterion::{criterion_group, criterion_main, Criterion};
use impedance_benches::{gen3_s0, ur5, GEN3_Q, GEN3_QD, UR5_Q};
use impedance_core::control::{
    AdaptiveForceParams, AdaptiveForceTracking, ArmSetup, ClikGains, ControlLaw, CooperativeConfig,
    CooperativeImpedance, DualArm, ForceReference, HoganGains, HoganImpedance, HoganReference,
    ImpedanceParams, JointPidGains, RobotState, TrajectoryPoint,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{frame_placement, Data, Vector6};
use nalgebra::{Isometry3, Matrix3, Vector3};
use std::hint::black_box;

fn gen3_laws(c: &mut Criterion) {
    let (model, mut data, mut s0, target) = gen3_s0();
    let ee = model.ee_frame();
    let mut g = c.benchmark_group("gen3_step");
    let mut k = 0usize;
    // Each law twice: `update_into` with one reused output (the real-time form) and `update`
    // returning its output by value (`_returned`: a copy of a few kB per step).
    let mut o0 = s0.blank_output(&model);
    g.bench_function("s0_cartesian_impedance", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD);
            s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                .unwrap();
            black_box(o0.torque.total[0])
        })
    });
    g.bench_function("s0_cartesian_impedance_returned", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD);
            black_box(
                s0.update(&model, &mut data, &st, &target, 1e-3)
                    .unwrap()
                    .torque
                    .total[0],
            )
        })
    });
    let gains = HoganGains::with_damping_ratio(
        Vector6::repeat(2.0),
        Vector6::new(500.0, 500.0, 500.0, 50.0, 50.0, 50.0),
        1.0,
    )
    .unwrap();
    let mut s1 = HoganImpedance::new(&model, ee, gains).unwrap();
    let r1 = HoganReference {
        pose: target.pose,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Wrench::default(),
    };
    let mut o1 = s1.blank_output(&model);
    g.bench_function("s1_hogan_inverse_dynamics", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD);
            s1.update_into(&model, &mut data, &st, &r1, 1e-3, &mut o1)
                .unwrap();
            black_box(o1.torque.total[0])
        })
    });
    g.bench_function("s1_hogan_inverse_dynamics_returned", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD);
            black_box(
                s1.update(&model, &mut data, &st, &r1, 1e-3)
                    .unwrap()
                    .torque
                    .total[0],
            )
        })
    });
    let params = AdaptiveForceParams {
        alpha: 1e-4,
        h0: 0.25,
        omega_f: 12.56,
        stiffness: Vector3::repeat(2500.0),
        mass: Vector3::repeat(7.0),
        damping_ratio: 0.5,
        rotational_stiffness: Vector3::repeat(100.0),
        rotational_damping: Vector3::repeat(5.0),
        force_axes: [true, false, false],
        min_force: 0.1,
        joint_damping: 0.1,
    };
    let mut s4 = AdaptiveForceTracking::new(&model, ee, params).unwrap();
    let f_d = ForceReference::track(Vector3::new(-15.0, 0.0, 0.0));
    let mut o4 = s4.blank_output(&model);
    let push = Wrench {
        force: Vector3::new(-5.0, 0.0, 0.0),
        torque: Vector3::zeros(),
    };
    g.bench_function("s4_adaptive_force_tracking", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD).with_wrench(push);
            s4.update_into(&model, &mut data, &st, &f_d, 1e-3, &mut o4)
                .unwrap();
            black_box(o4.torque().total[0])
        })
    });
    g.bench_function("s4_adaptive_force_tracking_returned", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k]), &GEN3_QD).with_wrench(push);
            black_box(
                s4.update(&model, &mut data, &st, &f_d, 1e-3)
                    .unwrap()
                    .torque()
                    .total[0],
            )
        })
    });
    g.finish();
}

fn ur5_laws(c: &mut Criterion) {
    let model = ur5();
    let mut data = Data::new(&model);
    let dual = DualArm {
        arms: [model.clone(), model.clone()],
    };
    let mut datas = [Data::new(&model), Data::new(&model)];
    let ee = model.ee_frame();
    let qd = [0.1; 6];
    let x0 = frame_placement(&model, &mut data, &UR5_Q[0], ee).unwrap();
    let gains = HoganGains::with_damping_ratio(
        Vector6::repeat(2.0),
        Vector6::new(500.0, 500.0, 500.0, 50.0, 50.0, 50.0),
        1.0,
    )
    .unwrap();
    let mut s1 = HoganImpedance::new(&model, ee, gains).unwrap();
    let r1 = HoganReference {
        pose: x0,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Wrench::default(),
    };
    let mut g = c.benchmark_group("ur5_step");
    let mut k = 0usize;
    g.bench_function("s1_hogan_inverse_dynamics", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&UR5_Q[k]), &qd);
            black_box(
                s1.update(&model, &mut data, &st, &r1, 1e-3)
                    .unwrap()
                    .torque
                    .total[0],
            )
        })
    });
    let ip = ImpedanceParams {
        mass: Vector6::new(2.0, 1.0, 2.0, 2.0, 2.0, 2.0),
        damping: Vector6::new(1e3, 1e3, 1e3, 80.0, 80.0, 80.0),
        stiffness: Vector6::new(370.0, 500.0, 370.0, 2.0, 2.0, 2.0),
    };
    // Both arms at UR5_Q[0], bases 1 m apart along y; the object between the two tips.
    let (b1, b2) = (
        Isometry3::translation(0.0, 0.5, 0.0),
        Isometry3::translation(0.0, -0.5, 0.0),
    );
    let (e1, e2) = (b1 * x0, b2 * x0);
    let object = Isometry3::from_parts(
        ((e1.translation.vector + e2.translation.vector) / 2.0).into(),
        e1.rotation,
    );
    let setup = |base: Isometry3<f64>, tip: Isometry3<f64>| ArmSetup {
        base,
        frame: ee,
        grasp: object.inverse() * tip,
        pid: JointPidGains::new(&[800.0; 6], &[100.0; 6], &[40.0; 6]).unwrap(),
        clik: ClikGains::paper(),
        internal: ip,
    };
    let config = CooperativeConfig {
        object_mass: 1.3792,
        object_inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123)),
        alpha: [1.5, 1.5],
        external: ImpedanceParams {
            mass: Vector6::zeros(),
            damping: Vector6::new(1300.0, 1300.0, 1500.0, 10.0, 10.0, 10.0),
            stiffness: Vector6::new(650.0, 650.0, 800.0, 1.5, 1.5, 10.0),
        },
        gravity: Vector3::new(0.0, 0.0, -9.81),
        external_on: true,
        internal_on: true,
    };
    let mut s3 =
        CooperativeImpedance::new([&model, &model], [setup(b1, e1), setup(b2, e2)], config)
            .unwrap();
    let reference = TrajectoryPoint {
        pose: object,
        twist: Twist::default(),
        acceleration: Twist::default(),
    };
    let h = Wrench {
        force: Vector3::new(0.0, 5.0, 7.0),
        torque: Vector3::zeros(),
    };
    g.bench_function("s3_cooperative_two_arms", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&UR5_Q[k]), &qd).with_wrench(h);
            black_box(
                s3.update(&dual, &mut datas, &[st, st], &reference, 1e-3)
                    .unwrap()
                    .torques[0]
                    .total[0],
            )
        })
    });
    g.finish();
}

criterion_group!(benches, gen3_laws, ur5_laws);
criterion_main!(benches);
