//! Errors of the optimiser, in the terms of its spec: metrics, variables, scenarios, the search.

use thiserror::Error;

/// What can stop an optimisation: a spec the search cannot take, or a candidate or scenario
/// that cannot be evaluated.
#[derive(Debug, Error)]
pub enum OptimizeError {
    /// A metric name that is not one of the optimiser's.
    #[error("unknown metric '{given}'{suggestion}; valid metrics: {valid}")]
    UnknownMetric {
        /// The name given.
        given: String,
        /// " (did you mean 'NAME'?)" when a valid name is near, else empty.
        suggestion: String,
        /// The valid metrics with what they measure and their units, comma-separated.
        valid: String,
    },

    /// A population too small for the search.
    #[error("population {population} is too small to mean anything: use at least {min}")]
    PopulationTooSmall {
        /// The population asked for.
        population: usize,
        /// The smallest wbv runs.
        min: usize,
    },

    /// Too few generations for the search.
    #[error("generations {generations} is too few to mean anything: use at least {min}")]
    TooFewGenerations {
        /// The generations asked for.
        generations: usize,
        /// The fewest wbv runs.
        min: usize,
    },

    /// The worker threads could not be started.
    #[error("cannot start {threads} worker threads: {reason}")]
    Threads {
        /// The threads asked for (0: one per core).
        threads: usize,
        /// What the thread pool said.
        reason: String,
    },

    /// A variable path that does not name a number of the base model.
    #[error("variable '{path}' is not a number of the model")]
    NotAModelNumber {
        /// The variable's path.
        path: String,
    },

    /// A candidate model without an output the objectives need.
    #[error("the candidate model has no output for {what}")]
    NoOutput {
        /// The output ("the seat acceleration", "the seat travel", …).
        what: &'static str,
    },

    /// A candidate model without the seat link.
    #[error("the candidate model has no seat link '{link}'")]
    NoSeatLink {
        /// The seat link's name.
        link: String,
    },

    /// A scenario whose signals cannot be weighted or assessed.
    #[error("scenario '{scenario}': {reason}")]
    Scenario {
        /// The scenario's name.
        scenario: String,
        /// What the ISO 2631 evaluation said.
        reason: String,
    },

    /// A scenario taken for a random road that is not one.
    #[error("scenario '{scenario}' is not a random road")]
    NotRandom {
        /// The scenario's name.
        scenario: String,
    },

    /// A seat name with no seat axes in the candidate model.
    #[error("no seat '{seat}'")]
    NoSeat {
        /// The seat's name.
        seat: String,
    },

    /// The seat test of the candidate's seat part failed.
    // The cause is said in the message, not also as a source: a chain of causes would print it
    // twice.
    #[error("seat test of the candidate's seat part: {0}")]
    SeatTest(Box<crate::seat_test::SeatTestError>),

    /// The base model itself cannot be evaluated.
    #[error("the base model cannot be evaluated: {0}")]
    Base(Box<crate::error::WbvError>),
}
