//! Scenario parameters: declared defaults, `--set` overrides, typed access.

use crate::error::{Result, SimError};
use std::collections::BTreeMap;

/// One declared parameter.
#[derive(Debug, Clone, Copy)]
pub struct Param {
    /// Key.
    pub key: &'static str,
    /// Default value (as typed on the command line).
    pub default: &'static str,
    /// What it is (units, source).
    pub help: &'static str,
}

/// The parameter values of one run: defaults merged with overrides.
#[derive(Debug, Clone)]
pub struct Params {
    values: BTreeMap<&'static str, String>,
}

impl Params {
    /// Merge `sets` into the declared defaults.
    ///
    /// # Errors
    /// [`SimError::UnknownKey`] for a key that is not declared.
    pub fn new(declared: &'static [Param], sets: &[(String, String)]) -> Result<Self> {
        let mut values: BTreeMap<&'static str, String> = declared
            .iter()
            .map(|p| (p.key, p.default.to_string()))
            .collect();
        for (k, v) in sets {
            match declared.iter().find(|p| p.key == k) {
                Some(p) => {
                    values.insert(p.key, v.clone());
                }
                None => {
                    return Err(SimError::UnknownKey {
                        key: k.clone(),
                        valid: declared.iter().map(|p| p.key.to_string()).collect(),
                    })
                }
            }
        }
        Ok(Params { values })
    }

    fn raw(&self, key: &str) -> Result<&str> {
        self.values
            .get(key)
            .map(String::as_str)
            .ok_or_else(|| SimError::UnknownKey {
                key: key.into(),
                valid: self.values.keys().map(|k| k.to_string()).collect(),
            })
    }

    /// A string value.
    ///
    /// # Errors
    /// Unknown key.
    pub fn str(&self, key: &str) -> Result<String> {
        self.raw(key).map(str::to_string)
    }

    /// A string value that must be one of `choices`.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`] listing the choices.
    pub fn choice(&self, key: &str, choices: &[&str]) -> Result<String> {
        let v = self.raw(key)?;
        if choices.contains(&v) {
            Ok(v.to_string())
        } else {
            Err(SimError::InvalidValue {
                key: key.into(),
                value: v.into(),
                reason: format!("one of: {}", choices.join(", ")),
            })
        }
    }

    /// A finite number.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`].
    pub fn f64(&self, key: &str) -> Result<f64> {
        let v = self.raw(key)?;
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| SimError::InvalidValue {
                key: key.into(),
                value: v.into(),
                reason: "a finite number".into(),
            })
    }

    /// A number with a lower bound.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`].
    pub fn f64_min(&self, key: &str, min: f64, inclusive: bool) -> Result<f64> {
        let x = self.f64(key)?;
        if x > min || (inclusive && x == min) {
            Ok(x)
        } else {
            let op = if inclusive { "≥" } else { ">" };
            Err(SimError::InvalidValue {
                key: key.into(),
                value: x.to_string(),
                reason: format!("must be {op} {min}"),
            })
        }
    }

    /// A comma-separated list of finite numbers.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`].
    pub fn list(&self, key: &str) -> Result<Vec<f64>> {
        let v = self.raw(key)?;
        v.split(',')
            .map(|s| s.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| SimError::InvalidValue {
                key: key.into(),
                value: v.into(),
                reason: "comma-separated numbers".into(),
            })
    }

    /// A non-negative integer.
    ///
    /// # Errors
    /// [`SimError::InvalidValue`].
    pub fn usize(&self, key: &str) -> Result<usize> {
        let v = self.raw(key)?;
        v.trim()
            .parse::<usize>()
            .map_err(|_| SimError::InvalidValue {
                key: key.into(),
                value: v.into(),
                reason: "a non-negative integer".into(),
            })
    }

    /// Every value, for the metrics' `parameters` entry.
    #[must_use]
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.values
                .iter()
                .map(|(k, v)| ((*k).to_string(), serde_json::Value::String(v.clone())))
                .collect(),
        )
    }
}
