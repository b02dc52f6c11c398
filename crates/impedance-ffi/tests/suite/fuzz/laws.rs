//! The fuzz's detectors (`Probe`) and one run of each law on a case.

use super::case::{c_json, num, nums, rows, Case, Law, NV};
use impedance_ffi::*;
use std::ffi::CStr;

pub(super) fn message() -> String {
    unsafe { CStr::from_ptr(imp_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// What one law's run saw, appended to `problems`.
pub(super) struct Probe<'a> {
    pub(super) what: &'a str,
    pub(super) problems: &'a mut Vec<String>,
}

impl Probe<'_> {
    /// OK → true; a typed status with a message → false; INTERNAL or no message → a problem.
    pub(super) fn call(&mut self, call: &str, status: ImpStatus) -> bool {
        if status == ImpStatus::Ok {
            return true;
        }
        let msg = message();
        if status == ImpStatus::Internal || msg.is_empty() {
            self.problems.push(format!(
                "{}: {call} returned {status:?} \"{msg}\"",
                self.what
            ));
        }
        false
    }

    /// An update's status and torque: OK means finite and within `effort`.
    pub(super) fn torque(
        &mut self,
        call: &str,
        status: ImpStatus,
        parts: &ImpTorqueParts,
        effort: &[f64],
    ) {
        if !self.call(call, status) {
            return;
        }
        for (j, (t, e)) in parts.total[..NV].iter().zip(effort).enumerate() {
            if !t.is_finite() || t.abs() > *e {
                self.problems.push(format!(
                    "{}: {call} torque[{j}] = {t:e} (effort limit {e:e})",
                    self.what
                ));
            }
        }
    }

    /// The first clean update after recovery: OK, finite, within the limit, not the safe torque.
    pub(super) fn recovered(&mut self, status: ImpStatus, parts: &ImpTorqueParts, effort: &[f64]) {
        let before = self.problems.len();
        self.torque("the first clean update", status, parts, effort);
        if self.problems.len() == before && (status != ImpStatus::Ok || parts.flags.safe_torque) {
            self.problems.push(format!(
                "{}: stuck after clean inputs resumed ({status:?}, flags {:?}, \"{}\")",
                self.what,
                parts.flags,
                message()
            ));
        }
    }
}

pub(super) fn parts() -> ImpTorqueParts {
    ImpTorqueParts {
        nv: 0,
        total: [0.0; IMP_MAX_NV],
        stiffness: [0.0; IMP_MAX_NV],
        damping: [0.0; IMP_MAX_NV],
        gravity: [0.0; IMP_MAX_NV],
        feedforward: [0.0; IMP_MAX_NV],
        flags: ImpSafetyFlags::default(),
    }
}

pub(super) const STEPS: usize = 3;

/// An `imp_<law>_update`.
type Update<H, R> = unsafe extern "C" fn(
    *mut H,
    *const ImpState,
    *const R,
    f64,
    *mut f64,
    usize,
    *mut ImpTorqueParts,
) -> ImpStatus;

/// What every law's run shares once the law is built: the setters on `c`, `STEPS` updates on
/// `c`'s state and `dt`, each checked; then (unless the fuzzed field is a limit, built into
/// the law) the setters on `clean` and one clean update that must show the law recovered;
/// the law freed.
///
/// # Safety
/// `law` from the matching `imp_<law>_new`, freed here.
#[allow(clippy::too_many_arguments)]
unsafe fn drive<H, R>(
    law: *mut H,
    name: &str,
    c: &Case,
    clean: &Case,
    p: &mut Probe,
    setters: impl Fn(*mut H, &Case, &mut Probe),
    update: Update<H, R>,
    free: unsafe extern "C" fn(*mut H),
) {
    setters(law, c, p);
    let mut tau = [0.0; NV];
    let mut out = parts();
    for _ in 0..STEPS {
        let s = update(
            law,
            &c.state(),
            std::ptr::null(),
            c.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.torque(name, s, &out, &c.effort);
    }
    if c.effort == clean.effort && c.clip == clean.clip && c.max_rate == clean.max_rate {
        setters(law, clean, p);
        let s = update(
            law,
            &clean.state(),
            std::ptr::null(),
            clean.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.recovered(s, &out, &clean.effort);
    }
    free(law);
}

/// S0: build, setters, reference, `STEPS` updates; then clean setters and reference, one update.
pub(super) unsafe fn cartesian(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
    let k = &c.cart_stiffness;
    let params = c_json(&format!(
        r#"{{"k_t": {}, "k_o": {}, "k_c": {}, "stiffness_frame": {}, "joint_damping": {},
            "cartesian_damping": {}, "setpoint_time_constant": {},
            "tank": {{"initial": {}, "floor": {}, "max": {}, "fade": {}}},
            "posture_stiffness": {}, "posture_damping": {}, "posture": {}, "limits": {}}}"#,
        rows(&k[..9]),
        rows(&k[9..18]),
        rows(&k[18..]),
        nums(&c.cart_frame),
        nums(&c.joint_damping),
        nums(&c.cart_damping),
        num(c.setpoint_tc),
        num(c.tank[0]),
        num(c.tank[1]),
        num(c.tank[2]),
        num(c.tank[3]),
        nums(&c.posture[0]),
        nums(&c.posture[1]),
        nums(&c.posture[2]),
        c.limits()
    ));
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_cartesian_new",
        imp_cartesian_new(model, params.as_ptr(), &mut law),
    ) {
        return;
    }
    let setters = |law, c: &Case, p: &mut Probe| {
        let frame = ImpStiffnessFrame {
            kind: IMP_STIFFNESS_FRAME_USER,
            quaternion: [
                c.set_frame[0],
                c.set_frame[1],
                c.set_frame[2],
                c.set_frame[3],
            ],
        };
        let payload = c.payload();
        let calls = [
            (
                "set_stiffness",
                imp_cartesian_set_stiffness(law, &Case::stiffness(&c.set_stiffness)),
            ),
            (
                "set_stiffness_frame",
                imp_cartesian_set_stiffness_frame(law, &frame, c.set_frame[4]),
            ),
            (
                "set_damping",
                imp_cartesian_set_damping(
                    law,
                    c.set_joint_damping.as_ptr(),
                    NV,
                    c.set_cart_damping.as_ptr(),
                ),
            ),
            (
                "set_posture",
                imp_cartesian_set_posture(law, c.set_posture.as_ptr(), NV),
            ),
            ("set_payload", imp_cartesian_set_payload(law, &payload)),
            (
                "set_reference",
                imp_cartesian_set_reference(law, &c.pose_reference()),
            ),
        ];
        for (name, status) in calls {
            p.call(name, status);
        }
    };
    drive(
        law,
        "imp_cartesian_update",
        c,
        clean,
        p,
        setters,
        imp_cartesian_update,
        imp_cartesian_free,
    );
}

pub(super) unsafe fn hogan(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
    let (g, x) = (&c.hogan_gains, &c.hogan_scalars);
    let params = c_json(&format!(
        r#"{{"mass": {}, "damping": {}, "stiffness": {}, "inverse_threshold": {},
            "inverse_max_damping": {}, "nullspace_damping": {}, "dt": {}, "limits": {}}}"#,
        nums(&g[..6]),
        nums(&g[6..12]),
        nums(&g[12..]),
        num(x[0]),
        num(x[1]),
        num(x[2]),
        num(x[3]),
        c.limits()
    ));
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_hogan_new",
        imp_hogan_new(model, params.as_ptr(), &mut law),
    ) {
        return;
    }
    let setters = |law, c: &Case, p: &mut Probe| {
        let reference = ImpHoganReference {
            pose: Case::pose(&c.pose),
            twist: Case::twist(&c.twist),
            acceleration: Case::twist(&c.accel),
            force: Case::wrench(&c.hogan_force),
        };
        let payload = c.payload();
        p.call(
            "set_stiffness",
            imp_hogan_set_stiffness(law, c.hogan_set_stiffness.as_ptr()),
        );
        p.call("set_payload", imp_hogan_set_payload(law, &payload));
        p.call("set_reference", imp_hogan_set_reference(law, &reference));
    };
    drive(
        law,
        "imp_hogan_update",
        c,
        clean,
        p,
        setters,
        imp_hogan_update,
        imp_hogan_free,
    );
}

pub(super) unsafe fn joint_pid(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
    let gains = |c: &Case| ImpJointPidGains {
        kp: c.pid[0].as_ptr(),
        ki: c.pid[1].as_ptr(),
        kd: c.pid[2].as_ptr(),
        nv: NV,
        integral_limit: c.integral_limit,
        derivative_on_measurement: false,
        gravity_compensation: true,
    };
    let params = c_json(&format!(
        r#"{{"kp": {}, "ki": {}, "kd": {}, "integral_limit": {}, "limits": {}}}"#,
        nums(&c.pid[0]),
        nums(&c.pid[1]),
        nums(&c.pid[2]),
        num(c.integral_limit),
        c.limits()
    ));
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_joint_pid_new",
        imp_joint_pid_new(model, params.as_ptr(), &mut law),
    ) {
        return;
    }
    let setters = |law, c: &Case, p: &mut Probe| {
        let reference = ImpJointReference {
            q: c.joint_ref[0].as_ptr(),
            qd: c.joint_ref[1].as_ptr(),
            nv: NV,
        };
        let payload = c.payload();
        p.call("set_gains", imp_joint_pid_set_gains(law, &gains(c)));
        p.call("set_payload", imp_joint_pid_set_payload(law, &payload));
        p.call(
            "set_reference",
            imp_joint_pid_set_reference(law, &reference),
        );
    };
    drive(
        law,
        "imp_joint_pid_update",
        c,
        clean,
        p,
        setters,
        imp_joint_pid_update,
        imp_joint_pid_free,
    );
}

pub(super) unsafe fn adaptive(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
    let s4 = &c.s4;
    let params = c_json(&format!(
        r#"{{"alpha": {}, "h0": {}, "omega_f": {}, "stiffness": {}, "mass": {},
            "damping_ratio": {}, "rotational_stiffness": {}, "rotational_damping": {},
            "force_axes": [true, false, false], "min_force": {}, "joint_damping": {},
            "limits": {}}}"#,
        num(s4[0]),
        num(s4[1]),
        num(s4[2]),
        nums(&s4[3..6]),
        nums(&s4[6..9]),
        num(s4[9]),
        nums(&s4[10..13]),
        nums(&s4[13..16]),
        num(s4[16]),
        num(s4[17]),
        c.limits()
    ));
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_adaptive_force_new",
        imp_adaptive_force_new(model, params.as_ptr(), &mut law),
    ) {
        return;
    }
    let setters = |law, c: &Case, p: &mut Probe| {
        let reference = ImpForceReference {
            force: c.force_ref,
            hold: false,
        };
        let payload = c.payload();
        p.call(
            "set_hold_pose",
            imp_adaptive_force_set_hold_pose(law, &Case::pose(&c.hold)),
        );
        p.call("set_payload", imp_adaptive_force_set_payload(law, &payload));
        p.call(
            "set_reference",
            imp_adaptive_force_set_reference(law, &reference),
        );
    };
    drive(
        law,
        "imp_adaptive_force_update",
        c,
        clean,
        p,
        setters,
        imp_adaptive_force_update,
        imp_adaptive_force_free,
    );
}

pub(super) type Runner = unsafe fn(*const ImpModel, &Case, &Case, &mut Probe);

pub(super) const LAWS: [(Law, &str, Runner); 4] = [
    (Law::Cartesian, "cartesian", cartesian),
    (Law::Hogan, "hogan", hogan),
    (Law::JointPid, "joint_pid", joint_pid),
    (Law::Adaptive, "adaptive_force", adaptive),
];
