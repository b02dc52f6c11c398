//! The robot-level laws on random arms: S0's torque is Jᵀ of the spring wrench and its spring
//! does negative work; gravity compensation is RNEA(q, 0, 0); S1's inverse dynamics realises
//! ẍ_r exactly; the null-space torque causes no task acceleration; IK round trips.

use crate::common;

use common::{random_chain, random_model, random_q};
use impedance_core::control::{
    ik_3dof, CartesianImpedance, CartesianImpedanceGains, DlsIk, Elbow, HoganGains, HoganImpedance,
    HoganReference, JointPid, JointPidGains, NullspacePosture, PoseReference, RobotState,
};
use impedance_core::control::{ControlLaw, ForceReference, JointReference};
use impedance_core::model::{DhJoint, DhRow, Inertia};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::{exp_so3, pose_from_parts, Twist, Wrench};
use impedance_core::spring::SpatialSpring;
use impedance_core::{
    crba, forward_dynamics, frame_jacobian, frame_jacobian_dot_times_v, frame_placement, rnea,
    Data, Jacobian, Model, ReferenceFrame, Vector6,
};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

fn spring() -> SpatialSpring {
    let kc = Matrix3::new(2.0, 0.5, 0.0, 0.5, -1.0, 0.3, 0.0, 0.3, 1.0);
    SpatialSpring::new(
        Matrix3::from_diagonal(&Vector3::new(300.0, 500.0, 400.0)),
        Matrix3::from_diagonal(&Vector3::new(20.0, 30.0, 25.0)),
        kc,
    )
    .unwrap()
}

#[test]
fn s0_torque_is_jacobian_transpose_of_the_spring_wrench() {
    let model = random_model(31, 7);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let gains = CartesianImpedanceGains::new(spring(), &[0.0; 7]).unwrap();
    let mut ctl = CartesianImpedance::new(&model, ee, gains)
        .unwrap()
        .with_gravity_compensation(false)
        .with_limits(impedance_core::control::SafetyLimits::unlimited(7));
    let mut r = SplitMix64::new(3);
    for _ in 0..20 {
        let q = random_q(&mut r, 7, 2.0);
        let x_wt = frame_placement(&model, &mut data, &q, ee).unwrap();
        let x_wd = x_wt
            * Isometry3::from_parts(
                Translation3::new(r.range(-0.2, 0.2), r.range(-0.2, 0.2), r.range(-0.2, 0.2)),
                UnitQuaternion::from_scaled_axis(Vector3::new(
                    r.range(-1.0, 1.0),
                    r.range(-1.0, 1.0),
                    r.range(-1.0, 1.0),
                )),
            );
        let out = ctl
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &[0.0; 7]),
                &PoseReference::from(x_wd),
                1e-3,
            )
            .unwrap();
        // Independent route: the body (local) Jacobian transposed times the tip-frame wrench,
        // W_T = spring.wrench(X_DT).
        let mut jl = Jacobian::zeros();
        frame_jacobian(&model, &mut data, &q, ee, ReferenceFrame::Local, &mut jl).unwrap();
        let w = spring().wrench(&(x_wd.inverse() * x_wt)).to_vector6();
        for i in 0..7 {
            let expect = jl.column(i).dot(&w);
            assert!(
                (out.torque.total[i] - expect).abs() < 1e-10 * (1.0 + expect.abs()),
                "joint {i}"
            );
        }
    }
}

#[test]
fn zero_error_and_zero_velocity_give_exactly_gravity() {
    let model = random_model(32, 7);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let mut r = SplitMix64::new(4);
    let gains = CartesianImpedanceGains::new(spring(), &[0.5; 7]).unwrap();
    let mut s0 = CartesianImpedance::new(&model, ee, gains).unwrap();
    let mut pid = JointPid::new(
        &model,
        JointPidGains::new(&[50.0; 7], &[5.0; 7], &[2.0; 7]).unwrap(),
    )
    .unwrap();
    for _ in 0..10 {
        let q = random_q(&mut r, 7, 2.0);
        let zeros = [0.0; 7];
        let g = rnea(&model, &mut data, &q, &zeros, &zeros)
            .unwrap()
            .to_vec();
        let x = frame_placement(&model, &mut data, &q, ee).unwrap();
        let out = s0
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &zeros),
                &PoseReference::from(x),
                1e-3,
            )
            .unwrap();
        let p = pid
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &zeros),
                &JointReference::new(&q, &zeros).unwrap(),
                1e-3,
            )
            .unwrap();
        for (i, &gi) in g.iter().enumerate().take(7) {
            assert!(
                (out.torque.total[i] - gi).abs() < 1e-12 * (1.0 + gi.abs()),
                "S0 joint {i}"
            );
            assert!((out.torque.gravity[i] - gi).abs() < 1e-12 * (1.0 + gi.abs()));
            assert_eq!(p.torque.total[i], p.torque.gravity[i]);
            assert!(
                (p.torque.gravity[i] - gi).abs() < 1e-12 * (1.0 + gi.abs()),
                "PID joint {i}"
            );
        }
    }
}

/// RK4 of the arm under a torque law that is re-evaluated at each stage.
fn rk4_step(
    model: &Model,
    data: &mut Data,
    q: &mut [f64],
    qd: &mut [f64],
    dt: f64,
    mut tau: impl FnMut(&mut Data, &[f64], &[f64]) -> Vec<f64>,
) {
    let n = q.len();
    let mut f = |data: &mut Data, q: &[f64], qd: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let t = tau(data, q, qd);
        (
            qd.to_vec(),
            forward_dynamics(model, data, q, qd, &t).unwrap().to_vec(),
        )
    };
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * y).collect()
    };
    let (k1q, k1v) = f(data, q, qd);
    let (k2q, k2v) = f(data, &add(q, &k1q, dt / 2.0), &add(qd, &k1v, dt / 2.0));
    let (k3q, k3v) = f(data, &add(q, &k2q, dt / 2.0), &add(qd, &k2v, dt / 2.0));
    let (k4q, k4v) = f(data, &add(q, &k3q, dt), &add(qd, &k3v, dt));
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

#[test]
fn s0_spring_does_negative_work_towards_the_target() {
    // With exact gravity compensation the closed loop has H = ½ q̇ᵀMq̇ + V_spring and
    // Ḣ = −q̇ᵀ D_n q̇ ≤ 0: H may only decrease (up to integration error) and the spring's
    // energy ends below where it started.
    let model = random_model(33, 7);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let gains = CartesianImpedanceGains::new(
        SpatialSpring::diagonal(Vector3::repeat(200.0), Vector3::repeat(10.0)).unwrap(),
        &[0.8; 7],
    )
    .unwrap();
    let mut ctl = CartesianImpedance::new(&model, ee, gains)
        .unwrap()
        .with_limits(impedance_core::control::SafetyLimits::unlimited(7));
    let mut q = vec![0.3, -0.5, 0.8, -1.0, 0.4, 0.6, -0.2];
    let mut qd = vec![0.0; 7];
    // A target the arm can reach: the tip pose at a nearby configuration.
    let q_target: Vec<f64> = q
        .iter()
        .enumerate()
        .map(|(i, x)| x + 0.15 * ((i % 3) as f64 - 1.0))
        .collect();
    let target = PoseReference::from(frame_placement(&model, &mut data, &q_target, ee).unwrap());
    let energy = |ctl: &mut CartesianImpedance, data: &mut Data, q: &[f64], qd: &[f64]| {
        let m = crba(&model, data, q).unwrap().into_owned();
        let v = nalgebra::DVector::from_column_slice(qd);
        let out = ctl
            .update(&model, data, &RobotState::new(q, qd), &target, 1e-4)
            .unwrap();
        (0.5 * v.dot(&(&m * &v)), out.spring_energy)
    };
    let (k0, v0) = energy(&mut ctl, &mut data, &q, &qd);
    let mut h_prev = k0 + v0;
    let dt = 5e-4;
    for _ in 0..4000 {
        rk4_step(&model, &mut data, &mut q, &mut qd, dt, |data, q, qd| {
            ctl.update(&model, data, &RobotState::new(q, qd), &target, dt)
                .unwrap()
                .torque
                .tau()
                .to_vec()
        });
        let (k, v) = energy(&mut ctl, &mut data, &q, &qd);
        assert!(k + v <= h_prev + 1e-9, "H rose: {} → {}", h_prev, k + v);
        h_prev = k + v;
    }
    let (_, v_end) = energy(&mut ctl, &mut data, &q, &qd);
    assert!(
        v_end < 0.05 * v0,
        "the spring released its energy: {v0} → {v_end}"
    );
}

#[test]
fn hogan_inverse_dynamics_realises_the_reference_acceleration() {
    for (seed, nv) in [(41u64, 6usize), (42, 7)] {
        let model = random_model(seed, nv);
        let mut data = Data::new(&model);
        let ee = model.ee_frame();
        let gains = HoganGains::with_damping_ratio(
            Vector6::repeat(1.5),
            Vector6::new(300.0, 300.0, 300.0, 30.0, 30.0, 30.0),
            1.0,
        )
        .unwrap();
        let mut ctl = HoganImpedance::new(&model, ee, gains)
            .unwrap()
            .with_limits(impedance_core::control::SafetyLimits::unlimited(nv))
            .with_inverse_damping(0.0, 0.0, 2.0)
            .unwrap();
        let mut r = SplitMix64::new(seed);
        let mut checked = 0;
        for _ in 0..20 {
            let q = random_q(&mut r, nv, 2.0);
            let qd = random_q(&mut r, nv, 1.0);
            let mut j = Jacobian::zeros();
            frame_jacobian(
                &model,
                &mut data,
                &q,
                ee,
                ReferenceFrame::WorldAligned,
                &mut j,
            )
            .unwrap();
            let jd = nalgebra::DMatrix::from_fn(6, nv, |a, b| j[(a, b)]);
            if jd.singular_values().min() < 0.05 {
                continue;
            }
            let x = frame_placement(&model, &mut data, &q, ee).unwrap();
            let f_e = Wrench {
                force: Vector3::new(3.0, -1.0, 2.0),
                torque: Vector3::new(0.1, 0.2, -0.1),
            };
            let reference = HoganReference {
                pose: x * Isometry3::translation(0.02, -0.01, 0.03),
                twist: Twist {
                    linear: Vector3::new(0.1, 0.0, -0.05),
                    angular: Vector3::new(0.0, 0.2, 0.0),
                },
                acceleration: Twist {
                    linear: Vector3::new(0.5, 0.1, 0.0),
                    angular: Vector3::new(0.0, 0.0, 0.3),
                },
                force: Wrench {
                    force: Vector3::new(10.0, 0.0, 0.0),
                    torque: Vector3::zeros(),
                },
            };
            let state = RobotState::new(&q, &qd).with_wrench(f_e);
            let out = ctl
                .update(&model, &mut data, &state, &reference, 1e-3)
                .unwrap();
            assert_eq!(out.damping, 0.0);
            // The plant: M q̈ + C q̇ + g = τ − Jᵀ f_e.
            let jt_fe: Vec<f64> = (0..nv)
                .map(|c| j.column(c).dot(&f_e.to_vector6()))
                .collect();
            let tau: Vec<f64> = (0..nv).map(|i| out.torque.total[i] - jt_fe[i]).collect();
            let qdd = forward_dynamics(&model, &mut data, &q, &qd, &tau)
                .unwrap()
                .to_vec();
            let jdqd = frame_jacobian_dot_times_v(
                &model,
                &mut data,
                &q,
                &qd,
                ee,
                ReferenceFrame::WorldAligned,
            )
            .unwrap();
            let acc = &jd * nalgebra::DVector::from_column_slice(&qdd);
            for k in 0..6 {
                let a = acc[k] + jdqd[k];
                assert!(
                    (a - out.task_acceleration[k]).abs() < 1e-7 * (1.0 + a.abs()),
                    "nv={nv} row {k}: {a} vs {}",
                    out.task_acceleration[k]
                );
            }
            checked += 1;
        }
        assert!(checked >= 5);
    }
}

#[test]
fn nullspace_torque_causes_no_task_acceleration() {
    let model = random_model(51, 7);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let mut posture = NullspacePosture::new(&model, ee, &[20.0; 7], &[2.0; 7]).unwrap();
    let q_n = JointReference::position(&[0.0; 7]).unwrap();
    let mut r = SplitMix64::new(5);
    for _ in 0..10 {
        let q = random_q(&mut r, 7, 2.0);
        let qd = random_q(&mut r, 7, 1.0);
        let out = posture
            .update(&model, &mut data, &RobotState::new(&q, &qd), &q_n, 1e-3)
            .unwrap();
        // J M⁻¹ τ = 0: solve M y = τ and project.
        let m = crba(&model, &mut data, &q).unwrap().into_owned();
        let y = m
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_column_slice(
                &out.torque.total.as_slice()[..7],
            ));
        let mut j = Jacobian::zeros();
        frame_jacobian(
            &model,
            &mut data,
            &q,
            ee,
            ReferenceFrame::WorldAligned,
            &mut j,
        )
        .unwrap();
        let scale = out.raw.amax().max(1.0);
        for k in 0..6 {
            let a: f64 = (0..7).map(|c| j[(k, c)] * y[c]).sum();
            assert!(a.abs() < 1e-6 * scale, "task acceleration {a}");
        }
        assert!(
            out.torque.total.amax() > 1e-3,
            "the projection does not kill everything"
        );
    }
}

fn beyhan() -> Model {
    let rows = [
        DhRow {
            alpha: 0.0,
            a: 0.0,
            d: 0.2,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: core::f64::consts::FRAC_PI_2,
            a: 0.0,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: 0.0,
            a: 0.3,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Revolute,
        },
        DhRow {
            alpha: 0.0,
            a: 0.3,
            d: 0.0,
            theta: 0.0,
            joint: DhJoint::Fixed,
        },
    ];
    let i = Inertia::new(0.3, Vector3::new(0.1, 0.0, 0.0), Matrix3::identity() * 1e-3).unwrap();
    Model::from_modified_dh("beyhan", &rows, &[i, i, i]).unwrap()
}

#[test]
fn three_dof_ik_round_trips_both_elbows() {
    let model = beyhan();
    let mut data = Data::new(&model);
    let mut r = SplitMix64::new(6);
    for _ in 0..50 {
        let p = Vector3::new(r.range(0.1, 0.45), r.range(-0.3, 0.3), r.range(0.0, 0.6));
        for elbow in [Elbow::Up, Elbow::Down] {
            let q = ik_3dof(0.2, 0.3, 0.3, &p, elbow).unwrap();
            let x = frame_placement(&model, &mut data, &q, model.ee_frame()).unwrap();
            assert!((x.translation.vector - p).norm() < 1e-12, "{elbow:?}");
        }
        // The pairing printed in S2 (θ₂ = φ₂ − φ₁ with θ₃ = φ₃ − π) misses the target.
        let up = ik_3dof(0.2, 0.3, 0.3, &p, Elbow::Up).unwrap();
        let down = ik_3dof(0.2, 0.3, 0.3, &p, Elbow::Down).unwrap();
        let printed = [down[0], down[1], up[2]];
        let x = frame_placement(&model, &mut data, &printed, model.ee_frame()).unwrap();
        assert!((x.translation.vector - p).norm() > 1e-3);
    }
    // Elbow up puts joint 3 above the shoulder–tip line.
    let q = ik_3dof(0.2, 0.3, 0.3, &Vector3::new(0.34, 0.0, 0.44), Elbow::Up).unwrap();
    assert!(0.3 * q[1].sin() > 0.24 * 0.3 / 0.416, "elbow height");
    assert!(ik_3dof(0.2, 0.3, 0.3, &Vector3::new(0.7, 0.0, 0.2), Elbow::Up).is_err());
    assert!(ik_3dof(0.2, 0.3, 0.3, &Vector3::new(0.0, 0.0, 0.5), Elbow::Up).is_err());
}

#[test]
fn dls_ik_finds_reachable_poses_and_reports_unreachable_ones() {
    let model = random_chain(61, 6);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let mut r = SplitMix64::new(7);
    let solver = DlsIk {
        max_iterations: 500,
        tolerance: 1e-10,
        ..DlsIk::default()
    };
    let mut solved = 0;
    for _ in 0..10 {
        let q_true = random_q(&mut r, 6, 1.0);
        let target = frame_placement(&model, &mut data, &q_true, ee).unwrap();
        let q0: Vec<f64> = q_true.iter().map(|x| x + r.range(-0.2, 0.2)).collect();
        if let Ok(sol) = solver.solve(&model, &mut data, ee, &target, &q0) {
            let x = frame_placement(&model, &mut data, &sol.q.as_slice()[..6], ee).unwrap();
            assert!((x.translation.vector - target.translation.vector).norm() < 1e-9);
            solved += 1;
        }
    }
    assert!(solved >= 8, "{solved}/10");
    let far = Isometry3::translation(50.0, 0.0, 0.0);
    assert!(matches!(
        solver.solve(&model, &mut data, ee, &far, &[0.0; 6]),
        Err(impedance_core::Error::Unreachable { .. })
    ));
    let _ = pose_from_parts(&exp_so3(&Vector3::zeros()), &Vector3::zeros());
}

#[test]
fn joint_damping_stability_limit() {
    // A single pendulum link with inertia J about its axis: D dt < 2 J is the limit.
    use impedance_core::model::{JointKind, ModelBuilder};
    let mut b = ModelBuilder::new("wrist");
    let j = b
        .add_joint(
            "j",
            None,
            JointKind::Revolute,
            Vector3::z(),
            Isometry3::identity(),
        )
        .unwrap();
    b.set_inertia(
        j,
        Inertia::new(
            0.1,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1e-3, 1e-3, 2.3e-4)),
        )
        .unwrap(),
    )
    .unwrap();
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let gains = |d: f64| CartesianImpedanceGains::new(spring(), &[d]).unwrap();
    let ok = CartesianImpedance::new(&model, model.ee_frame(), gains(0.4)).unwrap();
    assert!(
        ok.check_joint_damping(&model, &mut data, &[0.0], 1e-3)
            .unwrap()
            > 0.0
    );
    let bad = CartesianImpedance::new(&model, model.ee_frame(), gains(0.5)).unwrap();
    // λ = D/J = 0.5/2.3e-4 = 2174 s⁻¹, λ dt = 2.17 > 2.
    assert!(matches!(
        bad.check_joint_damping(&model, &mut data, &[0.0], 1e-3),
        Err(impedance_core::Error::UnstableGains { .. })
    ));
    assert!(CartesianImpedance::new_checked(
        &model,
        &mut data,
        model.ee_frame(),
        gains(0.5),
        &[0.0],
        1e-3
    )
    .is_err());
    assert!(CartesianImpedance::new_checked(
        &model,
        &mut data,
        model.ee_frame(),
        gains(0.4),
        &[0.0],
        1e-3
    )
    .is_ok());
    // A stiff Hogan impedance with little inertia is unstable at 1 kHz: k dt²/m = 5 > 4.
    let stiff = HoganGains::new(
        Vector6::repeat(0.1),
        Vector6::repeat(1.0),
        Vector6::repeat(5e5),
    )
    .unwrap();
    assert!(matches!(
        HoganImpedance::new_checked(&model, model.ee_frame(), stiff, 1e-3),
        Err(impedance_core::Error::UnstableGains { .. })
    ));
    // Armature raises the limit.
    let model2 = model.with_armature(&[1e-3]).unwrap();
    let mut data2 = Data::new(&model2);
    let bad2 = CartesianImpedance::new(&model2, model2.ee_frame(), gains(0.5)).unwrap();
    assert!(bad2
        .check_joint_damping(&model2, &mut data2, &[0.0], 1e-3)
        .is_ok());
}

/// S4's outer law at a lower rate than its inner impedance: a held step (`ForceReference::held()`) pulls the tip to the
/// set-point of the last `update` with exactly the inner Cartesian impedance (same gains), and
/// leaves the adaptation (`G_pf`, the force filter) untouched.
#[test]
fn s4_held_steps_run_the_inner_impedance_only() {
    use impedance_core::control::AdaptiveForceTracking;
    let model = random_model(61, 6);
    let ee = model.ee_frame();
    let mut data = Data::new(&model);
    let p = common::adaptive_params();
    let mut r = SplitMix64::new(7);
    let (q1, qd1) = (random_q(&mut r, 6, 1.0), random_q(&mut r, 6, 0.5));
    let (q2, qd2) = (random_q(&mut r, 6, 1.0), random_q(&mut r, 6, 0.5));
    let w = Wrench {
        force: Vector3::new(-3.0, 0.4, 0.1),
        torque: Vector3::zeros(),
    };
    let f_d = Vector3::new(-15.0, 0.0, 0.0);
    let dt = 1e-3;

    let mut a = AdaptiveForceTracking::new(&model, ee, p).unwrap();
    // Before any update the held set-point is the current pose.
    a.update(
        &model,
        &mut data,
        &RobotState::new(&q1, &[0.0; 6]),
        &ForceReference::held(),
        dt,
    )
    .unwrap();
    let first = a
        .update(
            &model,
            &mut data,
            &RobotState::new(&q1, &qd1).with_wrench(w),
            &f_d.into(),
            dt,
        )
        .unwrap();
    let mut b = a.clone();
    // Same state, same set-point: the held step (the inner law's own Jacobian) is the update's
    // inner step (the Jacobian the outer law computed for ẋ).
    let same = a
        .clone()
        .update(
            &model,
            &mut data,
            &RobotState::new(&q1, &qd1),
            &ForceReference::held(),
            dt,
        )
        .unwrap();
    for (h, e) in same.torque().tau().iter().zip(first.torque().tau()) {
        assert!((h - e).abs() < 1e-12 * (1.0 + e.abs()), "{h} vs {e}");
    }
    let held = a
        .update(
            &model,
            &mut data,
            &RobotState::new(&q2, &qd2).with_wrench(w),
            &ForceReference::held(),
            dt,
        )
        .unwrap();
    assert_eq!(
        held.terms, first.terms,
        "held steps report the last update's terms"
    );

    // The reference: the same Cartesian impedance, built here from the parameters, towards the
    // pose S4's set-point defines (hold rotation; x from eq. 6, y and z held).
    let hold = frame_placement(&model, &mut data, &q1, ee).unwrap();
    let mut target = hold.translation.vector;
    target.x = first.terms.setpoint.x;
    let d = |i: usize| 2.0 * p.damping_ratio * (p.stiffness[i] * p.mass[i]).sqrt();
    let mut dc = impedance_core::Matrix6::zeros();
    for i in 0..3 {
        dc[(i, i)] = d(i);
        dc[(i + 3, i + 3)] = p.rotational_damping[i];
    }
    let spring = SpatialSpring::diagonal(p.stiffness, p.rotational_stiffness).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &[p.joint_damping; 6])
        .unwrap()
        .with_cartesian_damping(dc)
        .unwrap();
    let mut reference = CartesianImpedance::new(&model, ee, gains).unwrap();
    let goal = Isometry3::from_parts(Translation3::from(target), hold.rotation);
    let want = reference
        .update(
            &model,
            &mut data,
            &RobotState::new(&q2, &qd2),
            &PoseReference::from(goal),
            dt,
        )
        .unwrap();
    for (h, e) in held.torque().tau().iter().zip(want.torque.tau()) {
        assert!((h - e).abs() < 1e-9 * (1.0 + e.abs()), "{h} vs {e}");
    }

    // The next update adapts as if the held steps had not happened.
    let s3 = RobotState::new(&q2, &qd2).with_wrench(w);
    let next_a = a.update(&model, &mut data, &s3, &f_d.into(), dt).unwrap();
    let next_b = b.update(&model, &mut data, &s3, &f_d.into(), dt).unwrap();
    assert_eq!(next_a.terms, next_b.terms);
    assert!(
        next_a.terms.g_pf.x > first.terms.g_pf.x,
        "|f| < |f_d|: G_pf grows on update"
    );
}
