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
use crate::error::{Result, WbvError};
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

/// Builds the occupant on a rigid seat from `model`, whose seat is `model.seat_body()`.
pub fn occupant_on_rigid_seat(model: &Model) -> Result<OccupantModel> {
    let seat = model
        .seat_body()
        .ok_or_else(|| WbvError::Option("the model names no seat (model.seat, or a body named 'seat'): the occupant cannot be found".into()))?
        .to_string();
    if model.body_index(&seat).is_none() {
        return Err(WbvError::Option(format!("the seat '{seat}' is not a body of the model")));
    }
    // Bodies reached upward from the seat.
    let mut occ: Vec<String> = Vec::new();
    let mut frontier = vec![seat.clone()];
    while let Some(b) = frontier.pop() {
        for l in &model.links {
            if l.lower == b && l.upper != seat && !occ.contains(&l.upper) {
                occ.push(l.upper.clone());
                frontier.push(l.upper.clone());
            }
        }
    }
    if occ.is_empty() {
        return Err(WbvError::Option(format!("no body sits on the seat '{seat}' (no link has it as its lower end)")));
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
            (true, false, false) => {
                return Err(WbvError::Option(format!(
                    "occupant body '{}' also rests on '{}' through link '{}': the rigid-seat sub-model needs the occupant to rest on the seat '{seat}' alone",
                    l.upper,
                    l.lower,
                    l.name()
                )))
            }
            (false, true, _) => {
                return Err(WbvError::Option(format!(
                    "body '{}' hangs from occupant body '{}' through link '{}' but is not part of the occupant",
                    l.upper,
                    l.lower,
                    l.name()
                )))
            }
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
    let head_row = map.row(head, OutputKind::Acceleration).ok_or_else(|| {
        WbvError::Option(format!(
            "no occupant body named '{head}' for the seat-to-head transmissibility; the occupant's bodies are: {}",
            occ.model.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ")
        ))
    })?;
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
