//! Errors of roads, in the terms of a `--road` spec, a road file or a profile file.

use thiserror::Error;

/// What can be wrong with a road: a spec, a road file, a profile file, or a road for a run.
#[derive(Debug, Error)]
pub enum RoadError {
    /// A value outside what its parameter allows, e.g. "speed must be positive and finite, got -1 m/s".
    #[error("{what} must {rule}, got {got}")]
    OutOfRange {
        /// The parameter, as the user knows it (with the term's kind when it helps, e.g. "sine: amplitude").
        what: String,
        /// The rule it breaks, worded after "must" (e.g. "be positive and finite").
        rule: String,
        /// The value given, with its unit.
        got: String,
    },

    /// A rule broken without one value to show, e.g. "sine: phases must be finite".
    #[error("{what} must {rule}")]
    Rule {
        /// The parameter or parameters.
        what: &'static str,
        /// The rule, worded after "must".
        rule: &'static str,
    },

    /// A value that is not a number, e.g. "amplitude: 'x' is not a number".
    #[error("{what}: '{given}' is not a number")]
    NotANumber {
        /// The parameter.
        what: String,
        /// The text given.
        given: String,
    },

    /// A value that is not a whole number, e.g. "seed must be a whole number from 0 to …, got '1.5'".
    #[error("{what} must be a whole number{range}, got '{given}'")]
    NotWholeNumber {
        /// The parameter.
        what: &'static str,
        /// " from A to B" when the range is worth saying, else empty.
        range: String,
        /// The text given.
        given: String,
    },

    /// A name that is not one of the known ones (a road kind, a class, a track, a parameter).
    #[error("unknown {what} '{given}'{suggestion}; {known}")]
    Unknown {
        /// What kind of name ("road kind", "ISO 8608 road class", "track", "parameter", …).
        what: &'static str,
        /// The name given.
        given: String,
        /// " (did you mean 'NAME'?)" when a known name is near, else empty.
        suggestion: String,
        /// The known names, worded for the place ("known: a, b", "sine takes a, b").
        known: String,
    },

    /// An argument that is not `key=value`.
    #[error("expected key=value, got '{given}'{takes}")]
    NotKeyValue {
        /// The argument given.
        given: String,
        /// "; KIND takes a, b" when the term's parameters are known, else empty.
        takes: String,
    },

    /// A parameter given twice in one term.
    #[error("parameter '{parameter}' is given twice")]
    GivenTwice {
        /// The parameter.
        parameter: String,
    },

    /// A required parameter left out.
    #[error("missing parameter '{parameter}'; {kind} takes {takes}")]
    MissingParameter {
        /// The parameter.
        parameter: String,
        /// The term's kind.
        kind: String,
        /// The term's parameters, comma-separated.
        takes: String,
    },

    /// Two parameters that exclude each other, both given.
    #[error("give {one} or {other}, not both")]
    BothGiven {
        /// The first, as worded for the user.
        one: &'static str,
        /// The second.
        other: &'static str,
    },

    /// Something the term needs and did not get, e.g. "give the profile file, e.g. csv:profile.csv".
    #[error("give {what}")]
    Needs {
        /// What to give, with an example.
        what: &'static str,
    },

    /// Exponential track coherence without both of its parameters.
    #[error("tracks=exponential needs both parameters of its coherence γ(n) = exp(−rho·n·width): missing {missing}")]
    CoherenceIncomplete {
        /// The missing parameters, "rho", "width (m)" or both joined by "and".
        missing: String,
    },

    /// An empty `--road` spec.
    #[error("empty road spec; known kinds: {known}")]
    EmptySpec {
        /// The known road kinds, comma-separated.
        known: &'static str,
    },

    /// A problem inside one term of a spec, e.g. "road 'sine:amplitude=x': …".
    #[error("road '{term}': {problem}")]
    InTerm {
        /// The term as written.
        term: String,
        /// What is wrong with it.
        problem: Box<RoadError>,
    },

    /// A problem with one parameter's value, prefixed by the parameter ("tracks: …").
    #[error("{parameter}: {problem}")]
    InParameter {
        /// The parameter.
        parameter: &'static str,
        /// What is wrong with its value.
        problem: Box<RoadError>,
    },

    /// A road or profile file that cannot be read.
    #[error("cannot read {kind} file '{path}': {reason}")]
    Unreadable {
        /// "road" or "profile".
        kind: &'static str,
        /// The file as the user named it.
        path: String,
        /// What the operating system said.
        reason: String,
    },

    /// A road file that is not valid TOML.
    #[error("road file '{path}': {message}")]
    RoadFileSyntax {
        /// The file.
        path: String,
        /// The TOML parser's message.
        message: String,
    },

    /// A road file with a table other than `[[profile]]`.
    #[error("road file '{path}': unknown table '{table}'; a road file holds [[profile]] tables")]
    RoadFileTable {
        /// The file.
        path: String,
        /// The table found.
        table: String,
    },

    /// A road file without any `[[profile]]` table.
    #[error("road file '{path}': no [[profile]] table")]
    NoProfile {
        /// The file.
        path: String,
    },

    /// A problem in one `[[profile]]` table of a road file.
    #[error("road file '{path}', profile {index}: {problem}")]
    InProfile {
        /// The file.
        path: String,
        /// The table's position, from 1.
        index: usize,
        /// What is wrong with it.
        problem: Box<RoadError>,
    },

    /// A `[[profile]]` entry that is not a table.
    #[error("not a table")]
    NotATable,

    /// A `[[profile]]` table without `kind`.
    #[error("needs kind = \"…\" (one of {known})")]
    NeedsKind {
        /// The known road kinds, comma-separated.
        known: &'static str,
    },

    /// A profile file that cannot be read as CSV, with no line to point at.
    #[error("profile file '{path}': not readable as CSV: {reason}")]
    NotCsv {
        /// The file.
        path: String,
        /// The CSV reader's message.
        reason: String,
    },

    /// A bad row in a profile file.
    #[error("profile file '{path}', line {line}: {problem}")]
    BadRow {
        /// The file.
        path: String,
        /// The line, from 1 (counting comments and blank lines).
        line: u64,
        /// What is wrong with the row.
        problem: RowProblem,
    },

    /// A profile file with fewer than two data rows.
    #[error("profile file '{path}': needs at least two rows of distance and height, found {found}")]
    TooFewRows {
        /// The file.
        path: String,
        /// The rows found.
        found: usize,
    },

    /// A measured profile shorter than the run needs.
    #[error("profile file '{path}' covers {covers} m but {needs}")]
    ProfileTooShort {
        /// The file.
        path: String,
        /// The length it covers, m (rounded for printing).
        covers: f64,
        /// What the run needs, worded ("the run needs … m: v·T = … m plus the wheelbase … m").
        needs: String,
    },

    /// An obstacle that ends beyond what the front contact travels in the run.
    #[error(
        "{shape} at {at_m} m with length {length_m} m ends at {end} m, beyond the {travel} m the front contact travels in the run: \
         lengthen --duration, raise --speed, or move the obstacle nearer"
    )]
    ObstacleBeyondRun {
        /// "bump", "pothole" or "step".
        shape: &'static str,
        /// Where it starts, m ahead of the front contact.
        at_m: f64,
        /// Its length, m.
        length_m: f64,
        /// Where it ends, m (rounded for printing).
        end: f64,
        /// What the front contact travels, m (rounded for printing).
        travel: f64,
    },

    /// A model without road contacts, given a road.
    #[error("the model has no road contact to drive")]
    NoContact,
}

/// What is wrong with one row of a profile file.
#[derive(Debug, Error)]
pub enum RowProblem {
    /// The CSV reader failed at this row.
    #[error("not readable as CSV: {0}")]
    NotCsv(String),
    /// A field that is not a number.
    #[error("field {field} '{given}' is not a number (columns: distance m, left height m, right height m)")]
    NotANumber {
        /// The field, from 1.
        field: usize,
        /// Its text.
        given: String,
    },
    /// A first row with neither 2 nor 3 columns.
    #[error("expected 2 columns (distance, height) or 3 (distance, left, right), found {0}")]
    Columns(usize),
    /// A row with a different column count from the first.
    #[error("expected {expected} columns like the first row, found {found}")]
    Ragged {
        /// The first row's columns.
        expected: usize,
        /// This row's.
        found: usize,
    },
    /// A value that is NaN or infinite.
    #[error("value {0} is not finite")]
    NotFinite(f64),
    /// A distance that does not increase.
    #[error("distance {distance} m is not greater than the previous row's {previous} m (the distance column must increase)")]
    NotIncreasing {
        /// This row's distance, m.
        distance: f64,
        /// The previous row's, m.
        previous: f64,
    },
}

impl RoadError {
    /// A value out of range: "{what} must {rule}, got {got}".
    pub(crate) fn range(what: impl Into<String>, rule: impl Into<String>, got: impl std::fmt::Display) -> RoadError {
        RoadError::OutOfRange { what: what.into(), rule: rule.into(), got: got.to_string() }
    }
}
