//! A schematic of a model drawn from its topology: masses as blocks stacked by their height in the
//! network, springs and dampers between their attachment points, road contacts at the bottom.
//! A full car's left and right corners are drawn in an oblique view (y shifts x), so all four
//! corners show.

use super::esc;
use std::fmt::Write;
use wbv::model::{LowerEnd, Model, Point};

const W: f64 = 900.0;
const LEVEL_H: f64 = 95.0;
const BLOCK_H: f64 = 30.0;
/// Oblique projection: lateral offset drawn as this much longitudinal offset.
const OBLIQUE: f64 = 0.45;

/// Where an item sits: longitudinal position (m, oblique) and level in the network.
struct Place {
    x: f64,
    level: usize,
    half_width: f64,
}

/// The schematic as an SVG document.
pub fn schematic_svg(model: &Model, link_symbols: &[String]) -> String {
    let nb = model.bodies.len();
    let nc = model.contacts.len();
    let level = super::views::levels(model);
    // Horizontal positions: contacts where they are; a body where its links put it.
    let cx: Vec<f64> = model.contacts.iter().enumerate().map(|(i, c)| c.x.unwrap_or(i as f64 * 1.0)).collect();
    let track_y = |j: usize| if model.contacts[j].track == wbv::model::Track::Right { -1.0 } else { 1.0 };
    let mut bx = vec![0.0f64; nb];
    let mut by = vec![0.0f64; nb];
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by_key(|&b| level[b]);
    let has_lateral = model.contacts.iter().any(|c| c.track == wbv::model::Track::Right);
    for &b in &order {
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
        for l in model.links.iter().filter(|l| l.upper == model.bodies[b].name) {
            let (px, py) = match model.lower_end(l) {
                Some(LowerEnd::Body(p)) => (bx[p] + l.lower_at.x, by[p] + l.lower_at.y),
                Some(LowerEnd::Contact(j)) => (cx[j], if has_lateral { 0.9 * track_y(j) } else { 0.0 }),
                None => continue,
            };
            sx += px - l.upper_at.x;
            sy += py - l.upper_at.y;
            n += 1.0;
        }
        if n > 0.0 {
            bx[b] = sx / n;
            by[b] = sy / n;
        }
    }
    let span_of = |b: usize| -> f64 {
        let body = &model.bodies[b];
        if body.pitch_inertia.is_none() && body.roll_inertia.is_none() {
            return 0.0;
        }
        let mut s: f64 = 0.0;
        for l in &model.links {
            let p: Option<Point> = if l.upper == body.name {
                Some(l.upper_at)
            } else if l.lower == body.name {
                Some(l.lower_at)
            } else {
                None
            };
            if let Some(p) = p {
                s = s.max((p.x + OBLIQUE * p.y).abs());
            }
        }
        s
    };
    let places: Vec<Place> = (0..nb).map(|b| Place { x: bx[b] + OBLIQUE * by[b], level: level[b], half_width: span_of(b) }).collect();
    let contact_x = |j: usize| cx[j] + if has_lateral { OBLIQUE * 0.9 * track_y(j) } else { 0.0 };
    let xs = places.iter().flat_map(|p| [p.x - p.half_width, p.x + p.half_width]).chain((0..nc).map(contact_x));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let (lo, hi) = if hi - lo < 0.5 { (lo - 0.5, hi + 0.5) } else { (lo, hi) };
    let top = level.iter().cloned().max().unwrap_or(1);
    let height = (top as f64 + 1.0) * LEVEL_H + 40.0;
    let sx = |x: f64| 90.0 + (x - lo) / (hi - lo) * (W - 180.0);
    let sy = |lvl: usize| height - 40.0 - lvl as f64 * LEVEL_H;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {W} {height}\" width=\"{W}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"11\">\n<title>Schematic of {}</title>\n",
        esc(&model.model.name)
    );
    // Blocks: wide enough for their labels (the label stays inside its box).
    let labels: Vec<String> = model
        .bodies
        .iter()
        .map(|body| {
            let mut label = format!("{} {} kg", body.name, body.mass);
            if body.pitch_inertia.is_some() || body.roll_inertia.is_some() {
                label.push_str(" (+pitch/roll)");
            }
            label
        })
        .collect();
    let halves: Vec<f64> = places.iter().zip(&labels).map(|(p, label)| block_half_width(p.half_width / (hi - lo) * (W - 180.0), label)).collect();
    // The printed equations' symbols (each link its own, no minus signs), as given.
    let symbols = link_symbols;
    // Links first, under the blocks. A link that skips a level (Wan & Schimmels' upper–lower
    // torso spring past the viscera) and would run behind a block in between is routed around
    // the side of those blocks.
    let mut detours = 0usize;
    for (li, l) in model.links.iter().enumerate() {
        let Some(u) = model.body_index(&l.upper) else { continue };
        let x1 = sx(places[u].x + l.upper_at.x + OBLIQUE * l.upper_at.y);
        let y1 = sy(places[u].level) + BLOCK_H / 2.0;
        let (x2, y2, lower_level) = match model.lower_end(l) {
            Some(LowerEnd::Body(p)) => (sx(places[p].x + l.lower_at.x + OBLIQUE * l.lower_at.y), sy(places[p].level) - BLOCK_H / 2.0, places[p].level),
            Some(LowerEnd::Contact(j)) => (sx(contact_x(j)), sy(0), 0),
            None => continue,
        };
        let damper = l.c > 0.0;
        let off = if damper { 9.0 } else { 0.0 };
        let (lo_x, hi_x) = (x1.min(x2) - off - 6.0, x1.max(x2) + off + 6.0);
        let blocking: Vec<usize> = (0..nb)
            .filter(|&b| b != u && places[b].level > lower_level && places[b].level < places[u].level)
            .filter(|&b| sx(places[b].x) - halves[b] < hi_x && sx(places[b].x) + halves[b] > lo_x)
            .collect();
        let label = &symbols[li];
        if blocking.is_empty() {
            spring(&mut s, x1 - off, y1, x2 - off, y2);
            if damper {
                dashpot(&mut s, x1 + off, y1, x2 + off, y2);
            }
            let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#555\">{}</text>", (x1 + x2) / 2.0 + 16.0, (y1 + y2) / 2.0 + 4.0, esc(label));
        } else {
            // Out to the right of the blocks in between, down, and back in.
            let edge = blocking.iter().map(|&b| sx(places[b].x) + halves[b]).fold(f64::NEG_INFINITY, f64::max);
            let xd = edge + 30.0 + 40.0 * detours as f64;
            detours += 1;
            let _ = writeln!(
                s,
                "<polyline class=\"detour\" points=\"{x1:.1},{y1:.1} {x1:.1},{:.1} {xd:.1},{:.1}\" fill=\"none\" stroke=\"#333\"/><polyline class=\"detour\" points=\"{xd:.1},{:.1} {x2:.1},{:.1} {x2:.1},{y2:.1}\" fill=\"none\" stroke=\"#333\"/>",
                y1 + 8.0,
                y1 + 8.0,
                y2 - 8.0,
                y2 - 8.0
            );
            spring(&mut s, xd - off, y1 + 8.0, xd - off, y2 - 8.0);
            if damper {
                dashpot(&mut s, xd + off, y1 + 8.0, xd + off, y2 - 8.0);
            }
            let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#555\">{}</text>", xd + off + 8.0, (y1 + y2) / 2.0 + 4.0, esc(label));
        }
    }
    for (b, p) in places.iter().enumerate() {
        let half = halves[b];
        let (x, y) = (sx(p.x), sy(p.level));
        let label = &labels[b];
        let _ = writeln!(
            s,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{BLOCK_H}\" rx=\"3\" fill=\"#dde7f3\" stroke=\"#335\"/><text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            x - half,
            y - BLOCK_H / 2.0,
            2.0 * half,
            y + 4.0,
            esc(label)
        );
    }
    for j in 0..nc {
        let (x, y) = (sx(contact_x(j)), sy(0));
        let _ = writeln!(s, "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#333\" stroke-width=\"2\"/>", x - 28.0, x + 28.0);
        for k in 0..6 {
            let hx = x - 25.0 + k as f64 * 10.0;
            let _ = writeln!(s, "<line x1=\"{hx:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#333\"/>", hx - 6.0, y + 7.0);
        }
        let c = &model.contacts[j];
        let _ = writeln!(s, "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">road: {} ({})</text>", y + 22.0, esc(&c.name), c.track);
    }
    s.push_str("</svg>\n");
    s
}

/// Width of one character of the 11 px sans-serif labels, px: a generous average (digits and
/// lower case are about 6 px, capitals and 'm' up to 9).
const CHAR_W: f64 = 6.6;

/// Half the width of a body's block, px: its extent along x (`span_px`, half of it) or, when
/// wider, its label with 8 px either side, and never less than 55 px.
fn block_half_width(span_px: f64, label: &str) -> f64 {
    let text = label.chars().count() as f64 * CHAR_W / 2.0 + 8.0;
    (span_px.max(45.0) + 10.0).max(text)
}

/// A zigzag spring from (x1, y1) down to (x2, y2).
fn spring(s: &mut String, x1: f64, y1: f64, x2: f64, y2: f64) {
    let n = 8;
    let mut pts = vec![(x1, y1)];
    let (dx, dy) = (x2 - x1, y2 - y1);
    let len = (dx * dx + dy * dy).sqrt().max(1.0);
    let (nx, ny) = (-dy / len * 6.0, dx / len * 6.0);
    for i in 1..n {
        let t = 0.15 + 0.7 * i as f64 / n as f64;
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        pts.push((x1 + dx * t + sign * nx, y1 + dy * t + sign * ny));
    }
    pts.push((x2, y2));
    let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"1.5\"/>", p.join(" "));
}

/// A dashpot (damper) from (x1, y1) down to (x2, y2).
fn dashpot(s: &mut String, x1: f64, y1: f64, x2: f64, y2: f64) {
    let (xm, ym) = ((x1 + x2) / 2.0, (y1 + y2) / 2.0);
    let _ = writeln!(
        s,
        "<g stroke=\"#a8321f\" stroke-width=\"1.5\" fill=\"none\"><line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{xm:.1}\" y2=\"{:.1}\"/><line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/>\
         <polyline points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\"/><line x1=\"{xm:.1}\" y1=\"{:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\"/></g>",
        ym + 2.0,
        xm - 4.0,
        ym + 2.0,
        xm + 4.0,
        ym + 2.0,
        xm - 6.0,
        ym - 8.0,
        xm - 6.0,
        ym + 8.0,
        xm + 6.0,
        ym + 8.0,
        xm + 6.0,
        ym - 8.0,
        ym + 8.0
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rects(svg: &str) -> Vec<(f64, f64, f64, f64)> {
        svg.lines()
            .filter(|l| l.starts_with("<rect"))
            .map(|l| {
                let attr = |name: &str| -> f64 {
                    let at = l.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
                    l[at..].split('"').next().unwrap().parse().unwrap()
                };
                (attr("x"), attr("y"), attr("width"), attr("height"))
            })
            .collect()
    }

    /// Wan & Schimmels' upper–lower torso link skips the viscera: drawn around it, not behind.
    #[test]
    fn a_link_that_skips_a_body_is_drawn_around_the_block_between() {
        let m = wbv::presets::load("saravanan-half-car", &[]).unwrap();
        let svg = schematic_svg(&m, &symbols_of(&m));
        assert_eq!(svg.matches("<polyline class=\"detour\"").count(), 2, "one link detoured, two leads");
        // Every spring's label is drawn: one per link, the half car's k_u among them.
        for l in &m.links {
            let sym = l.k_symbol.clone().unwrap_or_else(|| l.name());
            assert!(svg.contains(&format!(">{sym}</text>")), "label {sym} missing");
        }
        // The detoured spring's vertical run is right of the viscera's block.
        let viscera = m.body_index("viscera").unwrap();
        let (x, _, w, _) = rects(&svg)[viscera];
        let detour = svg.lines().find(|l| l.starts_with("<polyline class=\"detour\"")).unwrap();
        let pts: Vec<f64> = detour.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split([' ', ',']).map(|t| t.parse().unwrap()).collect();
        assert!(pts[4] > x + w, "detour at x = {} px, viscera block ends at {} px", pts[4], x + w);
    }

    /// Every block's label fits inside its block (at the generous character width).
    #[test]
    fn labels_fit_inside_their_blocks() {
        for p in ["saravanan-half-car", "saravanan-full-car", "full-car-boileau-rakheja", "quarter-car"] {
            let m = wbv::presets::load(p, &[]).unwrap();
            let svg = schematic_svg(&m, &symbols_of(&m));
            for (b, (_, _, w, _)) in rects(&svg).iter().enumerate() {
                let body = &m.bodies[b];
                let mut label = format!("{} {} kg", body.name, body.mass);
                if body.pitch_inertia.is_some() || body.roll_inertia.is_some() {
                    label.push_str(" (+pitch/roll)");
                }
                assert!(label.chars().count() as f64 * CHAR_W + 16.0 <= w + 1e-9, "{p}: '{label}' wider than its block ({w} px)");
            }
        }
    }

    /// Link labels are the printed equations' symbols: two springs both called k_s in their parts
    /// are told apart.
    #[test]
    fn link_labels_are_the_equations_own_symbols() {
        let m = wbv::model::parts::resolve("saravanan-half-car", &[], &wbv::model::Swaps { vehicle: Some("quarter-car".into()), ..Default::default() }).unwrap();
        let svg = schematic_svg(&m, &symbols_of(&m));
        assert!(svg.contains(">k_{s,body_wheel}</text>") && svg.contains(">k_{s,seat_body}</text>"), "{svg}");
        assert!(!svg.contains(">k_s</text>"));
    }

    fn symbols_of(m: &Model) -> Vec<String> {
        wbv::equations::link_symbols(m, &wbv::LinearSystem::assemble(m).unwrap())
    }
}
