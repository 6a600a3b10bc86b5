//! Whether a linear answer holds: every linear analysis linearises about the static
//! equilibrium, where every tyre pushes and no stop is touched. This module says, from the
//! linear answer itself, when that stops being true.
//!
//! - A time run: the smallest total tyre load (static plus dynamic) over the samples and the
//!   fraction of them in which it is negative; the largest travel of every link with stops and
//!   the fraction of samples beyond a stop.
//! - A random response (Gaussian): P(load < 0) = Φ(−L₀/σ_F) from the static load L₀ and the
//!   dynamic force's r.m.s. σ_F; P(beyond a stop) = Φ(−e/σ_δ) + Φ(−c/σ_δ).
//! - A steady sine: a load L₀ − F̂ sin ωt is negative for arccos(L₀/F̂)/π of each period; a
//!   travel δ̂ sin ωt is beyond a stop at s for arccos(s/δ̂)/π of it.
//!
//! The static sag warnings ([`crate::model::statics::SagWarning`]) come along, so that a verb
//! renders one list before its verdict.

use crate::assembly::{LinearSystem, OutputKind};
use crate::error::Result;
use crate::freq::random::{random_response_integral, DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum};
use crate::model::statics::SagWarning;
use crate::model::{Model, Statics};
use crate::sim::TimeResponse;
use serde::Serialize;
use std::f64::consts::PI;

/// A Gaussian response is said to leave the linear range when the probability of a pulling
/// tyre or of a travel beyond a stop passes this, 0.1 % of the time. wbv's choice: a Gaussian
/// always has tails, and below this the nonlinear answer differs from the linear one by less
/// than the road's own randomness.
pub const RANDOM_PROBABILITY_BOUND: f64 = 1e-3;

/// How the linear answer was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// A time run: extremes and fractions over the samples.
    TimeRun,
    /// A random response: Gaussian probabilities from the r.m.s.
    Random,
    /// A steady sine: from the amplitude.
    Steady,
}

impl Basis {
    fn of_what(self) -> &'static str {
        match self {
            Basis::TimeRun => "of the run",
            Basis::Random => "of the time (Gaussian estimate from the r.m.s.)",
            Basis::Steady => "of each period",
        }
    }
}

/// One tyre (a link on a road contact).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TyreCheck {
    /// The link.
    pub link: String,
    /// Its static load, N (compression positive).
    pub static_load_n: f64,
    /// The smallest total load, N (negative: it would pull): over the samples (time run),
    /// static − amplitude (steady), static − 3σ (random, for reading only).
    pub min_load_n: f64,
    /// Fraction of the time the total load is negative, 0–1 (probability for a random road).
    pub lift_off_fraction: f64,
    /// Whether the link is declared unilateral (a `--nonlinear` run honours it).
    pub unilateral: bool,
}

/// One link with end-stops.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TravelCheck {
    /// The link.
    pub link: String,
    /// Free travel to the extension stop from the equilibrium, m.
    pub extension_m: Option<f64>,
    /// Free travel to the compression stop from the equilibrium, m.
    pub compression_m: Option<f64>,
    /// Largest dynamic deflection in extension, m (time run: over the samples; steady: the
    /// amplitude; random: 3σ).
    pub max_extension_m: f64,
    /// Largest dynamic deflection in compression, m (positive), as above.
    pub max_compression_m: f64,
    /// Fraction of the time beyond a stop, 0–1 (probability for a random road).
    pub beyond_fraction: f64,
}

/// A reason the linear answer does not hold, or a sign of bad data.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ValidityWarning {
    /// A tyre would pull on the road.
    LiftOff {
        /// The tyre's link.
        link: String,
        /// Fraction of the time (probability), 0–1.
        fraction: f64,
        /// Its smallest total load, N.
        min_load_n: f64,
        /// How it was found.
        basis: Basis,
        /// Whether the link is declared unilateral.
        unilateral: bool,
    },
    /// A link would travel beyond its stops.
    StrokeExceeded {
        /// The link.
        link: String,
        /// Fraction of the time (probability), 0–1.
        fraction: f64,
        /// Its largest travel beyond the equilibrium, m, and the stop's travel, m.
        travel_m: f64,
        /// The free travel of that side, m.
        stop_m: f64,
        /// `extension` or `compression`.
        side: &'static str,
        /// How it was found.
        basis: Basis,
    },
    /// A static deflection beyond its bound.
    Sag(SagWarning),
}

impl ValidityWarning {
    /// The warning for people.
    pub fn message(&self) -> String {
        match self {
            ValidityWarning::LiftOff { link, fraction, min_load_n, basis, unilateral } => {
                let advice = if *unilateral {
                    "simulate with --nonlinear".to_string()
                } else {
                    format!("the linear model lets it pull; declare contact = \"unilateral\" on '{link}' and simulate with --nonlinear")
                };
                let load = match basis {
                    Basis::Random => String::new(),
                    _ => format!(" (its total load falls to {min_load_n:.0} N)"),
                };
                format!("the tyre '{link}' would lift off for {} {}{load}: {advice}", percent(*fraction), basis.of_what())
            }
            ValidityWarning::StrokeExceeded { link, fraction, travel_m, stop_m, side, basis } => {
                let how = match basis {
                    Basis::Random => format!("its travel r.m.s. is {:.1} mm", 1e3 * travel_m / 3.0),
                    _ => format!("it travels {:.1} mm in {side}", 1e3 * travel_m),
                };
                format!(
                    "link '{link}' would be beyond its {side} stop ({:.1} mm from the equilibrium) for {} {}; {how}: it would hit its stops, simulate with --nonlinear",
                    1e3 * stop_m,
                    percent(*fraction),
                    basis.of_what()
                )
            }
            ValidityWarning::Sag(s) => s.message(),
        }
    }

    /// Whether it says that the linear answer does not hold (a lift-off or a stroke exceeded),
    /// rather than warn of the data.
    pub fn breaks_linearity(&self) -> bool {
        !matches!(self, ValidityWarning::Sag(_))
    }
}

fn percent(f: f64) -> String {
    if f >= 0.001 {
        format!("{:.1} %", 100.0 * f)
    } else {
        format!("{:.2} %", 100.0 * f)
    }
}

/// Whether a linear answer holds, and why not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearValidity {
    /// How the answer judged was obtained.
    pub basis: Basis,
    /// Every tyre.
    pub tyres: Vec<TyreCheck>,
    /// Every link with stops.
    pub travel: Vec<TravelCheck>,
    /// Warnings, for people before the verdict: lift-offs, strokes exceeded, then sags.
    pub warnings: Vec<ValidityWarning>,
}

impl LinearValidity {
    /// Whether the linear answer holds: no tyre pulls and no stroke is exceeded.
    pub fn holds(&self) -> bool {
        !self.warnings.iter().any(ValidityWarning::breaks_linearity)
    }

    /// The worst tyre's lift-off fraction, 0–1.
    pub fn lift_off_fraction(&self) -> f64 {
        self.tyres.iter().map(|t| t.lift_off_fraction).fold(0.0, f64::max)
    }

    /// The series [`LinearValidity::from_time_run`] reads: every tyre's force and the
    /// deflection of every link with stops, as (link name, kind).
    pub fn time_run_outputs(model: &Model, statics: &Statics) -> Vec<(String, OutputKind)> {
        TimeRunChecks::new(model, statics).outputs
    }

    /// From a linear time run holding the force of every tyre and the deflection of every link
    /// with stops ([`LinearValidity::time_run_outputs`]); a check whose series the run lacks is
    /// left out.
    pub fn from_time_run(model: &Model, statics: &Statics, response: &TimeResponse) -> LinearValidity {
        let mut checks = TimeRunChecks::new(model, statics);
        for i in 0..checks.outputs.len() {
            let (name, kind) = &checks.outputs[i];
            if let Some(series) = response.get(name, *kind) {
                checks.push(i, series);
            }
        }
        checks.finish(statics, response.samples)
    }

    /// From a steady sine: `amplitude(link, kind)` the amplitude of a link's force (N) or
    /// deflection (m) in the steady response.
    pub fn from_steady(model: &Model, statics: &Statics, amplitude: impl Fn(&str, OutputKind) -> Option<f64>) -> LinearValidity {
        // A sinusoid of amplitude A exceeds a level L > 0 for arccos(L/A)/π of its period.
        let above = |level: f64, amp: f64| if amp > level { (level / amp).acos() / PI } else { 0.0 };
        let tyres = tyres(model, statics)
            .filter_map(|(l, st)| {
                let a = amplitude(&st.name, OutputKind::Force)?;
                let static_load = -st.force_n;
                Some(TyreCheck {
                    link: st.name.clone(),
                    static_load_n: static_load,
                    min_load_n: static_load - a,
                    lift_off_fraction: above(static_load, a),
                    unilateral: l.contact == crate::model::LinkContact::Unilateral,
                })
            })
            .collect();
        let travel = stop_links(model, statics)
            .filter_map(|(ext, comp, st)| {
                let a = amplitude(&st.name, OutputKind::Deflection)?;
                let beyond = ext.map_or(0.0, |e| above(e, a)) + comp.map_or(0.0, |c| above(c, a));
                Some(TravelCheck { link: st.name.clone(), extension_m: ext, compression_m: comp, max_extension_m: a, max_compression_m: a, beyond_fraction: beyond })
            })
            .collect();
        finish(Basis::Steady, tyres, travel, statics)
    }

    /// From the r.m.s. of a Gaussian response: `rms(link, kind)` of a link's force (N) or
    /// deflection (m).
    pub fn from_rms(model: &Model, statics: &Statics, rms: impl Fn(&str, OutputKind) -> Option<f64>) -> LinearValidity {
        let tyres = tyres(model, statics)
            .filter_map(|(l, st)| {
                let s = rms(&st.name, OutputKind::Force)?;
                let static_load = -st.force_n;
                Some(TyreCheck {
                    link: st.name.clone(),
                    static_load_n: static_load,
                    min_load_n: static_load - 3.0 * s,
                    lift_off_fraction: normal_tail(static_load, s),
                    unilateral: l.contact == crate::model::LinkContact::Unilateral,
                })
            })
            .collect();
        let travel = stop_links(model, statics)
            .filter_map(|(ext, comp, st)| {
                let s = rms(&st.name, OutputKind::Deflection)?;
                let beyond = ext.map_or(0.0, |e| normal_tail(e, s)) + comp.map_or(0.0, |c| normal_tail(c, s));
                Some(TravelCheck {
                    link: st.name.clone(),
                    extension_m: ext,
                    compression_m: comp,
                    max_extension_m: 3.0 * s,
                    max_compression_m: 3.0 * s,
                    beyond_fraction: beyond,
                })
            })
            .collect();
        finish(Basis::Random, tyres, travel, statics)
    }

    /// For a random road: the r.m.s. of every tyre force and stop-link deflection by the
    /// frequency integral (ISO band spectrum, exact delays), then [`LinearValidity::from_rms`].
    pub fn from_random(model: &Model, sys: &LinearSystem, statics: &Statics, road: RandomRoad) -> Result<LinearValidity> {
        let map = sys.outputs();
        let mut rows = Vec::new();
        for (l, st) in model.links.iter().zip(&statics.links) {
            if st.tyre {
                rows.extend(map.row(&st.name, OutputKind::Force));
            }
            if l.stops.is_some() {
                rows.extend(map.row(&st.name, OutputKind::Deflection));
            }
        }
        if rows.is_empty() {
            return Ok(finish(Basis::Random, Vec::new(), Vec::new(), statics));
        }
        let road = RandomRoad { spectrum: RoadSpectrum::IsoBand, ..road };
        let grid = FrequencyGrid::default_for(&road, sys);
        let r = random_response_integral(sys, &map, &rows, &[], road, RoadGeometry::new(model, road.speed_mps)?, DelayModel::Exact, grid)?;
        let rms = |name: &str, kind: OutputKind| (0..rows.len()).find(|&i| r.names[i] == name && r.kinds[i] == kind).map(|i| r.rms[i]);
        Ok(LinearValidity::from_rms(model, statics, rms))
    }
}

/// The tyres: every link standing on a road contact, with its static record.
/// The checks of a linear time run gathered block by block as it streams, so that a run need
/// not store the series it judges: push each block of every series of
/// [`TimeRunChecks::outputs`], then [`TimeRunChecks::finish`].
#[derive(Debug, Clone)]
pub struct TimeRunChecks {
    /// The series read, in push order: every tyre's force, then the deflection of every link
    /// with stops, as (link name, kind).
    pub outputs: Vec<(String, OutputKind)>,
    tyres: Vec<TyreCheck>,
    /// Samples below zero load, per tyre.
    below: Vec<usize>,
    travel: Vec<TravelCheck>,
    /// Samples beyond a stop, per link.
    beyond: Vec<usize>,
    /// Whether each output got a block.
    seen: Vec<bool>,
}

/// Lanes of the checks' running extremes: eight, so that the loops vectorise (a single
/// running minimum chains every comparison).
const LANES: usize = 8;

/// The lowest total load `static_load − x` over a tyre's dynamic forces x (N, positive in
/// tension) and how many samples pull (load < 0).
fn lowest_load(static_load: f64, x: &[f64]) -> (f64, usize) {
    let (mut min, mut neg) = ([f64::INFINITY; LANES], [0usize; LANES]);
    let chunks = x.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            let load = static_load - c[l];
            min[l] = if load < min[l] { load } else { min[l] };
            neg[l] += (load < 0.0) as usize;
        }
    }
    let (mut m, mut n) = (min.iter().fold(f64::INFINITY, |a, &b| a.min(b)), neg.iter().sum());
    for &v in rest {
        let load = static_load - v;
        m = m.min(load);
        n += (load < 0.0) as usize;
    }
    (m, n)
}

/// The largest extension (x > 0) and compression (−x) over a link's deflections x from
/// equilibrium (m), both at least 0, and how many samples lie beyond the free travel `ext`
/// or `comp` (infinite where the link has none).
fn largest_travel(ext: f64, comp: f64, x: &[f64]) -> (f64, f64, usize) {
    let (mut up, mut down, mut beyond) = ([0.0f64; LANES], [0.0f64; LANES], [0usize; LANES]);
    let chunks = x.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..LANES {
            let v = c[l];
            up[l] = if v > up[l] { v } else { up[l] };
            down[l] = if -v > down[l] { -v } else { down[l] };
            beyond[l] += (v > ext || -v > comp) as usize;
        }
    }
    let (mut u, mut d, mut b) = (up.iter().fold(0.0f64, |a, &v| a.max(v)), down.iter().fold(0.0f64, |a, &v| a.max(v)), beyond.iter().sum());
    for &v in rest {
        u = u.max(v);
        d = d.max(-v);
        b += (v > ext || -v > comp) as usize;
    }
    (u, d, b)
}

impl TimeRunChecks {
    /// The checks of `model`'s tyres and stops about its static equilibrium `statics`.
    pub fn new(model: &Model, statics: &Statics) -> TimeRunChecks {
        let tyres: Vec<TyreCheck> = tyres(model, statics)
            .map(|(l, st)| TyreCheck {
                link: st.name.clone(),
                static_load_n: -st.force_n,
                min_load_n: f64::INFINITY,
                lift_off_fraction: 0.0,
                unilateral: l.contact == crate::model::LinkContact::Unilateral,
            })
            .collect();
        let travel: Vec<TravelCheck> = stop_links(model, statics)
            .map(|(ext, comp, st)| TravelCheck {
                link: st.name.clone(),
                extension_m: ext,
                compression_m: comp,
                max_extension_m: 0.0,
                max_compression_m: 0.0,
                beyond_fraction: 0.0,
            })
            .collect();
        let outputs: Vec<(String, OutputKind)> =
            tyres.iter().map(|t| (t.link.clone(), OutputKind::Force)).chain(travel.iter().map(|t| (t.link.clone(), OutputKind::Deflection))).collect();
        TimeRunChecks { seen: vec![false; outputs.len()], below: vec![0; tyres.len()], beyond: vec![0; travel.len()], outputs, tyres, travel }
    }

    /// Adds samples of output `index` (of [`TimeRunChecks::outputs`]): a tyre's dynamic force
    /// (N, positive in tension) or a link's deflection from equilibrium (m).
    pub fn push(&mut self, index: usize, block: &[f64]) {
        self.seen[index] = true;
        let nt = self.tyres.len();
        if index < nt {
            let t = &mut self.tyres[index];
            let (min, neg) = lowest_load(t.static_load_n, block);
            t.min_load_n = t.min_load_n.min(min);
            self.below[index] += neg;
        } else {
            let t = &mut self.travel[index - nt];
            let (ext, comp) = (t.extension_m.unwrap_or(f64::INFINITY), t.compression_m.unwrap_or(f64::INFINITY));
            let (up, down, beyond) = largest_travel(ext, comp, block);
            (t.max_extension_m, t.max_compression_m) = (t.max_extension_m.max(up), t.max_compression_m.max(down));
            self.beyond[index - nt] += beyond;
        }
    }

    /// The verdict over a run of `samples` samples.
    pub fn finish(self, statics: &Statics, samples: usize) -> LinearValidity {
        let n = samples.max(1) as f64;
        let nt = self.tyres.len();
        let seen = &self.seen;
        let tyres = self
            .tyres
            .into_iter()
            .zip(&self.below)
            .enumerate()
            .filter(|(i, _)| seen[*i])
            .map(|(_, (t, &b))| TyreCheck { lift_off_fraction: b as f64 / n, ..t })
            .collect();
        let travel = self
            .travel
            .into_iter()
            .zip(&self.beyond)
            .enumerate()
            .filter(|(i, _)| seen[nt + i])
            .map(|(_, (t, &b))| TravelCheck { beyond_fraction: b as f64 / n, ..t })
            .collect();
        finish(Basis::TimeRun, tyres, travel, statics)
    }
}

fn tyres<'a>(model: &'a Model, statics: &'a Statics) -> impl Iterator<Item = (&'a crate::model::Link, &'a crate::model::statics::LinkStatic)> {
    model.links.iter().zip(&statics.links).filter(|(_, st)| st.tyre)
}

/// The links with stops: (extension travel, compression travel) from the equilibrium, m.
fn stop_links<'a>(model: &'a Model, statics: &'a Statics) -> impl Iterator<Item = (Option<f64>, Option<f64>, &'a crate::model::statics::LinkStatic)> {
    model.links.iter().zip(&statics.links).filter_map(|(l, st)| {
        l.stops.map(|s| {
            let (e, c) = s.from_equilibrium(st.deflection_m);
            (e, c, st)
        })
    })
}

fn finish(basis: Basis, tyres: Vec<TyreCheck>, travel: Vec<TravelCheck>, statics: &Statics) -> LinearValidity {
    let bound = match basis {
        Basis::Random => RANDOM_PROBABILITY_BOUND,
        _ => 0.0,
    };
    let mut warnings = Vec::new();
    for t in &tyres {
        if t.lift_off_fraction > bound {
            warnings.push(ValidityWarning::LiftOff { link: t.link.clone(), fraction: t.lift_off_fraction, min_load_n: t.min_load_n, basis, unilateral: t.unilateral });
        }
    }
    for t in &travel {
        if t.beyond_fraction > bound {
            // The side that is passed by more: for a time run the larger excess, else the
            // shorter travel.
            let sides = [("extension", t.extension_m, t.max_extension_m), ("compression", t.compression_m, t.max_compression_m)];
            let (side, stop, travel) = sides
                .iter()
                .filter_map(|&(s, stop, max)| stop.map(|x| (s, x, max)))
                .max_by(|a, b| (a.2 - a.1).total_cmp(&(b.2 - b.1)))
                .unwrap_or(("compression", 0.0, 0.0));
            warnings.push(ValidityWarning::StrokeExceeded { link: t.link.clone(), fraction: t.beyond_fraction, travel_m: travel, stop_m: stop, side, basis });
        }
    }
    warnings.extend(statics.sag_warnings().into_iter().map(ValidityWarning::Sag));
    LinearValidity { basis, tyres, travel, warnings }
}

/// P(X > level) for X normal with mean 0 and standard deviation `sd`: ½·erfc(level/(σ√2)).
pub fn normal_tail(level: f64, sd: f64) -> f64 {
    if !(sd > 0.0) {
        return if level < 0.0 { 1.0 } else { 0.0 };
    }
    if !sd.is_finite() {
        return 0.5;
    }
    0.5 * erfc(level / (sd * std::f64::consts::SQRT_2))
}

/// The complementary error function, to about 1e-12 relative: the power series of erf below
/// |x| = 2, the continued fraction of erfc above.
pub fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.0 {
        // erf x = 2/√π Σ (−1)ⁿ x^{2n+1} / (n!(2n+1)).
        let (mut term, mut sum, x2) = (x, x, x * x);
        for n in 1..200 {
            term *= -x2 / n as f64;
            let add = term / (2 * n + 1) as f64;
            sum += add;
            if add.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        return 1.0 - 2.0 / PI.sqrt() * sum;
    }
    // erfc x = e^{−x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + …)))), by Lentz's method.
    let tiny = 1e-300;
    let (mut f, mut c, mut d) = (x, x, 0.0);
    for n in 1..500 {
        let a = n as f64 / 2.0;
        d = x + a * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = x + a / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-x * x).exp() / PI.sqrt() / f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// erfc against tabulated values (Abramowitz & Stegun 7.1; erfc 3 and 5 from the series).
    #[test]
    fn erfc_matches_tabulated_values() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.4795001221869535),
            (1.0, 0.15729920705028513),
            (2.0, 4.677734981047266e-3),
            (2.5, 4.069_520_174_449_59e-4),
            (3.0, 2.209049699858544e-5),
            (5.0, 1.537459794428035e-12),
            (-1.0, 1.8427007929497148),
        ] {
            let got = erfc(x);
            assert!((got - want).abs() <= 1e-12 * want, "erfc({x}) = {got:e}, want {want:e}");
        }
        // One-sided tails of a unit normal: 1σ, 2σ, 3σ.
        for (k, want) in [(1.0, 0.15865525393145707), (2.0, 0.022_750_131_948_179_21), (3.0, 1.3498980316300946e-3)] {
            assert!((normal_tail(k, 1.0) - want).abs() < 1e-13, "{k}σ");
        }
    }
}
