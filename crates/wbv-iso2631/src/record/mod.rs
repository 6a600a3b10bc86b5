//! Streaming readers of measured records: CSV (time column or given rate) and WAV.
//!
//! A reader yields blocks of samples per axis; nothing holds the whole record, so memory is
//! constant in the record length. While it streams, a reader watches the data (clipping,
//! flat axes, units that look wrong, gaps in the time column) and, once the last block is
//! read, lists what it found in [`RecordSource::findings`]; `docs/records.md` gives every rule.

mod csv;
mod findings;
mod text;
mod time;
mod wav;

pub use self::csv::{CsvHeader, CsvOptions, CsvRecord, TIME_COLUMN_NAMES, TIME_JITTER_TOLERANCE_PERCENT, WINDOW_ROWS};
pub use self::findings::{
    Extreme, FindingKind, RecordFinding, TimeGap, CLIP_MIN_PILE_UP, CLIP_MIN_RUN, FIRST_LISTED, GAP_FACTOR, RATE_DIFFERS_TOLERANCE, RATE_REVISED_TOLERANCE,
    UNIT_MEAN_TOLERANCE,
};
pub use self::wav::{WavOptions, WavRecord};

use crate::axes::Axis;
use crate::error::Iso2631Error;
use std::str::FromStr;

/// Standard gravity, m/s² per g.
pub const G: f64 = 9.80665;

/// Unit of the values in a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Units {
    /// m/s² (rad/s² for rotational axes).
    MetresPerSecondSquared,
    /// Multiples of standard gravity, for the translational axes; rotational axes stay in
    /// rad/s² (g is no unit of angular acceleration).
    G,
}

impl Units {
    /// Factor of a translational value to m/s².
    pub fn to_si(self) -> f64 {
        match self {
            Units::MetresPerSecondSquared => 1.0,
            Units::G => G,
        }
    }

    /// Factor of a value of `axis` to SI: [`Units::to_si`] for x, y, z; 1 for rx, ry, rz
    /// (rad/s² in either unit).
    pub fn factor(self, axis: Axis) -> f64 {
        if axis.is_rotational() {
            1.0
        } else {
            self.to_si()
        }
    }
}

/// Unit of a CSV time column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeUnit {
    /// Seconds.
    Seconds,
    /// Milliseconds.
    Milliseconds,
}

impl TimeUnit {
    /// Seconds per unit.
    pub fn to_seconds(self) -> f64 {
        match self {
            TimeUnit::Seconds => 1.0,
            TimeUnit::Milliseconds => 1e-3,
        }
    }
    /// "s" or "ms".
    pub fn name(self) -> &'static str {
        match self {
            TimeUnit::Seconds => "s",
            TimeUnit::Milliseconds => "ms",
        }
    }
}

impl FromStr for TimeUnit {
    type Err = Iso2631Error;
    /// "s" (also "sec", "seconds") or "ms" (also "msec", "milliseconds").
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "s" | "sec" | "secs" | "second" | "seconds" => Ok(TimeUnit::Seconds),
            "ms" | "msec" | "millisecond" | "milliseconds" => Ok(TimeUnit::Milliseconds),
            _ => Err(Iso2631Error::invalid("time unit", format!("'{s}'; valid: s, ms"))),
        }
    }
}

impl FromStr for Units {
    type Err = Iso2631Error;
    /// "m/s2", "m/s^2", "m/s²", "ms2", "si", or "g".
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m/s2" | "m/s^2" | "m/s²" | "ms2" | "ms-2" | "si" => Ok(Units::MetresPerSecondSquared),
            "g" => Ok(Units::G),
            _ => Err(Iso2631Error::invalid("units", format!("'{s}'; valid: m/s2, g"))),
        }
    }
}

/// Parses an explicit mapping "x=ax,y=ay,z=az" into (axis, column or channel name) pairs.
pub fn parse_mapping(s: &str) -> Result<Vec<(Axis, String)>, Iso2631Error> {
    let mut out: Vec<(Axis, String)> = Vec::new();
    for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((a, c)) = part.split_once('=') else {
            return Err(Iso2631Error::invalid("column mapping", format!("'{part}' is not AXIS=COLUMN (e.g. z=az)")));
        };
        let axis: Axis = a.parse()?;
        if let Some((_, first)) = out.iter().find(|(x, _)| *x == axis) {
            return Err(Iso2631Error::MappingAxisTwice { axis: axis.to_string(), first: first.clone(), second: c.trim().to_string() });
        }
        out.push((axis, c.trim().to_string()));
    }
    if out.is_empty() {
        return Err(Iso2631Error::invalid("column mapping", "empty; expected e.g. x=ax,y=ay,z=az"));
    }
    Ok(out)
}

/// The column names recognised for an axis when no mapping is given (case-insensitive).
pub(crate) fn default_names(axis: Axis) -> [String; 4] {
    let n = axis.name();
    [n.to_string(), format!("a{n}"), format!("acc_{n}"), format!("a_{n}")]
}

/// A source of multi-axis samples, block by block.
pub trait RecordSource {
    /// Sampling rate, Hz.
    fn rate_hz(&self) -> f64;
    /// The axes delivered, in the order of the blocks.
    fn axes(&self) -> &[Axis];
    /// Where each axis comes from, in the order of [`RecordSource::axes`]: the CSV column's
    /// name or "channel N" of a WAV file.
    fn sources(&self) -> &[String];
    /// Fills `out[k]` (one Vec per axis, cleared first) with up to `max` samples, in m/s²
    /// (rad/s² for rotations). Returns the number read; 0 at the end of the record, when the
    /// whole-record checks run (their refusal, such as a non-uniform time column, comes then).
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error>;
    /// What the reader found in the data. Complete once [`RecordSource::next_block`] has
    /// returned 0; before that it holds only what was found on opening (an axis left out, a
    /// time unit taken from a column name).
    fn findings(&self) -> &[RecordFinding];
}
