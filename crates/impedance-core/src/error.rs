//! The one error type of `impedance-core`.

use crate::name::Name;
use core::fmt;

/// Result alias used throughout the crate.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong in `impedance-core`.
///
/// Every fallible function returns this enum; nothing in the library panics on bad input.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A slice, vector or matrix argument has the wrong length.
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Length the model or law expects.
        expected: usize,
        /// Length that was passed.
        found: usize,
    },
    /// A model would exceed a compile-time capacity ([`crate::MAX_NV`], [`crate::MAX_FRAMES`]).
    CapacityExceeded {
        /// Which capacity.
        what: &'static str,
        /// The capacity.
        capacity: usize,
    },
    /// A name is longer than 63 bytes (`NAME_CAPACITY`; shown cut).
    NameTooLong {
        /// The beginning of the name.
        name: Name,
    },
    /// Two joints, links or frames share a name.
    DuplicateName {
        /// The repeated name.
        name: Name,
    },
    /// No frame has this name.
    UnknownFrame {
        /// The requested name.
        name: Name,
    },
    /// No joint has this name.
    UnknownJoint {
        /// The requested name.
        name: Name,
    },
    /// A joint refers to a link that does not exist.
    UnknownLink {
        /// The missing link.
        name: Name,
    },
    /// No built-in robot has this name (feature `builtin`; see `builtin::ROBOTS`).
    UnknownRobot {
        /// The name asked for.
        name: Name,
    },
    /// A frame or joint index is out of range for this model.
    InvalidIndex {
        /// What kind of index.
        what: &'static str,
        /// The index passed.
        index: usize,
        /// How many exist.
        count: usize,
    },
    /// A joint axis is zero or not finite.
    InvalidAxis {
        /// The joint.
        joint: Name,
    },
    /// A number that must be finite is NaN or infinite.
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A matrix that must be symmetric is not.
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
    },
    /// A matrix that must be positive semi-definite has a negative eigenvalue.
    NotPositiveSemidefinite {
        /// Which matrix.
        what: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A matrix that must be positive definite (invertible) is not, e.g. a singular
    /// mass matrix or a Jacobian without full row rank.
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// A link has a negative mass.
    NegativeMass {
        /// The link.
        link: Name,
        /// Its mass \[kg\].
        mass: f64,
    },
    /// A link's rotational inertia is not physically possible.
    InvalidInertia {
        /// The link.
        link: Name,
        /// Why (not symmetric, negative principal moment, triangle inequality violated).
        reason: &'static str,
    },
    /// A joint's lower position limit exceeds its upper one, or a limit is negative.
    InvalidLimits {
        /// The joint.
        joint: Name,
    },
    /// A parameter is outside its valid range.
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// What the valid range is.
        reason: &'static str,
    },
    /// Gains that make the sampled closed loop unstable at the given time step.
    UnstableGains {
        /// Which law or axis.
        what: &'static str,
        /// Spectral radius of the discretised closed loop (> 1 is unstable).
        spectral_radius: f64,
    },
    /// A target is outside the workspace (inverse kinematics).
    Unreachable {
        /// Which target.
        what: &'static str,
    },
    /// A URDF joint type the model cannot represent (floating, planar, spherical).
    UnsupportedJoint {
        /// The joint.
        joint: Name,
        /// Its URDF type.
        kind: &'static str,
    },
    /// A link moved by a joint has no `<inertial>` element.
    MissingInertial {
        /// The link.
        link: Name,
    },
    /// The links do not form a tree (a link has two parents, or a cycle).
    KinematicLoop {
        /// A link on the loop.
        link: Name,
    },
    /// The URDF has no root link, or more than one.
    InvalidTree {
        /// What is wrong.
        reason: &'static str,
    },
    /// A model number outside what the algorithms can use (see [`crate::model::bounds`]).
    OutOfRange {
        /// Which quantity.
        what: &'static str,
        /// The joint, link or frame that holds it (empty for model-wide values).
        name: Name,
        /// The value.
        value: f64,
        /// The largest magnitude accepted.
        bound: f64,
    },
    /// A result did not fit in a finite `f64` (the inputs are finite but too large).
    Overflow {
        /// Which result.
        what: &'static str,
    },
    /// A URDF document nests elements deeper than [`crate::model::MAX_URDF_DEPTH`] or is
    /// longer than [`crate::model::MAX_URDF_BYTES`].
    #[cfg(feature = "std")]
    UrdfTooLarge {
        /// What limit was hit and where.
        message: std::string::String,
    },
    /// A path that is not a regular file (a directory, a device, a pipe).
    #[cfg(feature = "std")]
    NotAFile {
        /// The path.
        path: std::string::String,
        /// What it is.
        kind: &'static str,
    },
    /// A URDF file does not exist or cannot be read.
    #[cfg(feature = "std")]
    FileNotFound {
        /// The path.
        path: std::string::String,
        /// The operating system's message.
        message: std::string::String,
    },
    /// A URDF document is not well-formed XML or misses a required element.
    #[cfg(feature = "std")]
    UrdfParse {
        /// The parser's message.
        message: std::string::String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::DimensionMismatch { what, expected, found } => {
                write!(f, "`{what}` has length {found}, expected {expected}")
            }
            Error::CapacityExceeded { what, capacity } => {
                write!(f, "too many {what}: at most {capacity} are supported")
            }
            Error::NameTooLong { name } => write!(
                f,
                "name `{name}…` is longer than {} bytes",
                crate::name::NAME_CAPACITY
            ),
            Error::DuplicateName { name } => write!(f, "name `{name}` is used twice"),
            Error::UnknownFrame { name } => write!(f, "no frame named `{name}`"),
            Error::UnknownJoint { name } => write!(f, "no joint named `{name}`"),
            Error::UnknownLink { name } => write!(f, "no link named `{name}`"),
            Error::UnknownRobot { name } => write!(
                f,
                "no built-in robot named `{name}` (built in: kinova_gen3, ur5, kuka_iiwa14, franka_panda, beyhan_3dof)"
            ),
            Error::InvalidIndex { what, index, count } => {
                write!(f, "{what} index {index} is out of range (the model has {count})")
            }
            Error::InvalidAxis { joint } => {
                write!(f, "joint `{joint}` has a zero or non-finite axis")
            }
            Error::NonFinite { what } => write!(f, "`{what}` contains NaN or infinity"),
            Error::NotSymmetric { what } => write!(f, "`{what}` must be symmetric"),
            Error::NotPositiveSemidefinite { what, min_eigenvalue } => write!(
                f,
                "`{what}` must be positive semi-definite (smallest eigenvalue {min_eigenvalue:e})"
            ),
            Error::Singular { what } => write!(f, "`{what}` is singular"),
            Error::NegativeMass { link, mass } => {
                write!(f, "link `{link}` has negative mass {mass} kg")
            }
            Error::InvalidInertia { link, reason } => {
                write!(f, "link `{link}` has an invalid inertia tensor: {reason}")
            }
            Error::InvalidLimits { joint } => write!(
                f,
                "joint `{joint}` has invalid limits (lower > upper, or a negative effort/velocity)"
            ),
            Error::InvalidParameter { what, reason } => write!(f, "`{what}`: {reason}"),
            Error::UnstableGains { what, spectral_radius } => write!(
                f,
                "`{what}`: the sampled closed loop is unstable at this time step (spectral radius {spectral_radius:.4} > 1); lower the gains or the time step"
            ),
            Error::Unreachable { what } => write!(f, "{what} is outside the workspace"),
            Error::UnsupportedJoint { joint, kind } => write!(
                f,
                "joint `{joint}` is of type `{kind}`; supported: revolute, continuous, prismatic, fixed"
            ),
            Error::MissingInertial { link } => write!(
                f,
                "link `{link}` is moved by a joint but has no <inertial> element"
            ),
            Error::KinematicLoop { link } => write!(
                f,
                "link `{link}` closes a kinematic loop (it has two parents or is its own ancestor)"
            ),
            Error::InvalidTree { reason } => write!(f, "invalid kinematic tree: {reason}"),
            Error::OutOfRange {
                what,
                name,
                value,
                bound,
            } => {
                if name.as_str().is_empty() {
                    write!(f, "{what} {value:e} is outside ±{bound:e}")
                } else {
                    write!(f, "`{name}`: {what} {value:e} is outside ±{bound:e}")
                }
            }
            Error::Overflow { what } => write!(
                f,
                "`{what}` overflowed: the inputs are finite but too large for a finite result"
            ),
            #[cfg(feature = "std")]
            Error::UrdfTooLarge { message } => write!(f, "URDF refused: {message}"),
            #[cfg(feature = "std")]
            Error::NotAFile { path, kind } => {
                write!(f, "`{path}` is {kind}, not a regular file")
            }
            #[cfg(feature = "std")]
            Error::FileNotFound { path, message } => {
                write!(f, "cannot read `{path}`: {message}")
            }
            #[cfg(feature = "std")]
            Error::UrdfParse { message } => write!(f, "malformed URDF: {message}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

impl Error {
    /// The input the error is about, where it names one.
    #[must_use]
    pub fn what(&self) -> Option<&'static str> {
        match self {
            Error::DimensionMismatch { what, .. }
            | Error::NonFinite { what }
            | Error::NotSymmetric { what }
            | Error::NotPositiveSemidefinite { what, .. }
            | Error::InvalidParameter { what, .. } => Some(what),
            _ => None,
        }
    }

    /// The same error about `what` (a description's field name) where it names an input;
    /// other errors unchanged.
    #[must_use]
    pub fn named(self, what: &'static str) -> Error {
        match self {
            Error::DimensionMismatch {
                expected, found, ..
            } => Error::DimensionMismatch {
                what,
                expected,
                found,
            },
            Error::NonFinite { .. } => Error::NonFinite { what },
            Error::NotSymmetric { .. } => Error::NotSymmetric { what },
            Error::NotPositiveSemidefinite { min_eigenvalue, .. } => {
                Error::NotPositiveSemidefinite {
                    what,
                    min_eigenvalue,
                }
            }
            Error::InvalidParameter { reason, .. } => Error::InvalidParameter { what, reason },
            other => other,
        }
    }

    /// An inertia error ([`Error::NegativeMass`], [`Error::InvalidInertia`]) naming `link`;
    /// other errors unchanged.
    #[must_use]
    pub fn for_link(self, link: Name) -> Error {
        match self {
            Error::NegativeMass { mass, .. } => Error::NegativeMass { link, mass },
            Error::InvalidInertia { reason, .. } => Error::InvalidInertia { link, reason },
            other => other,
        }
    }
}

/// Check that a slice has the expected length.
#[inline]
pub(crate) fn check_len(what: &'static str, s: &[f64], expected: usize) -> Result<()> {
    if s.len() == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            what,
            expected,
            found: s.len(),
        })
    }
}

/// `true` if no entry is NaN or infinite (a branch-free scan of the exponent bits, which the
/// compiler vectorises: it runs on every result of every algorithm).
#[inline]
pub(crate) fn all_finite(s: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    !s.iter()
        .fold(false, |bad, x| bad | (x.to_bits() & EXPONENT == EXPONENT))
}

/// Check that every entry of a result is finite ([`Error::Overflow`] otherwise).
#[inline]
pub(crate) fn check_result(what: &'static str, s: &[f64]) -> Result<()> {
    if all_finite(s) {
        Ok(())
    } else {
        Err(Error::Overflow { what })
    }
}

/// Check that every entry is finite.
#[inline]
pub(crate) fn check_finite(what: &'static str, s: &[f64]) -> Result<()> {
    if all_finite(s) {
        Ok(())
    } else {
        Err(Error::NonFinite { what })
    }
}
