//! One file per verb.

pub mod assess;
pub mod equations;
pub mod exposure;
pub mod frf;
pub mod modes;
pub mod optimize;
pub mod presets;
pub mod random;
pub mod road;
pub mod run;
pub mod seat_test;
pub mod simulate;

use anyhow::{bail, Result};

/// The model a verb works on: a preset or a TOML file, with parameters overridden. Flattened
/// into every verb that takes one, so the argument, `--set` and their help are the same
/// everywhere.
#[derive(clap::Args, Clone, Debug)]
pub struct ModelArgs {
    /// A preset name or a model file (TOML).
    pub model: String,
    /// Override a parameter, e.g. `seat-body.k=3000` (SI units); repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub sets: Vec<String>,
}

impl ModelArgs {
    /// The model, overrides applied.
    pub fn resolve(&self) -> Result<wbv::Model> {
        Ok(wbv::resolve_model(&self.model, &self.sets)?)
    }
}

/// Checks `--hours` (hours of such driving a day), when given: more than 0, at most a day.
pub fn check_hours(hours: Option<f64>) -> Result<()> {
    let Some(hours) = hours else { return Ok(()) };
    if !(hours.is_finite() && hours > 0.0 && hours <= 24.0) {
        bail!("--hours must be more than 0 and at most 24, got {hours} h");
    }
    Ok(())
}

/// Checks `--speed` (forward speed, m/s): positive and finite.
pub fn check_speed(speed: f64) -> Result<()> {
    if !(speed.is_finite() && speed > 0.0) {
        bail!("--speed must be positive and finite, got {speed} m/s");
    }
    Ok(())
}
