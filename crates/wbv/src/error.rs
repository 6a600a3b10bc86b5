//! Errors of the core, worded for the user: each names the file, field or value at fault.

use thiserror::Error;

/// Everything that can go wrong while reading, building or analysing a model.
#[derive(Debug, Error)]
pub enum WbvError {
    /// A model source that cannot be read (a missing file, a permission problem).
    #[error("cannot read model file '{path}': {reason}")]
    Unreadable {
        /// The file as the user named it.
        path: String,
        /// What the operating system said.
        reason: String,
    },

    /// A TOML syntax or schema error, with the location already in `message`.
    #[error("{source_name}: {message}")]
    Parse {
        /// The file or preset the text came from.
        source_name: String,
        /// What is wrong and where (TOML line and column, or the table and key).
        message: String,
    },

    /// A model whose content is well-formed TOML but physically or logically invalid.
    #[error("{source_name}: {message}")]
    Invalid {
        /// The file or preset the model came from.
        source_name: String,
        /// The field at fault, its value and the rule it breaks.
        message: String,
    },

    /// An unknown preset name.
    #[error("unknown preset '{name}'{suggestion}; known presets: {known}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// " (did you mean 'NAME'?)" when a known name is near, else empty.
        suggestion: String,
        /// The known preset names, comma-separated.
        known: String,
    },

    /// A `--set PATH=VALUE` override that cannot be applied.
    #[error("--set {path}: {message}")]
    Override {
        /// The override's PATH (before the `=`; the whole argument when it has none).
        path: String,
        /// Why it cannot be applied.
        message: String,
    },

    /// A road that cannot be parsed, read or run (a `--road` spec, a road or profile file).
    #[error(transparent)]
    Road(#[from] crate::road::RoadError),

    /// A frequency-domain analysis or a simulation that cannot run on this model with these options.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),

    /// An optimisation that cannot run: its spec, a candidate or a scenario.
    #[error(transparent)]
    Optimize(#[from] crate::optimize::OptimizeError),

    /// A `--mount BODY[:X[,Y[,Z]]]` that cannot be read.
    #[error("mount '{given}': expected BODY[:X[,Y[,Z]]] with X, Y, Z in m, e.g. body:-0.3,0,1.1")]
    Mount {
        /// The mount as given.
        given: String,
    },

    /// A model without a usable static equilibrium (nonlinear links need its preloads).
    #[error(transparent)]
    Statics(#[from] crate::model::statics::StaticsError),

    /// A piecewise-linear (`--nonlinear`) simulation that cannot run or continue.
    #[error(transparent)]
    Piecewise(#[from] crate::sim::piecewise::PiecewiseError),
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, WbvError>;

/// What can stop a frequency-domain analysis or a time simulation: an option out of range, a
/// model the analysis cannot take, or a numerical method that fails on this model.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// An option outside its range, e.g. "rate must be positive and finite, got 0 Hz".
    #[error("{what} must {rule}, got {got}")]
    OutOfRange {
        /// The option, as the user knows it.
        what: &'static str,
        /// The rule it breaks, worded after "must".
        rule: String,
        /// The value given, with its unit.
        got: String,
    },

    /// Too few points for a sweep or comparison.
    #[error("{what} needs at least 2 {points_are}, got {points}")]
    TooFewPoints {
        /// The analysis ("a frequency sweep", "the ISO 5982 comparison").
        what: &'static str,
        /// What a point is called there ("points", "frequencies").
        points_are: &'static str,
        /// The points asked for.
        points: usize,
    },

    /// A sample rate too low for the model's highest mode.
    #[error(
        "rate {rate_hz} Hz is too low for this model: its highest mode is at {highest_mode_hz:.1} Hz and wbv needs {per_period} samples per period, \
         i.e. at least {need_hz:.0} Hz"
    )]
    RateTooLow {
        /// The rate asked for, Hz.
        rate_hz: f64,
        /// The model's highest mode, Hz.
        highest_mode_hz: f64,
        /// Samples wbv needs per period of that mode.
        per_period: f64,
        /// The lowest rate that will do, Hz (rounded up).
        need_hz: f64,
    },

    /// A duration and rate that give fewer than two samples.
    #[error("{duration_s} s at {rate_hz} Hz is fewer than 2 samples")]
    TooFewSamples {
        /// The duration, s.
        duration_s: f64,
        /// The rate, Hz.
        rate_hz: f64,
    },

    /// A run longer than wbv holds.
    #[error("{samples:.0} samples is more than wbv holds in one run (2e9)")]
    TooManySamples {
        /// The samples the run would take.
        samples: f64,
    },

    /// A kept or watched output that is not among the outputs run.
    #[error("output {output} is kept or watched but not run")]
    OutputNotRun {
        /// The output's index in the output map.
        output: usize,
    },

    /// A road whose contact count differs from the model's.
    #[error("the road drives {road} contacts but the model has {model}")]
    ContactCount {
        /// Contacts the road drives.
        road: usize,
        /// Contacts of the model.
        model: usize,
    },

    /// A road geometry whose contact count differs from the model's.
    #[error("road geometry has {road} contacts, the model {model}")]
    GeometryContacts {
        /// Contacts in the geometry.
        road: usize,
        /// Contacts of the model.
        model: usize,
    },

    /// Steady road amplitudes not one per contact.
    #[error("{given} road amplitudes given for {contacts} contacts")]
    AmplitudeCount {
        /// Amplitudes given.
        given: usize,
        /// Contacts of the model.
        contacts: usize,
    },

    /// A steady period asked for without excitation.
    #[error("a steady period needs a positive excitation frequency")]
    NoExcitation,

    /// A DOF name the model does not have.
    #[error("unknown DOF '{name}'; the model's DOFs are: {known}")]
    UnknownDof {
        /// The name asked for.
        name: String,
        /// The model's DOFs, comma-separated.
        known: String,
    },

    /// A weighted output that is not one of the selected outputs.
    #[error("the weighted output must be one of the selected outputs")]
    WeightedNotSelected,

    /// The Lyapunov method given a road that is not a white road velocity.
    #[error("the Lyapunov method needs waviness w = 2 (a white road velocity), got {waviness}; use the frequency integral")]
    LyapunovWaviness {
        /// The road's waviness.
        waviness: f64,
    },

    /// The Lyapunov method given a road spectrum other than the first-order one.
    #[error("the Lyapunov method realises the first-order (rational) road spectrum only")]
    LyapunovSpectrum,

    /// The Lyapunov method given a track coherence function.
    #[error("a coherence function between tracks is not rational: use the frequency integral")]
    CoherenceNotRational,

    /// A weighted output with white-noise feed-through (infinite variance).
    #[error("the weighted output has white-noise feed-through")]
    WhiteFeedThrough,

    /// The Schur decomposition did not converge.
    #[error("the Schur decomposition of the state matrix did not converge")]
    SchurDiverged,

    /// A singular Lyapunov equation.
    #[error(
        "the Lyapunov equation is singular: the system has an undamped or unstable mode \
         (λ_i + λ_j = 0), so its random response has no steady variance"
    )]
    LyapunovSingular,

    /// An eigenvalue computation that failed.
    #[error("the eigenvalues of the state matrix could not be computed")]
    EigenFailed,

    /// A mass matrix that is not positive definite.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,

    /// A singular mass matrix.
    #[error("the mass matrix is singular")]
    MassSingular,

    /// A dynamic stiffness that is exactly singular at a frequency.
    #[error("the dynamic stiffness is singular at {freq_hz:.6} Hz (an undamped resonance hit exactly)")]
    SingularAt {
        /// The frequency, Hz.
        freq_hz: f64,
    },

    /// A model whose seat (and so occupant) cannot be found.
    #[error("the model names no seat (model.seat, or a body named 'seat') and is not an occupant part on one contact: the occupant cannot be found")]
    NoSeat,

    /// A seat name that is not a body.
    #[error("the seat '{seat}' is not a body of the model")]
    SeatNotBody {
        /// The seat's name.
        seat: String,
    },

    /// A seat with nothing on it.
    #[error("no body sits on the seat '{seat}' (no link has it as its lower end)")]
    NothingOnSeat {
        /// The seat's name.
        seat: String,
    },

    /// An occupant body that rests on something besides the seat.
    #[error("occupant body '{body}' also rests on '{on}' through link '{link}': the rigid-seat sub-model needs the occupant to rest on the seat '{seat}' alone")]
    RestsElsewhere {
        /// The occupant body.
        body: String,
        /// What else it rests on.
        on: String,
        /// The link.
        link: String,
        /// The seat.
        seat: String,
    },

    /// A body hanging from the occupant without being part of it.
    #[error("body '{body}' hangs from occupant body '{from}' through link '{link}' but is not part of the occupant")]
    HangsFromOccupant {
        /// The hanging body.
        body: String,
        /// The occupant body it hangs from.
        from: String,
        /// The link.
        link: String,
    },

    /// A head name that is not an occupant body.
    #[error("no occupant body named '{head}' for the seat-to-head transmissibility; the occupant's bodies are: {bodies}")]
    NoSuchHead {
        /// The name asked for.
        head: String,
        /// The occupant's bodies, comma-separated.
        bodies: String,
    },

    /// An occupant whose head cannot be told.
    #[error("cannot tell which occupant body is the head (none is named 'head'); the occupant's bodies are: {bodies}")]
    HeadUnknown {
        /// The occupant's bodies, comma-separated.
        bodies: String,
    },
}
