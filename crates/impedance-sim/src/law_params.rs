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
    /// Its own keywords, where it takes an object (`observer.gain`, a reaction's `when`).
    pub parts: Vec<Field>,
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
    /// The keywords `set_params` changes on a running law (`Described::RUN_TIME`); the others
    /// only construction sets. Empty for a shared piece.
    pub run_time: &'static [&'static str],
    /// A piece the laws share (a field of theirs: limits, tank, friction), not a law.
    pub shared: bool,
}

macro_rules! described {
    ($class:expr, $c:expr, $ty:ty) => {
        DescribedLaw {
            kind: <<$ty as LawParams>::Law as Described>::KIND,
            class: $class,
            c_prefix: $c,
            summary: summary::<$ty>,
            fields: fields::<$ty>,
            run_time: <<$ty as LawParams>::Law as Described>::RUN_TIME,
            shared: false,
        }
    };
    (piece $kind:literal, $class:expr, $ty:ty) => {
        DescribedLaw {
            kind: $kind,
            class: $class,
            c_prefix: None,
            summary: summary::<$ty>,
            fields: fields::<$ty>,
            run_time: &[],
            shared: true,
        }
    };
}

use impedance_core::control::params::{Described, LawParams};

/// Every described law, and the safety limits and energy tank they share.
pub const LAWS: [DescribedLaw; 13] = [
    described!(
        Some("CartesianImpedance"),
        Some("cartesian"),
        params::Cartesian
    ),
    described!(Some("HoganImpedance"), Some("hogan"), params::Hogan),
    described!(Some("JointPid"), Some("joint_pid"), params::JointPid),
    described!(
        Some("AdaptiveForceTracking"),
        Some("adaptive_force"),
        params::Adaptive
    ),
    described!(Some("NullspacePosture"), None, params::Nullspace),
    described!(Some("CooperativeImpedance"), None, params::Cooperative),
    described!(None, None, params::Cic),
    described!(None, None, params::OneDof),
    described!(piece "limits", Some("SafetyLimits"), params::Limits),
    described!(piece "tank", Some("EnergyTank"), params::Tank),
    described!(piece "friction", None, params::Friction),
    described!(piece "limit_avoidance", None, params::LimitAvoidance),
    described!(piece "supervision", None, params::Supervision),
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

/// The keywords of description `P`, required ones first (then in the schema's order), each
/// with its sub-keywords where it takes an object of its own.
#[must_use]
pub fn fields<P: JsonSchema>() -> Vec<Field> {
    let schema = schema::<P>();
    object_fields(&schema, &schema, 3)
}

/// The keywords of `object` (a schema with `properties`; `$defs` in `root`), `depth` levels
/// of sub-keywords deep.
fn object_fields(root: &Value, object: &Value, depth: usize) -> Vec<Field> {
    let required: Vec<&str> = object
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let Some(props) = object.get("properties").and_then(Value::as_object) else {
        return Vec::new();
    };
    let def = |p: &str| root.get("$defs")?.get(p);
    let def_doc = |p: &str| {
        let doc = def(p)?.get("description")?.as_str()?;
        doc.split("\n\n").next().map(one_line)
    };
    let mut out: Vec<Field> = props
        .iter()
        .map(|(name, prop)| {
            // A piece, a list of pieces, or an object written in place.
            let inner = piece(prop)
                .or_else(|| prop.get("items").and_then(piece))
                .and_then(def)
                .or_else(|| prop.get("properties").map(|_| prop));
            Field {
                name: name.clone(),
                required: required.contains(&name.as_str()),
                doc: one_line(
                    prop.get("description")
                        .and_then(Value::as_str)
                        .unwrap_or(""),
                ),
                kind: piece(prop).and_then(def_doc),
                parts: match inner {
                    Some(o) if depth > 0 => sub_fields(root, o, depth - 1),
                    _ => Vec::new(),
                },
                schema: prop.clone(),
            }
        })
        .collect();
    out.sort_by_key(|f| !f.required);
    out
}

/// The sub-keywords of a field's object: its properties, or for a choice of tagged objects
/// (`{"force": {…}}` or `{"elapsed": 0.1}`) one entry per tag.
fn sub_fields(root: &Value, object: &Value, depth: usize) -> Vec<Field> {
    let Some(variants) = object.get("oneOf").and_then(Value::as_array) else {
        return object_fields(root, object, depth);
    };
    variants
        .iter()
        .filter(|v| v.get("properties").is_some())
        .flat_map(|v| {
            let doc = one_line(v.get("description").and_then(Value::as_str).unwrap_or(""));
            object_fields(root, v, depth).into_iter().map(move |mut f| {
                if f.doc.is_empty() {
                    f.doc.clone_from(&doc);
                }
                f.required = false;
                f
            })
        })
        .collect()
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
    read(json, |_| Ok(()))
}

/// Description `current` with the keys of the JSON object `changes` replaced (a run-time
/// change by name: `{"k_t": 800}`), the keys and values checked as [`from_json`] checks them.
///
/// # Errors
/// As [`from_json`].
pub fn with_changes<P: DeserializeOwned + JsonSchema + serde::Serialize>(
    current: &P,
    changes: &str,
) -> Result<P> {
    read(changes, |object| {
        let Ok(Value::Object(mut merged)) = serde_json::to_value(current) else {
            return Err("the current parameters are not a JSON object".into());
        };
        merged.append(object);
        *object = merged;
        Ok(())
    })
}

/// A description from the JSON object `json`, after `edit` of the object.
fn read<P: DeserializeOwned + JsonSchema>(
    json: &str,
    edit: impl FnOnce(&mut serde_json::Map<String, Value>) -> std::result::Result<(), String>,
) -> Result<P> {
    let bad = |key: &str, reason: String| SimError::InvalidValue {
        key: key.into(),
        value: json.chars().take(120).collect(),
        reason,
    };
    let value: Value = serde_json::from_str(json).map_err(|e| bad("params", e.to_string()))?;
    let Value::Object(mut object) = value else {
        return Err(bad(
            "params",
            "must be a JSON object (key: value, …)".into(),
        ));
    };
    edit(&mut object).map_err(|e| bad("params", e))?;
    serde_path_to_error::deserialize(Value::Object(object)).map_err(|e| {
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
        if law.shared {
            "shared by the laws"
        } else {
            "control law"
        },
        law.class.map_or(
            if law.shared {
                "a field of each law in every front end".into()
            } else {
                "Rust only".into()
            },
            |c| format!("Python: {c}")
        ),
        law.c_prefix
            .map_or(String::new(), |p| format!(", C: imp_{p}_new")),
        (law.summary)()
    );
    for f in &fields {
        let mark = if law.run_time.contains(&f.name.as_str()) {
            "*"
        } else {
            " "
        };
        out.push_str(&format!(
            " {mark} {:<width$}  {:<12}  {}\n",
            f.name,
            default_text(f),
            f.doc
        ));
        // A shared piece shows its objects' keywords too (a law's own listing stays short:
        // `impedance describe <piece>` has them).
        if law.shared {
            render_parts(&mut out, &f.parts, &f.name);
        }
    }
    if !law.run_time.is_empty() {
        out.push_str("* changes on a running law (set_params); the others only when it is built\n");
    }
    out
}

/// `= default`, `(required)`, or `(one of)` for a choice's tags.
fn default_text(f: &Field) -> String {
    match f.schema.get("default") {
        Some(d) => format!("= {d}"),
        None if f.required => "(required)".into(),
        None => "(one of)".into(),
    }
}

/// `parts` of the field `path`, one line each as `path.name`, their own parts below.
fn render_parts(out: &mut String, parts: &[Field], path: &str) {
    for p in parts {
        let name = format!("{path}.{}", p.name);
        out.push_str(&format!(
            "     {name:<36}  {:<12}  {}\n",
            default_text(p),
            p.doc
        ));
        render_parts(out, &p.parts, &name);
    }
}

/// `impedance describe <law> --json`: kind, class, C prefix, summary and the fields (each
/// with its `parts`, the keywords of an object it takes).
#[must_use]
pub fn description(law: &DescribedLaw) -> Value {
    fn field_json(f: &Field, run_time: &[&str]) -> Value {
        let parts: Vec<Value> = f.parts.iter().map(|p| field_json(p, &[])).collect();
        serde_json::json!({
            "name": f.name, "required": f.required, "doc": f.doc,
            "default": f.schema.get("default").cloned().unwrap_or(Value::Null),
            "run_time": run_time.contains(&f.name.as_str()),
            "parts": parts,
        })
    }
    let fields: Vec<Value> = (law.fields)()
        .iter()
        .map(|f| field_json(f, law.run_time))
        .collect();
    serde_json::json!({
        "kind": law.kind, "class": law.class, "c_prefix": law.c_prefix,
        "summary": (law.summary)(), "params": fields,
    })
}

/// One key of the header's parameter list, named `name`.
fn c_field(out: &mut String, f: &Field, name: &str, run_time: bool) {
    let default = default_text(f)
        .replace("= ", "default ")
        .replace(['(', ')'], "");
    let run_time = if run_time { ", run-time" } else { "" };
    out.push_str(&wrap(
        &format!(
            "\"{name}\" ({default}{run_time}): {}",
            f.doc.replace("*/", "* /")
        ),
        " *     ",
        89,
    ));
}

/// The keys of the objects a piece's key takes, as `"path.key"`.
fn c_parts(out: &mut String, parts: &[Field], path: &str) {
    for p in parts {
        let name = format!("{path}.{}", p.name);
        c_field(out, p, &name, false);
        c_parts(out, &p.parts, &name);
    }
}

/// The C header's list of every law's parameters (its trailer): the keys of the JSON object
/// each `imp_<law>_new` takes, with their docs, units and defaults.
#[must_use]
pub fn c_parameter_list() -> String {
    let mut out = String::from(
        "/* Parameters: the keys of the JSON object imp_<law>_new takes and imp_<law>_params\n \
         * gives back, from the core's description of each law (impedance describe <law>).\n \
         * JSON has no infinity: null stands for +INFINITY in a gain or limit. A gain is a\n \
         * number, an array (a diagonal, or one per joint) or an array of rows. The keys\n \
         * marked run-time are the ones imp_<law>_set_params changes on a running law.\n",
    );
    for law in &LAWS {
        let head = match law.c_prefix {
            Some(p) => format!("imp_{p}_new (\"{}\"):", law.kind),
            None if law.shared => {
                format!("\"{}\" of every law (an object):", law.kind)
            }
            None => continue,
        };
        out.push_str(" *\n");
        out.push_str(&wrap(&format!("{head} {}", (law.summary)()), " * ", 93));
        for f in (law.fields)() {
            let run_time = law.run_time.contains(&f.name.as_str());
            c_field(&mut out, &f, &f.name, run_time);
            if law.shared {
                c_parts(&mut out, &f.parts, &f.name);
            }
        }
    }
    out.push_str(" */\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_replace_their_keys_and_are_checked_as_a_description_is() {
        let now = params::Cartesian::new(100.0, 10.0);
        let changed: params::Cartesian =
            with_changes(&now, r#"{"k_t": [1, 2, 3], "gravity_compensation": false}"#).unwrap();
        assert_eq!(changed.k_t, params::Gain::Vector(vec![1.0, 2.0, 3.0]));
        assert!(!changed.gravity_compensation);
        assert_eq!(
            (changed.k_o, changed.k_c),
            (now.k_o.clone(), now.k_c.clone())
        );
        let unknown = with_changes(&now, r#"{"k_q": 1}"#).unwrap_err().to_string();
        assert!(
            unknown.contains("k_q") && unknown.contains("k_t"),
            "{unknown}"
        );
        let wrong = with_changes(&now, r#"{"k_t": "stiff"}"#)
            .unwrap_err()
            .to_string();
        assert!(wrong.contains("`k_t`") && wrong.contains("N/m"), "{wrong}");
        assert!(with_changes(&now, "[1]").is_err());
    }

    #[test]
    fn describe_marks_the_run_time_fields() {
        let law = find("cartesian").unwrap();
        let text = render(law);
        let marked = |name: &str| text.contains(&format!("\n * {name} "));
        let plain = |name: &str| text.contains(&format!("\n   {name} "));
        assert!(
            marked("k_t") && marked("limits") && plain("frame") && plain("tank"),
            "{text}"
        );
        let json = description(law);
        let fields = json["params"].as_array().unwrap();
        let flag = |n: &str| fields.iter().find(|f| f["name"] == n).unwrap()["run_time"].clone();
        assert_eq!(
            (flag("limits"), flag("tank")),
            (Value::Bool(true), Value::Bool(false))
        );
        assert!(c_parameter_list().contains("\"k_t\" (required, run-time)"));
    }
}
