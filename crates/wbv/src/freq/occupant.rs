//! The occupant alone on a rigid seat driven vertically: seat-to-head transmissibility,
//! apparent mass and driving-point impedance, the figures occupant models are published with.
//!
//! Definition (wbv's): the occupant is every body reached upward from the seat body through
//! links (a link's upper end sits on its lower end). The sub-model keeps those bodies and the
//! links among them; each link that rested on the seat is attached instead to a road contact
//! named after the seat, driven with an imposed motion u. Apparent mass is the vertical force
//! transmitted from the seat to the occupant divided by the seat acceleration,
//! M(iω) = Σ_l −F_l / (−ω² U) over the seat links (F_l = k δ + c δ̇ in tension, so −F_l pushes
//! the occupant up); M → total occupant mass as ω → 0. Impedance Z = iω·M (N·s/m).

use super::frf::FrfEvaluator;
use super::C64;
use crate::assembly::{LinearSystem, OutputKind};
use crate::error::{AnalysisError, Result};
use crate::model::{Contact, Link, Model, ModelInfo, Track};
use std::f64::consts::PI;

/// The occupant sub-model of a vehicle model.
#[derive(Debug, Clone)]
pub struct OccupantModel {
    /// The sub-model: occupant bodies on a driven contact named after the seat.
    pub model: Model,
    /// Name of the seat body (now the contact's name).
    pub seat: String,
    /// Links that rested on the seat (now on the contact).
    pub seat_links: Vec<String>,
}

/// Builds the occupant on a rigid seat from `model`, whose seat is `model.seat_body()`; or,
/// for an occupant part alone (no seat body, one contact that the occupant rests on, as the
/// occupant presets are), the part itself on its contact.
pub fn occupant_on_rigid_seat(model: &Model) -> Result<OccupantModel> {
    if model.seat_body().is_none() && model.contacts.len() == 1 && !model.bodies.is_empty() {
        let seat = model.contacts[0].name.clone();
        let seat_links: Vec<String> = model.links.iter().filter(|l| l.lower == seat).map(|l| l.name()).collect();
        if !seat_links.is_empty() {
            let mut sub = model.clone();
            for l in &mut sub.links {
                l.name = Some(l.name());
            }
            return Ok(OccupantModel { model: sub, seat, seat_links });
        }
    }
    let seat = model.seat_body().ok_or(AnalysisError::NoSeat)?.to_string();
    if model.body_index(&seat).is_none() {
        return Err(AnalysisError::SeatNotBody { seat }.into());
    }
    let occ = model.bodies_above(&seat);
    if occ.is_empty() {
        return Err(AnalysisError::NothingOnSeat { seat }.into());
    }
    let mut links = Vec::new();
    let mut seat_links = Vec::new();
    for l in &model.links {
        let up = occ.contains(&l.upper);
        let low_occ = occ.contains(&l.lower);
        match (up, low_occ, l.lower == seat) {
            (true, true, _) => links.push(Link { name: Some(l.name()), ..l.clone() }),
            (true, false, true) => {
                seat_links.push(l.name());
                links.push(Link { name: Some(l.name()), ..l.clone() });
            }
            (true, false, false) => return Err(AnalysisError::RestsElsewhere { body: l.upper.clone(), on: l.lower.clone(), link: l.name(), seat }.into()),
            (false, true, _) => return Err(AnalysisError::HangsFromOccupant { body: l.upper.clone(), from: l.lower.clone(), link: l.name() }.into()),
            _ => {}
        }
    }
    let bodies = model.bodies.iter().filter(|b| occ.contains(&b.name)).cloned().collect();
    let sub = Model {
        model: ModelInfo { name: format!("{} occupant on a rigid seat", model.model.name), seat: None, ..Default::default() },
        bodies,
        contacts: vec![Contact { name: seat.clone(), x: None, delay: None, track: Track::Left, symbol: None }],
        links,
    };
    Ok(OccupantModel { model: sub, seat, seat_links })
}

/// Occupant figures on a frequency grid.
#[derive(Debug, Clone)]
pub struct OccupantResponse {
    /// Frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// Head acceleration over seat acceleration (dimensionless).
    pub seat_to_head: Vec<C64>,
    /// Apparent mass, kg.
    pub apparent_mass: Vec<C64>,
    /// Driving-point impedance iω·M, N·s/m.
    pub impedance: Vec<C64>,
    /// Total occupant mass, kg (the apparent mass at 0 Hz).
    pub occupant_mass_kg: f64,
}

/// Seat-to-head transmissibility (to the body `head`), apparent mass and impedance of the
/// occupant of `model` on a rigid seat, at `freq_hz` (Hz).
pub fn occupant_response(model: &Model, head: &str, freq_hz: &[f64]) -> Result<OccupantResponse> {
    let occ = occupant_on_rigid_seat(model)?;
    let sys = LinearSystem::assemble(&occ.model)?;
    let map = sys.outputs();
    let head_row = map
        .row(head, OutputKind::Acceleration)
        .ok_or_else(|| AnalysisError::NoSuchHead { head: head.to_string(), bodies: occ.model.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ") })?;
    let mut rows = vec![head_row];
    for l in &occ.seat_links {
        rows.push(map.row(l, OutputKind::Force).expect("seat link is a link"));
    }
    let mut ev = FrfEvaluator::new(&sys, &map, &rows);
    let mut h = vec![C64::new(0.0, 0.0); rows.len()];
    let mut out = OccupantResponse {
        freq_hz: freq_hz.to_vec(),
        seat_to_head: Vec::with_capacity(freq_hz.len()),
        apparent_mass: Vec::with_capacity(freq_hz.len()),
        impedance: Vec::with_capacity(freq_hz.len()),
        occupant_mass_kg: occ.model.bodies.iter().map(|b| b.mass).sum(),
    };
    // Every frequency at once: the evaluator fills its SIMD lanes with several frequencies.
    let omegas: Vec<f64> = freq_hz.iter().map(|f| 2.0 * PI * f).collect();
    let mut all = vec![C64::new(0.0, 0.0); omegas.len() * rows.len()];
    ev.eval_many(&omegas, &mut all)?;
    for (&w, hk) in omegas.iter().zip(all.chunks(rows.len().max(1))) {
        h.copy_from_slice(hk);
        // Per metre of seat displacement: seat acceleration is −ω².
        let acc = C64::new(-w * w, 0.0);
        out.seat_to_head.push(h[0] / acc);
        let up: C64 = h[1..].iter().map(|x| -x).sum();
        let m = up / acc;
        out.apparent_mass.push(m);
        out.impedance.push(m * C64::new(0.0, w));
    }
    Ok(out)
}

impl OccupantModel {
    /// The occupant's head: the body named `head`, else the one body whose name starts with
    /// `head` (`head_neck`), else the one body furthest from the seat in links (the top of a
    /// chain). None when that is not a single body.
    pub fn head(&self) -> Option<String> {
        let bodies = &self.model.bodies;
        if let Some(b) = bodies.iter().find(|b| b.name == "head") {
            return Some(b.name.clone());
        }
        let named: Vec<_> = bodies.iter().filter(|b| b.name.starts_with("head")).collect();
        if named.len() == 1 {
            return Some(named[0].name.clone());
        }
        // Breadth-first from the seat upward: the last level, if it is one body.
        let mut level: Vec<String> = vec![self.seat.clone()];
        let mut seen: Vec<String> = Vec::new();
        let mut last = Vec::new();
        while !level.is_empty() {
            let next: Vec<String> =
                self.model.links.iter().filter(|l| level.contains(&l.lower) && !seen.contains(&l.upper) && !level.contains(&l.upper)).map(|l| l.upper.clone()).fold(
                    Vec::new(),
                    |mut v, u| {
                        if !v.contains(&u) {
                            v.push(u);
                        }
                        v
                    },
                );
            seen.extend(next.iter().cloned());
            if !next.is_empty() {
                last = next.clone();
            }
            level = next;
        }
        (last.len() == 1).then(|| last[0].clone())
    }
}

/// The head body of `model`'s occupant ([`OccupantModel::head`]), or an error naming the
/// occupant's bodies.
pub fn occupant_head(model: &Model) -> Result<String> {
    let occ = occupant_on_rigid_seat(model)?;
    occ.head().ok_or_else(|| AnalysisError::HeadUnknown { bodies: occ.model.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ") }.into())
}

/// Frequency range of ISO 5982:2001's idealised values, Hz.
pub const ISO5982_RANGE_HZ: (f64, f64) = (0.5, 20.0);

/// ISO 5982:2001 Annex C fitted mean seat-to-head transmissibility (dimensionless, complex):
/// H(s) = K·Π₁³(s² + Aᵢs + Bᵢ) / Π₁⁴(s² + Cᵢs + Dᵢ) with s = j·f, f in Hz (not rad/s), and
/// the coefficients of its Table C.1: K = 275; A = 13.16, 4.24, 3.62; B = 149.65, 38.0, 9.83;
/// C = 28.21, 10.69, 3.67, 3.78; D = 324.0, 121.0, 30.25, 12.96.
///
/// Source: the standard's text was not available; the form and coefficients are as a public
/// implementation quotes them from Table C.1 (docs/seat-test-inputs.md), and they check: |H|
/// is 1.000 at 0 Hz (ΠB·K/ΠD = 1.0002), peaks at 1.50 at 4.48 Hz (the published figure: about
/// 1.5 near 4.5 Hz), and gives 1.47 at 4 and 5 Hz (Table 3's means, as quoted: 1.45, 1.47).
/// Valid for seated adults of 49–93 kg, upright without backrest, feet supported, 0.5–20 Hz,
/// 1–5 m/s² r.m.s. ([`ISO5982_RANGE_HZ`]); evaluated anywhere, meaningful only there.
pub fn iso5982_seat_to_head(f_hz: f64) -> C64 {
    const K: f64 = 275.0;
    const A: [f64; 3] = [13.16, 4.24, 3.62];
    const B: [f64; 3] = [149.65, 38.0, 9.83];
    const C: [f64; 4] = [28.21, 10.69, 3.67, 3.78];
    const D: [f64; 4] = [324.0, 121.0, 30.25, 12.96];
    let s = C64::new(0.0, f_hz);
    let num: C64 = A.iter().zip(&B).map(|(a, b)| s * s + s * *a + *b).product();
    let den: C64 = C.iter().zip(&D).map(|(c, d)| s * s + s * *c + *d).product();
    num * K / den
}

/// An occupant's seat-to-head transmissibility against ISO 5982's fitted mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Iso5982Comparison {
    /// Body whose acceleration is the head's.
    pub head: String,
    /// R.m.s. of |H_model| − |H_ISO| over [`ISO5982_RANGE_HZ`] on a log-uniform grid (every
    /// octave weighs the same), dimensionless.
    pub rms_difference: f64,
    /// Largest |H_model| − |H_ISO| in magnitude (signed) and where, Hz.
    pub max_difference: (f64, f64),
    /// Peak of |H_model| in the range: (Hz, magnitude).
    pub model_peak: (f64, f64),
    /// Peak of |H_ISO| in the range: (Hz, magnitude).
    pub iso_peak: (f64, f64),
    /// Grid points used.
    pub points: usize,
}

/// Compares the seat-to-head transmissibility of `model`'s occupant (to `head`, or the body
/// [`OccupantModel::head`] finds) with ISO 5982's fitted mean, on `points` log-spaced
/// frequencies over 0.5–20 Hz. ISO 5982 gives a range of idealised values, not a tolerance:
/// the comparison reports differences and judges nothing.
pub fn compare_with_iso5982(model: &Model, head: Option<&str>, points: usize) -> Result<Iso5982Comparison> {
    if points < 2 {
        return Err(AnalysisError::TooFewPoints { what: "the ISO 5982 comparison", points_are: "frequencies", points }.into());
    }
    let head = match head {
        Some(h) => h.to_string(),
        None => occupant_head(model)?,
    };
    let (f1, f2) = ISO5982_RANGE_HZ;
    let f: Vec<f64> = (0..points).map(|i| f1 * (f2 / f1).powf(i as f64 / (points - 1) as f64)).collect();
    let r = occupant_response(model, &head, &f)?;
    let mut ss = 0.0;
    let mut max_d: (f64, f64) = (0.0, f1);
    let mut mp = (f1, 0.0);
    let mut ip = (f1, 0.0);
    for (k, &fk) in f.iter().enumerate() {
        let m = r.seat_to_head[k].norm();
        let i = iso5982_seat_to_head(fk).norm();
        let d = m - i;
        // Trapezoid weights on the log grid: the end points count half.
        let w = if k == 0 || k == points - 1 { 0.5 } else { 1.0 };
        ss += w * d * d;
        if d.abs() > max_d.0.abs() {
            max_d = (d, fk);
        }
        if m > mp.1 {
            mp = (fk, m);
        }
        if i > ip.1 {
            ip = (fk, i);
        }
    }
    Ok(Iso5982Comparison { head, rms_difference: (ss / (points - 1) as f64).sqrt(), max_difference: max_d, model_peak: mp, iso_peak: ip, points })
}
