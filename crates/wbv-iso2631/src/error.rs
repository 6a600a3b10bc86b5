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
    /// The time column is increasing but its steps are not uniform.
    #[error(
        "{file}: the time column is not uniform: worst jitter {jitter_percent:.2} % of the {step_s} s step at line {line} \
         (tolerance {tolerance_percent} %); resample the record or give --rate"
    )]
    TimeNotUniform {
        /// File name.
        file: String,
        /// 1-based line number of the worst step.
        line: u64,
        /// Nominal step (first interval), s.
        step_s: f64,
        /// Worst deviation of a step from the nominal step, % of the step.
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
    #[error("{file}: {source}")]
    Io {
        /// File name.
        file: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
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
