//! # impedance-franka
//!
//! A Franka robot (FR3 over FCI v10, Panda over FCI v5) as a robot of the real-time loop
//! ([`impedance_sim::realtime::RealtimeRobot`]), through the pure-Rust FCI client `franka-rs`:
//! any single-arm law of the core runs on it exactly as on our simulator, by changing only the
//! robot handle.
//!
//! What the Franka asks of us, and what [`Franka`] does about it:
//! * **The model.** The robot's own URDF (`GetRobotModel`, FCI v10; a Panda on FCI v5 serves
//!   none, so our `urdf/franka_panda.urdf`) or a URDF the caller names, with a fixed frame
//!   `impedance_ee` added at the flange's `F_T_EE` (the
//!   flange-to-end-effector transform the robot reports, set in Desk or by `set_ee`). The laws
//!   control that frame with **our** forward kinematics; the robot's `O_T_EE` is not used
//!   (`EE_T_K`, the stiffness frame, only matters for the robot's own wrench estimate
//!   `O_F_ext_hat_K`, which is expressed at K).
//! * **Gravity.** The Franka compensates gravity (of the arm and of the configured load)
//!   itself, so the model the laws see has none: every law's `g(q)` is zero and gravity is
//!   never added twice.
//! * **Limits.** Every command is held to the model's effort limits (the FR3's 87/12 N·m) and
//!   to FCI's torque-rate limit ([`MAX_TORQUE_RATE`], 1000 N·m/s) before it is sent; the loop
//!   stops calmly when a joint leaves its position or velocity limits.
//! * **Errors.** What the robot or `franka-rs` says becomes
//!   [`SimError::Robot`] with a [`RobotFault`]: a refused connection, a reflex, a lost link.

#![warn(missing_docs)]

pub mod cli;
pub mod identify;
mod metrics;
pub mod sim_server;

pub use metrics::{run_move, MoveLaw, MoveOptions, MoveReport};

use franka::{FrankaError, RealtimeConfig, RobotState, Torques};
use impedance_core::control::SafetyLimits;
use impedance_core::spatial::Wrench;
use impedance_core::Model;
use impedance_sim::error::RobotFault;
use impedance_sim::realtime::{Reading, RealtimeRobot, RobotSession, Tick};
use impedance_sim::{Result, SimError};
use nalgebra::{Matrix4, Rotation3, Vector3};

/// FCI's torque-rate limit [N·m/s] (libfranka's `kMaxTorqueRate`).
pub const MAX_TORQUE_RATE: f64 = 1000.0;

/// The FCI period \[s\].
pub const DT: f64 = 1e-3;

/// The name of the controlled frame added to the robot's URDF.
pub const EE_FRAME: &str = "impedance_ee";

/// Whether the connection asks for real-time scheduling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Realtime {
    /// Enforce it (libfranka's default on a real robot) on hosts other than loopback, ignore
    /// it on loopback (a simulated server on this machine).
    #[default]
    Auto,
    /// Require `SCHED_FIFO` on a real-time kernel; fail without.
    Enforce,
    /// Run without real-time scheduling.
    Ignore,
}

/// How to connect.
#[derive(Debug, Clone, Default)]
pub struct FrankaOptions {
    /// Real-time scheduling.
    pub realtime: Realtime,
    /// A URDF to use instead of the one the robot serves (its text).
    pub urdf: Option<String>,
}

/// A connected Franka.
pub struct Franka {
    robot: franka::Robot,
    model: Model,
    address: String,
}

/// `true` for an address on this machine (`127.x`, `localhost`, `::1`), with or without port.
fn is_loopback(address: &str) -> bool {
    let host = address
        .rsplit_once(':')
        .filter(|(h, p)| !h.ends_with(':') && p.chars().all(|c| c.is_ascii_digit()))
        .map_or(address, |(h, _)| h);
    let host = host.trim_start_matches('[').trim_end_matches(']');
    host == "localhost" || host == "::1" || host.starts_with("127.")
}

/// The [`SimError::Robot`] for what `franka-rs` said.
#[must_use]
pub fn robot_error(e: &FrankaError) -> SimError {
    let fault = match e {
        FrankaError::Network(m) if m.contains("lost") || m.contains("closed") => {
            RobotFault::ConnectionLost
        }
        FrankaError::Network(_) => RobotFault::Connection,
        FrankaError::Control(_) => RobotFault::Reflex,
        FrankaError::Protocol(_) | FrankaError::Model(_) => RobotFault::Protocol,
        _ => RobotFault::Refused,
    };
    SimError::Robot {
        fault,
        message: e.to_string(),
    }
}

fn fr(e: FrankaError) -> SimError {
    robot_error(&e)
}

/// A column-major 4 × 4 of FCI as a URDF origin: `xyz`, `rpy`.
fn urdf_origin(m: &[f64; 16]) -> Result<String> {
    let t = Matrix4::from_column_slice(m);
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    let orthonormal = (r.transpose() * r - nalgebra::Matrix3::identity()).norm() < 1e-6
        && (r.determinant() - 1.0).abs() < 1e-6;
    if !orthonormal || !p.iter().all(|x| x.is_finite()) {
        return Err(SimError::Robot {
            fault: RobotFault::Protocol,
            message: format!("the robot's F_T_EE is not a rigid transform: {m:?}"),
        });
    }
    let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(r).euler_angles();
    Ok(format!(
        "xyz=\"{} {} {}\" rpy=\"{roll} {pitch} {yaw}\"",
        p.x, p.y, p.z
    ))
}

/// The robot's URDF with the frame [`EE_FRAME`] at `F_T_EE` of its flange (`link8`,
/// `<prefix>link8`, or our Panda model's `flange`), as a model without gravity (the robot
/// compensates it).
///
/// # Errors
/// A URDF without a flange link, or one the core cannot load.
pub fn franka_model(urdf: &str, f_t_ee: &[f64; 16]) -> Result<Model> {
    let flange = ["link8", "fr3_link8", "panda_link8", "flange"]
        .into_iter()
        .find(|l| urdf.contains(&format!("name=\"{l}\"")))
        .ok_or_else(|| SimError::Robot {
            fault: RobotFault::Protocol,
            message: "the robot's URDF has no flange link (link8)".into(),
        })?;
    let end = urdf.rfind("</robot>").ok_or_else(|| SimError::Robot {
        fault: RobotFault::Protocol,
        message: "the robot's URDF has no closing </robot>".into(),
    })?;
    let origin = urdf_origin(f_t_ee)?;
    let xml = format!(
        "{}  <link name=\"{EE_FRAME}\"/>\n  <joint name=\"{EE_FRAME}_joint\" type=\"fixed\">\n    \
         <parent link=\"{flange}\"/>\n    <child link=\"{EE_FRAME}\"/>\n    <origin {origin}/>\n  \
         </joint>\n{}",
        &urdf[..end],
        &urdf[end..]
    );
    let model = Model::from_urdf_str(&xml, Some(EE_FRAME))?;
    Ok(model.with_gravity(Vector3::zeros())?)
}

impl Franka {
    /// Connect to the Franka at `address` (`HOST` or `HOST:PORT`; FCI's port is 1337) and load
    /// its model.
    ///
    /// # Errors
    /// [`SimError::Robot`]: nothing listens there ([`RobotFault::Connection`]), another FCI
    /// version or a refused connection ([`RobotFault::Refused`]), a model the robot serves
    /// that cannot be read ([`RobotFault::Protocol`]); core errors for a bad URDF.
    pub fn connect(address: &str, options: &FrankaOptions) -> Result<Self> {
        let realtime = match options.realtime {
            Realtime::Enforce => RealtimeConfig::Enforce,
            Realtime::Ignore => RealtimeConfig::Ignore,
            Realtime::Auto if is_loopback(address) => RealtimeConfig::Ignore,
            Realtime::Auto => RealtimeConfig::Enforce,
        };
        let robot = franka::Robot::new(address, realtime).map_err(fr)?;
        let urdf = match (&options.urdf, robot.fci_version()) {
            (Some(u), _) => u.clone(),
            (None, franka::FciVersion::V10) => robot.robot_model().map_err(fr)?,
            // FCI v5 (a Panda) serves no URDF: our own Panda model.
            (None, franka::FciVersion::V5) => {
                impedance_sim::robots::urdf("franka_panda")?.to_string()
            }
        };
        let state = robot.read_once().map_err(fr)?;
        let model = franka_model(&urdf, &state.F_T_EE)?;
        Ok(Franka {
            robot,
            model,
            address: address.to_string(),
        })
    }

    /// The address connected to.
    #[must_use]
    pub fn address(&self) -> &str {
        &self.address
    }

    /// The robot's current state (its own types: `O_T_EE`, `F_T_EE`, `EE_T_K`, errors, …).
    ///
    /// # Errors
    /// A lost connection.
    pub fn state(&self) -> Result<RobotState> {
        self.robot.read_once().map_err(fr)
    }

    /// The `franka-rs` robot, for what the loop does not cover (collision behaviour, load).
    #[must_use]
    pub fn robot(&self) -> &franka::Robot {
        &self.robot
    }
}

/// A running torque control of a [`Franka`].
pub struct FrankaSession<'a> {
    control: franka::ActiveTorqueControl<'a>,
}

/// Copy a Franka state into a reading.
fn fill(state: &RobotState, out: &mut Reading) {
    out.q[..7].copy_from_slice(&state.q);
    out.qd[..7].copy_from_slice(&state.dq);
    let w = &state.O_F_ext_hat_K;
    out.wrench = Wrench {
        force: Vector3::new(w[0], w[1], w[2]),
        torque: Vector3::new(w[3], w[4], w[5]),
    };
    out.time = state.time.as_secs_f64();
}

impl RealtimeRobot for Franka {
    type Session<'a> = FrankaSession<'a>;

    fn name(&self) -> &'static str {
        "franka"
    }

    fn model(&self) -> &Model {
        &self.model
    }

    fn dt(&self) -> f64 {
        DT
    }

    fn limits(&self) -> SafetyLimits {
        // The model's effort limits and a validated rate: neither can fail for the FR3's.
        let limits = SafetyLimits::from_model(&self.model);
        limits.with_rate_limit(MAX_TORQUE_RATE).unwrap_or(limits)
    }

    fn read_now(&mut self, out: &mut Reading) -> Result<()> {
        fill(&self.robot.read_once().map_err(fr)?, out);
        Ok(())
    }

    fn start(&mut self) -> Result<FrankaSession<'_>> {
        if self.model.nv() != 7 {
            return Err(SimError::Robot {
                fault: RobotFault::Protocol,
                message: format!("a Franka has 7 joints; its model has {}", self.model.nv()),
            });
        }
        let control = self.robot.start_torque_control().map_err(fr)?;
        Ok(FrankaSession { control })
    }
}

fn seven(tau: &[f64]) -> [f64; 7] {
    let mut t = [0.0; 7];
    for (a, b) in t.iter_mut().zip(tau) {
        *a = *b;
    }
    t
}

impl RobotSession for FrankaSession<'_> {
    fn read(&mut self, out: &mut Reading) -> Result<Tick> {
        let (state, period) = self.control.read_once().map_err(fr)?;
        fill(&state, out);
        // The first read reports a zero period; a period of n ms means n − 1 were missed.
        let ms = (period.as_secs_f64() / DT).round().max(1.0);
        Ok(Tick {
            dt: ms * DT,
            missed: ms as u64 - 1,
            late_us: None,
        })
    }

    fn write(&mut self, tau: &[f64]) -> Result<()> {
        self.control
            .write_once(&Torques::new(seven(tau)))
            .map_err(fr)
    }

    fn finish(mut self, tau: &[f64]) -> Result<()> {
        self.control
            .write_once(&franka::motion_finished(Torques::new(seven(tau))))
            .map_err(fr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_panda_model_takes_the_frame_for_fci_v5() {
        let identity = [
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        let urdf = impedance_sim::robots::urdf("franka_panda").unwrap();
        let model = franka_model(urdf, &identity).unwrap();
        assert_eq!(model.nv(), 7);
        let flange = model.frame_id("flange").unwrap();
        let q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let mut data = impedance_core::Data::new(&model);
        let a = impedance_core::frame_placement(&model, &mut data, &q, flange).unwrap();
        let b = impedance_core::frame_placement(&model, &mut data, &q, model.ee_frame()).unwrap();
        assert!((a.to_homogeneous() - b.to_homogeneous()).norm() < 1e-12);
    }

    #[test]
    fn loopback_addresses() {
        for a in [
            "127.0.0.1",
            "127.0.0.1:1337",
            "localhost:5",
            "[::1]:7",
            "::1",
        ] {
            assert!(is_loopback(a), "{a}");
        }
        for a in ["172.16.0.2", "172.16.0.2:1337", "robot.lab", "10.0.0.1"] {
            assert!(!is_loopback(a), "{a}");
        }
    }

    #[test]
    fn f_t_ee_becomes_the_controlled_frame() {
        // Franka's hand: 0.1034 m along z, −45° about z.
        let (s, c) = (-std::f64::consts::FRAC_PI_4).sin_cos();
        let m = [
            c, s, 0.0, 0.0, -s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.1034, 1.0,
        ];
        let urdf = "<robot name=\"r\"><link name=\"link0\"><inertial><mass value=\"1\"/>\
            <inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\
            <link name=\"link8\"><inertial><mass value=\"1\"/>\
            <inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\
            <joint name=\"j\" type=\"revolute\"><parent link=\"link0\"/><child link=\"link8\"/>\
            <axis xyz=\"0 0 1\"/><origin xyz=\"0 0 0.5\"/>\
            <limit effort=\"1\" velocity=\"1\" lower=\"-1\" upper=\"1\"/></joint></robot>";
        let model = franka_model(urdf, &m).unwrap();
        assert_eq!(model.gravity(), Vector3::zeros());
        let mut data = impedance_core::Data::new(&model);
        let x =
            impedance_core::frame_placement(&model, &mut data, &[0.0], model.ee_frame()).unwrap();
        assert!((x.translation.vector - Vector3::new(0.0, 0.0, 0.6034)).norm() < 1e-12);
        let expected = Matrix4::from_column_slice(&m);
        let r = x.rotation.to_rotation_matrix();
        assert!((r.matrix() - expected.fixed_view::<3, 3>(0, 0)).norm() < 1e-9);
        // Not a rigid transform: refused.
        let mut bad = m;
        bad[0] = 2.0;
        assert!(matches!(
            franka_model(urdf, &bad),
            Err(SimError::Robot {
                fault: RobotFault::Protocol,
                ..
            })
        ));
    }
}
