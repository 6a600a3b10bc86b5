//! CSV records: a header row naming columns, a time column (s) or a rate given by the caller.

use super::{default_names, RecordSource, Units};
use crate::axes::Axis;
use crate::error::{check_rate, Iso2631Error};
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

/// Relative deviation of a time step from the first step that is still "uniform", %:
/// timestamps printed with 6 decimals at 5 kHz are 0.25 % off at worst.
pub const TIME_JITTER_TOLERANCE_PERCENT: f64 = 1.0;

/// How to read a CSV record.
#[derive(Clone, Debug, Default)]
pub struct CsvOptions {
    /// Sampling rate (Hz). When `None` the rate comes from a time column.
    pub rate_hz: Option<f64>,
    /// Name of the time column; `None` looks for "t", "time", "time_s", "t_s".
    pub time_column: Option<String>,
    /// Explicit (axis, column) mapping; empty maps columns named x/ax/acc_x/a_x etc.
    pub mapping: Vec<(Axis, String)>,
    /// Only these axes (empty: every axis found).
    pub only_axes: Vec<Axis>,
    /// Unit of the values.
    pub units: Option<Units>,
}

/// A CSV record being streamed.
pub struct CsvRecord {
    file: String,
    reader: ::csv::Reader<BufReader<File>>,
    row: ::csv::StringRecord,
    header: Vec<String>,
    axes: Vec<Axis>,
    cols: Vec<usize>,
    time_col: Option<usize>,
    scale: f64,
    rate: f64,
    /// The first data row, read ahead to establish the rate.
    pending: Vec<(u64, Vec<f64>, Option<f64>)>,
    t_prev: Option<(f64, u64)>,
    step: Option<f64>,
    worst: (f64, u64),
    done: bool,
}

impl CsvRecord {
    /// Opens `path` and reads the header (and, without a given rate, the first two rows).
    pub fn open(path: &Path, opts: &CsvOptions) -> Result<Self, Iso2631Error> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(|e| Iso2631Error::Io { file: file.clone(), source: e })?;
        let mut reader = ::csv::ReaderBuilder::new().has_headers(true).trim(::csv::Trim::All).comment(Some(b'#')).from_reader(BufReader::new(f));
        let header: Vec<String> = reader.headers().map_err(|e| Iso2631Error::Format { file: file.clone(), message: e.to_string() })?.iter().map(str::to_string).collect();
        if header.is_empty() || header.iter().all(|h| h.is_empty()) {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        let find = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
        let known = || header.join(", ");
        let mut axes = Vec::new();
        let mut cols = Vec::new();
        if opts.mapping.is_empty() {
            for axis in Axis::ALL {
                if !opts.only_axes.is_empty() && !opts.only_axes.contains(&axis) {
                    continue;
                }
                if let Some(c) = default_names(axis).iter().find_map(|n| find(n)) {
                    axes.push(axis);
                    cols.push(c);
                } else if opts.only_axes.contains(&axis) {
                    return Err(Iso2631Error::UnknownColumn { file, name: format!("{} (for axis {axis})", default_names(axis).join("/")), known: known() });
                }
            }
            if axes.is_empty() {
                return Err(Iso2631Error::UnknownColumn { file, name: "x/y/z (or ax/ay/az); give a mapping such as x=ax,y=ay,z=az".into(), known: known() });
            }
        } else {
            for (axis, name) in &opts.mapping {
                if !opts.only_axes.is_empty() && !opts.only_axes.contains(axis) {
                    continue;
                }
                let c = find(name).ok_or_else(|| Iso2631Error::UnknownColumn { file: file.clone(), name: name.clone(), known: known() })?;
                axes.push(*axis);
                cols.push(c);
            }
            if axes.is_empty() {
                return Err(Iso2631Error::invalid("axis selection", "none of the selected axes is in the mapping"));
            }
        }
        let time_col = match &opts.time_column {
            Some(n) => Some(find(n).ok_or_else(|| Iso2631Error::UnknownColumn { file: file.clone(), name: n.clone(), known: known() })?),
            None if opts.rate_hz.is_none() => {
                let c = ["t", "time", "time_s", "t_s", "time (s)"].iter().find_map(|n| find(n));
                if c.is_none() {
                    return Err(Iso2631Error::UnknownColumn { file, name: "t/time/time_s (no --rate given, so a time column is needed)".into(), known: known() });
                }
                c
            }
            None => None,
        };
        if let Some(r) = opts.rate_hz {
            check_rate(r)?;
        }
        let mut rec = CsvRecord {
            file,
            reader,
            row: ::csv::StringRecord::new(),
            header,
            axes,
            cols,
            time_col: if opts.rate_hz.is_some() && opts.time_column.is_none() { None } else { time_col },
            scale: opts.units.unwrap_or(Units::MetresPerSecondSquared).to_si(),
            rate: opts.rate_hz.unwrap_or(0.0),
            pending: Vec::new(),
            t_prev: None,
            step: None,
            worst: (0.0, 0),
            done: false,
        };
        // Read ahead until the rate is known (two rows with a time column).
        let need = if opts.rate_hz.is_some() { 1 } else { 2 };
        while rec.pending.len() < need {
            match rec.read_row()? {
                Some(r) => rec.pending.push(r),
                None => break,
            }
        }
        if rec.pending.is_empty() {
            return Err(Iso2631Error::EmptyRecord { file: rec.file });
        }
        if opts.rate_hz.is_none() {
            match rec.step {
                Some(step) => rec.rate = 1.0 / step,
                None => {
                    return Err(Iso2631Error::Format {
                        file: rec.file,
                        message: "only one data row: at least two are needed to find the sampling rate from the time column (or give the rate)".into(),
                    });
                }
            }
        }
        Ok(rec)
    }

    /// The column names of the file.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    fn read_row(&mut self) -> Result<Option<(u64, Vec<f64>, Option<f64>)>, Iso2631Error> {
        let ok = self.reader.read_record(&mut self.row).map_err(|e| {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            Iso2631Error::Format { file: self.file.clone(), message: format!("line {line}: {}", describe_csv_error(&e)) }
        })?;
        if !ok {
            return Ok(None);
        }
        let line = self.row.position().map(|p| p.line()).unwrap_or(0);
        let mut vals = Vec::with_capacity(self.cols.len());
        for &c in &self.cols {
            vals.push(self.cell(c, line)? * self.scale);
        }
        let t = match self.time_col {
            Some(c) => {
                let t = self.cell(c, line)?;
                self.check_time(t, line)?;
                Some(t)
            }
            None => None,
        };
        Ok(Some((line, vals, t)))
    }

    fn cell(&self, c: usize, line: u64) -> Result<f64, Iso2631Error> {
        let column = self.header.get(c).cloned().unwrap_or_else(|| format!("#{}", c + 1));
        let text = self.row.get(c).unwrap_or("");
        let v: f64 = text.parse().map_err(|_| Iso2631Error::NotANumber { file: self.file.clone(), line, column: column.clone(), cell: text.to_string() })?;
        if !v.is_finite() {
            return Err(Iso2631Error::NonFinite { file: self.file.clone(), line, column, value: text.to_string() });
        }
        Ok(v)
    }

    fn check_time(&mut self, t: f64, line: u64) -> Result<(), Iso2631Error> {
        if let Some((prev, _)) = self.t_prev {
            if !(t > prev) {
                return Err(Iso2631Error::TimeNotIncreasing { file: self.file.clone(), line, t, previous: prev });
            }
            let dt = t - prev;
            match self.step {
                None => self.step = Some(dt),
                Some(step) => {
                    let j = (dt - step).abs() / step * 100.0;
                    if j > self.worst.0 {
                        self.worst = (j, line);
                    }
                }
            }
        }
        self.t_prev = Some((t, line));
        Ok(())
    }

    fn jitter_error(&self) -> Option<Iso2631Error> {
        (self.worst.0 > TIME_JITTER_TOLERANCE_PERCENT).then(|| Iso2631Error::TimeNotUniform {
            file: self.file.clone(),
            line: self.worst.1,
            step_s: self.step.unwrap_or(0.0),
            jitter_percent: self.worst.0,
            tolerance_percent: TIME_JITTER_TOLERANCE_PERCENT,
        })
    }
}

fn describe_csv_error(e: &::csv::Error) -> String {
    match e.kind() {
        ::csv::ErrorKind::UnequalLengths { expected_len, len, .. } => format!("{len} fields where the header has {expected_len}"),
        _ => e.to_string(),
    }
}

impl RecordSource for CsvRecord {
    fn rate_hz(&self) -> f64 {
        self.rate
    }
    fn axes(&self) -> &[Axis] {
        &self.axes
    }
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error> {
        for o in out.iter_mut() {
            o.clear();
        }
        let mut n = 0;
        let push = |vals: &[f64], out: &mut [Vec<f64>]| {
            for (o, v) in out.iter_mut().zip(vals) {
                o.push(*v);
            }
        };
        while n < max && !self.pending.is_empty() {
            let (_, vals, _) = self.pending.remove(0);
            push(&vals, out);
            n += 1;
        }
        while n < max && !self.done {
            match self.read_row()? {
                Some((_, vals, _)) => {
                    push(&vals, out);
                    n += 1;
                }
                None => self.done = true,
            }
        }
        // Jitter is judged on the whole time column so the message can give the worst step;
        // it is reported when the file ends (or as soon as a step is grossly off).
        if self.done || self.worst.0 > 50.0 {
            if let Some(e) = self.jitter_error() {
                return Err(e);
            }
        }
        Ok(n)
    }
}
