//! What `wbv seat-test` found, as data: the summary and the curves the report draws.

use serde::Serialize;
use wbv::seat_test::{DampingTest, FrequencySeat, InputClass, TimeSeat};

/// The input class, as reported.
#[derive(Serialize)]
pub struct InputSummary {
    pub class: String,
    pub standard: String,
    pub machines: String,
    /// High-pass: order (poles) and corner, Hz.
    pub high_pass: (u32, f64),
    /// Low-pass: order (poles) and corner, Hz.
    pub low_pass: (u32, f64),
    /// Target unweighted r.m.s., m/s², over `band_hz`.
    pub target_rms_m_s2: f64,
    pub band_hz: (f64, f64),
    /// PSD tolerance, fraction of the target's peak.
    pub tolerance_of_peak: f64,
    /// The weighting of both accelerations.
    pub weighting: String,
    pub note: Option<String>,
}

/// The frequency-domain SEAT of one person.
#[derive(Serialize)]
pub struct FrequencySummary {
    pub seat: f64,
    pub platform_aw_m_s2: f64,
    pub seat_aw_m_s2: f64,
    pub peak_transmissibility: f64,
    pub peak_hz: f64,
    pub method: String,
}

/// One time run.
#[derive(Serialize)]
pub struct RunSummary {
    pub seed: u64,
    pub platform_aw_m_s2: f64,
    pub seat_aw_m_s2: f64,
    pub seat: f64,
    pub stop_impacts: Option<usize>,
}

/// The time runs of one person.
#[derive(Serialize)]
pub struct TimeSummary {
    pub runs: Vec<RunSummary>,
    /// Mean SEAT of the runs.
    pub mean: f64,
    pub std_dev: f64,
    pub standard_error: f64,
    /// Largest |run − mean| / mean.
    pub max_deviation: f64,
    /// Whether every run lies within ±5 % of the mean (ISO 10326-1).
    pub agree_within_5_percent: bool,
    pub duration_s: f64,
    pub rate_hz: f64,
    pub warm_up_s: f64,
    pub simulator: String,
}

/// One test person's results.
#[derive(Serialize)]
pub struct PersonSummary {
    pub label: String,
    pub mass_kg: f64,
    /// What loads the seat, in words.
    pub load: String,
    pub frequency_domain: FrequencySummary,
    pub time_runs: TimeSummary,
}

/// The damping test, as reported.
#[derive(Serialize)]
pub struct DampingSummary {
    pub mass_kg: f64,
    pub platform_peak_to_peak_m: f64,
    pub range_hz: (f64, f64),
    pub resonance_hz: f64,
    pub transmissibility: f64,
    pub frf_peak_hz: f64,
    pub frf_peak: f64,
    pub nonlinear: bool,
    pub stop_impacts: Option<usize>,
    pub rate_hz: f64,
    /// The sweep: (Hz, transmissibility).
    pub sweep: Vec<(f64, f64)>,
    pub notes: Vec<String>,
}

/// Everything `wbv seat-test SEAT` reports (summary.json).
#[derive(Serialize)]
pub struct SeatTestSummary {
    pub seat: String,
    pub input: InputSummary,
    /// How the persons are modelled.
    pub occupant: String,
    pub persons: Vec<PersonSummary>,
    pub damping: DampingSummary,
    /// Which limits are applied (none: values only, and why).
    pub limits: String,
    pub notes: Vec<String>,
}

/// One person's curves, for the report.
pub struct PersonCurves {
    pub label: String,
    pub frequency: FrequencySeat,
    pub time: TimeSeat,
}

/// What the report draws: the summary and the curves it is made from.
pub struct SeatTestOutcome {
    pub summary: SeatTestSummary,
    pub class: InputClass,
    pub persons: Vec<PersonCurves>,
    pub damping: DampingTest,
}

/// The SEAT value of a measured pair (`--measured`).
#[derive(Serialize)]
pub struct MeasuredSummary {
    pub platform_file: String,
    pub seat_file: String,
    pub rate_hz: f64,
    pub samples: usize,
    pub duration_s: f64,
    pub weighting: String,
    pub platform_aw_m_s2: f64,
    pub seat_aw_m_s2: f64,
    pub seat: f64,
    pub notes: Vec<String>,
}
