//! Plain Python arguments — counts, seeds, flags, reals, a payload — converted with our
//! errors: a value of the wrong type or out of range is a `ParameterError` (pyo3 adds a note
//! naming the argument), never pyo3's own `OverflowError` or `TypeError`. Used with
//! `#[pyo3(from_py_with = …)]`.

use crate::control::runtime::PyPayload;
use crate::errors::parameter;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt};

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

fn integer(obj: &Bound<'_, PyAny>) -> PyResult<()> {
    if obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>() {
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

/// A real number: a `float` or an `int` (not a `bool`, not a string).
pub fn real(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    let number = (obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>())
        && !obj.is_instance_of::<PyBool>();
    if number {
        obj.extract()
    } else {
        Err(parameter(format!(
            "expected a real number, got {}",
            type_name(obj)
        )))
    }
}

/// A [`PyPayload`], or `None` for no payload.
pub fn payload<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<PyRef<'py, PyPayload>>> {
    if obj.is_none() {
        return Ok(None);
    }
    obj.extract::<PyRef<'py, PyPayload>>()
        .map(Some)
        .map_err(|_| {
            parameter(format!(
                "expected a Payload or None, got {}",
                type_name(obj)
            ))
        })
}
