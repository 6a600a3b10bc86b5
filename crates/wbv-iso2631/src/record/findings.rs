//! What a reader finds in the data while it streams it: clipping, flat or unit-suspect axes,
//! gaps in the time column, the rate as measured over the whole record. Each finding has its
//! rule stated on its kind; `docs/records.md` lists them all.
//!
//! The detectors run block by block in constant memory; a finding that depends on the whole
//! record (clipping at the record's extreme, a flat axis) is decided when the record ends.

use super::{TimeUnit, Units, G};
use crate::axes::Axis;
use std::fmt::Write as _;

/// Fewest consecutive equal samples at an axis's extreme that make a clipped run.
pub const CLIP_MIN_RUN: u64 = 3;
/// An extreme is a clipping level only if it occurs at least this many times as often as the
/// next value inside the range. A smooth peak written with few decimals also repeats its top
/// value, but the values just below it are nearly as frequent (a parabolic peak spends at
/// most 1/(√2 − 1) ≈ 2.4 times longer in its top step than in the next); a clipped signal
/// piles up at the rail and passes the values below it quickly.
pub const CLIP_MIN_PILE_UP: f64 = 3.0;
/// How many run (or gap) times a finding lists.
pub const FIRST_LISTED: usize = 5;
/// A translational axis whose mean is within this fraction of ±1 (m/s²) or ±9.80665 (g) is
/// said to look like the other unit.
pub const UNIT_MEAN_TOLERANCE: f64 = 0.05;
/// A time step longer than this many typical (median) steps is a gap, not jitter.
pub const GAP_FACTOR: f64 = 1.5;
/// Relative difference between the rate used and the whole record's mean-interval rate above
/// which [`FindingKind::RateRevised`] is reported.
pub const RATE_REVISED_TOLERANCE: f64 = 1e-4;
/// Relative difference between a given rate and the time column's above which
/// [`FindingKind::RateDiffersFromTimeColumn`] is reported.
pub const RATE_DIFFERS_TOLERANCE: f64 = 0.01;

/// Which extreme of an axis a clipped run sits at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Extreme {
    /// The largest value of the axis over the record.
    Maximum,
    /// The smallest value of the axis over the record.
    Minimum,
}

/// One gap in a time column.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TimeGap {
    /// Line of the file where the record resumes (1-based).
    pub line: u64,
    /// Time of the last sample before the gap, s.
    pub from_s: f64,
    /// Time of the first sample after it, s.
    pub to_s: f64,
    /// Samples missing at the typical step: round((to − from)/step) − 1.
    pub missing_samples: u64,
}

/// What a reader found. Kinds and their rules are documented on each variant.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FindingKind {
    /// Rule: at least one run of [`CLIP_MIN_RUN`] or more consecutive samples equal to the
    /// axis's maximum (or minimum) over the whole record, and that value at least
    /// [`CLIP_MIN_PILE_UP`] times as frequent as the next value inside the range. A new
    /// extreme restarts the count.
    Clipping {
        /// Which extreme.
        extreme: Extreme,
        /// The extreme, m/s² (rad/s² for rotations).
        value: f64,
        /// Number of such runs.
        runs: u64,
        /// Samples in them.
        samples: u64,
        /// Start times of the first [`FIRST_LISTED`] runs, s on the record's clock (the time
        /// column, or sample index / rate).
        first_s: Vec<f64>,
    },
    /// Rule (integer WAV only): any sample at the format's full-scale code (−2^(b−1) or
    /// 2^(b−1) − 1 for b bits): the converter cannot say how far beyond it the signal went.
    FullScale {
        /// The full-scale value reached, m/s² (rad/s² for rotations).
        value: f64,
        /// Runs of consecutive full-scale samples.
        runs: u64,
        /// Samples at full scale.
        samples: u64,
        /// Start times of the first runs, s.
        first_s: Vec<f64>,
    },
    /// Rule: every sample of the axis has the same value (at least two samples).
    Flat {
        /// That value, m/s² (rad/s² for rotations).
        value: f64,
    },
    /// Rule: every cell of the column is empty or NaN; the axis is left out of the record
    /// (an axis the caller asked for by name is an error instead).
    AllMissing,
    /// Rule: a translational axis read in m/s² whose mean is within [`UNIT_MEAN_TOLERANCE`]
    /// of ±1: the values are probably in g.
    MeanLooksLikeG {
        /// The mean, m/s².
        mean: f64,
    },
    /// Rule: a translational axis read in g whose mean is within [`UNIT_MEAN_TOLERANCE`] of
    /// ±9.80665: the values are probably in m/s².
    MeanLooksLikeMetresPerSecondSquared {
        /// The mean in the file's values (read as g).
        mean_g: f64,
    },
    /// Rule: a time step longer than [`GAP_FACTOR`] typical steps. The pieces either side are
    /// read as one continuous record; gap steps are left out of the rate and of the jitter.
    TimeGaps {
        /// Number of gaps.
        count: u64,
        /// Time without samples in all gaps, s (each gap counts to − from − one step).
        missing_s: f64,
        /// The first [`FIRST_LISTED`] gaps.
        first: Vec<TimeGap>,
    },
    /// The time column's unit was taken from its name (e.g. "t_ms").
    TimeUnitFromName {
        /// The unit read.
        unit: TimeUnit,
    },
    /// Rule: the rate used while streaming (mean interval of the first rows) differs from the
    /// whole record's mean interval (t_last − t_first − gaps)/(steps) by more than
    /// [`RATE_REVISED_TOLERANCE`].
    RateRevised {
        /// Rate used for the blocks, Hz.
        used_hz: f64,
        /// Rate of the whole record's mean interval, Hz.
        whole_record_hz: f64,
    },
    /// Rule: a rate was given and the time column's mean-interval rate differs from it by
    /// more than [`RATE_DIFFERS_TOLERANCE`]. The given rate is used.
    RateDiffersFromTimeColumn {
        /// The rate given, Hz.
        given_hz: f64,
        /// The time column's mean-interval rate, Hz.
        time_column_hz: f64,
    },
    /// The file is not comma-delimited: how it was read.
    Delimiter {
        /// The field delimiter found in the header line.
        delimiter: char,
        /// Whether decimal commas were met (and read as decimal points).
        decimal_comma: bool,
    },
    /// A rotational axis in a record read with `Units::G`: it is read in rad/s², since the g
    /// unit applies to translational axes only.
    RotationalNotInG,
}

/// One finding: what, and where.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RecordFinding {
    /// The axis it concerns; `None` for the record as a whole (time column, file format).
    pub axis: Option<Axis>,
    /// The CSV column or WAV channel ("channel 2") it concerns, where there is one.
    pub source: Option<String>,
    /// What was found, with its figures.
    #[serde(flatten)]
    pub kind: FindingKind,
}

fn fmt_times(ts: &[f64], total: u64) -> String {
    let mut s = ts.iter().map(|t| format!("{t:.3} s")).collect::<Vec<_>>().join(", ");
    if total > ts.len() as u64 {
        s.push_str(", …");
    }
    s
}

impl RecordFinding {
    /// False for findings that only say how the file was read (delimiter, a time unit taken
    /// from a column name, g not applied to rotations); true for those that question the data.
    pub fn is_warning(&self) -> bool {
        !matches!(self.kind, FindingKind::Delimiter { .. } | FindingKind::TimeUnitFromName { .. } | FindingKind::RotationalNotInG)
    }

    /// The finding in plain language, for a user.
    pub fn message(&self) -> String {
        let mut who = String::new();
        if let Some(a) = self.axis {
            let _ = write!(who, "axis {a}");
        }
        if let Some(s) = &self.source {
            let _ = if who.is_empty() { write!(who, "{s}") } else { write!(who, " ({s})") };
        }
        let unit = self.axis.map(Axis::unit).unwrap_or("m/s²");
        match &self.kind {
            FindingKind::Clipping { extreme, value, runs, samples, first_s } => {
                let which = match extreme {
                    Extreme::Maximum => "maximum",
                    Extreme::Minimum => "minimum",
                };
                format!(
                    "{who} looks clipped: {runs} run(s) of equal samples at its {which}, {value:.4} {unit} ({samples} samples), at {}; \
                     the sensor or logger range was probably exceeded, so the peaks and metrics are underestimated",
                    fmt_times(first_s, *runs)
                )
            }
            FindingKind::FullScale { value, runs, samples, first_s } => format!(
                "{who} reaches the WAV format's full scale ({value:.4} {unit}) in {samples} sample(s), {runs} run(s), at {}: \
                 the recording is clipped there",
                fmt_times(first_s, *runs)
            ),
            FindingKind::Flat { value } => {
                format!("{who} holds one value throughout ({value} {unit}): a dead or disconnected channel?")
            }
            FindingKind::AllMissing => format!("{who} holds no number (every cell empty or NaN): the axis is left out"),
            FindingKind::MeanLooksLikeG { mean } => {
                format!("{who} has a mean of {mean:.3} m/s²: is this file in g? use --units g")
            }
            FindingKind::MeanLooksLikeMetresPerSecondSquared { mean_g } => {
                format!("{who} has a mean of {mean_g:.3} g, that is {:.1} m/s²: is this file in m/s²? use --units m/s2", mean_g * G)
            }
            FindingKind::TimeGaps { count, missing_s, first } => {
                let list = first
                    .iter()
                    .map(|g| format!("{:.3} s to {:.3} s (line {}, about {} samples missing)", g.from_s, g.to_s, g.line, g.missing_samples))
                    .collect::<Vec<_>>()
                    .join("; ");
                let more = if *count > first.len() as u64 { "; …" } else { "" };
                format!(
                    "the time column has {count} gap(s), {missing_s:.3} s without samples in all: {list}{more}; \
                     the pieces are read as one continuous record"
                )
            }
            FindingKind::TimeUnitFromName { unit } => format!("the time column {who} is read in {} (from its name)", unit.name()),
            FindingKind::RateRevised { used_hz, whole_record_hz } => format!(
                "the rate used, {used_hz:.4} Hz (mean interval of the first rows), differs from the whole record's mean interval, \
                 {whole_record_hz:.4} Hz, by {:.3} %",
                (used_hz / whole_record_hz - 1.0).abs() * 100.0
            ),
            FindingKind::RateDiffersFromTimeColumn { given_hz, time_column_hz } => format!(
                "the rate given, {given_hz} Hz, differs from the time column's {time_column_hz:.4} Hz by {:.2} %; the given rate is used",
                (given_hz / time_column_hz - 1.0).abs() * 100.0
            ),
            FindingKind::Delimiter { delimiter, decimal_comma } => {
                let d = if *delimiter == '\t' { "tab".to_string() } else { format!("'{delimiter}'") };
                if *decimal_comma {
                    format!("read as {d}-delimited, with decimal commas")
                } else {
                    format!("read as {d}-delimited")
                }
            }
            FindingKind::RotationalNotInG => format!("{who} is read in rad/s²: the g unit applies to translational axes only"),
        }
    }
}

/// One extreme of an axis (the maximum, or the minimum with values negated), tracked while
/// streaming: its value and count, the next value inside the range and its count, and the
/// runs at the extreme.
#[derive(Clone, Debug)]
struct Extremum {
    value: f64,
    count: u64,
    next: f64,
    next_count: u64,
    cur_len: u64,
    cur_start_s: f64,
    runs: u64,
    run_samples: u64,
    first: Vec<f64>,
}

impl Extremum {
    fn new() -> Self {
        Extremum { value: f64::NEG_INFINITY, count: 0, next: f64::NEG_INFINITY, next_count: 0, cur_len: 0, cur_start_s: 0.0, runs: 0, run_samples: 0, first: Vec::new() }
    }

    /// `v` (negated for the minimum) at time `t`.
    #[inline]
    fn push(&mut self, v: f64, t: impl Fn() -> f64) {
        if v > self.value {
            self.next = self.value;
            self.next_count = self.count;
            self.value = v;
            self.count = 1;
            self.runs = 0;
            self.run_samples = 0;
            self.first.clear();
            self.cur_len = 1;
            self.cur_start_s = t();
        } else if v == self.value {
            self.count += 1;
            if self.cur_len == 0 {
                self.cur_start_s = t();
            }
            self.cur_len += 1;
        } else {
            if v > self.next {
                self.next = v;
                self.next_count = 1;
            } else if v == self.next {
                self.next_count += 1;
            }
            if self.cur_len > 0 {
                self.close();
            }
        }
    }

    fn close(&mut self) {
        if self.cur_len >= CLIP_MIN_RUN {
            self.runs += 1;
            self.run_samples += self.cur_len;
            if self.first.len() < FIRST_LISTED {
                self.first.push(self.cur_start_s);
            }
        }
        self.cur_len = 0;
    }

    /// (runs, samples in them, first start times) when the extreme is a clipping level.
    fn clipping(&self) -> Option<(u64, u64, Vec<f64>)> {
        let mut e = self.clone();
        e.close();
        (e.runs > 0 && e.count as f64 >= CLIP_MIN_PILE_UP * e.next_count as f64).then_some((e.runs, e.run_samples, e.first))
    }
}

/// Streaming watch over one axis's samples (in the reader's output unit): mean, extremes and
/// the runs at them, and (integer WAV) the samples at full scale.
#[derive(Clone, Debug)]
pub(crate) struct AxisWatch {
    n: u64,
    sum: f64,
    hi: Extremum,
    /// The minimum, negated.
    lo: Extremum,
    /// Integer WAV full-scale values (low, high) in output units, and the runs at them.
    full_scale: Option<(f64, f64)>,
    fs_runs: u64,
    fs_samples: u64,
    fs_first: Vec<f64>,
    fs_in_run: bool,
}

impl AxisWatch {
    pub(crate) fn new() -> Self {
        AxisWatch { n: 0, sum: 0.0, hi: Extremum::new(), lo: Extremum::new(), full_scale: None, fs_runs: 0, fs_samples: 0, fs_first: Vec::new(), fs_in_run: false }
    }

    /// Also counts samples equal to `low` or `high` (the integer format's full-scale codes in
    /// output units).
    pub(crate) fn with_full_scale(mut self, low: f64, high: f64) -> Self {
        self.full_scale = Some((low, high));
        self
    }

    /// Adds samples; `time_at(j)` is the time (s) of `x[j]`, asked for only where a run starts.
    pub(crate) fn push_block(&mut self, x: &[f64], time_at: impl Fn(usize) -> f64) {
        let mut sum = 0.0;
        for (j, &v) in x.iter().enumerate() {
            sum += v;
            // Most samples are strictly inside the two next-to-extreme values with no run
            // open: two compares each.
            if v < self.hi.next && -v < self.lo.next && self.hi.cur_len == 0 && self.lo.cur_len == 0 && self.full_scale.is_none() {
                continue;
            }
            self.hi.push(v, || time_at(j));
            self.lo.push(-v, || time_at(j));
            if self.full_scale.is_some() {
                self.full_scale_step(v, time_at(j));
            }
        }
        self.sum += sum;
        self.n += x.len() as u64;
    }

    #[inline]
    fn full_scale_step(&mut self, v: f64, t: f64) {
        let Some((lo, hi)) = self.full_scale else { return };
        if v == lo || v == hi {
            self.fs_samples += 1;
            if !self.fs_in_run {
                self.fs_in_run = true;
                self.fs_runs += 1;
                if self.fs_first.len() < FIRST_LISTED {
                    self.fs_first.push(t);
                }
            }
        } else {
            self.fs_in_run = false;
        }
    }

    /// True when there were at least two samples and all were equal.
    pub(crate) fn is_flat(&self) -> bool {
        self.n >= 2 && self.hi.value == -self.lo.value
    }

    /// The findings about this axis at the end of the record. `units` and `unit_factor` (the
    /// factor from the file's values to the output unit) serve the unit check; `axis` and
    /// `source` label the findings.
    pub(crate) fn finish(&self, axis: Axis, source: &str, units: Units, unit_factor: f64) -> Vec<RecordFinding> {
        let mut out = Vec::new();
        if self.n == 0 {
            return out;
        }
        let f = |kind| RecordFinding { axis: Some(axis), source: Some(source.to_string()), kind };
        if self.is_flat() {
            out.push(f(FindingKind::Flat { value: self.hi.value }));
            return out;
        }
        for (e, extreme, value) in [(&self.hi, Extreme::Maximum, self.hi.value), (&self.lo, Extreme::Minimum, -self.lo.value)] {
            if let Some((runs, samples, first_s)) = e.clipping() {
                out.push(f(FindingKind::Clipping { extreme, value, runs, samples, first_s }));
            }
        }
        if self.fs_samples > 0 {
            let (lo, hi) = self.full_scale.unwrap_or((-self.lo.value, self.hi.value));
            let value = if self.hi.value == hi { hi } else { lo };
            out.push(f(FindingKind::FullScale { value, runs: self.fs_runs, samples: self.fs_samples, first_s: self.fs_first.clone() }));
        }
        if !axis.is_rotational() && unit_factor != 0.0 {
            let mean_file = self.sum / self.n as f64 / unit_factor;
            let near = |m: f64, target: f64| (m.abs() - target).abs() <= UNIT_MEAN_TOLERANCE * target;
            match units {
                Units::MetresPerSecondSquared if near(mean_file, 1.0) => out.push(f(FindingKind::MeanLooksLikeG { mean: mean_file })),
                Units::G if near(mean_file, G) => out.push(f(FindingKind::MeanLooksLikeMetresPerSecondSquared { mean_g: mean_file })),
                _ => {}
            }
        }
        out
    }
}
