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

    /// A simulation or analysis option that is out of range.
    #[error("{0}")]
    Option(String),

    /// A road that cannot be parsed, read or run (a `--road` spec, a road or profile file).
    #[error(transparent)]
    Road(#[from] crate::road::RoadError),

    /// A model without a usable static equilibrium (nonlinear links need its preloads).
    #[error(transparent)]
    Statics(#[from] crate::model::statics::StaticsError),

    /// A piecewise-linear (`--nonlinear`) simulation that cannot run or continue.
    #[error(transparent)]
    Piecewise(#[from] crate::sim::piecewise::PiecewiseError),
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, WbvError>;
