//! Streaming readers of measured records: CSV (time column or given rate) and WAV.
//!
//! A reader yields blocks of samples per axis; nothing holds the whole record, so memory is
//! constant in the record length.

mod csv;
mod wav;

pub use self::csv::{CsvOptions, CsvRecord};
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
    /// Multiples of standard gravity (translational axes only).
    G,
}

impl Units {
    /// Factor to m/s².
    pub fn to_si(self) -> f64 {
        match self {
            Units::MetresPerSecondSquared => 1.0,
            Units::G => G,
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
        if out.iter().any(|(x, _)| *x == axis) {
            return Err(Iso2631Error::invalid("column mapping", format!("axis {axis} is mapped twice")));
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
    /// Fills `out[k]` (one Vec per axis, cleared first) with up to `max` samples, in m/s²
    /// (rad/s² for rotations). Returns the number read; 0 at the end of the record.
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error>;
}
