//! What can go wrong with a seat test, in the user's terms.

use super::SeatInputError;
use crate::error::WbvError;
use thiserror::Error;
use wbv_iso2631::Iso2631Error;

/// Why a seat test cannot be run.
#[derive(Debug, Error)]
pub enum SeatTestError {
    /// An input class or signal option that is not valid (an unknown class lists the classes).
    #[error(transparent)]
    Input(#[from] SeatInputError),
    /// The seat part has no base contact (or several): the platform drives one contact.
    #[error("seat part '{seat}' must have exactly one base contact (the platform it stands on), it has {count}{}; give a seat part such as saravanan-seat, not a whole vehicle", if names.is_empty() { String::new() } else { format!(" ({names})") })]
    BaseContact {
        /// The seat part's name.
        seat: String,
        /// How many contacts it has.
        count: usize,
        /// Their names, comma-separated.
        names: String,
    },
    /// The seat part names no seat body for the person to sit on.
    #[error("seat part '{seat}' names no seat body ([model] seat = \"…\") for the test person to sit on")]
    NoSeatBody {
        /// The seat part's name.
        seat: String,
    },
    /// A test person's mass outside the ranges the seat-test standards allow.
    #[error("test person mass must lie in {light_lo}–{light_hi} kg (light person) or {heavy_lo}–{heavy_hi} kg (heavy person), wbv's reading of the test persons of ISO 7096 (see docs/seat-test.md), got {got_kg} kg")]
    PersonMass {
        /// The mass given, kg.
        got_kg: f64,
        /// Light person, lowest, kg.
        light_lo: f64,
        /// Light person, highest, kg.
        light_hi: f64,
        /// Heavy person, lowest, kg.
        heavy_lo: f64,
        /// Heavy person, highest, kg.
        heavy_hi: f64,
    },
    /// An occupant preset that cannot be scaled and seated.
    #[error("occupant '{name}': {reason}")]
    Occupant {
        /// The occupant's name.
        name: String,
        /// Why not.
        reason: String,
    },
    /// A damping-test sweep whose largest transmissibility lies at an end of its range.
    #[error("the damping-test sweep over {f_min_hz:.3}–{f_max_hz:.3} Hz finds no resonance: its largest transmissibility ({peak:.3}) is at the {} end ({at_hz:.3} Hz); sweep a range that holds the seat's resonance", if at_hz <= f_min_hz { "lower" } else { "upper" })]
    NoResonance {
        /// Lowest frequency swept, Hz.
        f_min_hz: f64,
        /// Highest frequency swept, Hz.
        f_max_hz: f64,
        /// Where the largest value lies, Hz.
        at_hz: f64,
        /// The largest value (dimensionless).
        peak: f64,
    },
    /// A damping-test sweep range that is not 0 < f1 < f2 ≤ 100 Hz with f2 at least 1 % above f1.
    #[error("the damping-test sweep range must satisfy 0 < f1 < f2 ≤ 100 Hz (f2 at least 1 % above f1), got {lo_hz}–{hi_hz} Hz")]
    SweepRange {
        /// Lowest frequency asked for, Hz.
        lo_hz: f64,
        /// Highest frequency asked for, Hz.
        hi_hz: f64,
    },
    /// A platform peak-to-peak displacement that is not positive.
    #[error("the platform peak-to-peak displacement must be positive, got {metres} m")]
    PlatformDisplacement {
        /// The displacement given, m.
        metres: f64,
    },
    /// A damping-test sweep of no frequencies.
    #[error("empty sweep")]
    EmptySweep,
    /// A loaded seat with no positive undamped natural frequency to centre the sweep on.
    #[error("the loaded seat has no natural frequency to sweep about")]
    NoNaturalFrequency,
    /// A measured platform record with no weighted vibration (a_w = 0).
    #[error("the platform record has no weighted vibration (a_w = 0): a SEAT value cannot be formed")]
    ZeroPlatformVibration,
    /// A number of runs outside 1–100.
    #[error("the number of runs must be between 1 and 100 (ISO 10326-1 asks three), got {runs}")]
    RunCount {
        /// The number given.
        runs: usize,
    },
    /// A test person that is neither light, heavy nor a mass in kg.
    #[error("test person '{text}': expected light, heavy or a mass in kg (e.g. 54)")]
    TestPerson {
        /// The text given.
        text: String,
    },
    /// A load on the seat that is not a positive mass.
    #[error("the load on the seat must be a positive mass, got {kg} kg")]
    LoadMass {
        /// The mass given, kg.
        kg: f64,
    },
    /// Measured records sampled at different rates.
    #[error("the platform record is sampled at {platform_hz} Hz and the seat record at {seat_hz} Hz: a SEAT value needs both at the same rate (resample one first)")]
    Rates {
        /// Platform rate, Hz.
        platform_hz: f64,
        /// Seat rate, Hz.
        seat_hz: f64,
    },
    /// Measured records of different lengths.
    #[error(
        "the platform record has {platform} samples and the seat record {seat}: a SEAT value needs simultaneous records of the same length (trim them to the same span)"
    )]
    Lengths {
        /// Platform samples.
        platform: usize,
        /// Seat samples.
        seat: usize,
    },
    /// The model could not be assembled, simulated or analysed.
    #[error(transparent)]
    Model(#[from] WbvError),
    /// The ISO 2631 weighting or assessment refused.
    #[error(transparent)]
    Iso2631(#[from] Iso2631Error),
}
