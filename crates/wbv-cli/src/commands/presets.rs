//! `wbv presets [show NAME]`.

use anyhow::Result;
use clap::{Args, Subcommand};

/// List the built-in models, or print one as TOML to copy and edit.
#[derive(Args)]
#[command(after_help = "Examples:\n  wbv presets\n  wbv presets show saravanan-half-car > my-tractor.toml")]
pub struct PresetsArgs {
    #[command(subcommand)]
    action: Option<Action>,
}

#[derive(Subcommand)]
enum Action {
    /// Print a preset's TOML.
    Show {
        /// Preset name (see `wbv presets`).
        name: String,
    },
}

/// Runs `wbv presets`.
pub fn run(args: &PresetsArgs) -> Result<()> {
    match &args.action {
        None => {
            let mut t = crate::table::Table::new(["preset", "what it is"]);
            for p in wbv::presets::PRESETS {
                t.row([p.name, p.summary]);
            }
            print!("{}", t.render());
        }
        Some(Action::Show { name }) => print!("{}", wbv::presets::find(name)?.toml),
    }
    Ok(())
}
