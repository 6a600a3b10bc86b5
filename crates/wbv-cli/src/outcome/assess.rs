//! What `wbv assess` found in a record, as data: rendered by the terminal, the JSON and the
//! report.

use serde::Serialize;
use wbv_iso2631::assessment::{Assessment, AxisTrace};

/// Everything `wbv assess` reports: the record, and its assessment at the top level
/// (docs/assessment.md).
#[derive(Serialize)]
pub struct Summary {
    /// The record's path as given.
    pub file: String,
    /// "csv" or "wav".
    pub format: &'static str,
    /// Samples per axis.
    pub samples: u64,
    /// The assessment, its fields at the top level.
    #[serde(flatten)]
    pub assessment: Assessment,
    /// What the report draws of each axis (gathered only with --out).
    #[serde(skip)]
    pub traces: Vec<AxisTrace>,
}
