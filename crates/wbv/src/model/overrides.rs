//! `--set PATH=VALUE`: change any number of a model before it is validated. The fields a
//! path may name are listed once, in [`super::number::FIELDS`].
//!
//! A path is `ITEM.FIELD`, where ITEM is the name of a body, link or contact (a link without an
//! explicit name is `upper-lower`), e.g. `seat-body.k=3000`, `head.mass=4.5`,
//! `body.pitch_inertia=3500`, `front.x=1.2`, `seat-body.lower_at.z=0.7`, `body.sway=true`.
//! Values are SI numbers, `true`/`false` for freedoms, or text for text fields.

use super::number::{split_path, ItemKind};
use crate::error::{Result, WbvError};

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
    for kind in [ItemKind::Body, ItemKind::Link, ItemKind::Contact] {
        let array = kind.array();
        let Some(toml::Value::Array(entries)) = table.get_mut(array) else { continue };
        for entry in entries.iter_mut() {
            let Some(t) = entry.as_table_mut() else { continue };
            let name = item_name(array, t);
            if name != item {
                names.push(name);
                continue;
            }
            if !kind.fields().any(|f| f == field) {
                return Err(err(path, format!("{array} '{item}' has no field '{field}'; its fields are {}", kind.fields().collect::<Vec<_>>().join(", "))));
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
