//! S0's task dynamics: the feed-forward of a streamed reference and the operational-space mode.
//!
//! * The closed forms, checked through the core's own forward dynamics (an independent path:
//!   RNEA for `c + g`, CRBA and Cholesky for `M`): with the feed-forward and no spring error the
//!   tip accelerates exactly as the reference (`J q̈ + J̇ q̇ = a_D`); in the operational-space
//!   mode it accelerates as `a_D + M_d⁻¹ (W_K + W_D)`, whatever `Λ(q)`.
//! * Simulated on the Gen3 (forward dynamics, semi-implicit Euler): a step on x moves y, z and
//!   the orientation far less in the operational-space mode than under the same spring and
//!   damper without it; a streamed circle is tracked far closer with the feed-forward.
#![cfg(all(feature = "params", feature = "urdf"))]

use impedance_core::control::params::{self, Described, Gain, TaskMode};
use impedance_core::control::{CartesianImpedance, ControlLaw, PoseReference, RobotState};
use impedance_core::spatial::Twist;
use impedance_core::{
    forward_dynamics, frame_jacobian_dot_times_v, frame_placement, Data, Error, Model,
    ReferenceFrame, Vector6,
};
use nalgebra::{Isometry3, Vector3};

const URDF: &str = include_str!("../../urdf/kinova_gen3.urdf");
const Q: [f64; 7] = [0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2];
const QD: [f64; 7] = [0.3, -0.2, 0.4, 0.1, -0.5, 0.2, 0.3];
const DT: f64 = 1e-3;

fn gen3() -> Model {
    Model::from_urdf_str(URDF, None).unwrap()
}

/// S0 on the Gen3 with `k_t`, `k_o`, a Cartesian damping `d_t`, `d_o`, no joint damping, no
/// effort bound, and the given task dynamics.
fn s0(
    model: &Model,
    k: (f64, f64),
    d: (f64, f64),
    task: (TaskMode, bool, f64),
) -> CartesianImpedance {
    let mut p = params::Cartesian::new(k.0, k.1);
    p.cartesian_damping = Some(Gain::Vector(vec![d.0, d.0, d.0, d.1, d.1, d.1]));
    p.mode = task.0;
    p.feedforward = task.1;
    p.task_regularization = task.2;
    if task.0 == TaskMode::Osc {
        p.osc_mass = Some(Gain::Vector(vec![2.0, 3.0, 4.0, 0.05, 0.06, 0.07]));
    }
    p.limits = Some(params::Limits {
        effort: Some(Gain::Scalar(f64::INFINITY)),
        ..params::Limits::default()
    });
    CartesianImpedance::from_params(model, &p).unwrap()
}

/// `(ẍ of the tip, the tip pose, its twist)` under torque `tau` at `q`, `qd`: `J q̈ + J̇ q̇`
/// with `q̈` from the forward dynamics.
fn tip_acceleration(model: &Model, q: &[f64], qd: &[f64], tau: &[f64]) -> Vector6 {
    let mut data = Data::new(model);
    let qdd = forward_dynamics(model, &mut data, q, qd, tau)
        .unwrap()
        .to_vec();
    let j = crate::common::ee_jacobian(model, q);
    let frame = model.ee_frame();
    let jdqd =
        frame_jacobian_dot_times_v(model, &mut data, q, qd, frame, ReferenceFrame::WorldAligned)
            .unwrap();
    let mut a = jdqd;
    for (c, qdd_c) in qdd.iter().enumerate() {
        a += j.column(c) * *qdd_c;
    }
    a
}

fn tip_twist(model: &Model, q: &[f64], qd: &[f64]) -> Twist {
    let j = crate::common::ee_jacobian(model, q);
    let mut v = Vector6::zeros();
    for (c, qd_c) in qd.iter().enumerate() {
        v += j.column(c) * *qd_c;
    }
    Twist {
        linear: Vector3::new(v[0], v[1], v[2]),
        angular: Vector3::new(v[3], v[4], v[5]),
    }
}

fn accel() -> Twist {
    Twist {
        linear: Vector3::new(0.7, -1.1, 0.4),
        angular: Vector3::new(-2.0, 1.5, 0.8),
    }
}

#[test]
fn with_the_feedforward_the_tip_accelerates_as_the_reference() {
    let model = gen3();
    let mut data = Data::new(&model);
    let x = frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    // On the reference and moving with it: spring and damper silent, only the feed-forward.
    let r = PoseReference::new(x, tip_twist(&model, &Q, &QD), accel());
    let mut law = s0(
        &model,
        (500.0, 30.0),
        (40.0, 2.0),
        (TaskMode::Impedance, true, 0.0),
    );
    let out = law
        .update(&model, &mut data, &RobotState::new(&Q, &QD), &r, DT)
        .unwrap();
    let a = tip_acceleration(&model, &Q, &QD, out.torque.tau());
    let err = (a - accel().to_vector6()).norm();
    assert!(
        err < 1e-8 * accel().to_vector6().norm(),
        "ẍ − a_D = {err:e}"
    );
    // Without the feed-forward the same step leaves the tip to gravity-free drift: not a_D.
    let mut plain = s0(
        &model,
        (500.0, 30.0),
        (40.0, 2.0),
        (TaskMode::Impedance, false, 1e-3),
    );
    let out = plain
        .update(&model, &mut data, &RobotState::new(&Q, &QD), &r, DT)
        .unwrap();
    let a = tip_acceleration(&model, &Q, &QD, out.torque.tau());
    assert!(
        (a - accel().to_vector6()).norm() > 0.5,
        "plain S0 does not follow a_D"
    );
}

#[test]
fn in_the_osc_mode_every_axis_obeys_its_own_apparent_mass() {
    let model = gen3();
    let mut data = Data::new(&model);
    let x = frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    let mut pose = x;
    pose.translation.vector += Vector3::new(0.02, -0.01, 0.015);
    pose.rotation =
        nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(0.05, -0.03, 0.02)) * pose.rotation;
    let r = PoseReference::new(pose, Twist::default(), accel());
    let mut law = s0(
        &model,
        (500.0, 30.0),
        (40.0, 2.0),
        (TaskMode::Osc, true, 0.0),
    );
    let out = law
        .update(&model, &mut data, &RobotState::new(&Q, &QD), &r, DT)
        .unwrap();
    let a = tip_acceleration(&model, &Q, &QD, out.torque.tau());
    // The commanded wrench W_K + W_D (world axes, at the tip), divided by M_d per axis.
    let w = out.wrench_world.to_vector6();
    let m = Vector6::new(2.0, 3.0, 4.0, 0.05, 0.06, 0.07);
    // a_D is D's; the tip point, r = p_T − p_D from D's origin, follows it with α × r (the
    // reference does not turn: no centripetal term).
    let r = x.translation.vector - pose.translation.vector;
    let alpha = accel().angular;
    let mut expected = accel().to_vector6() + w.component_div(&m);
    let shift = alpha.cross(&r);
    for i in 0..3 {
        expected[i] += shift[i];
    }
    let err = (a - expected).norm();
    assert!(
        err < 1e-8 * expected.norm(),
        "ẍ − (a_D + M_d⁻¹ W) = {err:e}"
    );
}

/// The plant: the core's forward dynamics, semi-implicit Euler in 10 substeps per period.
fn simulate(
    model: &Model,
    law: &mut CartesianImpedance,
    reference: impl Fn(f64) -> PoseReference,
    q0: &[f64],
    seconds: f64,
    mut watch: impl FnMut(f64, &Isometry3<f64>, &PoseReference),
) {
    let (mut q, mut qd) = (q0.to_vec(), vec![0.0; q0.len()]);
    let mut data = Data::new(model);
    let steps = (seconds / DT).round() as usize;
    for k in 0..steps {
        let t = k as f64 * DT;
        let r = reference(t);
        let tau = law
            .update(model, &mut data, &RobotState::new(&q, &qd), &r, DT)
            .unwrap()
            .torque
            .tau()
            .to_vec();
        let h = DT / 10.0;
        for _ in 0..10 {
            let qdd = forward_dynamics(model, &mut data, &q, &qd, &tau)
                .unwrap()
                .to_vec();
            for i in 0..q.len() {
                qd[i] += qdd[i] * h;
                q[i] += qd[i] * h;
            }
        }
        let x = frame_placement(model, &mut data, &q, model.ee_frame()).unwrap();
        watch(t + DT, &x, &r);
    }
}

/// `(largest motion off the x axis [m], largest rotation [rad], x after 1 s [m])` for a 1 cm
/// step of the target along x.
fn step_response(model: &Model, mode: TaskMode) -> (f64, f64, f64) {
    // Critically damped for 2 kg / 0.05 kg·m² at 400 N/m, 20 N·m/rad.
    let osc = mode == TaskMode::Osc;
    let eps = if osc { 1e-6 } else { 1e-3 };
    let mut law = s0(model, (400.0, 20.0), (56.6, 2.0), (mode, osc, eps));
    let x0 = frame_placement(model, &mut Data::new(model), &Q, model.ee_frame()).unwrap();
    let mut goal = x0;
    goal.translation.vector.x += 0.01;
    let (mut off_axis, mut rotation, mut x_end) = (0.0_f64, 0.0_f64, 0.0);
    simulate(
        model,
        &mut law,
        |_| PoseReference::from(goal),
        &Q,
        1.0,
        |_, x, _| {
            let d = x.translation.vector - x0.translation.vector;
            off_axis = off_axis.max(d.y.hypot(d.z));
            rotation = rotation.max(x.rotation.angle_to(&x0.rotation));
            x_end = d.x;
        },
    );
    (off_axis, rotation, x_end)
}

#[test]
fn the_osc_mode_decouples_a_step_on_one_axis() {
    let model = gen3();
    let (off_i, rot_i, x_i) = step_response(&model, TaskMode::Impedance);
    let (off_o, rot_o, x_o) = step_response(&model, TaskMode::Osc);
    eprintln!(
        "1 cm step on x: impedance off-axis {:.3} mm, rotation {:.3} mrad, x(1 s) {:.3} mm; \
         osc {:.4} mm, {:.4} mrad, {:.3} mm",
        off_i * 1e3,
        rot_i * 1e3,
        x_i * 1e3,
        off_o * 1e3,
        rot_o * 1e3,
        x_o * 1e3
    );
    // Both reach the step; the operational-space mode keeps the other axes within 1 % of it
    // (the regularisation and the 10-substep integration), ten times less than without it.
    assert!((x_o - 0.01).abs() < 2e-4 && (x_i - 0.01).abs() < 2e-3);
    assert!(off_o < 1e-4, "osc moves off the axis by {off_o:e} m");
    assert!(
        off_o < 0.1 * off_i,
        "osc {off_o:e} m against impedance {off_i:e} m"
    );
    assert!(
        rot_o < 0.1 * rot_i,
        "osc {rot_o:e} rad against impedance {rot_i:e} rad"
    );
}

#[test]
fn the_feedforward_tracks_a_streamed_circle_closer() {
    let model = gen3();
    let x0 = frame_placement(&model, &mut Data::new(&model), &Q, model.ee_frame()).unwrap();
    // A 4 cm circle at 1 Hz in the y-z plane, entered on its tangent speed from the start pose.
    let (radius, omega) = (0.04, std::f64::consts::TAU);
    let circle = move |t: f64| {
        let (s, c) = (omega * t).sin_cos();
        let mut pose = x0;
        pose.translation.vector += Vector3::new(0.0, radius * s, radius * (c - 1.0));
        let twist = Twist {
            linear: Vector3::new(0.0, radius * omega * c, -radius * omega * s),
            angular: Vector3::zeros(),
        };
        let acceleration = Twist {
            linear: Vector3::new(
                0.0,
                -radius * omega * omega * s,
                -radius * omega * omega * c,
            ),
            angular: Vector3::zeros(),
        };
        PoseReference::new(pose, twist, acceleration)
    };
    let worst = |feedforward: bool| {
        let mut law = s0(
            &model,
            (400.0, 20.0),
            (56.6, 2.0),
            (TaskMode::Impedance, feedforward, 1e-3),
        );
        let mut e = 0.0_f64;
        simulate(&model, &mut law, circle, &Q, 3.0, |t, x, _| {
            if t > 1.0 {
                let r = circle(t);
                e = e.max((x.translation.vector - r.pose.translation.vector).norm());
            }
        });
        e
    };
    let (plain, ff) = (worst(false), worst(true));
    eprintln!(
        "circle: worst tracking error {:.3} mm plain, {:.3} mm with feed-forward",
        plain * 1e3,
        ff * 1e3
    );
    assert!(
        ff < 0.1 * plain,
        "feed-forward {ff:e} m against {plain:e} m"
    );
}

#[test]
fn the_task_parameters_are_checked_and_described() {
    let model = gen3();
    let mut p = params::Cartesian::new(300.0, 20.0);
    p.mode = TaskMode::Osc;
    let refused =
        |p: &params::Cartesian, what: &str| match CartesianImpedance::from_params(&model, p) {
            Err(Error::InvalidParameter { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        };
    refused(&p, "osc_mass");
    p.osc_mass = Some(Gain::Scalar(2.0));
    refused(&p, "feedforward");
    p.feedforward = true;
    p.osc_mass = Some(Gain::Scalar(-1.0));
    refused(&p, "osc_mass");
    p.osc_mass = Some(Gain::Scalar(2.0));
    p.task_regularization = -1e-3;
    refused(&p, "regularization");
    p.task_regularization = 1e-4;
    let law = CartesianImpedance::from_params(&model, &p).unwrap();
    let back = law.params();
    assert_eq!(
        (back.mode, back.feedforward, back.task_regularization),
        (TaskMode::Osc, true, 1e-4)
    );
    assert_eq!(back.osc_mass, Some(Gain::Vector(vec![2.0; 6])));
    let mut q = params::Cartesian::new(300.0, 20.0);
    q.osc_mass = Some(Gain::Scalar(2.0));
    refused(&q, "osc_mass");
    q.osc_mass = None;
    q.task_regularization = 1e-2;
    refused(&q, "task_regularization");
    // A reference acceleration that is not finite takes the NaN path like any other input.
    let mut law =
        CartesianImpedance::from_params(&model, &params::Cartesian::new(300.0, 20.0)).unwrap();
    let mut data = Data::new(&model);
    let x = frame_placement(&model, &mut data, &Q, model.ee_frame()).unwrap();
    let mut bad = accel();
    bad.linear.x = f64::NAN;
    let out = law
        .update(
            &model,
            &mut data,
            &RobotState::new(&Q, &QD),
            &PoseReference::new(x, Twist::default(), bad),
            DT,
        )
        .unwrap();
    assert!(out.torque.flags.non_finite_input);
}

/// The manipulability gradient's component along the self-motion at `q` (the unit null
/// vector of the 6 × 7 Jacobian: the smallest eigenvector of `Jᵀ J`).
fn self_motion_slope(model: &Model, q: &[f64]) -> f64 {
    let mut data = Data::new(model);
    let (_, g) = impedance_core::manipulability(model, &mut data, q, model.ee_frame()).unwrap();
    let j = crate::common::ee_jacobian(model, q);
    let jd = nalgebra::DMatrix::from_fn(6, 7, |r, c| j[(r, c)]);
    let eig = (jd.transpose() * &jd).symmetric_eigen();
    let smallest = eig.eigenvalues.imin();
    let n = eig.eigenvectors.column(smallest);
    (0..7).map(|i| g[i] * n[i]).sum::<f64>().abs()
}

/// `(w at the start, w after 3 s, the tip's largest excursion [m], q after 3 s)` of S0
/// holding its start pose with a null-space posture of no stiffness (damping 1 N·m·s/rad) and
/// the manipulability task of gain `k_m`.
fn manipulability_run(k_m: f64) -> (f64, f64, f64, Vec<f64>) {
    let model = gen3();
    let q0 = Q;
    let mut p = params::Cartesian::new(400.0, 20.0);
    p.cartesian_damping = Some(Gain::Vector(vec![56.6, 56.6, 56.6, 2.0, 2.0, 2.0]));
    p.posture = Some(q0.to_vec());
    p.posture_stiffness = Some(Gain::Scalar(0.0));
    p.posture_damping = Some(Gain::Scalar(1.0));
    p.manipulability_gain = k_m;
    let mut law = CartesianImpedance::from_params(&model, &p).unwrap();
    let mut data = Data::new(&model);
    let x0 = frame_placement(&model, &mut data, &q0, model.ee_frame()).unwrap();
    let w = |q: &[f64]| {
        impedance_core::manipulability(&model, &mut Data::new(&model), q, model.ee_frame())
            .unwrap()
            .0
    };
    let w0 = w(&q0);
    let mut excursion = 0.0_f64;
    let mut q_end = q0.to_vec();
    let (mut q, mut qd) = (q0.to_vec(), vec![0.0; 7]);
    for _ in 0..3000 {
        let tau = law
            .update(
                &model,
                &mut data,
                &RobotState::new(&q, &qd),
                &PoseReference::from(x0),
                DT,
            )
            .unwrap()
            .torque
            .tau()
            .to_vec();
        for _ in 0..10 {
            let qdd = forward_dynamics(&model, &mut data, &q, &qd, &tau)
                .unwrap()
                .to_vec();
            for i in 0..7 {
                qd[i] += qdd[i] * DT / 10.0;
                q[i] += qd[i] * DT / 10.0;
            }
        }
        let x = frame_placement(&model, &mut data, &q, model.ee_frame()).unwrap();
        excursion = excursion.max((x.translation.vector - x0.translation.vector).norm());
        q_end.copy_from_slice(&q);
    }
    (w0, w(&q_end), excursion, q_end)
}

#[test]
fn the_manipulability_task_climbs_away_from_the_singularity_in_the_null_space() {
    let model = gen3();
    let (w0, w_off, _, _) = manipulability_run(0.0);
    let (_, w_on, excursion, q_end) = manipulability_run(500.0);
    let (slope0, slope_end) = (
        self_motion_slope(&model, &Q),
        self_motion_slope(&model, &q_end),
    );
    eprintln!(
        "manipulability from {w0:.5}: {w_off:.5} without the task, {w_on:.5} with it; \
         tip excursion {:.4} mm; slope along the self-motion {slope0:.2e} → {slope_end:.2e}",
        excursion * 1e3
    );
    assert!(
        (w_off - w0).abs() < 0.005 * w0,
        "without the task w stays: {w0} → {w_off}"
    );
    // With it w climbs along the self-motion to where it no longer rises (the top of w on the
    // set of postures that hold the tip).
    assert!(w_on > 1.03 * w0, "the task raises w: {w0} → {w_on}");
    assert!(slope_end < 0.1 * slope0, "slope {slope0:e} → {slope_end:e}");
    // Projected into the null space, it leaves the tip where the spring holds it.
    assert!(excursion < 1e-3, "tip moved {excursion} m");
    let mut p = params::Cartesian::new(400.0, 20.0);
    p.manipulability_gain = 1.0;
    assert!(matches!(
        CartesianImpedance::from_params(&gen3(), &p),
        Err(Error::InvalidParameter {
            what: "manipulability_gain",
            ..
        })
    ));
}

/// At a singular configuration (the Gen3 stretched straight up: `J M⁻¹ Jᵀ` loses rank) the
/// regularised task inertia stays bounded by `1/ε`: the osc torque is finite and moderate,
/// and it shrinks towards the plain spring's as `ε` grows; with `ε = 0` the law refuses with
/// a typed error instead of an unbounded torque.
#[test]
fn near_a_singularity_the_regularised_task_inertia_keeps_the_torque_bounded() {
    let model = gen3();
    let q = [0.0; 7];
    let mut data = Data::new(&model);
    let x = frame_placement(&model, &mut data, &q, model.ee_frame()).unwrap();
    let mut pose = x;
    pose.translation.vector += Vector3::new(0.01, 0.01, -0.01);
    let r = PoseReference::new(pose, Twist::default(), accel());
    let mut torque = |eps: f64| {
        let mut law = s0(
            &model,
            (400.0, 20.0),
            (56.6, 2.0),
            (TaskMode::Osc, true, eps),
        );
        law.update(&model, &mut data, &RobotState::new(&q, &[0.0; 7]), &r, DT)
            .map(|o| o.torque.tau().iter().map(|t| t.abs()).fold(0.0, f64::max))
    };
    let (small, large) = (torque(1e-3).unwrap(), torque(1e-1).unwrap());
    eprintln!("stretched Gen3, osc: largest torque {small:.2} N·m at ε = 1e-3, {large:.2} at 1e-1");
    assert!(small.is_finite() && small < 1e3, "{small}");
    assert!(large < small);
    assert!(
        matches!(torque(0.0), Err(Error::Singular { .. })),
        "{:?}",
        torque(0.0)
    );
}
