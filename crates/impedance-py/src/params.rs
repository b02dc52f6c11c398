//! A law's keywords → its description (`impedance_core::control::params`), and back: the one
//! conversion every law class uses. Numpy arrays and scalars become lists and numbers, a
//! `SafetyLimits` or `EnergyTank` becomes its `params` dict, and the description's serde
//! deserialiser does the rest, so a new field of a description is a new keyword here with no
//! code. An unknown keyword names the valid ones and a missing one is a `TypeError` (as Python
//! itself says it); a value of the wrong type is a `ParameterError` naming the field and its
//! doc (units); ranges are the core's checks, with the core's exceptions.

use crate::errors::parameter;
use impedance_core::control::params::Described;
use impedance_sim::law_params::{self, fields, Field};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// `obj` as plain Python data: numpy arrays and scalars as lists and numbers (`tolist`), an
/// object with a `params` dict (`SafetyLimits`, `EnergyTank`) as that dict, lists, tuples and
/// dicts converted entry by entry.
fn plain<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    if let Ok(d) = obj.cast::<PyDict>() {
        let out = PyDict::new(py);
        for (k, v) in d.iter() {
            out.set_item(k, plain(&v)?)?;
        }
        return Ok(out.into_any());
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .map(|v| plain(&v?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(PyList::new(py, items)?.into_any());
    }
    let numpy = obj
        .get_type()
        .module()
        .is_ok_and(|m| m.to_string_lossy().starts_with("numpy"));
    if numpy && obj.hasattr("tolist")? {
        return plain(&obj.call_method0("tolist")?);
    }
    let ours = obj
        .get_type()
        .module()
        .is_ok_and(|m| m.to_string_lossy().starts_with("impedance_control"));
    if ours && obj.hasattr("params")? {
        return plain(&obj.getattr("params")?);
    }
    Ok(obj.clone())
}

/// The description `P` of class `class` from its keywords (`None` values stand for the
/// default, as the keywords' `= None` did).
pub(crate) fn description<P: DeserializeOwned + JsonSchema>(
    py: Python<'_>,
    class: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<P> {
    let fields = fields::<P>();
    let given = PyDict::new(py);
    for (key, value) in kwargs.into_iter().flat_map(|k| k.iter()) {
        let name: String = key.extract()?;
        if !fields.iter().any(|f| f.name == name) {
            return Err(unknown(class, &name, &fields));
        }
        if !value.is_none() {
            let value = plain(&value)?;
            if let Some(f) = fields.iter().find(|f| f.name == name) {
                screen(f, &f.schema, &value)?;
            }
            given.set_item(&name, value)?;
        }
    }
    let mut missing = Vec::new();
    for f in fields.iter().filter(|f| f.required) {
        if !given.contains(&f.name)? {
            missing.push(f.name.as_str());
        }
    }
    if !missing.is_empty() {
        return Err(PyTypeError::new_err(format!(
            "{class}() missing required keyword argument(s): '{}'",
            missing.join("', '")
        )));
    }
    read(&given, &fields)
}

/// What serde's conversions would let through: Python's `True` as the number 1, or `1` as
/// `True`. A flag must be a `bool` and a number must not be one.
fn screen(field: &Field, schema: &Value, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let types: Vec<&str> = match schema.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(t)) => t.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    };
    let is_bool = value.is_instance_of::<PyBool>();
    let flag = types.contains(&"boolean");
    let number = types.contains(&"number") || types.contains(&"integer");
    let wrong = if flag && !is_bool && !value.is_none() {
        Some("a bool")
    } else if number && is_bool {
        Some("a number")
    } else {
        None
    };
    if let Some(want) = wrong {
        let repr = value.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        return Err(parameter(format!(
            "`{}` ({}): expected {want}, got {} {repr}",
            field.name,
            field.doc,
            crate::args::type_name(value)
        )));
    }
    if let (Some(items), Ok(list)) = (schema.get("items"), value.cast::<PyList>()) {
        for item in list.iter() {
            screen(field, items, &item)?;
        }
    }
    Ok(())
}

fn read<P: DeserializeOwned>(dict: &Bound<'_, PyDict>, fields: &[Field]) -> PyResult<P> {
    let mut de = pythonize::Depythonizer::from_object(dict.as_any());
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let got = |field: &str| {
            dict.get_item(field)
                .ok()
                .flatten()
                .map_or(String::new(), |v| {
                    let repr = v.repr().map_or_else(|_| "?".into(), |r| r.to_string());
                    let short: String = repr.chars().take(60).collect();
                    format!("; got {} {short}", crate::args::type_name(&v))
                })
        };
        parameter(law_params::path_error(e, fields, got).1)
    })
}

/// One value of a description's piece `P` given on its own (a run-time setter's argument
/// `what`), converted as a keyword is.
pub(crate) fn value<P: DeserializeOwned + JsonSchema>(
    obj: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<P> {
    let plain = plain(obj)?;
    pythonize::depythonize(&plain).map_err(|_| {
        let repr = obj.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        let short: String = repr.chars().take(60).collect();
        parameter(format!(
            "`{what}`: expected {}; got {} {short}",
            law_params::summary::<P>().trim_end_matches('.'),
            crate::args::type_name(obj)
        ))
    })
}

/// A law of kind `L` for `plant` (a `Model`, or the dual-arm law's two) from class
/// `class`'s keywords.
pub(crate) fn build<L: Described>(
    py: Python<'_>,
    class: &str,
    model: &L::Plant,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<L> {
    let p: L::Params = description(py, class, kwargs)?;
    L::from_params(model, &p).map_err(|e| core_error(e, &fields::<L::Params>()))
}

/// Change `law` (for `plant`) by keyword, for method `set_params` of class `class`: the
/// keywords replace theirs in the law's `params` (`None`: back to the default), the result is
/// read as the constructor reads its keywords and given to the core's `set_params` (a changed
/// construction-only keyword is refused naming it; nothing changes on an error).
pub(crate) fn set<L: Described>(
    py: Python<'_>,
    class: &str,
    plant: &L::Plant,
    law: &mut L,
    changes: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let fields = fields::<L::Params>();
    let merged = to_dict(py, &law.params())?.cast_into::<PyDict>()?;
    let method = format!("{class}.set_params");
    for (key, value) in changes.into_iter().flat_map(|c| c.iter()) {
        let name: String = key.extract()?;
        if !fields.iter().any(|f| f.name == name) {
            return Err(unknown(&method, &name, &fields));
        }
        if value.is_none() {
            merged.del_item(&name)?;
        } else {
            merged.set_item(&name, value)?;
        }
    }
    let p: L::Params = description(py, &method, Some(&merged))?;
    law.set_params(plant, &p)
        .map_err(|e| core_error(e, &fields))
}

/// The `TypeError` Python gives for keyword `name` that `method` does not take.
fn unknown(method: &str, name: &str, fields: &[Field]) -> PyErr {
    let valid: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
    PyTypeError::new_err(format!(
        "{method}() got an unexpected keyword argument '{name}'; its keywords are: {}",
        valid.join(", ")
    ))
}

/// A core error about a field of a description with `fields`, with the field's doc (units).
fn core_error(e: impedance_core::Error, fields: &[Field]) -> PyErr {
    let note = law_params::annotate(e.to_string(), e.what(), fields);
    crate::errors::core_with_message(e, note)
}

/// A description as a Python dict (numbers, lists, strings, nested dicts; `+∞` as `inf`).
pub(crate) fn to_dict<'py, P: serde::Serialize>(
    py: Python<'py>,
    params: &P,
) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, params).map_err(|e| parameter(e.to_string()))
}

/// One row of [`law_parameters`]: name, required, doc, schema JSON, run-time.
type KeywordRow = (String, bool, String, String, bool);

/// The keywords of law class `class` (`CartesianImpedance`, …) as `(name, required, doc,
/// schema JSON, run_time)` (`run_time`: `set_params` changes it on a running law): what
/// `scripts/stub_docs.py` writes the stub's signatures and docstrings from.
#[pyfunction]
pub(crate) fn law_parameters(class: &str) -> PyResult<Vec<KeywordRow>> {
    let law = law_params::find(class).map_err(|e| parameter(e.to_string()))?;
    Ok((law.fields)()
        .into_iter()
        .map(|f| {
            let run_time = law.run_time.contains(&f.name.as_str());
            (f.name, f.required, f.doc, f.schema.to_string(), run_time)
        })
        .collect())
}
