//! What `wbv simulate` and `wbv run` found, as data: the terminal, the JSON and the report
//! render it and derive nothing.

use serde::Serialize;
use wbv::model::statics::SagWarning;
use wbv::sim::piecewise::NonlinearOutcome;
use wbv::sim::validity::LinearValidity;
use wbv::sim::TimeResponse;
use wbv::Model;
use wbv_iso2631::assessment::Assessment;

/// r.m.s. and peak of one DOF, SI units.
#[derive(Serialize)]
pub struct DofSummary {
    pub name: String,
    /// Unit of the acceleration figures (m/s² or rad/s²).
    pub acceleration_unit: &'static str,
    pub rms_acceleration: f64,
    pub peak_acceleration: f64,
    pub rms_velocity: f64,
    pub rms_displacement: f64,
    pub peak_displacement: f64,
}

/// r.m.s. and peak of one link's deflection (m) and force (N).
#[derive(Serialize)]
pub struct LinkSummary {
    pub name: String,
    pub rms_deflection: f64,
    pub peak_deflection: f64,
    pub rms_force: f64,
    pub peak_force: f64,
}

/// The road as used, SI units.
#[derive(Serialize)]
pub struct RoadSummary {
    /// sine, chirp, iso8608, bump, pothole, step, csv, or sum (several terms).
    pub kind: &'static str,
    pub description: String,
    /// The road in `--road` form with every parameter written out (seed, tracks, …).
    pub spec: String,
    /// Sine roads only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wavelength_m: Option<f64>,
    pub speed_mps: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub right_phase_deg: Option<f64>,
    /// Delay of each contact behind the front one, s.
    pub contact_delays_s: Vec<(String, f64)>,
    /// Track of each contact (left or right).
    pub contact_tracks: Vec<(String, String)>,
    /// How the run starts on this road, for the notes.
    #[serde(skip)]
    pub start_note: String,
    /// Whether this is wbv's default excitation (an assumption: the paper gives none).
    pub is_wbv_default: bool,
}

/// Everything `wbv simulate` reports.
#[derive(Serialize)]
pub struct Summary {
    pub model: String,
    pub duration_s: f64,
    pub rate_hz: f64,
    /// How the state was stepped: "modal" or "dense" exact discretisation.
    pub stepper: &'static str,
    pub road: RoadSummary,
    pub dofs: Vec<DofSummary>,
    pub links: Vec<LinkSummary>,
    /// The body whose surface ISO 2631 judges (model.seat), if any.
    pub seat: Option<String>,
    /// The ISO 2631 assessment of the seat surface (docs/assessment.md); null when the model
    /// has no seat or the run cannot be assessed (see `notes`). Its findings of kind `model`
    /// say where the linear answer stops holding.
    pub iso2631: Option<Assessment>,
    /// A `--nonlinear` run's tyre flights and end-stop impacts (docs/nonlinear.md); absent from
    /// linear runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear: Option<NonlinearSummary>,
    /// Whether a linear answer holds: smallest total tyre loads, largest travels of links with
    /// stops, and the warnings (docs/nonlinear.md); absent from `--nonlinear` runs and when the
    /// model has no static equilibrium to judge from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linear_validity: Option<LinearValidity>,
    /// Sources, corrections and assumptions of the model and the run.
    pub notes: Vec<String>,
}

/// A finished simulation with its summary.
pub struct Outcome {
    /// The model as simulated (after --set).
    pub model: Model,
    pub response: TimeResponse,
    pub summary: Summary,
}

/// A `--nonlinear` run's outcome as `simulate --json` gives it (`"nonlinear": {…}`).
#[derive(Serialize, Debug, Clone)]
pub struct NonlinearSummary {
    /// How the run was made.
    pub method: &'static str,
    /// Flights, impacts, switches.
    #[serde(flatten)]
    pub outcome: NonlinearOutcome,
    /// Static deflections beyond their bounds.
    pub sag_warnings: Vec<SagWarning>,
}

/// How a nonlinear run is made, for people.
pub const METHOD: &str = "piecewise-linear, exact: one exact discretisation per configuration of tyres in contact and stops engaged, switching instants found on the exact solution within the step, samples on the uniform grid";
