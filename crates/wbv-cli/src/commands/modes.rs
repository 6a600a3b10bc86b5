//! `wbv modes MODEL [--json] [--set P=V]…`: damped modes with shapes, overdamped roots and the
//! undamped natural frequencies.

use crate::output::print_json;
use crate::render::modes::energy_text;
use crate::table::Table;
use anyhow::Result;
use clap::Args;
use serde::Serialize;
use wbv::freq::modes::{modal_analysis, mode_name, ShapeEntry};
use wbv::LinearSystem;

/// List a model's modes: natural frequency, damping ratio and shape of each.
#[derive(Args)]
#[command(
    after_help = "Examples:\n  wbv modes saravanan-half-car\n  wbv modes my-tractor.toml --json --set seat-body.c=400\n  wbv modes saravanan-full-car --occupant boileau-rakheja-4dof"
)]
pub struct ModesArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// One oscillatory mode, SI units.
#[derive(Serialize)]
struct ModeJson {
    /// |λ|/2π, Hz.
    frequency_hz: f64,
    /// Im λ/2π, Hz.
    damped_frequency_hz: f64,
    /// −Re λ/|λ|.
    damping_ratio: f64,
    /// Relative amplitude per DOF (largest = 1).
    shape: serde_json::Map<String, serde_json::Value>,
    /// Phase per DOF relative to the largest, degrees.
    phase_deg: serde_json::Map<String, serde_json::Value>,
    /// Share of the mode's kinetic energy per DOF, 0…1, summing to 1 (m_i|φ_i|²/Σ m_j|φ_j|²).
    energy: serde_json::Map<String, serde_json::Value>,
    /// The mode's character from where its energy lies ("bounce", "front wheel hop (…)", "seat",
    /// "occupant head" …).
    character: String,
}

/// One real root.
#[derive(Serialize)]
struct RootJson {
    /// λ, 1/s.
    lambda_per_s: f64,
    /// −1/λ, s.
    time_constant_s: f64,
    shape: serde_json::Map<String, serde_json::Value>,
    phase_deg: serde_json::Map<String, serde_json::Value>,
    /// Share of the root's kinetic energy per DOF, 0…1.
    energy: serde_json::Map<String, serde_json::Value>,
    /// Where its energy lies, named as for a mode.
    character: String,
}

#[derive(Serialize)]
struct ModesJson {
    model: String,
    method: &'static str,
    modes: Vec<ModeJson>,
    overdamped: Vec<RootJson>,
    undamped_hz: Vec<f64>,
    /// What a part swap replaced (`--vehicle/--seat/--occupant/--mount`); absent without one.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<String>,
}

const METHOD: &str = "damped: eigenvalues of the first-order state matrix (faer); undamped: K φ = ω² M φ as the symmetric eigenproblem of M^(-1/2) K M^(-1/2) (nalgebra)";

type JsonMap = serde_json::Map<String, serde_json::Value>;

/// Amplitude, phase and kinetic-energy fraction per DOF.
fn maps(shape: &[ShapeEntry]) -> (JsonMap, JsonMap, JsonMap) {
    let (mut a, mut p, mut e) = (JsonMap::new(), JsonMap::new(), JsonMap::new());
    for s in shape {
        a.insert(s.dof.clone(), s.amplitude.into());
        p.insert(s.dof.clone(), s.phase_deg.into());
        e.insert(s.dof.clone(), s.energy_fraction.into());
    }
    (a, p, e)
}

fn energy_cell(s: &ShapeEntry) -> String {
    if s.energy_fraction < 5e-4 {
        "·".into()
    } else {
        format!("{:.1} %", 100.0 * s.energy_fraction)
    }
}

fn cell(s: &ShapeEntry) -> String {
    if s.amplitude < 5e-4 {
        "·".into()
    } else {
        format!("{:.3}∠{:.0}°", s.amplitude, s.phase_deg)
    }
}

/// Runs `wbv modes`.
pub fn run(args: &ModesArgs) -> Result<()> {
    let model = args.model.resolve()?;
    let sys = LinearSystem::assemble(&model)?;
    let an = modal_analysis(&sys)?;
    if args.json {
        let out = ModesJson {
            model: model.model.name.clone(),
            method: METHOD,
            modes: an
                .modes
                .iter()
                .map(|m| {
                    let (shape, phase_deg, energy) = maps(&m.shape);
                    let character = mode_name(&model, &sys, &m.shape);
                    ModeJson {
                        frequency_hz: m.frequency_hz,
                        damped_frequency_hz: m.damped_frequency_hz,
                        damping_ratio: m.damping_ratio,
                        shape,
                        phase_deg,
                        energy,
                        character,
                    }
                })
                .collect(),
            overdamped: an
                .overdamped
                .iter()
                .map(|r| {
                    let (shape, phase_deg, energy) = maps(&r.shape);
                    let character = mode_name(&model, &sys, &r.shape);
                    RootJson { lambda_per_s: r.lambda, time_constant_s: r.time_constant_s, shape, phase_deg, energy, character }
                })
                .collect(),
            undamped_hz: an.undamped_hz.clone(),
            notes: super::replaced_notes(&model),
        };
        return print_json(&out);
    }
    println!("Modes of '{}' ({} DOF)", model.model.name, sys.n());
    for n in super::replaced_notes(&model) {
        println!("Note: {n}");
    }
    println!();
    let mut t = Table::new(["mode", "natural freq. (Hz)", "damped freq. (Hz)", "damping ratio", "undamped (Hz)", "character", "most energy"]);
    for (i, m) in an.modes.iter().enumerate() {
        let und = an.undamped_hz.get(i).map(|f| format!("{f:.3}")).unwrap_or_else(|| "–".into());
        t.row([
            format!("{}", i + 1),
            format!("{:.3}", m.frequency_hz),
            format!("{:.3}", m.damped_frequency_hz),
            format!("{:.3}", m.damping_ratio),
            und,
            mode_name(&model, &sys, &m.shape),
            energy_text(&m.shape),
        ]);
    }
    print!("{}", t.render());
    if an.undamped_hz.len() > an.modes.len() {
        let rest: Vec<String> = an.undamped_hz[an.modes.len()..].iter().map(|f| format!("{f:.3}")).collect();
        println!("Further undamped natural frequencies (their damped roots are overdamped): {} Hz", rest.join(", "));
    }
    println!("(The undamped column lists √eig(K, M)/2π in ascending order beside the damped modes; damping couples the undamped modes, so the pairing is by rank, not by shape.)");
    if !an.modes.is_empty() {
        println!();
        println!("Mode shapes (displacement part of each eigenvector, largest DOF = 1∠0°; rotations in rad per unit):");
        let mut header = vec!["DOF".to_string()];
        header.extend((1..=an.modes.len()).map(|i| format!("mode {i}")));
        let mut s = Table::new(header);
        for (d, dof) in sys.dofs.iter().enumerate() {
            let mut row = vec![format!("{} ({})", dof.name, dof.unit())];
            row.extend(an.modes.iter().map(|m| cell(&m.shape[d])));
            s.row(row);
        }
        print!("{}", s.render());
        println!();
        println!("Kinetic energy per DOF (% of each mode's: m_i|φ_i|² / Σ m_j|φ_j|², masses in kg and inertias in kg·m², so metres and radians are never compared):");
        let mut header = vec!["DOF".to_string()];
        header.extend((1..=an.modes.len()).map(|i| format!("mode {i}")));
        let mut s = Table::new(header);
        for (d, dof) in sys.dofs.iter().enumerate() {
            let mut row = vec![dof.name.clone()];
            row.extend(an.modes.iter().map(|m| energy_cell(&m.shape[d])));
            s.row(row);
        }
        print!("{}", s.render());
    }
    if !an.overdamped.is_empty() {
        println!();
        println!("Overdamped (real) roots: decays without oscillation");
        let mut t = Table::new(["root", "λ (1/s)", "time constant (s)", "character", "most energy"]);
        for (i, r) in an.overdamped.iter().enumerate() {
            t.row([format!("{}", i + 1), format!("{:.4}", r.lambda), format!("{:.4}", r.time_constant_s), mode_name(&model, &sys, &r.shape), energy_text(&r.shape)]);
        }
        print!("{}", t.render());
    }
    println!();
    println!("Method: {METHOD}. Characters are named from where the kinetic energy lies (and, between the seat and the occupant, which links hold the strain energy); thresholds are wbv's convention (docs/json.md, modes).");
    Ok(())
}
