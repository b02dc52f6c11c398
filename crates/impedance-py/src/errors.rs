//! Rust errors → the exception classes of `impedance_control.errors` (defined in Python so that they
//! can inherit from both `ImpedanceError` and the matching built-in exception).

use impedance_core::Error as CoreError;
use impedance_sim::SimError;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// An exception of class `impedance_control.errors.<class>` with `message`; a plain `ValueError` if the
/// package is not importable (the extension used on its own).
pub fn raise(class: &str, message: impl Into<String>) -> PyErr {
    raise_with(class, message, "")
}

/// As [`raise`], with a second argument for the class (`RobotError`'s `fault`) when not empty.
fn raise_with(class: &str, message: impl Into<String>, detail: &str) -> PyErr {
    let message = message.into();
    Python::attach(|py| {
        let made = py
            .import("impedance_control.errors")
            .and_then(|m| m.getattr(class))
            .and_then(|c| {
                if detail.is_empty() {
                    c.call1((message.clone(),))
                } else {
                    c.call1((message.clone(), detail))
                }
            });
        match made {
            Ok(obj) => PyErr::from_value(obj),
            Err(_) if class == "DtypeError" => PyTypeError::new_err(message),
            Err(_) => PyValueError::new_err(message),
        }
    })
}

/// `ShapeError`.
pub fn shape(message: impl Into<String>) -> PyErr {
    raise("ShapeError", message)
}

/// `NonFiniteError`.
pub fn non_finite(message: impl Into<String>) -> PyErr {
    raise("NonFiniteError", message)
}

/// `ParameterError`.
pub fn parameter(message: impl Into<String>) -> PyErr {
    raise("ParameterError", message)
}

/// The class a core error maps to.
fn core_class(e: &CoreError) -> &'static str {
    match e {
        CoreError::DimensionMismatch { .. } => "ShapeError",
        CoreError::NonFinite { .. } => "NonFiniteError",
        CoreError::Singular { .. } => "SingularError",
        CoreError::FileNotFound { .. } => "MissingFileError",
        CoreError::Overflow { .. } => "NonFiniteError",
        CoreError::UnsupportedJoint { .. }
        | CoreError::MissingInertial { .. }
        | CoreError::KinematicLoop { .. }
        | CoreError::InvalidTree { .. }
        | CoreError::UrdfTooLarge { .. }
        | CoreError::NotAFile { .. }
        | CoreError::UrdfParse { .. } => "UrdfError",
        CoreError::UnstableGains { .. } => "UnstableGainsError",
        _ => "ParameterError",
    }
}

/// Convert a core error.
pub fn core(e: CoreError) -> PyErr {
    raise(core_class(&e), e.to_string())
}

/// A core error's class with another message (the error explained further).
pub fn core_with_message(e: CoreError, message: String) -> PyErr {
    raise(core_class(&e), message)
}

/// Convert an error of loading a URDF: every problem with the document or the model it
/// describes is a `UrdfError` (a missing file stays `MissingFileError`).
pub fn urdf(e: CoreError) -> PyErr {
    match e {
        CoreError::FileNotFound { .. } => core(e),
        other => raise("UrdfError", other.to_string()),
    }
}

/// Convert a simulator error.
pub fn sim(e: SimError) -> PyErr {
    if let SimError::Interrupted { .. } = e {
        return pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string());
    }
    if let SimError::Robot { fault, .. } = &e {
        return raise_with("RobotError", e.to_string(), fault.name());
    }
    let class = match &e {
        SimError::Core(c) => core_class(c),
        SimError::Io { message, .. }
            if message.contains("No such file") || message.contains("not found") =>
        {
            "MissingFileError"
        }
        SimError::Io { .. } | SimError::Log { .. } => "LogError",
        SimError::Diverged { .. } => "DivergedError",
        _ => "ParameterError",
    };
    raise(class, e.to_string())
}

/// `?`-friendly conversions.
pub trait IntoPy<T> {
    /// Map the error to its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, CoreError> {
    fn py(self) -> PyResult<T> {
        self.map_err(core)
    }
}

impl<T> IntoPy<T> for Result<T, SimError> {
    fn py(self) -> PyResult<T> {
        self.map_err(sim)
    }
}
