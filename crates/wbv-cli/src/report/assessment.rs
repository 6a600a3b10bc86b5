//! The report of a measured record (`wbv assess --out`).

use super::{caution_zone_figure, esc, table, Figures, Report};
use crate::commands::assess::{axis_cells, Summary, AXIS_COLUMNS};
use anyhow::Result;
use std::fmt::Write;

/// Builds the page of an assessment; with `png_dir` also writes PNG copies of its pictures.
pub fn assessment_report(s: &Summary, png_dir: Option<&std::path::Path>) -> Result<(Report, Vec<super::Figure>)> {
    let mut rep = Report::new(&format!("wbv: ISO 2631-1 assessment of {}", s.file));
    let mut figures = Figures { list: Vec::new(), png_dir };
    rep.section("verdict", "Verdict", format!("<p class=\"verdict\">{}</p>", esc(&s.verdict)));
    let mut b = format!(
        "<p>Record <b>{}</b> ({}), {} samples per axis at {} Hz, {:.1} s. Position: {}, purpose: {}.</p>",
        esc(&s.file),
        s.format,
        s.samples,
        s.rate_hz,
        s.duration_s,
        esc(&s.position),
        esc(&s.purpose)
    );
    if !s.notes.is_empty() {
        b.push_str("<p>Notes and assumptions:</p><ul>");
        for n in &s.notes {
            let _ = write!(b, "<li>{}</li>", esc(n));
        }
        b.push_str("</ul>");
    }
    rep.section("record", "Record and assumptions", b);
    let rows: Vec<Vec<String>> = s.axes.iter().map(|a| axis_cells(a).to_vec()).collect();
    let mut b = table(&AXIS_COLUMNS, &rows);
    let _ = write!(b, "<p>Vibration total value a_v = √Σ(k·a_w)² = {:.4} m/s².</p>", s.total_value);
    for w in &s.warnings {
        let _ = write!(b, "<p class=\"note\">{}</p>", esc(w));
    }
    rep.section("axes", "Per-axis metrics", b);
    if let Some(e) = &s.exposure {
        let h = wbv_iso2631::exposure::format_hours;
        let mut b = table(
            &["quantity", "value", "unit"],
            &[
                vec![format!("A(8) for {} h a day ({} axis governs)", e.hours_per_day, e.governing_axis), format!("{:.3}", e.a8), "m/s²".into()],
                vec!["VDV over the day".into(), format!("{:.2}", e.vdv_day), "m/s^1.75".into()],
                vec!["hours to the action value (A(8) 0.5 m/s²)".into(), h(e.hours_to_action_value), "h".into()],
                vec!["hours to the limit value (A(8) 1.15 m/s²)".into(), h(e.hours_to_limit_value), "h".into()],
                vec!["hours to the action value (VDV 9.1)".into(), h(e.hours_to_action_vdv), "h".into()],
                vec!["hours to the limit value (VDV 21)".into(), h(e.hours_to_limit_vdv), "h".into()],
            ],
        );
        let _ = write!(b, "<p>Basis: {}.</p>", esc(e.basis));
        if let Some(z) = &s.zones {
            let _ = write!(b, "<p>Caution zone (Annex B) at {} h a day, k·a_w = {:.3} m/s² ({} axis): {:?} by a_w·T^½, {:?} by a_w·T^¼. {}</p>", z.hours_per_day, z.aw, esc(&z.axis), z.zone_sqrt, z.zone_fourth, esc(z.meaning));
            let svg = caution_zone_figure(&mut figures, z.hours_per_day, z.aw)?;
            let _ = write!(b, "<figure>{svg}</figure>");
        }
        rep.section("exposure", "Daily exposure and Directive 2002/44/EC", b);
    }
    if let Some(c) = &s.comfort {
        rep.section("comfort", "Comfort (ISO 2631-1 Annex C)", format!("<p>{}</p>", esc(&c.join("; "))));
    }
    Ok((rep, figures.list))
}
