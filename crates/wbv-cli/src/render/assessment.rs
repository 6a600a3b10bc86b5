//! The ISO 2631 assessment for people: the same block in every verb that judges vibration.
//! Findings about the data come before the verdict.

use crate::table::Table;
use wbv_iso2631::assessment::{Assessment, AxisAssessment, DirectiveExposure, ExposureState};
use wbv_iso2631::exposure::format_hours;

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map(|x| format!("{x:.prec$}")).unwrap_or_else(|| "–".into())
}

/// Hours in h for people, "never" for null.
pub fn hours(h: Option<f64>) -> String {
    h.map(format_hours).unwrap_or_else(|| "never".into())
}

/// Headings of the per-axis figures: the terminal table and the report share them.
pub const AXIS_COLUMNS: [&str; 12] = ["axis", "source", "weighting", "k", "mean", "a_w", "MTVV", "VDV", "MSDV", "peak", "crest factor", "unit"];

/// One axis's figures, as [`AXIS_COLUMNS`] heads them.
pub fn axis_cells(a: &AxisAssessment) -> [String; 12] {
    let length = a.unit.trim_end_matches("/s²");
    [
        a.axis.to_string(),
        a.source.clone(),
        a.weighting.name().to_string(),
        format!("{}", a.k),
        opt(a.mean, 3),
        format!("{:.4}", a.aw),
        opt(a.mtvv, 4),
        format!("{:.3}{}", a.vdv, if a.vdv_basis == wbv_iso2631::assessment::VdvBasis::Measured { "" } else { "*" }),
        opt(a.msdv, 3),
        opt(a.peak, 4),
        opt(a.crest_factor, 2),
        format!("{} (VDV {length}/s^1.75, MSDV {length}/s^1.5)", a.unit),
    ]
}

fn state_word(s: ExposureState) -> &'static str {
    match s {
        ExposureState::BelowAction => "below the action value",
        ExposureState::AboveAction => "above the action value",
        ExposureState::AboveLimit => "above the limit value",
    }
}

fn exposure_text(e: &DirectiveExposure) -> String {
    let mut s = String::from("Daily exposure (Directive 2002/44/EC: 1.4·a_w on x and y, a_w on z; the highest governs):\n");
    let parts: Vec<String> =
        e.axes.iter().map(|a| if a.k == 1.0 { format!("a_w{} {:.3}", a.axis, a.level) } else { format!("1.4·a_w{} {:.3}", a.axis, a.level) }).collect();
    s += &format!("  a_w basis: {} m/s² → {} governs\n", parts.join(", "), e.governing_axis);
    let vparts: Vec<String> =
        e.axes.iter().map(|a| if a.k == 1.0 { format!("VDV{} {:.2}", a.axis, a.vdv_level) } else { format!("1.4·VDV{} {:.2}", a.axis, a.vdv_level) }).collect();
    s += &format!("  VDV basis: {} m/s^1.75 over the record → {} governs\n", vparts.join(", "), e.vdv_governing_axis);
    s += &format!(
        "  at this level: action value A(8) {} m/s² reached after {} a day, limit value {} m/s² after {}\n",
        e.action_value_a8,
        hours(e.hours_to_action_a8),
        e.limit_value_a8,
        hours(e.hours_to_limit_a8)
    );
    s += &format!(
        "  by VDV: action value {} m/s^1.75 after {} a day, limit value {} m/s^1.75 after {}\n",
        e.action_value_vdv,
        hours(e.hours_to_action_vdv),
        e.limit_value_vdv,
        hours(e.hours_to_limit_vdv)
    );
    match (e.hours_per_day, e.a8, e.vdv_day) {
        (Some(h), Some(a8), Some(v)) => {
            s += &format!(
                "  for {} a day: A(8) = {a8:.3} m/s² ({}), VDV(day) = {v:.2} m/s^1.75 ({})\n",
                format_hours(h),
                e.a8_state.map(state_word).unwrap_or(""),
                e.vdv_state.map(state_word).unwrap_or("")
            );
        }
        _ => {
            // A(8) = k·a_w·√(T/8 h): for an 8-hour day of this, the governing level itself.
            let at8 = e.axes.iter().map(|a| a.level).fold(0.0, f64::max);
            s += &format!("  no daily duration given (--hours): no A(8) is claimed; for reference, were it 8 h a day, A(8) would be {at8:.3} m/s²\n");
        }
    }
    s
}

/// The whole assessment block, ending with the verdict, warnings and notes.
pub fn assessment_text(a: &Assessment, title: &str) -> String {
    let mut s = format!("{title}: ISO 2631-1, {} at the {}, {:.1} s", a.purpose, a.position, a.duration_s);
    if let Some(r) = a.rate_hz {
        s += &format!(" at {r} Hz");
    }
    if a.settle_s > 0.0 {
        s += &format!(" (the first {} s left out: start-up)", a.settle_s);
    }
    s += "\n";
    let mut t = Table::new(AXIS_COLUMNS);
    for x in &a.axes {
        t.row(axis_cells(x));
    }
    s += &t.render();
    if a.axes.iter().any(|x| x.vdv_basis != wbv_iso2631::assessment::VdvBasis::Measured) {
        s += "  * VDV from the level, not from samples (see notes)\n";
    }
    s += &format!("Vibration total value a_v = √Σ(k·a_w)² = {:.4} m/s²\n", a.total_value);
    if !a.findings.is_empty() {
        s += "\nChecks of the inputs (said before the verdict):\n";
        for f in &a.findings {
            s += &format!("  ! {}\n", f.message);
        }
    }
    if let Some(e) = &a.exposure {
        s += "\n";
        s += &exposure_text(e);
    }
    if let Some(z) = &a.zones {
        let zone = |f: &wbv_iso2631::assessment::ZoneFamily| match f.zone {
            Some(z) => z.word().to_string(),
            None => format!("enters after {}, above after {}", hours(f.enters_after_h), hours(f.above_after_h)),
        };
        s += &format!(
            "Health guidance caution zone (Annex B), k·a_w = {:.3} m/s² ({} axis): {} (a_w·T^½, B.1), {} (a_w·T^¼, B.2){}\n",
            z.level,
            z.axis,
            zone(&z.sqrt),
            zone(&z.fourth),
            z.vdv.map(|v| format!(", {} (VDV)", v.word())).unwrap_or_default()
        );
    }
    if let Some(c) = &a.comfort {
        s += &format!("Comfort (Annex C): a_v = {:.3} m/s², {}\n", c.value, if c.labels.is_empty() { "–".to_string() } else { c.labels.join("; ") });
    }
    if let Some(sh) = &a.iso2631_5 {
        s += &format!(
            "ISO 2631-5 (vertical multiple shocks{}): D_z = {:.3} m/s² ({} peaks){}\n  Basis: {}.\n",
            if sh.recommended { ", called for by the crest factor above 9" } else { ", asked for" },
            sh.dz,
            sh.peaks,
            match (sh.dzd, sh.sed_mpa) {
                (Some(d), Some(sed)) => format!(", daily dose D_zd = {d:.3} m/s², S_ed = {sed:.3} MPa"),
                _ => ", no daily dose without --hours".into(),
            },
            sh.basis
        );
        if let Some(r) = &sh.risk {
            s += &format!("  {}\n", risk_sentence(r));
        }
        for n in &sh.notes {
            s += &format!("  note: {n}\n");
        }
    }
    s += &format!("\nVerdict: {}\n", a.verdict.text);
    for w in &a.warnings {
        s += &format!("warning: {w}\n");
    }
    if !a.notes.is_empty() {
        s += "Assessment notes:\n";
        for n in &a.notes {
            s += &format!("  - {n}\n");
        }
    }
    s
}

/// The ISO 2631-5 Annex C risk in one sentence: the person and history it rests on, R and P.
pub fn risk_sentence(r: &wbv_iso2631::shock::ShockAssessment) -> String {
    format!(
        "Annex C ({}, exposure from age {} for {} years, {} days a year): R = {:.2}, probability of an adverse health effect {:.0} %",
        r.sex.name(),
        r.history.start_age_years,
        r.history.years,
        r.history.days_per_year,
        r.r,
        100.0 * r.probability
    )
}
