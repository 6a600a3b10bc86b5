//! `wbv modes MODEL [--json] [--set P=V]…`: damped modes with shapes, overdamped roots and the
//! undamped natural frequencies.

use crate::output::print_json;
use crate::table::Table;
use anyhow::Result;
use clap::Args;
use serde::Serialize;
use wbv::freq::modes::{modal_analysis, ShapeEntry};
use wbv::LinearSystem;

/// List a model's modes: natural frequency, damping ratio and shape of each.
#[derive(Args)]
#[command(after_help = "Examples:\n  wbv modes saravanan-half-car\n  wbv modes my-tractor.toml --json --set seat-body.c=400")]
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
}

#[derive(Serialize)]
struct ModesJson {
    model: String,
    method: &'static str,
    modes: Vec<ModeJson>,
    overdamped: Vec<RootJson>,
    undamped_hz: Vec<f64>,
}

const METHOD: &str = "damped: eigenvalues of the first-order state matrix (faer); undamped: K φ = ω² M φ as the symmetric eigenproblem of M^(-1/2) K M^(-1/2) (nalgebra)";

fn maps(shape: &[ShapeEntry]) -> (serde_json::Map<String, serde_json::Value>, serde_json::Map<String, serde_json::Value>) {
    let mut a = serde_json::Map::new();
    let mut p = serde_json::Map::new();
    for s in shape {
        a.insert(s.dof.clone(), s.amplitude.into());
        p.insert(s.dof.clone(), s.phase_deg.into());
    }
    (a, p)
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
                    let (shape, phase_deg) = maps(&m.shape);
                    ModeJson { frequency_hz: m.frequency_hz, damped_frequency_hz: m.damped_frequency_hz, damping_ratio: m.damping_ratio, shape, phase_deg }
                })
                .collect(),
            overdamped: an
                .overdamped
                .iter()
                .map(|r| {
                    let (shape, phase_deg) = maps(&r.shape);
                    RootJson { lambda_per_s: r.lambda, time_constant_s: r.time_constant_s, shape, phase_deg }
                })
                .collect(),
            undamped_hz: an.undamped_hz.clone(),
        };
        return print_json(&out);
    }
    println!("Modes of '{}' ({} DOF)", model.model.name, sys.n());
    println!();
    let mut t = Table::new(["mode", "natural freq. (Hz)", "damped freq. (Hz)", "damping ratio", "undamped (Hz)", "largest DOF"]);
    for (i, m) in an.modes.iter().enumerate() {
        let top = m
            .shape
            .iter()
            .find(|s| s.amplitude == 1.0)
            .or_else(|| m.shape.iter().max_by(|a, b| a.amplitude.total_cmp(&b.amplitude)))
            .map(|s| s.dof.clone())
            .unwrap_or_default();
        let und = an.undamped_hz.get(i).map(|f| format!("{f:.3}")).unwrap_or_else(|| "–".into());
        t.row([format!("{}", i + 1), format!("{:.3}", m.frequency_hz), format!("{:.3}", m.damped_frequency_hz), format!("{:.3}", m.damping_ratio), und, top]);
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
    }
    if !an.overdamped.is_empty() {
        println!();
        println!("Overdamped (real) roots: decays without oscillation");
        let mut t = Table::new(["root", "λ (1/s)", "time constant (s)", "largest DOF"]);
        for (i, r) in an.overdamped.iter().enumerate() {
            let top = r.shape.iter().max_by(|a, b| a.amplitude.total_cmp(&b.amplitude)).map(|s| s.dof.clone()).unwrap_or_default();
            t.row([format!("{}", i + 1), format!("{:.4}", r.lambda), format!("{:.4}", r.time_constant_s), top]);
        }
        print!("{}", t.render());
    }
    println!();
    println!("Method: {METHOD}.");
    Ok(())
}
