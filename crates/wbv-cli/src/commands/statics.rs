//! `wbv statics MODEL [--json] [--gravity G] [--set P=V]…`: the static equilibrium under
//! gravity, every link's static force and deflection and every body's sag: the preloads the
//! unilateral tyres carry and the origin of the end-stops' travel.

use crate::output::print_json;
use crate::table::Table;
use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::LinearSystem;

/// Print a model's static equilibrium under gravity: link forces and deflections, body sags.
#[derive(Args)]
#[command(
    after_help = "Examples:\n  wbv statics saravanan-half-car\n  wbv statics my-tractor.toml --json\n  wbv statics saravanan-half-car --set seat-body.k=4   # a stiffness typed in kN/m shows as a sag warning"
)]
pub struct StaticsArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    /// Gravity, m/s² (standard gravity by default).
    #[arg(long, default_value_t = STANDARD_GRAVITY, value_name = "M/S2", allow_hyphen_values = true)]
    pub gravity: f64,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct StaticsJson<'a> {
    model: String,
    #[serde(flatten)]
    statics: &'a Statics,
    warnings: Vec<String>,
    notes: Vec<&'static str>,
}

const NOTES: [&str; 3] = [
    "Static equilibrium on a flat road: K·q = −m·g on every heave DOF (gravity at each centre of gravity); every analysis measures q from it.",
    "A link's deflection is its upper point minus its lower point (negative when compressed); its force is k·δ, tension positive.",
    "End-stop travels are measured from this equilibrium unless the link's stops say from = \"unloaded\"; a unilateral tyre's total load is its static load plus the dynamic force.",
];

/// Runs `wbv statics`.
pub fn run(args: &StaticsArgs) -> Result<()> {
    let model = args.model.resolve()?;
    if !(args.gravity.is_finite() && args.gravity > 0.0) {
        anyhow::bail!("--gravity must be positive and finite, got {} m/s²", args.gravity);
    }
    let sys = LinearSystem::assemble(&model)?;
    let statics = Statics::new(&model, &sys, args.gravity).with_context(|| format!("model '{}'", args.model.model))?;
    let warnings: Vec<String> = statics.sag_warnings().iter().map(|w| w.message()).collect();
    if args.json {
        return print_json(&StaticsJson { model: model.model.name.clone(), statics: &statics, warnings, notes: NOTES.to_vec() });
    }
    println!("Static equilibrium of '{}' under g = {} m/s²\n", model.model.name, args.gravity);
    let mut t = Table::new(["body", "heave (m)", "sag (mm)", "pitch (mrad)", "roll (mrad)"]);
    for b in &statics.bodies {
        let mrad = |v: Option<f64>| v.map_or_else(|| "–".to_string(), |x| format!("{:.3}", 1e3 * x));
        t.row([b.name.clone(), format!("{:.5}", b.heave_m), format!("{:.2}", 1e3 * b.sag_m), mrad(b.pitch_rad), mrad(b.roll_rad)]);
    }
    print!("{}", t.render());
    println!();
    let mut t = Table::new(["link", "deflection (mm)", "force (N)", "load (N, compression +)", "kind", "stops from equilibrium (mm)"]);
    for l in &statics.links {
        let kind = match (l.tyre, l.unilateral) {
            (true, true) => "tyre, unilateral",
            (true, false) => "tyre",
            _ => "",
        };
        let stops = l.stops_from_equilibrium.map_or_else(String::new, |(e, c)| {
            let mm = |v: Option<f64>| v.map_or_else(|| "none".to_string(), |x| format!("{:.1}", 1e3 * x));
            format!("+{} / −{}", mm(e), mm(c))
        });
        t.row([l.name.clone(), format!("{:.2}", 1e3 * l.deflection_m), format!("{:.1}", l.force_n), format!("{:.1}", -l.force_n), kind.to_string(), stops]);
    }
    print!("{}", t.render());
    if !warnings.is_empty() {
        println!();
        for w in &warnings {
            println!("warning: {w}");
        }
    }
    println!("\nNotes:");
    for n in NOTES {
        println!("  - {n}");
    }
    Ok(())
}
