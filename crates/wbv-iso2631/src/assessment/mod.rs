//! The one ISO 2631 assessment: every verb that judges vibration builds an [`Assessment`]
//! and renders it; nothing else forms an exposure, a zone or a verdict.
//!
//! An assessment is built in two steps:
//! 1. per axis, the metrics of the weighted signal — from samples ([`Assessor`], streaming, or
//!    [`assess_series`] for a series in memory) or from levels found in the frequency domain
//!    ([`assess_levels`]);
//! 2. the judgement of those axes ([`judge`]): the vibration total value a_v, the Directive's
//!    daily exposure on the a_w basis (the highest of 1.4·a_wx, 1.4·a_wy, a_wz) and on the VDV
//!    basis (the highest of 1.4·VDV_x, 1.4·VDV_y, VDV_z) with the governing axis, the hours to
//!    the action and limit values, the Annex B zones, the Annex C comfort reaction, the
//!    ISO 2631-5 dose, and what in the inputs looked wrong ([`Finding`]), said before the verdict.
//!
//! Field names, units and the JSON shape are documented in `docs/assessment.md`.

mod day;
pub mod findings;
mod judge;
mod streaming;
pub mod traces;

pub use day::{combine_day, DayPart, PartAxis};
pub use findings::{Finding, FindingKind};
pub use judge::{judge, JudgeInput};
pub use streaming::{assess_levels, assess_series, weighting_for, Assessor, AxisLevels, ShockPass};
pub use traces::AxisTrace;

use crate::axes::{Axis, Position, Purpose};
use crate::weighting::Weighting;
use crate::zones::CautionZone;

/// The unit the user declared for raw values, used to check that the values look like it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeclaredUnits {
    /// m/s² (rad/s² for rotational axes): measured records without `--units g`, every model.
    MetresPerSecondSquared,
    /// Multiples of g, converted to m/s² before the assessment (translational axes only).
    G,
    /// Full-scale units of an unscaled WAV: metrics are given, no exposure verdict.
    FullScale,
}

/// When ISO 2631-5 is computed for the seat's vertical axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShockRequest {
    /// When the crest factor is above 9, where ISO 2631-1 §6.2.1 calls for it.
    Auto,
    /// Always (rate permitting).
    Always,
    /// Never.
    Never,
}

/// What is judged and under which assumptions.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Where the vibration enters the body.
    pub position: Position,
    /// Health (Annex B, Directive) or comfort (Annex C).
    pub purpose: Purpose,
    /// Hours of this exposure a day, h; `None` makes no assumption: the verdict gives the hours
    /// to the action and limit values and no A(8).
    pub hours_per_day: Option<f64>,
    /// The unit the raw values were declared in.
    pub units: DeclaredUnits,
    /// When to compute the ISO 2631-5 dose of the seat's z axis.
    pub shock: ShockRequest,
    /// The person ISO 2631-5's risk factor is for (Annex C constants and exposure history).
    pub person: Person,
}

/// The exposed person, for ISO 2631-5 Annex C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Person {
    /// Male or female constants.
    pub sex: crate::shock::Sex,
    /// Age at the start of exposure, years of it, days a year.
    pub history: crate::shock::ExposureHistory,
}

impl Default for Person {
    /// Male, with the Annex C example's history (from age 20, 20 years, 120 days a year) — a
    /// stated default, said in the output.
    fn default() -> Self {
        Person { sex: crate::shock::Sex::Male, history: crate::shock::ExposureHistory::ANNEX_C_EXAMPLE }
    }
}

impl Setup {
    /// Health on the seat, m/s², ISO 2631-5 when called for.
    pub fn seat_health(hours_per_day: Option<f64>) -> Setup {
        Setup {
            position: Position::Seat,
            purpose: Purpose::Health,
            hours_per_day,
            units: DeclaredUnits::MetresPerSecondSquared,
            shock: ShockRequest::Auto,
            person: Person::default(),
        }
    }
}

/// One axis to assess.
#[derive(Clone, Debug)]
pub struct AxisSpec {
    /// The axis.
    pub axis: Axis,
    /// Where its values come from: a CSV column, a WAV channel, a model's point.
    pub source: String,
    /// A weighting that replaces the position's own (k then stays the position's, or 1).
    pub weighting: Option<Weighting>,
}

impl AxisSpec {
    /// An axis with the position's own weighting.
    pub fn new(axis: Axis, source: impl Into<String>) -> AxisSpec {
        AxisSpec { axis, source: source.into(), weighting: None }
    }
}

/// How an axis's VDV was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VdvBasis {
    /// (∫a_w⁴ dt)^¼ of the weighted samples.
    Measured,
    /// A steady sinusoid: VDV = a_w·√2·(3T/8)^¼.
    Sine,
    /// A Gaussian process (kurtosis 3): VDV = a_w·(3T)^¼ — an assumption for a random road.
    Gaussian,
}

/// The metrics and factors of one axis. Accelerations in the axis's unit ([`Self::unit`]):
/// m/s² for x, y, z; rad/s² for rotations; "FS" (full scale) for an unscaled WAV.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AxisAssessment {
    /// The axis: x, y, z, rx, ry, rz.
    pub axis: Axis,
    /// Where the values come from (CSV column, WAV channel, model point).
    pub source: String,
    /// The frequency weighting applied.
    #[serde(serialize_with = "ser_weighting")]
    pub weighting: Weighting,
    /// ISO 2631-1 multiplying factor for the position and purpose (m/rad for rotations).
    pub k: f64,
    /// Unit of `mean`, `aw`, `mtvv`, `peak`.
    pub unit: &'static str,
    /// Mean of the raw (unweighted) values; null for levels from the frequency domain.
    pub mean: Option<f64>,
    /// Weighted r.m.s. a_w.
    pub aw: f64,
    /// Maximum transient vibration value, 1 s linear running r.m.s. (null without samples).
    pub mtvv: Option<f64>,
    /// The same with exponential averaging, τ = 1 s.
    pub mtvv_exponential: Option<f64>,
    /// Vibration dose value over the assessed duration, unit·s^-0.25 (m/s^1.75).
    pub vdv: f64,
    /// How `vdv` was found.
    pub vdv_basis: VdvBasis,
    /// Motion sickness dose value (Wf), m/s^1.5: vertical axis with samples only.
    pub msdv: Option<f64>,
    /// Motion sickness incidence K_m·MSDV (K_m = 1/3), %.
    pub msi_percent: Option<f64>,
    /// Largest |a_w| (√2·a_w for a sine; null for a random process).
    pub peak: Option<f64>,
    /// peak/a_w.
    pub crest_factor: Option<f64>,
    /// MTVV/a_w (ISO 2631-1 eq. 5).
    pub mtvv_ratio: Option<f64>,
    /// VDV/(a_w·T^¼) (ISO 2631-1 eq. 6).
    pub vdv_ratio: Option<f64>,
    /// The standard's warnings that the basic method alone is not sufficient.
    pub warnings: Vec<String>,
}

fn ser_weighting<S: serde::Serializer>(w: &Weighting, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(w.name())
}

/// One axis's share of the Directive's daily exposure.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DirectiveAxis {
    /// x, y or z.
    pub axis: Axis,
    /// The Directive's factor: 1.4 on x and y, 1 on z.
    pub k: f64,
    /// k·a_w, m/s².
    pub level: f64,
    /// k·VDV over the assessed duration, m/s^1.75.
    pub vdv_level: f64,
    /// A(8) of this axis, m/s² (null without a daily duration).
    pub a8: Option<f64>,
    /// VDV of this axis over the day, m/s^1.75 (null without a daily duration).
    pub vdv_day: Option<f64>,
}

/// Where a daily exposure stands against the Directive's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ExposureState {
    /// Below the action value.
    BelowAction,
    /// Above the action value, below the limit value.
    AboveAction,
    /// Above the limit value.
    AboveLimit,
}

impl ExposureState {
    fn of(value: f64, action: f64, limit: f64) -> ExposureState {
        if value > limit {
            ExposureState::AboveLimit
        } else if value > action {
            ExposureState::AboveAction
        } else {
            ExposureState::BelowAction
        }
    }
}

/// Directive 2002/44/EC: the daily exposure on both bases. Hours in h; `null` hours mean never.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DirectiveExposure {
    /// What the figures rest on.
    pub basis: &'static str,
    /// Every translational axis.
    pub axes: Vec<DirectiveAxis>,
    /// The axis with the highest k·a_w.
    pub governing_axis: Axis,
    /// Its k·a_w, m/s².
    pub level: f64,
    /// The axis with the highest k·VDV.
    pub vdv_governing_axis: Axis,
    /// Its k·VDV over the assessed duration, m/s^1.75.
    pub vdv_level: f64,
    /// Daily duration used, h (null: none given, no A(8)).
    pub hours_per_day: Option<f64>,
    /// A(8) = level·√(T/8 h), m/s² (null without a daily duration).
    pub a8: Option<f64>,
    /// Daily VDV = vdv_level·(T_day/T_meas)^¼, m/s^1.75 (null without a daily duration).
    pub vdv_day: Option<f64>,
    /// Where A(8) stands (null without a daily duration).
    pub a8_state: Option<ExposureState>,
    /// Where the daily VDV stands (null without a daily duration).
    pub vdv_state: Option<ExposureState>,
    /// Directive action value, A(8) 0.5 m/s².
    pub action_value_a8: f64,
    /// Directive limit value, A(8) 1.15 m/s².
    pub limit_value_a8: f64,
    /// Directive action value, VDV 9.1 m/s^1.75.
    pub action_value_vdv: f64,
    /// Directive limit value, VDV 21 m/s^1.75.
    pub limit_value_vdv: f64,
    /// Hours a day at this level for A(8) to reach the action value: 8 h·(0.5/level)².
    pub hours_to_action_a8: Option<f64>,
    /// Hours a day for A(8) to reach the limit value.
    pub hours_to_limit_a8: Option<f64>,
    /// Hours a day for the daily VDV to reach 9.1: T_meas·(9.1/vdv_level)⁴.
    pub hours_to_action_vdv: Option<f64>,
    /// Hours a day for the daily VDV to reach 21.
    pub hours_to_limit_vdv: Option<f64>,
}

/// One Annex B zone family at this level.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ZoneFamily {
    /// The definition: "a_w·T^½ constant through 0.45 and 0.90 m/s² at 8 h (B.1)", …
    pub definition: &'static str,
    /// Lower and upper boundary at 8 h, m/s².
    pub bounds_8h: (f64, f64),
    /// Lower and upper boundary at the daily duration, m/s² (null without one).
    pub bounds_day: Option<(f64, f64)>,
    /// Hours a day after which this level enters the zone (null: never).
    pub enters_after_h: Option<f64>,
    /// Hours a day after which it is above the zone (null: never).
    pub above_after_h: Option<f64>,
    /// The zone at the daily duration (null without one).
    pub zone: Option<CautionZone>,
}

/// ISO 2631-1 Annex B health guidance caution zones.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Zones {
    /// The axis with the highest health k·a_w.
    pub axis: Axis,
    /// That k·a_w, m/s².
    pub level: f64,
    /// eq. (B.1), a_w·T^½.
    pub sqrt: ZoneFamily,
    /// eq. (B.2), a_w·T^¼.
    pub fourth: ZoneFamily,
    /// The daily VDV's zone, 8.5–17 m/s^1.75 (null without a daily duration).
    pub vdv: Option<CautionZone>,
    /// Plain-language meaning of the B.1 zone at the daily duration (null without one).
    pub meaning: Option<&'static str>,
}

/// ISO 2631-1 Annex C comfort reaction.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Comfort {
    /// The total value with the comfort k factors, m/s².
    pub value: f64,
    /// The Annex C labels whose bands contain it.
    pub labels: Vec<&'static str>,
    /// How `value` was formed.
    pub basis: String,
}

/// ISO 2631-5 of the seat's vertical axis.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ShockSummary {
    /// Whether the crest factor (> 9) calls for it.
    pub recommended: bool,
    /// Acceleration dose D_z of the assessed duration, m/s².
    pub dz: f64,
    /// Number of spinal response peaks counted.
    pub peaks: u64,
    /// Daily dose D_zd, m/s² (null without a daily duration).
    pub dzd: Option<f64>,
    /// Daily compressive stress S_d, MPa (null without a daily duration).
    pub sed_mpa: Option<f64>,
    /// Largest response peak, m/s².
    pub largest_peak_m_s2: f64,
    /// Annex C: R and the probability of an adverse health effect for the person (null without
    /// a daily duration).
    pub risk: Option<crate::shock::ShockAssessment>,
    /// Where the record or the person lie outside what the method applies to.
    pub notes: Vec<String>,
    /// What the figures rest on.
    pub basis: &'static str,
}

/// The verdict's kind, for colour and for machines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VerdictState {
    /// Below the action value for the given day.
    BelowAction,
    /// Above the action value.
    AboveAction,
    /// Above the limit value.
    AboveLimit,
    /// No daily duration: the hours to the values are given instead.
    PerDay,
    /// Comfort only.
    Comfort,
    /// No exposure verdict (unscaled record, no translational axis).
    NotJudged,
}

/// The judgement in plain language.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// Its kind.
    pub state: VerdictState,
    /// The sentence.
    pub text: String,
}

/// The ISO 2631 assessment of one exposure (docs/assessment.md).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Assessment {
    /// Where the vibration enters the body.
    #[serde(serialize_with = "ser_display")]
    pub position: Position,
    /// health or comfort.
    #[serde(serialize_with = "ser_display")]
    pub purpose: Purpose,
    /// The unit the raw values were declared in.
    pub units: DeclaredUnits,
    /// Sampling rate, Hz (null for levels from the frequency domain).
    pub rate_hz: Option<f64>,
    /// Duration assessed, s (after any settle time).
    pub duration_s: f64,
    /// Time left out at the start, s.
    pub settle_s: f64,
    /// Every axis assessed.
    pub axes: Vec<AxisAssessment>,
    /// Vibration total value a_v = √Σ(k·a_w)² with this purpose's k factors, m/s².
    pub total_value: f64,
    /// Daily duration, h (null: none given).
    pub hours_per_day: Option<f64>,
    /// The Directive's daily exposure (null without a translational axis or for full-scale units).
    pub exposure: Option<DirectiveExposure>,
    /// Annex B zones (health purpose with a translational axis).
    pub zones: Option<Zones>,
    /// Annex C comfort.
    pub comfort: Option<Comfort>,
    /// ISO 2631-5 of the seat's z axis, when computed.
    pub iso2631_5: Option<ShockSummary>,
    /// What in the inputs looked wrong, said before the verdict; empty means the data were
    /// checked and looked right.
    pub findings: Vec<Finding>,
    /// The standard's and the Directive's warnings.
    pub warnings: Vec<String>,
    /// Assumptions and explanations.
    pub notes: Vec<String>,
    /// The verdict.
    pub verdict: Verdict,
}

impl Assessment {
    /// The axis `a`, if assessed.
    pub fn axis(&self, a: Axis) -> Option<&AxisAssessment> {
        self.axes.iter().find(|x| x.axis == a)
    }
}

fn ser_display<T: std::fmt::Display, S: serde::Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}
