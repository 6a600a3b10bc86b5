//! Seat tests as the standards run them: the standard input spectral classes (EM1–EM9 of
//! ISO 7096, AG1–AG3 of ISO 5007, IT1–IT4 of EN 13490) as data, their target PSDs and
//! tolerance bands for the frequency domain, seeded test signals for the time domain, and the
//! spectral estimates that check a signal against its class.
//!
//! Sources, the table and the checks: docs/seat-test-inputs.md.
//!
//! - [`InputClass`] / [`ClassSpec`]: the table ([`classes`]).
//! - [`TargetPsd`]: the target acceleration PSD G(f), (m/s²)²/Hz, scaled so that its integral
//!   over the class's band is the target r.m.s. squared; its ±10 %-of-peak tolerance band
//!   ([`psd`]).
//! - [`generate`]: a seeded random-phase multisine with the target PSD's line amplitudes, with
//!   the platform velocity and displacement that go with it ([`signal`]).
//! - [`welch`] / [`periodogram`]: one-sided PSD estimates of a record ([`psd`]).
//! - [`TestRig`] / [`TestPerson`] / [`Occupant`]: the seat part on its platform, loaded by a
//!   test person ([`rig`]).
//! - [`seat_by_frequency`] / [`seat_by_time_runs`]: the SEAT value of ISO 10326-1 ([`run`]).
//! - [`damping_test`]: the damping test with the 75 kg inert mass ([`damping`]).
//! - [`measured_seat`]: the SEAT value of a measured platform/seat pair ([`measured`]).
//!
//! The test itself: docs/seat-test.md.

pub mod classes;
pub mod damping;
mod error;
pub mod measured;
pub mod psd;
pub mod rig;
pub mod run;
pub mod signal;

pub use classes::{Basis, Butterworth, ClassSpec, InputClass, Standard, CLASSES};
pub use damping::{damping_test, DampingOptions, DampingTest};
pub use error::SeatTestError;
pub use measured::{measured_seat, MeasuredSeat};
pub use psd::{periodogram, welch, Spectrum, TargetPsd, Window};
pub use rig::{Occupant, TestPerson, TestRig};
pub use run::{seat_by_frequency, seat_by_time_runs, FrequencyPlan, FrequencySeat, RunOptions, TimeRun, TimeSeat};
pub use signal::{generate, InputOptions, SeatInput};

use thiserror::Error;

/// What can go wrong with the standard inputs, in the user's terms.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SeatInputError {
    /// A class name that is not in the table.
    #[error("unknown seat-test input class '{given}'{}; the classes are: {known}", closest.as_ref().map(|c| format!(" (did you mean {c}?)")).unwrap_or_default())]
    UnknownClass {
        /// What the user gave.
        given: String,
        /// The nearest class name, if one is a single edit away.
        closest: Option<String>,
        /// Every class name.
        known: String,
    },
    /// A tractor mass that cannot pick an ISO 5007 class.
    #[error("tractor mass must be positive and finite to choose an ISO 5007 class, got {mass_kg} kg")]
    TractorMass {
        /// The mass given, kg.
        mass_kg: f64,
    },
    /// A signal duration out of range.
    #[error("seat-test input duration must be between {min_s} and {max_s} s, got {got_s} s")]
    Duration {
        /// Given, s.
        got_s: f64,
        /// Shortest allowed, s.
        min_s: f64,
        /// Longest allowed, s.
        max_s: f64,
    },
    /// A sample rate out of range.
    #[error("seat-test input sample rate must be between {min_hz} and {max_hz} Hz (HVLab's hvtestsignal asks at least 100 samples/s for seat tests), got {got_hz} Hz")]
    SampleRate {
        /// Given, Hz.
        got_hz: f64,
        /// Lowest allowed, Hz.
        min_hz: f64,
        /// Highest allowed, Hz.
        max_hz: f64,
    },
    /// A repetition period that does not fit the duration.
    #[error("seat-test input period must be at least {min_s} s and divide the duration ({duration_s} s) into whole periods of whole samples, got {period_s} s")]
    Period {
        /// Given, s.
        period_s: f64,
        /// Duration, s.
        duration_s: f64,
        /// Shortest allowed, s.
        min_s: f64,
    },
    /// A signal too long to hold.
    #[error("seat-test input of {samples} samples (duration × sample rate) is longer than the {max} allowed")]
    TooLong {
        /// Samples asked.
        samples: usize,
        /// Most allowed.
        max: usize,
    },
    /// A spectral estimate that cannot be made from the record.
    #[error("PSD estimate: {0}")]
    Estimate(String),
}
