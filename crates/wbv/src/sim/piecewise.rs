//! Exact simulation of the piecewise-linear model: tyres that leave the road (unilateral
//! links) and seats that hit their end-stops.
//!
//! **Elements.** Each switching element is a gap s, a linear function of the state and the road
//! (m), with a stiffness k and a damping c: its force is φ = k·s + c·ṡ and it is *engaged* while
//! s < 0 and φ < 0 (it touches and pushes). A unilateral tyre is one element: s = δ₀ + δ (its
//! total deflection, δ₀ the static one), φ its total force (preload + dynamic), engaged in the
//! linear model. An end-stop is one element per side: the compression stop s = δ + c_travel, the
//! extension stop s = e_travel − δ, with the bumper's k and c, disengaged at rest. With φ and s
//! both linear, the law is exactly piecewise linear: a bumper with damping leaves the link when
//! its force turns round (it never pulls), and a damped tyre leaves the road when its total force
//! reaches zero, before its spring is unloaded.
//!
//! **Configurations.** A configuration is the set of engaged elements. In each one the model is
//! linear, M q̈ + C_σ q̇ + K_σ q = B_k,σ u + B_c,σ u̇ + f_σ, where the constant f_σ carries
//! gravity: a flying tyre no longer holds its static preload, an engaged stop pushes from its
//! offset. The exact discretisation ([`super::Discrete`], first-order hold, the constant as one
//! more input) is built the first time a configuration is visited and cached.
//!
//! **Switching instants.** The state is stepped on the uniform grid by the configuration's
//! discretisation (modal when it diagonalises, dense otherwise, e.g. with every wheel in the air).
//! Each element's s and ṡ (and s̈ when c > 0) are extra outputs of the same step, so every step
//! shows whether a gap or a force changed sign, or may have dipped across zero and back (the
//! cubic through the step's end values and slopes says so). Such a step is redone from its start
//! on the exact solution: x(τ) = e^{Aτ}x + ∫e^{A(τ−s)}B u(s) ds, as its Taylor series summed to
//! rounding, so every gap and force is a polynomial in τ whose first sign change is bracketed and
//! bisected to 1e-15 of the step. The state is carried across the switch (q and q̇ continuous;
//! p = M q̇ − B_c u re-formed for the new B_c), and the rest of the step runs in the new
//! configuration, switching again if need be. Samples stay on the uniform grid. There is no
//! fixed-step integrator and no smoothing; the only approximation is the one the linear run has,
//! the first-order hold on the road.
//!
//! A sample at a switching instant takes the configuration before the switch. Outputs keep the
//! linear run's convention: displacements from the static equilibrium, link forces dynamic (total
//! minus static; a flying tyre's is minus its preload), accelerations absolute.

use super::discrete::Discrete;
use super::modal::{ModalStepper, Modes};
use super::outputs::{History, OutputWeights};
use super::response::{Columns, RmsPeak, TimeResponse};
use super::stepping::{step_dense, step_modal};
use super::{highest_mode_hz, SimOptions, SAMPLES_PER_HIGHEST_MODE};
use crate::assembly::{LinearSystem, OutputKind, OutputMap, StateSpace};
use crate::cpu::Path;
use crate::error::{Result, WbvError};
use crate::model::{LinkContact, Model, Statics};
use crate::road::RoadInput;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::collections::HashMap;
use std::mem::MaybeUninit;
use std::sync::{Arc, Mutex};
use thiserror::Error;

/// How a configuration's output weights are formed from its output matrix (modal or dense).
type WeightsOf = Box<dyn Fn(&DMatrix<f64>) -> DMatrix<f64>>;

/// Why a piecewise-linear run cannot go on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PiecewiseError {
    /// More switching elements than a configuration mask holds.
    #[error("the model has {0} switching elements (unilateral links and end-stops); wbv simulates at most 64")]
    TooManyElements(usize),
    /// A configuration's highest mode is too fast for the sample rate.
    #[error("with {what} the model's highest mode is at {mode_hz:.1} Hz, and wbv needs {per} samples per period: use --rate {need:.0} or more (the end-stops' bumpers make the model stiffer)")]
    RateTooLow {
        /// Which elements are engaged.
        what: String,
        /// Its highest mode, Hz.
        mode_hz: f64,
        /// Samples per period wbv asks.
        per: f64,
        /// Least rate, Hz.
        need: f64,
    },
    /// Switching without end within one step (a contact that cannot decide).
    #[error("at t = {time_s:.6} s the elements of {links} switched more than {limit} times within one step: the contact chatters; give its bumper or tyre some damping, or sample faster")]
    Chatter {
        /// When, s.
        time_s: f64,
        /// The links involved.
        links: String,
        /// The switch limit per step.
        limit: usize,
    },
    /// The road drives another number of contacts than the model has.
    #[error("the road drives {road} contacts but the model has {model}")]
    Contacts {
        /// Contacts of the road.
        road: usize,
        /// Contacts of the model.
        model: usize,
    },
}

/// Most switches allowed within one step before the run is refused as chattering.
pub const MAX_SWITCHES_PER_STEP: usize = 64;

/// What an element is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// A unilateral link on a road contact (a tyre): engaged while on the road.
    Tyre,
    /// The extension stop of a link (its upper end too far from its lower).
    ExtensionStop,
    /// The compression stop of a link.
    CompressionStop,
}

impl ElementKind {
    /// In words.
    pub fn describe(self) -> &'static str {
        match self {
            ElementKind::Tyre => "tyre contact",
            ElementKind::ExtensionStop => "extension stop",
            ElementKind::CompressionStop => "compression stop",
        }
    }
}

/// One switching element: gap s = sign·δ + offset (m; δ the link's dynamic deflection), force
/// φ = k·s + c·ṡ (N), engaged while s < 0 and φ < 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Element {
    /// What it is.
    pub kind: ElementKind,
    /// Index of its link (model and system order).
    pub link: usize,
    /// Name of its link.
    pub name: String,
    /// +1 (tyre, compression stop) or −1 (extension stop).
    pub sign: f64,
    /// The gap at the static equilibrium, m: the tyre's static deflection δ₀ (negative), a
    /// stop's free travel from the equilibrium (positive).
    pub offset: f64,
    /// Stiffness, N/m.
    pub k: f64,
    /// Damping, N·s/m.
    pub c: f64,
    /// A tyre's static force k·δ₀, N (tension positive, so negative); 0 for a stop.
    pub preload: f64,
    /// Engaged in the linear model (tyres).
    pub default_engaged: bool,
}

/// A time interval during which an element was engaged (a stop) or disengaged (a tyre in the
/// air), s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// The element, by index into [`PiecewiseSimulator::elements`].
    pub element: usize,
    /// Start, s.
    pub start_s: f64,
    /// End, s (the run's end if it was still going).
    pub end_s: f64,
    /// |ṡ| when it started, m/s: a stop's impact speed, a tyre's lift-off speed.
    pub speed_mps: f64,
    /// Whether it started without its gap closing: a damped bumper released by its force while
    /// still compressed and taken up again (the same contact, not an impact), or a damped tyre
    /// that carried nothing for a while without leaving the road.
    pub resumed: bool,
}

/// The flights of one unilateral tyre.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TyreFlights {
    /// The tyre's link.
    pub link: String,
    /// Its static load, N (compression positive).
    pub static_load_n: f64,
    /// How many times it left the road.
    pub flights: usize,
    /// Total time in the air, s.
    pub time_in_air_s: f64,
    /// Fraction of the run in the air, 0–1.
    pub fraction_in_air: f64,
    /// Longest single flight, s.
    pub longest_flight_s: f64,
    /// Lowest load at the samples, N (compression positive): zero when it flew, and otherwise
    /// how close to lifting off it came.
    pub min_load_n: f64,
    /// Largest load at the samples, N.
    pub peak_load_n: f64,
}

/// The impacts on one end-stop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopImpacts {
    /// The link.
    pub link: String,
    /// Which stop.
    pub side: ElementKind,
    /// Free travel from the static equilibrium, m.
    pub travel_m: f64,
    /// Number of impacts (engagements).
    pub impacts: usize,
    /// Impacts per hour of such driving, 1/h.
    pub impacts_per_hour: f64,
    /// Total time on the stop, s.
    pub time_on_stop_s: f64,
    /// Largest bumper force seen at the samples, N (magnitude).
    pub peak_force_n: f64,
    /// Largest speed at which the stop was hit, m/s.
    pub max_impact_speed_mps: f64,
    /// Largest |vertical acceleration| of the seat at the samples while on this stop, m/s²
    /// (the spikes the stop puts into the driver's dose); set by [`NonlinearOutcome::annotate_seat`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_seat_acceleration: Option<f64>,
}

/// What happened in a nonlinear run besides its series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearOutcome {
    /// Duration covered, s (first to last sample).
    pub duration_s: f64,
    /// Every unilateral tyre.
    pub tyres: Vec<TyreFlights>,
    /// Every end-stop.
    pub stops: Vec<StopImpacts>,
    /// Switching instants found.
    pub switches: usize,
    /// Distinct configurations visited.
    pub configurations: usize,
    /// Steps redone on the exact solution (a possible switch found on the grid), of which
    /// some switched and the rest did not.
    pub steps_redone: usize,
    /// Every flight of a tyre and every stay on a stop.
    #[serde(skip)]
    pub intervals: Vec<Interval>,
}

impl NonlinearOutcome {
    /// Fills each stop's [`StopImpacts::peak_seat_acceleration`] from the seat's acceleration
    /// series of `response` (m/s²), where recorded.
    pub fn annotate_seat(&mut self, response: &TimeResponse, seat: &str, elements: &[Element]) {
        let Some(acc) = response.get(seat, OutputKind::Acceleration) else { return };
        let dt = response.dt;
        for (si, stop) in self.stops.iter_mut().enumerate() {
            let e = stop_element(elements, si);
            let mut peak: f64 = 0.0;
            for iv in self.intervals.iter().filter(|iv| Some(iv.element) == e) {
                let (a, b) = ((iv.start_s / dt).floor() as usize, ((iv.end_s / dt).ceil() as usize + 1).min(acc.len()));
                peak = acc[a.min(acc.len())..b].iter().fold(peak, |m, v| m.max(v.abs()));
            }
            stop.peak_seat_acceleration = Some(peak);
        }
    }

    /// The worst tyre's fraction of the run in the air, 0–1 (0 without unilateral tyres).
    pub fn lift_off_fraction(&self) -> f64 {
        self.tyres.iter().map(|t| t.fraction_in_air).fold(0.0, f64::max)
    }

    /// Impacts on every stop together, per hour.
    pub fn impacts_per_hour(&self) -> f64 {
        self.stops.iter().map(|s| s.impacts_per_hour).sum()
    }
}

/// Index into the elements of the `si`-th stop element.
fn stop_element(elements: &[Element], si: usize) -> Option<usize> {
    elements.iter().enumerate().filter(|(_, e)| e.kind != ElementKind::Tyre).nth(si).map(|x| x.0)
}

/// A nonlinear run: the series, as [`super::Simulator::run`] gives them, and the outcome.
#[derive(Debug, Clone)]
pub struct NonlinearRun {
    /// The sampled outputs.
    pub response: TimeResponse,
    /// Flights, impacts, switches.
    pub outcome: NonlinearOutcome,
}

/// A link whose deflection some element watches: its guard rows in a configuration's product.
#[derive(Debug, Clone)]
struct Guard {
    /// The link.
    link: usize,
    /// Whether δ̈ is needed (an element on it has damping).
    second: bool,
    /// First guard row (δ, then δ̇, then δ̈).
    row: usize,
}

/// The stepping of one configuration.
enum Stepper {
    Modal(Box<ModalStepper>),
    Dense(Discrete),
}

/// One configuration, discretised.
struct Config {
    mask: u64,
    stepper: Stepper,
    /// Stepped coordinates per sample.
    width: usize,
    /// Stepped coordinates → x (width × 2n).
    to_x: DMatrix<f64>,
    /// ẋ = A x + B ũ with ũ = [u; 1] (the constant input carries gravity's share).
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    /// B_c of the configuration (n × contacts), to re-form p at a switch.
    bc: DMatrix<f64>,
    /// Output weights on [stepped coordinates, ũ, ũ̇] for every output (columns).
    w: DMatrix<f64>,
    /// Guard rows (δ, δ̇, δ̈ of each watched link) as weights on [stepped coordinates, ũ].
    guard_w: OutputWeights,
    /// Per guard row, its weight on each contact's road slope r (FOH: u̇ within a step).
    guard_r: Vec<Vec<f64>>,
}

/// A prepared piecewise-linear simulation: elements, the configurations met so far, run many
/// times.
pub struct PiecewiseSimulator {
    base: LinearSystem,
    elements: Vec<Element>,
    guards: Vec<Guard>,
    /// Guard of each element.
    element_guard: Vec<usize>,
    /// Rows of the guard product.
    guard_rows: usize,
    map: OutputMap,
    dt: f64,
    n: usize,
    nc: usize,
    default_mask: u64,
    configs: Mutex<HashMap<u64, Arc<Config>>>,
    /// Whether the guard scan judges a whole segment at once where a bound settles it; off
    /// only to check that doing so changes no answer.
    whole_segments: bool,
}

/// Samples a segment is stepped ahead at most; after a switch the segment is short, then
/// doubles (a switch usually follows another soon: a landing after a lift-off).
const BLOCK: usize = 256;
const FIRST_SEGMENT: usize = 16;

impl PiecewiseSimulator {
    /// Prepares the simulation of `model` (assembled as `sys`, at rest in `statics`) at
    /// `rate_hz`. Refuses a rate too low for the stiffest configuration (every stop engaged).
    pub fn new(model: &Model, sys: &LinearSystem, statics: &Statics, rate_hz: f64) -> Result<PiecewiseSimulator> {
        let mut elements = Vec::new();
        for (li, (l, lm)) in model.links.iter().zip(&sys.links).enumerate() {
            let d0 = statics.links[li].deflection_m;
            if l.contact == LinkContact::Unilateral {
                elements.push(Element {
                    kind: ElementKind::Tyre,
                    link: li,
                    name: lm.name.clone(),
                    sign: 1.0,
                    offset: d0,
                    k: l.k,
                    c: l.c,
                    preload: l.k * d0,
                    default_engaged: true,
                });
            }
            if let Some(s) = &l.stops {
                let (ext, comp) = s.from_equilibrium(d0);
                if let Some(c) = comp {
                    elements.push(Element {
                        kind: ElementKind::CompressionStop,
                        link: li,
                        name: lm.name.clone(),
                        sign: 1.0,
                        offset: c,
                        k: s.k,
                        c: s.c,
                        preload: 0.0,
                        default_engaged: false,
                    });
                }
                if let Some(e) = ext {
                    elements.push(Element {
                        kind: ElementKind::ExtensionStop,
                        link: li,
                        name: lm.name.clone(),
                        sign: -1.0,
                        offset: e,
                        k: s.k,
                        c: s.c,
                        preload: 0.0,
                        default_engaged: false,
                    });
                }
            }
        }
        if elements.len() > 64 {
            return Err(PiecewiseError::TooManyElements(elements.len()).into());
        }
        let mut guards: Vec<Guard> = Vec::new();
        let mut element_guard = Vec::new();
        let mut rows = 0;
        for e in &elements {
            let gi = match guards.iter().position(|g| g.link == e.link) {
                Some(g) => g,
                None => {
                    guards.push(Guard { link: e.link, second: false, row: 0 });
                    guards.len() - 1
                }
            };
            guards[gi].second |= e.c > 0.0;
            element_guard.push(gi);
        }
        for g in &mut guards {
            g.row = rows;
            rows += if g.second { 3 } else { 2 };
        }
        let default_mask = elements.iter().enumerate().filter(|(_, e)| e.default_engaged).fold(0u64, |m, (i, _)| m | 1 << i);
        let sim = PiecewiseSimulator {
            base: sys.clone(),
            elements,
            guards,
            element_guard,
            guard_rows: rows,
            map: sys.outputs(),
            dt: 1.0 / rate_hz,
            n: sys.n(),
            nc: sys.contacts.len(),
            default_mask,
            configs: Mutex::new(HashMap::new()),
            whole_segments: true,
        };
        // The stiffest configuration: every tyre on the road and one stop of each link engaged
        // (a link's two stops have the same bumper and never act together).
        let mut stiff = default_mask;
        let mut seen = Vec::new();
        for (i, e) in sim.elements.iter().enumerate() {
            if e.kind != ElementKind::Tyre && !seen.contains(&e.link) {
                stiff |= 1 << i;
                seen.push(e.link);
            }
        }
        let fmax = highest_mode_hz(&sim.system(stiff).0);
        let need = SAMPLES_PER_HIGHEST_MODE * fmax;
        if rate_hz < need {
            return Err(PiecewiseError::RateTooLow { what: sim.describe_mask(stiff), mode_hz: fmax, per: SAMPLES_PER_HIGHEST_MODE, need: need.ceil() }.into());
        }
        Ok(sim)
    }

    /// The switching elements.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The map of every output (names, kinds, units: those of the linear model).
    pub fn output_map(&self) -> &OutputMap {
        &self.map
    }

    /// How many configurations have been discretised so far.
    pub fn configurations_built(&self) -> usize {
        self.configs.lock().map_or(0, |c| c.len())
    }

    fn describe_mask(&self, mask: u64) -> String {
        let on: Vec<String> = self
            .elements
            .iter()
            .enumerate()
            .filter(|(i, e)| e.kind != ElementKind::Tyre && mask >> i & 1 == 1)
            .map(|(_, e)| format!("the {} of '{}'", e.kind.describe(), e.name))
            .collect();
        if on.is_empty() {
            "every tyre on the road".into()
        } else {
            format!("{} engaged", on.join(" and "))
        }
    }

    /// The linear system of configuration `mask` and its constant force f_σ (N, per DOF).
    /// The linear model's own configuration is the assembled system itself, bit for bit.
    fn system(&self, mask: u64) -> (LinearSystem, DVector<f64>) {
        let n = self.n;
        let mut f = DVector::zeros(n);
        if mask == self.default_mask {
            return (self.base.clone(), f);
        }
        let nc = self.nc;
        let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let (mut bk, mut bc) = (DMatrix::zeros(n, nc), DMatrix::zeros(n, nc));
        let engaged = |i: usize| mask >> i & 1 == 1;
        // The links in model order, as assembly sums them; a unilateral link only when engaged.
        for (li, l) in self.base.links.iter().enumerate() {
            let tyre = self.elements.iter().position(|e| e.kind == ElementKind::Tyre && e.link == li);
            if let Some(ti) = tyre {
                if !engaged(ti) {
                    // Gravity's share the tyre held at rest (its preload, k·δ₀, with the gap's
                    // offset δ₀): in the air it holds nothing, so that share is unbalanced.
                    f += &l.a * self.elements[ti].preload;
                    continue;
                }
            }
            add_link(&mut k, &mut c, &mut bk, &mut bc, &l.a, l.contact, l.k, l.c, 1.0);
        }
        for (i, e) in self.elements.iter().enumerate() {
            if e.kind == ElementKind::Tyre || !engaged(i) {
                continue;
            }
            let l = &self.base.links[e.link];
            add_link(&mut k, &mut c, &mut bk, &mut bc, &l.a, l.contact, e.k, e.c, e.sign);
            // φ = k·(sign·δ + offset) + …: the offset's force, on the DOFs through −sign·a.
            f -= &l.a * (e.k * e.sign * e.offset);
        }
        (LinearSystem { k, c, bk, bc, ..self.base.clone() }, f)
    }

    /// The configuration `mask`, discretised on first use.
    fn config(&self, mask: u64) -> Arc<Config> {
        if let Some(c) = self.configs.lock().expect("config cache").get(&mask) {
            return c.clone();
        }
        let built = Arc::new(self.build(mask));
        self.configs.lock().expect("config cache").entry(mask).or_insert(built).clone()
    }

    fn build(&self, mask: u64) -> Config {
        let (n, nc) = (self.n, self.nc);
        let ns = 2 * n;
        let (sys, f) = self.system(mask);
        let ss = sys.state_space();
        // B augmented with the constant input: ṗ gets f_σ.
        let mut b = DMatrix::zeros(ns, nc + 1);
        b.view_mut((0, 0), (ns, nc)).copy_from(&ss.b);
        for i in 0..n {
            b[(n + i, nc)] = f[i];
        }
        let aug = StateSpace { a: ss.a.clone(), b: b.clone() };
        let d = Discrete::new(&aug, self.dt);
        let (stepper, width, weights_of): (Stepper, usize, WeightsOf) = match Modes::new(&ss.a) {
            Some(modes) => {
                let m = ModalStepper::new(modes, &d);
                let width = m.width();
                let m2 = m.clone();
                (Stepper::Modal(Box::new(m)), width, Box::new(move |c: &DMatrix<f64>| m2.output_weights(c)))
            }
            None => (Stepper::Dense(d), ns, Box::new(|c: &DMatrix<f64>| c.transpose())),
        };
        let to_x = weights_of(&DMatrix::identity(ns, ns));
        // Every output: the configuration's own map (velocities through its B_c, accelerations
        // through its K, C and f), with each link's force made the force it carries.
        let mut map = sys.outputs();
        let ny = map.names.len();
        let mut dconst = DVector::zeros(ny);
        let minv = sys.m.clone().try_inverse().expect("validated masses are positive");
        let acc_const = &minv * &f;
        for (i, r) in map.rows_of(OutputKind::Acceleration).enumerate() {
            dconst[r] = acc_const[i];
        }
        if let Some(seat) = &sys.seat_axes {
            for (i, r) in map.seat_axes() {
                dconst[r] = seat.acc[i].dot(&acc_const);
            }
        }
        let nl = self.base.links.len();
        for (i, e) in self.elements.iter().enumerate() {
            let r_force = 3 * n + nl + e.link;
            let engaged = mask >> i & 1 == 1;
            let l = &self.base.links[e.link];
            if e.kind == ElementKind::Tyre {
                if !engaged {
                    map.c.row_mut(r_force).fill(0.0);
                    map.d.row_mut(r_force).fill(0.0);
                    map.e.row_mut(r_force).fill(0.0);
                    dconst[r_force] = -e.preload;
                }
            } else if engaged {
                // Bumper force, tension positive: sign·φ = k·(δ + sign·offset) + c·δ̇.
                let (cd, dd, ed) = link_rate_row(&sys, &minv, &l.a, l.contact);
                for j in 0..n {
                    map.c[(r_force, j)] += e.k * l.a[j];
                }
                for j in 0..ns {
                    map.c[(r_force, j)] += e.c * cd[j];
                }
                for j in 0..nc {
                    let sel = if l.contact == Some(j) { 1.0 } else { 0.0 };
                    map.d[(r_force, j)] += -e.k * sel + e.c * dd[j];
                    map.e[(r_force, j)] += e.c * ed[j];
                }
                dconst[r_force] += e.k * e.sign * e.offset;
            }
        }
        let coef = weights_of(&map.c);
        let mut w = DMatrix::zeros(width + 2 * (nc + 1), ny);
        w.view_mut((0, 0), (width, ny)).copy_from(&coef);
        w.view_mut((width, 0), (nc, ny)).copy_from(&map.d.transpose());
        w.view_mut((width + nc, 0), (1, ny)).copy_from(&dconst.transpose());
        w.view_mut((width + nc + 1, 0), (nc, ny)).copy_from(&map.e.transpose());
        // Guard rows: δ = a·q − e·u, then each derivative along ẋ = A x + B ũ with u̇ = r.
        let mut gc = DMatrix::zeros(self.guard_rows, ns);
        let mut gd = DMatrix::zeros(self.guard_rows, nc + 1);
        let mut guard_r = vec![vec![0.0; nc]; self.guard_rows];
        for g in &self.guards {
            let l = &self.base.links[g.link];
            let mut c = DVector::zeros(ns);
            c.rows_mut(0, n).copy_from(&l.a);
            let mut du = DVector::zeros(nc + 1);
            if let Some(j) = l.contact {
                du[j] = -1.0;
            }
            let mut r = vec![0.0; nc];
            for k in 0..if g.second { 3 } else { 2 } {
                gc.row_mut(g.row + k).copy_from(&c.transpose());
                gd.row_mut(g.row + k).copy_from(&du.transpose());
                guard_r[g.row + k] = r.clone();
                // d/dt (c·x + d·ũ + ρ·r) = c·A x + c·B ũ + d_u·r.
                r = (0..nc).map(|j| du[j]).collect();
                let next_c = ss.a.tr_mul(&c);
                du = b.tr_mul(&c);
                c = next_c;
            }
        }
        let gcoef = weights_of(&gc);
        let guard_w = OutputWeights::new(width + nc + 1, self.guard_rows, |col, row| if col < width { gcoef[(col, row)] } else { gd[(row, col - width)] });
        Config { mask, stepper, width, to_x, a: ss.a, b, bc: sys.bc.clone(), w, guard_w, guard_r }
    }

    /// Runs `samples` steps from rest at the static equilibrium and records the outputs in
    /// `rows` (indices into [`PiecewiseSimulator::output_map`]).
    pub fn run(&self, road: &mut dyn RoadInput, samples: usize, rows: &[usize]) -> Result<NonlinearRun> {
        if road.contacts() != self.nc {
            return Err(PiecewiseError::Contacts { road: road.contacts(), model: self.nc }.into());
        }
        let mut stats = vec![RmsPeak::default(); rows.len()];
        let mut track = Tracker::new(&self.elements);
        // SAFETY: `drive` returns Ok only after writing every sample of every output: each
        // segment's outputs are written for all its accepted samples, and segments tile the run.
        let data = unsafe { Columns::build(rows.len(), samples, |buf, ld| self.drive(road, samples, rows, buf, ld, &mut stats, &mut track)) }?;
        let response = TimeResponse::of_rows(&self.map, rows, self.dt, samples, data, stats);
        let end = (samples.max(1) - 1) as f64 * self.dt;
        let outcome = track.finish(&self.elements, end, self.configurations_built());
        Ok(NonlinearRun { response, outcome })
    }

    #[allow(clippy::too_many_arguments)]
    fn drive(
        &self,
        road: &mut dyn RoadInput,
        samples: usize,
        rows: &[usize],
        data: &mut [MaybeUninit<f64>],
        ld: usize,
        stats: &mut [RmsPeak],
        track: &mut Tracker,
    ) -> Result<()> {
        let (nc, nc1, n) = (self.nc, self.nc + 1, self.n);
        let path = crate::cpu::selected_path();
        let mut u = vec![0.0; nc1 * (BLOCK + 1)];
        let mut ud = vec![0.0; nc1 * (BLOCK + 1)];
        let mut slope = vec![0.0; nc * BLOCK];
        let mut hist: Vec<f64> = Vec::new();
        let gld = BLOCK + 1;
        let mut gbuf = vec![MaybeUninit::new(0.0); self.guard_rows.max(1) * gld];
        let mut weights: HashMap<u64, OutputWeights> = HashMap::new();
        let mut scratch = GapScratch::new();
        let mut cfg = self.config(self.default_mask);
        let mut z: Vec<f64> = Vec::new();
        let mut seg_len = BLOCK;
        let mut k0 = 0;
        while k0 < samples {
            let len = BLOCK.min(samples - k0);
            let stride = len + 1;
            road.fill(k0, self.dt, stride, &mut u[..nc * stride], &mut ud[..nc * stride]);
            u[nc * stride..nc1 * stride].fill(1.0);
            ud[nc * stride..nc1 * stride].fill(0.0);
            for j in 0..nc {
                for i in 0..len {
                    slope[j * len + i] = (u[j * stride + i + 1] - u[j * stride + i]) / self.dt;
                }
            }
            if k0 == 0 {
                // At rest at the static equilibrium: q = 0, q̇ = 0, so p = −B_c u(0); then the
                // configuration the road's first sample puts it in.
                let u0: Vec<f64> = (0..nc).map(|j| u[j * stride]).collect();
                let r0: Vec<f64> = (0..nc).map(|j| slope[j * len]).collect();
                let mut x = DVector::zeros(2 * n);
                for (j, &uj) in u0.iter().enumerate() {
                    for i in 0..n {
                        x[n + i] -= cfg.bc[(i, j)] * uj;
                    }
                }
                let (c, x) = self.settle(cfg, x, &u0, &r0, 0.0, track)?;
                cfg = c;
                z = self.coordinates(&cfg, &x);
            }
            let mut o = 0;
            while o < len {
                let seg = seg_len.min(len - o);
                hist.resize((seg + 1) * cfg.width, 0.0);
                match &cfg.stepper {
                    Stepper::Modal(m) => step_modal(path, m, &mut z, &u[o..], stride, seg, nc1, &mut hist),
                    Stepper::Dense(d) => step_dense(d, &mut z, &u[o..], stride, seg, nc1, &mut hist),
                }
                hist[seg * cfg.width..(seg + 1) * cfg.width].copy_from_slice(&z);
                // Steps whose end is a recorded sample (the last sample's step is not needed).
                let steps = if k0 + o + seg == samples { seg - 1 } else { seg };
                let event = if self.guard_rows > 0 && steps > 0 {
                    let h = History { state: &hist, width: cfg.width, u: &u[o..], ud: &ud[o..], stride, contacts: nc1, len: seg + 1 };
                    cfg.guard_w.apply(path, &h, &mut gbuf, gld);
                    // SAFETY: `apply` wrote rows 0..guard_rows, samples 0..=seg of each.
                    let g = unsafe { std::slice::from_raw_parts(gbuf.as_ptr().cast::<f64>(), gbuf.len()) };
                    self.scan(path, &cfg, g, gld, &slope[o..], len, steps, &mut scratch, track)
                } else {
                    None
                };
                let good = event.map_or(seg, |i| i + 1);
                if !rows.is_empty() {
                    let w = weights.entry(cfg.mask).or_insert_with(|| OutputWeights::new(cfg.width + 2 * nc1, rows.len(), |c, r| cfg.w[(c, rows[r])]));
                    let h = History { state: &hist, width: cfg.width, u: &u[o..], ud: &ud[o..], stride, contacts: nc1, len: good };
                    w.apply(path, &h, &mut data[k0 + o..], ld);
                    for (r, s) in stats.iter_mut().enumerate() {
                        let written = &data[r * ld + k0 + o..r * ld + k0 + o + good];
                        // SAFETY: these `good` values have just been written (`apply`).
                        s.add(unsafe { std::slice::from_raw_parts(written.as_ptr().cast::<f64>(), good) });
                    }
                }
                match event {
                    None => {
                        o += seg;
                        seg_len = (2 * seg_len).min(BLOCK);
                    }
                    Some(i) => {
                        let k = o + i;
                        let x = self.state(&cfg, &hist[i * cfg.width..(i + 1) * cfg.width]);
                        let u0: Vec<f64> = (0..nc).map(|j| u[j * stride + k]).collect();
                        let r0: Vec<f64> = (0..nc).map(|j| slope[j * len + k]).collect();
                        let t0 = (k0 + k) as f64 * self.dt;
                        track.redone += 1;
                        match self.resolve_step(cfg.clone(), x, &u0, &r0, t0, track)? {
                            Some((c, x1)) => {
                                cfg = c;
                                z = self.coordinates(&cfg, &x1);
                                seg_len = FIRST_SEGMENT;
                            }
                            // A false alarm: the stepped state at the next sample stands.
                            None => z.copy_from_slice(&hist[(i + 1) * cfg.width..(i + 2) * cfg.width]),
                        }
                        o = k + 1;
                    }
                }
            }
            k0 += len;
        }
        Ok(())
    }

    /// The first step among `steps` of a segment in which some element may switch (its gap or
    /// force changes sign, or may cross zero and back), from the guard rows `g` (row r of
    /// sample i at `g[r·gld + i]`); tracks the bumpers' peak forces of the steps before it.
    #[allow(clippy::too_many_arguments)]
    fn scan(
        &self,
        path: Path,
        cfg: &Config,
        g: &[f64],
        gld: usize,
        slope: &[f64],
        slope_ld: usize,
        steps: usize,
        scratch: &mut GapScratch,
        track: &mut Tracker,
    ) -> Option<usize> {
        let h = self.dt;
        let mut first = steps;
        for (ei, e) in self.elements.iter().enumerate() {
            let gd = &self.guards[self.element_guard[ei]];
            let r0 = gd.row;
            let engaged = cfg.mask >> ei & 1 == 1;
            let (d0, d1) = (&g[r0 * gld..], &g[(r0 + 1) * gld..]);
            let d2 = if e.c > 0.0 { &g[(r0 + 2) * gld..] } else { d1 };
            let (rc1, rc2) = (&cfg.guard_r[r0 + 1], &cfg.guard_r[(r0 + 2).min(cfg.guard_r.len() - 1)]);
            // A link off the road (the seat's) has no weight on the slopes: its terms are zero,
            // not summed.
            let (z1, z2) = (rc1.iter().all(|&c| c == 0.0), rc2.iter().all(|&c| c == 0.0));
            let rterm = |rc: &[f64], zero: bool, i: usize| -> f64 {
                if zero {
                    0.0
                } else {
                    rc.iter().enumerate().map(|(j, c)| c * slope[j * slope_ld + i]).sum()
                }
            };
            let (sg, off) = (e.sign, e.offset);
            let tol = 1e-12 * (off.abs() + 1e-6);
            let ftol = tol * e.k;
            let (mut peak, mut low) = (0.0f64, f64::INFINITY);
            // The whole segment at once where a bound settles it: an element that is off, or
            // on and undamped, switches only where its gap s crosses zero, and the step-by-step
            // test below passes a step when its cubic stays on the right side, which it does
            // whenever every step's values are clear of zero by h/4·(max|ṡ| + max|Δs|/h), the
            // most the cubic may leave its chord. So if the segment's extreme gap is that far
            // on the right side, no step would be suspect: skipping them changes no answer (a
            // relative margin of 1e-9 covers the rounding of the step test's own bound).
            if self.whole_segments && first > 0 && (!engaged || e.c == 0.0) {
                let x = gap_extremes(path, d0, d1, rc1, z1, slope, slope_ld, sg, off, first, scratch);
                let reach = 0.25 * h * (x.rate + x.jump / h) * (1.0 + 1e-9);
                let worst = if engaged { x.max() } else { -x.min() };
                if worst + reach + 1e-9 * worst.abs() < tol {
                    if engaged {
                        // The force's extremes over the steps' starts, as the step test takes
                        // them: −k·s_i.
                        track.peak_force[ei] = track.peak_force[ei].max(-e.k * x.min_start);
                        track.low_force[ei] = track.low_force[ei].min(-e.k * x.max_start);
                    }
                    continue;
                }
            }
            for i in 0..first {
                let r1 = rterm(rc1, z1, i);
                let (sa, sb) = (sg * d0[i] + off, sg * d0[i + 1] + off);
                let (va, vb) = (sg * (d1[i] + r1), sg * (d1[i + 1] + r1));
                let suspect = if e.c > 0.0 {
                    // The force's values and slopes, formed only where they are read.
                    let force = || {
                        let r2 = rterm(rc2, z2, i);
                        let (aa, ab) = (sg * (d2[i] + r2), sg * (d2[i + 1] + r2));
                        let (fa, fb) = (e.k * sa + e.c * va, e.k * sb + e.c * vb);
                        let (fva, fvb) = (e.k * va + e.c * aa, e.k * vb + e.c * ab);
                        (fa, fva, fb, fvb)
                    };
                    if engaged {
                        let (fa, fva, fb, fvb) = force();
                        (peak, low) = (peak.max(-fa), low.min(-fa));
                        // Leaves when its gap opens or its force turns round.
                        exceeds(sa, va, sb, vb, h, tol) || exceeds(fa, fva, fb, fvb, h, ftol)
                    } else {
                        // Engages when both gap and force are negative.
                        exceeds(-sa, -va, -sb, -vb, h, tol) && {
                            let (fa, fva, fb, fvb) = force();
                            exceeds(-fa, -fva, -fb, -fvb, h, ftol)
                        }
                    }
                } else if engaged {
                    (peak, low) = (peak.max(-e.k * sa), low.min(-e.k * sa));
                    exceeds(sa, va, sb, vb, h, tol)
                } else {
                    exceeds(-sa, -va, -sb, -vb, h, tol)
                };
                if suspect {
                    first = i;
                    break;
                }
            }
            track.peak_force[ei] = track.peak_force[ei].max(peak);
            track.low_force[ei] = track.low_force[ei].min(low);
        }
        (first < steps).then_some(first)
    }

    /// The dense state x of stepped coordinates `z` of `cfg`.
    fn state(&self, cfg: &Config, z: &[f64]) -> DVector<f64> {
        cfg.to_x.tr_mul(&DVector::from_column_slice(z))
    }

    /// The stepped coordinates of x in `cfg`.
    fn coordinates(&self, cfg: &Config, x: &DVector<f64>) -> Vec<f64> {
        match &cfg.stepper {
            Stepper::Modal(m) => m.coordinates(x),
            Stepper::Dense(_) => x.iter().copied().collect(),
        }
    }

    /// Puts x at time `t` (road u, slope r) into the configuration its gaps and forces say,
    /// switching as often as needed (each switch re-forms p for the new B_c).
    fn settle(&self, mut cfg: Arc<Config>, mut x: DVector<f64>, u: &[f64], r: &[f64], t: f64, track: &mut Tracker) -> Result<(Arc<Config>, DVector<f64>)> {
        for _ in 0..MAX_SWITCHES_PER_STEP {
            let p = Taylor::new(&cfg, &x, u, r, 0.0);
            let mask = self.indicators(cfg.mask, &p, u, r, 0.0);
            if mask == cfg.mask {
                return Ok((cfg, x));
            }
            let next = self.config(mask);
            self.switch(&cfg, &next, &mut x, u, &p, 0.0, t, track);
            cfg = next;
        }
        Err(self.chatter(t, cfg.mask))
    }

    fn chatter(&self, t: f64, mask: u64) -> WbvError {
        let mut links: Vec<String> = self.elements.iter().enumerate().filter(|(i, _)| mask >> i & 1 == 1).map(|(_, e)| format!("'{}'", e.name)).collect();
        links.dedup();
        PiecewiseError::Chatter { time_s: t, links: links.join(", "), limit: MAX_SWITCHES_PER_STEP }.into()
    }

    /// Redoes the step from `t0` (state x in `cfg`, road u at its start and slope r) on the exact
    /// solution: finds each switching instant, switches, goes on to the step's end. `None` when
    /// nothing switches (the stepped state stands).
    fn resolve_step(
        &self,
        mut cfg: Arc<Config>,
        mut x: DVector<f64>,
        u0: &[f64],
        r: &[f64],
        t0: f64,
        track: &mut Tracker,
    ) -> Result<Option<(Arc<Config>, DVector<f64>)>> {
        let h = self.dt;
        let mut tau = 0.0;
        let mut switched = false;
        let mut switches = 0;
        // Pieces of the step: one per switch, more where the series needs a shorter span.
        for _ in 0..100 * MAX_SWITCHES_PER_STEP {
            if switches > MAX_SWITCHES_PER_STEP {
                break;
            }
            let u: Vec<f64> = (0..self.nc).map(|j| u0[j] + r[j] * tau).collect();
            let (p, span) = Taylor::converged(&cfg, &x, &u, r, h - tau);
            let now = self.indicators(cfg.mask, &p, &u, r, 0.0);
            if now != cfg.mask {
                let next = self.config(now);
                self.switch(&cfg, &next, &mut x, &u, &p, 0.0, t0 + tau, track);
                cfg = next;
                switched = true;
                switches += 1;
                continue;
            }
            match self.first_switch(&cfg, &p, &u, r, span) {
                Some((t, mask)) => {
                    let next = self.config(mask);
                    let mut xt = p.state(t);
                    let ut: Vec<f64> = (0..self.nc).map(|j| u[j] + r[j] * t).collect();
                    self.switch(&cfg, &next, &mut xt, &ut, &p, t, t0 + tau + t, track);
                    x = xt;
                    cfg = next;
                    tau += t;
                    switched = true;
                    switches += 1;
                }
                None => {
                    x = p.state(span);
                    tau += span;
                    if tau >= h * (1.0 - 1e-15) {
                        return Ok(switched.then_some((cfg, x)));
                    }
                }
            }
        }
        Err(self.chatter(t0 + tau, cfg.mask))
    }

    /// Moves x from `from` to `to` at a switch (q, q̇ continuous: p += (B_c,from − B_c,to)·u) and
    /// records which elements changed, at time `t` s; `p` is the solution in `from` about the
    /// switch and `at` the instant within it.
    #[allow(clippy::too_many_arguments)]
    fn switch(&self, from: &Config, to: &Config, x: &mut DVector<f64>, u: &[f64], p: &Taylor, at: f64, t: f64, track: &mut Tracker) {
        let n = self.n;
        for (j, &uj) in u.iter().enumerate().take(self.nc) {
            for i in 0..n {
                x[n + i] += (from.bc[(i, j)] - to.bc[(i, j)]) * uj;
            }
        }
        let changed = from.mask ^ to.mask;
        for (i, e) in self.elements.iter().enumerate() {
            if changed >> i & 1 == 1 {
                let l = &self.base.links[e.link];
                let speed = e.sign * p.link_rate(l, at, r_of(l, p));
                let gap = eval(&self.gap_poly(e, p, &p.u, &p.r), at);
                // Engaged with its gap well closed: a resumed contact. Released with its gap
                // still closed (a damped tyre): it carries nothing but has not left the road.
                let closed = gap < -1e-9 * (e.offset.abs() + 1e-6);
                track.switch(i, to.mask >> i & 1 == 1, t, speed.abs(), closed);
            }
        }
        track.switches += 1;
    }

    /// The configuration that the gaps and forces of solution `p` say at τ (just after it, where
    /// a value is within rounding of zero: its first non-vanishing derivative decides).
    fn indicators(&self, mask: u64, p: &Taylor, u: &[f64], r: &[f64], tau: f64) -> u64 {
        let mut out = mask;
        for (i, e) in self.elements.iter().enumerate() {
            let s = self.gap_poly(e, p, u, r);
            let on = self.engaged_after(e, &s, tau);
            out = if on { out | 1 << i } else { out & !(1 << i) };
        }
        out
    }

    /// Whether element `e` is engaged just after τ, from its gap polynomial.
    fn engaged_after(&self, e: &Element, s: &[f64], tau: f64) -> bool {
        let tol = 1e-12 * (e.offset.abs() + 1e-6);
        let neg = |poly: &[f64], tol: f64| sign_after(poly, tau, tol) < 0.0;
        let gap = neg(s, tol);
        if e.c == 0.0 {
            return gap;
        }
        gap && neg(&force_poly(e, s), tol * e.k)
    }

    /// Coefficients of the gap s(τ) = sign·(a·q(τ) − e·u(τ)) + offset of element `e`.
    fn gap_poly(&self, e: &Element, p: &Taylor, u: &[f64], r: &[f64]) -> Vec<f64> {
        let l = &self.base.links[e.link];
        let mut s: Vec<f64> = p.on_displacements(&l.a).map(|d| e.sign * d).collect();
        if s.len() < 2 {
            s.resize(2, 0.0);
        }
        s[0] += e.offset;
        if let Some(j) = l.contact {
            s[0] -= e.sign * u[j];
            s[1] -= e.sign * r[j];
        }
        s
    }

    /// The first instant in (0, span] at which the configuration changes, and the new one.
    fn first_switch(&self, cfg: &Config, p: &Taylor, u: &[f64], r: &[f64], span: f64) -> Option<(f64, u64)> {
        let polys: Vec<Vec<Vec<f64>>> = self
            .elements
            .iter()
            .map(|e| {
                let s = self.gap_poly(e, p, u, r);
                if e.c > 0.0 {
                    let f = force_poly(e, &s);
                    vec![s, f]
                } else {
                    vec![s]
                }
            })
            .collect();
        let mut start = 0.0;
        loop {
            let mut best: Option<f64> = None;
            for (e, fs) in self.elements.iter().zip(&polys) {
                for (k, f) in fs.iter().enumerate() {
                    let tol = 1e-12 * (e.offset.abs() + 1e-6) * if k == 1 { e.k } else { 1.0 };
                    // A gap or force that provably stays clear of zero over the whole span has
                    // no root for the search to find: skip the search (its answer is None).
                    if clear_of_zero(f, span, tol) {
                        continue;
                    }
                    if let Some(t) = first_root(f, start, best.unwrap_or(span), tol) {
                        best = Some(best.map_or(t, |b: f64| b.min(t)));
                    }
                }
            }
            let t = best?;
            let mask = self.indicators(cfg.mask, p, u, r, t);
            if mask != cfg.mask {
                return Some((t, mask));
            }
            // A root that changes nothing (a force crossing while its gap is open): go past it.
            start = t;
            if start >= span {
                return None;
            }
        }
    }
}

/// Adds a spring k and damper c along gradient `sign·a` (on contact `contact`) to the matrices.
#[allow(clippy::too_many_arguments)]
fn add_link(
    k: &mut DMatrix<f64>,
    c: &mut DMatrix<f64>,
    bk: &mut DMatrix<f64>,
    bc: &mut DMatrix<f64>,
    a: &DVector<f64>,
    contact: Option<usize>,
    kl: f64,
    cl: f64,
    _sign: f64,
) {
    // sign² = 1: the same matrices whichever way the gap is measured.
    let n = a.len();
    let aat = a * a.transpose();
    *k += kl * &aat;
    *c += cl * &aat;
    if let Some(j) = contact {
        for i in 0..n {
            bk[(i, j)] += kl * a[i];
            bc[(i, j)] += cl * a[i];
        }
    }
}

/// A link's δ̇ = a·M⁻¹(p + B_c u) − e·u̇ as (row on x, weights on u, weights on u̇).
fn link_rate_row(sys: &LinearSystem, minv: &DMatrix<f64>, a: &DVector<f64>, contact: Option<usize>) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let n = sys.n();
    let nc = sys.contacts.len();
    let am = minv.tr_mul(a);
    let mut cx = DVector::zeros(2 * n);
    cx.rows_mut(n, n).copy_from(&am);
    let du = sys.bc.tr_mul(&am);
    let mut de = DVector::zeros(nc);
    if let Some(j) = contact {
        de[j] = -1.0;
    }
    (cx, du, de)
}

/// The road slope the link sees, for its rate: r of its contact (0 on a body).
fn r_of(_l: &crate::assembly::LinkMap, p: &Taylor) -> f64 {
    _l.contact.map_or(0.0, |j| p.r[j])
}

/// φ = k·s + c·ṡ as a polynomial, from the gap's.
fn force_poly(e: &Element, s: &[f64]) -> Vec<f64> {
    let mut f: Vec<f64> = s.iter().map(|v| e.k * v).collect();
    for j in 1..s.len() {
        f[j - 1] += e.c * j as f64 * s[j];
    }
    f
}

/// Horner: Σ p_j t^j.
fn eval(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

/// Σ j·p_j t^{j−1}.
fn eval_d(p: &[f64], t: f64) -> f64 {
    p.iter().enumerate().skip(1).rev().fold(0.0, |acc, (j, c)| acc * t + j as f64 * c)
}

/// Whether polynomial p (in τ ≥ 0) keeps the sign of p(0), more than `tol` from zero, at every
/// τ in [0, span] as [`eval`] computes it: |p₀| exceeds Σ_{j≥1}|p_j|·span^j (the most the other
/// terms can move it, span widened by 1e-12 for the rounding of the search's abscissae), the
/// tolerance, and a margin of 1e-10 of Σ|p_j|·span^j for Horner's rounding (at most about
/// 2·degree·ε of it). Then every value a search in [0, span] computes has p₀'s sign and exceeds
/// the tolerance, so [`first_root`] over any part of the span finds nothing: skipping it changes
/// no answer.
fn clear_of_zero(p: &[f64], span: f64, tol: f64) -> bool {
    let Some((&p0, rest)) = p.split_first() else {
        return false;
    };
    let s = span * (1.0 + 1e-12);
    // A span beyond 1 s would let Horner's underflow grow; no step is that long in practice.
    if s.is_nan() || s > 1.0 {
        return false;
    }
    // Σ_{j≥1}|p_j|·s^j by Horner on the magnitudes (relative rounding within the margin,
    // underflow only ever below 1e-300 absolute).
    let moved = s * rest.iter().rev().fold(0.0, |acc, c| acc * s + c.abs());
    // NaN or infinite terms compare false: no skip.
    p0.abs() - moved > tol + 1e-10 * (p0.abs() + moved)
}

/// The sign of p just after t: of p(t), or where |p(t)| ≤ tol of its first derivative that
/// is not negligible.
fn sign_after(p: &[f64], t: f64, tol: f64) -> f64 {
    let v = eval(p, t);
    if v.abs() > tol {
        return v.signum();
    }
    // Derivatives of increasing order, each scaled by a step's worth of time so they compare
    // with the value's tolerance.
    // Each derivative in place on a copy (on the stack for the usual lengths): the same
    // coefficients, j·d_j, as a derivative formed anew.
    let mut store = [0.0f64; 48];
    let mut heap = Vec::new();
    let d: &mut [f64] = if p.len() <= store.len() {
        let d = &mut store[..p.len()];
        d.copy_from_slice(p);
        d
    } else {
        heap.extend_from_slice(p);
        &mut heap
    };
    let mut len = d.len();
    for _ in 0..4 {
        if len <= 1 {
            break;
        }
        for j in 1..len {
            d[j - 1] = j as f64 * d[j];
        }
        len -= 1;
        let dv = eval(&d[..len], t);
        if dv != 0.0 {
            return dv.signum();
        }
    }
    if v == 0.0 {
        1.0
    } else {
        v.signum()
    }
}

/// The first τ in (a, b] where polynomial f changes sign (past its tolerance), by bracketing
/// and bisection; sub-intervals where the cubic through the end values and slopes may dip
/// across zero are split.
fn first_root(f: &[f64], a: f64, b: f64, tol: f64) -> Option<f64> {
    // Sixteen pieces in order, so that a bracket holds one crossing, and the first one. The
    // values and slopes at the pieces' ends are each formed once (a piece shares its ends
    // with its neighbours).
    const PIECES: usize = 16;
    if b <= a {
        return None;
    }
    let x: [f64; PIECES + 1] = std::array::from_fn(|k| if k == PIECES { b } else { a + (b - a) * k as f64 / PIECES as f64 });
    let v: [f64; PIECES + 1] = std::array::from_fn(|k| eval(f, x[k]));
    let d: [f64; PIECES + 1] = std::array::from_fn(|k| eval_d(f, x[k]));
    (0..PIECES).find_map(|k| root_of_piece(f, (x[k], v[k], d[k]), (x[k + 1], v[k + 1], d[k + 1]), tol, 0))
}

/// The first sign change of f in the piece (a, b], from f's value and slope at each end (as
/// [`eval`] and [`eval_d`] give them): a bracket is bisected; a piece whose cubic through those
/// values and slopes may dip across zero is split in two, the first half searched first.
fn root_of_piece(f: &[f64], (a, fa, da): (f64, f64, f64), (b, fb, db): (f64, f64, f64), tol: f64, depth: usize) -> Option<f64> {
    if b <= a {
        return None;
    }
    // The sign just after a: of f(a) unless it is within the tolerance of zero.
    let sa = if fa.abs() > tol { fa.signum() } else { sign_after(f, a, tol) };
    if fb.abs() > tol && fb.signum() != sa {
        return Some(bisect(f, a, b, sa));
    }
    // Just after a switch, f starts within its tolerance of zero and the dip test cannot pass
    // the piece: it would split down to the last level. Where f leaves zero towards sa fast
    // enough that no curvature can bring it back within the piece, nothing is there to find.
    if fa.abs() <= tol && leaves_zero(f, a, b, sa, fa, da, tol) {
        return None;
    }
    // Splitting stops at 2⁻²⁴ of the piece (about 4e-9 of the span searched): two crossings
    // closer than that are one touch of no duration, and a value within tolerance of zero at
    // an end (a switch just made) would otherwise split both halves down to the last level
    // and grow the search exponentially.
    if depth >= 24 {
        return None;
    }
    let dip = {
        let h = b - a;
        let m = (fb - fa) / h;
        // The cubic Hermite differs from the chord by at most h/4·max|f' − m|.
        let bound = 0.25 * h * (da - m).abs().max((db - m).abs());
        let lo = if sa > 0.0 { fa.min(fb) } else { -fa.max(fb) };
        lo <= bound + tol
    };
    if !dip {
        return None;
    }
    let mid = 0.5 * (a + b);
    let at_mid = (mid, eval(f, mid), eval_d(f, mid));
    root_of_piece(f, (a, fa, da), at_mid, tol, depth + 1).or_else(|| root_of_piece(f, at_mid, (b, fb, db), tol, depth + 1))
}

/// Whether f, within `tol` of zero at a (value fa, slope da) with sign `sa` just after it, keeps
/// sa·f > −tol on all of (a, b]: by Taylor's theorem about a, sa·f(τ) ≥ sa·fa + sa·da·(τ − a) −
/// ½·M₂·(τ − a)², M₂ bounding |f''| on [a, b] (Σ j(j−1)|c_j|·B^{j−2}, B = max(|a|, |b|)), so it
/// holds when sa·fa ≥ −tol/2 and sa·da ≥ ½·M₂·(b − a). The half tolerance left over is many
/// orders above the rounding of any value the search computes (about 1e-16 of the gap), so no
/// computed value there would cross: skipping the piece changes no answer.
fn leaves_zero(f: &[f64], a: f64, b: f64, sa: f64, fa: f64, da: f64, tol: f64) -> bool {
    let big = a.abs().max(b.abs());
    if !(big <= 1.0) || sa * fa < -0.5 * tol {
        return false;
    }
    // Σ_{j≥2} j(j−1)|c_j|·B^{j−2} by Horner on the magnitudes.
    let m2 = f.iter().enumerate().skip(2).rev().fold(0.0, |acc, (j, c)| acc * big + (j * (j - 1)) as f64 * c.abs());
    // NaN compares false: no skip.
    sa * da > 0.5 * m2 * (b - a) * (1.0 + 1e-9)
}

/// Bisection of a sign change of f in (a, b] (sign `sa` just after a) to 1e-15 of the interval
/// and the last ulp: the upper end, just past the root.
fn bisect(f: &[f64], mut a: f64, mut b: f64, sa: f64) -> f64 {
    let width = b - a;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b || b - a <= 1e-15 * width {
            break;
        }
        if eval(f, m).signum() == sa || eval(f, m) == 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    b
}

/// Extremes of an element's gap over the steps of a segment: what the segment-wide test of
/// [`PiecewiseSimulator::scan`] reads.
struct GapExtremes {
    /// Smallest and largest s_i over the steps' starts, i < steps, m.
    min_start: f64,
    max_start: f64,
    /// The gap at the segment's end, s_steps, m.
    last: f64,
    /// Largest |ṡ| at either end of a step (the step's own road slope at both), m/s.
    rate: f64,
    /// Largest |s_{i+1} − s_i|, m.
    jump: f64,
}

impl GapExtremes {
    /// Smallest s_i, i = 0..=steps, m.
    fn min(&self) -> f64 {
        self.min_start.min(self.last)
    }

    /// Largest s_i, i = 0..=steps, m.
    fn max(&self) -> f64 {
        self.max_start.max(self.last)
    }
}

/// The arrays [`gap_extremes`] fills, one block long, kept between calls.
struct GapScratch {
    s: Vec<f64>,
    r: Vec<f64>,
}

impl GapScratch {
    fn new() -> GapScratch {
        GapScratch { s: vec![0.0; BLOCK + 1], r: vec![0.0; BLOCK] }
    }
}

/// Lanes of [`gap_extremes`]: eight (two AVX2 registers), so that its loops vectorise.
const GAP_LANES: usize = 8;

crate::cpu::multiversion! {
    /// [`GapExtremes`] of the gap s_i = sign·δ_i + offset and rate ṡ = sign·(δ̇ + Σ_j ρ_j·r_j) over
    /// steps 0..steps, δ and δ̇ the guard rows `d0`, `d1`, ρ the rate's weights `rho` on the
    /// road slopes r (`slope[j·slope_ld + i]`; none when `no_slope`). Eight steps at a time, so
    /// that the lanes vectorise; a NaN is passed over (`f64::min`), as the step test passes it.
    fn gap_extremes(d0: &[f64], d1: &[f64], rho: &[f64], no_slope: bool, slope: &[f64], slope_ld: usize, sign: f64, offset: f64, steps: usize, scratch: &mut GapScratch) -> GapExtremes {
        const L: usize = GAP_LANES;
        // Comparisons with the accumulator second (`a < m ? a : m`): one vector instruction
        // each, and a NaN a keeps m, as f64::min does.
        let lo = |a: f64, m: f64| if a < m { a } else { m };
        let hi = |a: f64, m: f64| if a > m { a } else { m };
        // Plain passes over short arrays (a segment is at most a block), each of which
        // vectorises: the gaps s_i, each step's road-slope term r_i = Σ_j ρ_j·slope_j[i] (zero
        // where there is none: |ṡ| is the same whether a zero is added or not), then the
        // extremes in L lanes.
        let (s, r) = (&mut scratch.s[..=steps], &mut scratch.r[..steps]);
        for (si, d) in s.iter_mut().zip(&d0[..=steps]) {
            *si = sign * d + offset;
        }
        let no_slope = no_slope || rho.is_empty();
        if !no_slope {
            for (ri, sl) in r.iter_mut().zip(&slope[..steps]) {
                *ri = rho[0] * sl;
            }
            for (j, c) in rho.iter().enumerate().skip(1) {
                for (ri, sl) in r.iter_mut().zip(&slope[j * slope_ld..j * slope_ld + steps]) {
                    *ri += c * sl;
                }
            }
        }
        let whole = steps - steps % L;
        let (mut mn, mut mx, mut rate, mut jump) = ([f64::INFINITY; L], [f64::NEG_INFINITY; L], [0.0f64; L], [0.0f64; L]);
        for i0 in (0..whole).step_by(L) {
            let x = &s[i0..i0 + L];
            for l in 0..L {
                mn[l] = lo(x[l], mn[l]);
                mx[l] = hi(x[l], mx[l]);
            }
        }
        for i0 in (0..whole).step_by(L) {
            let (a, b) = (&s[i0..i0 + L], &s[i0 + 1..i0 + 1 + L]);
            for l in 0..L {
                jump[l] = hi((b[l] - a[l]).abs(), jump[l]);
            }
        }
        // |ṡ| at both ends of each step, with the step's own slope term.
        for i0 in (0..whole).step_by(L) {
            let (a, b) = (&d1[i0..i0 + L], &d1[i0 + 1..i0 + 1 + L]);
            if no_slope {
                for l in 0..L {
                    rate[l] = hi(b[l].abs(), hi(a[l].abs(), rate[l]));
                }
            } else {
                let q = &r[i0..i0 + L];
                for l in 0..L {
                    rate[l] = hi((sign * (b[l] + q[l])).abs(), hi((sign * (a[l] + q[l])).abs(), rate[l]));
                }
            }
        }
        let (lt, gt) = (f64::min, f64::max);
        let (mut min_start, mut max_start) = (mn.iter().fold(f64::INFINITY, |a, &x| lt(x, a)), mx.iter().fold(f64::NEG_INFINITY, |a, &x| gt(x, a)));
        let (mut v, mut dj) = (rate.iter().fold(0.0, |a, &x| gt(x, a)), jump.iter().fold(0.0, |a, &x| gt(x, a)));
        for i in whole..steps {
            let q = if no_slope { 0.0 } else { r[i] };
            let (va, vb) = (sign * (d1[i] + q), sign * (d1[i + 1] + q));
            (min_start, max_start, v, dj) = (lt(s[i], min_start), gt(s[i], max_start), gt(gt(va.abs(), vb.abs()), v), gt((s[i + 1] - s[i]).abs(), dj));
        }
        GapExtremes { min_start, max_start, last: s[steps], rate: v, jump: dj }
    }
}

/// Whether the cubic through values fa, fb and slopes va, vb at the ends of a step of length h
/// rises above `level` anywhere in it: a chord bound first, the cubic's maximum only when the
/// bound does not settle it.
fn exceeds(fa: f64, va: f64, fb: f64, vb: f64, h: f64, level: f64) -> bool {
    if fa > level || fb > level {
        return true;
    }
    let m = (fb - fa) / h;
    // The cubic Hermite differs from the chord by at most h/4·max|f' − m|.
    let bound = 0.25 * h * (va - m).abs().max((vb - m).abs());
    if fa.max(fb) + bound <= level {
        return false;
    }
    // p(t) = fa + va·t + c2·t² + c3·t³; its interior critical points.
    let c2 = (3.0 * m - 2.0 * va - vb) / h;
    let c3 = (va + vb - 2.0 * m) / (h * h);
    let p = |t: f64| fa + t * (va + t * (c2 + t * c3));
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, va);
    let mut roots = [f64::NAN; 2];
    if qa.abs() <= 1e-300 {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            let q = -0.5 * (qb + qb.signum() * sq);
            roots = [q / qa, if q != 0.0 { qc / q } else { f64::NAN }];
        }
    }
    roots.iter().any(|&t| t > 0.0 && t < h && p(t) > level)
}

/// The exact solution of one configuration from a state, as its Taylor series:
/// x(τ) = Σ c_j τ^j with c_0 = x, c_1 = A x + B ũ, c_2 = (A c_1 + B ṙ)/2, c_j = A c_{j−1}/j
/// (ũ = [u; 1], the road ramping at slope r within the step), summed until the terms fall
/// below rounding for the span asked.
struct Taylor {
    /// The terms c_j one after another: c_j at `c[j·ns..(j + 1)·ns]`.
    c: Vec<f64>,
    ns: usize,
    /// The road at τ = 0 and its slope, m and m/s.
    u: Vec<f64>,
    r: Vec<f64>,
}

crate::cpu::multiversion! {
    /// y = A·x for a column-major A, column by column as nalgebra's product sums it (a multiply,
    /// then an add: never fused, so every CPU path gives the same bits), so that the series is
    /// the one its matrix products gave, without allocating a vector per term.
    fn mat_vec(a: &DMatrix<f64>, x: &[f64], y: &mut [f64]) -> () {
        let n = a.nrows();
        for (k, col) in a.as_slice().chunks_exact(n).enumerate() {
            let xk = x[k];
            if k == 0 {
                for (yi, &ai) in y.iter_mut().zip(col) {
                    *yi = ai * xk;
                }
            } else {
                for (yi, &ai) in y.iter_mut().zip(col) {
                    *yi += ai * xk;
                }
            }
        }
    }
}

/// The largest |v_i| of a term's half (eight values for the half car): inline, where
/// [`super::response::peak`] would dispatch per call to a lane kernel made for long series.
fn abs_max(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

impl Taylor {
    /// The series from x with road u and slope r, its terms taken until they vanish for τ up
    /// to `span` (at least the first three).
    fn new(cfg: &Config, x: &DVector<f64>, u: &[f64], r: &[f64], span: f64) -> Taylor {
        Taylor::series(cfg, x, u, r, span).0
    }

    /// The series and the span (≤ `span`, halved as needed) over which it converged.
    fn converged(cfg: &Config, x: &DVector<f64>, u: &[f64], r: &[f64], span: f64) -> (Taylor, f64) {
        let mut s = span;
        loop {
            let (t, ok) = Taylor::series(cfg, x, u, r, s);
            if ok || s < 1e-12 * span {
                return (t, s);
            }
            s *= 0.5;
        }
    }

    fn series(cfg: &Config, x: &DVector<f64>, u: &[f64], r: &[f64], span: f64) -> (Taylor, bool) {
        let nc = u.len();
        let ns = x.len();
        let n = ns / 2;
        let path = crate::cpu::selected_path();
        let mut ut = vec![0.0; nc + 1];
        ut[..nc].copy_from_slice(u);
        ut[nc] = 1.0;
        let mut rt = vec![0.0; nc + 1];
        rt[..nc].copy_from_slice(r);
        // Room for the terms a step's series usually needs.
        let mut c = Vec::with_capacity(24 * ns);
        c.extend_from_slice(x.as_slice());
        let mut bu = vec![0.0; ns];
        // c_1 = A x + B ũ, c_2 = (A c_1 + B ṙ)/2: each product formed whole, then added.
        c.resize(2 * ns, 0.0);
        {
            let (c0, c1) = c.split_at_mut(ns);
            mat_vec(path, &cfg.a, c0, c1);
            mat_vec(path, &cfg.b, &ut, &mut bu);
            c1.iter_mut().zip(&bu).for_each(|(y, b)| *y += b);
        }
        c.resize(3 * ns, 0.0);
        {
            let (head, c2) = c.split_at_mut(2 * ns);
            mat_vec(path, &cfg.a, &head[ns..], c2);
            mat_vec(path, &cfg.b, &rt, &mut bu);
            c2.iter_mut().zip(&bu).for_each(|(y, b)| *y = (*y + b) / 2.0);
        }
        // Per block (q, p) the largest magnitude seen, against which a term is negligible.
        let mut scale = [0.0f64; 2];
        for (j, cj) in c.chunks_exact(ns).enumerate() {
            for (b, from) in [(0, 0), (1, n)] {
                scale[b] = scale[b].max(abs_max(&cj[from..from + n]) * span.powi(j as i32));
            }
        }
        let mut quiet = 0;
        let mut ok = false;
        let mut pow = span * span;
        for j in 3..80 {
            c.resize((j + 1) * ns, 0.0);
            let (head, next) = c.split_at_mut(j * ns);
            mat_vec(path, &cfg.a, &head[(j - 1) * ns..], next);
            next.iter_mut().for_each(|y| *y /= j as f64);
            pow *= span;
            let term = [abs_max(&next[..n]) * pow, abs_max(&next[n..]) * pow];
            for b in 0..2 {
                scale[b] = scale[b].max(term[b]);
            }
            if term[0] <= 1e-18 * scale[0].max(f64::MIN_POSITIVE) && term[1] <= 1e-18 * scale[1].max(f64::MIN_POSITIVE) {
                quiet += 1;
                if quiet >= 2 {
                    ok = true;
                    break;
                }
            } else {
                quiet = 0;
            }
        }
        (Taylor { c, ns, u: u.to_vec(), r: r.to_vec() }, ok)
    }

    /// The terms c_j, in order.
    fn terms(&self) -> std::slice::ChunksExact<'_, f64> {
        self.c.chunks_exact(self.ns)
    }

    /// Σ_j (a·q_j) τ^j's coefficients: a (one per DOF) on each term's displacements.
    fn on_displacements<'s>(&'s self, a: &'s DVector<f64>) -> impl Iterator<Item = f64> + 's {
        let n = a.len();
        self.terms().map(move |cj| a.dot(&nalgebra::DVectorView::from_slice(&cj[..n], n)))
    }

    /// x(τ).
    fn state(&self, tau: f64) -> DVector<f64> {
        let mut terms = self.terms().rev();
        let mut x = DVector::from_column_slice(terms.next().expect("terms"));
        for cj in terms {
            for (xi, c) in x.iter_mut().zip(cj) {
                *xi = *xi * tau + c;
            }
        }
        x
    }

    /// δ̇ of link `l` at τ (m/s), given its contact's road slope.
    fn link_rate(&self, l: &crate::assembly::LinkMap, tau: f64, r: f64) -> f64 {
        let d: Vec<f64> = self.on_displacements(&l.a).collect();
        eval_d(&d, tau) - r
    }
}

/// Flights, impacts and peaks as the run goes.
struct Tracker {
    /// Start of the current interval of each element (a tyre's flight, a stop's stay), s, the
    /// speed then and whether it resumed a contact.
    open: Vec<Option<(f64, f64, bool)>>,
    intervals: Vec<Interval>,
    peak_force: Vec<f64>,
    /// Smallest force (compression positive) at the samples while engaged.
    low_force: Vec<f64>,
    switches: usize,
    redone: usize,
    default: Vec<bool>,
}

impl Tracker {
    fn new(elements: &[Element]) -> Tracker {
        Tracker {
            open: vec![None; elements.len()],
            intervals: Vec::new(),
            peak_force: vec![0.0; elements.len()],
            low_force: vec![f64::INFINITY; elements.len()],
            switches: 0,
            redone: 0,
            default: elements.iter().map(|e| e.default_engaged).collect(),
        }
    }

    /// Element `i` became `engaged` at `t` with gap rate `speed`, its gap `closed` or not.
    fn switch(&mut self, i: usize, engaged: bool, t: f64, speed: f64, closed: bool) {
        // An interval is a departure from the element's state in the linear model.
        if engaged != self.default[i] {
            self.open[i] = Some((t, speed, closed));
        } else if let Some((start, s, resumed)) = self.open[i].take() {
            self.intervals.push(Interval { element: i, start_s: start, end_s: t, speed_mps: s, resumed });
        }
    }

    fn finish(mut self, elements: &[Element], end: f64, configurations: usize) -> NonlinearOutcome {
        for i in 0..elements.len() {
            if let Some((start, s, resumed)) = self.open[i].take() {
                self.intervals.push(Interval { element: i, start_s: start, end_s: end.max(start), speed_mps: s, resumed });
            }
        }
        self.intervals.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
        let of = |i: usize| self.intervals.iter().filter(move |iv| iv.element == i);
        let duration = end.max(f64::MIN_POSITIVE);
        let mut tyres = Vec::new();
        let mut stops = Vec::new();
        for (i, e) in elements.iter().enumerate() {
            let total: f64 = of(i).map(|iv| iv.end_s - iv.start_s).fold(0.0, |a, b| a + b);
            // A tyre's flight begins when it leaves (its gap open or not); a stop's impact only
            // when its gap closes.
            let count = of(i).filter(|iv| e.kind == ElementKind::Tyre || !iv.resumed).count();
            if e.kind == ElementKind::Tyre {
                tyres.push(TyreFlights {
                    link: e.name.clone(),
                    static_load_n: -e.preload,
                    flights: count,
                    time_in_air_s: total,
                    fraction_in_air: total / duration,
                    longest_flight_s: of(i).map(|iv| iv.end_s - iv.start_s).fold(0.0, f64::max),
                    // In the air it carried nothing; never on the road (a whole run in the air),
                    // nothing either.
                    min_load_n: if count > 0 || !self.low_force[i].is_finite() { 0.0 } else { self.low_force[i] },
                    peak_load_n: self.peak_force[i],
                });
            } else {
                stops.push(StopImpacts {
                    link: e.name.clone(),
                    side: e.kind,
                    travel_m: e.offset,
                    impacts: count,
                    impacts_per_hour: count as f64 * 3600.0 / duration,
                    time_on_stop_s: total,
                    peak_force_n: self.peak_force[i],
                    max_impact_speed_mps: of(i).filter(|iv| !iv.resumed).map(|iv| iv.speed_mps).fold(0.0, f64::max),
                    peak_seat_acceleration: None,
                });
            }
        }
        NonlinearOutcome { duration_s: end, tyres, stops, switches: self.switches, configurations, steps_redone: self.redone, intervals: self.intervals }
    }
}

/// Simulates `model` (assembled as `sys`) over `road` with its unilateral links and end-stops,
/// recording every output.
pub fn simulate_nonlinear(model: &Model, sys: &LinearSystem, road: &mut dyn RoadInput, opts: &SimOptions) -> Result<NonlinearRun> {
    super::check_options(sys, opts)?;
    let statics = Statics::new(model, sys, crate::model::STANDARD_GRAVITY)?;
    let sim = PiecewiseSimulator::new(model, sys, &statics, opts.rate_hz)?;
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    sim.run(road, (opts.duration_s * opts.rate_hz).round() as usize, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{RoadDefaults, RoadSpec};

    /// The guard scan's extremes, on every path this CPU runs (portable always), equal those of
    /// a plain loop over the steps, bit for bit: random gap and rate rows, with and without road
    /// slopes, either sign, every segment length from 0 to a block (whole lane groups and tails).
    #[test]
    fn gap_extremes_equal_a_plain_loop() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
        let mut scratch = GapScratch::new();
        for path in crate::cpu::paths_under_test("gap extremes") {
            for steps in 0..=BLOCK {
                let (nc, ld) = (2, BLOCK);
                let d0: Vec<f64> = (0..=steps).map(|_| rng.random_range(-0.03..0.03)).collect();
                let d1: Vec<f64> = (0..=steps).map(|_| rng.random_range(-0.5..0.5)).collect();
                let slope: Vec<f64> = (0..nc * ld).map(|_| rng.random_range(-2.0..2.0)).collect();
                let rho = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
                let (sign, offset) = (if steps % 2 == 0 { 1.0 } else { -1.0 }, rng.random_range(-0.06..0.06));
                for no_slope in [false, true] {
                    let x = gap_extremes(path, &d0, &d1, &rho, no_slope, &slope, ld, sign, offset, steps, &mut scratch);
                    let gap = |i: usize| sign * d0[i] + offset;
                    let (mut min_start, mut max_start, mut rate, mut jump) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
                    for i in 0..steps {
                        let r: f64 = if no_slope { 0.0 } else { (0..nc).map(|j| rho[j] * slope[j * ld + i]).sum() };
                        min_start = min_start.min(gap(i));
                        max_start = max_start.max(gap(i));
                        rate = rate.max((sign * (d1[i] + r)).abs()).max((sign * (d1[i + 1] + r)).abs());
                        jump = jump.max((gap(i + 1) - gap(i)).abs());
                    }
                    let plain = (min_start.min(gap(steps)), max_start.max(gap(steps)), min_start, max_start, rate, jump);
                    assert_eq!((x.min(), x.max(), x.min_start, x.max_start, x.rate, x.jump), plain, "{path:?}, {steps} steps, no slope {no_slope}");
                }
            }
        }
    }

    /// The root search passes a piece just after a switch only where f provably keeps its sign
    /// past the tolerance: over gap-like polynomials (a value within the tolerance of zero at the
    /// piece's start, slopes and curvatures spread over six decades so that some turn back within
    /// the piece and some do not), every piece `leaves_zero` passes keeps sa·f > −tol at 4096
    /// points, and the population holds pieces it rightly refuses, where f does come back across.
    #[test]
    fn leaves_zero_passes_only_pieces_without_a_crossing() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
        let (span, tol): (f64, f64) = (1e-3, 5e-14);
        let (mut passed, mut turned_back) = (0, 0);
        for _ in 0..20_000 {
            let degree = rng.random_range(2..=8);
            let mut f: Vec<f64> =
                (0..=degree).map(|j| if j == 0 { 0.0 } else { rng.random_range(-1.0..1.0) * 10f64.powf(rng.random_range(-7.0..-1.0)) / span.powi(j) }).collect();
            let a = rng.random_range(0.0..0.5) * span;
            let b = a + span / 16.0;
            // Shift f so that it sits within tol/2 of zero at a, as a gap just switched does.
            f[0] -= eval(&f, a) - rng.random_range(-0.5..0.5) * tol;
            let (fa, da) = (eval(&f, a), eval_d(&f, a));
            let sa = sign_after(&f, a, tol);
            let crosses = (1..=4096).any(|k| sa * eval(&f, a + (b - a) * k as f64 / 4096.0) < -tol);
            if leaves_zero(&f, a, b, sa, fa, da, tol) {
                passed += 1;
                assert!(!crosses, "passed a piece that crosses: f = {f:?} on ({a}, {b}]");
            } else if crosses {
                turned_back += 1;
            }
        }
        assert!(passed > 1000 && turned_back > 100, "the population tests both sides: {passed} passed, {turned_back} turn back");
    }

    /// The series' product on every path this CPU runs (portable always) gives nalgebra's
    /// product bit for bit: the terms, and so every switching instant, are what they were when
    /// the series was formed with nalgebra (values whose products and sums round).
    #[test]
    fn series_product_is_nalgebras_bit_for_bit() {
        for (rows, cols) in [(16, 16), (16, 3), (5, 7)] {
            let a = DMatrix::from_fn(rows, cols, |i, j| ((i * 37 + j * 11) % 17) as f64 / 7.0 - 1.1);
            let x = DVector::from_fn(cols, |j, _| ((j * 13) % 5) as f64 / 3.0 + 0.1);
            let want = &a * &x;
            for path in crate::cpu::paths_under_test("series product") {
                let mut y = vec![f64::NAN; rows];
                mat_vec(path, &a, x.as_slice(), &mut y);
                assert_eq!(y.as_slice(), want.as_slice(), "{path:?}, {rows} x {cols}");
            }
        }
    }

    /// The guard scan's whole-segment test skips only what the step-by-step test would pass:
    /// the half car over class E at 5 m/s on seed 5 (the rear tyre flies, the seat hits both
    /// stops), 30 s, with and without it, on every path this CPU runs, gives the same switches
    /// and every output bit for bit.
    #[test]
    fn whole_segments_change_no_answer() {
        let model = crate::presets::load("saravanan-half-car", &[]).unwrap();
        let sys = LinearSystem::assemble(&model).unwrap();
        let statics = Statics::new(&model, &sys, crate::model::STANDARD_GRAVITY).unwrap();
        let fast = PiecewiseSimulator::new(&model, &sys, &statics, 1000.0).unwrap();
        let slow = PiecewiseSimulator { whole_segments: false, ..PiecewiseSimulator::new(&model, &sys, &statics, 1000.0).unwrap() };
        let spec = RoadSpec::parse("iso8608:E,seed=5", &RoadDefaults::default()).unwrap();
        let all: Vec<usize> = (0..fast.output_map().names.len()).collect();
        let run = |sim: &PiecewiseSimulator| sim.run(&mut spec.road(&model, 5.0, 120.0).unwrap(), 30_000, &all).unwrap();
        let (a, b) = (run(&fast), run(&slow));
        assert!(b.outcome.switches > 20, "the case switches: {}", b.outcome.switches);
        assert_eq!((a.outcome.switches, a.outcome.steps_redone), (b.outcome.switches, b.outcome.steps_redone));
        for i in 0..all.len() {
            assert_eq!(a.response.series(i), b.response.series(i), "{}", a.response.names[i]);
        }
        // Flights, impacts, peak forces, every interval.
        assert_eq!(a.outcome, b.outcome);
    }
}
