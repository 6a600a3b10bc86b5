//! A mode in words, shared by `wbv modes` and the reports.

use wbv::freq::modes::{top_energy, ShapeEntry};

/// The DOFs holding the most kinetic energy: "body 80 %, lower_torso 11 %" (those ≥ 10 %, at
/// least one, at most three).
pub fn energy_text(shape: &[ShapeEntry]) -> String {
    let top = top_energy(shape, 3);
    top.iter()
        .enumerate()
        .filter(|(i, s)| *i == 0 || s.energy_fraction >= 0.1)
        .map(|(_, s)| format!("{} {:.0} %", s.dof, 100.0 * s.energy_fraction))
        .collect::<Vec<_>>()
        .join(", ")
}
