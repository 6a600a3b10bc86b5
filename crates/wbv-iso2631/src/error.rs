//! Every way the library can refuse an input, with a message fit for the end user.

/// Errors of the ISO 2631 library. Messages name the file, line, column or figure involved so
/// they can be shown to a user as they are.
#[derive(Debug, thiserror::Error)]
pub enum Iso2631Error {
    /// The record has no data rows (or no samples).
    #[error("{file}: the record is empty (no data samples)")]
    EmptyRecord {
        /// File name, or a description of the source.
        file: String,
    },
    /// A cell that should hold a number does not.
    #[error("{file}:{line}: column '{column}': '{cell}' is not a number")]
    NotANumber {
        /// File name.
        file: String,
        /// 1-based line number in the file.
        line: u64,
        /// Column name.
        column: String,
        /// The offending text.
        cell: String,
    },
    /// A NaN or infinite value in the data.
    #[error("{file}:{line}: column '{column}': value '{value}' is not finite (NaN or infinity)")]
    NonFinite {
        /// File name.
        file: String,
        /// 1-based line number (for WAV: the sample frame index).
        line: u64,
        /// Column or channel name.
        column: String,
        /// The offending text.
        value: String,
    },
    /// The time column goes backwards or repeats a value.
    #[error("{file}:{line}: the time column is not increasing (t = {t} s after {previous} s)")]
    TimeNotIncreasing {
        /// File name.
        file: String,
        /// 1-based line number.
        line: u64,
        /// Time on this line, s.
        t: f64,
        /// Time on the previous data line, s.
        previous: f64,
    },
    /// The time column is increasing but its steps are not uniform (beyond what its printed
    /// precision explains; steps longer than 1.5 typical steps are gaps, reported apart).
    #[error(
        "{file}: the time column is not uniform: worst jitter {jitter_percent:.2} % of the {:.4} ms step at line {line} \
         (tolerance {tolerance_percent} %); resample the record or give --rate",
        .step_s * 1e3
    )]
    TimeNotUniform {
        /// File name.
        file: String,
        /// 1-based line number of the worst step.
        line: u64,
        /// Typical step (median of the first rows' steps), s.
        step_s: f64,
        /// Worst deviation of a step from the typical step, % of the step.
        jitter_percent: f64,
        /// Allowed deviation, % of the step.
        tolerance_percent: f64,
    },
    /// The sampling rate cannot represent the weighting within ISO 8041-1 tolerance.
    #[error("weighting {weighting} needs a sampling rate of at least {min_hz} Hz; {fs_hz} Hz was given ({reason})")]
    RateTooLow {
        /// Weighting name.
        weighting: String,
        /// Rate asked for, Hz.
        fs_hz: f64,
        /// Lowest supported rate, Hz.
        min_hz: f64,
        /// Why, with the figure (the deviation and where).
        reason: String,
    },
    /// The record is shorter than a metric needs.
    #[error("{metric} needs a record of at least {needed_s} s; this one lasts {got_s:.3} s")]
    TooShort {
        /// Metric name.
        metric: String,
        /// Required duration, s.
        needed_s: f64,
        /// Actual duration, s.
        got_s: f64,
    },
    /// A column name that is not in the file.
    #[error("{file}: unknown column '{name}'; the file has: {known}")]
    UnknownColumn {
        /// File name.
        file: String,
        /// The name asked for.
        name: String,
        /// Comma-separated list of available columns.
        known: String,
    },
    /// A header with no column named after an axis, and no mapping given.
    #[error("{file}: no column is named after an axis (x, ax, acc_x or a_x, and likewise for y and z; rx, ry, rz for rotations); the file has: {known}; give a mapping such as --columns x=NAME,y=NAME,z=NAME")]
    NoAxisColumn {
        /// File name.
        file: String,
        /// Comma-separated list of available columns.
        known: String,
    },
    /// An axis name that is not one of x, y, z, rx, ry, rz.
    #[error("unknown axis '{name}'; valid axes: {known}")]
    UnknownAxis {
        /// The name asked for.
        name: String,
        /// Comma-separated list of valid names.
        known: String,
    },
    /// A weighting name that is not one of the nine.
    #[error("unknown weighting '{name}'; valid weightings: {known}")]
    UnknownWeighting {
        /// The name asked for.
        name: String,
        /// Comma-separated list of valid names.
        known: String,
    },
    /// A position name that is not known.
    #[error("unknown position '{name}'; valid positions: {known}")]
    UnknownPosition {
        /// The name asked for.
        name: String,
        /// Comma-separated list of valid names.
        known: String,
    },
    /// The standard defines no weighting for this position, axis and purpose.
    #[error("ISO 2631-1 defines no {purpose} weighting for the {axis} axis at the {position}: {reason}")]
    UndefinedAxis {
        /// Position name.
        position: String,
        /// Axis name.
        axis: String,
        /// Purpose (health, comfort).
        purpose: String,
        /// Why.
        reason: String,
    },
    /// A duration that is negative, NaN or infinite.
    #[error("{what} must be a finite, non-negative duration; got {value}")]
    NegativeDuration {
        /// What the duration is.
        what: String,
        /// The value given.
        value: f64,
    },
    /// Any other invalid argument (non-positive rate, non-finite level...).
    #[error("invalid {what}: {reason}")]
    InvalidArgument {
        /// The argument.
        what: String,
        /// Why it is invalid.
        reason: String,
    },
    /// The file could not be opened or read.
    #[error("{file}: {reason}")]
    Io {
        /// File name.
        file: String,
        /// Underlying error. Said in the message and not also as its source, so that a chain
        /// of causes does not print it twice.
        reason: std::io::Error,
    },
    /// The file is not valid CSV or WAV.
    #[error("{file}: {message}")]
    Format {
        /// File name.
        file: String,
        /// What is wrong, with the line where known.
        message: String,
    },
    /// A sex that is not one of those of ISO 2631-5:2018 Annex C.
    #[error("unknown sex '{name}' for the ISO 2631-5 risk model; valid: male, female")]
    UnknownSex {
        /// The name given.
        name: String,
    },
    /// An exposure history (ISO 2631-5 Annex C) that the risk model cannot take.
    #[error("ISO 2631-5 exposure history: {field} = {value} {reason}")]
    ExposureHistory {
        /// The field: "age at the start of exposure", "years of exposure", "days a year".
        field: String,
        /// The value given.
        value: f64,
        /// Why it is refused, in the user's terms.
        reason: String,
    },
    /// The age-dependent ultimate strength of the Annex C model falls to the static stress within
    /// the exposure history, so R is undefined.
    #[error(
        "ISO 2631-5 risk model: at age {age} the {sex} ultimate strength ({strength_mpa:.3} MPa) is no longer above \
         the static stress ({static_mpa} MPa); the model does not extend to that age"
    )]
    StrengthExhausted {
        /// "male" or "female".
        sex: String,
        /// Age at which it happens, years.
        age: f64,
        /// Ultimate strength S_u at that age, MPa.
        strength_mpa: f64,
        /// Static stress S_stat, MPa.
        static_mpa: f64,
    },
    /// A daily exposure condition of ISO 2631-5 Formula (5) with an unusable value.
    #[error("ISO 2631-5 daily condition {index}: {field} = {value} {reason}")]
    DailyCondition {
        /// 1-based position of the condition in the list.
        index: usize,
        /// The field: "D_z", "measurement duration", "daily duration".
        field: String,
        /// The value given.
        value: f64,
        /// Why it is refused.
        reason: String,
    },
    /// A CSV cell that should hold a number is empty.
    #[error("{file}:{line}: column '{column}' is empty")]
    EmptyCell {
        /// File name.
        file: String,
        /// 1-based line number.
        line: u64,
        /// Column name.
        column: String,
    },
    /// A CSV row with more or fewer fields than the header.
    #[error("{file}:{line}: {found} fields where the header has {expected} ({})", field_count_hint(*delimiter, *found, *expected))]
    FieldCount {
        /// File name.
        file: String,
        /// 1-based line number.
        line: u64,
        /// Fields on the line (trailing blank fields not counted).
        found: usize,
        /// Named fields in the header.
        expected: usize,
        /// The delimiter the file was read with (found from the header line).
        delimiter: char,
    },
    /// The first line of a CSV file holds numbers: there is no header row.
    #[error("{file}:{line}: the first line holds numbers, not column names: a CSV record needs a header row (e.g. t,x,y,z)")]
    NoHeader {
        /// File name.
        file: String,
        /// 1-based line of that first line.
        line: u64,
    },
    /// The header is separated by something other than ',', ';' or tab.
    #[error("{file}:{line}: the header looks separated by '{delimiter}'; records are read with fields separated by ',', ';' or tab")]
    UnsupportedDelimiter {
        /// File name.
        file: String,
        /// 1-based line of the header.
        line: u64,
        /// The separator seen.
        delimiter: char,
    },
    /// Two columns (or channels) of the file are taken for the same axis.
    #[error("{file}: axis {axis} is named twice ({sources}); say which one is meant with a mapping such as --columns {axis}=NAME")]
    AxisNamedTwice {
        /// File name.
        file: String,
        /// The axis.
        axis: String,
        /// The two columns or channels.
        sources: String,
    },
    /// A mapping names one axis twice.
    #[error("the column mapping names axis {axis} twice ('{first}' and '{second}')")]
    MappingAxisTwice {
        /// The axis.
        axis: String,
        /// The first column given for it.
        first: String,
        /// The second.
        second: String,
    },
    /// One column is mapped to two axes (or to an axis and the time).
    #[error("{file}: column '{column}' is used for both {axes}")]
    ColumnMappedTwice {
        /// File name.
        file: String,
        /// Column name.
        column: String,
        /// The two uses.
        axes: String,
    },
    /// A column asked for by name appears more than once in the header.
    #[error("{file}: the header has more than one column named '{name}'")]
    DuplicateColumn {
        /// File name.
        file: String,
        /// Column name.
        name: String,
    },
    /// A column of the record holds no number at all.
    #[error("{file}: column '{column}' holds no number (every cell is empty or NaN)")]
    AllMissing {
        /// File name.
        file: String,
        /// Column name.
        column: String,
    },
    /// One data row and no rate: the time column cannot give the rate.
    #[error("{file}: only one data row: at least two are needed to find the sampling rate from the time column (or give the rate)")]
    OneRow {
        /// File name.
        file: String,
    },
    /// The time column read in seconds would mean a rate no vibration record has; in ms it
    /// makes sense.
    #[error(
        "{file}: the time column '{column}' looks like ms: its step {step} would be {rate_if_s_hz:.3} Hz in seconds and \
         {rate_if_ms_hz:.1} Hz in ms; give --time-unit ms (or --time-unit s if it really is in seconds)"
    )]
    TimeLooksLikeMs {
        /// File name.
        file: String,
        /// Time column name.
        column: String,
        /// Typical step in the column's own numbers.
        step: f64,
        /// The rate if those were seconds, Hz.
        rate_if_s_hz: f64,
        /// The rate if they were milliseconds, Hz.
        rate_if_ms_hz: f64,
    },
    /// A line too long to be a record's row (a binary file, or one without line breaks).
    #[error("{file}:{line}: the line is longer than {limit_bytes} bytes: not a CSV record")]
    LineTooLong {
        /// File name.
        file: String,
        /// 1-based line number.
        line: u64,
        /// The limit, bytes.
        limit_bytes: usize,
    },
}

/// Names the delimiter in a field-count message, with the decimal-comma hint where a comma
/// delimiter meets more fields than the header has.
fn field_count_hint(delimiter: char, found: usize, expected: usize) -> String {
    let d = if delimiter == '\t' { "tab".to_string() } else { format!("'{delimiter}'") };
    if delimiter == ',' && found > expected {
        format!("fields separated by {d}; a decimal comma is read only in ';'- or tab-delimited files")
    } else {
        format!("fields separated by {d}")
    }
}

impl Iso2631Error {
    pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Iso2631Error::InvalidArgument { what: what.into(), reason: reason.into() }
    }
}

/// Rejects a sampling rate that is not a finite positive number.
pub(crate) fn check_rate(fs_hz: f64) -> Result<(), Iso2631Error> {
    if fs_hz.is_finite() && fs_hz > 0.0 {
        Ok(())
    } else {
        Err(Iso2631Error::invalid("sampling rate", format!("must be a finite positive number of Hz; got {fs_hz}")))
    }
}

/// Rejects a duration that is negative or not finite.
pub(crate) fn check_duration(what: &str, value: f64) -> Result<(), Iso2631Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Iso2631Error::NegativeDuration { what: what.to_string(), value })
    }
}
