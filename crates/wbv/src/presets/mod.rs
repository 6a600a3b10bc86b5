//! Built-in models, stored as TOML data and embedded in the binary.

use crate::error::{Result, WbvError};
use crate::model::{parse_model, Model, ModelSource};

/// A built-in model: its name, one-line summary and TOML text.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// What it is: `model` (complete: vehicle, seat, occupant), `vehicle`, `seat` or
    /// `occupant` (parts, see [`crate::model::parts`]).
    pub kind: &'static str,
    /// One-line summary.
    pub summary: &'static str,
    /// The model file, as shipped.
    pub toml: &'static str,
}

/// Every preset, in the order `wbv presets` lists them.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "saravanan-half-car",
        kind: "model",
        summary: "the paper's 8-DOF tractor-occupant half car (Table 1, k_r corrected)",
        toml: include_str!("saravanan-half-car.toml"),
    },
    Preset {
        name: "saravanan-full-car",
        kind: "model",
        summary: "the paper's full car, 12 DOF: occupant, seat, body heave/pitch/roll, four wheels (eqs. 9-20 corrected)",
        toml: include_str!("saravanan-full-car.toml"),
    },
    Preset {
        name: "saravanan-tractor",
        kind: "model",
        summary: "a tractor on the paper's values, 13 DOF: rigid rear axle, pivoting front axle, tyres stiff in x, y, z, seat high above the CG",
        toml: include_str!("saravanan-tractor.toml"),
    },
    Preset {
        name: "full-car-boileau-rakheja",
        kind: "model",
        summary: "composed from parts: the paper's full-car vehicle and seat with the Boileau & Rakheja occupant",
        toml: include_str!("full-car-boileau-rakheja.toml"),
    },
    Preset {
        name: "saravanan-half-car-vehicle",
        kind: "vehicle",
        summary: "the paper's half-car tractor alone: chassis (bounce) and two wheels",
        toml: include_str!("saravanan-half-car-vehicle.toml"),
    },
    Preset {
        name: "saravanan-full-car-vehicle",
        kind: "vehicle",
        summary: "the paper's full-car tractor alone: body (heave, pitch, roll) and four wheels",
        toml: include_str!("saravanan-full-car-vehicle.toml"),
    },
    Preset { name: "quarter-car", kind: "vehicle", summary: "a quarter car: one rear corner of the paper's full-car tractor", toml: include_str!("quarter-car.toml") },
    Preset { name: "saravanan-seat", kind: "seat", summary: "the paper's seat: 4.537 kg, 2943 N/m, 184.8 N·s/m", toml: include_str!("saravanan-seat.toml") },
    Preset {
        name: "wan-schimmels-4dof",
        kind: "occupant",
        summary: "Wan & Schimmels 4-DOF occupant (viscera 5.5 kg), 60.67 kg",
        toml: include_str!("wan-schimmels-4dof.toml"),
    },
    Preset { name: "boileau-rakheja-4dof", kind: "occupant", summary: "Boileau & Rakheja 4-DOF occupant, 55.2 kg", toml: include_str!("boileau-rakheja-4dof.toml") },
    Preset {
        name: "rigid-occupant",
        kind: "occupant",
        summary: "one rigid 60.67 kg mass (the Wan & Schimmels total), added to the seat mass when mounted",
        toml: include_str!("rigid-occupant.toml"),
    },
];

/// The preset with this name, or an error listing the known ones.
pub fn find(name: &str) -> Result<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name).ok_or_else(|| WbvError::UnknownPreset {
        name: name.to_string(),
        suggestion: crate::names::did_you_mean(name, PRESETS.iter().map(|p| p.name)),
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
