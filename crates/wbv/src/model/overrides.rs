//! `--set PATH=VALUE`: change any number of a model before it is validated.
//!
//! A path is `ITEM.FIELD`, where ITEM is the name of a body, link or contact (a link without an
//! explicit name is `upper-lower`), e.g. `seat-body.k=3000`, `head.mass=4.5`,
//! `body.pitch_inertia=3500`, `front.x=1.2`, `seat-body.lower_at.z=0.7`, `body.sway=true`.
//! Values are SI numbers, `true`/`false` for freedoms, or text for text fields.

use crate::error::{Result, WbvError};

const BODY_FIELDS: &[&str] = &["mass", "pitch_inertia", "roll_inertia", "yaw_inertia", "surge", "sway", "symbol", "coordinate", "note"];
const LINK_FIELDS: &[&str] = &[
    "k",
    "c",
    "upper",
    "lower",
    "k_symbol",
    "c_symbol",
    "note",
    "axis",
    "upper_at.x",
    "upper_at.y",
    "upper_at.z",
    "lower_at.x",
    "lower_at.y",
    "lower_at.z",
    "contact",
    "stops.extension",
    "stops.compression",
    "stops.k",
    "stops.c",
    "stops.from",
];
const CONTACT_FIELDS: &[&str] = &["x", "delay", "track", "symbol"];

/// Applies one `PATH=VALUE` to the model's TOML table; returns the sentence that records it
/// ("seat-body.k = 3000 (was 2943)"), which the model's notes carry into every output.
pub fn apply(table: &mut toml::Table, set: &str) -> Result<String> {
    let err = |path: &str, message: String| WbvError::Override { path: path.to_string(), message };
    let Some((path, value)) = set.split_once('=') else {
        return Err(err(set, "expected PATH=VALUE, e.g. seat-body.k=3000".into()));
    };
    let (path, value) = (path.trim(), value.trim());
    let Some((item, field)) = split_path(path) else {
        return Err(err(path, "expected ITEM.FIELD, e.g. seat-body.k".into()));
    };
    let value = match (value.parse::<f64>(), value) {
        (Ok(v), _) => toml::Value::Float(v),
        (Err(_), "true") => toml::Value::Boolean(true),
        (Err(_), "false") => toml::Value::Boolean(false),
        (Err(_), _) => toml::Value::String(value.to_string()),
    };
    let mut names = Vec::new();
    for (array, fields) in [("body", BODY_FIELDS), ("link", LINK_FIELDS), ("contact", CONTACT_FIELDS)] {
        let Some(toml::Value::Array(entries)) = table.get_mut(array) else { continue };
        for entry in entries.iter_mut() {
            let Some(t) = entry.as_table_mut() else { continue };
            let name = item_name(array, t);
            if name != item {
                names.push(name);
                continue;
            }
            if !fields.contains(&field) {
                return Err(err(path, format!("{array} '{item}' has no field '{field}'; its fields are {}", fields.join(", "))));
            }
            match field.split_once('.') {
                Some((point, coord)) => {
                    let p = t.entry(point).or_insert_with(|| toml::Value::Table(Default::default()));
                    match p.as_table_mut() {
                        Some(p) => {
                            let was = p.insert(coord.to_string(), value.clone());
                            return Ok(record(path, &value, was));
                        }
                        None => return Err(err(path, format!("{point} is not a point table"))),
                    }
                }
                None => {
                    let was = t.insert(field.to_string(), value.clone());
                    return Ok(record(path, &value, was));
                }
            }
        }
    }
    Err(err(path, format!("no body, link or contact is named '{item}'{}", crate::names::did_you_mean(item, names.iter().map(|n| n.as_str())))))
}

/// A path's item and field: `ITEM.FIELD` at the first dot (`seat-body.lower_at.z` →
/// `seat-body`, `lower_at.z`); item names never hold a dot. The one grammar of `--set` paths,
/// for the TOML ([`apply`]) and for a built model ([`super::number::Target::resolve`]).
pub fn split_path(path: &str) -> Option<(&str, &str)> {
    path.split_once('.')
}

fn item_name(array: &str, t: &toml::Table) -> String {
    let get = |k: &str| t.get(k).and_then(|v| v.as_str()).unwrap_or("").to_string();
    match (array, t.get("name").and_then(|v| v.as_str())) {
        (_, Some(n)) => n.to_string(),
        ("link", None) => format!("{}-{}", get("upper"), get("lower")),
        _ => String::new(),
    }
}

fn record(path: &str, value: &toml::Value, was: Option<toml::Value>) -> String {
    let show = |v: &toml::Value| match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    match was {
        Some(w) => format!("{path} = {} (was {})", show(value), show(&w)),
        None => format!("{path} = {} (not in the model before)", show(value)),
    }
}
