//! Paper S3's pieces: the grasp decomposition, the external impedance reproducing eq. (23),
//! the internal impedance's steady state (eq. 25), CLIK convergence, and the four
//! configurations' pass-through when a filter is off, and the cell's stop as one.

use crate::common;

use common::{random_chain, random_model, random_q, random_unit};
use impedance_core::control::grasp::{
    decompose, end_effector_motion, grasp_inverse, grasp_matrix, null_space, null_space_inverse,
};
use impedance_core::control::{
    ArmSetup, Clik, ClikGains, CooperativeConfig, CooperativeImpedance, ExternalImpedance,
    ImpedanceParams, InternalImpedance, JointPidGains, RobotState, TrajectoryPoint,
};
use impedance_core::control::{ControlLaw, DualArm};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::{skew, Twist};
use impedance_core::{frame_placement, Data, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, SMatrix, Translation3, UnitQuaternion, Vector3};

fn v6(r: &mut SplitMix64, s: f64) -> Vector6 {
    Vector6::from_fn(|_, _| r.range(-s, s))
}

#[test]
fn grasp_decomposition_reconstructs_and_internal_part_is_in_the_null_space() {
    let mut r = SplitMix64::new(1);
    for _ in 0..100 {
        let r1 = random_unit(&mut r) * r.range(0.05, 0.5);
        let r2 = random_unit(&mut r) * r.range(0.05, 0.5);
        let (h1, h2) = (v6(&mut r, 20.0), v6(&mut r, 20.0));
        let w = grasp_matrix(&r1, &r2);
        let d = decompose(&r1, &r2, &h1, &h2);
        // W W† = I, W V = 0.
        assert!((w * grasp_inverse(&r1, &r2) - SMatrix::<f64, 6, 6>::identity()).amax() < 1e-12);
        assert!((w * null_space(&r1, &r2)).amax() < 1e-12);
        assert!(
            (null_space_inverse(&r1, &r2) * null_space(&r1, &r2)
                - SMatrix::<f64, 6, 6>::identity())
            .amax()
                < 1e-10
        );
        // h = h_E + h_I and W h_I = 0.
        for k in 0..2 {
            let h = if k == 0 { h1 } else { h2 };
            assert!((d.external_parts[k] + d.internal_parts[k] - h).amax() < 1e-12);
        }
        let mut hi = SMatrix::<f64, 12, 1>::zeros();
        hi.fixed_rows_mut::<6>(0).copy_from(&d.internal_parts[0]);
        hi.fixed_rows_mut::<6>(6).copy_from(&d.internal_parts[1]);
        assert!((w * hi).amax() < 1e-10);
        // h_I = V h_i.
        assert!((null_space(&r1, &r2) * d.internal - hi).amax() < 1e-10);
    }
}

#[test]
fn load_sharing_inverse_creates_no_internal_load_but_moore_penrose_does() {
    // Asymmetric sticks and a pure moment on the object.
    let (r1, r2) = (Vector3::new(0.0, 0.3, 0.05), Vector3::new(0.1, -0.2, 0.0));
    let h_e = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 2.0);
    let w = grasp_matrix(&r1, &r2);
    let mp = w.transpose() * (w * w.transpose()).try_inverse().unwrap();
    let vi = null_space_inverse(&r1, &r2);
    assert!((vi * grasp_inverse(&r1, &r2) * h_e).amax() < 1e-12);
    assert!(
        (vi * mp * h_e).amax() > 1e-2,
        "Moore–Penrose squeezes: {}",
        (vi * mp * h_e).amax()
    );
    // Each arm's share is a wrench through the object point: its moment there vanishes
    // apart from half the external moment.
    let share = grasp_inverse(&r1, &r2) * Vector6::new(4.0, -2.0, 1.0, 0.0, 0.0, 0.0);
    for (k, rk) in [r1, r2].iter().enumerate() {
        let f = share.fixed_rows::<3>(6 * k).into_owned();
        let m = share.fixed_rows::<3>(6 * k + 3).into_owned();
        assert!((skew(rk) * f + m).amax() < 1e-12);
    }
}

fn params(mass: Vector6, damping: Vector6, stiffness: Vector6) -> ImpedanceParams {
    ImpedanceParams {
        mass,
        damping,
        stiffness,
    }
}

fn point(pose: Isometry3<f64>, v: Vector6, a: Vector6) -> TrajectoryPoint {
    let t = |x: &Vector6| Twist {
        linear: x.fixed_rows::<3>(0).into(),
        angular: x.fixed_rows::<3>(3).into(),
    };
    TrajectoryPoint {
        pose,
        twist: t(&v),
        acceleration: t(&a),
    }
}

/// With perfect tracking (object = reference) and the object's dynamics (eq. 2), the external
/// filter must produce the object acceleration of eq. (23): A M_e Δv̇ + D_e Δv + h_Δ = h_env
/// (with the damping term taken at the end of the step).
#[test]
fn external_impedance_reproduces_eq23() {
    let (m, j) = (
        1.3792,
        Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123)),
    );
    let g0 = Vector3::new(0.0, 0.0, -9.81);
    let (ap, ao) = (1.5, 1.5);
    let p = params(
        Vector6::zeros(),
        Vector6::new(1300.0, 1300.0, 1500.0, 10.0, 10.0, 10.0),
        Vector6::new(650.0, 650.0, 800.0, 1.5, 1.5, 10.0),
    );
    let mut r = SplitMix64::new(2);
    for _ in 0..20 {
        let mut f = ExternalImpedance::new(m, j, ap, ao, p, g0).unwrap();
        let x_r = Isometry3::from_parts(
            Translation3::new(0.5, 0.0, 0.3),
            UnitQuaternion::from_scaled_axis(random_unit(&mut r) * 0.3),
        );
        let v_r = v6(&mut r, 0.2); // body twist of Σ_r
        let rr = x_r.rotation;
        let world = |x: &Vector6| {
            let (l, a) = (
                rr * Vector3::new(x[0], x[1], x[2]),
                rr * Vector3::new(x[3], x[4], x[5]),
            );
            Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
        };
        f.reset_to(&point(x_r, world(&v_r), Vector6::zeros()));
        let x_d = x_r
            * Isometry3::from_parts(
                Translation3::new(0.01, -0.02, 0.005),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.02, 0.0, -0.03)),
            );
        let (v_d, a_d) = (v6(&mut r, 0.2), v6(&mut r, 0.5)); // body axes of Σ_r
        let desired = point(x_d, world(&v_d), world(&a_d));
        let h_env = v6(&mut r, 10.0); // body axes
                                      // Expected v̇ from (23), body axes.
        let spring = impedance_core::spring::GeometricSpring::diagonal(
            p.stiffness.fixed_rows::<3>(0).into(),
            p.stiffness.fixed_rows::<3>(3).into(),
        )
        .unwrap();
        let hd = spring.wrench(&x_r, &x_d);
        let h_delta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0) + {
            let (f_, m_) = (rr.inverse() * hd.force, rr.inverse() * hd.torque);
            Vector6::new(f_.x, f_.y, f_.z, m_.x, m_.y, m_.z)
        };
        // Eq. (23) integrated implicitly in the damping, as the filter does:
        // (A M_e + D_e dt) Δv̇ = h_env − D_e Δv − h_Δ.
        let dt = 1e-3;
        let am_inv = |x: &Vector6| {
            let jd = j * ao
                + Matrix3::from_diagonal(&Vector3::new(p.damping[3], p.damping[4], p.damping[5]))
                    * dt;
            let w = jd.try_inverse().unwrap() * Vector3::new(x[3], x[4], x[5]);
            let l = |i: usize| x[i] / (ap * m + p.damping[i] * dt);
            Vector6::new(l(0), l(1), l(2), w.x, w.y, w.z)
        };
        let dv = v_d - v_r;
        let vdot = a_d - am_inv(&(h_env - p.damping.component_mul(&dv) - h_delta));
        // Object dynamics (eq. 2): h_e = M v̇ + C v + g + h_env (body axes).
        let (vl, w) = (
            Vector3::new(v_r[0], v_r[1], v_r[2]),
            Vector3::new(v_r[3], v_r[4], v_r[5]),
        );
        let lin =
            (Vector3::new(vdot[0], vdot[1], vdot[2]) + w.cross(&vl)) * m - rr.inverse() * g0 * m;
        let ang = j * Vector3::new(vdot[3], vdot[4], vdot[5]) + w.cross(&(j * w));
        let h_e_body = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z) + h_env;
        let out = f.update(&desired, &world(&h_e_body), dt).unwrap();
        let expect = world(&vdot);
        let got = out.acceleration.to_vector6();
        assert!(
            (got - expect).amax() < 1e-9 * (1.0 + expect.amax()),
            "{got} vs {expect}"
        );
    }
    assert!(
        ExternalImpedance::new(m, j, 0.9, 1.5, p, g0).is_err(),
        "α < 1 is rejected"
    );
}

#[test]
fn internal_impedance_settles_where_the_spring_carries_the_squeeze() {
    // Eq. (25): at steady state h_Δ,I = h_I.
    // S3's translational values; a stiffer rotation than S3's (K_o = 2, D_o = 80: a 40 s time
    // constant) so the test settles in 60 s.
    let p = params(
        Vector6::new(2.0, 1.0, 2.0, 2.0, 2.0, 2.0),
        Vector6::new(1000.0, 1000.0, 1000.0, 20.0, 20.0, 20.0),
        Vector6::new(370.0, 500.0, 370.0, 20.0, 20.0, 20.0),
    );
    let mut f = InternalImpedance::new(p).unwrap();
    let x_d = Isometry3::from_parts(
        Translation3::new(0.4, 0.2, 0.5),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.2, 0.3)),
    );
    let desired = point(x_d, Vector6::zeros(), Vector6::zeros());
    let h_i = Vector6::new(8.0, -5.0, 3.0, 0.05, -0.02, 0.04);
    let mut out = desired;
    for _ in 0..60_000 {
        out = f.update(&desired, &h_i, 1e-3).unwrap();
    }
    let spring = impedance_core::spring::GeometricSpring::diagonal(
        p.stiffness.fixed_rows::<3>(0).into(),
        p.stiffness.fixed_rows::<3>(3).into(),
    )
    .unwrap();
    let w = spring.wrench(&out.pose, &x_d).to_vector6();
    assert!((w - h_i).amax() < 1e-6, "{w} vs {h_i}");
    // The reference backs off along the squeeze: pushing +x moves Σ_r towards −x.
    assert!(out.pose.translation.x < x_d.translation.x);
}

#[test]
fn clik_converges_to_a_reachable_pose() {
    let model = random_chain(71, 6);
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    let mut r = SplitMix64::new(8);
    let q0 = random_q(&mut r, 6, 1.0);
    let q1: Vec<f64> = q0.iter().map(|x| x + 0.1).collect();
    let target = frame_placement(&model, &mut data, &q1, ee).unwrap();
    let mut clik = Clik::new(&model, ee, ClikGains::paper()).unwrap();
    clik.reset_to(&q0, &[0.0; 6]).unwrap();
    let reference = point(target, Vector6::zeros(), Vector6::zeros());
    // S3's gains are strongly over-damped: s² + 192 s + 150 has a slow pole at −0.78 s⁻¹,
    // so allow 30 s (e^{−23}).
    let mut q = vec![];
    for _ in 0..30_000 {
        q = clik
            .update(&model, &mut data, &reference, 1e-3)
            .unwrap()
            .0
            .to_vec();
    }
    let x = frame_placement(&model, &mut data, &q, ee).unwrap();
    assert!((x.translation.vector - target.translation.vector).norm() < 1e-6);
    assert!(x.rotation.angle_to(&target.rotation) < 1e-6);
}

/// Two random 6-joint arms holding an object 0.4 m wide under the cooperative law (filters
/// off), with their models and grasps.
fn cell() -> ([Model; 2], CooperativeImpedance, [Isometry3<f64>; 2]) {
    let models = [random_model(81, 6), random_model(82, 6)];
    let grasp = [
        Isometry3::translation(0.0, 0.2, 0.0),
        Isometry3::translation(0.0, -0.2, 0.0),
    ];
    let setup = |k: usize| ArmSetup {
        base: Isometry3::translation(0.0, if k == 0 { 0.5 } else { -0.5 }, 0.0),
        frame: models[k].ee_frame(),
        grasp: grasp[k],
        pid: JointPidGains::new(&[100.0; 6], &[1.0; 6], &[5.0; 6]).unwrap(),
        clik: ClikGains::paper(),
        internal: params(
            Vector6::repeat(2.0),
            Vector6::repeat(100.0),
            Vector6::repeat(300.0),
        ),
    };
    let config = CooperativeConfig {
        object_mass: 1.3792,
        object_inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.0123)),
        alpha: [1.5, 1.5],
        external: params(
            Vector6::zeros(),
            Vector6::repeat(500.0),
            Vector6::repeat(600.0),
        ),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        external_on: false,
        internal_on: false,
    };
    let ctl =
        CooperativeImpedance::new([&models[0], &models[1]], [setup(0), setup(1)], config).unwrap();
    (models, ctl, grasp)
}

#[test]
fn disabled_filters_pass_the_trajectory_through() {
    let (models, mut ctl, grasp) = cell();
    let mut datas = [Data::new(&models[0]), Data::new(&models[1])];
    let reference = point(
        Isometry3::from_parts(
            Translation3::new(0.4, 0.0, 0.3),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.2, 0.0)),
        ),
        Vector6::new(0.01, 0.0, 0.02, 0.0, 0.1, 0.0),
        Vector6::zeros(),
    );
    let q = [vec![0.1; 6], vec![-0.1; 6]];
    let h = impedance_core::spatial::Wrench {
        force: Vector3::new(5.0, 3.0, -2.0),
        torque: Vector3::new(0.1, 0.0, 0.2),
    };
    let states = [
        RobotState::new(&q[0], &[0.0; 6]).with_wrench(h),
        RobotState::new(&q[1], &[0.0; 6]).with_wrench(h),
    ];
    let dual = DualArm {
        arms: [models[0].clone(), models[1].clone()],
    };
    let out = ctl
        .update(&dual, &mut datas, &states, &reference, 1e-3)
        .unwrap();
    assert_eq!(out.object_reference, reference);
    for (k, g) in grasp.iter().enumerate() {
        let (pose, twist, acc) = end_effector_motion(
            &reference.pose,
            &reference.twist,
            &reference.acceleration,
            g,
        );
        assert_eq!(
            out.arm_references[k],
            TrajectoryPoint {
                pose,
                twist,
                acceleration: acc
            }
        );
        assert!(out.torques[k].tau().iter().all(|t| t.is_finite()));
    }
    // Switched on, the filters change the references (the wrenches are not zero).
    ctl.set_impedances(true, true);
    let out = ctl
        .update(&dual, &mut datas, &states, &reference, 1e-3)
        .unwrap();
    assert_ne!(out.object_reference.acceleration, reference.acceleration);
}

#[test]
fn the_cell_stops_as_one_when_either_arms_reaction_fires() {
    use impedance_core::control::{Action, Condition, Reaction, Supervision};
    let stop_after = |t: f64| {
        Supervision::new()
            .with_reaction(
                6,
                Reaction {
                    condition: Condition::Elapsed { after: t },
                    action: Action::Stop,
                },
            )
            .unwrap()
    };
    let reference = point(
        Isometry3::translation(0.4, 0.0, 0.3),
        Vector6::zeros(),
        Vector6::zeros(),
    );
    let q = [vec![0.1; 6], vec![-0.1; 6]];
    let states = [
        RobotState::new(&q[0], &[0.0; 6]),
        RobotState::new(&q[1], &[0.0; 6]),
    ];
    // `first`'s reaction fires once 4.5 ms have passed (in period 5: the law's clock reads
    // 5 ms there), the other arm has a supervision without one (or none at all): the periods
    // each arm reports stopping from.
    let stopping_from = |first: usize, other_supervised: bool| {
        let (models, mut ctl, _) = cell();
        let dual = DualArm {
            arms: [models[0].clone(), models[1].clone()],
        };
        let mut sup = [None, None];
        sup[first] = Some(stop_after(0.0045));
        if other_supervised {
            sup[1 - first] = Some(Supervision::new());
        }
        ctl.set_supervision(sup);
        let mut datas = [Data::new(&models[0]), Data::new(&models[1])];
        let mut from = [None, None];
        for period in 0..10 {
            let out = ctl
                .update(&dual, &mut datas, &states, &reference, 1e-3)
                .unwrap();
            for (f, t) in from.iter_mut().zip(&out.torques) {
                if t.flags.stopping && f.is_none() {
                    *f = Some(period);
                }
            }
        }
        from
    };
    // Arm 1 reacts: arm 2 stops in the same period; arm 2 reacts: arm 1 one period later.
    assert_eq!(stopping_from(0, true), [Some(5), Some(5)]);
    assert_eq!(stopping_from(1, true), [Some(6), Some(5)]);
    // An arm without a supervision has no stop of its own to start.
    assert_eq!(stopping_from(0, false), [Some(5), None]);
    // stop() stops both, feed_reference() feeds both; without supervision stop() says so.
    let (_, mut ctl, _) = cell();
    assert!(!ctl.stop());
    ctl.set_supervision([Some(Supervision::new()), Some(Supervision::new())]);
    assert!(ctl.stop());
    assert!(ctl.supervision(0).unwrap().stopping() && ctl.supervision(1).unwrap().stopping());
}
