//! Plain Python arguments — counts, seeds, flags, reals, a frame — converted with our
//! errors: a value of the wrong type or out of range is a `ParameterError` (pyo3 adds a note
//! naming the argument), never pyo3's own `OverflowError` or `TypeError`. Used with
//! `#[pyo3(from_py_with = …)]`.

use crate::errors::{parameter, IntoPy};
use impedance_core::{FrameId, Model};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyString};

pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

/// An integer: a Python `int` or anything with `__index__` (numpy's integers), not a `bool`.
fn integer(obj: &Bound<'_, PyAny>) -> PyResult<()> {
    let is_bool =
        obj.is_instance_of::<PyBool>() || matches!(type_name(obj).as_str(), "bool" | "bool_");
    if !is_bool && (obj.is_instance_of::<PyInt>() || obj.hasattr("__index__").unwrap_or(false)) {
        Ok(())
    } else {
        Err(parameter(format!(
            "expected an integer, got {}",
            type_name(obj)
        )))
    }
}

/// A non-negative integer that fits in 64 bits (a count, a seed).
pub fn count(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    integer(obj)?;
    obj.extract::<u64>().map_err(|_| {
        parameter(format!(
            "expected an integer from 0 to 2**64 - 1, got {}",
            obj.repr().map_or_else(|_| "?".into(), |r| r.to_string())
        ))
    })
}

/// As [`count`], or `None`.
pub fn optional_count(obj: &Bound<'_, PyAny>) -> PyResult<Option<u64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        count(obj).map(Some)
    }
}

/// As [`count`], as a `usize` (a number of threads, an index).
pub fn size(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    usize::try_from(count(obj)?).map_err(|_| parameter("the integer is too large"))
}

/// `True` or `False` (not `None`, not a number).
pub fn flag(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    if obj.is_instance_of::<PyBool>() {
        obj.extract()
    } else {
        Err(parameter(format!(
            "expected True or False, got {}",
            type_name(obj)
        )))
    }
}

/// A real number: a `float`, an `int` or a numpy scalar of either (anything with
/// `__float__` that is not a `bool` or a string).
pub fn real(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    let is_bool =
        obj.is_instance_of::<PyBool>() || matches!(type_name(obj).as_str(), "bool" | "bool_");
    let number = obj.is_instance_of::<PyFloat>()
        || obj.is_instance_of::<PyInt>()
        || obj.hasattr("__float__").unwrap_or(false);
    if number && !is_bool {
        obj.extract()
            .map_err(|_| parameter(format!("expected a real number, got {}", type_name(obj))))
    } else {
        Err(parameter(format!(
            "expected a real number, got {}",
            type_name(obj)
        )))
    }
}

/// A frame of `model` from a name (`str`) or an index (`int`); `None`: the end effector.
pub fn frame(model: &Model, frame: Option<&Bound<'_, PyAny>>) -> PyResult<FrameId> {
    let Some(f) = frame else {
        return Ok(model.ee_frame());
    };
    if f.is_instance_of::<PyString>() {
        let name: String = f.extract()?;
        return model.frame_id(&name).py();
    }
    let i: usize = f
        .extract()
        .map_err(|_| parameter("`frame` must be a frame name (str) or index (int)"))?;
    if i >= model.frames().len() {
        return Err(parameter(format!(
            "frame index {i} out of range: the model has {} frames",
            model.frames().len()
        )));
    }
    Ok(FrameId(i))
}
