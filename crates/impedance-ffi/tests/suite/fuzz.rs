//! Field fuzz of the C ABI: every floating-point field a caller hands a law (configuration,
//! run-time setters, reference, measured state, `dt`, payload, safety limits) is set in turn
//! to NaN, ±∞, ±1e308, ±denormal, −0 and −1 while every other field stays clean. Each call
//! must return `IMP_STATUS_OK` or a typed status with a message (never `INTERNAL`, the mark of
//! a caught panic); every torque returned with OK is finite and within the effort limit in
//! force; and once clean inputs resume (clean setters, reference and state) the first
//! update is OK, finite and not the safe torque — no law stays stuck.
//!
//! `planted_violations_are_reported` shows the fuzz can fail: its detectors, fed what a broken
//! law would return, report every kind of violation.

use impedance_ffi::*;
use std::ffi::CStr;

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../urdf/kinova_gen3.urdf");
const NV: usize = 7;
const VALUES: [f64; 10] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    5e-324,
    -5e-324,
    -0.0,
    -1.0,
    f64::MIN_POSITIVE,
];

/// Every input of every law, clean unless one field was set to a fuzz value.
#[derive(Clone)]
struct Case {
    // Safety limits (shared by the laws).
    effort: [f64; NV],
    max_rate: [f64; NV],
    clip: [f64; 2],
    // S0 Cartesian impedance.
    cart_stiffness: [f64; 27],
    cart_frame: [f64; 4],
    joint_damping: [f64; NV],
    cart_damping: [f64; 6],
    setpoint_tc: f64,
    tank: [f64; 4],
    posture: [[f64; NV]; 3],
    // Its run-time setters.
    set_stiffness: [f64; 27],
    set_frame: [f64; 5],
    set_joint_damping: [f64; NV],
    set_cart_damping: [f64; 6],
    set_posture: [f64; NV],
    payload: [f64; 13],
    // S1 Hogan.
    hogan_gains: [f64; 18],
    hogan_scalars: [f64; 4],
    hogan_set_stiffness: [f64; 6],
    // Joint PID.
    pid: [[f64; NV]; 3],
    integral_limit: f64,
    // S4 adaptive force tracking.
    s4: [f64; 19],
    hold: [f64; 7],
    // References and the measured state.
    pose: [f64; 7],
    twist: [f64; 6],
    accel: [f64; 6],
    hogan_force: [f64; 6],
    joint_ref: [[f64; NV]; 2],
    force_ref: [f64; 3],
    q: [f64; NV],
    qd: [f64; NV],
    wrench: [f64; 6],
    dt: f64,
}

const Q: [f64; NV] = [0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2];

fn diag(a: f64, b: f64) -> [f64; 27] {
    let mut k = [0.0; 27];
    for i in 0..3 {
        k[4 * i] = a;
        k[9 + 4 * i] = b;
    }
    k
}

impl Case {
    fn clean(tip: ImpPose) -> Case {
        let mut payload = [0.0; 13];
        payload[0] = 0.5;
        payload[3] = 0.02;
        for i in 0..3 {
            payload[4 + 4 * i] = 1e-3;
        }
        let mut pose = [0.0; 7];
        pose[..3].copy_from_slice(&tip.position);
        pose[0] += 0.03;
        pose[3..].copy_from_slice(&tip.quaternion);
        let mut hold = pose;
        hold[2] -= 0.01;
        let mut s4 = [0.0; 19];
        s4[..3].copy_from_slice(&[1e-4, 0.25, 6.0]);
        s4[3..6].copy_from_slice(&[2000.0; 3]);
        s4[6..9].copy_from_slice(&[5.0; 3]);
        s4[9] = 0.5;
        s4[10..13].copy_from_slice(&[50.0; 3]);
        s4[13..16].copy_from_slice(&[2.0; 3]);
        s4[16] = 0.1;
        s4[17] = 0.1;
        s4[18] = 0.0; // unused slot keeps the array length a round 19
        let mut hogan_gains = [0.0; 18];
        hogan_gains[..6].copy_from_slice(&[2.0, 2.0, 2.0, 0.1, 0.1, 0.1]);
        hogan_gains[6..12].copy_from_slice(&[60.0, 60.0, 60.0, 3.0, 3.0, 3.0]);
        hogan_gains[12..].copy_from_slice(&[400.0, 400.0, 400.0, 20.0, 20.0, 20.0]);
        Case {
            effort: [39.0, 39.0, 39.0, 39.0, 9.0, 9.0, 9.0],
            max_rate: [1e4; NV],
            clip: [0.1, 0.5],
            cart_stiffness: diag(500.0, 30.0),
            cart_frame: [0.0, 0.0, 0.0, 1.0],
            joint_damping: [0.5; NV],
            cart_damping: [40.0, 40.0, 40.0, 2.0, 2.0, 2.0],
            setpoint_tc: 0.05,
            tank: [5.0, 0.1, 10.0, 0.5],
            posture: [[2.0; NV], [0.3; NV], Q],
            set_stiffness: diag(700.0, 40.0),
            set_frame: [0.0, 0.0, 0.382_683_432_365_09, 0.923_879_532_511_286_7, 0.0],
            set_joint_damping: [0.4; NV],
            set_cart_damping: [30.0, 30.0, 30.0, 1.5, 1.5, 1.5],
            set_posture: [0.2, 0.4, 2.8, -1.9, 0.3, 0.6, 1.1],
            payload,
            hogan_gains,
            hogan_scalars: [0.02, 0.05, 1.0, 1e-3],
            hogan_set_stiffness: [300.0, 300.0, 300.0, 15.0, 15.0, 15.0],
            pid: [[50.0; NV], [1.0; NV], [2.0; NV]],
            integral_limit: 5.0,
            s4,
            hold,
            pose,
            twist: [0.01, 0.0, 0.0, 0.0, 0.0, 0.02],
            accel: [0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
            hogan_force: [1.0, 0.0, -2.0, 0.0, 0.0, 0.0],
            joint_ref: [[0.25, 0.45, 2.85, -1.95, 0.35, 0.65, 1.15], [0.0; NV]],
            force_ref: [5.0, 0.0, 0.0],
            q: Q,
            qd: [0.1, -0.2, 0.3, 0.0, 0.1, -0.1, 0.2],
            wrench: [1.0, 0.0, -2.0, 0.0, 0.1, 0.0],
            dt: 1e-3,
        }
    }

    fn pose(p: &[f64]) -> ImpPose {
        ImpPose {
            position: [p[0], p[1], p[2]],
            quaternion: [p[3], p[4], p[5], p[6]],
        }
    }

    fn twist(v: &[f64]) -> ImpTwist {
        ImpTwist {
            linear: [v[0], v[1], v[2]],
            angular: [v[3], v[4], v[5]],
        }
    }

    fn wrench(v: &[f64]) -> ImpWrench {
        ImpWrench {
            force: [v[0], v[1], v[2]],
            torque: [v[3], v[4], v[5]],
        }
    }

    fn limits(&self) -> ImpSafetyLimits {
        ImpSafetyLimits {
            effort: self.effort.as_ptr(),
            max_rate: self.max_rate.as_ptr(),
            nv: NV,
            max_position_error: self.clip[0],
            max_orientation_error: self.clip[1],
            nan_policy: IMP_NAN_POLICY_SAFE_TORQUE,
        }
    }

    fn state(&self) -> ImpState {
        ImpState {
            q: self.q.as_ptr(),
            qd: self.qd.as_ptr(),
            nv: NV,
            wrench: Case::wrench(&self.wrench),
        }
    }

    fn stiffness(k: &[f64; 27]) -> ImpStiffness {
        let mut s = ImpStiffness {
            translational: [0.0; 9],
            rotational: [0.0; 9],
            coupling: [0.0; 9],
        };
        s.translational.copy_from_slice(&k[..9]);
        s.rotational.copy_from_slice(&k[9..18]);
        s.coupling.copy_from_slice(&k[18..]);
        s
    }

    fn payload(&self) -> ImpPayload {
        let mut inertia = [0.0; 9];
        inertia.copy_from_slice(&self.payload[4..]);
        ImpPayload {
            frame: IMP_EE_FRAME,
            mass: self.payload[0],
            com: [self.payload[1], self.payload[2], self.payload[3]],
            inertia,
            firmware_compensates_gravity: false,
        }
    }

    fn pose_reference(&self) -> ImpPoseReference {
        ImpPoseReference {
            pose: Case::pose(&self.pose),
            twist: Case::twist(&self.twist),
        }
    }
}

/// One field of [`Case`], by name, as a mutable slot.
struct Field {
    name: String,
    law: Law,
    slot: Box<dyn Fn(&mut Case) -> &mut f64>,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Law {
    Cartesian,
    Hogan,
    JointPid,
    Adaptive,
    /// Used by every law (limits, state, dt, payload).
    All,
}

macro_rules! fields {
    ($out:ident, $law:expr, $( $name:literal : $len:expr => |$c:ident, $i:ident| $place:expr ),* $(,)?) => {
        $( for k in 0..$len {
            $out.push(Field {
                name: if $len == 1 { $name.to_string() } else { format!("{}[{}]", $name, k) },
                law: $law,
                slot: Box::new(move |$c: &mut Case| { let $i = k; &mut $place }),
            });
        } )*
    };
}

fn all_fields() -> Vec<Field> {
    let mut f = Vec::new();
    fields!(f, Law::All,
        "limits.effort": NV => |c, i| c.effort[i],
        "limits.max_rate": NV => |c, i| c.max_rate[i],
        "limits.max_position_error": 1 => |c, _i| c.clip[0],
        "limits.max_orientation_error": 1 => |c, _i| c.clip[1],
        "payload(mass, com, inertia)": 13 => |c, i| c.payload[i],
        "state.q": NV => |c, i| c.q[i],
        "state.qd": NV => |c, i| c.qd[i],
        "state.wrench": 6 => |c, i| c.wrench[i],
        "dt": 1 => |c, _i| c.dt,
    );
    fields!(f, Law::Cartesian,
        "config.stiffness": 27 => |c, i| c.cart_stiffness[i],
        "config.stiffness_frame.quaternion": 4 => |c, i| c.cart_frame[i],
        "config.joint_damping": NV => |c, i| c.joint_damping[i],
        "config.cartesian_damping": 6 => |c, i| c.cart_damping[i],
        "config.setpoint_time_constant": 1 => |c, _i| c.setpoint_tc,
        "config.tank(initial, floor, max, fade)": 4 => |c, i| c.tank[i],
        "config.posture.stiffness": NV => |c, i| c.posture[0][i],
        "config.posture.damping": NV => |c, i| c.posture[1][i],
        "config.posture.q": NV => |c, i| c.posture[2][i],
        "set_stiffness": 27 => |c, i| c.set_stiffness[i],
        "set_stiffness_frame(quaternion, duration)": 5 => |c, i| c.set_frame[i],
        "set_damping.joint": NV => |c, i| c.set_joint_damping[i],
        "set_damping.cartesian": 6 => |c, i| c.set_cart_damping[i],
        "set_posture": NV => |c, i| c.set_posture[i],
        "reference.pose": 7 => |c, i| c.pose[i],
        "reference.twist": 6 => |c, i| c.twist[i],
    );
    fields!(f, Law::Hogan,
        "config.mass, damping, stiffness": 18 => |c, i| c.hogan_gains[i],
        "config.(threshold, max_damping, nullspace_damping, check_dt)": 4 => |c, i| c.hogan_scalars[i],
        "set_stiffness": 6 => |c, i| c.hogan_set_stiffness[i],
        "reference.pose": 7 => |c, i| c.pose[i],
        "reference.twist": 6 => |c, i| c.twist[i],
        "reference.acceleration": 6 => |c, i| c.accel[i],
        "reference.force": 6 => |c, i| c.hogan_force[i],
    );
    fields!(f, Law::JointPid,
        "gains.kp": NV => |c, i| c.pid[0][i],
        "gains.ki": NV => |c, i| c.pid[1][i],
        "gains.kd": NV => |c, i| c.pid[2][i],
        "gains.integral_limit": 1 => |c, _i| c.integral_limit,
        "reference.q": NV => |c, i| c.joint_ref[0][i],
        "reference.qd": NV => |c, i| c.joint_ref[1][i],
    );
    fields!(f, Law::Adaptive,
        "config(alpha, h0, omega_f, stiffness, mass, damping_ratio, rot. stiffness, rot. damping, min_force, joint_damping)": 18 => |c, i| c.s4[i],
        "set_hold_pose": 7 => |c, i| c.hold[i],
        "reference.force": 3 => |c, i| c.force_ref[i],
    );
    f
}

fn message() -> String {
    unsafe { CStr::from_ptr(imp_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// What one law's run saw, appended to `problems`.
struct Probe<'a> {
    what: &'a str,
    problems: &'a mut Vec<String>,
}

impl Probe<'_> {
    /// OK → true; a typed status with a message → false; INTERNAL or no message → a problem.
    fn call(&mut self, call: &str, status: ImpStatus) -> bool {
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
    fn torque(&mut self, call: &str, status: ImpStatus, parts: &ImpTorqueParts, effort: &[f64]) {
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
    fn recovered(&mut self, status: ImpStatus, parts: &ImpTorqueParts, effort: &[f64]) {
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

fn parts() -> ImpTorqueParts {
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

const STEPS: usize = 3;

/// S0: build, setters, reference, `STEPS` updates; then clean setters and reference, one update.
unsafe fn cartesian(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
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
    setters(law, c, p);
    let mut tau = [0.0; NV];
    let mut out = parts();
    for _ in 0..STEPS {
        let s = imp_cartesian_update(
            law,
            &c.state(),
            std::ptr::null(),
            c.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.torque("imp_cartesian_update", s, &out, &c.effort);
    }
    if c.effort == clean.effort && c.clip == clean.clip && c.max_rate == clean.max_rate {
        setters(law, clean, p);
        let s = imp_cartesian_update(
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
    imp_cartesian_free(law);
}

unsafe fn hogan(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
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
    setters(law, c, p);
    let mut tau = [0.0; NV];
    let mut out = parts();
    for _ in 0..STEPS {
        let s = imp_hogan_update(
            law,
            &c.state(),
            std::ptr::null(),
            c.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.torque("imp_hogan_update", s, &out, &c.effort);
    }
    if c.effort == clean.effort && c.clip == clean.clip && c.max_rate == clean.max_rate {
        setters(law, clean, p);
        let s = imp_hogan_update(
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
    imp_hogan_free(law);
}

unsafe fn joint_pid(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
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
    setters(law, c, p);
    let mut tau = [0.0; NV];
    let mut out = parts();
    for _ in 0..STEPS {
        let s = imp_joint_pid_update(
            law,
            &c.state(),
            std::ptr::null(),
            c.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.torque("imp_joint_pid_update", s, &out, &c.effort);
    }
    if c.effort == clean.effort && c.clip == clean.clip && c.max_rate == clean.max_rate {
        setters(law, clean, p);
        let s = imp_joint_pid_update(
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
    imp_joint_pid_free(law);
}

unsafe fn adaptive(model: *const ImpModel, c: &Case, clean: &Case, p: &mut Probe) {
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
    setters(law, c, p);
    let mut tau = [0.0; NV];
    let mut out = parts();
    for _ in 0..STEPS {
        let s = imp_adaptive_force_update(
            law,
            &c.state(),
            std::ptr::null(),
            c.dt,
            tau.as_mut_ptr(),
            NV,
            &mut out,
        );
        p.torque("imp_adaptive_force_update", s, &out, &c.effort);
    }
    if c.effort == clean.effort && c.clip == clean.clip && c.max_rate == clean.max_rate {
        setters(law, clean, p);
        let s = imp_adaptive_force_update(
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
    imp_adaptive_force_free(law);
}

type Runner = unsafe fn(*const ImpModel, &Case, &Case, &mut Probe);

const LAWS: [(Law, &str, Runner); 4] = [
    (Law::Cartesian, "cartesian", cartesian),
    (Law::Hogan, "hogan", hogan),
    (Law::JointPid, "joint_pid", joint_pid),
    (Law::Adaptive, "adaptive_force", adaptive),
];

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
        let mut config = std::mem::zeroed::<ImpCartesianConfig>();
        imp_cartesian_config_default(&mut config);
        let posture = ImpPosture {
            stiffness: clean.posture[0].as_ptr(),
            damping: clean.posture[1].as_ptr(),
            q: clean.posture[2].as_ptr(),
            nv: NV,
        };
        config.posture = &posture;
        let mut law = std::ptr::null_mut();
        assert_eq!(imp_cartesian_new(model, &config, &mut law), ImpStatus::Ok);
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
        for bad in [f64::NAN, f64::NEG_INFINITY] {
            let mut c = clean.clone();
            c.clip[0] = bad;
            let limits = c.limits();
            config.limits = &limits;
            refused(
                "max_position_error",
                imp_cartesian_new(model, &config, &mut law),
            );
        }
        // Hogan's check_dt NaN or negative no longer skips the stability check.
        for bad in [f64::NAN, -1e-3] {
            let mut h = std::mem::zeroed::<ImpHoganConfig>();
            imp_hogan_config_default(&mut h);
            h.check_dt = bad;
            let mut hogan = std::ptr::null_mut();
            refused("check_dt", imp_hogan_new(model, &h, &mut hogan));
        }
        // S4's hold pose NaN.
        let mut nan = Case::pose(&clean.hold);
        nan.position[1] = f64::NAN;
        let mut cfg = std::mem::zeroed::<ImpAdaptiveForceConfig>();
        cfg.frame = IMP_EE_FRAME;
        (cfg.alpha, cfg.h0, cfg.omega_f) = (1e-4, 0.25, 6.0);
        (cfg.stiffness, cfg.mass, cfg.damping_ratio) = ([2000.0; 3], [5.0; 3], 0.5);
        (cfg.min_force, cfg.force_axes) = (0.1, [true, false, false]);
        let mut s4 = std::ptr::null_mut();
        assert_eq!(
            imp_adaptive_force_new(model, &cfg, &mut s4),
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
