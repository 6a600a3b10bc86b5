//! From the axes' metrics to the judgement: total value, the Directive's exposure on both
//! bases, the zones, comfort, ISO 2631-5 and the verdict.

use super::*;
use crate::axes::axis_weighting;
use crate::exposure::{self, format_hours, K_HORIZONTAL};
use crate::shock::ShockDose;
use crate::zones::{self, SQRT_ZONE_8H, VDV_ZONE, ZONE_BASIS_HOURS};

/// Everything [`judge`] needs.
#[derive(Clone, Debug)]
pub struct JudgeInput {
    /// What is judged and under which assumptions.
    pub setup: Setup,
    /// Sampling rate, Hz (None for levels from the frequency domain).
    pub rate_hz: Option<f64>,
    /// Duration assessed, s.
    pub duration_s: f64,
    /// Time left out at the start, s.
    pub settle_s: f64,
    /// The axes' metrics.
    pub axes: Vec<AxisAssessment>,
    /// The ISO 2631-5 dose of the seat's z axis, when computed, and whether it was called for.
    pub shock: Option<(ShockDose, bool)>,
    /// Findings so far (record, model, means).
    pub findings: Vec<Finding>,
    /// Notes so far.
    pub notes: Vec<String>,
}

fn finite(h: f64) -> Option<f64> {
    h.is_finite().then_some(h)
}

/// "after 2 h 57 min a day" / "never" / "not within a 24 h day".
fn after(h: Option<f64>) -> String {
    match h {
        None => "never".into(),
        Some(h) if h > 24.0 => "not within a 24 h day".into(),
        Some(h) => format!("after {} a day", format_hours(h)),
    }
}

fn reached(h: Option<f64>) -> String {
    match h {
        None => "is never reached".into(),
        Some(h) if h > 24.0 => "is not reached within a 24 h day".into(),
        Some(_) => format!("is reached {}", after(h)),
    }
}

/// Judges the axes: the one place where exposure, zones, comfort and the verdict are formed.
pub fn judge(input: JudgeInput) -> Assessment {
    let JudgeInput { setup, rate_hz, duration_s, settle_s, axes, shock, mut findings, mut notes } = input;
    let mut warnings: Vec<String> = Vec::new();
    for a in &axes {
        for w in &a.warnings {
            warnings.push(format!("axis {}: {w}", a.axis));
        }
    }
    let hours = setup.hours_per_day;
    let total_value = crate::axes::vibration_total_value(&axes.iter().map(|a| (a.k, a.aw)).collect::<Vec<_>>());
    if axes.iter().any(|a| a.axis.is_rotational()) {
        notes.push("Rotational axes are in rad/s²; their k factors (m/rad) bring them to m/s² in the total value.".into());
    }
    let scaled = setup.units != DeclaredUnits::FullScale;
    if !scaled {
        findings.push(Finding::new(
            FindingKind::Unscaled,
            "the WAV file was read without --scale: values are in full-scale units (FS), so no exposure verdict is given; give --scale (m/s² per full-scale unit)",
        ));
    }

    // Directive 2002/44/EC Annex B: each translational axis with its factor, the highest governs.
    let translational: Vec<&AxisAssessment> = axes.iter().filter(|a| !a.axis.is_rotational()).collect();
    let exposure = if !scaled || translational.is_empty() {
        None
    } else {
        let expected = |a: Axis| if a == Axis::Z { Weighting::Wk } else { Weighting::Wd };
        if translational.iter().any(|a| a.weighting != expected(a.axis)) {
            notes.push("The Directive's A(8) assumes Wd on x and y and Wk on z; here it is computed from the weightings used.".into());
        }
        let day_s = hours.map(|h| h * 3600.0);
        let dir_axes: Vec<DirectiveAxis> = translational
            .iter()
            .map(|a| {
                let k = if a.axis == Axis::Z { 1.0 } else { K_HORIZONTAL };
                let level = k * a.aw;
                let vdv_level = k * a.vdv;
                DirectiveAxis {
                    axis: a.axis,
                    k,
                    level,
                    vdv_level,
                    a8: day_s.map(|d| level * (d / exposure::EIGHT_HOURS_S).sqrt()),
                    vdv_day: day_s.map(|d| if duration_s > 0.0 { vdv_level * (d / duration_s).powf(0.25) } else { 0.0 }),
                }
            })
            .collect();
        let gov = dir_axes.iter().fold(&dir_axes[0], |b, c| if c.level > b.level { c } else { b });
        let vgov = dir_axes.iter().fold(&dir_axes[0], |b, c| if c.vdv_level > b.vdv_level { c } else { b });
        let a8 = gov.a8;
        let vdv_day = vgov.vdv_day;
        let a8_state = a8.map(|v| ExposureState::of(v, exposure::ACTION_A8, exposure::LIMIT_A8));
        let vdv_state = vdv_day.map(|v| ExposureState::of(v, exposure::ACTION_VDV, exposure::LIMIT_VDV));
        match (a8, a8_state) {
            (Some(v), Some(ExposureState::AboveLimit)) => {
                warnings.push(format!("A(8) = {v:.2} m/s² exceeds the Directive 2002/44/EC limit value {} m/s²", exposure::LIMIT_A8))
            }
            (Some(v), Some(ExposureState::AboveAction)) => {
                warnings.push(format!("A(8) = {v:.2} m/s² exceeds the Directive 2002/44/EC action value {} m/s²", exposure::ACTION_A8))
            }
            _ => {}
        }
        match (vdv_day, vdv_state) {
            (Some(v), Some(ExposureState::AboveLimit)) => {
                warnings.push(format!("the daily VDV {v:.1} m/s^1.75 exceeds the Directive's limit value {} m/s^1.75", exposure::LIMIT_VDV))
            }
            (Some(v), Some(ExposureState::AboveAction)) => {
                warnings.push(format!("the daily VDV {v:.1} m/s^1.75 exceeds the Directive's action value {} m/s^1.75", exposure::ACTION_VDV))
            }
            _ => {}
        }
        let vdv_hours = |thr: f64| if duration_s > 0.0 { finite(exposure::hours_to_reach_vdv(vgov.vdv_level, duration_s, thr)) } else { None };
        Some(DirectiveExposure {
            basis: "Directive 2002/44/EC Annex B: A(8) of 1.4·a_wx, 1.4·a_wy and a_wz, and VDV of 1.4·VDV_x, 1.4·VDV_y and VDV_z; on each basis the highest governs",
            governing_axis: gov.axis,
            level: gov.level,
            vdv_governing_axis: vgov.axis,
            vdv_level: vgov.vdv_level,
            hours_per_day: hours,
            a8,
            vdv_day,
            a8_state,
            vdv_state,
            action_value_a8: exposure::ACTION_A8,
            limit_value_a8: exposure::LIMIT_A8,
            action_value_vdv: exposure::ACTION_VDV,
            limit_value_vdv: exposure::LIMIT_VDV,
            hours_to_action_a8: finite(exposure::hours_to_reach_a8(gov.level, exposure::ACTION_A8)),
            hours_to_limit_a8: finite(exposure::hours_to_reach_a8(gov.level, exposure::LIMIT_A8)),
            hours_to_action_vdv: vdv_hours(exposure::ACTION_VDV),
            hours_to_limit_vdv: vdv_hours(exposure::LIMIT_VDV),
            axes: dir_axes,
        })
    };

    // Annex B: the highest health k·a_w of the translational axes.
    let zones = match (setup.purpose, &exposure) {
        (Purpose::Health, Some(e)) => {
            let top = translational.iter().fold(translational[0], |b, c| if c.k * c.aw > b.k * b.aw { c } else { b });
            let level = top.k * top.aw;
            if let Some(h) = hours {
                if !(ZONE_BASIS_HOURS.0..=ZONE_BASIS_HOURS.1).contains(&h) {
                    notes.push(format!(
                        "Annex B rests mainly on exposures of 4 h to 8 h a day (B.3.1); at {} a day the caution zone is an extrapolation, to be treated with caution.",
                        format_hours(h)
                    ));
                }
            }
            let sqrt = ZoneFamily {
                definition: "a_w·T^½ constant, through 0.45 and 0.90 m/s² at 8 h (ISO 2631-1 eq. B.1)",
                bounds_8h: SQRT_ZONE_8H,
                bounds_day: hours.map(zones::caution_zone_bounds_sqrt),
                enters_after_h: finite(zones::hours_to_sqrt_bound(level, SQRT_ZONE_8H.0)),
                above_after_h: finite(zones::hours_to_sqrt_bound(level, SQRT_ZONE_8H.1)),
                zone: hours.map(|h| zones::health_caution_zone_sqrt(level, h)),
            };
            let fourth = ZoneFamily {
                definition: "a_w·T^¼ constant, the VDV zone 8.5–17 m/s^1.75 read through eVDV = 1.4·a_w·T^¼ (ISO 2631-1 eq. B.2, B.3.1): 0.466 and 0.932 m/s² at 8 h",
                bounds_8h: zones::caution_zone_bounds_fourth(8.0),
                bounds_day: hours.map(zones::caution_zone_bounds_fourth),
                enters_after_h: finite(zones::hours_to_fourth_bound(level, VDV_ZONE.0)),
                above_after_h: finite(zones::hours_to_fourth_bound(level, VDV_ZONE.1)),
                zone: hours.map(|h| zones::health_caution_zone_fourth(level, h)),
            };
            Some(Zones { axis: top.axis, level, meaning: sqrt.zone.map(|z| z.meaning()), sqrt, fourth, vdv: e.vdv_day.map(zones::health_caution_zone_vdv) })
        }
        _ => None,
    };

    // Annex C: the total value with the comfort factors.
    let comfort = scaled.then(|| {
        let parts: Vec<(f64, f64)> = axes.iter().map(|a| (axis_weighting(setup.position, a.axis, Purpose::Comfort).map(|(_, k)| k).unwrap_or(a.k), a.aw)).collect();
        let value = crate::axes::vibration_total_value(&parts);
        Comfort {
            value,
            labels: zones::comfort_labels(value),
            basis: if setup.purpose == Purpose::Comfort {
                "a_v = √Σ(k·a_w)² with the comfort k factors (ISO 2631-1 §8.2, Annex C)".into()
            } else {
                "a_v with the comfort k factors (1 on the seat's x, y, z), for information beside the health judgement (ISO 2631-1 Annex C)".into()
            },
        }
    });

    let iso2631_5 = shock.map(|(d, recommended)| {
        let dzd = hours.and_then(|h| d.daily(h * 3600.0).ok());
        let risk = dzd.and_then(|dzd| crate::shock::ShockAssessment::new(dzd, setup.person.sex, &setup.person.history).ok());
        let mut shock_notes = d.notes.clone();
        if let Some(r) = &risk {
            shock_notes.extend(r.notes.iter().cloned());
        }
        ShockSummary {
            recommended,
            dz: d.dz,
            peaks: d.peaks,
            dzd,
            sed_mpa: risk.as_ref().map(|r| r.sed_mpa),
            largest_peak_m_s2: d.largest_peak_m_s2,
            risk,
            notes: shock_notes,
            basis: "ISO 2631-5:2018: transfer function, dose and Annex C constants as transcribed by a public implementation, cross-checked but not against the standard's text (docs/iso2631-5.md)",
        }
    });

    let verdict = verdict(&setup, exposure.as_ref(), zones.as_ref(), comfort.as_ref(), translational.is_empty());
    Assessment {
        position: setup.position,
        purpose: setup.purpose,
        units: setup.units,
        rate_hz,
        duration_s,
        settle_s,
        axes,
        total_value,
        hours_per_day: hours,
        exposure,
        zones,
        comfort,
        iso2631_5,
        findings,
        warnings,
        notes,
        verdict,
    }
}

fn verdict(setup: &Setup, e: Option<&DirectiveExposure>, z: Option<&Zones>, c: Option<&Comfort>, no_translation: bool) -> Verdict {
    let comfort_text = |c: &Comfort| {
        format!("Comfort: a_v = {:.2} m/s² is {} (ISO 2631-1 Annex C).", c.value, if c.labels.is_empty() { "not classified".to_string() } else { c.labels.join(" to ") })
    };
    if setup.units == DeclaredUnits::FullScale {
        return Verdict { state: VerdictState::NotJudged, text: "No exposure verdict: the record is in full-scale units (give --scale to assess it).".into() };
    }
    if setup.purpose == Purpose::Comfort {
        return Verdict { state: VerdictState::Comfort, text: c.map(comfort_text).unwrap_or_default() };
    }
    let Some(e) = e else {
        let why = if no_translation { "the record has no translational axis (x, y or z)" } else { "no exposure could be formed" };
        return Verdict { state: VerdictState::NotJudged, text: format!("No daily exposure: {why}.") };
    };
    let lim = match after(e.hours_to_limit_a8).as_str() {
        "never" => "never".to_string(),
        a if a.starts_with("not") => a.to_string(),
        a => a.trim_end_matches(" a day").to_string(),
    };
    let gov = if e.governing_axis == Axis::Z {
        format!("z governs: a_wz = {:.2} m/s²", e.level)
    } else {
        format!("{0} governs: 1.4·a_w{0} = {1:.2} m/s²", e.governing_axis, e.level)
    };
    let mut s = format!("At this level the Directive's exposure action value {} and the limit value {lim} ({gov}).", reached(e.hours_to_action_a8));
    let state = match (e.a8, e.a8_state, setup.hours_per_day) {
        (Some(a8), Some(st), Some(h)) => {
            let word = match st {
                ExposureState::AboveLimit => "above the limit value: exposure must be reduced at once",
                ExposureState::AboveAction => "above the action value: a programme to reduce exposure is required",
                ExposureState::BelowAction => "below the action value",
            };
            s += &format!(" For {} a day, A(8) = {a8:.2} m/s², {word}.", format_hours(h));
            match st {
                ExposureState::AboveLimit => VerdictState::AboveLimit,
                ExposureState::AboveAction => VerdictState::AboveAction,
                ExposureState::BelowAction => VerdictState::BelowAction,
            }
        }
        _ => {
            s += " No daily duration was given, so no A(8): give --hours for the working day.";
            VerdictState::PerDay
        }
    };
    if let Some(m) = z.and_then(|z| z.meaning) {
        s += &format!(" Health guidance: {m}.");
    }
    Verdict { state, text: s }
}
