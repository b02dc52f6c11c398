//! The fuzz's detectors (`Probe`) and one run of each law on a case.

use super::case::{Case, Law, NV};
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
    let mut config = std::mem::zeroed::<ImpCartesianConfig>();
    imp_cartesian_config_default(&mut config);
    config.stiffness = Case::stiffness(&c.cart_stiffness);
    config.stiffness_frame = ImpStiffnessFrame {
        kind: IMP_STIFFNESS_FRAME_USER,
        quaternion: c.cart_frame,
    };
    config.joint_damping = c.joint_damping.as_ptr();
    config.nv = NV;
    config.cartesian_damping = c.cart_damping;
    config.setpoint_time_constant = c.setpoint_tc;
    let tank = ImpTank {
        initial: c.tank[0],
        floor: c.tank[1],
        max: c.tank[2],
        fade: c.tank[3],
    };
    let posture = ImpPosture {
        stiffness: c.posture[0].as_ptr(),
        damping: c.posture[1].as_ptr(),
        q: c.posture[2].as_ptr(),
        nv: NV,
    };
    let limits = c.limits();
    config.tank = &tank;
    config.posture = &posture;
    config.limits = &limits;
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_cartesian_new",
        imp_cartesian_new(model, &config, &mut law),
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
    let mut config = std::mem::zeroed::<ImpHoganConfig>();
    imp_hogan_config_default(&mut config);
    config.mass.copy_from_slice(&c.hogan_gains[..6]);
    config.damping.copy_from_slice(&c.hogan_gains[6..12]);
    config.stiffness.copy_from_slice(&c.hogan_gains[12..]);
    config.threshold = c.hogan_scalars[0];
    config.max_damping = c.hogan_scalars[1];
    config.nullspace_damping = c.hogan_scalars[2];
    config.check_dt = c.hogan_scalars[3];
    let limits = c.limits();
    config.limits = &limits;
    let mut law = std::ptr::null_mut();
    if !p.call("imp_hogan_new", imp_hogan_new(model, &config, &mut law)) {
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
    let limits = c.limits();
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_joint_pid_new",
        imp_joint_pid_new(model, &gains(c), &limits, &mut law),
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
    let limits = c.limits();
    let config = ImpAdaptiveForceConfig {
        frame: IMP_EE_FRAME,
        alpha: s4[0],
        h0: s4[1],
        omega_f: s4[2],
        stiffness: [s4[3], s4[4], s4[5]],
        mass: [s4[6], s4[7], s4[8]],
        damping_ratio: s4[9],
        rotational_stiffness: [s4[10], s4[11], s4[12]],
        rotational_damping: [s4[13], s4[14], s4[15]],
        force_axes: [true, false, false],
        min_force: s4[16],
        joint_damping: s4[17],
        limits: &limits,
    };
    let mut law = std::ptr::null_mut();
    if !p.call(
        "imp_adaptive_force_new",
        imp_adaptive_force_new(model, &config, &mut law),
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
