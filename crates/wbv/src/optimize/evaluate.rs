//! From design values to metrics: the candidate model, then each scenario by the fastest exact
//! method its road allows.
//!
//! - sine road: the steady response from the frequency response at the one excitation
//!   frequency (no transient, no time step). VDV and peaks follow in closed form: the steady
//!   response is a sinusoid of amplitude Y, so peak = |Y| and, over a duration T,
//!   VDV = (∫ a_w⁴ dt)^¼ = |Y_w|·(3T/8)^¼.
//! - ISO 8608 road: the random response by the frequency integral of the output PSDs
//!   ([`crate::freq::random::SpectralEvaluator`], the ISO band spectrum, exact delays).
//! - anything else, or VDV / peaks on a random road: time simulation from rest.
//!
//! Leaving the linear range: a candidate with unilateral tyres or end-stops is checked by its
//! linear answer's own validity checks ([`LinearValidity`]: a sine's amplitudes, a random
//! road's Gaussian tails above 0.1 %, a time run's samples). When they say that a unilateral
//! tyre lifts off or a link passes its stops, the scenario is simulated again by the exact
//! piecewise-linear simulation ([`PiecewiseSimulator`], the scenario's road as a time run, its
//! duration and rate, from rest) and every response metric is that run's, the candidate
//! recorded as evaluated nonlinearly ([`ScenarioEvaluation::nonlinear`]). Inside its range a
//! candidate keeps its linear answer, which the nonlinear run would equal. The metric
//! `endstop_impacts_per_hour` needs that run always (when the seat link has stops).
//!
//! The seat test's metrics (`seat_factor`, `damping_transmissibility`) are properties of the
//! design, not of a scenario: the seat part of the candidate ([`seat_part`]) on the seat-test
//! rig of [`crate::seat_test`], computed once per candidate.

use super::objective::{Metric, ScenarioMetrics, METRIC_COUNT};
use super::spec::{MethodRequest, Scenario, Spec};
use super::OptimizeError;
use crate::assembly::{LinearSystem, OutputKind, OutputMap};
use crate::error::{Result, WbvError};
use crate::freq::frf::FrfEvaluator;
use crate::freq::random::{DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum, SpectralEvaluator, SpectralPlan, TrackCorrelation, WeightedRow};
use crate::freq::C64;
pub use crate::model::number::{Coordinate, StopField, Target};
use crate::model::{Model, Statics, STANDARD_GRAVITY};
use crate::road::{RoadInput, SineRoad, SineSpec, Term, TrackRelation};
use crate::seat_test::run::FrequencyPlan;
use crate::seat_test::{Occupant, TestPerson, TestRig};
use crate::sim::validity::{LinearValidity, ValidityWarning};
use crate::sim::{peak, rms, NonlinearRun, PiecewiseSimulator, Simulator};
use std::f64::consts::PI;
use std::sync::Arc;
use wbv_iso2631::Weighting;

/// How a scenario is evaluated: the evaluator's plan ([`plan`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// A sine road on a linear model: the exact steady response from the frequency response.
    Steady(SineSpec),
    /// An ISO 8608 road: the random response by the frequency integral of the PSDs.
    Random {
        /// The road PSD.
        psd: crate::road::iso8608::Iso8608,
        /// Whether the two tracks are independent (else identical).
        independent: bool,
        /// Points per decade of the frequency grid.
        points_per_decade: usize,
    },
    /// Anything else (obstacles, measured profiles, sums, or metrics that need a time
    /// series on a random road): time simulation from rest.
    Time,
}

/// How scenario `s` is evaluated: by time simulation when it asks for it (`method = "time"`);
/// else the steady response of a single sine term, the random response of a single ISO 8608
/// term (identical or independent tracks) unless a metric on it `needs_series`, and time
/// simulation for anything else.
pub fn plan(s: &Scenario, needs_series: bool) -> Method {
    match s.road.terms.as_slice() {
        _ if s.method == MethodRequest::Time => Method::Time,
        [Term::Sine(p)] => Method::Steady(p.at_speed(s.speed_mps)),
        [Term::Iso8608 { psd, tracks, .. }] if !needs_series => match tracks {
            TrackRelation::Identical => Method::Random { psd: *psd, independent: false, points_per_decade: s.points_per_decade },
            TrackRelation::Independent => Method::Random { psd: *psd, independent: true, points_per_decade: s.points_per_decade },
            _ => Method::Time,
        },
        _ => Method::Time,
    }
}

/// The method of each of `spec`'s scenarios ([`plan`]), its objectives and constraints telling
/// whether a scenario needs a time series ([`Spec::needs_series`]).
pub fn methods(spec: &Spec) -> Vec<Method> {
    spec.scenarios.iter().enumerate().map(|(i, s)| plan(s, spec.needs_series(i))).collect()
}

/// [`methods`], refusing what would fail inside the optimiser: a scenario evaluated by time
/// simulation whose road cannot be built on the base model or whose duration and rate the
/// simulation refuses (the message names the spec and the scenario).
pub fn planned(spec: &Spec) -> Result<Vec<Method>> {
    let methods = methods(spec);
    for (s, m) in spec.scenarios.iter().zip(&methods) {
        if *m == Method::Time {
            check_time(spec, s)?;
        }
    }
    Ok(methods)
}

/// Refuses a time simulation of scenario `s` on the base model that would fail: its road, or
/// its duration and rate.
fn check_time(spec: &Spec, s: &Scenario) -> Result<()> {
    let invalid =
        |source_name: &str, e: &dyn std::fmt::Display| WbvError::Invalid { source_name: source_name.to_string(), message: format!("scenario '{}': {e}", s.name) };
    s.road.road(&spec.base, s.speed_mps, s.duration_s).map_err(|e| invalid(&s.road_at, &e))?;
    let sys = LinearSystem::assemble(&spec.base)?;
    crate::sim::check_options(&sys, &crate::sim::SimOptions { duration_s: s.duration_s, rate_hz: s.rate_hz }).map_err(|e| invalid(&spec.source, &e))?;
    Ok(())
}

/// A tyre the metrics and the validity checks read.
struct TyreRow {
    /// Output row of its force (tension positive, dynamic).
    row: usize,
    /// Its static load, N (compression positive).
    load: f64,
    /// Its link's name.
    name: String,
    /// Whether the link is declared unilateral (the nonlinear simulation lets it fly).
    unilateral: bool,
}

/// Output rows every scenario reads.
struct Rows {
    seat_acc: usize,
    /// The seat's fore-aft and lateral rows, when the seat moves along them.
    seat_x: Option<usize>,
    seat_y: Option<usize>,
    head_acc: Option<usize>,
    travel: usize,
    /// Every tyre (a link ending on a road contact).
    tyres: Vec<TyreRow>,
    /// Deflection row of each link with end-stops, by link name (the validity checks').
    stop_links: Vec<(String, usize)>,
    /// All of them, for the evaluators.
    all: Vec<usize>,
    /// The static equilibrium, when a metric or the linear-range check needs it (the seat's
    /// sag and frequency, the tyres' lift-off, the stops' travels).
    statics: Option<Statics>,
}

impl Rows {
    /// The row of link `name`'s force (a tyre) or deflection (a link with stops), for the
    /// validity checks (which ask for them by name).
    fn validity_row(&self, name: &str, kind: OutputKind) -> Option<usize> {
        match kind {
            OutputKind::Force => self.tyres.iter().find(|t| t.name == name).map(|t| t.row),
            OutputKind::Deflection => self.stop_links.iter().find(|t| t.0 == name).map(|t| t.1),
            _ => None,
        }
    }
}

/// How one scenario of a candidate was evaluated, and what it gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenarioEvaluation {
    /// Every metric (NaN where the method does not give it or it was not asked for).
    pub metrics: ScenarioMetrics,
    /// Whether the linear evaluation showed the candidate leaving its linear range in this
    /// scenario (a unilateral tyre lifting off, a link beyond its end-stops), so that its
    /// metrics are those of the exact piecewise-linear simulation of the scenario instead.
    pub nonlinear: bool,
}

/// Evaluates candidates of a spec.
#[derive(Debug, Clone)]
pub struct Evaluator {
    base: Model,
    targets: Vec<Target>,
    seat: String,
    seat_link: String,
    head: Option<String>,
    scenarios: Vec<Scenario>,
    /// How each scenario is evaluated ([`planned`]).
    methods: Vec<Method>,
    /// Which metrics to compute (by [`Metric::index`]); the others are left NaN, which saves
    /// output rows in the inner loop of a search.
    wanted: [bool; METRIC_COUNT],
    /// Per scenario, the frequency-integral plan of a random road for the base model's contact
    /// geometry: shared by every candidate with that geometry (all, unless the design moves
    /// the contacts), so the road PSD, weighting and delay factors are computed once.
    plans: Vec<Option<Arc<SpectralPlan>>>,
    /// The frequency-domain SEAT weights of the spec's seat class, when it has one.
    seat_plan: Option<Arc<FrequencyPlan>>,
    /// Whether the spec's objectives or constraints use `endstop_impacts_per_hour` (a report's
    /// evaluator computes it besides, NaN for a candidate with no equilibrium to start from).
    impacts_required: bool,
}

impl Evaluator {
    /// Prepares the evaluation of `spec`'s candidates: the metrics its objectives and
    /// constraints use.
    pub fn new(spec: &Spec) -> Result<Evaluator> {
        let mut e = Evaluator::full(spec)?;
        e.wanted = [false; METRIC_COUNT];
        for m in spec.objectives.iter().map(|o| o.metric).chain(spec.constraints.iter().map(|c| c.metric)) {
            e.wanted[m.index()] = true;
        }
        Ok(e)
    }

    /// As [`Evaluator::new`], computing every metric (for reports), except the seat test's
    /// (`seat_factor`, `damping_transmissibility`), which are computed only when the spec's
    /// objectives or constraints use them (NaN otherwise): they need a seat part the model
    /// may not split into, and the damping test of a seat with end-stops is a time sweep.
    ///
    /// Each scenario's method is planned here ([`planned`]): a time-simulated scenario that
    /// would fail (its road, its duration and rate) is refused with the spec's message.
    pub fn full(spec: &Spec) -> Result<Evaluator> {
        let methods = planned(spec)?;
        let targets = spec
            .variables
            .iter()
            .map(|v| Target::resolve(&spec.base, &v.path).ok_or_else(|| OptimizeError::NotAModelNumber { path: v.path.clone() }.into()))
            .collect::<Result<Vec<_>>>()?;
        // A parsed spec's base assembles (it is checked when read); one made in code may not,
        // and then each candidate plans its own and reports the error.
        let base_sys = LinearSystem::assemble(&spec.base).ok();
        let plans = spec
            .scenarios
            .iter()
            .zip(&methods)
            .map(|(s, method)| match (method, &base_sys) {
                (Method::Random { .. }, Some(sys)) => {
                    let (road, geometry, grid) = random_setup(&spec.base, sys, s, method).ok()?;
                    SpectralPlan::new(road, geometry, DelayModel::Exact, grid).ok().map(Arc::new)
                }
                _ => None,
            })
            .collect();
        Ok(Evaluator {
            base: spec.base.clone(),
            targets,
            seat: spec.seat.clone(),
            seat_link: spec.seat_link.clone(),
            head: spec.head.clone(),
            scenarios: spec.scenarios.clone(),
            methods,
            wanted: std::array::from_fn(|i| {
                let m = Metric::ALL[i];
                !m.on_request() || spec.objectives.iter().map(|o| o.metric).chain(spec.constraints.iter().map(|c| c.metric)).any(|x| x == m)
            }),
            plans,
            seat_plan: spec.seat_class.map(|c| Arc::new(FrequencyPlan::new(c))),
            impacts_required: spec.objectives.iter().map(|o| o.metric).chain(spec.constraints.iter().map(|c| c.metric)).any(|m| m == Metric::EndstopImpactsPerHour),
        })
    }

    /// How scenario `s` is evaluated (its index in the spec).
    pub fn method(&self, s: usize) -> &Method {
        &self.methods[s]
    }

    /// How each scenario is evaluated, in spec order.
    pub fn methods(&self) -> &[Method] {
        &self.methods
    }

    /// The base model's value of each design variable (NaN when the base leaves it unset).
    pub fn baseline_values(&self) -> Vec<f64> {
        self.targets.iter().map(|t| t.get(&self.base).unwrap_or(f64::NAN)).collect()
    }

    /// The candidate model: the base with the design `values` (SI units) set. Valid for any
    /// values within the spec's bounds, which the spec checked at both corners.
    pub fn model_at(&self, values: &[f64]) -> Model {
        let mut m = self.base.clone();
        for (t, &v) in self.targets.iter().zip(values) {
            t.set(&mut m, v);
        }
        m
    }

    /// Whether the spec asks for a metric of the seat's horizontal axes.
    fn wants_horizontal(&self) -> bool {
        Metric::ALL.iter().any(|&m| m.is_seat_horizontal() && self.wanted[m.index()])
    }

    fn rows(&self, model: &Model, sys: &LinearSystem, map: &OutputMap) -> Result<Rows> {
        let missing = |what: &'static str| OptimizeError::NoOutput { what };
        let seat_acc = map.row(&self.seat, OutputKind::Acceleration).ok_or_else(|| missing("the seat acceleration"))?;
        let want = |m: Metric| self.wanted[m.index()];
        let head_acc = if want(Metric::HeadRms) { self.head.as_ref().and_then(|h| map.row(h, OutputKind::Acceleration)) } else { None };
        let travel = map.row(&self.seat_link, OutputKind::Deflection).ok_or_else(|| missing("the seat travel"))?;
        // A model with unilateral tyres or end-stops is checked for its linear range in every
        // scenario: its tyres' forces and its stop links' deflections are read always.
        let check = model.is_nonlinear();
        let tyres: Vec<TyreRow> = if check || want(Metric::TyreLoadRms) || want(Metric::TyreLiftOffFraction) {
            let statics = crate::model::static_link_deflections(sys, crate::model::STANDARD_GRAVITY)?;
            sys.links
                .iter()
                .zip(&model.links)
                .zip(&statics)
                .filter(|((l, _), _)| l.contact.is_some())
                .filter_map(|((l, ml), (_, d))| {
                    map.row(&l.name, OutputKind::Force).map(|row| TyreRow {
                        row,
                        load: l.k * d.abs(),
                        name: l.name.clone(),
                        unilateral: ml.contact == crate::model::LinkContact::Unilateral,
                    })
                })
                .collect()
        } else {
            Vec::new()
        };
        let stop_links: Vec<(String, usize)> = model
            .links
            .iter()
            .zip(&sys.links)
            .filter(|(l, _)| l.stops.is_some())
            .filter_map(|(_, l)| map.row(&l.name, OutputKind::Deflection).map(|r| (l.name.clone(), r)))
            .collect();
        // The seat acceleration is always needed (the weighted output of the spectral
        // evaluator); the travel row only when asked for (or checked against its stops).
        let mut all = vec![seat_acc];
        let mut add = |r: usize| {
            if !all.contains(&r) {
                all.push(r)
            }
        };
        if want(Metric::SeatTravelRms) || want(Metric::SeatTravelPeak) {
            add(travel);
        }
        head_acc.into_iter().for_each(&mut add);
        tyres.iter().for_each(|t| add(t.row));
        stop_links.iter().for_each(|t| add(t.1));
        let horizontal = self.wants_horizontal();
        let axis_row = |name: &str| if horizontal { map.row(name, OutputKind::SeatAxis) } else { None };
        let (seat_x, seat_y) = (axis_row("seat_x"), axis_row("seat_y"));
        seat_x.into_iter().chain(seat_y).for_each(&mut add);
        Ok(Rows { seat_acc, seat_x, seat_y, head_acc, travel, tyres, stop_links, all, statics: None })
    }

    /// Every metric of `model` in every scenario.
    pub fn metrics(&self, model: &Model) -> Result<Vec<ScenarioMetrics>> {
        Ok(self.evaluate_model(model)?.into_iter().map(|e| e.metrics).collect())
    }

    /// Every metric of `model` in every scenario, and whether each scenario had to be
    /// evaluated by the nonlinear simulation (the candidate left its linear range there).
    pub fn evaluate_model(&self, model: &Model) -> Result<Vec<ScenarioEvaluation>> {
        let sys = LinearSystem::assemble(model)?;
        let map = sys.outputs();
        let mut rows = self.rows(model, &sys, &map)?;
        let want = |m: Metric| self.wanted[m.index()];
        // The static equilibrium, for the metrics of the design at rest, the tyres' preloads and
        // the linear-range check of a model with unilateral tyres or stops.
        // The spec's own use of the end-stop impacts needs the equilibrium the run starts from.
        let impacts = self.impacts_required && model.is_nonlinear();
        rows.statics = if impacts || want(Metric::SeatStaticSag) || want(Metric::SeatNaturalFrequency) || want(Metric::TyreLiftOffFraction) {
            Some(Statics::new(model, &sys, STANDARD_GRAVITY)?)
        } else if model.is_nonlinear() {
            // Only for the check: a candidate whose equilibrium cannot be judged (it would rest
            // on a stop measured from the unloaded length) keeps its linear answer, as a linear
            // `wbv simulate` of it does.
            Statics::new(model, &sys, STANDARD_GRAVITY).ok()
        } else {
            None
        };
        let at_rest = if want(Metric::SeatStaticSag) || want(Metric::SeatNaturalFrequency) {
            rows.statics.as_ref().map(|st| self.static_metrics(model, st)).transpose()?
        } else {
            None
        };
        let seat_test = self.seat_test_metrics(model)?;
        (0..self.scenarios.len())
            .map(|i| {
                let mut e = self.scenario_metrics(model, &sys, &map, &rows, i)?;
                let m = &mut e.metrics;
                if let Some((sag, f)) = at_rest {
                    m.0[Metric::SeatStaticSag.index()] = sag;
                    m.0[Metric::SeatNaturalFrequency.index()] = f;
                }
                for (metric, v) in &seat_test {
                    m.0[metric.index()] = *v;
                }
                Ok(e)
            })
            .collect()
    }

    /// The seat test's metrics of `model` that are wanted (and computable: `seat_factor`
    /// needs the spec's class), with their values (dimensionless).
    fn seat_test_metrics(&self, model: &Model) -> Result<Vec<(Metric, f64)>> {
        let want_seat = self.wanted[Metric::SeatFactor.index()] && self.seat_plan.is_some();
        let want_damping = self.wanted[Metric::DampingTransmissibility.index()];
        let mut out = Vec::new();
        if !(want_seat || want_damping) {
            return Ok(out);
        }
        let part = seat_part(model)?;
        if let (true, Some(plan)) = (want_seat, &self.seat_plan) {
            out.push((Metric::SeatFactor, seat_factor(&part, plan)?));
        }
        if want_damping {
            out.push((Metric::DampingTransmissibility, damping_transmissibility(&part)?));
        }
        Ok(out)
    }

    /// The seat link's static sag, m, and the natural frequency of what it carries, Hz:
    /// √(k/m)/(2π) with m = |F_static|/g, i.e. √(g/δ)/(2π).
    fn static_metrics(&self, model: &Model, statics: &Statics) -> Result<(f64, f64)> {
        let missing = || OptimizeError::NoSeatLink { link: self.seat_link.clone() };
        let st = statics.link(&self.seat_link).ok_or_else(missing)?;
        let link = model.links.iter().find(|l| l.name() == self.seat_link).ok_or_else(missing)?;
        let sag = st.deflection_m.abs();
        let carried_kg = st.force_n.abs() / statics.g;
        let f = if carried_kg > 0.0 { (link.k / carried_kg).sqrt() / (2.0 * PI) } else { f64::INFINITY };
        Ok((sag, f))
    }

    /// The metrics of scenario `i` by its method. When that linear evaluation shows the
    /// candidate leaving its linear range (the validity checks of [`LinearValidity`] warn that a
    /// unilateral tyre lifts off or a link passes its stops), the scenario is simulated again
    /// with the tyres and stops ([`PiecewiseSimulator`]: its road, duration and rate, from
    /// rest) and the response metrics are that run's.
    fn scenario_metrics(&self, model: &Model, sys: &LinearSystem, map: &OutputMap, rows: &Rows, i: usize) -> Result<ScenarioEvaluation> {
        let (s, method, plan) = (&self.scenarios[i], &self.methods[i], self.plans[i].as_ref());
        let mut m = [f64::NAN; METRIC_COUNT];
        let lift_off = self.wanted[Metric::TyreLiftOffFraction.index()];
        let statics = rows.statics.as_ref();
        let check = model.is_nonlinear();
        // The position of a row in `rows.all`.
        let at = |r: usize| rows.all.iter().position(|&x| x == r);
        let has_tyres = !rows.tyres.is_empty();
        let tyre_ratio = |rms_of: &dyn Fn(usize) -> f64| rows.tyres.iter().map(|t| if t.load > 0.0 { rms_of(t.row) / t.load } else { f64::INFINITY }).fold(0.0, f64::max);
        // The linear validity of the answer, for a model that has a linear range to leave.
        let mut validity = None;
        match method {
            Method::Steady(spec) => {
                let road = SineRoad::new(model, *spec)?;
                let u = crate::freq::steady::sine_amplitudes(&road);
                let mut ev = FrfEvaluator::new(sys, map, &rows.all);
                let mut y = vec![C64::new(0.0, 0.0); rows.all.len()];
                ev.eval_with_inputs(road.omega(), &u, &mut y)?;
                let amp = |r: usize| at(r).map_or(f64::NAN, |i| y[i].norm());
                let wk = Weighting::Wk.analog_response(road.omega() / (2.0 * PI)).0;
                let aw_amp = amp(rows.seat_acc) * wk;
                m[Metric::SeatAw.index()] = aw_amp / 2f64.sqrt();
                m[Metric::HeadRms.index()] = rows.head_acc.map_or(f64::NAN, |r| amp(r) / 2f64.sqrt());
                m[Metric::SeatVdv.index()] = aw_amp * (3.0 * s.duration_s / 8.0).powf(0.25);
                m[Metric::SeatTravelRms.index()] = amp(rows.travel) / 2f64.sqrt();
                m[Metric::SeatTravelPeak.index()] = amp(rows.travel);
                let wd = Weighting::Wd.analog_response(road.omega() / (2.0 * PI)).0;
                m[Metric::SeatAwX.index()] = rows.seat_x.map_or(0.0, |r| amp(r) * wd / 2f64.sqrt());
                m[Metric::SeatAwY.index()] = rows.seat_y.map_or(0.0, |r| amp(r) * wd / 2f64.sqrt());
                if has_tyres {
                    m[Metric::TyreLoadRms.index()] = tyre_ratio(&|r| amp(r) / 2f64.sqrt());
                }
                if let (true, Some(st)) = (lift_off || check, statics) {
                    let v = LinearValidity::from_steady(model, st, |name, kind| rows.validity_row(name, kind).map(amp));
                    m[Metric::TyreLiftOffFraction.index()] = if lift_off { v.lift_off_fraction() } else { f64::NAN };
                    validity = Some(v);
                }
            }
            Method::Random { .. } => {
                let (road, geometry, grid) = random_setup(model, sys, s, method)?;
                let plan = match plan {
                    Some(p) if p.fits(&geometry, &grid) => p.clone(),
                    _ => Arc::new(SpectralPlan::new(road, geometry, DelayModel::Exact, grid)?),
                };
                let mut weighted = vec![WeightedRow::wk(rows.seat_acc)];
                weighted.extend([rows.seat_x, rows.seat_y].iter().flatten().map(|&row| WeightedRow { row, weighting: Weighting::Wd }));
                let mut ev = SpectralEvaluator::with_plan(sys, map, &rows.all, &weighted, plan)?;
                let mut var = vec![0.0; rows.all.len()];
                let mut wvar = [0.0; 3];
                ev.variances_weighted(&mut var, &mut wvar[..weighted.len()])?;
                let sd = |r: usize| at(r).map_or(f64::NAN, |i| var[i].max(0.0).sqrt());
                m[Metric::SeatAw.index()] = wvar[0].max(0.0).sqrt();
                let mut k = 1;
                for (row, metric) in [(rows.seat_x, Metric::SeatAwX), (rows.seat_y, Metric::SeatAwY)] {
                    m[metric.index()] = match row {
                        Some(_) => {
                            k += 1;
                            wvar[k - 1].max(0.0).sqrt()
                        }
                        None => 0.0,
                    };
                }
                m[Metric::HeadRms.index()] = rows.head_acc.map_or(f64::NAN, sd);
                m[Metric::SeatTravelRms.index()] = sd(rows.travel);
                if has_tyres {
                    m[Metric::TyreLoadRms.index()] = tyre_ratio(&sd);
                }
                if let (true, Some(st)) = (lift_off || check, statics) {
                    let v = LinearValidity::from_rms(model, st, |name, kind| rows.validity_row(name, kind).map(sd));
                    m[Metric::TyreLiftOffFraction.index()] = if lift_off { v.lift_off_fraction() } else { f64::NAN };
                    validity = Some(v);
                }
            }
            Method::Time => {
                let sim = Simulator::new(sys, s.rate_hz);
                let mut road = time_road(model, s)?;
                let r = sim.run(road.as_mut(), samples_of(s), &rows.all)?;
                self.series_metrics(rows, s, &|row| at(row).map(|i| r.series(i)), &mut m)?;
                if lift_off {
                    // As LinearValidity::from_time_run: the fraction of samples in which the
                    // total load, static minus the force (tension positive), is negative.
                    let fraction = |t: &TyreRow| {
                        let f = r.series(at(t.row).expect("selected"));
                        f.iter().filter(|&&x| t.load - x < 0.0).count() as f64 / f.len().max(1) as f64
                    };
                    m[Metric::TyreLiftOffFraction.index()] = rows.tyres.iter().map(fraction).fold(0.0, f64::max);
                }
                if let (true, Some(st)) = (check, statics) {
                    validity = Some(LinearValidity::from_time_run(model, st, &r));
                }
            }
        }
        // A tyre not declared unilateral pulls in the nonlinear simulation too: only the
        // behaviours that simulation models take a candidate out of the linear range.
        let leaves = validity
            .as_ref()
            .is_some_and(|v| v.warnings.iter().any(|w| matches!(w, ValidityWarning::LiftOff { unilateral: true, .. } | ValidityWarning::StrokeExceeded { .. })));
        let want_impacts = self.wanted[Metric::EndstopImpactsPerHour.index()];
        let seat_stops = model.links.iter().any(|l| l.name() == self.seat_link && l.stops.is_some());
        let run = match (leaves || (want_impacts && seat_stops), statics) {
            (true, Some(st)) => Some(self.nonlinear_run(model, sys, st, rows, s)?),
            _ => None,
        };
        if let (true, Some(run)) = (leaves, &run) {
            // Every response metric from the nonlinear run, by the time run's formulas (the
            // metrics at rest are set by the caller).
            m = [f64::NAN; METRIC_COUNT];
            self.series_metrics(rows, s, &|row| at(row).map(|i| run.response.series(i)), &mut m)?;
            if lift_off {
                // A unilateral tyre's time in the air; a bilateral one's samples of pull.
                let bilateral = |t: &TyreRow| {
                    let f = run.response.series(at(t.row).expect("selected"));
                    f.iter().filter(|&&x| t.load - x < 0.0).count() as f64 / f.len().max(1) as f64
                };
                let pull = rows.tyres.iter().filter(|t| !t.unilateral).map(bilateral).fold(0.0, f64::max);
                m[Metric::TyreLiftOffFraction.index()] = run.outcome.lift_off_fraction().max(pull);
            }
        }
        if want_impacts {
            m[Metric::EndstopImpactsPerHour.index()] = match &run {
                Some(run) => run.outcome.stops.iter().filter(|st| st.link == self.seat_link).map(|st| st.impacts_per_hour).sum(),
                None if seat_stops => f64::NAN,
                None => 0.0,
            };
        }
        // The seat's combined figures, ISO 2631-1 Annex B's k on a seat: 1.4 on x and y. Not
        // computed (NaN) unless a horizontal metric is asked for: the rows were not evaluated.
        if self.wants_horizontal() {
            let (x, y, z) = (1.4 * m[Metric::SeatAwX.index()], 1.4 * m[Metric::SeatAwY.index()], m[Metric::SeatAw.index()]);
            m[Metric::SeatAv.index()] = (x * x + y * y + z * z).sqrt();
            m[Metric::SeatA8.index()] = x.max(y).max(z);
        } else {
            for k in [Metric::SeatAwX, Metric::SeatAwY] {
                m[k.index()] = f64::NAN;
            }
        }
        Ok(ScenarioEvaluation { metrics: ScenarioMetrics(m), nonlinear: leaves })
    }

    /// The response metrics of a time run (linear or nonlinear) from its series (`series(row)`,
    /// `None` for a row not recorded): seat a_w and VDV, head r.m.s., seat travel, tyre load.
    fn series_metrics<'a>(&self, rows: &Rows, s: &Scenario, series: &dyn Fn(usize) -> Option<&'a [f64]>, m: &mut [f64; METRIC_COUNT]) -> Result<()> {
        let seat = series(rows.seat_acc).expect("the seat acceleration is recorded");
        let w = wbv_iso2631::weighted_metrics(seat, s.rate_hz, Weighting::Wk).map_err(|e| scenario_err(s, e))?;
        m[Metric::SeatAw.index()] = w.aw;
        m[Metric::SeatVdv.index()] = w.vdv;
        for (row, metric) in [(rows.seat_x, Metric::SeatAwX), (rows.seat_y, Metric::SeatAwY)] {
            m[metric.index()] = match row.and_then(series) {
                Some(x) => wbv_iso2631::weighted_metrics(x, s.rate_hz, Weighting::Wd).map_err(|e| scenario_err(s, e))?.aw,
                None => 0.0,
            };
        }
        m[Metric::HeadRms.index()] = rows.head_acc.and_then(series).map_or(f64::NAN, rms);
        if let Some(t) = series(rows.travel) {
            m[Metric::SeatTravelRms.index()] = rms(t);
            m[Metric::SeatTravelPeak.index()] = peak(t);
        }
        if !rows.tyres.is_empty() {
            m[Metric::TyreLoadRms.index()] =
                rows.tyres.iter().map(|t| if t.load > 0.0 { series(t.row).map_or(f64::NAN, rms) / t.load } else { f64::INFINITY }).fold(0.0, f64::max);
        }
        Ok(())
    }

    /// The exact piecewise-linear simulation of `model` (at rest in `statics`) in scenario
    /// `s`: its time road, duration and rate, from rest, recording `rows.all`.
    fn nonlinear_run(&self, model: &Model, sys: &LinearSystem, statics: &Statics, rows: &Rows, s: &Scenario) -> Result<NonlinearRun> {
        crate::sim::check_options(sys, &crate::sim::SimOptions { duration_s: s.duration_s, rate_hz: s.rate_hz })?;
        let sim = PiecewiseSimulator::new(model, sys, statics, s.rate_hz)?;
        let mut road = time_road(model, s)?;
        sim.run(road.as_mut(), samples_of(s), &rows.all)
    }
}

/// Samples of a time run of scenario `s`.
fn samples_of(s: &Scenario) -> usize {
    (s.duration_s * s.rate_hz).round() as usize
}

/// A seat-test error as the optimiser's.
fn seat_err(e: crate::seat_test::SeatTestError) -> WbvError {
    OptimizeError::SeatTest(Box::new(e)).into()
}

/// An ISO 2631 evaluation error of scenario `s`.
fn scenario_err(s: &Scenario, e: impl std::fmt::Display) -> OptimizeError {
    OptimizeError::Scenario { scenario: s.name.clone(), reason: e.to_string() }
}

/// The seat part of `model` for the seat test ([`crate::seat_test::rig::seat_part`]), its
/// error as the optimiser's.
pub fn seat_part(model: &Model) -> Result<Model> {
    crate::seat_test::rig::seat_part(model).map_err(seat_err)
}

/// The `seat_factor` metric of the seat part `part` for `plan`'s class: the mean of the
/// frequency-domain SEAT values (dimensionless) of the light and the heavy test person, each a
/// rigid mass on the seat body ([`crate::seat_test::TestRig`]).
pub fn seat_factor(part: &Model, plan: &FrequencyPlan) -> Result<f64> {
    let name = part.model.name.clone();
    let mut sum = 0.0;
    let persons = [TestPerson::light(), TestPerson::heavy()];
    for p in &persons {
        let rig = TestRig::new(part, &name, p.mass_kg, &Occupant::Rigid).map_err(seat_err)?;
        sum += plan.seat(&rig).map_err(seat_err)?.seat;
    }
    Ok(sum / persons.len() as f64)
}

/// The `damping_transmissibility` metric of the seat part `part` (dimensionless): the
/// transmissibility at resonance of [`crate::seat_test::damping_test`] with its defaults (75 kg
/// inert mass, half to twice the loaded seat's lowest natural frequency). For a seat with
/// end-stops that is the library's piecewise-linear time sweep, where the stops matter; for a
/// linear seat it is the FRF peak the sweep converges to
/// ([`crate::seat_test::damping::linear_damping_peak`]), computed without the sweep.
pub fn damping_transmissibility(part: &Model) -> Result<f64> {
    let name = part.model.name.clone();
    if part.is_nonlinear() {
        Ok(crate::seat_test::damping_test(part, &name, &crate::seat_test::DampingOptions::default()).map_err(seat_err)?.transmissibility)
    } else {
        Ok(crate::seat_test::damping::linear_damping_peak(part, &name).map_err(seat_err)?.1)
    }
}

/// The random road of scenario `s` (whose `method` is random), the contact geometry of `model`
/// on it, and the integration grid.
fn random_setup(model: &Model, sys: &LinearSystem, s: &Scenario, method: &Method) -> Result<(RandomRoad, RoadGeometry, FrequencyGrid)> {
    let Method::Random { psd, independent, points_per_decade } = method else {
        return Err(OptimizeError::NotRandom { scenario: s.name.clone() }.into());
    };
    let road = RandomRoad {
        profile: *psd,
        speed_mps: s.speed_mps,
        tracks: if *independent { TrackCorrelation::Independent } else { TrackCorrelation::Identical },
        spectrum: RoadSpectrum::IsoBand,
    };
    let grid = FrequencyGrid { points_per_decade: *points_per_decade, ..FrequencyGrid::default_for(&road, sys) };
    Ok((road, RoadGeometry::new(model, s.speed_mps)?, grid))
}

/// The road of a scenario in time: the paper's sine form for one sine term (as `wbv simulate`),
/// else the profile under the contacts.
pub fn time_road(model: &Model, s: &Scenario) -> Result<Box<dyn RoadInput>> {
    Ok(match s.road.terms.as_slice() {
        [Term::Sine(p)] => Box::new(SineRoad::new(model, p.at_speed(s.speed_mps))?),
        _ => Box::new(s.road.road(model, s.speed_mps, s.duration_s)?),
    })
}

/// ISO 2631-1 assessment of the seat of `model` in scenario `s` by time simulation (the same
/// path as `wbv simulate`): the figures a before/after table needs. `nonlinear`: by the
/// piecewise-linear simulation with the model's end-stops and unilateral tyres (as `wbv
/// simulate --nonlinear`), for a design the optimiser evaluated so in this scenario.
pub fn seat_assessment(model: &Model, seat: &str, s: &Scenario, hours: Option<f64>, nonlinear: bool) -> Result<wbv_iso2631::Assessment> {
    let sys = LinearSystem::assemble(model)?;
    crate::sim::check_options(&sys, &crate::sim::SimOptions { duration_s: s.duration_s, rate_hz: s.rate_hz })?;
    // Every axis the seat moves along, as `wbv simulate` judges them.
    let axes = crate::seat_axes::seat_axes(&sys, &sys.outputs());
    if axes.is_empty() {
        return Err(OptimizeError::NoSeat { seat: seat.to_string() }.into());
    }
    let rows: Vec<usize> = axes.iter().map(|a| a.row).collect();
    let mut road = time_road(model, s)?;
    let r = if nonlinear {
        let statics = Statics::new(model, &sys, STANDARD_GRAVITY)?;
        let sim = PiecewiseSimulator::new(model, &sys, &statics, s.rate_hz)?;
        sim.run(road.as_mut(), samples_of(s), &rows)?.response
    } else {
        Simulator::new(&sys, s.rate_hz).run(road.as_mut(), samples_of(s), &rows)?
    };
    use wbv_iso2631::assessment::{assess_series, Setup};
    let series: Vec<_> = axes.iter().enumerate().map(|(i, a)| (a.spec(), r.series(i))).collect();
    assess_series(Setup::seat_health(hours), s.rate_hz, &series, Vec::new(), Vec::new(), 0.0).map_err(|e| scenario_err(s, e).into())
}
