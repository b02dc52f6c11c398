//! The one safety path holds for every law: over ≥ 10,000 random cases per law (models, gains
//! from 10⁻³ to 10⁹, effort and rate limits, states up to 10³ rad/s, wrenches, references near
//! and far, occasional NaN/∞, friction compensation, joint-limit avoidance and a supervision
//! — observer, reactions, watchdog, stop — on half the laws each), every step either returns a
//! typed error or torques that are finite and within their effort limits.

use crate::common;

use common::random_model;
use impedance_core::control::{
    Action, Condition, ForceSource, ObserverSetup, Reaction, StopRamp, Supervision, TorqueSource,
    Watchdog, WatchdogAction,
};
use impedance_core::control::{
    AdaptiveForceParams, AdaptiveForceTracking, AdmittanceControl, AdmittanceFilter, ArmSetup,
    AxisMode, CartesianImpedance, CartesianImpedanceGains, ClikGains, ControlLaw,
    CooperativeConfig, CooperativeImpedance, DualArm, Elbow, ForceGains, ForceReference,
    FrictionCompensation, FrictionDirection, HoganGains, HoganImpedance, HoganReference,
    ImpedanceParams, JointLimitAvoidance, JointPid, JointPidGains, JointReference, LawOutput,
    LimitProfile, NullspacePosture, OneDofImpedance, PoseReference, RobotState, SafetyLimits,
    Selection, StiffnessFrame, TaskDynamics, ThreeDofIk, TrajectoryPoint,
};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::spring::SpatialSpring;
use impedance_core::{frame_placement, Data, Model, Vector6};
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

/// Cases per law.
const CASES: usize = 10_000;
/// Steps per case (so rate limits, integrators and filters carry memory).
const STEPS: usize = 2;

/// Log-uniform in `[10^lo, 10^hi]`.
fn log_uniform(r: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    10f64.powf(r.range(lo, hi))
}

/// A number that is usually moderate, sometimes huge, rarely NaN or ∞.
fn wild(r: &mut SplitMix64, scale: f64) -> f64 {
    match r.next_u64() % 100 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2..=6 => r.range(-1.0, 1.0) * 1e12,
        _ => r.range(-scale, scale),
    }
}

fn effort_limits(r: &mut SplitMix64, nv: usize) -> Vec<f64> {
    (0..nv)
        .map(|_| {
            if r.uniform() < 0.1 {
                f64::INFINITY
            } else {
                log_uniform(r, -2.0, 4.0)
            }
        })
        .collect()
}

/// Half the time, friction compensation with gains from 10⁻³ to 10⁴ N·m (and as much again
/// for the Stribeck peak), either direction rule.
fn friction(r: &mut SplitMix64, nv: usize) -> Option<FrictionCompensation> {
    if r.uniform() < 0.5 {
        return None;
    }
    let g =
        |r: &mut SplitMix64| -> Vec<f64> { (0..nv).map(|_| log_uniform(r, -3.0, 4.0)).collect() };
    let (fc, fv) = (g(r), g(r));
    let fs: Vec<f64> = fc.iter().map(|c| c * r.range(1.0, 2.0)).collect();
    let direction = if r.uniform() < 0.5 {
        FrictionDirection::Velocity
    } else {
        FrictionDirection::Commanded {
            torque_epsilon: log_uniform(r, -3.0, 1.0),
        }
    };
    let vs = g(r);
    let f = FrictionCompensation::new(&fc, &fv)
        .unwrap()
        .with_stiction(&fs, &vs)
        .unwrap()
        .with_direction(direction)
        .unwrap();
    Some(f)
}

/// Half the time, joint-limit avoidance with margins from 10⁻³ to 1 rad and gains from 10⁻³
/// to 10⁶, either profile.
fn avoidance(r: &mut SplitMix64, model: &Model) -> Option<JointLimitAvoidance> {
    if r.uniform() < 0.5 {
        return None;
    }
    let nv = model.nv();
    let g = |r: &mut SplitMix64, lo, hi| -> Vec<f64> {
        (0..nv).map(|_| log_uniform(r, lo, hi)).collect()
    };
    let (m, k, c) = (g(r, -3.0, 0.0), g(r, -3.0, 6.0), g(r, -3.0, 6.0));
    let profile = if r.uniform() < 0.5 {
        LimitProfile::Linear
    } else {
        LimitProfile::Exponential
    };
    Some(
        JointLimitAvoidance::new(model, &m, &k, &c)
            .unwrap()
            .with_profile(profile),
    )
}

/// Half the time, a supervision: an observer (gains 10⁻¹ to 10⁴ /s) on half of those, up to
/// four reactions of every kind (thresholds from 0, so some fire at once, to 10⁴; stop or
/// report), a watchdog (10⁻⁴ to 1 s, hold or stop), a stop ramp of 0 to 1 s with its own
/// damping or the law's.
fn supervision(r: &mut SplitMix64, model: &Model) -> Option<Supervision> {
    if r.uniform() < 0.5 {
        return None;
    }
    let nv = model.nv();
    let mut s = Supervision::new();
    // (A condition on the observer needs one: the core refuses it otherwise.)
    let observed = r.uniform() < 0.5;
    if observed {
        let setup = ObserverSetup {
            gain: log_uniform(r, -1.0, 4.0),
            frame: model.ee_frame(),
            damping: log_uniform(r, -4.0, 0.0),
        };
        s = s.with_observer(model, setup).unwrap();
    }
    for _ in 0..(r.next_u64() % 5) {
        let above = if r.uniform() < 0.2 {
            0.0
        } else {
            log_uniform(r, -2.0, 4.0)
        };
        let condition = match r.next_u64() % 4 {
            0 => Condition::Force {
                source: if observed && r.uniform() < 0.5 {
                    ForceSource::Observer
                } else {
                    ForceSource::Sensor
                },
                axis: Vector3::new(r.range(-1.0, 1.0), r.range(-1.0, 1.0), 1.0).normalize(),
                above,
            },
            1 => Condition::JointTorque {
                source: if observed && r.uniform() < 0.5 {
                    TorqueSource::External
                } else {
                    TorqueSource::Commanded
                },
                joint: (r.next_u64() as usize) % nv,
                above,
            },
            2 => Condition::TargetWithin { below: above },
            _ => Condition::Elapsed {
                after: above * 1e-3,
            },
        };
        let action = if r.uniform() < 0.5 {
            Action::Stop
        } else {
            Action::Report
        };
        s = s.with_reaction(nv, Reaction { condition, action }).unwrap();
    }
    if r.uniform() < 0.5 {
        let watchdog = Watchdog {
            timeout: log_uniform(r, -4.0, 0.0),
            action: if r.uniform() < 0.5 {
                WatchdogAction::Hold
            } else {
                WatchdogAction::Stop
            },
        };
        s = s.with_watchdog(watchdog).unwrap();
    }
    let stop = StopRamp {
        ramp_time: if r.uniform() < 0.3 {
            0.0
        } else {
            r.range(0.0, 1.0)
        },
        rest_speed: log_uniform(r, -3.0, 0.0),
        damping: (r.uniform() < 0.5).then(|| log_uniform(r, -3.0, 4.0)),
    };
    Some(s.with_stop(stop).unwrap())
}

fn limits(r: &mut SplitMix64, model: &Model, effort: &[f64]) -> SafetyLimits {
    let l = SafetyLimits::from_model(model).with_effort(effort).unwrap();
    if r.uniform() < 0.3 {
        l.with_rate_limit(log_uniform(r, 0.0, 5.0)).unwrap()
    } else {
        l
    }
}

struct Case {
    q: Vec<f64>,
    qd: Vec<f64>,
    wrench: Wrench,
}

fn state(r: &mut SplitMix64, nv: usize) -> Case {
    Case {
        q: (0..nv).map(|_| wild(r, 3.2)).collect(),
        qd: (0..nv).map(|_| wild(r, 1e3)).collect(),
        wrench: Wrench {
            force: Vector3::new(wild(r, 1e3), wild(r, 1e3), wild(r, 1e3)),
            torque: Vector3::new(wild(r, 1e2), wild(r, 1e2), wild(r, 1e2)),
        },
    }
}

/// A reachable pose most of the time, else far away or poisoned.
fn target(r: &mut SplitMix64, model: &Model, data: &mut Data) -> Isometry3<f64> {
    let q: Vec<f64> = (0..model.nv()).map(|_| r.range(-2.0, 2.0)).collect();
    let x = frame_placement(model, data, &q, model.ee_frame()).unwrap();
    let far = if r.uniform() < 0.05 { 1e9 } else { 0.1 };
    Isometry3::translation(wild(r, far), wild(r, far), wild(r, far)) * x
}

/// Every arm's torque is finite and within its effort limit.
fn check<O: LawOutput>(name: &str, out: &O, effort: &[&[f64]]) {
    for (arm, parts) in out.torques().iter().enumerate() {
        for (i, (t, e)) in parts.tau().iter().zip(effort[arm]).enumerate() {
            assert!(t.is_finite(), "{name}: arm {arm} joint {i}: torque {t}");
            assert!(
                t.abs() <= *e * (1.0 + 1e-12),
                "{name}: arm {arm} joint {i}: |{t}| > limit {e}"
            );
        }
    }
}

/// Run `law` for [`STEPS`] steps on random states; `Err` results are fine (typed), `Ok`
/// results are checked.
fn steps<L: ControlLaw<Plant = Model>>(
    name: &str,
    law: &mut L,
    model: &Model,
    data: &mut Data,
    r: &mut SplitMix64,
    reference: &L::Reference,
    effort: &[f64],
) -> usize {
    let mut ok = 0;
    for _ in 0..STEPS {
        let c = state(r, model.nv());
        let st = RobotState::new(&c.q, &c.qd).with_wrench(c.wrench);
        let dt = if r.uniform() < 0.02 {
            wild(r, 1.0)
        } else {
            r.range(1e-4, 1e-2)
        };
        if let Ok(out) = law.update(model, data, &st, reference, dt) {
            check(name, &out, &[effort]);
            ok += 1;
        }
    }
    ok
}

fn models() -> Vec<Model> {
    (0..6)
        .map(|k| random_model(500 + k, 1 + k as usize * 2))
        .collect()
}

#[test]
fn cartesian_hogan_pid_and_nullspace_torques_are_finite_and_within_limits() {
    let pool = models();
    let mut r = SplitMix64::new(11);
    let mut ok = [0usize; 4];
    for k in 0..CASES {
        let model = &pool[k % pool.len()];
        let nv = model.nv();
        let ee = model.ee_frame();
        let mut data = Data::new(model);
        let effort = effort_limits(&mut r, nv);
        let lim = limits(&mut r, model, &effort);
        let x = target(&mut r, model, &mut data);
        let spring = SpatialSpring::diagonal(
            Vector3::repeat(log_uniform(&mut r, -3.0, 9.0)),
            Vector3::repeat(log_uniform(&mut r, -3.0, 7.0)),
        )
        .unwrap();
        let damping: Vec<f64> = (0..nv).map(|_| log_uniform(&mut r, -3.0, 4.0)).collect();
        let mut s0 = CartesianImpedance::new(
            model,
            ee,
            CartesianImpedanceGains::new(spring, &damping).unwrap(),
        )
        .unwrap()
        .with_limits(lim);
        s0.set_friction(friction(&mut r, nv));
        s0.set_limit_avoidance(avoidance(&mut r, model));
        s0.set_supervision(supervision(&mut r, model));
        // The task dynamics (none, the feed-forward or the osc mode) on a moving reference.
        let eps = log_uniform(&mut r, -9.0, 1.0);
        let task = match (r.range(0.0, 3.0)) as usize {
            0 => None,
            1 => Some(TaskDynamics::feedforward(eps).unwrap()),
            _ => Some(
                TaskDynamics::operational_space(
                    Vector6::from_fn(|_, _| log_uniform(&mut r, -3.0, 2.0)),
                    eps,
                )
                .unwrap(),
            ),
        };
        // Selected axes in half the cases: random modes, frame, setpoints and force gains.
        let selection = (r.range(0.0, 1.0) < 0.5).then(|| {
            let modes = core::array::from_fn(|_| match (r.range(0.0, 3.0)) as usize {
                0 => AxisMode::Impedance,
                1 => AxisMode::Force,
                _ => AxisMode::Free,
            });
            let frame = match (r.range(0.0, 3.0)) as usize {
                0 => StiffnessFrame::Tip,
                1 => StiffnessFrame::Base,
                _ => StiffnessFrame::User(UnitQuaternion::from_scaled_axis(
                    crate::common::random_unit(&mut r) * r.range(0.0, 3.0),
                )),
            };
            let mut six = |lo: f64, hi: f64| Vector6::from_fn(|_, _| log_uniform(&mut r, lo, hi));
            let gains = ForceGains {
                proportional: six(-3.0, 1.0),
                integral: six(-3.0, 3.0),
                integral_limit: six(-3.0, 3.0),
                contact_threshold: six(-3.0, 1.0),
            };
            let setpoint = Vector6::from_fn(|_, _| r.range(-50.0, 50.0));
            Selection::new(frame, modes, setpoint, gains).unwrap()
        });
        let mut s0 = s0.with_task_dynamics(task).with_selection(selection);
        // Moderate motion, one reference in ten with wild numbers (NaN, ∞, 1e12).
        let motion = |r: &mut SplitMix64, wild_one: bool| {
            let mut n = |s: f64| if wild_one { wild(r, s) } else { r.range(-s, s) };
            Twist {
                linear: Vector3::new(n(2.0), n(2.0), n(2.0)),
                angular: Vector3::new(n(5.0), n(5.0), n(5.0)),
            }
        };
        let wild_one = r.range(0.0, 1.0) < 0.1;
        let moving = PoseReference::new(x, motion(&mut r, wild_one), motion(&mut r, wild_one));
        ok[0] += steps("S0", &mut s0, model, &mut data, &mut r, &moving, &effort);

        let gains = HoganGains::with_damping_ratio(
            Vector6::repeat(log_uniform(&mut r, -2.0, 3.0)),
            Vector6::repeat(log_uniform(&mut r, -3.0, 9.0)),
            r.range(0.1, 3.0),
        )
        .unwrap();
        let mut s1 = HoganImpedance::new(model, ee, gains)
            .unwrap()
            .with_limits(lim);
        s1.set_friction(friction(&mut r, nv));
        s1.set_limit_avoidance(avoidance(&mut r, model));
        s1.set_supervision(supervision(&mut r, model));
        let reference = HoganReference {
            pose: x,
            twist: Twist::default(),
            acceleration: Twist::default(),
            force: Wrench {
                force: Vector3::new(wild(&mut r, 50.0), 0.0, 0.0),
                torque: Vector3::zeros(),
            },
        };
        ok[1] += steps("S1", &mut s1, model, &mut data, &mut r, &reference, &effort);

        let g = |r: &mut SplitMix64| -> Vec<f64> {
            (0..nv).map(|_| log_uniform(r, -3.0, 9.0)).collect()
        };
        let (kp, ki, kd) = (g(&mut r), g(&mut r), g(&mut r));
        let mut pid = JointPid::new(model, JointPidGains::new(&kp, &ki, &kd).unwrap())
            .unwrap()
            .with_limits(lim);
        pid.set_friction(friction(&mut r, nv));
        pid.set_limit_avoidance(avoidance(&mut r, model));
        pid.set_supervision(supervision(&mut r, model));
        let q_d: Vec<f64> = (0..nv).map(|_| wild(&mut r, 3.0)).collect();
        let q_ref = JointReference::position(&q_d).unwrap();
        ok[2] += steps("PID", &mut pid, model, &mut data, &mut r, &q_ref, &effort);

        let (ks, ds) = (g(&mut r), g(&mut r));
        let mut null = NullspacePosture::new(model, ee, &ks, &ds)
            .unwrap()
            .with_manipulability(if r.range(0.0, 1.0) < 0.5 {
                0.0
            } else {
                log_uniform(&mut r, -2.0, 4.0)
            })
            .unwrap()
            .with_limits(lim);
        null.set_friction(friction(&mut r, nv));
        null.set_limit_avoidance(avoidance(&mut r, model));
        null.set_supervision(supervision(&mut r, model));
        ok[3] += steps(
            "null space",
            &mut null,
            model,
            &mut data,
            &mut r,
            &q_ref,
            &effort,
        );
    }
    // Most steps are computed, not refused: the property is about real torques.
    for (name, n) in ["S0", "S1", "PID", "null space"].iter().zip(ok) {
        assert!(n > CASES * STEPS / 2, "{name}: only {n} steps returned Ok");
    }
}

#[test]
fn adaptive_admittance_and_one_dof_torques_are_finite_and_within_limits() {
    let pool = models();
    let mut r = SplitMix64::new(12);
    let arm3 = random_model(600, 3);
    let slider = random_model(601, 1);
    let mut ok = [0usize; 3];
    for k in 0..CASES {
        let model = &pool[k % pool.len()];
        let nv = model.nv();
        let mut data = Data::new(model);
        let effort = effort_limits(&mut r, nv);
        let lim = limits(&mut r, model, &effort);
        let params = AdaptiveForceParams {
            alpha: log_uniform(&mut r, -3.0, 1.0),
            h0: r.range(0.01, 1.0),
            omega_f: log_uniform(&mut r, -1.0, 3.0),
            stiffness: Vector3::repeat(log_uniform(&mut r, 0.0, 8.0)),
            mass: Vector3::repeat(log_uniform(&mut r, -1.0, 2.0)),
            damping_ratio: r.range(0.1, 2.0),
            rotational_stiffness: Vector3::repeat(log_uniform(&mut r, 0.0, 5.0)),
            rotational_damping: Vector3::repeat(log_uniform(&mut r, -1.0, 3.0)),
            force_axes: [true, r.uniform() < 0.5, false],
            min_force: 0.1,
            joint_damping: log_uniform(&mut r, -3.0, 2.0),
        };
        if let Ok(s4) = AdaptiveForceTracking::new(model, model.ee_frame(), params) {
            let mut s4 = s4.with_limits(lim);
            let f_d = if r.uniform() < 0.2 {
                ForceReference::held()
            } else {
                ForceReference::track(Vector3::new(wild(&mut r, 50.0), 0.0, 0.0))
            };
            ok[0] += steps("S4", &mut s4, model, &mut data, &mut r, &f_d, &effort);
        }

        let effort3 = effort_limits(&mut r, 3);
        let lim3 = limits(&mut r, &arm3, &effort3);
        let mut data3 = Data::new(&arm3);
        let g = |r: &mut SplitMix64| [0; 3].map(|_| log_uniform(r, -3.0, 8.0));
        let pid3 = JointPid::new(
            &arm3,
            JointPidGains::new(&g(&mut r), &g(&mut r), &g(&mut r)).unwrap(),
        )
        .unwrap()
        .with_limits(lim3);
        let ik = ThreeDofIk {
            links: [0.2, 0.3, 0.3],
            elbow: if r.uniform() < 0.5 {
                Elbow::Up
            } else {
                Elbow::Down
            },
        };
        let adm = AdmittanceFilter::from_natural_frequency(
            log_uniform(&mut r, -1.0, 2.0),
            log_uniform(&mut r, -1.0, 2.0),
            r.range(0.2, 2.0),
            3,
        )
        .ok();
        let mut cic = AdmittanceControl::new(adm, ik, pid3).unwrap();
        let p = Vector3::new(wild(&mut r, 0.6), wild(&mut r, 0.6), wild(&mut r, 0.6));
        ok[1] += steps("C-IC", &mut cic, &arm3, &mut data3, &mut r, &p, &effort3);

        let e1 = effort_limits(&mut r, 1);
        let mut sd = Data::new(&slider);
        let mut one = OneDofImpedance::new(
            log_uniform(&mut r, -3.0, 9.0),
            log_uniform(&mut r, -3.0, 5.0),
        )
        .unwrap()
        .with_limits(SafetyLimits::unlimited(1).with_effort(&e1).unwrap());
        let x_d = wild(&mut r, 1.0);
        ok[2] += steps("1-DOF", &mut one, &slider, &mut sd, &mut r, &x_d, &e1);
    }
    for (name, n) in ["S4", "C-IC", "1-DOF"].iter().zip(ok) {
        assert!(n > CASES * STEPS / 3, "{name}: only {n} steps returned Ok");
    }
}

#[test]
fn cooperative_torques_are_finite_and_within_both_arms_limits() {
    let (a, b) = (random_model(700, 6), random_model(701, 6));
    let dual = DualArm {
        arms: [a.clone(), b.clone()],
    };
    let mut data = [Data::new(&a), Data::new(&b)];
    let mut r = SplitMix64::new(13);
    let mut ok = 0;
    for _ in 0..CASES {
        let (ea, eb) = (effort_limits(&mut r, 6), effort_limits(&mut r, 6));
        let ip = ImpedanceParams {
            mass: Vector6::repeat(log_uniform(&mut r, -1.0, 2.0)),
            damping: Vector6::repeat(log_uniform(&mut r, -1.0, 4.0)),
            stiffness: Vector6::repeat(log_uniform(&mut r, 0.0, 6.0)),
        };
        let kp = log_uniform(&mut r, 0.0, 6.0);
        let setup = |m: &Model| ArmSetup {
            base: Isometry3::identity(),
            frame: m.ee_frame(),
            grasp: Isometry3::translation(0.0, 0.2, 0.0),
            pid: JointPidGains::new(&[kp; 6], &[1.0; 6], &[kp.sqrt(); 6]).unwrap(),
            clik: ClikGains::paper(),
            internal: ip,
        };
        let config = CooperativeConfig {
            object_mass: r.range(0.1, 10.0),
            object_inertia: Matrix3::identity() * r.range(0.001, 0.1),
            alpha: [1.5, 1.5],
            external: ip,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            external_on: r.uniform() < 0.8,
            internal_on: r.uniform() < 0.8,
        };
        let Ok(coop) = CooperativeImpedance::new([&a, &b], [setup(&a), setup(&b)], config) else {
            continue;
        };
        let mut coop = coop.with_limits([limits(&mut r, &a, &ea), limits(&mut r, &b, &eb)]);
        coop.set_supervision([supervision(&mut r, &a), supervision(&mut r, &b)]);
        let x = target(&mut r, &a, &mut data[0]);
        let p = TrajectoryPoint {
            pose: x,
            twist: Twist::default(),
            acceleration: Twist::default(),
        };
        for _ in 0..STEPS {
            let (ca, cb) = (state(&mut r, 6), state(&mut r, 6));
            let states = [
                RobotState::new(&ca.q, &ca.qd).with_wrench(ca.wrench),
                RobotState::new(&cb.q, &cb.qd).with_wrench(cb.wrench),
            ];
            if let Ok(out) = coop.update(&dual, &mut data, &states, &p, 1e-3) {
                check("S3", &out, &[&ea, &eb]);
                ok += 1;
            }
        }
    }
    assert!(ok > CASES * STEPS / 3, "S3: only {ok} steps returned Ok");
}
