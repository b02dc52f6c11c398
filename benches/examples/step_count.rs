//! A fixed number of control steps of S0 (`s0friction`: with friction compensation;
//! `s0observer`: with the contact observer; `s0supervised`: observer, a force and a torque
//! reaction and a fed watchdog; `s0feedforward`, `s0osc`: with the task dynamics, a moving
//! target; `s0selection`: z force-controlled, rz free; `s0admittance`: a wrist admittance with
//! its sensor model), S1, S4
//! and the joint PID (or forward kinematics:
//! `fk`, the dynamics `crba`, `rnea`, `fd`, or S0 through the C ABI: `abi`) on the Kinova Gen3, for
//! `valgrind --tool=callgrind` (instruction counts are repeatable on a loaded machine):
//!
//! ```text
//! cargo build --release -p impedance-benches --example step_count
//! valgrind --tool=callgrind target/release/examples/step_count s0 2000
//! ```
use impedance_benches::{gen3_s0, GEN3_Q, GEN3_QD};
use impedance_core::control::{
    AdaptiveForceParams, AdaptiveForceTracking, ControlLaw, ForceReference, HoganGains,
    HoganImpedance, HoganReference, JointPid, JointPidGains, JointReference, RobotState,
};
use impedance_core::Vector6;
use nalgebra::Vector3;
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("s0", String::as_str).to_string();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let (model, mut data, mut s0, target) = gen3_s0();
    // S0 with friction compensation (Stribeck, commanded direction near rest) on every joint.
    let friction = impedance_core::control::FrictionCompensation::new(&[1.0; 7], &[0.5; 7])
        .unwrap()
        .with_stiction(&[1.5; 7], &[0.1; 7])
        .unwrap()
        .with_direction(impedance_core::control::FrictionDirection::Commanded {
            torque_epsilon: 0.1,
        })
        .unwrap();
    let mut s0f = s0.clone().with_friction(friction);
    use impedance_core::control::TaskDynamics;
    let mut s0ff = s0
        .clone()
        .with_task_dynamics(Some(TaskDynamics::feedforward(1e-3).unwrap()));
    let mut s0osc = s0.clone().with_task_dynamics(Some(
        TaskDynamics::operational_space(Vector6::new(2.0, 2.0, 2.0, 0.05, 0.05, 0.05), 1e-3)
            .unwrap(),
    ));
    // Selected axes (z force-controlled, rz free, base axes) and a wrist admittance with a
    // sensor model (offset and the end-effector body's weight removed).
    use impedance_core::control::{
        AxisMode, ForceGains, Selection, SpatialAdmittance, StiffnessFrame, ToolWeight,
        WristAdmittance, WristSensor,
    };
    let mut modes = [AxisMode::Impedance; 6];
    modes[2] = AxisMode::Force;
    modes[5] = AxisMode::Free;
    let selection = Selection::new(
        StiffnessFrame::Base,
        modes,
        Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0),
        ForceGains {
            proportional: Vector6::repeat(0.2),
            integral: Vector6::repeat(10.0),
            integral_limit: Vector6::repeat(10.0),
            contact_threshold: Vector6::zeros(),
        },
    )
    .unwrap();
    let mut s0sel = s0.clone().with_selection(Some(selection));
    let sensor = WristSensor::new(
        nalgebra::Isometry3::identity(),
        Vector6::repeat(0.5),
        ToolWeight::Body,
    )
    .unwrap();
    let admittance = SpatialAdmittance::new(
        StiffnessFrame::Base,
        Vector6::new(2.0, 2.0, 2.0, 0.05, 0.05, 0.05),
        Vector6::new(40.0, 40.0, 40.0, 1.4, 1.4, 1.4),
        Vector6::new(200.0, 200.0, 200.0, 10.0, 10.0, 10.0),
    )
    .unwrap();
    let mut s0adm = s0
        .clone()
        .with_admittance(Some(WristAdmittance::new(Some(sensor), admittance)));
    let moving = impedance_core::control::PoseReference::new(
        target.pose,
        impedance_core::spatial::Twist {
            linear: Vector3::new(0.0, 0.1, -0.05),
            angular: Vector3::new(0.0, 0.0, 0.2),
        },
        impedance_core::spatial::Twist {
            linear: Vector3::new(0.0, -0.2, 0.1),
            angular: Vector3::zeros(),
        },
    );
    use impedance_core::control::{
        Action, Condition, ForceSource, ObserverSetup, Reaction, Supervision, TorqueSource,
        Watchdog, WatchdogAction,
    };
    let observed = Supervision::new()
        .with_observer(
            &model,
            ObserverSetup {
                gain: 50.0,
                frame: model.ee_frame(),
                damping: 0.01,
            },
        )
        .unwrap();
    let mut s0o = s0.clone().with_supervision(observed);
    let force = Reaction {
        condition: Condition::Force {
            source: ForceSource::Observer,
            axis: Vector3::z(),
            above: 1e6,
        },
        action: Action::Stop,
    };
    let torque = Reaction {
        condition: Condition::JointTorque {
            source: TorqueSource::External,
            joint: 1,
            above: 1e6,
        },
        action: Action::Report,
    };
    let watchdog = Watchdog {
        timeout: 0.1,
        action: WatchdogAction::Stop,
    };
    let supervised = observed
        .with_reaction(7, force)
        .and_then(|s| s.with_reaction(7, torque))
        .and_then(|s| s.with_watchdog(watchdog))
        .unwrap();
    let mut s0s = s0.clone().with_supervision(supervised);
    let ee = model.ee_frame();
    let gains =
        HoganGains::with_damping_ratio(Vector6::repeat(2.0), Vector6::repeat(300.0), 1.0).unwrap();
    let mut s1 = HoganImpedance::new(&model, ee, gains).unwrap();
    let r1 = HoganReference::from(impedance_core::control::TrajectoryPoint {
        pose: target.pose,
        twist: Default::default(),
        acceleration: Default::default(),
    });
    let params = AdaptiveForceParams {
        alpha: 0.1,
        h0: 0.25,
        omega_f: 12.56,
        stiffness: Vector3::repeat(1000.0),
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
    let mut pid = JointPid::new(
        &model,
        JointPidGains::new(&[50.0; 7], &[1.0; 7], &[2.0; 7]).unwrap(),
    )
    .unwrap();
    let q_d = JointReference::position(&GEN3_Q[1]).unwrap();
    // One output per law, reused: the real-time form of a step (`update_into`).
    let (mut o0, mut o1) = (s0.blank_output(&model), s1.blank_output(&model));
    let (mut o4, mut op) = (s4.blank_output(&model), pid.blank_output(&model));
    let abi = impedance_benches::AbiS0::new();
    let mut tau = [0.0; 7];
    let mut acc = 0.0;
    for k in 0..n {
        let st = RobotState::new(black_box(&GEN3_Q[k & 1]), &GEN3_QD);
        acc += match which.as_str() {
            "s0" => {
                s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0friction" => {
                s0f.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0selection" => {
                let st = st.with_wrench(impedance_core::spatial::Wrench {
                    force: Vector3::new(0.0, 0.0, 4.0),
                    torque: Vector3::zeros(),
                });
                s0sel
                    .update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0admittance" => {
                let st = st.with_wrench(impedance_core::spatial::Wrench {
                    force: Vector3::new(1.0, -2.0, 4.0),
                    torque: Vector3::new(0.1, 0.0, 0.05),
                });
                s0adm
                    .update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0feedforward" => {
                s0ff.update_into(&model, &mut data, &st, &moving, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0osc" => {
                s0osc
                    .update_into(&model, &mut data, &st, &moving, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0observer" => {
                s0o.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s0supervised" => {
                s0s.feed_reference();
                s0s.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "s1" => {
                s1.update_into(&model, &mut data, &st, &r1, 1e-3, &mut o1)
                    .unwrap();
                o1.torque.total[0]
            }
            "s4" => {
                s4.update_into(&model, &mut data, &st, &f_d, 1e-3, &mut o4)
                    .unwrap();
                o4.torque().total[0]
            }
            "s0slice" => {
                // As `s0`, with slices of run-time length (what the ABI gets from C).
                let st = RobotState::new(black_box(&GEN3_Q[k & 1][..]), black_box(&GEN3_QD[..]));
                s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut o0)
                    .unwrap();
                o0.torque.total[0]
            }
            "abi" => {
                let state = impedance_ffi::ImpState {
                    q: GEN3_Q[k & 1].as_ptr(),
                    qd: GEN3_QD.as_ptr(),
                    nv: 7,
                    wrench: Default::default(),
                };
                let update = black_box(impedance_ffi::imp_cartesian_update);
                // SAFETY: valid handle and arrays of 7.
                let s = unsafe {
                    update(
                        abi.law,
                        &state,
                        &abi.reference,
                        1e-3,
                        tau.as_mut_ptr(),
                        7,
                        std::ptr::null_mut(),
                    )
                };
                assert_eq!(s, impedance_ffi::ImpStatus::Ok);
                tau[0]
            }
            "fk" => {
                impedance_core::frame_placement(
                    &model,
                    &mut data,
                    black_box(&GEN3_Q[k & 1]),
                    impedance_core::FrameId(0),
                )
                .unwrap()
                .translation
                .x
            }
            "crba" => {
                impedance_core::crba(&model, &mut data, black_box(&GEN3_Q[k & 1])).unwrap()[(0, 0)]
            }
            "rnea" => {
                let a = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6, -0.7];
                impedance_core::rnea(&model, &mut data, black_box(&GEN3_Q[k & 1]), &GEN3_QD, &a)
                    .unwrap()[0]
            }
            "fd" => {
                let tau = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6, -0.7];
                let q = black_box(&GEN3_Q[k & 1]);
                impedance_core::forward_dynamics(&model, &mut data, q, &GEN3_QD, &tau).unwrap()[0]
            }
            _ => {
                pid.update_into(&model, &mut data, &st, &q_d, 1e-3, &mut op)
                    .unwrap();
                op.torque.total[0]
            }
        };
    }
    println!("{acc}");
}
