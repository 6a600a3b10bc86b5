//! The ISO 2631 assessment on the page: the verdict box, what was found in the data, the axes,
//! the Directive's exposure, the zones chart, comfort and ISO 2631-5. The same sections in the
//! report of a measured record and of a simulation; they render only the data they are given.

use super::{esc, table, zone_chart, Figures, Report};
use crate::outcome::assess::Summary;
use crate::plot::{Chart, Scale, Series};
use crate::render::assessment::{axis_cells, hours, AXIS_COLUMNS};
use anyhow::Result;
use std::fmt::Write;
use wbv_iso2631::assessment::{Assessment, AxisTrace, VerdictState};

/// The verdict box, coloured by the verdict, with the findings before it.
pub fn verdict_html(a: &Assessment) -> String {
    let class = match a.verdict.state {
        VerdictState::BelowAction => "verdict ok",
        VerdictState::AboveAction => "verdict action",
        VerdictState::AboveLimit => "verdict limit",
        VerdictState::PerDay | VerdictState::Comfort | VerdictState::NotJudged => "verdict info",
    };
    let mut b = String::new();
    if !a.findings.is_empty() {
        b.push_str("<div class=\"note\"><p><b>Checks of the inputs</b> (said before the verdict):</p><ul>");
        for f in &a.findings {
            let _ = write!(b, "<li>{}</li>", esc(&f.message));
        }
        b.push_str("</ul></div>");
    }
    let _ = write!(b, "<p class=\"{class}\">{}</p>", esc(&a.verdict.text));
    b
}

/// The assessment's body: axes, exposure, zones (with the chart), comfort, ISO 2631-5,
/// warnings and notes.
pub fn assessment_html(figures: &mut Figures, a: &Assessment) -> Result<String> {
    let rows: Vec<Vec<String>> = a.axes.iter().map(|x| axis_cells(x).to_vec()).collect();
    let mut b = format!(
        "<p>ISO 2631-1, {} at the {}; {:.1} s assessed{}.</p>",
        esc(&a.purpose.to_string()),
        esc(&a.position.to_string()),
        a.duration_s,
        if a.settle_s > 0.0 { format!(" after leaving out the first {} s (start-up)", a.settle_s) } else { String::new() }
    );
    b += &table(&AXIS_COLUMNS, &rows);
    let _ = write!(b, "<p>Vibration total value a_v = √Σ(k·a_w)² = {:.4} m/s².</p>", a.total_value);
    if let Some(e) = &a.exposure {
        let mut rows: Vec<Vec<String>> = e
            .axes
            .iter()
            .map(|x| {
                vec![
                    format!("{} (k = {})", x.axis, x.k),
                    format!("{:.3}", x.level),
                    format!("{:.2}", x.vdv_level),
                    x.a8.map(|v| format!("{v:.3}")).unwrap_or_else(|| "–".into()),
                    x.vdv_day.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into()),
                ]
            })
            .collect();
        rows.push(vec![
            format!("governing: {} (a_w basis), {} (VDV basis)", e.governing_axis, e.vdv_governing_axis),
            format!("{:.3}", e.level),
            format!("{:.2}", e.vdv_level),
            e.a8.map(|v| format!("{v:.3}")).unwrap_or_else(|| "–".into()),
            e.vdv_day.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into()),
        ]);
        b += &table(&["axis", "k·a_w (m/s²)", "k·VDV (m/s^1.75)", "A(8) (m/s²)", "VDV(day) (m/s^1.75)"], &rows);
        b += &table(
            &["Directive 2002/44/EC value", "reached after (a day)"],
            &[
                vec![format!("action value A(8) {} m/s²", e.action_value_a8), hours(e.hours_to_action_a8)],
                vec![format!("limit value A(8) {} m/s²", e.limit_value_a8), hours(e.hours_to_limit_a8)],
                vec![format!("action value VDV {} m/s^1.75", e.action_value_vdv), hours(e.hours_to_action_vdv)],
                vec![format!("limit value VDV {} m/s^1.75", e.limit_value_vdv), hours(e.hours_to_limit_vdv)],
            ],
        );
        let _ = write!(b, "<p>Basis: {}.</p>", esc(e.basis));
    }
    if let Some(z) = &a.zones {
        let _ = write!(
            b,
            "<p>Health guidance caution zone (Annex B), k·a_w = {:.3} m/s² ({} axis). B.1: {}; B.2: {}.</p>",
            z.level,
            z.axis,
            esc(z.sqrt.definition),
            esc(z.fourth.definition)
        );
        let svg = zone_chart::caution_zone_chart(figures, z, a.hours_per_day)?;
        let _ = write!(b, "<figure>{svg}<figcaption>ISO 2631-1 Figure B.1 redrawn: the two caution zones, the Directive's action and limit values as curves, and this exposure.</figcaption></figure>");
    }
    if let Some(c) = &a.comfort {
        let _ = write!(b, "<p>Comfort (Annex C): a_v = {:.3} m/s², {} ({}).</p>", c.value, esc(&c.labels.join("; ")), esc(&c.basis));
    }
    if let Some(sh) = &a.iso2631_5 {
        let _ = write!(
            b,
            "<p>ISO 2631-5 (vertical multiple shocks{}): D_z = {:.3} m/s² ({} peaks){}. Basis: {}.</p>",
            if sh.recommended { ", called for by the crest factor above 9" } else { ", asked for" },
            sh.dz,
            sh.peaks,
            match (sh.dzd, sh.sed_mpa) {
                (Some(d), Some(s)) => format!(", daily dose D_zd = {d:.3} m/s², S_ed = {s:.3} MPa"),
                _ => ", no daily dose without a daily duration".into(),
            },
            esc(sh.basis)
        );
        if let Some(r) = &sh.risk {
            let _ = write!(b, "<p>{}.</p>", esc(&crate::render::assessment::risk_sentence(r)));
        }
        for n in &sh.notes {
            let _ = write!(b, "<p class=\"note\">ISO 2631-5: {}</p>", esc(n));
        }
    }
    for w in &a.warnings {
        let _ = write!(b, "<p class=\"note\">{}</p>", esc(w));
    }
    if !a.notes.is_empty() {
        b.push_str("<p>Notes and assumptions of the assessment:</p><ul>");
        for n in &a.notes {
            let _ = write!(b, "<li>{}</li>", esc(n));
        }
        b.push_str("</ul>");
    }
    Ok(b)
}

/// The page of a measured record (`wbv assess --out`); with `png_dir` also PNG copies.
pub fn assessment_report(s: &Summary, png_dir: Option<&std::path::Path>) -> Result<(Report, Vec<super::Figure>)> {
    let a = &s.assessment;
    let mut rep = Report::new(&format!("wbv: ISO 2631-1 assessment of {}", s.file));
    let mut figures = Figures { list: Vec::new(), png_dir };
    rep.section("verdict", "Verdict", verdict_html(a));
    let b = format!(
        "<p>Record <b>{}</b> ({}), {} samples per axis{}, {:.1} s.</p>",
        esc(&s.file),
        s.format,
        s.samples,
        a.rate_hz.map(|r| format!(" at {r} Hz")).unwrap_or_default(),
        a.duration_s
    );
    rep.section("record", "Record", b);
    let body = assessment_html(&mut figures, a)?;
    rep.section("assessment", "ISO 2631-1 assessment and Directive 2002/44/EC", body);
    if !s.traces.is_empty() {
        let body = record_pictures(&mut figures, a, &s.traces)?;
        rep.section("pictures", "Each axis: weighted time history, running r.m.s., spectrum", body);
    }
    Ok((rep, figures.list))
}

/// Per axis: the weighted time history (min/max envelope), the 1 s running r.m.s. with MTVV
/// marked, and the one-third-octave spectrum of the record beside its weighted form.
fn record_pictures(figures: &mut Figures, a: &Assessment, traces: &[AxisTrace]) -> Result<String> {
    let mut b = String::new();
    for t in traces {
        let unit = a.axis(t.axis).map_or("m/s²", |x| x.unit);
        let name = t.axis.name();
        let times: Vec<f64> = (0..t.weighted_max.len()).map(|i| (i as f64 + 0.5) * t.dt_s).collect();
        let title = format!("{name} axis: {}-weighted acceleration against time", t.weighting.name());
        let y_label = format!("weighted acceleration ({unit})");
        let chart = Chart {
            title: &title,
            x_label: "time (s)",
            y_label: &y_label,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: vec![
                Series { label: "highest in each interval", x: &times, y: &t.weighted_max },
                Series { label: "lowest in each interval", x: &times, y: &t.weighted_min },
            ],
            x_range: None,
            y_range: None,
        };
        let svg = figures.add(&chart, &format!("weighted_{name}"), 900, 300)?;
        let _ = write!(b, "<figure>{svg}</figure>");
        if !t.running_rms.is_empty() {
            let rt: Vec<f64> = (0..t.running_rms.len()).map(|i| 1.0 + (i as f64 + 0.5) * t.running_dt_s).collect();
            let mtvv = a.axis(t.axis).and_then(|x| x.mtvv).unwrap_or(0.0);
            let (mx, my) = (vec![rt[0], *rt.last().unwrap_or(&rt[0])], vec![mtvv, mtvv]);
            let aw = a.axis(t.axis).map_or(0.0, |x| x.aw);
            let ay = vec![aw, aw];
            let title = format!("{name} axis: 1 s running r.m.s.");
            let mlabel = format!("MTVV = {mtvv:.3} {unit}");
            let alabel = format!("a_w = {aw:.3} {unit}");
            let y_label = format!("running r.m.s. ({unit})");
            let chart = Chart {
                title: &title,
                x_label: "time (s)",
                y_label: &y_label,
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                series: vec![
                    Series { label: "1 s running r.m.s.", x: &rt, y: &t.running_rms },
                    Series { label: &mlabel, x: &mx, y: &my },
                    Series { label: &alabel, x: &mx, y: &ay },
                ],
                x_range: None,
                y_range: None,
            };
            let svg = figures.add(&chart, &format!("running_rms_{name}"), 900, 300)?;
            let _ = write!(b, "<figure>{svg}</figure>");
        }
        let fc: Vec<f64> = t.bands.iter().map(|x| x.0).collect();
        let raw: Vec<f64> = t.bands.iter().map(|x| x.1.max(1e-9)).collect();
        let weighted: Vec<f64> = t.bands.iter().map(|x| (x.1 * x.2).max(1e-9)).collect();
        let wlabel = format!("weighted by {}", t.weighting.name());
        let title = format!("{name} axis: one-third-octave spectrum");
        let y_label = format!("band r.m.s. ({unit})");
        let chart = Chart {
            title: &title,
            x_label: "band centre frequency (Hz)",
            y_label: &y_label,
            x_scale: Scale::Log10,
            y_scale: Scale::Log10,
            series: vec![Series { label: "unweighted", x: &fc, y: &raw }, Series { label: &wlabel, x: &fc, y: &weighted }],
            x_range: None,
            y_range: None,
        };
        let svg = figures.add(&chart, &format!("spectrum_{name}"), 900, 380)?;
        let _ = write!(b, "<figure>{svg}<figcaption>The weighting multiplies each band by |W(f)|: the gap between the two lines is the weighting.</figcaption></figure>");
    }
    Ok(b)
}
