//! Typed scenario parameters: each scenario's parameters are one struct (serde + JSON schema)
//! whose `Default` is the paper's values and whose field docs carry the units. This module
//! holds what every scenario shares: `--set key=value` parsing (the only place it happens),
//! the generated parameter descriptions, and the range checks.

use crate::error::{Result, SimError};
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

/// What every scenario's parameter struct is.
pub trait ScenarioParams: Serialize + DeserializeOwned + JsonSchema + Default {
    /// Check the ranges the types do not (positive stiffness, ordered times, …).
    ///
    /// # Errors
    /// [`SimError::InvalidValue`] naming the parameter.
    fn validate(&self) -> Result<()>;
}

/// One parameter as `describe` shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDoc {
    /// Key of `--set key=value`.
    pub key: String,
    /// Default value, written as `--set` takes it.
    pub default: String,
    /// What it is (units, source): the field's doc comment.
    pub help: String,
}

/// A JSON value written as `--set` takes it (`1.5`, `a,b,c`, `impedance`).
#[must_use]
pub fn render(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Array(a) => a.iter().map(render).collect::<Vec<_>>().join(","),
        // Whole numbers as the CLI would take them: `500`, not `500.0`.
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() && x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// The parameters of `P` with their defaults and help, in declaration order.
#[must_use]
pub fn describe<P: ScenarioParams>() -> Vec<ParamDoc> {
    let schema = schemars::schema_for!(P);
    let defaults = serde_json::to_value(P::default()).unwrap_or(Value::Null);
    let props = schema.get("properties").and_then(Value::as_object);
    let mut out = Vec::new();
    if let (Some(props), Some(defaults)) = (props, defaults.as_object()) {
        for (key, prop) in props {
            let help = prop
                .get("description")
                .and_then(Value::as_str)
                .unwrap_or("")
                .replace('\n', " ")
                // Doc comments escape rustdoc's link brackets (`\[m\]`); the help shows units.
                .replace("\\[", "[")
                .replace("\\]", "]");
            let default = defaults.get(key).map(render).unwrap_or_default();
            out.push(ParamDoc {
                key: key.clone(),
                default,
                help,
            });
        }
    }
    out
}

/// Parse one `--set` value like the default it replaces: a number, an integer, a boolean, a
/// comma-separated list of numbers, or a string (enumerations are checked by the type).
fn parse_like(key: &str, default: &Value, raw: &str) -> Result<Value> {
    let bad = |reason: &str| SimError::InvalidValue {
        key: key.into(),
        value: raw.into(),
        reason: reason.into(),
    };
    let number = |s: &str| -> Option<Value> {
        let x = s.trim().parse::<f64>().ok().filter(|x| x.is_finite())?;
        serde_json::Number::from_f64(x).map(Value::Number)
    };
    Ok(match default {
        Value::Number(n) if n.is_u64() => Value::Number(
            raw.trim()
                .parse::<u64>()
                .map_err(|_| bad("a non-negative integer"))?
                .into(),
        ),
        Value::Number(_) => number(raw).ok_or_else(|| bad("a finite number"))?,
        Value::Bool(_) => Value::Bool(
            raw.trim()
                .parse::<bool>()
                .map_err(|_| bad("true or false"))?,
        ),
        Value::Array(a) if a.first().is_some_and(Value::is_string) => Value::Array(
            raw.split(',')
                .map(|w| Value::String(w.trim().to_string()))
                .collect(),
        ),
        Value::Array(_) => Value::Array(
            raw.split(',')
                .map(number)
                .collect::<Option<Vec<Value>>>()
                .ok_or_else(|| bad("comma-separated finite numbers"))?,
        ),
        _ => Value::String(raw.trim().to_string()),
    })
}

/// The defaults of `P` with the `--set` overrides `sets`, type- and range-checked.
///
/// # Errors
/// [`SimError::UnknownKey`] listing the valid keys; [`SimError::InvalidValue`] for a value of
/// the wrong type or out of range.
pub fn parse<P: ScenarioParams>(sets: &[(String, String)]) -> Result<P> {
    let mut v =
        serde_json::to_value(P::default()).map_err(|e| crate::error::config(e.to_string()))?;
    let obj = v
        .as_object_mut()
        .ok_or_else(|| crate::error::config("parameters are not a struct"))?;
    let keys: Vec<String> = describe::<P>().into_iter().map(|d| d.key).collect();
    for (k, raw) in sets {
        let slot = obj
            .get_mut(k.as_str())
            .ok_or_else(|| SimError::UnknownKey {
                key: k.clone(),
                valid: keys.clone(),
            })?;
        let value = parse_like(k, slot, raw)?;
        *slot = value;
        // Type errors name the key: deserialize the one field through a clone of the whole.
        if let Err(e) = serde_json::from_value::<P>(Value::Object(obj.clone())) {
            return Err(SimError::InvalidValue {
                key: k.clone(),
                value: raw.clone(),
                reason: e.to_string(),
            });
        }
    }
    let p: P = serde_json::from_value(v).map_err(|e| crate::error::config(e.to_string()))?;
    p.validate()?;
    Ok(p)
}

/// The parameters as JSON (the metrics' `parameters` entry).
#[must_use]
pub fn to_json<P: Serialize>(p: &P) -> Value {
    serde_json::to_value(p).unwrap_or(Value::Null)
}

/// How a number must compare with a bound.
#[derive(Debug, Clone, Copy)]
pub enum Bound {
    /// `x > b`.
    Above(f64),
    /// `x ≥ b`.
    AtLeast(f64),
}

/// Check `x` against `bound`.
///
/// # Errors
/// [`SimError::InvalidValue`] naming `key`.
pub fn check(key: &str, x: f64, bound: Bound) -> Result<()> {
    let (ok, op, b) = match bound {
        Bound::Above(b) => (x > b, ">", b),
        Bound::AtLeast(b) => (x >= b, "≥", b),
    };
    if ok && x.is_finite() {
        Ok(())
    } else {
        Err(SimError::InvalidValue {
            key: key.into(),
            value: x.to_string(),
            reason: format!("must be {op} {b}"),
        })
    }
}

/// `x > 0` (finite).
///
/// # Errors
/// As [`check`].
pub fn positive(key: &str, x: f64) -> Result<()> {
    check(key, x, Bound::Above(0.0))
}

/// A count of physics substeps per control period: 1 to [`MAX_SUBSTEPS`](crate::scene::MAX_SUBSTEPS).
///
/// # Errors
/// [`SimError::InvalidConfig`] naming `key`.
pub fn substeps(key: &str, n: u64) -> Result<()> {
    if (1..=crate::scene::MAX_SUBSTEPS as u64).contains(&n) {
        Ok(())
    } else {
        Err(crate::error::config(format!(
            "{key} must be 1 to {}, got {n}",
            crate::scene::MAX_SUBSTEPS
        )))
    }
}

/// `x ≥ 0` (finite).
///
/// # Errors
/// As [`check`].
pub fn non_negative(key: &str, x: f64) -> Result<()> {
    check(key, x, Bound::AtLeast(0.0))
}

/// Every entry `> 0` or `< 0` as `sign` says, and exactly `n` entries if `n` is given.
///
/// # Errors
/// [`SimError::InvalidValue`] naming `key`.
pub fn list(key: &str, v: &[f64], n: Option<usize>, positive_entries: Option<bool>) -> Result<()> {
    let bad = |reason: String| SimError::InvalidValue {
        key: key.into(),
        value: render(&serde_json::json!(v)),
        reason,
    };
    if let Some(n) = n {
        if v.len() != n {
            return Err(bad(format!("{n} comma-separated numbers")));
        }
    }
    if v.is_empty() {
        return Err(bad("at least one number".into()));
    }
    match positive_entries {
        Some(true) if !v.iter().all(|x| *x > 0.0) => Err(bad("every entry must be > 0".into())),
        Some(false) if !v.iter().all(|x| *x < 0.0) => Err(bad("every entry must be < 0".into())),
        _ => Ok(()),
    }
}
