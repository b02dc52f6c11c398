//! Field fuzz of the C ABI: every floating-point field a caller hands a law (configuration,
//! run-time setters, reference, measured state, `dt`, payload, safety limits) is set in turn
//! to NaN, ±∞, ±1e308, ±denormal, −0 and −1 while every other field stays clean. Each call
//! must return `IMP_STATUS_OK` or a typed status with a message (never `INTERNAL`, the mark of
//! a caught panic); every torque returned with OK is finite and within the effort limit in
//! force; and once clean inputs resume (clean setters, reference and state) the first
//! update is OK, finite and not the safe torque — no law stays stuck. The simulator's `q0`,
//! time step and commanded torques get the same values: OK or typed (`DIVERGED`), a state
//! read back with OK finite.
//!
//! `planted_violations_are_reported` shows the fuzz can fail: its detectors, fed what a broken
//! law would return, report every kind of violation.

mod case;
mod laws;

use case::{all_fields, c_json, diag, nums, Case, Law, NV, Q, URDF, VALUES};
use impedance_ffi::*;
use laws::{message, parts, Probe, LAWS};

fn model() -> *mut ImpModel {
    let path = std::ffi::CString::new(URDF).unwrap();
    let mut m = std::ptr::null_mut();
    let s = unsafe { imp_model_from_urdf_file(path.as_ptr(), std::ptr::null(), &mut m) };
    assert_eq!(s, ImpStatus::Ok, "{}", message());
    m
}

fn tip(model: *mut ImpModel) -> ImpPose {
    let mut pose = ImpPose {
        position: [0.0; 3],
        quaternion: [0.0, 0.0, 0.0, 1.0],
    };
    let s = unsafe { imp_model_frame_pose(model, Q.as_ptr(), NV, IMP_EE_FRAME, &mut pose) };
    assert_eq!(s, ImpStatus::Ok, "{}", message());
    pose
}

/// Run every law on `case` (fuzzing field `name`), collecting problems.
fn fuzz_case(
    model: *const ImpModel,
    laws: Law,
    name: &str,
    case: &Case,
    clean: &Case,
) -> Vec<String> {
    let mut problems = Vec::new();
    for (law, law_name, run) in LAWS {
        if laws != Law::All && laws != law {
            continue;
        }
        let what = format!("{law_name} {name}");
        let mut probe = Probe {
            what: &what,
            problems: &mut problems,
        };
        unsafe { run(model, case, clean, &mut probe) };
    }
    problems
}

/// The whole fuzz: every field × every value; returns the problems and the number of cases.
fn fuzz(model: *const ImpModel, clean: &Case) -> (Vec<String>, usize) {
    let mut problems = Vec::new();
    let mut cases = 0;
    for field in all_fields() {
        for v in VALUES {
            let mut case = clean.clone();
            *(field.slot)(&mut case) = v;
            let name = format!("{} = {v:e}", field.name);
            problems.extend(fuzz_case(model, field.law, &name, &case, clean));
            cases += 1;
        }
    }
    (problems, cases)
}

#[test]
fn every_field_at_every_extreme_is_typed_or_ok_within_limits_and_no_law_stays_stuck() {
    let model = model();
    let clean = Case::clean(tip(model));
    // The clean case itself is clean for every law.
    let baseline = fuzz_case(model, Law::All, "clean", &clean, &clean);
    assert!(baseline.is_empty(), "the clean case fails: {baseline:#?}");
    let (problems, cases) = fuzz(model, &clean);
    unsafe { imp_model_free(model) };
    assert!(cases > 2000, "{cases} cases");
    assert!(
        problems.is_empty(),
        "{} problems in {cases} cases:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn planted_violations_are_reported() {
    // The fuzz's detectors, fed what a broken law would return, each report it: a caught
    // panic, a NaN torque, a torque over its limit, a law stuck on its safe torque.
    let effort = [1.0; NV];
    let mut problems = Vec::new();
    let mut probe = Probe {
        what: "planted",
        problems: &mut problems,
    };
    assert!(!probe.call("panic", ImpStatus::Internal));
    let mut out = parts();
    out.total[2] = f64::NAN;
    probe.torque("nan", ImpStatus::Ok, &out, &effort);
    out.total[2] = 1.5;
    probe.torque("over the limit", ImpStatus::Ok, &out, &effort);
    out.total[2] = 0.0;
    out.flags.safe_torque = true;
    probe.recovered(ImpStatus::Ok, &out, &effort);
    probe.recovered(ImpStatus::NonFinite, &parts(), &effort);
    assert_eq!(problems.len(), 5, "{problems:#?}");
    assert!(problems[3].contains("stuck") && problems[4].contains("NonFinite"));
}

/// The reported cases, one by one: each a typed status (not OK, not INTERNAL) with a message.
fn refused(what: &str, status: ImpStatus) {
    assert!(
        status != ImpStatus::Ok && status != ImpStatus::Internal,
        "{what}: {status:?}"
    );
    assert!(!message().is_empty(), "{what}: no message");
}

#[test]
fn the_reported_abi_cases_are_typed_errors() {
    let model = model();
    let clean = Case::clean(tip(model));
    unsafe {
        // A huge negative stiffness or damping, at run time.
        let s0 = c_json(&format!(
            r#"{{"k_t": 0, "k_o": 0, "posture": {}, "posture_stiffness": {}, "posture_damping": {}}}"#,
            nums(&clean.posture[2]),
            nums(&clean.posture[0]),
            nums(&clean.posture[1])
        ));
        let mut law = std::ptr::null_mut();
        assert_eq!(
            imp_cartesian_new(model, s0.as_ptr(), &mut law),
            ImpStatus::Ok,
            "{}",
            message()
        );
        refused(
            "set_stiffness(-1e308)",
            imp_cartesian_set_stiffness(law, &Case::stiffness(&diag(-1e308, 10.0))),
        );
        let d = [-1e308; 6];
        refused(
            "set_damping(-1e308)",
            imp_cartesian_set_damping(law, clean.joint_damping.as_ptr(), NV, d.as_ptr()),
        );
        let far = [1e308; NV];
        refused(
            "set_posture(1e308)",
            imp_cartesian_set_posture(law, far.as_ptr(), NV),
        );
        imp_cartesian_free(law);
        // Clipping bounds of NaN or −∞ are refused, not read as "no clipping".
        for bad in ["nan", "-inf", "-1"] {
            let json = c_json(&format!(
                r#"{{"k_t": 1, "k_o": 1, "limits": {{"max_position_error": {bad}}}}}"#
            ));
            refused(
                "max_position_error",
                imp_cartesian_new(model, json.as_ptr(), &mut law),
            );
        }
        // What a JSON text can get wrong, each refused naming what.
        for (bad, names) in [
            (r#"{"k_t": 1, "k_o": 1, "k_q": 2}"#, "k_q"),
            (r#"{"k_t": 1}"#, "k_o"),
            (r#"{"k_t": "stiff", "k_o": 1}"#, "[N/m]"),
            (r#"{"k_t": true, "k_o": 1}"#, "k_t"),
            (r#"{"k_t": [1, 2], "k_o": 1}"#, "k_t"),
            (r#"{"k_t": 1, "k_o": 1, "frame": -1}"#, "frame"),
            (
                r#"{"k_t": 1, "k_o": 1, "limits": {"non_finite": "ignore"}}"#,
                "non_finite",
            ),
            (r#"[1, 2]"#, "params"),
            ("", "params"),
            (r#"{"k_t": 1, "k_o": 1"#, "params"),
        ] {
            let json = c_json(bad);
            let status = imp_cartesian_new(model, json.as_ptr(), &mut law);
            refused(bad, status);
            assert!(message().contains(names), "{bad}: {}", message());
        }
        let deep = c_json(&("[".repeat(100_000) + &"]".repeat(100_000)));
        refused("nesting", imp_cartesian_new(model, deep.as_ptr(), &mut law));
        refused(
            "null params",
            imp_cartesian_new(model, std::ptr::null(), &mut law),
        );
        let invalid_utf8 = [b'{', 0xff, b'}', 0];
        refused(
            "invalid UTF-8",
            imp_cartesian_new(model, invalid_utf8.as_ptr().cast(), &mut law),
        );
        // Hogan's check dt NaN or negative does not skip the stability check.
        for bad in ["nan", "-1e-3", "0"] {
            let json = c_json(&format!(r#"{{"mass": 1, "stiffness": 1, "dt": {bad}}}"#));
            let mut hogan = std::ptr::null_mut();
            refused("dt", imp_hogan_new(model, json.as_ptr(), &mut hogan));
        }
        // S4's hold pose NaN.
        let mut nan = Case::pose(&clean.hold);
        nan.position[1] = f64::NAN;
        let json = c_json(
            r#"{"alpha": 1e-4, "h0": 0.25, "omega_f": 6, "stiffness": 2000, "mass": 5,
                "damping_ratio": 0.5, "min_force": 0.1}"#,
        );
        let mut s4 = std::ptr::null_mut();
        assert_eq!(
            imp_adaptive_force_new(model, json.as_ptr(), &mut s4),
            ImpStatus::Ok,
            "{}",
            message()
        );
        refused(
            "set_hold_pose(NaN)",
            imp_adaptive_force_set_hold_pose(s4, &nan),
        );
        imp_adaptive_force_free(s4);
        // Trajectories: NaN poses and NaN times.
        let start = Case::pose(&clean.pose);
        let mut traj = std::ptr::null_mut();
        refused(
            "trajectory NaN goal",
            imp_trajectory_new(&start, &nan, 0.0, 1.0, &mut traj),
        );
        assert_eq!(
            imp_trajectory_new(&start, &start, 0.0, 1.0, &mut traj),
            ImpStatus::Ok
        );
        let mut r = clean.pose_reference();
        refused(
            "sample(NaN)",
            imp_trajectory_sample(traj, f64::NAN, &mut r, std::ptr::null_mut()),
        );
        imp_trajectory_free(traj);
        // A simulator's nv is checked against the URDF before q0 is read.
        let path = std::ffi::CString::new(URDF).unwrap();
        let q0 = [0.0; 64];
        let mut sim = std::ptr::null_mut();
        for nv in [usize::MAX, 1 << 28, 8, 0] {
            let s = imp_sim_new_robot(path.as_ptr(), q0.as_ptr(), nv, 0.0, &mut sim);
            assert_eq!(s, ImpStatus::DimensionMismatch, "nv = {nv}: {}", message());
        }
        assert_eq!(
            imp_sim_new_robot(path.as_ptr(), q0.as_ptr(), NV, 0.0, &mut sim),
            ImpStatus::Ok
        );
        imp_sim_free(sim);
    }
    unsafe { imp_model_free(model) };
}

/// The simulator through the ABI: every joint of `q0`, the time step and every commanded
/// torque at every extreme value. Each call is OK or typed (a non-finite or runaway state is
/// `IMP_STATUS_DIVERGED`, never a panic), and a state read back with OK is finite.
#[test]
fn the_simulator_takes_every_extreme_typed_or_ok() {
    let path = std::ffi::CString::new(URDF).unwrap();
    let mut problems = Vec::new();
    let mut probe = Probe {
        what: "sim",
        problems: &mut problems,
    };
    let mut cases = 0;
    // (q0, dt, torque) with one of them extreme at a time.
    let mut inputs = Vec::new();
    for v in VALUES {
        inputs.push((Some((0usize, v)), 1e-3, None));
        inputs.push((Some((NV - 1, v)), 1e-3, None));
        inputs.push((None, v, None));
        for j in 0..NV {
            inputs.push((None, 1e-3, Some((j, v))));
        }
    }
    for (q_bad, dt, tau_bad) in inputs {
        cases += 1;
        let mut q0 = Q;
        if let Some((j, v)) = q_bad {
            q0[j] = v;
        }
        let mut sim = std::ptr::null_mut();
        let s = unsafe { imp_sim_new_robot(path.as_ptr(), q0.as_ptr(), NV, dt, &mut sim) };
        if !probe.call(&format!("imp_sim_new_robot(q0 {q_bad:?}, dt {dt:e})"), s) {
            continue;
        }
        let mut tau = [0.0; NV];
        if let Some((j, v)) = tau_bad {
            tau[j] = v;
        }
        let what = format!("q0 {q_bad:?}, dt {dt:e}, tau {tau_bad:?}");
        let s = unsafe { imp_sim_set_torques(sim, tau.as_ptr(), NV) };
        probe.call(&format!("imp_sim_set_torques({what})"), s);
        for _ in 0..5 {
            let s = unsafe { imp_sim_step(sim) };
            if s == ImpStatus::Diverged {
                assert!(!message().is_empty());
                break;
            }
            if !probe.call(&format!("imp_sim_step({what})"), s) {
                break;
            }
            let (mut q, mut qd) = ([0.0; NV], [0.0; NV]);
            let s = unsafe {
                imp_sim_read_state(
                    sim,
                    q.as_mut_ptr(),
                    qd.as_mut_ptr(),
                    NV,
                    std::ptr::null_mut(),
                )
            };
            if probe.call(&format!("imp_sim_read_state({what})"), s)
                && !q.iter().chain(&qd).all(|x| x.is_finite())
            {
                probe
                    .problems
                    .push(format!("sim {what}: a non-finite state after an OK step"));
            }
        }
        unsafe { imp_sim_free(sim) };
    }
    assert!(cases > 80, "{cases}");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
