//! ISO 2631-1 Figure B.1 redrawn as the standard draws it: weighted acceleration against daily
//! duration, log–log, the two caution zones shaded, the regions named, the Directive's action
//! and limit values as curves, and this exposure's point labelled. Written as SVG by hand: the
//! shading and labels are beyond the line charts of `plot`.

use super::{esc, Figure, Figures};
use anyhow::Result;
use std::fmt::Write;
use wbv_iso2631::assessment::Zones;
use wbv_iso2631::exposure::{format_hours, ACTION_A8, LIMIT_A8};
use wbv_iso2631::zones::{caution_zone_bounds_fourth, caution_zone_bounds_sqrt};

const W: f64 = 900.0;
const H: f64 = 520.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 30.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
/// Duration axis, h: 10 min to 24 h.
const T_RANGE: (f64, f64) = (10.0 / 60.0, 24.0);
/// Acceleration axis, m/s².
const A_RANGE: (f64, f64) = (0.1, 10.0);

fn x_of(h: f64) -> f64 {
    let (a, b) = (T_RANGE.0.log10(), T_RANGE.1.log10());
    LEFT + (h.log10() - a) / (b - a) * (W - LEFT - RIGHT)
}

fn y_of(v: f64) -> f64 {
    let (a, b) = (A_RANGE.0.log10(), A_RANGE.1.log10());
    let v = v.clamp(A_RANGE.0, A_RANGE.1);
    H - BOTTOM - (v.log10() - a) / (b - a) * (H - TOP - BOTTOM)
}

fn grid() -> Vec<f64> {
    (0..=120).map(|i| 10f64.powf(T_RANGE.0.log10() + i as f64 / 120.0 * (T_RANGE.1.log10() - T_RANGE.0.log10()))).collect()
}

fn polyline(points: &[(f64, f64)]) -> String {
    points.iter().map(|(h, v)| format!("{:.1},{:.1}", x_of(*h), y_of(*v))).collect::<Vec<_>>().join(" ")
}

fn band(f: fn(f64) -> (f64, f64)) -> String {
    let g = grid();
    let mut pts: Vec<(f64, f64)> = g.iter().map(|&h| (h, f(h).0)).collect();
    pts.extend(g.iter().rev().map(|&h| (h, f(h).1)));
    polyline(&pts)
}

/// The chart for `zones` at `hours_per_day` (None: the level is drawn as a line across the day).
pub fn caution_zone_chart(figures: &mut Figures, zones: &Zones, hours_per_day: Option<f64>) -> Result<String> {
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {W} {H}\" width=\"{W}\" height=\"{H}\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"13\">\
<rect x=\"0\" y=\"0\" width=\"{W}\" height=\"{H}\" fill=\"white\"/>"
    );
    let _ = write!(s, "<text x=\"{}\" y=\"24\" font-size=\"16\" text-anchor=\"middle\">ISO 2631-1 Annex B: health guidance caution zones</text>", W / 2.0);
    // the durations Annex B mainly rests on (4–8 h)
    let _ = write!(s, "<rect x=\"{:.1}\" y=\"{TOP}\" width=\"{:.1}\" height=\"{}\" fill=\"#f2f2f2\"/>", x_of(4.0), x_of(8.0) - x_of(4.0), H - TOP - BOTTOM);
    let _ = write!(s, "<polygon points=\"{}\" fill=\"#f0b400\" fill-opacity=\"0.30\" stroke=\"#c08a00\" stroke-dasharray=\"6 3\"/>", band(caution_zone_bounds_sqrt));
    let _ = write!(s, "<polygon points=\"{}\" fill=\"#e06000\" fill-opacity=\"0.18\" stroke=\"#a04000\" stroke-dasharray=\"2 3\"/>", band(caution_zone_bounds_fourth));
    // Directive values as curves: A(8) = const ⇔ a_w = A·√(8 h/T)
    for (value, label, colour) in [(ACTION_A8, "action value A(8) = 0.5 m/s²", "#2060c0"), (LIMIT_A8, "limit value A(8) = 1.15 m/s²", "#b00020")] {
        let pts: Vec<(f64, f64)> = grid().iter().map(|&h| (h, value * (8.0 / h).sqrt())).collect();
        let _ = write!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.6\"/>", polyline(&pts));
        let _ = write!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{colour}\">{}</text>", x_of(12.0), y_of(value * (8.0f64 / 12.0).sqrt()) - 6.0, esc(label));
    }
    // region names
    let _ = write!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#555\">below the zone: effects not clearly documented</text>", x_of(0.3), y_of(0.14));
    let _ = write!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#8a5a00\">caution zone</text>", x_of(0.5), y_of(1.45));
    let _ = write!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#8a2000\">above the zone: health risks likely</text>", x_of(0.5), y_of(6.5));
    let _ = write!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#777\" font-size=\"11\" text-anchor=\"middle\">4–8 h: the basis of Annex B</text>",
        (x_of(4.0) + x_of(8.0)) / 2.0,
        H - BOTTOM - 6.0
    );
    // axes, ticks in hours from minutes to 24 h
    let _ = write!(s, "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>", W - LEFT - RIGHT, H - TOP - BOTTOM);
    for (h, label) in [(10.0 / 60.0, "10 min"), (0.5, "30 min"), (1.0, "1 h"), (2.0, "2 h"), (4.0, "4 h"), (8.0, "8 h"), (16.0, "16 h"), (24.0, "24 h")] {
        let x = x_of(h);
        let _ = write!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#333\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{label}</text>",
            H - BOTTOM,
            H - BOTTOM + 6.0,
            H - BOTTOM + 22.0
        );
    }
    for v in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0] {
        let y = y_of(v);
        let _ = write!(
            s,
            "<line x1=\"{}\" y1=\"{y:.1}\" x2=\"{LEFT}\" y2=\"{y:.1}\" stroke=\"#333\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{v}</text>",
            LEFT - 6.0,
            LEFT - 10.0,
            y + 4.0
        );
    }
    let _ = write!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">daily exposure duration</text>", (LEFT + W - RIGHT) / 2.0, H - 12.0);
    let _ =
        write!(s, "<text transform=\"translate(22 {}) rotate(-90)\" text-anchor=\"middle\">weighted r.m.s. acceleration k·a_w (m/s²)</text>", (TOP + H - BOTTOM) / 2.0);
    // legend
    let _ = write!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#8a5a00\">shaded dashed: zone by eq. (B.1), a_w·T^½; shaded dotted: zone by eq. (B.2), a_w·T^¼</text>",
        LEFT + 8.0,
        TOP + 16.0
    );
    // this exposure
    let label = format!("{} axis: k·a_w = {:.2} m/s²", zones.axis, zones.level);
    match hours_per_day {
        Some(h) => {
            let (x, y) = (x_of(h.clamp(T_RANGE.0, T_RANGE.1)), y_of(zones.level));
            let _ = write!(
                s,
                "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"6\" fill=\"#111\"/><text x=\"{:.1}\" y=\"{:.1}\" font-weight=\"bold\">{} for {}</text>",
                x + 10.0,
                y - 8.0,
                esc(&label),
                esc(&format_hours(h))
            );
        }
        None => {
            let y = y_of(zones.level);
            let _ = write!(s, "<line x1=\"{LEFT}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#111\" stroke-width=\"2\"/><text x=\"{}\" y=\"{:.1}\" font-weight=\"bold\">{} (no daily duration given)</text>", W - RIGHT, LEFT + 8.0, y - 6.0, esc(&label));
        }
    }
    s.push_str("</svg>");
    figures.list.push(Figure { file_stem: "caution_zone".into(), svg: s.clone() });
    Ok(s)
}
