//! The inputs the fuzz varies: every law's clean case and its fields by name.

use impedance_ffi::*;

pub(super) const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../urdf/kinova_gen3.urdf");
pub(super) const NV: usize = 7;
pub(super) const VALUES: [f64; 10] = [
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
pub(super) struct Case {
    // Safety limits (shared by the laws).
    pub(super) effort: [f64; NV],
    pub(super) max_rate: [f64; NV],
    pub(super) clip: [f64; 2],
    // S0 Cartesian impedance.
    pub(super) cart_stiffness: [f64; 27],
    pub(super) cart_frame: [f64; 4],
    pub(super) joint_damping: [f64; NV],
    pub(super) cart_damping: [f64; 6],
    pub(super) setpoint_tc: f64,
    pub(super) tank: [f64; 4],
    pub(super) posture: [[f64; NV]; 3],
    // Its run-time setters.
    pub(super) set_stiffness: [f64; 27],
    pub(super) set_frame: [f64; 5],
    pub(super) set_joint_damping: [f64; NV],
    pub(super) set_cart_damping: [f64; 6],
    pub(super) set_posture: [f64; NV],
    pub(super) payload: [f64; 13],
    // S1 Hogan.
    pub(super) hogan_gains: [f64; 18],
    pub(super) hogan_scalars: [f64; 4],
    pub(super) hogan_set_stiffness: [f64; 6],
    // Joint PID.
    pub(super) pid: [[f64; NV]; 3],
    pub(super) integral_limit: f64,
    // S4 adaptive force tracking.
    pub(super) s4: [f64; 19],
    pub(super) hold: [f64; 7],
    // References and the measured state.
    pub(super) pose: [f64; 7],
    pub(super) twist: [f64; 6],
    pub(super) accel: [f64; 6],
    pub(super) hogan_force: [f64; 6],
    pub(super) joint_ref: [[f64; NV]; 2],
    pub(super) force_ref: [f64; 3],
    pub(super) q: [f64; NV],
    pub(super) qd: [f64; NV],
    pub(super) wrench: [f64; 6],
    pub(super) dt: f64,
}

pub(super) const Q: [f64; NV] = [0.3, 0.5, 2.9, -2.0, 0.4, 0.7, 1.2];

pub(super) fn diag(a: f64, b: f64) -> [f64; 27] {
    let mut k = [0.0; 27];
    for i in 0..3 {
        k[4 * i] = a;
        k[9 + 4 * i] = b;
    }
    k
}

impl Case {
    pub(super) fn clean(tip: ImpPose) -> Case {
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

    pub(super) fn pose(p: &[f64]) -> ImpPose {
        ImpPose {
            position: [p[0], p[1], p[2]],
            quaternion: [p[3], p[4], p[5], p[6]],
        }
    }

    pub(super) fn twist(v: &[f64]) -> ImpTwist {
        ImpTwist {
            linear: [v[0], v[1], v[2]],
            angular: [v[3], v[4], v[5]],
        }
    }

    pub(super) fn wrench(v: &[f64]) -> ImpWrench {
        ImpWrench {
            force: [v[0], v[1], v[2]],
            torque: [v[3], v[4], v[5]],
        }
    }

    /// The safety limits as the `"limits"` object of a law's JSON parameters.
    pub(super) fn limits(&self) -> String {
        format!(
            r#"{{"effort": {}, "max_rate": {}, "max_position_error": {}, "max_orientation_error": {}}}"#,
            nums(&self.effort),
            nums(&self.max_rate),
            num(self.clip[0]),
            num(self.clip[1])
        )
    }

    pub(super) fn state(&self) -> ImpState {
        ImpState {
            q: self.q.as_ptr(),
            qd: self.qd.as_ptr(),
            nv: NV,
            wrench: Case::wrench(&self.wrench),
        }
    }

    pub(super) fn stiffness(k: &[f64; 27]) -> ImpStiffness {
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

    pub(super) fn payload(&self) -> ImpPayload {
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

    pub(super) fn pose_reference(&self) -> ImpPoseReference {
        ImpPoseReference {
            pose: Case::pose(&self.pose),
            twist: Case::twist(&self.twist),
            acceleration: Case::twist(&self.accel),
        }
    }
}

/// A number in a JSON text as a C caller's `printf("%g")` would write it: finite numbers as
/// JSON numbers, NaN and ±∞ as the `nan`/`inf` tokens JSON does not have (which the ABI must
/// refuse with a typed status, as it would the caller's).
pub(super) fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:e}")
    }
}

/// Numbers as a JSON array (see [`num`]).
pub(super) fn nums(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// A 3 × 3 block of 9 numbers (row-major) as a JSON array of rows.
pub(super) fn rows(v: &[f64]) -> String {
    format!(
        "[{}, {}, {}]",
        nums(&v[..3]),
        nums(&v[3..6]),
        nums(&v[6..9])
    )
}

/// A JSON text as the C string the ABI takes.
pub(super) fn c_json(text: &str) -> std::ffi::CString {
    std::ffi::CString::new(text).unwrap()
}

/// One field of [`Case`], by name, as a mutable slot.
pub(super) struct Field {
    pub(super) name: String,
    pub(super) law: Law,
    pub(super) slot: Box<dyn Fn(&mut Case) -> &mut f64>,
}

#[derive(Clone, Copy, PartialEq, Debug)]
pub(super) enum Law {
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

pub(super) fn all_fields() -> Vec<Field> {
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
        "params.k_t, k_o, k_c": 27 => |c, i| c.cart_stiffness[i],
        "params.stiffness_frame (quaternion)": 4 => |c, i| c.cart_frame[i],
        "params.joint_damping": NV => |c, i| c.joint_damping[i],
        "params.cartesian_damping": 6 => |c, i| c.cart_damping[i],
        "params.setpoint_time_constant": 1 => |c, _i| c.setpoint_tc,
        "params.tank(initial, floor, max, fade)": 4 => |c, i| c.tank[i],
        "params.posture_stiffness": NV => |c, i| c.posture[0][i],
        "params.posture_damping": NV => |c, i| c.posture[1][i],
        "params.posture": NV => |c, i| c.posture[2][i],
        "set_stiffness": 27 => |c, i| c.set_stiffness[i],
        "set_stiffness_frame(quaternion, duration)": 5 => |c, i| c.set_frame[i],
        "set_damping.joint": NV => |c, i| c.set_joint_damping[i],
        "set_damping.cartesian": 6 => |c, i| c.set_cart_damping[i],
        "set_posture": NV => |c, i| c.set_posture[i],
        "reference.pose": 7 => |c, i| c.pose[i],
        "reference.twist": 6 => |c, i| c.twist[i],
        "reference.acceleration": 6 => |c, i| c.accel[i],
    );
    fields!(f, Law::Hogan,
        "params.mass, damping, stiffness": 18 => |c, i| c.hogan_gains[i],
        "params.(inverse_threshold, inverse_max_damping, nullspace_damping, dt)": 4 => |c, i| c.hogan_scalars[i],
        "set_stiffness": 6 => |c, i| c.hogan_set_stiffness[i],
        "reference.pose": 7 => |c, i| c.pose[i],
        "reference.twist": 6 => |c, i| c.twist[i],
        "reference.acceleration": 6 => |c, i| c.accel[i],
        "reference.force": 6 => |c, i| c.hogan_force[i],
    );
    fields!(f, Law::JointPid,
        "params.kp / set_gains.kp": NV => |c, i| c.pid[0][i],
        "params.ki / set_gains.ki": NV => |c, i| c.pid[1][i],
        "params.kd / set_gains.kd": NV => |c, i| c.pid[2][i],
        "params.integral_limit / set_gains": 1 => |c, _i| c.integral_limit,
        "reference.q": NV => |c, i| c.joint_ref[0][i],
        "reference.qd": NV => |c, i| c.joint_ref[1][i],
    );
    fields!(f, Law::Adaptive,
        "params(alpha, h0, omega_f, stiffness, mass, damping_ratio, rot. stiffness, rot. damping, min_force, joint_damping)": 18 => |c, i| c.s4[i],
        "set_hold_pose": 7 => |c, i| c.hold[i],
        "reference.force": 3 => |c, i| c.force_ref[i],
    );
    f
}
