//! CSV records: a header row naming columns, a time column (s or ms) or a rate given by the
//! caller. Comma-, semicolon- or tab-delimited (found from the header line); with ';' or tab,
//! decimal commas are read too. Streamed in big chunks; memory does not grow with the record.

use super::findings::{AxisWatch, FindingKind, RecordFinding};
use super::text::{detect_delimiter, is_skipped, parse_cell, scan_decimal, split_fields, Cell, LineReader};
use super::time::{median_step, printed_quantum, TimeWatch};
use super::{default_names, RecordSource, TimeUnit, Units};
use crate::axes::Axis;
use crate::error::{check_rate, Iso2631Error};
use std::fs::File;
use std::io::{Seek, SeekFrom};
use std::ops::Range;
use std::path::Path;

pub use super::time::TIME_JITTER_TOLERANCE_PERCENT;

/// Time column names looked for when none is given (case-insensitive), in this order.
pub const TIME_COLUMN_NAMES: [&str; 12] = ["t", "time", "time_s", "t_s", "time (s)", "time [s]", "time[s]", "t_ms", "time_ms", "time (ms)", "time [ms]", "time[ms]"];

/// Data rows read ahead when the record is opened: the rate is the mean interval of these
/// rows (checked against the whole record's at the end), their median step is the reference
/// for gaps and jitter, and a column with no number in them is looked at to the end.
pub const WINDOW_ROWS: usize = 10_000;

/// A time column whose unit is not stated looks like ms when, read as seconds, its typical
/// step is longer than this (a rate below 20 Hz, too slow for every weighting but Wf), and its
/// values are whole numbers (as millisecond counters write them) or the rate would be below
/// what any weighting supports ([`MS_SUSPECT_BELOW_HZ`]), and read as ms the rate is in
/// [`MS_PLAUSIBLE_HZ`]. The reader then stops and asks for the unit.
const MS_SUSPECT_STEP: f64 = 1.0 / 20.0;
/// The lowest rate any weighting supports (Wf), Hz.
const MS_SUSPECT_BELOW_HZ: f64 = 1.2;
const MS_PLAUSIBLE_HZ: (f64, f64) = (20.0, 100_000.0);

/// How to read a CSV record.
#[derive(Clone, Debug, Default)]
pub struct CsvOptions {
    /// Sampling rate (Hz). When `None` the rate comes from a time column's mean interval.
    pub rate_hz: Option<f64>,
    /// Name of the time column; `None` looks for the names in [`TIME_COLUMN_NAMES`].
    pub time_column: Option<String>,
    /// Explicit (axis, column) mapping; empty maps columns named x/ax/acc_x/a_x etc.
    pub mapping: Vec<(Axis, String)>,
    /// Only these axes (empty: every axis found).
    pub only_axes: Vec<Axis>,
    /// Unit of the values (`None`: m/s²). `Units::G` applies to the translational axes only;
    /// rotational columns are read in rad/s² whatever the unit.
    pub units: Option<Units>,
}

/// What each field of a row feeds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Skip,
    Axis(usize),
    Time,
}

/// How a row is split and which fields are kept.
#[derive(Clone, Debug)]
struct RowPlan {
    delim: u8,
    decimal_comma: bool,
    slots: Vec<Slot>,
    /// Fields in the header, and the same without trailing unnamed ones: a row may have any
    /// count in between, and more only when the extra fields are blank.
    header_len: usize,
    header_named: usize,
}

/// Why a row could not be read.
enum RowError {
    /// The field with this index is not a number.
    Cell(usize),
    /// The row has this many fields (non-blank) where the header has fewer or more.
    Count(usize),
}

impl RowPlan {
    fn new(delim: u8, header_len: usize, header_named: usize, cols: &[usize], time_col: Option<usize>) -> Self {
        let mut slots = vec![Slot::Skip; header_len];
        for (k, &c) in cols.iter().enumerate() {
            slots[c] = Slot::Axis(k);
        }
        if let Some(c) = time_col {
            slots[c] = Slot::Time;
        }
        RowPlan { delim, decimal_comma: delim != b',', slots, header_len, header_named }
    }

    /// The fast path of [`Self::parse`]: a row of plain decimals with exactly the header's
    /// fields, read in one pass. False when the row needs the general path.
    #[inline]
    fn parse_plain(&self, line: &[u8], vals: &mut [f64], t: &mut f64, saw_comma: &mut bool) -> bool {
        let mut pos = 0usize;
        for (field, slot) in self.slots.iter().enumerate() {
            if field > 0 {
                // At a delimiter: step over it; at the end of the line: too few fields.
                if pos >= line.len() {
                    return false;
                }
                pos += 1;
            }
            match *slot {
                Slot::Skip => match memchr::memchr(self.delim, &line[pos..]) {
                    Some(k) => pos += k,
                    None => pos = line.len(),
                },
                Slot::Axis(k) => match scan_decimal(line, pos, self.delim, self.decimal_comma, saw_comma) {
                    Some((v, end)) => {
                        vals[k] = v;
                        pos = end;
                    }
                    None => return false,
                },
                Slot::Time => match scan_decimal(line, pos, self.delim, self.decimal_comma, saw_comma) {
                    Some((v, end)) => {
                        *t = v;
                        pos = end;
                    }
                    None => return false,
                },
            }
        }
        pos == line.len()
    }

    /// Reads a row into `vals` (one per axis, as written; an empty cell is NaN) and `t`.
    /// `quantum` (when given) takes the smallest printed precision of the time cell.
    #[inline]
    fn parse(&self, line: &[u8], vals: &mut [f64], t: &mut f64, saw_comma: &mut bool, quantum: Option<&mut f64>, ranges: &mut Vec<Range<usize>>) -> Result<(), RowError> {
        let mut field = 0usize;
        let mut pos = 0usize;
        let mut quantum = quantum;
        loop {
            let rest = &line[pos..];
            let (cell, next) = match memchr::memchr(self.delim, rest) {
                Some(k) => (&rest[..k], Some(pos + k + 1)),
                None => (rest, None),
            };
            if cell.first() == Some(&b'"') || (cell.first() == Some(&b' ') && cell.iter().find(|&&b| b != b' ') == Some(&b'"')) {
                return self.parse_quoted(line, vals, t, saw_comma, quantum, ranges);
            }
            match self.slots.get(field) {
                Some(Slot::Axis(k)) => {
                    vals[*k] = match parse_cell(cell, self.decimal_comma, saw_comma) {
                        Cell::Number(v) => v,
                        Cell::Empty => f64::NAN,
                        Cell::Bad => return Err(RowError::Cell(field)),
                    }
                }
                Some(Slot::Time) => {
                    *t = match parse_cell(cell, self.decimal_comma, saw_comma) {
                        Cell::Number(v) => v,
                        Cell::Empty => f64::NAN,
                        Cell::Bad => return Err(RowError::Cell(field)),
                    };
                    if let Some(q) = quantum.as_deref_mut() {
                        let p = printed_quantum(cell.trim_ascii());
                        if p > 0.0 && p < *q {
                            *q = p;
                        }
                    }
                }
                _ => {
                    if field >= self.header_len && !cell.trim_ascii().is_empty() {
                        return Err(RowError::Count(self.count_fields(line)));
                    }
                }
            }
            field += 1;
            match next {
                Some(n) => pos = n,
                None => break,
            }
        }
        if field < self.header_named {
            return Err(RowError::Count(field));
        }
        Ok(())
    }

    fn count_fields(&self, line: &[u8]) -> usize {
        let mut r = Vec::new();
        split_fields(line, self.delim, &mut r);
        // Trailing blank fields do not count.
        while r.last().is_some_and(|f| line[f.clone()].trim_ascii().is_empty()) {
            r.pop();
        }
        r.len()
    }

    /// The slow path: a row with quoted fields.
    #[cold]
    fn parse_quoted(
        &self,
        line: &[u8],
        vals: &mut [f64],
        t: &mut f64,
        saw_comma: &mut bool,
        mut quantum: Option<&mut f64>,
        ranges: &mut Vec<Range<usize>>,
    ) -> Result<(), RowError> {
        split_fields(line, self.delim, ranges);
        let mut n = ranges.len();
        while n > self.header_named && line[ranges[n - 1].clone()].trim_ascii().is_empty() {
            n -= 1;
        }
        if n < self.header_named || n > self.header_len {
            return Err(RowError::Count(n));
        }
        for (field, r) in ranges.iter().enumerate().take(n) {
            let slot = self.slots[field];
            if slot == Slot::Skip {
                continue;
            }
            let cell = &line[r.clone()];
            let v = match parse_cell(cell, self.decimal_comma, saw_comma) {
                Cell::Number(v) => v,
                Cell::Empty => f64::NAN,
                Cell::Bad => return Err(RowError::Cell(field)),
            };
            match slot {
                Slot::Axis(k) => vals[k] = v,
                Slot::Time => {
                    *t = v;
                    if let Some(q) = quantum.as_deref_mut() {
                        let p = printed_quantum(cell.trim_ascii());
                        if p > 0.0 && p < *q {
                            *q = p;
                        }
                    }
                }
                Slot::Skip => {}
            }
        }
        Ok(())
    }

    /// The text of field `field` of `line`, trimmed and unquoted.
    fn cell_text(&self, line: &[u8], field: usize) -> String {
        let mut r = Vec::new();
        split_fields(line, self.delim, &mut r);
        r.get(field).map(|f| String::from_utf8_lossy(&line[f.clone()]).into_owned()).unwrap_or_default()
    }
}

/// The header of a CSV file: its column names and delimiter.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvHeader {
    /// Column names, trimmed and unquoted.
    pub columns: Vec<String>,
    /// Field delimiter: ',', ';' or '\t'.
    pub delimiter: char,
    /// 1-based line of the header (comment and blank lines before it are skipped).
    pub line: u64,
}

fn io_err(file: &str) -> impl Fn(std::io::Error) -> Iso2631Error + '_ {
    move |e| Iso2631Error::Io { file: file.to_string(), reason: e }
}

fn line_too_long(file: &str, line: u64) -> Iso2631Error {
    Iso2631Error::LineTooLong { file: file.to_string(), line, limit_bytes: super::text::MAX_LINE }
}

/// Reads the header line from `lines`.
fn read_header(file: &str, lines: &mut LineReader<File>) -> Result<CsvHeader, Iso2631Error> {
    let range = loop {
        match lines.next_line().map_err(io_err(file))? {
            Err(e) => return Err(line_too_long(file, e.line)),
            Ok(None) => return Err(Iso2631Error::EmptyRecord { file: file.to_string() }),
            Ok(Some(r)) if is_skipped(&lines.buf[r.clone()]) => continue,
            Ok(Some(r)) => break r,
        }
    };
    let text = &lines.buf[range];
    let line = lines.line;
    let delim = detect_delimiter(text);
    let mut ranges = Vec::new();
    split_fields(text, delim.unwrap_or(b','), &mut ranges);
    let columns: Vec<String> = ranges.iter().map(|r| String::from_utf8_lossy(&text[r.clone()]).into_owned()).collect();
    let mut saw = false;
    if columns.iter().all(|c| matches!(parse_cell(c.as_bytes(), delim.is_some_and(|d| d != b','), &mut saw), Cell::Number(_))) {
        return Err(Iso2631Error::NoHeader { file: file.to_string(), line });
    }
    if delim.is_none() {
        // A header such as "t x y z" or "t|x|y|z": name the delimiter rather than take it
        // for one column.
        let s = String::from_utf8_lossy(text);
        let known = |n: &str| {
            TIME_COLUMN_NAMES.iter().any(|t| t.eq_ignore_ascii_case(n)) || Axis::ALL.iter().any(|&a| default_names(a).iter().any(|d| d.eq_ignore_ascii_case(n)))
        };
        for d in ['|', ' '] {
            let parts: Vec<&str> = s.split(d).map(str::trim).filter(|p| !p.is_empty()).collect();
            if parts.len() >= 2 && (d == '|' || parts.iter().all(|p| known(p))) {
                return Err(Iso2631Error::UnsupportedDelimiter { file: file.to_string(), line, delimiter: d });
            }
        }
    }
    Ok(CsvHeader { columns, delimiter: delim.unwrap_or(b',') as char, line })
}

/// The time unit a column name states, if any: a word "ms"/"millis"/"milliseconds" or
/// "s"/"sec"/"seconds" in it ("t_ms", "time (s)").
fn unit_from_name(name: &str) -> Option<TimeUnit> {
    let lower = name.to_ascii_lowercase();
    for word in lower.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty()).skip(1) {
        match word {
            "ms" | "millis" | "msec" | "milliseconds" => return Some(TimeUnit::Milliseconds),
            "s" | "sec" | "secs" | "seconds" => return Some(TimeUnit::Seconds),
            _ => {}
        }
    }
    None
}

/// The read-ahead rows, not yet delivered.
#[derive(Default)]
struct Pending {
    vals: Vec<Vec<f64>>,
    pos: usize,
    len: usize,
}

/// One axis as the reader knows it.
struct Column {
    axis: Axis,
    index: usize,
    name: String,
    /// File value → output unit.
    scale: f64,
    watch: AxisWatch,
    /// In the read-ahead: whether the column held a number yet, and its first missing cell
    /// (line, text) before that.
    seen_number: bool,
    first_missing: Option<(u64, String)>,
}

/// A CSV record being streamed.
pub struct CsvRecord {
    file: String,
    lines: LineReader<File>,
    header: Vec<String>,
    plan: RowPlan,
    axes: Vec<Axis>,
    sources: Vec<String>,
    columns: Vec<Column>,
    time_col: Option<usize>,
    time_factor: f64,
    units: Units,
    rate: f64,
    rate_given: bool,
    time: Option<TimeWatch>,
    pending: Pending,
    /// Scratch: one row's values, one block's times, field ranges.
    row: Vec<f64>,
    block_t: Vec<f64>,
    ranges: Vec<Range<usize>>,
    saw_comma: bool,
    /// Samples delivered so far.
    delivered: u64,
    findings: Vec<RecordFinding>,
    done: bool,
    finished: bool,
}

impl CsvRecord {
    /// Opens `path` (times in seconds unless the time column's name says ms) and reads ahead
    /// the first rows to find the rate. See [`CsvRecord::open_with_time_unit`].
    pub fn open(path: &Path, opts: &CsvOptions) -> Result<Self, Iso2631Error> {
        Self::open_with_time_unit(path, opts, None)
    }

    /// The header of a CSV file (column names and delimiter), or why it cannot be read.
    pub fn read_header(path: &Path) -> Result<CsvHeader, Iso2631Error> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(io_err(&file))?;
        read_header(&file, &mut LineReader::new(f))
    }

    /// Opens `path` with the time column in `time_unit`; `None` takes the unit from the column
    /// name ("t_ms" is ms) or else seconds, and refuses a column that only makes sense in ms
    /// ([`Iso2631Error::TimeLooksLikeMs`]).
    pub fn open_with_time_unit(path: &Path, opts: &CsvOptions, time_unit: Option<TimeUnit>) -> Result<Self, Iso2631Error> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(io_err(&file))?;
        let mut lines = LineReader::new(f);
        let head = read_header(&file, &mut lines)?;
        let header = head.columns.clone();
        if header.iter().all(|h| h.is_empty()) {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        let known = || header.join(", ");
        // Every column carrying `name` (case-insensitive).
        let all = |name: &str| header.iter().enumerate().filter(|(_, h)| h.eq_ignore_ascii_case(name)).map(|(i, _)| i).collect::<Vec<_>>();
        let only = |a: Axis| opts.only_axes.is_empty() || opts.only_axes.contains(&a);
        let units = opts.units.unwrap_or(Units::MetresPerSecondSquared);
        let mut picked: Vec<(Axis, usize)> = Vec::new();
        if opts.mapping.is_empty() {
            for axis in Axis::ALL.into_iter().filter(|&a| only(a)) {
                let mut found: Vec<usize> = default_names(axis).iter().flat_map(|n| all(n)).collect();
                found.sort_unstable();
                found.dedup();
                match found.len() {
                    0 if opts.only_axes.contains(&axis) => {
                        return Err(Iso2631Error::UnknownColumn { file, name: format!("{} (for axis {axis})", default_names(axis).join("/")), known: known() });
                    }
                    0 => {}
                    1 => picked.push((axis, found[0])),
                    _ => {
                        let names = found.iter().map(|&i| format!("'{}'", header[i])).collect::<Vec<_>>().join(" and ");
                        return Err(Iso2631Error::AxisNamedTwice { file, axis: axis.to_string(), sources: names });
                    }
                }
            }
            if picked.is_empty() {
                return Err(Iso2631Error::NoAxisColumn { file, known: known() });
            }
        } else {
            for (i, (axis, name)) in opts.mapping.iter().enumerate() {
                if let Some((_, other)) = opts.mapping[..i].iter().find(|(a, _)| a == axis) {
                    return Err(Iso2631Error::AxisNamedTwice { file, axis: axis.to_string(), sources: format!("'{other}' and '{name}'") });
                }
                if let Some((other, _)) = opts.mapping[..i].iter().find(|(_, n)| n.eq_ignore_ascii_case(name)) {
                    return Err(Iso2631Error::ColumnMappedTwice { file, column: name.clone(), axes: format!("{other} and {axis}") });
                }
                if !only(*axis) {
                    continue;
                }
                let found = if name.trim().is_empty() { Vec::new() } else { all(name) };
                match found.len() {
                    0 => return Err(Iso2631Error::UnknownColumn { file, name: name.clone(), known: known() }),
                    1 => picked.push((*axis, found[0])),
                    _ => return Err(Iso2631Error::DuplicateColumn { file, name: name.clone() }),
                }
            }
            if picked.is_empty() {
                return Err(Iso2631Error::invalid("axis selection", "none of the selected axes is in the mapping"));
            }
        }
        let time_col = match &opts.time_column {
            Some(n) => {
                let found = all(n);
                match found.len() {
                    0 => return Err(Iso2631Error::UnknownColumn { file, name: n.clone(), known: known() }),
                    1 => Some(found[0]),
                    _ => return Err(Iso2631Error::DuplicateColumn { file, name: n.clone() }),
                }
            }
            None if opts.rate_hz.is_none() => match TIME_COLUMN_NAMES.iter().find_map(|n| all(n).first().copied()) {
                Some(c) => Some(c),
                None => {
                    return Err(Iso2631Error::UnknownColumn { file, name: "t/time/time_s (no --rate given, so a time column is needed)".into(), known: known() });
                }
            },
            None => None,
        };
        if let Some(tc) = time_col {
            if let Some((axis, _)) = picked.iter().find(|(_, c)| *c == tc) {
                return Err(Iso2631Error::ColumnMappedTwice { file, column: header[tc].clone(), axes: format!("time and {axis}") });
            }
        }
        if let Some(r) = opts.rate_hz {
            check_rate(r)?;
        }
        let mut findings = Vec::new();
        let (time_factor, name_unit) = match (time_unit, time_col) {
            (Some(u), _) => (u.to_seconds(), None),
            (None, Some(c)) => match unit_from_name(&header[c]) {
                Some(u) => (u.to_seconds(), Some(u)),
                None => (1.0, None),
            },
            (None, None) => (1.0, None),
        };
        if let (Some(TimeUnit::Milliseconds), Some(c)) = (name_unit, time_col) {
            findings.push(RecordFinding { axis: None, source: Some(header[c].clone()), kind: FindingKind::TimeUnitFromName { unit: TimeUnit::Milliseconds } });
        }
        let columns: Vec<Column> = picked
            .iter()
            .map(|&(axis, index)| {
                if units == Units::G && axis.is_rotational() {
                    findings.push(RecordFinding { axis: Some(axis), source: Some(header[index].clone()), kind: FindingKind::RotationalNotInG });
                }
                Column { axis, index, name: header[index].clone(), scale: units.factor(axis), watch: AxisWatch::new(), seen_number: false, first_missing: None }
            })
            .collect();
        let named = header.iter().rposition(|h| !h.is_empty()).map_or(0, |i| i + 1);
        let cols: Vec<usize> = columns.iter().map(|c| c.index).collect();
        let delim = head.delimiter as u8;
        let plan = RowPlan::new(delim, header.len(), named, &cols, time_col);
        let n = columns.len();
        let mut rec = CsvRecord {
            file,
            lines,
            header,
            plan,
            axes: columns.iter().map(|c| c.axis).collect(),
            sources: columns.iter().map(|c| c.name.clone()).collect(),
            columns,
            time_col,
            time_factor,
            units,
            rate: opts.rate_hz.unwrap_or(0.0),
            rate_given: opts.rate_hz.is_some(),
            time: None,
            pending: Pending { vals: vec![Vec::new(); n], pos: 0, len: 0 },
            row: vec![0.0; n],
            block_t: Vec::new(),
            ranges: Vec::new(),
            saw_comma: false,
            delivered: 0,
            findings,
            done: false,
            finished: false,
        };
        let explicit = !opts.mapping.is_empty() || !opts.only_axes.is_empty();
        rec.read_ahead(name_unit.is_some() || time_unit.is_some(), explicit)?;
        Ok(rec)
    }

    /// The column names of the file.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Field delimiter of the file: ',', ';' or '\t'.
    pub fn delimiter(&self) -> char {
        self.plan.delim as char
    }

    /// Reads the window of first rows, settles the rate and the axes, and starts the watches.
    /// The window is kept in output units until it is delivered.
    fn read_ahead(&mut self, unit_stated: bool, explicit: bool) -> Result<(), Iso2631Error> {
        let mut times = Vec::new();
        let mut lines = Vec::new();
        let mut quantum = f64::INFINITY;
        let mut prev_t: Option<f64> = None;
        let mut end_offset = None;
        while self.pending.len < WINDOW_ROWS {
            let Some((line, t)) = self.next_row(Some(&mut quantum), true)? else {
                self.done = true;
                break;
            };
            if let Some(t) = t {
                if let Some(p) = prev_t {
                    if !(t > p) {
                        return Err(Iso2631Error::TimeNotIncreasing { file: self.file.clone(), line, t: t * self.time_factor, previous: p * self.time_factor });
                    }
                }
                prev_t = Some(t);
                times.push(t);
                lines.push(line);
            }
            for (v, &x) in self.pending.vals.iter_mut().zip(&self.row) {
                v.push(x);
            }
            self.pending.len += 1;
        }
        if !self.done {
            end_offset = Some(self.lines_position());
        }
        if self.pending.len == 0 {
            return Err(Iso2631Error::EmptyRecord { file: self.file.clone() });
        }
        // Columns with no number in the window: look to the end of the file.
        for k in (0..self.columns.len()).rev() {
            let c = &self.columns[k];
            if c.seen_number {
                continue;
            }
            let all_missing = match end_offset {
                None => true,
                Some(off) => self.scan_for_number(off, c.index)?.is_none(),
            };
            let c = &self.columns[k];
            if !all_missing {
                let (line, cell) = c.first_missing.clone().unwrap_or((0, String::new()));
                return Err(self.missing_error(line, k, &cell));
            }
            if explicit || self.columns.len() == 1 {
                return Err(Iso2631Error::AllMissing { file: self.file.clone(), column: c.name.clone() });
            }
            self.findings.push(RecordFinding { axis: Some(c.axis), source: Some(c.name.clone()), kind: FindingKind::AllMissing });
            self.columns.remove(k);
            self.pending.vals.remove(k);
            self.axes.remove(k);
            self.sources.remove(k);
            self.row.pop();
            let cols: Vec<usize> = self.columns.iter().map(|c| c.index).collect();
            self.plan = RowPlan::new(self.plan.delim, self.plan.header_len, self.plan.header_named, &cols, self.time_col);
        }
        if let Some(tc) = self.time_col {
            if times.len() < 2 && !self.rate_given {
                return Err(Iso2631Error::OneRow { file: self.file.clone() });
            }
            if times.len() >= 2 {
                let median = median_step(&times).unwrap_or(1.0);
                let whole = quantum >= 1.0;
                if !unit_stated && median > MS_SUSPECT_STEP && (whole || 1.0 / median < MS_SUSPECT_BELOW_HZ) {
                    let as_ms = 1000.0 / median;
                    if (MS_PLAUSIBLE_HZ.0..=MS_PLAUSIBLE_HZ.1).contains(&as_ms) {
                        return Err(Iso2631Error::TimeLooksLikeMs {
                            file: self.file.clone(),
                            column: self.header[tc].clone(),
                            step: median,
                            rate_if_s_hz: 1.0 / median,
                            rate_if_ms_hz: as_ms,
                        });
                    }
                }
                let f = self.time_factor;
                for t in &mut times {
                    *t *= f;
                }
                let q = if quantum.is_finite() { quantum * f } else { 0.0 };
                let watch = TimeWatch::from_window(&self.file, &times, &lines, q)?;
                if !self.rate_given {
                    self.rate = 1.0 / watch.mean_step_s();
                }
                self.time = Some(watch);
            }
        }
        check_rate(self.rate)?;
        // The window in output units; the watches see it now, in order, with its times.
        let rate = self.rate;
        for (c, v) in self.columns.iter_mut().zip(&mut self.pending.vals) {
            for x in v.iter_mut() {
                *x *= c.scale;
            }
            if times.is_empty() {
                c.watch.push_block(v, |j| j as f64 / rate);
            } else {
                c.watch.push_block(v, |j| times[j]);
            }
        }
        Ok(())
    }

    fn lines_position(&self) -> u64 {
        self.lines.position()
    }

    /// Looks from byte `offset` to the end for a number in field `index`: Some(line) of the
    /// first, None when there is none. A line that cannot be read ends the look (the stream
    /// will report it).
    fn scan_for_number(&self, offset: u64, index: usize) -> Result<Option<u64>, Iso2631Error> {
        let mut f = File::open(&self.file).map_err(io_err(&self.file))?;
        f.seek(SeekFrom::Start(offset)).map_err(io_err(&self.file))?;
        let mut lines = LineReader::new(f);
        lines.line = self.lines.line;
        let mut ranges = Vec::new();
        let mut saw = false;
        loop {
            let r = match lines.next_line().map_err(io_err(&self.file))? {
                Ok(Some(r)) => r,
                Ok(None) | Err(_) => return Ok(None),
            };
            let text = &lines.buf[r];
            if is_skipped(text) {
                continue;
            }
            split_fields(text, self.plan.delim, &mut ranges);
            if let Some(cell) = ranges.get(index) {
                if let Cell::Number(v) = parse_cell(&text[cell.clone()], self.plan.decimal_comma, &mut saw) {
                    if !v.is_nan() {
                        return Ok(Some(lines.line));
                    }
                }
            } else {
                return Ok(Some(lines.line));
            }
        }
    }

    fn missing_error(&self, line: u64, k: usize, cell: &str) -> Iso2631Error {
        let column = self.columns[k].name.clone();
        if cell.is_empty() {
            Iso2631Error::EmptyCell { file: self.file.clone(), line, column }
        } else {
            Iso2631Error::NonFinite { file: self.file.clone(), line, column, value: cell.to_string() }
        }
    }

    /// Reads the next data row into `self.row` (file values); returns its line and time (file
    /// unit). In the read-ahead (`window`), an axis with no number yet may be missing.
    #[inline]
    fn next_row(&mut self, quantum: Option<&mut f64>, window: bool) -> Result<Option<(u64, Option<f64>)>, Iso2631Error> {
        let range = loop {
            match self.lines.next_line().map_err(io_err(&self.file))? {
                Err(e) => return Err(line_too_long(&self.file, e.line)),
                Ok(None) => return Ok(None),
                Ok(Some(r)) if is_skipped(&self.lines.buf[r.clone()]) => continue,
                Ok(Some(r)) => break r,
            }
        };
        let line_no = self.lines.line;
        let text = &self.lines.buf[range];
        let mut t = 0.0;
        // The read-ahead takes the general path, which also reads the time's printed precision.
        let plain = quantum.is_none() && self.plan.parse_plain(text, &mut self.row, &mut t, &mut self.saw_comma);
        if plain {
            // Read.
        } else if let Err(e) = self.plan.parse(text, &mut self.row, &mut t, &mut self.saw_comma, quantum, &mut self.ranges) {
            return Err(match e {
                RowError::Cell(field) => {
                    let cell = self.plan.cell_text(text, field);
                    Iso2631Error::NotANumber {
                        file: self.file.clone(),
                        line: line_no,
                        column: self.header.get(field).cloned().unwrap_or_else(|| format!("#{}", field + 1)),
                        cell,
                    }
                }
                RowError::Count(found) => {
                    Iso2631Error::FieldCount { file: self.file.clone(), line: line_no, found, expected: self.plan.header_named, delimiter: self.plan.delim as char }
                }
            });
        }
        if let Some(tc) = self.time_col {
            if !t.is_finite() {
                let cell = self.plan.cell_text(text, tc);
                let column = self.header[tc].clone();
                return Err(if cell.is_empty() {
                    Iso2631Error::EmptyCell { file: self.file.clone(), line: line_no, column }
                } else {
                    Iso2631Error::NonFinite { file: self.file.clone(), line: line_no, column, value: cell }
                });
            }
        }
        // One test for the whole row in the common case; in the read-ahead, the first row
        // with a number in a column whose earlier cells were missing is an error there.
        let all_finite = self.row.iter().all(|v| v.is_finite());
        if !all_finite || (window && self.columns.iter().any(|c| !c.seen_number)) {
            for k in 0..self.row.len() {
                let v = self.row[k];
                let c = &mut self.columns[k];
                if v.is_finite() {
                    if !c.seen_number {
                        c.seen_number = true;
                        if let Some((l, cell)) = c.first_missing.take() {
                            return Err(self.missing_error(l, k, &cell));
                        }
                    }
                    continue;
                }
                let index = c.index;
                let may_wait = window && !c.seen_number && v.is_nan();
                let cell = self.plan.cell_text(text, index);
                if may_wait {
                    let c = &mut self.columns[k];
                    if c.first_missing.is_none() {
                        c.first_missing = Some((line_no, cell));
                    }
                    continue;
                }
                return Err(self.missing_error(line_no, k, &cell));
            }
        }
        Ok(Some((line_no, self.time_col.map(|_| t))))
    }

    /// Ends the record: the time verdict and every finding.
    fn finish(&mut self) -> Result<(), Iso2631Error> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        if self.plan.delim != b',' {
            self.findings.push(RecordFinding {
                axis: None,
                source: None,
                kind: FindingKind::Delimiter { delimiter: self.plan.delim as char, decimal_comma: self.saw_comma },
            });
        }
        if let Some(t) = &self.time {
            let f = t.finish(self.rate, self.rate_given)?;
            self.findings.extend(f);
        }
        for c in &self.columns {
            let f = c.watch.finish(c.axis, &c.name, self.units, c.scale);
            self.findings.extend(f);
        }
        Ok(())
    }
}

impl RecordSource for CsvRecord {
    fn rate_hz(&self) -> f64 {
        self.rate
    }
    fn axes(&self) -> &[Axis] {
        &self.axes
    }
    fn sources(&self) -> &[String] {
        &self.sources
    }
    fn findings(&self) -> &[RecordFinding] {
        &self.findings
    }
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error> {
        for o in out.iter_mut() {
            o.clear();
        }
        let naxes = self.columns.len().min(out.len());
        // The read-ahead first (the watches have seen it).
        let p = &mut self.pending;
        let from_window = (p.len - p.pos).min(max);
        if from_window > 0 {
            for (k, o) in out.iter_mut().enumerate().take(naxes) {
                o.extend_from_slice(&p.vals[k][p.pos..p.pos + from_window]);
            }
            p.pos += from_window;
            if p.pos == p.len {
                // Give the memory back.
                p.vals = vec![Vec::new(); self.columns.len()];
            }
        }
        let mut n = from_window;
        self.block_t.clear();
        while n < max && !self.done {
            match self.next_row(None, false)? {
                None => self.done = true,
                Some((line, t)) => {
                    if let (Some(t), Some(w)) = (t, self.time.as_mut()) {
                        let t = t * self.time_factor;
                        w.step(t, line)?;
                        self.block_t.push(t);
                    }
                    for (o, (v, c)) in out.iter_mut().zip(self.row.iter().zip(&self.columns)) {
                        o.push(v * c.scale);
                    }
                    n += 1;
                }
            }
        }
        let fresh = n - from_window;
        if fresh > 0 {
            let first = self.delivered + from_window as u64;
            let rate = self.rate;
            let times = &self.block_t;
            for (c, o) in self.columns.iter_mut().zip(out.iter()) {
                let x = &o[from_window..];
                // Watches work in the output unit: a positive scale keeps equality, order and
                // the counts the rules use.
                if times.is_empty() {
                    c.watch.push_block(x, |j| (first + j as u64) as f64 / rate);
                } else {
                    c.watch.push_block(x, |j| times[j]);
                }
            }
        }
        self.delivered += n as u64;
        if n == 0 {
            self.finish()?;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A cell as loggers and people write them, now and then malformed.
    fn cell() -> impl Strategy<Value = String> {
        prop_oneof![
            6 => (any::<bool>(), 0u64..10_000_000, 0usize..8, 0usize..3).prop_map(|(neg, m, dec, pad)| {
                let s = format!("{m}");
                let s = if dec > 0 && s.len() > dec { format!("{}.{}", &s[..s.len() - dec], &s[s.len() - dec..]) } else { s };
                format!("{}{}{s}{}", " ".repeat(pad), if neg { "-" } else { "" }, " ".repeat(pad % 2))
            }),
            1 => any::<f64>().prop_map(|v| format!("{v}")),
            1 => any::<f64>().prop_map(|v| format!("{v:e}")),
            1 => prop::sample::select(vec!["", "NaN", "1e5", "+2", ".5", "5.", "1,5", "x", "\"3\"", "12345678901234567890", "9007199254740993"]).prop_map(str::to_string),
        ]
    }

    /// The one-pass path reads exactly what the general path reads, or declines; and it does
    /// take most rows of plain decimals (the test is not vacuous).
    #[test]
    fn plain_rows_read_as_the_general_path_reads() {
        let cases = 3000;
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() });
        let taken = std::cell::Cell::new(0u32);
        runner
            .run(&(prop::collection::vec(cell(), 4), any::<bool>()), |(cells, semicolon)| {
                let delim = if semicolon { b';' } else { b',' };
                let plan = RowPlan::new(delim, 4, 4, &[1, 3, 2], Some(0));
                let mut text = cells.join(if semicolon { ";" } else { "," });
                if semicolon {
                    text = text.replace('.', ",");
                }
                let line = text.as_bytes();
                let (mut a, mut b) = (vec![0.0; 3], vec![0.0; 3]);
                let (mut ta, mut tb) = (0.0, 0.0);
                let (mut ca, mut cb) = (false, false);
                if plan.parse_plain(line, &mut a, &mut ta, &mut ca) {
                    taken.set(taken.get() + 1);
                    let general = plan.parse(line, &mut b, &mut tb, &mut cb, None, &mut Vec::new());
                    prop_assert!(general.is_ok(), "{text}");
                    prop_assert_eq!(ta.to_bits(), tb.to_bits(), "{}", text);
                    for (x, y) in a.iter().zip(&b) {
                        prop_assert_eq!(x.to_bits(), y.to_bits(), "{}", text);
                    }
                    prop_assert_eq!(ca, cb);
                }
                Ok(())
            })
            .unwrap();
        assert!(taken.get() > cases / 10, "the plain path took {} of {cases} rows", taken.get());
    }
}
