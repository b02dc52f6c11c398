//! The one error type of `impedance-sim`.

use std::fmt;

/// Everything that can go wrong when building or running a simulation.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// An error of the core (model, URDF, control law).
    Core(impedance_core::Error),
    /// A file could not be read or written.
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A robot name that is not one of ours.
    UnknownRobot {
        /// The name given.
        name: String,
        /// The valid names.
        valid: Vec<String>,
    },
    /// A scenario name that does not exist.
    UnknownScenario {
        /// The name given.
        name: String,
        /// The valid names.
        valid: Vec<String>,
    },
    /// A `--set key=value` key the scenario does not have.
    UnknownKey {
        /// The key.
        key: String,
        /// The valid keys.
        valid: Vec<String>,
    },
    /// A value that does not parse or is out of range.
    InvalidValue {
        /// Which key or parameter.
        key: String,
        /// The value given.
        value: String,
        /// What is expected.
        reason: String,
    },
    /// A configuration that cannot be simulated (negative stiffness, missing frame, …).
    InvalidConfig {
        /// What is wrong.
        what: String,
    },
    /// The run was stopped (Ctrl-C); its log, if any, was finalised.
    Interrupted {
        /// The log of the primary run.
        log: Option<std::path::PathBuf>,
    },
    /// The simulation diverged.
    Diverged {
        /// Simulated time \[s\] at which it was detected.
        time: f64,
        /// What was detected.
        what: String,
    },
    /// Writing the MCAP log failed.
    Log {
        /// The writer's message.
        message: String,
    },
    /// A robot (real or simulated behind a robot protocol) refused, aborted or lost the run,
    /// or the state it reported broke a limit; `message` is what the robot or its client said.
    Robot {
        /// What kind of failure.
        fault: RobotFault,
        /// The robot's (or its client's) own words.
        message: String,
    },
}

/// What went wrong with a robot ([`SimError::Robot`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum RobotFault {
    /// Nothing listens at the address, or the connection was refused or timed out.
    Connection,
    /// The connection was lost during the run.
    ConnectionLost,
    /// The robot refused the command (wrong mode, another motion running, bad version).
    Refused,
    /// The robot stopped the motion itself (a reflex: collision, limit, discontinuity).
    Reflex,
    /// The robot's joint state left its position or velocity limits; the loop stopped calmly.
    LimitExceeded,
    /// The robot's answer could not be understood (protocol, model).
    Protocol,
}

impl RobotFault {
    /// A short snake_case name (`"reflex"`), for logs, JSON and Python.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            RobotFault::Connection => "connection",
            RobotFault::ConnectionLost => "connection_lost",
            RobotFault::Refused => "refused",
            RobotFault::Reflex => "reflex",
            RobotFault::LimitExceeded => "limit_exceeded",
            RobotFault::Protocol => "protocol",
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Core(e) => write!(f, "{e}"),
            SimError::Io { path, message } => write!(f, "`{path}`: {message}"),
            SimError::UnknownRobot { name, valid } => {
                write!(f, "unknown robot `{name}`; valid: {}", valid.join(", "))
            }
            SimError::UnknownScenario { name, valid } => {
                write!(f, "unknown scenario `{name}`; valid: {}", valid.join(", "))
            }
            SimError::UnknownKey { key, valid } => {
                write!(f, "unknown key `{key}`; valid: {}", valid.join(", "))
            }
            SimError::InvalidValue { key, value, reason } => {
                write!(f, "invalid value `{value}` for `{key}`: {reason}")
            }
            SimError::InvalidConfig { what } => write!(f, "invalid configuration: {what}"),
            SimError::Interrupted { log } => match log {
                Some(p) => write!(f, "interrupted (the log `{}` was finalised)", p.display()),
                None => f.write_str("interrupted"),
            },
            SimError::Diverged { time, what } => {
                write!(f, "simulation diverged at t = {time:.4} s: {what}")
            }
            SimError::Log { message } => write!(f, "log: {message}"),
            SimError::Robot { fault, message } => {
                write!(f, "robot error ({}): {message}", fault.name())
            }
        }
    }
}

impl std::error::Error for SimError {}

impl From<impedance_core::Error> for SimError {
    fn from(e: impedance_core::Error) -> Self {
        SimError::Core(e)
    }
}

/// Result alias.
pub type Result<T> = std::result::Result<T, SimError>;

/// An invalid-configuration error.
pub fn config(what: impl Into<String>) -> SimError {
    SimError::InvalidConfig { what: what.into() }
}
