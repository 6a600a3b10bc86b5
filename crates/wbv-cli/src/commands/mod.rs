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
pub mod simulate;

use anyhow::{bail, Result};

/// Checks `--hours` (hours of such driving a day): more than 0, at most a day.
pub fn check_hours(hours: f64) -> Result<()> {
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
