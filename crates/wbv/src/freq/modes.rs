//! Modal analysis: damped modes (eigenvalues of the state matrix) with their shapes, overdamped
//! real roots, and the undamped natural frequencies of K φ = ω² M φ.
//!
//! A shape is also given as where its energy lies: the kinetic energy of DOF i in a mode of
//! angular frequency ω is ½·m_i·|φ_i|²·ω² (m_i a mass in kg or an inertia in kg·m²), so its
//! fraction m_i|φ_i|² / Σ m_j|φ_j|² is dimensionless and metres and radians are never compared.
//! [`mode_name`] names a mode by its character from these fractions (bounce, pitch, roll,
//! wheel hop, axle tramp, seat, occupant …).

use super::C64;
use crate::assembly::{DofKind, LinearSystem};
use crate::error::{AnalysisError, Result};
use crate::model::{LowerEnd, Model, Track};
use std::f64::consts::PI;

/// One DOF's part in a mode shape, normalised so that the largest DOF is 1∠0°.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeEntry {
    /// DOF name.
    pub dof: String,
    /// Relative amplitude, 0…1 (dimensionless; rotations in rad per unit of the largest DOF).
    pub amplitude: f64,
    /// Phase relative to the largest DOF, degrees in (−180, 180].
    pub phase_deg: f64,
    /// Share of the mode's kinetic energy in this DOF, 0…1 (dimensionless):
    /// Re(φ̄_i·(Mφ)_i) / (φᴴMφ), which is m_i|φ_i|² / Σ m_j|φ_j|² for lumped (diagonal) masses.
    /// The fractions of a mode sum to 1.
    pub energy_fraction: f64,
}

/// An oscillatory (complex-pair) mode.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    /// Eigenvalue λ (the one with Im λ > 0), 1/s.
    pub lambda: C64,
    /// Natural frequency |λ|/2π, Hz.
    pub frequency_hz: f64,
    /// Damped frequency Im λ/2π, Hz.
    pub damped_frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| (dimensionless).
    pub damping_ratio: f64,
    /// Displacement part of the eigenvector, by DOF.
    pub shape: Vec<ShapeEntry>,
}

/// A real (overdamped) root: a decay without oscillation.
#[derive(Debug, Clone, PartialEq)]
pub struct RealRoot {
    /// Eigenvalue λ < 0, 1/s.
    pub lambda: f64,
    /// Time constant −1/λ, s.
    pub time_constant_s: f64,
    /// Displacement part of the eigenvector, by DOF.
    pub shape: Vec<ShapeEntry>,
}

/// Everything `wbv modes` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Oscillatory modes, by increasing natural frequency.
    pub modes: Vec<DampedMode>,
    /// Overdamped real roots, slowest first.
    pub overdamped: Vec<RealRoot>,
    /// Undamped natural frequencies √(eig(K, M))/2π, Hz, ascending.
    pub undamped_hz: Vec<f64>,
}

/// Damped modes, overdamped roots and undamped frequencies of `sys`.
pub fn modal_analysis(sys: &LinearSystem) -> Result<ModalAnalysis> {
    let n = sys.n();
    let a = sys.state_space().a;
    let ns = a.nrows();
    let fa = faer::Mat::<f64>::from_fn(ns, ns, |i, j| a[(i, j)]);
    let eig = fa.eigen().map_err(|_| AnalysisError::EigenFailed)?;
    let (u, s) = (eig.U(), eig.S());
    let s = s.column_vector();
    let scale = (0..ns).map(|j| C64::new(s[j].re, s[j].im).norm()).fold(0.0, f64::max).max(1.0);
    let mut modes = Vec::new();
    let mut overdamped = Vec::new();
    for j in 0..ns {
        let lam = C64::new(s[j].re, s[j].im);
        let q: Vec<C64> = (0..n).map(|i| C64::new(u[(i, j)].re, u[(i, j)].im)).collect();
        let shape = normalise(sys, &q);
        if crate::assembly::is_real_eigenvalue(lam.im, scale) {
            overdamped.push(RealRoot { lambda: lam.re, time_constant_s: -1.0 / lam.re, shape });
        } else if lam.im > 0.0 {
            let wn = lam.norm();
            modes.push(DampedMode { lambda: lam, frequency_hz: wn / (2.0 * PI), damped_frequency_hz: lam.im / (2.0 * PI), damping_ratio: -lam.re / wn, shape });
        }
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    overdamped.sort_by(|a, b| b.time_constant_s.total_cmp(&a.time_constant_s));
    Ok(ModalAnalysis { modes, overdamped, undamped_hz: undamped_frequencies(sys)? })
}

/// Scales the displacement part so the largest |q_i| is 1∠0°, and adds each DOF's share of the
/// kinetic energy.
fn normalise(sys: &LinearSystem, q: &[C64]) -> Vec<ShapeEntry> {
    let big = q.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(C64::new(1.0, 0.0));
    let big = if big.norm() > 0.0 { big } else { C64::new(1.0, 0.0) };
    let energy = energy_fractions(sys, q);
    sys.dofs
        .iter()
        .zip(q)
        .zip(energy)
        .map(|((d, x), e)| {
            let r = x / big;
            ShapeEntry { dof: d.name.clone(), amplitude: r.norm(), phase_deg: if r.norm() < 1e-12 { 0.0 } else { r.arg().to_degrees() }, energy_fraction: e }
        })
        .collect()
}

/// Kinetic-energy fraction of each DOF in the shape `q` (any scaling), dimensionless, summing
/// to 1: Re(q̄_i·(Mq)_i) / (qᴴMq). The common factor ½ω² cancels.
pub fn energy_fractions(sys: &LinearSystem, q: &[C64]) -> Vec<f64> {
    let n = q.len();
    let parts: Vec<f64> = (0..n)
        .map(|i| {
            let mq: C64 = (0..n).map(|j| q[j] * sys.m[(i, j)]).sum();
            (q[i].conj() * mq).re
        })
        .collect();
    let total: f64 = parts.iter().sum();
    if total > 0.0 {
        parts.iter().map(|p| p / total).collect()
    } else {
        vec![0.0; n]
    }
}

/// The `count` DOFs with the largest energy fractions, largest first.
pub fn top_energy(shape: &[ShapeEntry], count: usize) -> Vec<&ShapeEntry> {
    let mut v: Vec<&ShapeEntry> = shape.iter().collect();
    v.sort_by(|a, b| b.energy_fraction.total_cmp(&a.energy_fraction));
    v.truncate(count);
    v
}

/// Share of the mode's strain energy in each link of `sys` (in the order of `sys.links`),
/// dimensionless, summing to 1: ½·k_l·|a_l·q|² / Σ ½·k_j·|a_j·q|² with a_l·q the link's
/// deflection in the shape `q` (m per unit of the shape; the road held still). Links without
/// stiffness hold none; all zeros when no link is deflected.
pub fn strain_fractions(sys: &LinearSystem, q: &[C64]) -> Vec<f64> {
    let parts: Vec<f64> = sys
        .links
        .iter()
        .map(|l| {
            let d: C64 = l.a.iter().zip(q).map(|(a, x)| x * *a).sum();
            l.k * d.norm_sqr()
        })
        .collect();
    let total: f64 = parts.iter().sum();
    if total > 0.0 {
        parts.iter().map(|p| p / total).collect()
    } else {
        vec![0.0; parts.len()]
    }
}

/// What a body is in the model, for naming modes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// A body carried by the seat (the occupant's segments), or every body of an occupant
    /// model standing on a seat surface of its own.
    Occupant,
    /// The seat body (`model.seat`).
    Seat,
    /// A body standing on a road contact and carrying another vehicle body (a wheel, or an axle
    /// when it rolls); `end` is
    /// "front"/"rear" when the model has contacts at more than one x; `x` and `track` of its
    /// contact.
    Wheel { end: Option<&'static str>, x: f64, track: Track, axle: bool },
    /// Any other body (the sprung vehicle body, a cab, a frame).
    Vehicle,
}

fn roles(model: &Model) -> Vec<Role> {
    let seat = model.seat_body().map(str::to_string);
    // An occupant model on its own (no seat body, no contact placed along the vehicle): every
    // body is the occupant's.
    if seat.is_none() && !model.contacts.is_empty() && model.contacts.iter().all(|c| c.x.is_none()) {
        return vec![Role::Occupant; model.bodies.len()];
    }
    // The occupant: every body reached upward from the seat body.
    let mut occ: Vec<String> = Vec::new();
    if let Some(seat) = &seat {
        let mut frontier = vec![seat.clone()];
        while let Some(b) = frontier.pop() {
            for l in &model.links {
                if l.lower == b && l.upper != *seat && !occ.contains(&l.upper) && model.body_index(&l.upper).is_some() {
                    occ.push(l.upper.clone());
                    frontier.push(l.upper.clone());
                }
            }
        }
    }
    let xs: Vec<f64> = model.contacts.iter().filter_map(|c| c.x).collect();
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    model
        .bodies
        .iter()
        .map(|b| {
            if occ.contains(&b.name) {
                return Role::Occupant;
            }
            if seat.as_deref() == Some(b.name.as_str()) {
                return Role::Seat;
            }
            let contact = model.links.iter().filter(|l| l.upper == b.name).find_map(|l| match model.lower_end(l) {
                Some(LowerEnd::Contact(j)) => Some(j),
                _ => None,
            });
            // A wheel carries another vehicle body (its suspension) and does not pitch; a body
            // standing straight on its tyres (a tractor without suspension) is the vehicle.
            let carries = model.links.iter().any(|l| l.lower == b.name && l.upper != b.name && !occ.contains(&l.upper) && seat.as_deref() != Some(l.upper.as_str()));
            match contact.filter(|_| carries && b.pitch_inertia.is_none()) {
                Some(j) => {
                    let c = &model.contacts[j];
                    let x = c.x.unwrap_or(0.0);
                    let end = if hi - lo > 1e-6 { Some(if x > 0.5 * (lo + hi) { "front" } else { "rear" }) } else { None };
                    Role::Wheel { end, x, track: c.track, axle: b.roll_inertia.is_some() }
                }
                None => Role::Vehicle,
            }
        })
        .collect()
}

/// The share of a unit (a group of bodies named together) below which the next unit is named
/// too, and the share the next one needs to be named (wbv's convention, not a standard).
const ALONE: f64 = 0.6;
const ALSO: f64 = 0.1;

/// The name of a mode by its character, from where its energy lies (`shape` from
/// [`modal_analysis`] of the system `sys` assembled from `model`, with its kinetic-energy
/// fractions). The bodies are taken in units: each vehicle body, each wheel (or the two wheels
/// of one axle together), and the seated occupant with the seat as one unit. The unit holding
/// most kinetic energy names the mode:
///
/// - a vehicle body: *bounce* (heave), *pitch*, *roll*, or a blend such as *bounce–pitch* when
///   a second motion holds ≥ 25 % of that body's energy (the body's name added when the model
///   has several vehicle bodies);
/// - a wheel: *front/rear wheel hop* and the body; the two wheels of one axle (same x, left and
///   right) sharing it: *axle hop* when in phase, *axle tramp* in antiphase; a rolling axle body:
///   *axle tramp* when its roll holds half its energy or more, else *axle hop*;
/// - the occupant with the seat: *seat* when the seat's own links (its suspension) hold more
///   strain energy than the occupant's inner links (the occupant riding the seat as one mass),
///   else *occupant* and the occupant bodies that hold ≥ 25 % of the occupant's energy (head,
///   upper torso …); an occupant model on its own seat surface: *occupant whole body* (and the
///   body holding most energy) when the links on the seat surface hold most strain energy.
///
/// When the first unit holds less than 60 % of the kinetic energy, the next one (≥ 10 %) is
/// added ("bounce, with seat 30 %"). The thresholds are wbv's convention (an assumption, not a
/// standard). Returns "–" for a model without bodies.
pub fn mode_name(model: &Model, sys: &LinearSystem, shape: &[ShapeEntry]) -> String {
    let roles = roles(model);
    let nb = model.bodies.len();
    let mut by_body = vec![0.0f64; nb];
    for (d, s) in sys.dofs.iter().zip(shape) {
        if d.body < nb {
            by_body[d.body] += s.energy_fraction.max(0.0);
        }
    }
    // Units: the rider (seat and occupant), each vehicle body, each wheel or axle pair.
    let mut units: Vec<Vec<usize>> = Vec::new();
    let rider: Vec<usize> = (0..nb).filter(|&b| matches!(roles[b], Role::Occupant | Role::Seat)).collect();
    if !rider.is_empty() {
        units.push(rider);
    }
    for b in 0..nb {
        match roles[b] {
            Role::Vehicle => units.push(vec![b]),
            Role::Wheel { x, track, axle: false, .. } => {
                if units.iter().any(|u| u.contains(&b)) {
                    continue;
                }
                let partner = (b + 1..nb).find(|&o| matches!(roles[o], Role::Wheel { x: ox, track: ot, axle: false, .. } if (ox - x).abs() < 1e-3 && ot != track));
                // The pair is named together when both wheels take part (the smaller at least
                // half the larger's energy); otherwise each wheel is its own unit.
                match partner {
                    Some(o) if by_body[o].min(by_body[b]) >= 0.5 * by_body[o].max(by_body[b]) => units.push(vec![b, o]),
                    _ => units.push(vec![b]),
                }
            }
            Role::Wheel { .. } => units.push(vec![b]),
            _ => {}
        }
    }
    for b in 0..nb {
        if !units.iter().any(|u| u.contains(&b)) {
            units.push(vec![b]);
        }
    }
    let share = |u: &[usize]| u.iter().map(|&b| by_body[b]).sum::<f64>();
    units.sort_by(|a, b| share(b).total_cmp(&share(a)));
    let Some(first) = units.first() else { return "–".into() };
    let name = describe(model, sys, shape, &roles, &by_body, first);
    if share(first) < ALONE {
        if let Some(next) = units.get(1).filter(|u| share(u) >= ALSO) {
            return format!("{name}, with {} {:.0} %", describe(model, sys, shape, &roles, &by_body, next), 100.0 * share(next));
        }
    }
    name
}

/// The words for one unit of bodies (see [`mode_name`]).
fn describe(model: &Model, sys: &LinearSystem, shape: &[ShapeEntry], roles: &[Role], by_body: &[f64], unit: &[usize]) -> String {
    let kind_share = |b: usize, kind: DofKind| sys.dofs.iter().zip(shape).filter(|(d, _)| d.body == b && d.kind == kind).map(|(_, s)| s.energy_fraction).sum::<f64>();
    let phase_of = |b: usize| sys.dofs.iter().zip(shape).find(|(d, _)| d.body == b && d.kind == DofKind::Heave).map(|(_, s)| s.phase_deg);
    let pretty = |b: usize| model.bodies[b].name.replace('_', " ");
    let b = unit[0];
    match roles[b] {
        Role::Occupant | Role::Seat => {
            let seat = unit.iter().copied().find(|&b| roles[b] == Role::Seat);
            // Strain in the seat's own links (those whose upper end is the seat body, or that
            // stand an occupant body on a road contact: the seat surface) against the rest.
            let q: Vec<C64> = shape.iter().map(|s| C64::from_polar(s.amplitude, s.phase_deg.to_radians())).collect();
            let strain = strain_fractions(sys, &q);
            let (mut own, mut inner) = (0.0, 0.0);
            for (l, e) in model.links.iter().zip(&strain) {
                let Some(up) = model.body_index(&l.upper) else { continue };
                if !unit.contains(&up) {
                    continue;
                }
                let on_ground = matches!(model.lower_end(l), Some(LowerEnd::Contact(_)));
                if Some(up) == seat || (seat.is_none() && on_ground) {
                    own += e;
                } else {
                    inner += e;
                }
            }
            let occupants: Vec<usize> = unit.iter().copied().filter(|&b| roles[b] == Role::Occupant).collect();
            if occupants.is_empty() || (seat.is_some() && own >= inner) {
                return "seat".into();
            }
            let total: f64 = occupants.iter().map(|&b| by_body[b]).sum::<f64>().max(1e-300);
            let mut ranked = occupants.clone();
            ranked.sort_by(|&a, &b| by_body[b].total_cmp(&by_body[a]));
            let words: Vec<String> = ranked.iter().enumerate().filter(|&(i, &o)| i == 0 || by_body[o] / total >= 0.25).map(|(_, &o)| pretty(o)).collect();
            if seat.is_none() && own >= inner {
                // A seat-less occupant riding its seat surface as one mass.
                return format!("occupant whole body ({})", words[0]);
            }
            format!("occupant {}", words.join(", "))
        }
        Role::Vehicle => {
            let total = by_body[b].max(1e-300);
            let mut parts: Vec<(f64, &str)> = [
                (DofKind::Heave, "bounce"),
                (DofKind::Pitch, "pitch"),
                (DofKind::Roll, "roll"),
                (DofKind::Surge, "surge"),
                (DofKind::Sway, "sway"),
                (DofKind::Yaw, "yaw"),
            ]
            .iter()
            .map(|&(k, w)| (kind_share(b, k) / total, w))
            .collect();
            parts.sort_by(|a, b| b.0.total_cmp(&a.0));
            let what = parts.iter().enumerate().filter(|(i, p)| *i == 0 || p.0 >= 0.25).map(|(_, p)| p.1).collect::<Vec<_>>().join("–");
            if roles.iter().filter(|r| **r == Role::Vehicle).count() > 1 {
                format!("{what} ({})", pretty(b))
            } else {
                what
            }
        }
        Role::Wheel { end, axle, .. } => {
            let end_txt = end.map(|e| format!("{e} ")).unwrap_or_default();
            if axle {
                let total = by_body[b].max(1e-300);
                let (roll, sway) = (kind_share(b, DofKind::Roll) / total, (kind_share(b, DofKind::Sway) + kind_share(b, DofKind::Surge)) / total);
                let what = if sway >= 0.5 {
                    "axle sway"
                } else if roll >= 0.5 {
                    "axle tramp"
                } else {
                    "axle hop"
                };
                return format!("{end_txt}{what} ({})", pretty(b));
            }
            match unit.get(1) {
                Some(&o) => {
                    let cos = match (phase_of(b), phase_of(o)) {
                        (Some(p), Some(q)) => (p - q).to_radians().cos(),
                        _ => 1.0,
                    };
                    let what = if cos < 0.0 { "axle tramp" } else { "axle hop" };
                    format!("{end_txt}{what} ({}, {})", pretty(b), pretty(o))
                }
                None => format!("{end_txt}wheel hop ({})", pretty(b)),
            }
        }
    }
}

/// Undamped natural frequencies, Hz: ω² = eig(M^{-1/2} K M^{-1/2}) (M = LLᵀ by Cholesky, which is
/// M^{1/2} for the diagonal mass matrix of lumped bodies), ascending.
pub fn undamped_frequencies(sys: &LinearSystem) -> Result<Vec<f64>> {
    let chol = sys.m.clone().cholesky().ok_or(AnalysisError::MassNotPositiveDefinite)?;
    let linv = chol.l().try_inverse().ok_or(AnalysisError::MassSingular)?;
    let mut s = &linv * &sys.k * linv.transpose();
    s = (&s + s.transpose()) * 0.5;
    let ev = nalgebra::SymmetricEigen::new(s).eigenvalues;
    let mut f: Vec<f64> = ev.iter().map(|&l| l.max(0.0).sqrt() / (2.0 * PI)).collect();
    f.sort_by(|a, b| a.total_cmp(b));
    Ok(f)
}

impl ModalAnalysis {
    /// Time for the slowest free motion to decay to `fraction` of its start, s:
    /// ln(1/fraction)·τ_max with τ = 1/(−Re λ) over every root (a start-up transient is a sum of
    /// such motions, so after this time it is at most `fraction` of its initial size, mode by mode).
    /// Infinite when a root does not decay.
    pub fn settling_time_s(&self, fraction: f64) -> f64 {
        let slowest = self.modes.iter().map(|m| -m.lambda.re).chain(self.overdamped.iter().map(|r| 1.0 / r.time_constant_s)).fold(f64::INFINITY, f64::min);
        if slowest > 0.0 {
            (1.0 / fraction).ln() / slowest
        } else {
            f64::INFINITY
        }
    }
}
