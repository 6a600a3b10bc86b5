//! Reading model files: TOML text → overrides applied → [`Model`] → validated → assembled once,
//! so that a model that cannot be assembled is refused naming its file.

use super::parts::{self, Parts, Swaps};
use super::{overrides, validate, Model};
use crate::error::{Result, WbvError};
use std::path::Path;

/// Where a model's text came from, for messages ("model.toml", "preset saravanan-half-car").
#[derive(Debug, Clone)]
pub struct ModelSource {
    /// Human-readable name of the source.
    pub name: String,
    /// The TOML text.
    pub text: String,
}

/// Reads a model file, applies `--set` overrides, validates it and checks that it assembles.
pub fn load_model(path: &Path, sets: &[String]) -> Result<Model> {
    let text = std::fs::read_to_string(path).map_err(|e| WbvError::Unreadable { path: path.display().to_string(), reason: e.to_string() })?;
    parse_model(&ModelSource { name: path.display().to_string(), text }, sets)
}

/// Parses model TOML, applies `--set PATH=VALUE` overrides, validates the result and checks
/// that it assembles. A parts file (with `[parts]`) is composed first ([`parts`]).
pub fn parse_model(source: &ModelSource, sets: &[String]) -> Result<Model> {
    parse_model_with(source, sets, &Swaps::default())
}

/// The folder of a file source, for the relative paths of its parts.
fn source_dir(source: &ModelSource) -> Option<std::path::PathBuf> {
    let p = Path::new(&source.name);
    p.is_file().then(|| p.parent().map(Path::to_path_buf)).flatten()
}

/// As [`parse_model`], replacing parts first: in a parts file, its `[parts]` entries; in a flat
/// model, the parts found by [`parts::split`]. Overrides apply to the composed model.
pub fn parse_model_with(source: &ModelSource, sets: &[String], swaps: &Swaps) -> Result<Model> {
    parse(source, sets, swaps, true)
}

/// As [`parse_model_with`] without the check that the model assembles: for the optimiser's
/// probes of its bounds, where a candidate that cannot be assembled (two attachment points
/// that meet at a corner) is one the search penalises, not a fault of the spec.
pub(crate) fn parse_model_unassembled(source: &ModelSource, sets: &[String], swaps: &Swaps) -> Result<Model> {
    parse(source, sets, swaps, false)
}

fn parse(source: &ModelSource, sets: &[String], swaps: &Swaps, assemble: bool) -> Result<Model> {
    let mut table: toml::Table = toml::from_str(&source.text).map_err(|e| parse_error(source, &e))?;
    let invalid = |e: WbvError| match e {
        WbvError::Invalid { message, .. } => WbvError::Invalid { source_name: source.name.clone(), message },
        other => other,
    };
    if let Some(value) = table.remove("parts") {
        let mut p: Parts = value
            .try_into()
            .map_err(|e: toml::de::Error| WbvError::Parse { source_name: source.name.clone(), message: format!("[parts]: {}", decorate(e.message())) })?;
        let mut replaced = Vec::new();
        let prefix = parts::REPLACED_PREFIX;
        for (role, given, slot) in [("vehicle", &swaps.vehicle, &mut p.vehicle), ("seat", &swaps.seat, &mut p.seat), ("occupant", &swaps.occupant, &mut p.occupant)] {
            if let Some(v) = given {
                replaced.push(format!("{prefix}the {role} '{slot}' of parts file {} by '{v}'.", source.name));
                *slot = v.clone();
            }
        }
        if let Some(m) = &swaps.mount {
            let old = p.mount.as_ref().map(|o| format!("on '{}' at x = {} m, y = {} m", o.body, o.x, o.y)).unwrap_or_else(|| "the vehicle's default".into());
            replaced.push(format!("{prefix}the seat's mount of parts file {} ({old}) by '{}' at x = {} m, y = {} m, z = {} m.", source.name, m.body, m.x, m.y, m.z));
            p.mount = Some(m.clone());
        }
        let own: Model =
            toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| WbvError::Parse { source_name: source.name.clone(), message: decorate(e.message()) })?;
        let mut composed = parts::compose_parts(&p, own, source_dir(source).as_deref()).map_err(invalid)?;
        composed.model.notes.splice(0..0, replaced);
        return finish(source, composed, sets, assemble);
    }
    if !swaps.is_empty() {
        // Only the composed model need assemble.
        let flat = parse(source, &[], &Swaps::default(), false)?;
        let composed = parts::swap(&flat, swaps, source_dir(source).as_deref()).map_err(invalid)?;
        return finish(source, composed, sets, assemble);
    }
    let applied = sets.iter().map(|set| overrides::apply(&mut table, set)).collect::<Result<Vec<_>>>()?;
    // Re-serialising loses spans, so schema errors are first checked on the original text
    // (where lines are meaningful) and only then on the overridden table.
    let _: Model = toml::from_str(&source.text).map_err(|e| parse_error(source, &e))?;
    let mut model: Model = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| WbvError::Parse { source_name: with_sets(&source.name, sets), message: decorate(e.message()) })?;
    validate::validate(&model).map_err(|message| {
        // With overrides the value at fault may be one of them, not the file's line.
        let line = if sets.is_empty() { locate(&source.text, &message) } else { None };
        WbvError::Invalid {
            source_name: match line {
                Some(l) => format!("{}, line {l}", source.name),
                None => with_sets(&source.name, sets),
            },
            message,
        }
    })?;
    if assemble {
        assembles(&model, with_sets(&source.name, sets), sets.is_empty().then_some(source.text.as_str()))?;
    }
    record_sets(&mut model, applied);
    Ok(model)
}

/// A model that validates may still not assemble (a freedom no link restrains, a link that
/// cannot act along its axis): checked where the file is known, so that the error names it,
/// and the item's line where `text` is the model's own (no overrides, no parts), instead of
/// only "model".
fn assembles(model: &Model, source_name: String, text: Option<&str>) -> Result<()> {
    match crate::assembly::LinearSystem::assemble(model) {
        Err(WbvError::Invalid { message, .. }) => {
            let source_name = match text.and_then(|t| locate(t, &message)) {
                Some(l) => format!("{source_name}, line {l}"),
                None => source_name,
            };
            Err(WbvError::Invalid { source_name, message })
        }
        Err(e) => Err(e),
        Ok(_) => Ok(()),
    }
}

/// The source's name with the overrides applied to it, for errors that may be theirs.
fn with_sets(name: &str, sets: &[String]) -> String {
    if sets.is_empty() {
        name.to_string()
    } else {
        format!("{name} with --set {}", sets.join(", --set "))
    }
}

/// The overrides, recorded in the model's notes so every output says what was changed.
fn record_sets(model: &mut Model, applied: Vec<String>) {
    if !applied.is_empty() {
        model.model.notes.insert(0, format!("Overridden (--set): {}.", applied.join("; ")));
    }
}

/// Overrides and validation of a composed model (no lines to point at: it has no text).
fn finish(source: &ModelSource, composed: Model, sets: &[String], assemble: bool) -> Result<Model> {
    let mut table = toml::Table::try_from(&composed).map_err(|e| WbvError::Parse { source_name: source.name.clone(), message: e.to_string() })?;
    let applied = sets.iter().map(|set| overrides::apply(&mut table, set)).collect::<Result<Vec<_>>>()?;
    let mut model: Model = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| WbvError::Parse { source_name: with_sets(&source.name, sets), message: decorate(e.message()) })?;
    let name = format!("{} (composed from parts)", with_sets(&source.name, sets));
    validate::validate(&model).map_err(|message| WbvError::Invalid { source_name: name.clone(), message })?;
    if assemble {
        assembles(&model, name, None)?;
    }
    record_sets(&mut model, applied);
    Ok(model)
}

fn parse_error(source: &ModelSource, e: &toml::de::Error) -> WbvError {
    let at = e.span().map(|s| line_col(&source.text, s.start));
    let name = match at {
        Some((l, c)) => format!("{}, line {l}, column {c}", source.name),
        None => source.name.clone(),
    };
    WbvError::Parse { source_name: name, message: decorate(e.message()) }
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

/// Adds "did you mean" to serde's unknown-field and unknown-variant messages.
fn decorate(message: &str) -> String {
    let message = message.trim().to_string();
    let Some(rest) = message.split_once("unknown field `").or_else(|| message.split_once("unknown variant `")).map(|x| x.1) else {
        return message;
    };
    let Some((given, expected)) = rest.split_once('`') else { return message };
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    match crate::names::nearest(given, candidates) {
        Some(best) => format!("{message} (did you mean `{best}`?)"),
        None => message,
    }
}

/// The line of the first quoted name in a validation message (`body 'head': …`), if any.
fn locate(text: &str, message: &str) -> Option<usize> {
    let name = message.split('\'').nth(1)?;
    // The item's own `name = "…"` line first; a link named by its ends, at its `upper`.
    let (upper, _) = name.split_once('-').unwrap_or((name, ""));
    let offset = [format!("name = \"{name}\""), format!("upper = \"{upper}\""), format!("\"{name}\"")].iter().find_map(|needle| text.find(needle.as_str()))?;
    Some(line_col(text, offset).0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn did_you_mean_suggests_the_nearest_field() {
        let m = decorate("unknown field `mas`, expected one of `name`, `mass`, `pitch_inertia`");
        assert!(m.ends_with("(did you mean `mass`?)"), "{m}");
        let m = decorate("unknown field `zzzzzzzz`, expected one of `name`, `mass`");
        assert!(!m.contains("did you mean"), "{m}");
    }

    #[test]
    fn line_and_column_are_one_based() {
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("ab", 0), (1, 1));
    }
}
