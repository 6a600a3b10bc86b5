//! One file per verb.

pub mod assess;
pub mod equations;
pub mod exposure;
pub mod frf;
pub mod modes;
pub mod nonlinear;
pub mod optimize;
pub mod presets;
pub mod random;
pub mod road;
pub mod run;
pub mod seat_test;
pub mod simulate;
pub mod statics;

use anyhow::{bail, Result};

/// The model a verb works on: a preset or a TOML file, with parameters overridden and parts
/// swapped. Flattened into every verb that takes one, so the argument, `--set`, the part options
/// and their help are the same everywhere.
#[derive(clap::Args, Clone, Debug)]
pub struct ModelArgs {
    /// A preset name or a model file (TOML; a parts file composes a vehicle, seat and occupant).
    pub model: String,
    /// Override a parameter, e.g. `seat-body.k=3000` (SI units); repeatable. Applied after any
    /// part swap.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub sets: Vec<String>,
    #[command(flatten)]
    pub parts: PartArgs,
    /// Judge the seat's x, y and z as inertial accelerations in the vehicle's axes, instead of
    /// what a seat-pad accelerometer reads (its axes tilt with the seat, so it also senses
    /// −g·θ in x and +g·φ in y).
    #[arg(long)]
    pub seat_inertial: bool,
}

impl ModelArgs {
    /// The model, parts swapped and overrides applied.
    pub fn resolve(&self) -> Result<wbv::Model> {
        let mut model = wbv::model::parts::resolve(&self.model, &self.sets, &self.parts.swaps()?)?;
        if self.seat_inertial {
            model.model.seat_axes = wbv::model::SeatAxes::Inertial;
            model.model.notes.insert(0, "--seat-inertial: the seat's axes are inertial accelerations, without the gravity tilt a seat-pad accelerometer senses.".into());
        }
        Ok(model)
    }
}

/// Parts to swap into the model (a preset name or a model file each).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct PartArgs {
    /// Replace the vehicle (e.g. saravanan-half-car-vehicle, quarter-car, a file).
    #[arg(long, value_name = "PART")]
    pub vehicle: Option<String>,
    /// Replace the seat (e.g. saravanan-seat, a file).
    #[arg(long, value_name = "PART")]
    pub seat: Option<String>,
    /// Replace the occupant (wan-schimmels-4dof, boileau-rakheja-4dof, rigid-occupant, a file).
    #[arg(long, value_name = "PART")]
    pub occupant: Option<String>,
    /// Where the seat stands on the vehicle: BODY[:X[,Y[,Z]]] in m, e.g. body:-0.3,0,0.6 (Z: the
    /// seat surface's height above the body's CG, which gives its fore-aft and lateral motion).
    #[arg(long, value_name = "BODY:X,Y,Z", allow_hyphen_values = true)]
    pub mount: Option<String>,
}

impl PartArgs {
    /// The swaps these options ask for.
    pub fn swaps(&self) -> Result<wbv::model::Swaps> {
        Ok(wbv::model::Swaps {
            vehicle: self.vehicle.clone(),
            seat: self.seat.clone(),
            occupant: self.occupant.clone(),
            mount: self.mount.as_deref().map(str::parse).transpose()?,
        })
    }
}

/// The notes of `model` saying which of its parts a `--vehicle/--seat/--occupant/--mount` swap
/// replaced (empty without a swap).
pub fn replaced_notes(model: &wbv::Model) -> Vec<String> {
    wbv::model::parts::replaced_notes(model).into_iter().map(str::to_string).collect()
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
