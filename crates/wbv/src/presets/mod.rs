//! Built-in models, stored as TOML data and embedded in the binary.

use crate::error::{Result, WbvError};
use crate::model::{parse_model, Model, ModelSource};

/// A built-in model: its name, one-line summary and TOML text.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// The model file, as shipped.
    pub toml: &'static str,
}

/// Every preset, in the order `wbv presets` lists them.
pub const PRESETS: &[Preset] = &[Preset {
    name: "saravanan-half-car",
    summary: "the paper's 8-DOF tractor-occupant half car (Table 1, k_r corrected)",
    toml: include_str!("saravanan-half-car.toml"),
}];

/// The preset with this name, or an error listing the known ones.
pub fn find(name: &str) -> Result<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name).ok_or_else(|| WbvError::UnknownPreset {
        name: name.to_string(),
        known: PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
    })
}

/// Parses a preset with `--set` overrides applied.
pub fn load(name: &str, sets: &[String]) -> Result<Model> {
    let p = find(name)?;
    parse_model(&ModelSource { name: format!("preset {}", p.name), text: p.toml.to_string() }, sets)
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_preset_parses() {
        for p in super::PRESETS {
            super::load(p.name, &[]).unwrap_or_else(|e| panic!("{}: {e}", p.name));
        }
    }
}
