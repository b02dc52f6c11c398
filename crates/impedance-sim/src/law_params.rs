//! The laws' descriptions (the core's `control::params`) as every front end shows them: their
//! keywords with docs and units (`impedance describe <law>`, Python's stub, the C header's
//! parameter list), and reading one from JSON (the C ABI's constructors) with an error that
//! names the field and its unit. A law is listed here once ([`LAWS`]); its fields come from its
//! description's JSON Schema, so a new field needs no edit here.

use crate::error::{Result, SimError};
use crate::text::wrap;
use impedance_core::control::params;
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// One keyword of a description.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The keyword (JSON key, Python keyword).
    pub name: String,
    /// Whether it has no default.
    pub required: bool,
    /// Its doc comment on one line (units, default).
    pub doc: String,
    /// The doc of the shared piece it takes (`Gain`, `FrameRef`, …), first paragraph.
    pub kind: Option<String>,
    /// Its JSON Schema (type, default).
    pub schema: Value,
}

/// A described law (or a shared piece with a front-end class of its own).
#[derive(Debug, Clone, Copy)]
pub struct DescribedLaw {
    /// The core's name of the law (`Described::KIND`), `impedance describe`'s argument.
    pub kind: &'static str,
    /// Its Python class, if Python has the law.
    pub class: Option<&'static str>,
    /// The C ABI's prefix (`imp_<prefix>_new`), if the ABI has the law.
    pub c_prefix: Option<&'static str>,
    /// Its summary (the description's doc comment).
    pub summary: fn() -> String,
    /// Its keywords, required ones first.
    pub fields: fn() -> Vec<Field>,
}

macro_rules! described {
    ($kind:expr, $class:expr, $c:expr, $ty:ty) => {
        DescribedLaw {
            kind: $kind,
            class: $class,
            c_prefix: $c,
            summary: summary::<$ty>,
            fields: fields::<$ty>,
        }
    };
}

use impedance_core::control::params::Described as _;
use impedance_core::control::{
    AdaptiveForceTracking, AdmittanceControl, CartesianImpedance, CooperativeImpedance,
    HoganImpedance, JointPid, NullspacePosture, OneDofImpedance,
};

/// Every described law, and the safety limits and energy tank they share.
pub const LAWS: [DescribedLaw; 10] = [
    described!(
        CartesianImpedance::KIND,
        Some("CartesianImpedance"),
        Some("cartesian"),
        params::Cartesian
    ),
    described!(
        HoganImpedance::KIND,
        Some("HoganImpedance"),
        Some("hogan"),
        params::Hogan
    ),
    described!(
        JointPid::KIND,
        Some("JointPid"),
        Some("joint_pid"),
        params::JointPid
    ),
    described!(
        AdaptiveForceTracking::KIND,
        Some("AdaptiveForceTracking"),
        Some("adaptive_force"),
        params::Adaptive
    ),
    described!(
        NullspacePosture::KIND,
        Some("NullspacePosture"),
        None,
        params::Nullspace
    ),
    described!(
        CooperativeImpedance::KIND,
        Some("CooperativeImpedance"),
        None,
        params::Cooperative
    ),
    described!(AdmittanceControl::KIND, None, None, params::Cic),
    described!(OneDofImpedance::KIND, None, None, params::OneDof),
    described!("limits", Some("SafetyLimits"), None, params::Limits),
    described!("tank", Some("EnergyTank"), None, params::Tank),
];

/// The law (or piece) called `name`: its kind or its Python class.
///
/// # Errors
/// [`SimError::UnknownKey`] listing the kinds.
pub fn find(name: &str) -> Result<&'static DescribedLaw> {
    LAWS.iter()
        .find(|l| l.kind == name || l.class == Some(name))
        .ok_or_else(|| SimError::UnknownKey {
            key: name.into(),
            valid: LAWS.iter().map(|l| l.kind.to_string()).collect(),
        })
}

/// A doc comment on one line, rustdoc's escaped brackets as brackets.
fn one_line(doc: &str) -> String {
    doc.replace('\n', " ")
        .replace("[`", "`")
        .replace("`]", "`")
        .replace("\\[", "[")
        .replace("\\]", "]")
}

/// The shared piece a field's schema refers to (directly or as `Option`), if any.
fn piece(prop: &Value) -> Option<&str> {
    let direct = prop.get("$ref").and_then(Value::as_str);
    let optional = || {
        prop.get("anyOf")?
            .as_array()?
            .iter()
            .find_map(|v| v.get("$ref").and_then(Value::as_str))
    };
    direct.or_else(optional)?.strip_prefix("#/$defs/")
}

fn schema<P: JsonSchema>() -> Value {
    serde_json::to_value(schemars::schema_for!(P)).unwrap_or(Value::Null)
}

/// The description's own doc comment.
#[must_use]
pub fn summary<P: JsonSchema>() -> String {
    one_line(
        schema::<P>()
            .get("description")
            .and_then(Value::as_str)
            .unwrap_or(""),
    )
}

/// The keywords of description `P`, required ones first (then in the schema's order).
#[must_use]
pub fn fields<P: JsonSchema>() -> Vec<Field> {
    let schema = schema::<P>();
    let required: Vec<&str> = schema
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let Some(props) = schema.get("properties").and_then(Value::as_object) else {
        return Vec::new();
    };
    let def_doc = |p: &str| {
        let doc = schema.get("$defs")?.get(p)?.get("description")?.as_str()?;
        doc.split("\n\n").next().map(one_line)
    };
    let mut out: Vec<Field> = props
        .iter()
        .map(|(name, prop)| Field {
            name: name.clone(),
            required: required.contains(&name.as_str()),
            doc: one_line(
                prop.get("description")
                    .and_then(Value::as_str)
                    .unwrap_or(""),
            ),
            kind: piece(prop).and_then(def_doc),
            schema: prop.clone(),
        })
        .collect();
    out.sort_by_key(|f| !f.required);
    out
}

/// The message of a value of `field` that does not deserialise: the field, its doc (units),
/// what it takes and what was given.
#[must_use]
pub fn field_error(fields: &[Field], field: &str, inner: &str, got: &str) -> String {
    let found = fields.iter().find(|f| f.name == field);
    let doc = found.map_or(String::new(), |f| format!(" ({})", f.doc));
    let inner = match found.and_then(|f| f.kind.as_deref()) {
        Some(kind) if inner.contains("did not match any variant") => {
            format!("expected {}", kind.trim_end_matches('.'))
        }
        _ => inner.to_string(),
    };
    format!("`{field}`{doc}: {inner}{got}")
}

/// A core error's message about field `what` of a description with `fields`, with the
/// field's doc (what it is, its unit) after it.
#[must_use]
pub fn annotate(message: String, what: Option<&str>, fields: &[Field]) -> String {
    let field = what
        .and_then(|w| w.split('.').next())
        .and_then(|w| fields.iter().find(|f| f.name == w));
    match field {
        Some(f) => format!("{message} ({}: {})", f.name, f.doc),
        None => message,
    }
}

/// Description `P` from a JSON object.
///
/// # Errors
/// [`SimError::InvalidValue`] naming the field (an unknown key names the valid ones, a missing
/// one says so); a text that is not a JSON object (an array would fill the fields by
/// position) is refused too.
pub fn from_json<P: DeserializeOwned + JsonSchema>(json: &str) -> Result<P> {
    let bad = |key: &str, reason: String| SimError::InvalidValue {
        key: key.into(),
        value: json.chars().take(120).collect(),
        reason,
    };
    let value: Value = serde_json::from_str(json).map_err(|e| bad("params", e.to_string()))?;
    if !value.is_object() {
        return Err(bad(
            "params",
            "must be a JSON object (key: value, …)".into(),
        ));
    }
    serde_path_to_error::deserialize(value).map_err(|e| {
        let (key, message) = path_error(e, &fields::<P>(), |_| String::new());
        bad(&key, message)
    })
}

/// The field and message of a value that did not deserialise into a description with
/// `fields`: the field's doc (units), what it takes, the path inside it, and `got(field)`
/// (what was given, if the caller can say).
pub fn path_error<E: std::fmt::Display>(
    e: serde_path_to_error::Error<E>,
    fields: &[Field],
    got: impl Fn(&str) -> String,
) -> (String, String) {
    let path = e.path().to_string();
    let field = e.path().iter().next().map(|s| s.to_string());
    let key = field.unwrap_or_else(|| "params".into());
    let inner = e.into_inner().to_string();
    let mut message = field_error(fields, &key, &inner, &got(&key));
    if path != key && path != "." {
        message = format!("`{path}` in {message}");
    }
    (key, message)
}

/// `impedance describe <law>`: the summary and one line per keyword.
#[must_use]
pub fn render(law: &DescribedLaw) -> String {
    let fields = (law.fields)();
    let width = fields.iter().map(|f| f.name.len()).max().unwrap_or(0);
    let mut out = format!(
        "{} — {} ({}{})\n{}\nparameters (required first):\n",
        law.kind,
        if law.kind == "limits" || law.kind == "tank" {
            "shared by the laws"
        } else {
            "control law"
        },
        law.class
            .map_or("Rust only".into(), |c| format!("Python: {c}")),
        law.c_prefix
            .map_or(String::new(), |p| format!(", C: imp_{p}_new")),
        (law.summary)()
    );
    for f in fields {
        let default = f
            .schema
            .get("default")
            .map_or_else(|| "(required)".to_string(), |d| format!("= {d}"));
        out.push_str(&format!("  {:<width$}  {default:<12}  {}\n", f.name, f.doc));
    }
    out
}

/// `impedance describe <law> --json`: kind, class, C prefix, summary and the fields.
#[must_use]
pub fn description(law: &DescribedLaw) -> Value {
    let fields: Vec<Value> = (law.fields)()
        .into_iter()
        .map(|f| {
            serde_json::json!({
                "name": f.name, "required": f.required, "doc": f.doc,
                "default": f.schema.get("default").cloned().unwrap_or(Value::Null),
            })
        })
        .collect();
    serde_json::json!({
        "kind": law.kind, "class": law.class, "c_prefix": law.c_prefix,
        "summary": (law.summary)(), "params": fields,
    })
}

/// The C header's list of every law's parameters (its trailer): the keys of the JSON object
/// each `imp_<law>_new` takes, with their docs, units and defaults.
#[must_use]
pub fn c_parameter_list() -> String {
    let mut out = String::from(
        "/* Parameters: the keys of the JSON object imp_<law>_new takes and imp_<law>_params\n \
         * gives back, from the core's description of each law (impedance describe <law>).\n \
         * JSON has no infinity: null stands for +INFINITY in a gain or limit. A gain is a\n \
         * number, an array (a diagonal, or one per joint) or an array of rows.\n",
    );
    for law in &LAWS {
        let head = match law.c_prefix {
            Some(p) => format!("imp_{p}_new (\"{}\"):", law.kind),
            None if law.kind == "limits" || law.kind == "tank" => {
                format!("\"{}\" of every law (an object):", law.kind)
            }
            None => continue,
        };
        out.push_str(" *\n");
        out.push_str(&wrap(&format!("{head} {}", (law.summary)()), " * ", 93));
        for f in (law.fields)() {
            let default = f
                .schema
                .get("default")
                .map_or_else(|| "required".to_string(), |d| format!("default {d}"));
            out.push_str(&wrap(
                &format!("\"{}\" ({default}): {}", f.name, f.doc.replace("*/", "* /")),
                " *     ",
                89,
            ));
        }
    }
    out.push_str(" */\n");
    out
}
