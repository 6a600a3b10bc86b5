//! A measured profile from a CSV file: distance (m), left height (m), right height (m).
//!
//! Format: one row per point, comma-separated; lines starting with `#` and a first line that
//! is not numeric (a header) are skipped. Two columns (distance, height) put the same height
//! on both tracks. Distances must increase strictly. Between rows the profile is linearly
//! interpolated (slope piecewise constant), which resamples it to the simulation rate.
//!
//! Placement: the file's first distance is where the rearmost contact stands at t = 0, so a run
//! of T seconds at v needs v·T plus the wheelbase of profile.

use super::profile::Profile;
use super::{RoadError, RowProblem};
use crate::error::Result;
use crate::model::Track;
use std::path::Path;

/// A measured two-track profile.
#[derive(Debug, Clone)]
pub struct MeasuredProfile {
    source: String,
    /// Distances as in the file, m.
    distance: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
    /// Road coordinate of the first row, m (set by placement).
    origin_m: f64,
}

impl MeasuredProfile {
    /// Reads and checks a CSV profile.
    pub fn load(path: &Path) -> Result<MeasuredProfile> {
        let text = std::fs::read_to_string(path).map_err(|e| RoadError::Unreadable { kind: "profile", path: path.display().to_string(), reason: e.to_string() })?;
        MeasuredProfile::parse(&path.display().to_string(), &text)
    }

    /// Parses CSV text; `source` names it in messages, with the line (1-based, counting
    /// comments and blank lines) and the field at fault.
    pub fn parse(source: &str, text: &str) -> Result<MeasuredProfile> {
        let err = |line: u64, problem: RowProblem| RoadError::BadRow { path: source.to_string(), line, problem };
        // No header handling by the reader: a first row that is not numeric is taken as the
        // header below. Flexible, so that a short or long row gets our message, not the crate's.
        let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).trim(csv::Trim::All).comment(Some(b'#')).from_reader(text.as_bytes());
        let (mut distance, mut left, mut right) = (Vec::new(), Vec::new(), Vec::new());
        let mut columns = None;
        let mut first = true;
        let mut record = csv::StringRecord::new();
        loop {
            // From a `&str` with flexible rows the reader has no error left to report (no I/O,
            // no invalid UTF-8, no row-length rule), but it is typed as fallible.
            let more = reader.read_record(&mut record).map_err(|e| match e.position() {
                Some(p) => err(p.line(), RowProblem::NotCsv(e.to_string())),
                None => RoadError::NotCsv { path: source.to_string(), reason: e.to_string() },
            })?;
            if !more {
                break;
            }
            let line = record.position().map_or(0, |p| p.line());
            // Blank rows, and comments indented by spaces (the reader knows only a `#` in the first column).
            if record.iter().all(str::is_empty) || record.get(0).is_some_and(|c| c.starts_with('#')) {
                continue;
            }
            let values: std::result::Result<Vec<f64>, _> = record.iter().map(str::parse::<f64>).collect();
            let values = match values {
                Ok(v) => v,
                Err(_) if first => {
                    first = false;
                    continue; // a header
                }
                Err(_) => {
                    let (k, bad) = record.iter().enumerate().find(|(_, c)| c.parse::<f64>().is_err()).unwrap_or((0, ""));
                    return Err(err(line, RowProblem::NotANumber { field: k + 1, given: bad.to_string() }).into());
                }
            };
            first = false;
            let n = *columns.get_or_insert(values.len());
            if !(n == 2 || n == 3) {
                return Err(err(line, RowProblem::Columns(n)).into());
            }
            if values.len() != n {
                return Err(err(line, RowProblem::Ragged { expected: n, found: values.len() }).into());
            }
            if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                return Err(err(line, RowProblem::NotFinite(*v)).into());
            }
            if let Some(&prev) = distance.last() {
                if values[0] <= prev {
                    return Err(err(line, RowProblem::NotIncreasing { distance: values[0], previous: prev }).into());
                }
            }
            distance.push(values[0]);
            left.push(values[1]);
            right.push(if n == 3 { values[2] } else { values[1] });
        }
        if distance.len() < 2 {
            return Err(RoadError::TooFewRows { path: source.to_string(), found: distance.len() }.into());
        }
        Ok(MeasuredProfile { source: source.to_string(), distance, left, right, origin_m: 0.0 })
    }

    /// Length covered by the file, m.
    pub fn length_m(&self) -> f64 {
        self.distance[self.distance.len() - 1] - self.distance[0]
    }

    fn sample(&self, track: Track, s: f64) -> (f64, f64) {
        let y = if track == Track::Right { &self.right } else { &self.left };
        let d = s - self.origin_m + self.distance[0];
        let n = self.distance.len();
        // Outside the file (only rounding can take us there after check_span): hold the end.
        if d <= self.distance[0] {
            return (y[0], 0.0);
        }
        if d >= self.distance[n - 1] {
            return (y[n - 1], 0.0);
        }
        let i = self.distance.partition_point(|&x| x <= d) - 1;
        let slope = (y[i + 1] - y[i]) / (self.distance[i + 1] - self.distance[i]);
        (y[i] + slope * (d - self.distance[i]), slope)
    }
}

impl Profile for MeasuredProfile {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        for (i, (hi, si)) in h.iter_mut().zip(slope.iter_mut()).enumerate() {
            (*hi, *si) = self.sample(track, s0 + i as f64 * ds);
        }
    }

    fn describe(&self) -> String {
        format!("measured profile '{}' ({} rows, {} m)", self.source, self.distance.len(), self.length_m())
    }

    fn check_span(&self, s_min: f64, s_max: f64, front_travel: f64) -> Result<()> {
        let need = s_max - s_min;
        // A little slack for the rounding of the last sample's distance.
        if self.length_m() + 1e-9 * need.max(1.0) < need {
            let why = if s_min < 0.0 {
                format!("the run needs {} m: v·T = {} m plus the wheelbase {} m", metres(need), metres(front_travel), metres(-s_min))
            } else {
                format!("{} m are asked for", metres(need))
            };
            return Err(RoadError::ProfileTooShort { path: self.source.clone(), covers: metres(self.length_m()), needs: why }.into());
        }
        Ok(())
    }

    fn place(&mut self, s_min: f64) {
        self.origin_m = s_min;
    }
}

/// A distance for messages: to the micrometre, without binary noise (1.91, not 1.9099999…).
pub(crate) fn metres(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(text: &str) -> String {
        MeasuredProfile::parse("p.csv", text).unwrap_err().to_string()
    }

    #[test]
    fn header_comments_blank_lines_and_two_columns_are_read() {
        let p = MeasuredProfile::parse("p.csv", "# a road\ndistance, height\n\n0, 0.01\n  # indented comment\n0.5,0.02\r\n\"1.0\",0.03\n").unwrap();
        assert_eq!(p.distance, [0.0, 0.5, 1.0]);
        assert_eq!(p.left, [0.01, 0.02, 0.03]);
        assert_eq!(p.right, p.left, "two columns: one height for both tracks");
        assert_eq!(p.length_m(), 1.0);
    }

    #[test]
    fn errors_name_the_file_the_line_and_the_field() {
        // Lines count comments and blank lines as a text editor does.
        let e = refused("d,l,r\n# c\n\n0,0,0\n1,x,0\n");
        assert!(e.contains("'p.csv', line 5") && e.contains("field 2 'x' is not a number"), "{e}");
        let e = refused("0,0,0\n1,0\n");
        assert!(e.contains("line 2") && e.contains("expected 3 columns like the first row, found 2"), "{e}");
        let e = refused("0,0,0,0\n1,0,0,0\n");
        assert!(e.contains("line 1") && e.contains("found 4"), "{e}");
        let e = refused("0,0,0\n1,inf,0\n");
        assert!(e.contains("line 2") && e.contains("value inf is not finite"), "{e}");
        let e = refused("0,0,0\n0.1,0,0\n0.1,0,0\n");
        assert!(e.contains("line 3") && e.contains("must increase"), "{e}");
        let e = refused("distance,left,right\n0,0,0\n");
        assert!(e.contains("needs at least two rows") && e.contains("found 1"), "{e}");
        let e = refused("");
        assert!(e.contains("found 0"), "{e}");
    }
}
