//! A working day of several measured conditions, axis by axis: each condition's a_w and VDV
//! combined over its daily duration, then judged once.

use super::*;
use crate::error::Iso2631Error;

/// One axis of one measured condition.
#[derive(Clone, Debug, PartialEq)]
pub struct PartAxis {
    /// The axis.
    pub axis: Axis,
    /// Its weighting (must be the same in every condition).
    pub weighting: Weighting,
    /// Its ISO 2631-1 factor for the position and purpose.
    pub k: f64,
    /// Weighted r.m.s. a_w of the condition, m/s².
    pub aw: f64,
    /// VDV measured over the condition's record, m/s^1.75.
    pub vdv: f64,
}

/// One measured condition of the day.
#[derive(Clone, Debug, PartialEq)]
pub struct DayPart {
    /// Where it comes from (the summary file), for messages.
    pub source: String,
    /// Length of its record, s.
    pub measured_s: f64,
    /// Hours a day spent in it, h.
    pub hours: f64,
    /// Its axes.
    pub axes: Vec<PartAxis>,
}

/// Combines the conditions axis by axis over the day: a_w,eq = √(Σ a_w,i² T_i / ΣT_i) and
/// VDV_day = (Σ VDV_i⁴ T_i/T_meas,i)^¼, then judges the day (ΣT_i hours) once, so the
/// Directive's factors, governing axes, hours to the values and zones come from the same
/// judgement as every other verb. Errors: no condition, a non-positive duration, an axis whose
/// weighting or k differs between conditions.
pub fn combine_day(setup: Setup, parts: &[DayPart]) -> Result<Assessment, Iso2631Error> {
    if parts.is_empty() {
        return Err(Iso2631Error::invalid("working day", "no condition given"));
    }
    let mut total_h = 0.0;
    for p in parts {
        if !(p.hours.is_finite() && p.hours > 0.0 && p.measured_s.is_finite() && p.measured_s > 0.0) {
            return Err(Iso2631Error::invalid(
                "working day",
                format!("{}: the hours a day ({} h) and the record's length ({} s) must be positive", p.source, p.hours, p.measured_s),
            ));
        }
        total_h += p.hours;
    }
    if total_h > 24.0 {
        return Err(Iso2631Error::invalid("working day", format!("the conditions add up to {total_h} h, more than a day")));
    }
    let mut axes: Vec<AxisAssessment> = Vec::new();
    let mut order: Vec<Axis> = Vec::new();
    for p in parts {
        for a in &p.axes {
            if !order.contains(&a.axis) {
                order.push(a.axis);
            }
        }
    }
    let day_s = total_h * 3600.0;
    let mut notes = Vec::new();
    for axis in order {
        let mut first: Option<&PartAxis> = None;
        let (mut e2, mut v4) = (0.0, 0.0);
        let mut sources = Vec::new();
        for p in parts {
            let Some(a) = p.axes.iter().find(|a| a.axis == axis) else {
                notes.push(format!("{}: no {axis} axis; it counts as zero on {axis} for its {} h.", p.source, p.hours));
                continue;
            };
            if let Some(f) = first {
                if f.weighting != a.weighting || f.k != a.k {
                    return Err(Iso2631Error::invalid(
                        "working day",
                        format!(
                            "axis {axis}: {} uses {} with k = {}, another condition {} with k = {}; they cannot be combined",
                            p.source,
                            a.weighting.name(),
                            a.k,
                            f.weighting.name(),
                            f.k
                        ),
                    ));
                }
            }
            first = first.or(Some(a));
            e2 += a.aw * a.aw * p.hours * 3600.0;
            v4 += a.vdv.powi(4) * p.hours * 3600.0 / p.measured_s;
            sources.push(p.source.clone());
        }
        let f = first.expect("an axis in the order comes from some condition");
        axes.push(AxisAssessment {
            axis,
            source: sources.join(" + "),
            weighting: f.weighting,
            k: f.k,
            unit: axis.unit(),
            mean: None,
            aw: (e2 / day_s).sqrt(),
            mtvv: None,
            mtvv_exponential: None,
            vdv: v4.sqrt().sqrt(),
            vdv_basis: VdvBasis::Measured,
            msdv: None,
            msi_percent: None,
            peak: None,
            crest_factor: None,
            mtvv_ratio: None,
            vdv_ratio: None,
            warnings: Vec::new(),
        });
    }
    notes.push(format!(
        "The day combines {} condition(s), {total_h} h in all: per axis a_w,eq = √(Σa_w²T/ΣT) and VDV over the day (ΣVDV⁴·T/T_meas)^¼; the a_w and VDV columns are these daily values.",
        parts.len()
    ));
    let setup = Setup { hours_per_day: Some(total_h), ..setup };
    Ok(judge(JudgeInput { setup, rate_hz: None, duration_s: day_s, settle_s: 0.0, axes, shock: None, findings: Vec::new(), notes }))
}
