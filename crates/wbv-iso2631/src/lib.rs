//! ISO 2631-1 / ISO 2631-5 / ISO 8041-1 and Directive 2002/44/EC: the standard alone.
//! Knows nothing of vehicles.
//!
//! * [`weighting`]: the frequency weightings (analog definition, streaming digital filters,
//!   one-third-octave band method).
//! * [`metrics`]: a_w, running r.m.s., MTVV, VDV, MSDV, peak, crest factor and the standard's
//!   warnings, accumulated sample by sample in constant memory.
//! * [`axes`]: the weighting and k factor of each axis per position, the total value a_v.
//! * [`exposure`]: A(8), VDV over a day, Directive 2002/44/EC action and limit values.
//! * [`zones`]: ISO 2631-1 Annex B health guidance caution zones and Annex C comfort labels.
//! * [`shock`]: ISO 2631-5:2018 multiple-shock (vertical) spinal dose.
//! * [`record`]: streaming CSV and WAV readers of measured records.
//! * [`assess`]: one axis from raw samples to metrics, streaming.
//! * [`assessment`]: the one multi-axis ISO 2631 assessment every verb renders.
//!
//! All quantities are SI: accelerations in m/s², rotational accelerations in rad/s², times in
//! seconds unless a name says otherwise (`hours`, `_h`).

pub mod assess;
pub mod assessment;
pub mod axes;
mod complex;
// Shared with wbv (its kernels dispatch the same way), not part of the standard's API.
#[doc(hidden)]
pub mod cpu;
pub mod error;
pub mod exposure;
pub mod metrics;
pub mod record;
pub mod shock;
pub mod weighting;
pub mod zones;

pub use assess::AxisProcessor;
pub use assessment::{Assessment, Assessor, AxisSpec, Setup};
pub use axes::{axis_weighting, vibration_total_value, Axis, Position, Purpose};
pub use error::Iso2631Error;
pub use exposure::Operation;
pub use metrics::{weighted_metrics, AxisMetrics, MetricsAccumulator};
pub use weighting::{DigitalWeighting, Weighting};
pub use zones::CautionZone;
