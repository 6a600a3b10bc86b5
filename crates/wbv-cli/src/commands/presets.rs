//! `wbv presets [show NAME]`.

use anyhow::Result;
use clap::{Args, Subcommand};

/// List the built-in models, or print one as TOML to copy and edit.
#[derive(Args)]
#[command(
    after_help = "Kinds: model (complete: vehicle, seat and occupant), vehicle, seat, occupant (parts: combine them in a parts file, or swap them with --vehicle/--seat/--occupant/--mount on any verb that takes a model).\n\nExamples:\n  wbv presets\n  wbv presets show saravanan-half-car > my-tractor.toml\n  wbv presets show full-car-boileau-rakheja   # a model from parts"
)]
pub struct PresetsArgs {
    #[command(subcommand)]
    action: Option<Action>,
}

#[derive(Subcommand)]
enum Action {
    /// Print a preset's TOML.
    #[command(after_help = "Examples:\n  wbv presets show saravanan-half-car > my-tractor.toml\n  wbv presets show wan-schimmels-4dof   # an occupant part")]
    Show {
        /// Preset name (see `wbv presets`).
        name: String,
    },
}

/// Runs `wbv presets`.
pub fn run(args: &PresetsArgs) -> Result<()> {
    match &args.action {
        None => {
            let mut t = crate::table::Table::new(["preset", "kind", "what it is"]);
            for p in wbv::presets::PRESETS {
                t.row([p.name, p.kind, p.summary]);
            }
            print!("{}", t.render());
        }
        Some(Action::Show { name }) => print!("{}", wbv::presets::find(name)?.toml),
    }
    Ok(())
}
