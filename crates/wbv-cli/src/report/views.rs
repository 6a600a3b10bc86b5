//! Side and rear views of a model drawn to scale: each body at its centre of gravity as the
//! model's attachment points put it, the road contacts on the ground, the wheelbase, the tracks
//! and the seat point dimensioned. The topological [`super::schematic`] shows the network; these
//! show where things are.
//!
//! A view is computed as a [`Layout`] (pixel boxes, marks and lines), which the tests check, and
//! then rendered to SVG, so what is tested is what is drawn.

use super::esc;
use std::fmt::Write;
use wbv::model::{Direction, LowerEnd, Model, Point, Track};

/// Width the views aim at, px (they grow when labels need more).
const W: f64 = 900.0;
/// Horizontal margin, px: room for a contact's or the seat point's label at the edge.
const MX: f64 = 90.0;
/// Most pixels per metre: a quarter car is not drawn a metre wide per tyre.
const MAX_SCALE: f64 = 300.0;
/// Room for the drawing above the ground, px: a tall occupant stack shrinks the scale instead.
const MAX_DRAW_H: f64 = 640.0;
/// Height of a body's box, px.
const BOX_H: f64 = 26.0;
/// Narrowest box, px.
const MIN_BOX_W: f64 = 60.0;
/// Length of the symbol drawn for a link of no length in the view (a tyre at its contact
/// patch), px.
const SPRING_PX: f64 = 20.0;
/// Height a body is drawn above the one below it when the model gives no height difference, m.
const STACK: f64 = 0.3;
/// Height of a body with nothing below it, m.
const ALONE: f64 = 0.5;
/// A height difference smaller than this is taken as none given, m.
const REAL_HEIGHT: f64 = 0.05;
/// Label font size, px, and the generous width of one of its characters (as the schematic's).
const FONT: f64 = 11.0;
const CHAR_W: f64 = 6.6;

/// Which way the vehicle is looked at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// From the right: x (forward) to the right, z up.
    Side,
    /// From behind: the vehicle's left (+y) on the viewer's left, z up.
    Rear,
}

impl View {
    /// The horizontal coordinate of a point in this view, m: x, or −y from behind (so +y lands on
    /// the left of the picture).
    fn h(self, x: f64, y: f64) -> f64 {
        match self {
            View::Side => x,
            View::Rear => -y,
        }
    }

    /// The axis drawn horizontally.
    fn across(self) -> Direction {
        match self {
            View::Side => Direction::X,
            View::Rear => Direction::Y,
        }
    }
}

/// Where the model puts each body and contact, m, in vehicle axes (ISO 8855), ground at z = 0.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Each body's centre of gravity (x, y, z).
    pub bodies: Vec<[f64; 3]>,
    /// Whether the body's height comes from the model (else it is stacked on the body below).
    pub height_given: Vec<bool>,
    /// Each contact's (x, y) on the ground.
    pub contacts: Vec<[f64; 2]>,
}

/// Levels in the network, as the schematic counts them: contacts 0, a body one above the highest
/// thing it rests on (capped, so a loop of links cannot run away).
pub(super) fn levels(model: &Model) -> Vec<usize> {
    let nb = model.bodies.len();
    let mut level = vec![1usize; nb];
    for _ in 0..nb + 1 {
        for l in &model.links {
            let Some(u) = model.body_index(&l.upper) else { continue };
            let below = match model.lower_end(l) {
                Some(LowerEnd::Body(b)) => level[b],
                _ => 0,
            };
            level[u] = level[u].max(below + 1).min(nb + 1);
        }
    }
    level
}

/// The bodies' and contacts' positions. Along x and y a body sits where its links' attachment
/// points put it: every link says upper CG + upper_at = lower CG + lower_at (or the contact), and
/// the positions are relaxed until they agree (exactly, for a model whose points are
/// consistent; on average otherwise). Contacts given an x are held there; y, which no contact
/// gives, is centred on the contacts' mean (a symmetric vehicle's centre line).
pub fn geometry(model: &Model) -> Geometry {
    let nb = model.bodies.len();
    let nc = model.contacts.len();
    let mut pos = vec![[0.0f64; 2]; nb];
    let mut cpos: Vec<[f64; 2]> = model.contacts.iter().map(|c| [c.x.unwrap_or(0.0), 0.0]).collect();
    let x_fixed: Vec<bool> = model.contacts.iter().map(|c| c.x.is_some()).collect();
    let ends: Vec<(usize, Option<LowerEnd>)> = model.links.iter().map(|l| (model.body_index(&l.upper).unwrap_or(usize::MAX), model.lower_end(l))).collect();
    // Gauss–Seidel on the link equations; a few hundred sweeps settle any preset-sized network.
    for _ in 0..400 {
        for b in 0..nb {
            let mut sum = [0.0, 0.0];
            let mut n = 0.0;
            for (l, &(u, lower)) in model.links.iter().zip(&ends) {
                let implied = match lower {
                    _ if u == b => match lower {
                        Some(LowerEnd::Body(p)) => [pos[p][0] + l.lower_at.x - l.upper_at.x, pos[p][1] + l.lower_at.y - l.upper_at.y],
                        Some(LowerEnd::Contact(j)) => [cpos[j][0] - l.upper_at.x, cpos[j][1] - l.upper_at.y],
                        None => continue,
                    },
                    Some(LowerEnd::Body(p)) if p == b && u < nb => [pos[u][0] + l.upper_at.x - l.lower_at.x, pos[u][1] + l.upper_at.y - l.lower_at.y],
                    _ => continue,
                };
                sum[0] += implied[0];
                sum[1] += implied[1];
                n += 1.0;
            }
            if n > 0.0 {
                pos[b] = [sum[0] / n, sum[1] / n];
            }
        }
        for j in 0..nc {
            let mut sum = [0.0, 0.0];
            let mut n = 0.0;
            for (l, &(u, lower)) in model.links.iter().zip(&ends) {
                if lower == Some(LowerEnd::Contact(j)) && u < nb {
                    sum[0] += pos[u][0] + l.upper_at.x;
                    sum[1] += pos[u][1] + l.upper_at.y;
                    n += 1.0;
                }
            }
            if n > 0.0 {
                if !x_fixed[j] {
                    cpos[j][0] = sum[0] / n;
                }
                cpos[j][1] = sum[1] / n;
            }
        }
        // The free directions have no anchor: pin them to the contacts' mean (or the bodies').
        let centre = |axis: usize| -> f64 {
            let cs: Vec<f64> = cpos.iter().map(|c| c[axis]).collect();
            if !cs.is_empty() {
                cs.iter().sum::<f64>() / cs.len() as f64
            } else if nb > 0 {
                pos.iter().map(|p| p[axis]).sum::<f64>() / nb as f64
            } else {
                0.0
            }
        };
        let shifts = [if x_fixed.iter().any(|&f| f) { 0.0 } else { centre(0) }, centre(1)];
        for p in pos.iter_mut().chain(cpos.iter_mut()) {
            p[0] -= shifts[0];
            p[1] -= shifts[1];
        }
    }
    // Heights, from the ground up.
    let level = levels(model);
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by_key(|&b| level[b]);
    let mut z = vec![ALONE; nb];
    let mut given = vec![false; nb];
    for &b in &order {
        let name = &model.bodies[b].name;
        let mine = || model.links.iter().filter(move |l| &l.upper == name);
        // Standing on the road through a point below it: the contact is on the ground.
        let on_road = mine()
            .filter(|l| matches!(model.lower_end(l), Some(LowerEnd::Contact(_))) && l.upper_at.z < 0.0)
            .map(|l| -l.upper_at.z)
            .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))));
        if let Some(h) = on_road {
            z[b] = h;
            given[b] = true;
            continue;
        }
        let below: Vec<(usize, f64)> = mine()
            .filter_map(|l| match model.lower_end(l) {
                Some(LowerEnd::Body(p)) => Some((p, l.lower_at.z - l.upper_at.z)),
                _ => None,
            })
            .collect();
        let real = below.iter().filter(|(_, d)| *d > REAL_HEIGHT).map(|&(p, d)| z[p] + d).fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))));
        if let Some(h) = real {
            z[b] = h;
            given[b] = true;
        } else if let Some(top) = below.iter().map(|&(p, _)| z[p]).reduce(f64::max) {
            z[b] = top + STACK;
        } else if mine().any(|l| matches!(model.lower_end(l), Some(LowerEnd::Contact(_)))) {
            // On the road at a height the model does not give: stacked above the ground.
            z[b] = STACK;
        }
    }
    let bodies = (0..nb).map(|b| [pos[b][0], pos[b][1], z[b]]).collect();
    Geometry { bodies, height_given: given, contacts: cpos }
}

/// The seat point: the body it is on and the point on it (from its CG), when the model has one:
/// the explicit `model.seat_point`, else the seat link's lower attachment point.
fn seat_point(model: &Model) -> Option<(usize, Point)> {
    if let Some(sp) = &model.model.seat_point {
        return model.body_index(&sp.body).map(|b| (b, Point { x: sp.x, y: sp.y, z: sp.z }));
    }
    let seat = model.seat_body()?;
    let mut links: Vec<_> = model.links.iter().filter(|l| l.upper == seat).collect();
    // The vertical link is the seat's mount; a lateral or fore-aft one only if there is no other.
    links.sort_by_key(|l| l.axis != Direction::Z);
    links.iter().find_map(|l| match model.lower_end(l) {
        Some(LowerEnd::Body(p)) => Some((p, l.lower_at)),
        _ => None,
    })
}

/// A body's box, px, with its label inside.
#[derive(Debug, Clone)]
pub struct BoxMark {
    /// Index of the body.
    pub body: usize,
    /// Left, top, width and height, px.
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    /// "name mass kg", centred at (`label_x`, `label_y`: its baseline), px.
    pub label: String,
    pub label_x: f64,
    pub label_y: f64,
    /// Distance from the viewer, m (y from the right, x from behind): nearer boxes hide farther
    /// ones, as a front wheel stands behind the rear one seen from behind.
    pub depth: f64,
}

impl BoxMark {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x - 1e-9 && x <= self.x + self.w + 1e-9 && y >= self.y - 1e-9 && y <= self.y + self.h + 1e-9
    }
}

/// A road contact's mark on the ground, px (contacts that fall on one another in the view
/// drawn once, their names joined).
#[derive(Debug, Clone)]
pub struct ContactMark {
    /// The contacts drawn here.
    pub contacts: Vec<usize>,
    pub x: f64,
    pub y: f64,
    pub label: String,
    /// Label rows below the first: neighbours whose labels would overlap are staggered.
    pub label_row: usize,
}

/// How a link is drawn, px.
#[derive(Debug, Clone)]
pub enum LinkMark {
    /// A zigzag from `a` to `b`; `leads` are plain lines to and from it (a detour round a box in
    /// the way, or the drop from a horizontal link to its lower point).
    Spring { axis: Direction, a: (f64, f64), b: (f64, f64), leads: Vec<Vec<(f64, f64)>> },
    /// A link acting out of the picture's plane: ⊙ at its point.
    Dot { axis: Direction, at: (f64, f64) },
}

/// A dimension line, px, with its label.
#[derive(Debug, Clone)]
pub struct Dim {
    pub x1: f64,
    pub x2: f64,
    pub y: f64,
    pub label: String,
}

/// A view laid out, px: everything the SVG draws, in the order it draws it.
#[derive(Debug, Clone)]
pub struct Layout {
    pub view: View,
    pub width: f64,
    pub height: f64,
    /// px per m, the same horizontally and vertically.
    pub scale: f64,
    /// Screen x of h = 0 and screen y of the ground, px.
    pub origin_x: f64,
    pub ground_y: f64,
    /// Dashed lines from a body's box to an attachment point of it outside the box (a tyre's
    /// contact patch below the chassis).
    pub arms: Vec<[(f64, f64); 2]>,
    pub boxes: Vec<BoxMark>,
    pub links: Vec<LinkMark>,
    pub contacts: Vec<ContactMark>,
    /// The seat point (px) and its label.
    pub seat_point: Option<((f64, f64), String)>,
    pub dims: Vec<Dim>,
    pub title: String,
}

impl Layout {
    /// The screen position of a point at horizontal coordinate `h` (x, or −y from behind) and
    /// height `z` above the ground, m.
    pub fn px(&self, h: f64, z: f64) -> (f64, f64) {
        (self.origin_x + h * self.scale, self.ground_y - z * self.scale)
    }
}

fn text_w(s: &str) -> f64 {
    s.chars().count() as f64 * CHAR_W
}

/// Lays out one view of `model`.
pub fn layout(model: &Model, view: View) -> Layout {
    let g = geometry(model);
    let nb = model.bodies.len();
    let seat = seat_point(model);
    let hb = |b: usize| view.h(g.bodies[b][0], g.bodies[b][1]);
    let hp = |p: &Point| view.h(p.x, p.y);
    // Each body's attachment points (with its CG), for its extent and its arms.
    let points = |b: usize| -> Vec<Point> {
        let name = &model.bodies[b].name;
        let mut v = vec![Point::default()];
        for l in &model.links {
            if &l.upper == name {
                v.push(l.upper_at);
            }
            if &l.lower == name {
                v.push(l.lower_at);
            }
        }
        if let Some((sb, p)) = seat {
            if sb == b {
                v.push(p);
            }
        }
        v
    };
    // A body that turns in this view's plane is as wide as its points; others a small box.
    let turns = |b: usize| match view {
        View::Side => model.bodies[b].pitch_inertia.is_some(),
        View::Rear => model.bodies[b].roll_inertia.is_some(),
    };
    let extent = |b: usize| -> (f64, f64) {
        if !turns(b) {
            return (0.0, 0.0);
        }
        points(b).iter().map(hp).fold((0.0f64, 0.0f64), |(lo, hi), h| (lo.min(h), hi.max(h)))
    };
    // Scale: the horizontal extent (at least a metre, so a quarter car's single contact has room)
    // across the width, the heights within MAX_DRAW_H.
    let mut hs: Vec<f64> = g.contacts.iter().map(|c| view.h(c[0], c[1])).collect();
    for b in 0..nb {
        let (lo, hi) = extent(b);
        hs.extend([hb(b) + lo, hb(b) + hi]);
        hs.extend(points(b).iter().map(|p| hb(b) + hp(p)));
    }
    let (mut hlo, mut hhi) = hs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| (a.min(h), b.max(h)));
    if !hlo.is_finite() || !hhi.is_finite() {
        (hlo, hhi) = (0.0, 0.0);
    }
    if hhi - hlo < 1.0 {
        let mid = (hlo + hhi) / 2.0;
        (hlo, hhi) = (mid - 0.5, mid + 0.5);
    }
    let ztop = g.bodies.iter().map(|p| p[2]).fold(0.5f64, f64::max) + 0.15;
    let scale = ((W - 2.0 * MX) / (hhi - hlo)).min(MAX_SCALE).min(MAX_DRAW_H / ztop);
    // Pixels relative to h = 0 and the ground; shifted into the picture at the end.
    let rel = |h: f64, z: f64| (h * scale, -z * scale);
    // A body whose own centre is the top of a link of no length (the seat on its seat point) is
    // drawn resting on a short spring above that point, so neither hides the other; the bodies
    // stacked on it move up with it.
    let level = levels(model);
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by_key(|&b| level[b]);
    let mut lift = vec![0.0f64; nb];
    for &b in &order {
        let name = &model.bodies[b].name;
        let mut up: f64 = 0.0;
        for l in model.links.iter().filter(|l| &l.upper == name && l.axis == Direction::Z) {
            if let Some(LowerEnd::Body(p)) = model.lower_end(l) {
                up = up.max(lift[p]);
                let at_point = (g.bodies[p][2] + l.lower_at.z - g.bodies[b][2]).abs() < REAL_HEIGHT && l.upper_at.z == 0.0;
                if at_point && (hb(p) + hp(&l.lower_at) - hb(b)).abs() * scale < MIN_BOX_W / 2.0 {
                    up = up.max(lift[p] + SPRING_PX + BOX_H / 2.0);
                }
            }
        }
        lift[b] = up;
    }
    // The drawn centre of a body and of a point on it.
    let centre = |b: usize| {
        let (x, y) = rel(hb(b), g.bodies[b][2]);
        (x, y - lift[b])
    };
    let at = |b: usize, p: &Point| {
        let (x, y) = centre(b);
        (x + hp(p) * scale, y - p.z * scale)
    };
    let mut boxes: Vec<BoxMark> = (0..nb)
        .map(|b| {
            let body = &model.bodies[b];
            let label = format!("{} {} kg", body.name, body.mass);
            let (cx, cy) = centre(b);
            let (lo, hi) = extent(b);
            let depth = match view {
                View::Side => g.bodies[b][1],
                View::Rear => g.bodies[b][0],
            };
            let (mut x0, mut x1) = (cx + lo * scale, cx + hi * scale);
            // Widen about the middle until the label fits with 8 px either side.
            let need = (text_w(&label) + 16.0).max(MIN_BOX_W);
            if x1 - x0 < need {
                let mid = (x0 + x1) / 2.0;
                (x0, x1) = (mid - need / 2.0, mid + need / 2.0);
            }
            BoxMark { body: b, x: x0, y: cy - BOX_H / 2.0, w: x1 - x0, h: BOX_H, label, label_x: (x0 + x1) / 2.0, label_y: cy + 4.0, depth }
        })
        .collect();
    // Contacts on the ground; those on one another in this view drawn once.
    let mut contacts: Vec<ContactMark> = Vec::new();
    for (j, c) in g.contacts.iter().enumerate() {
        let (x, y) = rel(view.h(c[0], c[1]), 0.0);
        let name = &model.contacts[j].name;
        match contacts.iter_mut().find(|m| (m.x - x).abs() < 0.5) {
            Some(m) => {
                m.contacts.push(j);
                m.label = format!("{} / {name}", m.label);
            }
            None => contacts.push(ContactMark { contacts: vec![j], x, y, label: name.clone(), label_row: 0 }),
        }
    }
    contacts.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut right_edge = [f64::NEG_INFINITY; 3];
    for c in &mut contacts {
        let half = text_w(&c.label) / 2.0 + 4.0;
        let row = right_edge.iter().position(|&e| e < c.x - half).unwrap_or(0);
        right_edge[row] = c.x + half;
        c.label_row = row;
    }
    let label_rows = contacts.iter().map(|c| c.label_row).max().unwrap_or(0);
    let contact_at = |j: usize| rel(view.h(g.contacts[j][0], g.contacts[j][1]), 0.0);
    // Links.
    let mut arms: Vec<[(f64, f64); 2]> = Vec::new();
    let mut links: Vec<LinkMark> = Vec::new();
    let mut detours = 0usize;
    let arm = |arms: &mut Vec<[(f64, f64); 2]>, bx: &BoxMark, b: usize, p: &Point, pt: (f64, f64)| {
        // Only an offset point, outside its box, needs the line showing whose point it is.
        if (hp(p) == 0.0 && p.z == 0.0) || bx.contains(pt) {
            let _ = b;
            return;
        }
        let x = pt.0.clamp(bx.x, bx.x + bx.w);
        let y = if pt.1 > bx.y + bx.h {
            bx.y + bx.h
        } else if pt.1 < bx.y {
            bx.y
        } else {
            pt.1
        };
        let seg = [(x, y), pt];
        if !arms.contains(&seg) {
            arms.push(seg);
        }
    };
    for l in &model.links {
        let Some(u) = model.body_index(&l.upper) else { continue };
        let pu = at(u, &l.upper_at);
        arm(&mut arms, &boxes[u], u, &l.upper_at, pu);
        let (pl, lower_box) = match model.lower_end(l) {
            Some(LowerEnd::Body(p)) => {
                let pt = at(p, &l.lower_at);
                arm(&mut arms, &boxes[p], p, &l.lower_at, pt);
                (pt, Some(p))
            }
            Some(LowerEnd::Contact(j)) => (contact_at(j), None),
            None => continue,
        };
        let mark = if l.axis == Direction::Z {
            // From the upper box's bottom (or the point) down to the lower box's top (or the point).
            let a = if boxes[u].contains(pu) { (pu.0, boxes[u].y + boxes[u].h) } else { pu };
            let b = match lower_box {
                Some(p) if boxes[p].contains(pl) => (pl.0, boxes[p].y),
                _ => pl,
            };
            if b.1 - a.1 < SPRING_PX {
                // No length to draw (a tyre at its contact patch): a short spring standing on the
                // lower point.
                LinkMark::Spring { axis: l.axis, a: (b.0, b.1 - SPRING_PX), b, leads: vec![] }
            } else {
                let (lo_x, hi_x) = (a.0.min(b.0) - 6.0, a.0.max(b.0) + 6.0);
                let blocking: Vec<&BoxMark> =
                    boxes.iter().filter(|m| m.body != u && Some(m.body) != lower_box && m.y > a.1 && m.y + m.h < b.1 && m.x < hi_x && m.x + m.w > lo_x).collect();
                if blocking.is_empty() {
                    LinkMark::Spring { axis: l.axis, a, b, leads: vec![] }
                } else {
                    // Round the right of the boxes in between, not behind them.
                    let xd = blocking.iter().map(|m| m.x + m.w).fold(f64::NEG_INFINITY, f64::max) + 14.0 + 12.0 * detours as f64;
                    detours += 1;
                    let (ya, yb) = (a.1 + 6.0, b.1 - 6.0);
                    LinkMark::Spring { axis: l.axis, a: (xd, ya), b: (xd, yb), leads: vec![vec![a, (a.0, ya), (xd, ya)], vec![(xd, yb), (b.0, yb), b]] }
                }
            }
        } else if l.axis == view.across() {
            // Horizontal at the upper point's height; a point inside a box is drawn on its top.
            let lift_out = |pt: (f64, f64)| boxes.iter().find(|m| m.contains(pt)).map(|m| m.y - 6.0);
            let y = lift_out(pu).or(lift_out(pl)).unwrap_or(pu.1);
            let (a, b) = ((pu.0, y), (pl.0, y));
            let mut leads = vec![];
            if (b.1 - pl.1).abs() > 0.5 && lower_box.is_none_or(|p| !boxes[p].contains(pl)) {
                leads.push(vec![b, pl]);
            }
            if (b.0 - a.0).abs() < SPRING_PX {
                let dir = if a.0 > b.0 { 1.0 } else { -1.0 };
                LinkMark::Spring { axis: l.axis, a: (b.0 + dir * SPRING_PX, y), b, leads }
            } else {
                LinkMark::Spring { axis: l.axis, a, b, leads }
            }
        } else {
            // Out of the plane: a dot at the point, on top of a box it would fall in.
            let at = match boxes.iter().find(|m| m.contains(pu)) {
                Some(m) => (pu.0, m.y),
                None => pu,
            };
            LinkMark::Dot { axis: l.axis, at }
        };
        links.push(mark);
    }
    let seat_mark = seat.map(|(b, p)| {
        // The relaxed centre line may be a hair off zero: no "-0.00" in the label.
        let clean = |v: f64| if v.abs() < 5e-4 { 0.0 } else { v };
        let (sx, sy, sz) = (clean(g.bodies[b][0] + p.x), clean(g.bodies[b][1] + p.y), clean(g.bodies[b][2] + p.z));
        let mut pt = rel(view.h(sx, sy), sz);
        // A seat point at a body's centre (a model giving no seat height) would hide that body's
        // label: it is marked on the box's top edge instead, its label keeping the true numbers.
        if let Some(m) = boxes.iter().find(|m| m.contains(pt)) {
            pt.1 = m.y;
        }
        let label = match view {
            View::Side => format!("seat point ({sx:.2}, {sz:.2}) m"),
            View::Rear => format!("seat point ({sy:.2}, {sz:.2}) m"),
        };
        (pt, label)
    });
    // Dimensions under the ground: the wheelbase from the side, each axle's track from behind.
    let mut dims = Vec::new();
    let row = |i: usize| 44.0 + 14.0 * label_rows as f64 + 18.0 * i as f64;
    match view {
        View::Side => {
            let xs = g.contacts.iter().map(|c| c[0]);
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            if hi - lo > 1e-6 {
                dims.push(Dim { x1: lo * scale, x2: hi * scale, y: row(0), label: format!("wheelbase {:.3} m", hi - lo) });
            }
        }
        View::Rear => {
            let mut done: Vec<f64> = Vec::new();
            for (j, c) in g.contacts.iter().enumerate() {
                if model.contacts[j].track != Track::Left || done.iter().any(|x| (x - c[0]).abs() < 1e-6) {
                    continue;
                }
                let right = g.contacts.iter().zip(&model.contacts).find(|(r, rc)| rc.track == Track::Right && (r[0] - c[0]).abs() < 1e-6);
                if let Some((r, _)) = right {
                    done.push(c[0]);
                    let (a, b) = (view.h(c[0], c[1]) * scale, view.h(r[0], r[1]) * scale);
                    dims.push(Dim { x1: a.min(b), x2: a.max(b), y: row(dims.len()), label: format!("track {:.3} m", (c[1] - r[1]).abs()) });
                }
            }
        }
    }
    // Into the picture: everything right of the margin, the width grown for what overflows.
    let mut xs: Vec<(f64, f64)> = boxes.iter().map(|m| (m.x, m.x + m.w)).collect();
    xs.extend(contacts.iter().map(|c| (c.x - text_w(&c.label) / 2.0, c.x + text_w(&c.label) / 2.0)));
    xs.extend(seat_mark.iter().map(|(p, label)| (p.0, p.0 + 12.0 + text_w(label))));
    xs.extend(links.iter().filter_map(|m| match m {
        LinkMark::Spring { a, b, .. } => Some((a.0.min(b.0), a.0.max(b.0) + 10.0)),
        LinkMark::Dot { .. } => None,
    }));
    xs.push((hlo * scale, hhi * scale));
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(l, h)| (a.min(l), b.max(h)));
    let origin_x = (MX - hlo * scale).max(12.0 - lo);
    let width = (origin_x + hi + 12.0).max(W);
    let top = boxes.iter().map(|m| m.y).fold(-0.5 * scale, f64::min);
    let ground_y = 48.0 - top;
    let height = ground_y + row(dims.len()) + 30.0;
    let mv = |p: &mut (f64, f64)| {
        p.0 += origin_x;
        p.1 += ground_y;
    };
    for m in &mut boxes {
        m.x += origin_x;
        m.label_x += origin_x;
        m.y += ground_y;
        m.label_y += ground_y;
    }
    for c in &mut contacts {
        c.x += origin_x;
        c.y += ground_y;
    }
    for a in &mut arms {
        a.iter_mut().for_each(mv);
    }
    for m in &mut links {
        match m {
            LinkMark::Spring { a, b, leads, .. } => {
                mv(a);
                mv(b);
                leads.iter_mut().flatten().for_each(mv);
            }
            LinkMark::Dot { at, .. } => mv(at),
        }
    }
    let seat_point = seat_mark.map(|(mut p, l)| {
        mv(&mut p);
        (p, l)
    });
    for d in &mut dims {
        d.x1 += origin_x;
        d.x2 += origin_x;
        d.y += ground_y;
    }
    let what = match view {
        View::Side => "Side view",
        View::Rear => "Rear view",
    };
    Layout { view, width, height, scale, origin_x, ground_y, arms, boxes, links, contacts, seat_point, dims, title: format!("{what} of {}", model.model.name) }
}

fn colour(axis: Direction) -> &'static str {
    match axis {
        Direction::X => "#2e8b3e",
        Direction::Y => "#c06a10",
        Direction::Z => "#1f5fa8",
    }
}

/// A zigzag from a to b.
fn zigzag(s: &mut String, a: (f64, f64), b: (f64, f64), stroke: &str) {
    let n = 8;
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt().max(1.0);
    let (nx, ny) = (-dy / len * 5.0, dx / len * 5.0);
    let mut pts = vec![a];
    for i in 1..n {
        let t = 0.1 + 0.8 * i as f64 / n as f64;
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        pts.push((a.0 + dx * t + sign * nx, a.1 + dy * t + sign * ny));
    }
    pts.push(b);
    let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(s, "<polyline class=\"link\" points=\"{}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"1.5\"/>", p.join(" "));
}

fn dot(s: &mut String, (x, y): (f64, f64), stroke: &str) {
    let _ = writeln!(s, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4.5\" fill=\"#fff\" stroke=\"{stroke}\" stroke-width=\"1.5\"/><circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"1.3\" fill=\"{stroke}\"/>");
}

fn diamond(s: &mut String, (x, y): (f64, f64)) {
    let _ = writeln!(
        s,
        "<path class=\"seat-point\" d=\"M{:.1},{y:.1} L{x:.1},{:.1} L{:.1},{y:.1} L{x:.1},{:.1} Z\" fill=\"#c0392b\" stroke=\"#fff\"/>",
        x - 6.0,
        y - 6.0,
        x + 6.0,
        y + 6.0
    );
}

/// Renders a laid-out view.
pub fn render(l: &Layout) -> String {
    let (w, h) = (l.width, l.height);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" font-family=\"sans-serif\" font-size=\"{FONT}\">\n<title>{}</title>",
        esc(&l.title)
    );
    // Legend along the top.
    let (across, out) = match l.view {
        View::Side => (Direction::X, Direction::Y),
        View::Rear => (Direction::Y, Direction::X),
    };
    let mut x = 12.0;
    for (axis, text) in [(Direction::Z, "link along z (vertical)"), (across, &*format!("link along {} (horizontal)", across.letter()))] {
        zigzag(&mut s, (x, 18.0), (x + 28.0, 18.0), colour(axis));
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"22\">{}</text>", x + 34.0, esc(text));
        x += 40.0 + text_w(text);
    }
    dot(&mut s, (x + 5.0, 18.0), colour(out));
    let text = format!("link along {} (out of the picture)", out.letter());
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"22\">{}</text>", x + 16.0, esc(&text));
    x += 28.0 + text_w(&text);
    diamond(&mut s, (x + 6.0, 18.0));
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"22\">seat point</text>", x + 16.0);
    // Which view this is, under the legend at the right (the two share one figure).
    let heading = match l.view {
        View::Side => "side view, from the right: forward is to the right",
        View::Rear => "rear view, from behind: the vehicle's left is on the left",
    };
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"42\" text-anchor=\"end\" font-weight=\"bold\">{}</text>", w - 12.0, esc(heading));
    // Ground.
    let g = l.px(0.0, 0.0).1;
    let _ = writeln!(s, "<line x1=\"8\" y1=\"{g:.1}\" x2=\"{:.1}\" y2=\"{g:.1}\" stroke=\"#888\"/>", w - 8.0);
    for a in &l.arms {
        let _ = writeln!(
            s,
            "<line class=\"arm\" x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>",
            a[0].0, a[0].1, a[1].0, a[1].1
        );
    }
    let mut order: Vec<&BoxMark> = l.boxes.iter().collect();
    order.sort_by(|a, b| b.depth.total_cmp(&a.depth));
    for m in order {
        let _ = writeln!(
            s,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" rx=\"3\" fill=\"#dde7f3\" stroke=\"#335\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            m.x,
            m.y,
            m.w,
            m.h,
            m.label_x,
            m.label_y,
            esc(&m.label)
        );
    }
    for m in &l.links {
        match m {
            LinkMark::Spring { axis, a, b, leads } => {
                for lead in leads {
                    let p: Vec<String> = lead.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
                    let _ = writeln!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\"/>", p.join(" "), colour(*axis));
                }
                zigzag(&mut s, *a, *b, colour(*axis));
            }
            LinkMark::Dot { axis, at } => dot(&mut s, *at, colour(*axis)),
        }
    }
    for c in &l.contacts {
        let _ = writeln!(s, "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#333\" stroke-width=\"2\"/>", c.x - 14.0, c.y, c.x + 14.0, c.y);
        for k in 0..4 {
            let hx = c.x - 11.0 + k as f64 * 8.0;
            let _ = writeln!(s, "<line x1=\"{hx:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#333\"/>", c.y, hx - 5.0, c.y + 6.0);
        }
        let _ =
            writeln!(s, "<text class=\"contact\" x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>", c.x, c.y + 20.0 + 14.0 * c.label_row as f64, esc(&c.label));
    }
    if let Some((p, label)) = &l.seat_point {
        diamond(&mut s, *p);
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#c0392b\">{}</text>", p.0 + 10.0, p.1 + 4.0, esc(label));
    }
    for d in &l.dims {
        let _ = writeln!(
            s,
            "<g stroke=\"#333\"><line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/><line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/><line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/></g><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            d.x1,
            d.y,
            d.x2,
            d.y,
            d.x1,
            d.y - 5.0,
            d.x1,
            d.y + 5.0,
            d.x2,
            d.y - 5.0,
            d.x2,
            d.y + 5.0,
            (d.x1 + d.x2) / 2.0,
            d.y - 4.0,
            esc(&d.label)
        );
    }
    // Scale bar, bottom left.
    let y = h - 12.0;
    let _ = writeln!(
        s,
        "<g stroke=\"#000\" stroke-width=\"2\"><line x1=\"12\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/></g><text x=\"{:.1}\" y=\"{:.1}\">1 m</text>",
        12.0 + l.scale,
        18.0 + l.scale,
        y + 4.0
    );
    s.push_str("</svg>\n");
    s
}

/// The side view as an SVG document: x (forward) to the right, z up, to scale.
pub fn side_view_svg(model: &Model) -> String {
    render(&layout(model, View::Side))
}

/// The rear view as an SVG document, seen from behind: y (the vehicle's left) to the left, z up.
pub fn rear_view_svg(model: &Model) -> String {
    render(&layout(model, View::Rear))
}

/// Whether the model has a length (contacts at different x) or a width (right-track contacts)
/// worth drawing to scale.
pub fn has_extent(model: &Model) -> bool {
    let xs: Vec<f64> = model.contacts.iter().filter_map(|c| c.x).collect();
    xs.iter().any(|x| (x - xs[0]).abs() > 1e-9) || has_width(model)
}

/// Whether the model has right-track contacts, so a rear view shows something.
pub fn has_width(model: &Model) -> bool {
    model.contacts.iter().any(|c| c.track == Track::Right)
}

/// What the views show to scale, for their caption.
pub fn caption(model: &Model) -> String {
    let g = geometry(model);
    let mut s = String::from(
        "Drawn to scale (one scale across and up, see the 1 m bar): each body's box at its centre of gravity as its links' attachment points place it, \
         wide as its points where it pitches (side) or rolls (rear); road contacts on the ground; zigzags are links (spring ∥ damper) coloured by the axis \
         they act along, ⊙ a link acting out of the picture; dashed lines join a body to an attachment point outside its box.",
    );
    if g.height_given.iter().any(|g| !g) {
        let stacked: Vec<&str> = model.bodies.iter().zip(&g.height_given).filter(|(_, g)| !**g).map(|(b, _)| b.name.as_str()).collect();
        let _ = write!(s, " Heights the model does not give are drawn stacked {STACK} m above the body below, not to scale: {}.", stacked.join(", "));
    }
    s.push_str(" A link of no length in the picture (a tyre at its contact patch) is drawn as a short symbol at its point, and a body sitting on such a link is drawn resting on it.");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tractor() -> Model {
        wbv::presets::load("saravanan-tractor", &[]).unwrap()
    }

    fn contact_x(l: &Layout, name: &str, m: &Model) -> f64 {
        let j = m.contact_index(name).unwrap();
        l.contacts.iter().find(|c| c.contacts.contains(&j)).unwrap().x
    }

    /// The wheelbase, 1.910 m, is drawn at the view's scale, the front to the right.
    #[test]
    fn side_view_puts_the_contacts_at_their_wheelbase() {
        let m = tractor();
        let l = layout(&m, View::Side);
        let (front, rear) = (contact_x(&l, "front_left", &m), contact_x(&l, "rear_left", &m));
        assert!(front > rear, "front at {front} px, rear at {rear} px");
        assert!((front - rear - 1.910 * l.scale).abs() < 0.5, "{} px for 1.910 m at {} px/m", front - rear, l.scale);
        // Left and right at one x drawn once.
        assert_eq!(l.contacts.len(), 2);
        assert!(l.dims.iter().any(|d| d.label == "wheelbase 1.910 m"));
        assert!(side_view_svg(&m).contains("wheelbase 1.910 m"));
    }

    /// The seat point is 0.5 m behind the chassis CG and 0.6 m above it: 1.5 m above the ground.
    #[test]
    fn seat_point_is_drawn_where_the_model_puts_it() {
        let m = tractor();
        for view in [View::Side, View::Rear] {
            let l = layout(&m, view);
            let (p, label) = l.seat_point.clone().unwrap();
            let want = l.px(view.h(-0.5, 0.0), 1.5);
            assert!((p.0 - want.0).abs() < 0.5 && (p.1 - want.1).abs() < 0.5, "{view:?}: {p:?}, want {want:?}");
            assert!(label.contains("1.50") && !label.contains("-0.00"), "{label}");
        }
        assert!(layout(&m, View::Side).seat_point.unwrap().1.contains("(-0.50, 1.50)"));
    }

    /// The heights: the chassis CG 0.90 m and the front axle 0.55 m up (their tyres attach on the
    /// ground), the seat on its point 1.50 m up; the occupant stacked.
    #[test]
    fn heights_come_from_the_points_below_the_bodies() {
        let m = tractor();
        let g = geometry(&m);
        let z = |n: &str| g.bodies[m.body_index(n).unwrap()][2];
        assert!((z("body") - 0.9).abs() < 1e-9 && (z("front_axle") - 0.55).abs() < 1e-9 && (z("seat") - 1.5).abs() < 1e-9);
        assert!((z("lower_torso") - 1.8).abs() < 1e-9 && !g.height_given[m.body_index("head").unwrap()]);
        let x = |n: &str| g.bodies[m.body_index(n).unwrap()][0];
        assert!((x("seat") + 0.5).abs() < 1e-6 && (x("front_axle") - 1.146).abs() < 1e-6 && x("body").abs() < 1e-6);
        let y = |n: &str| g.contacts[m.contact_index(n).unwrap()][1];
        assert!((y("rear_left") - 0.985).abs() < 1e-6 && (y("front_right") + 0.785).abs() < 1e-6);
        let cap = caption(&m);
        assert!(cap.contains("not to scale: head, upper_torso, viscera, lower_torso.") && !cap.contains("seat,"), "{cap}");
    }

    /// Every body's label fits inside its box, in both views of every complete model and vehicle.
    #[test]
    fn labels_lie_inside_their_boxes() {
        for p in wbv::presets::PRESETS.iter().filter(|p| p.kind == "model" || p.kind == "vehicle") {
            let m = wbv::presets::load(p.name, &[]).unwrap();
            for view in [View::Side, View::Rear] {
                let l = layout(&m, view);
                assert_eq!(l.boxes.len(), m.bodies.len());
                for b in &l.boxes {
                    let half = text_w(&b.label) / 2.0;
                    assert!(b.label_x - half >= b.x && b.label_x + half <= b.x + b.w, "{} {view:?}: '{}' wider than its box", p.name, b.label);
                    assert!(b.label_y - FONT + 2.0 >= b.y && b.label_y <= b.y + b.h, "{} {view:?}: '{}' not inside vertically", p.name, b.label);
                }
            }
        }
    }

    /// From behind the vehicle's left is on the viewer's left, and each axle's track is dimensioned.
    #[test]
    fn rear_view_puts_the_left_track_on_the_left() {
        let m = tractor();
        let l = layout(&m, View::Rear);
        for (i, c) in m.contacts.iter().enumerate().filter(|(_, c)| c.track == Track::Left) {
            for (j, _) in m.contacts.iter().enumerate().filter(|(_, r)| r.track == Track::Right) {
                assert!(contact_x(&l, &c.name, &m) < contact_x(&l, &m.contacts[j].name, &m), "{} vs {}", c.name, m.contacts[j].name);
            }
            let _ = i;
        }
        let labels: Vec<&str> = l.dims.iter().map(|d| d.label.as_str()).collect();
        assert!(labels.contains(&"track 1.970 m") && labels.contains(&"track 1.570 m"), "{labels:?}");
        let rear = l.dims.iter().find(|d| d.label == "track 1.970 m").unwrap();
        assert!((rear.x2 - rear.x1 - 1.970 * l.scale).abs() < 0.5);
    }

    /// Models with no length, no width or no heights still draw, with finite numbers only.
    #[test]
    fn degenerate_models_render_without_nan() {
        let mut models: Vec<(String, Model)> = wbv::presets::PRESETS
            .iter()
            .filter(|p| p.kind == "model" || p.kind == "vehicle")
            .map(|p| (p.name.to_string(), wbv::presets::load(p.name, &[]).unwrap()))
            .collect();
        models.push(("quarter-car".into(), wbv::presets::load("quarter-car", &[]).unwrap()));
        for (name, m) in &models {
            for svg in [side_view_svg(m), rear_view_svg(m)] {
                assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}: {svg}");
                assert_eq!(svg.matches("<rect").count(), m.bodies.len(), "{name}");
            }
        }
        let q = &models.iter().find(|(n, _)| n == "quarter-car").unwrap().1;
        assert!(!has_extent(q));
        let half = wbv::presets::load("saravanan-half-car", &[]).unwrap();
        assert!(has_extent(&half) && !has_width(&half));
        assert!(has_width(&tractor()));
    }
}
