//! What in the inputs looks wrong: said before the verdict, in every output.

use super::DeclaredUnits;
use crate::axes::Axis;
use crate::record::{self, RecordFinding, G};

/// A mean within this fraction of 1 g is taken for gravity.
pub const GRAVITY_TOLERANCE: f64 = 0.05;
/// A mean above this fraction of the axis's a_w (and above [`OFFSET_FLOOR`]) is named as an
/// offset: the weighting removes it, but it says the record is not zero-mean.
pub const OFFSET_RATIO: f64 = 0.5;
/// Smallest mean named as an offset, in the axis's unit.
pub const OFFSET_FLOOR: f64 = 0.05;

/// The kind of a finding, for machines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FindingKind {
    /// A mean of about ±1 g: gravity in a DC-coupled record (removed by the weighting).
    Gravity,
    /// A mean of about ±1 with m/s²: the file is probably in g.
    UnitsLookLikeG,
    /// A mean of about ±9.81 g with `--units g`: the file is probably in m/s².
    UnitsLookLikeSi,
    /// A constant offset other than gravity (removed by the weighting).
    Offset,
    /// An unscaled WAV: full-scale units, no exposure verdict.
    Unscaled,
    /// The start of a run was left out of the assessment.
    Settle,
    /// Runs of equal samples at an axis's extreme: the sensor or logger range was exceeded.
    Clipping,
    /// An axis that holds one value throughout: a dead or disconnected channel.
    Flat,
    /// Gaps in the time column, or a rate that differs from it.
    Timing,
    /// Something else the record reader found.
    Record,
    /// A model outside the range where its linear answer holds.
    Model,
}

/// One finding: its kind, the axis it concerns, and a sentence for people.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Finding {
    /// Its kind.
    pub kind: FindingKind,
    /// The axis it concerns, if one.
    pub axis: Option<Axis>,
    /// A sentence for people.
    pub message: String,
}

impl Finding {
    /// A finding about the whole input.
    pub fn new(kind: FindingKind, message: impl Into<String>) -> Finding {
        Finding { kind, axis: None, message: message.into() }
    }

    /// A finding about one axis.
    pub fn on(kind: FindingKind, axis: Axis, message: impl Into<String>) -> Finding {
        Finding { kind, axis: Some(axis), message: message.into() }
    }
}

fn near(v: f64, target: f64) -> bool {
    (v.abs() - target).abs() <= GRAVITY_TOLERANCE * target
}

/// Findings about an axis's mean `mean_si` (m/s², or the axis's unit) given the declared units
/// and its weighted r.m.s. `aw`.
pub fn mean_findings(axis: Axis, mean_si: f64, aw: f64, units: DeclaredUnits) -> Vec<Finding> {
    let mut out = Vec::new();
    if axis.is_rotational() || !mean_si.is_finite() {
        return out;
    }
    let sign = if mean_si < 0.0 { "−" } else { "" };
    match units {
        DeclaredUnits::MetresPerSecondSquared if near(mean_si, 1.0) => out.push(Finding::on(
            FindingKind::UnitsLookLikeG,
            axis,
            format!("{axis} has a mean of {sign}{:.2} m/s²: is this file in g? use --units g (1 g of gravity would read 1.00 in g)", mean_si.abs()),
        )),
        DeclaredUnits::G if near(mean_si / G, G) => out.push(Finding::on(
            FindingKind::UnitsLookLikeSi,
            axis,
            format!("{axis} has a mean of {sign}{:.2} g with --units g: is this file in m/s²? (gravity in m/s² reads 9.81)", (mean_si / G).abs()),
        )),
        DeclaredUnits::FullScale => {}
        _ if near(mean_si, G) => out.push(Finding::on(
            FindingKind::Gravity,
            axis,
            format!("{axis} carries {sign}{:.2} g of gravity: removed by the weighting; the record is DC-coupled", mean_si.abs() / G),
        )),
        _ if mean_si.abs() > OFFSET_FLOOR && mean_si.abs() > OFFSET_RATIO * aw => out.push(Finding::on(
            FindingKind::Offset,
            axis,
            format!("{axis} has a constant offset of {mean_si:.3} m/s² (a_w {aw:.3} m/s²): removed by the weighting; check the sensor's zero"),
        )),
        _ => {}
    }
    out
}

/// The reader's findings in the assessment's terms: those that question the data become
/// findings (said before the verdict); those that only say how the file was read (delimiter,
/// a time unit taken from a column name) become notes. The reader's own unit suspicion is left
/// out: the assessment judges every axis's mean itself, with gravity and offsets in view
/// ([`mean_findings`]), so it is said once.
pub fn from_record(found: &[RecordFinding]) -> (Vec<Finding>, Vec<String>) {
    let (mut findings, mut notes) = (Vec::new(), Vec::new());
    for f in found {
        let kind = match f.kind {
            record::FindingKind::MeanLooksLikeG { .. } | record::FindingKind::MeanLooksLikeMetresPerSecondSquared { .. } => continue,
            record::FindingKind::Clipping { .. } | record::FindingKind::FullScale { .. } => FindingKind::Clipping,
            record::FindingKind::Flat { .. } => FindingKind::Flat,
            record::FindingKind::TimeGaps { .. } | record::FindingKind::RateRevised { .. } | record::FindingKind::RateDiffersFromTimeColumn { .. } => FindingKind::Timing,
            _ => FindingKind::Record,
        };
        let message = f.message();
        if f.is_warning() {
            findings.push(Finding { kind, axis: f.axis, message });
        } else {
            let mut chars = message.chars();
            let first: String = chars.next().map(|c| c.to_uppercase().collect()).unwrap_or_default();
            notes.push(format!("{first}{}.", chars.as_str()));
        }
    }
    (findings, notes)
}
