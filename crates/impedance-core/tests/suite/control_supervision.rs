//! The supervision in every law's guard: the momentum observer against a known external load on
//! a plant the core integrates (its time constant `1/K_O`, its steady error, the wrench through
//! J), reactions (the period they fire, stop or report), the stop's ramp against a twin law
//! without supervision, its end at rest, the watchdog's timeout in simulated periods, and the
//! description (round trip, refusals, a run-time change keeping the state).
#![cfg(feature = "params")]

use crate::common::{random_model, random_q};
use impedance_core::control::params::{self, Described};
use impedance_core::control::{
    Action, Condition, ControlLaw, ForceSource, JointPid, JointReference, ObserverSetup, Reaction,
    RobotState, StopRamp, Supervision, TorqueParts, Watchdog, WatchdogAction,
};
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Wrench;
use impedance_core::{
    forward_dynamics, frame_jacobian, gravity, Data, Error, Jacobian, Model, ReferenceFrame,
};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 10;

/// A 7-joint model, a start pose, and a PID holding it (gravity compensated, unsaturated).
fn setup() -> (Model, Vec<f64>, JointPid) {
    let model = random_model(11, 7);
    let q0 = random_q(&mut SplitMix64::new(5), 7, 0.8);
    let mut p = params::JointPid::new(400.0, 0.0, 20.0);
    p.limits = Some(params::Limits {
        effort: Some(params::Gain::Scalar(1e6)),
        ..params::Limits::default()
    });
    let pid = JointPid::from_params(&model, &p).unwrap();
    (model, q0, pid)
}

/// The plant: the core's forward dynamics under `tau + tau_ext(q)`, semi-implicit Euler in
/// `SUBSTEPS` substeps of one period.
struct Plant {
    q: Vec<f64>,
    qd: Vec<f64>,
    data: Data,
}

/// The external joint torque on the plant at a configuration.
type ExternalTorque<'a> = dyn Fn(&Model, &mut Data, &[f64]) -> Vec<f64> + 'a;

impl Plant {
    fn step(&mut self, m: &Model, tau: &[f64], tau_ext: &ExternalTorque<'_>) {
        let h = DT / SUBSTEPS as f64;
        for _ in 0..SUBSTEPS {
            let ext = tau_ext(m, &mut self.data, &self.q);
            let total: Vec<f64> = tau.iter().zip(&ext).map(|(a, b)| a + b).collect();
            let qdd = forward_dynamics(m, &mut self.data, &self.q, &self.qd, &total)
                .unwrap()
                .to_vec();
            for ((q, qd), a) in self.q.iter_mut().zip(&mut self.qd).zip(&qdd) {
                *qd += a * h;
                *q += *qd * h;
            }
        }
    }
}

/// `Jᵀ F` at the end effector: the joint torques of a wrench `f` applied to the robot there.
fn jt_f(m: &Model, data: &mut Data, q: &[f64], f: &[f64; 6]) -> Vec<f64> {
    let mut j = Jacobian::zeros();
    frame_jacobian(
        m,
        data,
        q,
        m.ee_frame(),
        ReferenceFrame::WorldAligned,
        &mut j,
    )
    .unwrap();
    (0..m.nv())
        .map(|k| (0..6).map(|r| j[(r, k)] * f[r]).sum())
        .collect()
}

fn observing(m: &Model, gain: f64) -> Supervision {
    Supervision::new()
        .with_observer(
            m,
            ObserverSetup {
                gain,
                frame: m.ee_frame(),
                damping: 0.0,
            },
        )
        .unwrap()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// One period of `law` on `plant`: its torque parts.
fn period(
    m: &Model,
    law: &mut JointPid,
    data: &mut Data,
    plant: &Plant,
    reference: &JointReference,
) -> TorqueParts {
    law.update(
        m,
        data,
        &RobotState::new(&plant.q, &plant.qd),
        reference,
        DT,
    )
    .unwrap()
    .torque
}

#[test]
fn the_observer_finds_a_wrench_at_the_tip_with_its_time_constant() {
    let (m, q0, pid) = setup();
    let gain = 50.0;
    let mut law = pid.with_supervision(observing(&m, gain));
    let reference = JointReference::position(&q0).unwrap();
    let mut plant = Plant {
        q: q0.clone(),
        qd: vec![0.0; 7],
        data: Data::new(&m),
    };
    let mut data = Data::new(&m);
    let f = [5.0, -3.0, 8.0, 0.2, 0.1, -0.3];
    let on = 200;
    let mut along = Vec::new();
    let mut before = 0.0_f64;
    for k in 0..700 {
        let tau = period(&m, &mut law, &mut data, &plant, &reference);
        let s = law.supervision().unwrap();
        let est = s.external_torque().unwrap().to_vec();
        let truth = if k > on {
            jt_f(&m, &mut Data::new(&m), &plant.q, &f)
        } else {
            vec![0.0; 7]
        };
        if k < on {
            before = before.max(norm(&est));
        } else {
            let t = jt_f(&m, &mut Data::new(&m), &plant.q, &f);
            along.push(est.iter().zip(&t).map(|(a, b)| a * b).sum::<f64>() / norm(&t).powi(2));
        }
        if k == 699 {
            let err: Vec<f64> = est.iter().zip(&truth).map(|(a, b)| a - b).collect();
            let rel = norm(&err) / norm(&truth);
            assert!(rel < 0.02, "steady error {:.2} % of |τ_ext|", 100.0 * rel);
            // The wrench the robot exerts on the environment is −F.
            let w = s.external_wrench().unwrap().to_vector6();
            for r in 0..6 {
                assert!(
                    (w[r] + f[r]).abs() < 0.03 * norm(&f),
                    "wrench {r}: {} vs {}",
                    w[r],
                    -f[r]
                );
            }
        }
        let load = |m: &Model, d: &mut Data, q: &[f64]| {
            if k >= on {
                jt_f(m, d, q, &f)
            } else {
                vec![0.0; 7]
            }
        };
        plant.step(&m, &tau.total.as_slice()[..7], &load);
    }
    assert!(before < 1e-3 * norm(&f), "before the load: {before}");
    // Time to 63.2 % of the step: 1/K_O = 20 ms within 2 periods.
    let t63 = along
        .iter()
        .position(|a| *a >= 1.0 - (-1.0_f64).exp())
        .unwrap();
    assert!(
        (t63 as f64 * DT - 1.0 / gain).abs() <= 2.0 * DT,
        "63 % after {t63} periods"
    );
}

#[test]
fn a_force_reaction_stops_the_law_and_a_report_only_flags() {
    let (m, q0, pid) = setup();
    let f = [0.0, 0.0, -12.0, 0.0, 0.0, 0.0];
    // The robot pushes with +12 N along z when the world pushes it with −12 N.
    let push = |action| {
        observing(&m, 100.0)
            .with_reaction(
                7,
                Reaction {
                    condition: Condition::Force {
                        source: ForceSource::Observer,
                        axis: [0.0, 0.0, 2.0].into(),
                        above: 6.0,
                    },
                    action,
                },
            )
            .unwrap()
    };
    for action in [Action::Stop, Action::Report] {
        let mut law = pid.clone().with_supervision(push(action));
        let mut twin = pid.clone();
        let reference = JointReference::position(&q0).unwrap();
        let mut plant = Plant {
            q: q0.clone(),
            qd: vec![0.0; 7],
            data: Data::new(&m),
        };
        let (mut data, mut twin_data) = (Data::new(&m), Data::new(&m));
        let mut fired = None;
        for k in 0..300 {
            let tau = period(&m, &mut law, &mut data, &plant, &reference);
            let plain = period(&m, &mut twin, &mut twin_data, &plant, &reference);
            if tau.flags.reacted && fired.is_none() {
                fired = Some(k);
            }
            assert_eq!(
                tau.flags.stopping,
                fired.is_some() && action == Action::Stop
            );
            if action == Action::Report {
                assert_eq!(tau.total, plain.total, "a report changes no torque");
            }
            let load = |m: &Model, d: &mut Data, q: &[f64]| {
                if k >= 100 {
                    jt_f(m, d, q, &f)
                } else {
                    vec![0.0; 7]
                }
            };
            plant.step(&m, &tau.total.as_slice()[..7], &load);
        }
        // First order with 1/K_O = 10 ms: 6 of 12 N after ln 2 · 10 ms ≈ 7 periods.
        let k = fired.expect("the reaction fired");
        assert!((105..=110).contains(&k), "{action:?} fired at period {k}");
        assert!(law.supervision().unwrap().fired(0));
    }
}

#[test]
fn the_stop_ramps_into_damping_and_ends_at_rest() {
    let (m, q0, pid) = setup();
    let ramp = StopRamp {
        ramp_time: 0.1,
        rest_speed: 0.01,
        damping: Some(8.0),
    };
    let mut law = pid
        .clone()
        .with_supervision(Supervision::new().with_stop(ramp).unwrap());
    let mut twin = pid.clone();
    // Moving away from the held pose when the stop comes.
    let reference = JointReference::position(&q0).unwrap();
    let mut plant = Plant {
        q: q0.clone(),
        qd: vec![0.5; 7],
        data: Data::new(&m),
    };
    let (mut data, mut twin_data) = (Data::new(&m), Data::new(&m));
    let mut stopped_at = None;
    for k in 0..5000 {
        if k == 20 {
            assert!(law.stop());
        }
        let tau = period(&m, &mut law, &mut data, &plant, &reference);
        let plain = period(&m, &mut twin, &mut twin_data, &plant, &reference);
        if k < 20 {
            assert_eq!(tau.total, plain.total);
            assert!(!tau.flags.stopping);
        } else {
            assert!(tau.flags.stopping);
            let s = (((k - 20) as f64 * DT) / 0.1).min(1.0);
            let g = gravity(&m, &mut Data::new(&m), &plant.q).unwrap().to_vec();
            for (i, g) in g.iter().enumerate() {
                let hold = g - 8.0 * plant.qd[i];
                let want = (1.0 - s) * plain.total[i] + s * hold;
                assert!(
                    (tau.total[i] - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "period {k} joint {i}: {} vs {want}",
                    tau.total[i]
                );
            }
        }
        if tau.flags.stopped {
            assert!(k >= 120, "not before the ramp is over");
            assert!(plant.qd.iter().all(|v| v.abs() < 0.01));
            stopped_at.get_or_insert(k);
        } else {
            assert!(stopped_at.is_none(), "the end is kept once reached");
        }
        plant.step(&m, &tau.total.as_slice()[..7], &|_, _, _| vec![0.0; 7]);
    }
    assert!(stopped_at.is_some(), "came to rest");
    law.reset();
    let tau = period(&m, &mut law, &mut data, &plant, &reference);
    assert!(!tau.flags.stopping, "a reset ends the stop");
}

#[test]
fn the_watchdog_counts_simulated_periods() {
    let (m, q0, pid) = setup();
    let reference = JointReference::position(&q0).unwrap();
    for action in [WatchdogAction::Hold, WatchdogAction::Stop] {
        let watchdog = Watchdog {
            timeout: 0.05,
            action,
        };
        let mut law = pid
            .clone()
            .with_supervision(Supervision::new().with_watchdog(watchdog).unwrap());
        let mut twin = pid.clone();
        let plant = Plant {
            q: q0.clone(),
            qd: vec![0.0; 7],
            data: Data::new(&m),
        };
        let (mut data, mut twin_data) = (Data::new(&m), Data::new(&m));
        let mut stale_at = None;
        for k in 0..200 {
            if k < 100 {
                law.feed_reference();
            }
            let tau = period(&m, &mut law, &mut data, &plant, &reference);
            let plain = period(&m, &mut twin, &mut twin_data, &plant, &reference);
            if tau.flags.reference_stale {
                stale_at.get_or_insert(k);
            }
            assert_eq!(
                tau.flags.stopping,
                action == WatchdogAction::Stop && stale_at.is_some()
            );
            if action == WatchdogAction::Hold {
                assert_eq!(tau.total, plain.total);
            }
        }
        // Fed last in period 99: its age is (k − 99)·1 ms in period k, above 50 ms from 150.
        assert_eq!(stale_at, Some(150), "{action:?}");
    }
}

#[test]
fn elapsed_target_and_torque_conditions_fire_when_they_hold() {
    let (m, q0, pid) = setup();
    let cases = [
        (Condition::Elapsed { after: 0.1 }, 100..=100),
        (Condition::TargetWithin { below: 0.05 }, 0..=0),
        (
            Condition::TargetWithin { below: 1e-9 },
            usize::MAX..=usize::MAX,
        ),
    ];
    let reference = JointReference::position(&q0).unwrap();
    for (condition, when) in cases {
        let s = Supervision::new()
            .with_reaction(
                7,
                Reaction {
                    condition,
                    action: Action::Report,
                },
            )
            .unwrap();
        let mut law = pid.clone().with_supervision(s);
        let mut q = q0.clone();
        q[0] += 0.01;
        let plant = Plant {
            q,
            qd: vec![0.0; 7],
            data: Data::new(&m),
        };
        let mut data = Data::new(&m);
        let first = (0..200)
            .find(|_| {
                period(&m, &mut law, &mut data, &plant, &reference)
                    .flags
                    .reacted
            })
            .unwrap_or(usize::MAX);
        assert!(when.contains(&first), "{condition:?} fired at {first}");
    }
    // A commanded torque above what the PID asks for at 0.01 rad never fires; below, at once.
    for (above, fires) in [(1e3, false), (1.0, true)] {
        let s = Supervision::new()
            .with_reaction(
                7,
                Reaction {
                    condition: Condition::JointTorque {
                        source: impedance_core::control::TorqueSource::Commanded,
                        joint: 0,
                        above,
                    },
                    action: Action::Report,
                },
            )
            .unwrap();
        let mut law = pid.clone().with_supervision(s);
        let mut q = q0.clone();
        q[0] += 0.01;
        let state = RobotState::new(&q, &[0.0; 7]);
        let out = law
            .update(&m, &mut Data::new(&m), &state, &reference, DT)
            .unwrap();
        assert_eq!(out.torque.flags.reacted, fires, "above {above}");
    }
}

#[test]
fn bad_supervisions_are_refused_by_name() {
    let (m, _, _) = setup();
    let force = |source| Reaction {
        condition: Condition::Force {
            source,
            axis: [0.0, 0.0, 1.0].into(),
            above: 1.0,
        },
        action: Action::Stop,
    };
    let e = Supervision::new()
        .with_reaction(7, force(ForceSource::Observer))
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                what: "reaction",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(Supervision::new()
        .with_reaction(7, force(ForceSource::Sensor))
        .is_ok());
    let mut zero = force(ForceSource::Sensor);
    if let Condition::Force { axis, .. } = &mut zero.condition {
        *axis = [0.0; 3].into();
    }
    assert!(Supervision::new().with_reaction(7, zero).is_err());
    let joint = Reaction {
        condition: Condition::JointTorque {
            source: impedance_core::control::TorqueSource::Commanded,
            joint: 7,
            above: 1.0,
        },
        action: Action::Stop,
    };
    assert!(Supervision::new().with_reaction(7, joint).is_err());
    let mut s = Supervision::new();
    for _ in 0..impedance_core::control::MAX_REACTIONS {
        s = s.with_reaction(7, force(ForceSource::Sensor)).unwrap();
    }
    assert!(matches!(
        s.with_reaction(7, force(ForceSource::Sensor)),
        Err(Error::CapacityExceeded { .. })
    ));
    for bad in [0.0, -1.0, f64::NAN] {
        let w = Watchdog {
            timeout: bad,
            action: WatchdogAction::Stop,
        };
        assert!(Supervision::new().with_watchdog(w).is_err());
        assert!(impedance_core::control::MomentumObserver::new(7, bad).is_err());
    }
    // Through the description: a wrong `then`, and the observer's frame by name.
    let mut p = params::JointPid::new(10.0, 0.0, 1.0);
    p.supervision = Some(
        serde_json::from_str(r#"{"reactions": [{"when": {"elapsed": 1.0}, "then": "hold"}]}"#)
            .unwrap(),
    );
    let e = JointPid::from_params(&m, &p).unwrap_err();
    assert_eq!(e.what(), Some("reactions.then"), "{e:?}");
    p.supervision =
        Some(serde_json::from_str(r#"{"observer": {"frame": "no such frame"}}"#).unwrap());
    assert!(JointPid::from_params(&m, &p).is_err());
    assert!(serde_json::from_str::<params::Supervision>(
        r#"{"reactions": [{"when": {"sometime": 1}}]}"#
    )
    .is_err());
}

#[test]
fn the_description_round_trips_and_a_run_time_change_keeps_the_state() {
    let (m, q0, _) = setup();
    let text = r#"{
        "observer": {"gain": 40},
        "reactions": [
            {"when": {"force": {"axis": [0, 0, 1], "above": 15}}},
            {"when": {"joint_torque": {"source": "commanded", "joint": 2, "above": 30}}, "then": "report"},
            {"when": {"target_within": 0.001}, "then": "report"},
            {"when": {"elapsed": 0.002}, "then": "report"}
        ],
        "watchdog": {"timeout": 0.1, "then": "hold"},
        "stop": {"ramp_time": 0.2}
    }"#;
    let mut p = params::JointPid::new(10.0, 0.0, 1.0);
    p.supervision = Some(serde_json::from_str(text).unwrap());
    let mut law = JointPid::from_params(&m, &p).unwrap();
    let back = law.params();
    let again = JointPid::from_params(&m, &back).unwrap();
    assert_eq!(again.params(), back, "describe ∘ build is the identity");
    let s = back.supervision.as_ref().unwrap();
    assert_eq!(s.reactions.len(), 4);
    assert_eq!(s.observer.as_ref().unwrap().gain, 40.0);
    assert_eq!(s.stop.as_ref().unwrap().ramp_time, 0.2);
    // Run three periods: the elapsed reaction fires; the same setup given again keeps it.
    let reference = JointReference::position(&q0).unwrap();
    let mut data = Data::new(&m);
    for _ in 0..3 {
        law.update(
            &m,
            &mut data,
            &RobotState::new(&q0, &[0.0; 7]),
            &reference,
            DT,
        )
        .unwrap();
    }
    assert!(law.supervision().unwrap().fired(3));
    law.set_params(&m, &back).unwrap();
    assert!(
        law.supervision().unwrap().fired(3),
        "same setup, same state"
    );
    let mut changed = back.clone();
    changed
        .supervision
        .as_mut()
        .unwrap()
        .stop
        .as_mut()
        .unwrap()
        .ramp_time = 0.5;
    law.set_params(&m, &changed).unwrap();
    assert!(
        !law.supervision().unwrap().fired(3),
        "a new setup starts afresh"
    );
    changed.supervision = None;
    law.set_params(&m, &changed).unwrap();
    assert!(law.supervision().is_none());
    let _ = Wrench::default();
}
