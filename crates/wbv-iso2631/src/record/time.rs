//! The time column of a CSV record, watched step by step: increasing, uniform within the
//! printed precision, gaps named as gaps, and the rate from the mean interval.

use super::findings::{FindingKind, RecordFinding, TimeGap, FIRST_LISTED, GAP_FACTOR, RATE_DIFFERS_TOLERANCE, RATE_REVISED_TOLERANCE};
use crate::error::Iso2631Error;

/// Largest deviation of a time step from the typical (median) step that is still "uniform",
/// % of the step, beyond what the printed precision of the time column explains.
pub const TIME_JITTER_TOLERANCE_PERCENT: f64 = 1.0;
/// A step this far (%) below the typical step is refused at once rather than at the end.
const GROSS_JITTER_PERCENT: f64 = 50.0;

/// The smallest change the printed form of a number can show: 10^(exponent − decimals) for
/// "1.234e-3" (10^-6), 10^-3 for "0.001", 1 for "17". Cells that are not plain decimals give 0.
pub(crate) fn printed_quantum(cell: &[u8]) -> f64 {
    let mut decimals = 0i32;
    let mut exp = 0i32;
    let mut i = 0;
    while i < cell.len() && matches!(cell[i], b'+' | b'-' | b'0'..=b'9') {
        i += 1;
    }
    if i < cell.len() && (cell[i] == b'.' || cell[i] == b',') {
        i += 1;
        while i < cell.len() && cell[i].is_ascii_digit() {
            decimals += 1;
            i += 1;
        }
    }
    if i < cell.len() && (cell[i] == b'e' || cell[i] == b'E') {
        match std::str::from_utf8(&cell[i + 1..]).ok().and_then(|s| s.parse::<i32>().ok()) {
            Some(e) if e.abs() < 400 => exp = e,
            _ => return 0.0,
        }
    } else if i != cell.len() {
        return 0.0;
    }
    10f64.powi(exp - decimals)
}

/// Median of the steps between consecutive `times` (which must increase), or None with fewer
/// than two times.
pub(crate) fn median_step(times: &[f64]) -> Option<f64> {
    if times.len() < 2 {
        return None;
    }
    let mut d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = d.len() / 2;
    let (_, m, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    Some(*m)
}

/// Streaming checks of a time column, in seconds.
#[derive(Clone, Debug)]
pub(crate) struct TimeWatch {
    file: String,
    /// Typical (median) step of the first rows, s: the reference for gaps and jitter.
    step_s: f64,
    /// Printed precision of the time column, s.
    quantum_s: f64,
    prev: f64,
    sum_steps: f64,
    n_steps: u64,
    gaps: u64,
    missing_s: f64,
    first_gaps: Vec<TimeGap>,
    worst: (f64, u64),
}

impl TimeWatch {
    /// Starts on the first rows: `times` in s (increasing, at least two), `lines` their line
    /// numbers, `quantum_s` the printed precision. Returns the watch with those rows' steps
    /// already judged.
    pub(crate) fn from_window(file: &str, times: &[f64], lines: &[u64], quantum_s: f64) -> Result<Self, Iso2631Error> {
        let step_s = median_step(times).unwrap_or(0.0);
        let mut w = TimeWatch {
            file: file.to_string(),
            step_s,
            quantum_s,
            prev: times[0],
            sum_steps: 0.0,
            n_steps: 0,
            gaps: 0,
            missing_s: 0.0,
            first_gaps: Vec::new(),
            worst: (0.0, 0),
        };
        for (&t, &line) in times.iter().zip(lines).skip(1) {
            w.step(t, line)?;
        }
        Ok(w)
    }

    /// Mean of the steps that are not gaps so far, s: (t_last − t_first − gap steps)/(steps).
    pub(crate) fn mean_step_s(&self) -> f64 {
        if self.n_steps == 0 {
            self.step_s
        } else {
            self.sum_steps / self.n_steps as f64
        }
    }

    /// Judges the step to `t` (s) on `line`.
    #[inline]
    pub(crate) fn step(&mut self, t: f64, line: u64) -> Result<(), Iso2631Error> {
        let prev = self.prev;
        let d = t - prev;
        // Written so that NaN also fails.
        if !(d > 0.0) {
            return Err(Iso2631Error::TimeNotIncreasing { file: self.file.clone(), line, t, previous: prev });
        }
        self.prev = t;
        if d > GAP_FACTOR * self.step_s {
            self.gaps += 1;
            self.missing_s += d - self.step_s;
            if self.first_gaps.len() < FIRST_LISTED {
                let missing = ((d / self.step_s).round() - 1.0).max(1.0) as u64;
                self.first_gaps.push(TimeGap { line, from_s: prev, to_s: t, missing_samples: missing });
            }
            return Ok(());
        }
        self.sum_steps += d;
        self.n_steps += 1;
        let dev = (d - self.step_s).abs();
        // Two printed times are each within half a quantum, so a step is known to ±1 quantum;
        // a relative 1e-12 of t covers the binary rounding of large times.
        if dev > self.quantum_s * (1.0 + 1e-9) + 1e-12 * t.abs() {
            let j = dev / self.step_s * 100.0;
            if j > self.worst.0 {
                self.worst = (j, line);
                if j > GROSS_JITTER_PERCENT {
                    return Err(self.jitter_error());
                }
            }
        }
        Ok(())
    }

    fn jitter_error(&self) -> Iso2631Error {
        Iso2631Error::TimeNotUniform {
            file: self.file.clone(),
            line: self.worst.1,
            step_s: self.step_s,
            jitter_percent: self.worst.0,
            tolerance_percent: TIME_JITTER_TOLERANCE_PERCENT,
        }
    }

    /// At the end of the record: the jitter verdict, and the gap and rate findings. `used_hz`
    /// is the rate the blocks were delivered at; `given` says it was given by the caller.
    pub(crate) fn finish(&self, used_hz: f64, given: bool) -> Result<Vec<RecordFinding>, Iso2631Error> {
        if self.worst.0 > TIME_JITTER_TOLERANCE_PERCENT {
            return Err(self.jitter_error());
        }
        let mut out = Vec::new();
        let f = |kind| RecordFinding { axis: None, source: None, kind };
        if self.gaps > 0 {
            out.push(f(FindingKind::TimeGaps { count: self.gaps, missing_s: self.missing_s, first: self.first_gaps.clone() }));
        }
        let whole = 1.0 / self.mean_step_s();
        if given {
            if (used_hz / whole - 1.0).abs() > RATE_DIFFERS_TOLERANCE {
                out.push(f(FindingKind::RateDiffersFromTimeColumn { given_hz: used_hz, time_column_hz: whole }));
            }
        } else if (used_hz / whole - 1.0).abs() > RATE_REVISED_TOLERANCE {
            out.push(f(FindingKind::RateRevised { used_hz, whole_record_hz: whole }));
        }
        Ok(out)
    }
}
