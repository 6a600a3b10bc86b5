//! The optimiser and the nonlinear behaviour of a candidate (issue 14): the metric
//! `endstop_impacts_per_hour` against the piecewise-linear simulator's own count, and the rule
//! that a candidate leaving its linear range is evaluated by the nonlinear simulation while one
//! inside it is not.

use std::sync::atomic::AtomicBool;
use wbv::assembly::OutputKind;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::optimize::{self, evaluate::time_road, parse_spec, Bound, Metric, Spec};
use wbv::sim::PiecewiseSimulator;
use wbv::{LinearSystem, Model};
use wbv_iso2631::Weighting;

/// The paper's half car on its 2 m/s sine (20 s, the optimiser's 1000 Hz), the seat's stroke
/// (both travels, m) the design variables.
fn stroke_text(road: &str, objective: &str) -> String {
    format!(
        r#"model = "saravanan-half-car"
[[scenario]]
name = "s"
road = "{road}"
speed = 2.0
duration = 20.0
[[variable]]
path = "seat-body.stops.extension"
min = 0.001
max = 1.0
log = true
[[variable]]
path = "seat-body.stops.compression"
min = 0.001
max = 1.0
log = true
[[objective]]
metric = "{objective}"
[algorithm]
kind = "ga"
population = 8
generations = 2
seed = 1
"#
    )
}

fn stroke_spec(road: &str, objective: &str) -> Spec {
    parse_spec("stroke.toml", &stroke_text(road, objective), None).unwrap()
}

/// The piecewise-linear run of `model` in the spec's one scenario, as the optimiser makes it:
/// the seat acceleration recorded.
fn piecewise(spec: &Spec, model: &Model) -> wbv::sim::NonlinearRun {
    let s = &spec.scenarios[0];
    let sys = LinearSystem::assemble(model).unwrap();
    let statics = Statics::new(model, &sys, STANDARD_GRAVITY).unwrap();
    let sim = PiecewiseSimulator::new(model, &sys, &statics, s.rate_hz).unwrap();
    let row = sim.output_map().row(&spec.seat, OutputKind::Acceleration).unwrap();
    let mut road = time_road(model, s).unwrap();
    sim.run(road.as_mut(), (s.duration_s * s.rate_hz).round() as usize, &[row]).unwrap()
}

#[test]
fn endstop_impacts_per_hour_is_the_piecewise_count_per_hour() {
    let spec = stroke_spec("sine", "endstop_impacts_per_hour");
    let ev = optimize::Evaluator::new(&spec).unwrap();
    // ±2 mm against a steady travel amplitude of about 8 mm: the seat hits both stops.
    let tiny = ev.model_at(&[0.002, 0.002]);
    let got = ev.metrics(&tiny).unwrap()[0].get(Metric::EndstopImpactsPerHour);
    let run = piecewise(&spec, &tiny);
    let impacts: usize = run.outcome.stops.iter().filter(|s| s.link == "seat-body").map(|s| s.impacts).sum();
    assert!(impacts > 10, "{impacts} impacts in 20 s on a ±2 mm stroke");
    let want = impacts as f64 * 3600.0 / run.outcome.duration_s;
    assert!(got > 0.0 && (got - want).abs() <= 1e-9 * want, "metric {got} vs {impacts} impacts × 3600 / {} s = {want}", run.outcome.duration_s);
    // A metre of stroke is never reached.
    let huge = ev.model_at(&[1.0, 1.0]);
    assert_eq!(ev.metrics(&huge).unwrap()[0].get(Metric::EndstopImpactsPerHour), 0.0);
    // A seat link without stops has none, without a run.
    let mut free = huge.clone();
    free.links.iter_mut().for_each(|l| l.stops = None);
    assert_eq!(ev.metrics(&free).unwrap()[0].get(Metric::EndstopImpactsPerHour), 0.0);
}

#[test]
fn a_candidate_beyond_its_stroke_is_evaluated_nonlinearly_and_one_within_is_not() {
    for road in ["sine", "iso8608:D"] {
        let spec = stroke_spec(road, "seat_aw");
        let ev = optimize::Evaluator::full(&spec).unwrap();
        let s = &spec.scenarios[0];
        // Outside: the linear answer (steady, or the frequency integral) passes the ±2 mm stops.
        let tiny = ev.model_at(&[0.002, 0.002]);
        let e = &ev.evaluate_model(&tiny).unwrap()[0];
        assert!(e.nonlinear, "{road}: ±2 mm is left");
        let run = piecewise(&spec, &tiny);
        let aw = wbv_iso2631::weighted_metrics(run.response.series(0), s.rate_hz, Weighting::Wk).unwrap().aw;
        let got = e.metrics.get(Metric::SeatAw);
        assert!((got - aw).abs() <= 1e-12 * aw, "{road}: seat a_w {got} vs the piecewise run's {aw}");
        // The linear answer, which the stops make wrong, is that of the same seat with a stroke
        // it never reaches.
        let huge = ev.model_at(&[1.0, 1.0]);
        let inside = &ev.evaluate_model(&huge).unwrap()[0];
        assert!(!inside.nonlinear, "{road}: ±1 m is never reached");
        let linear = inside.metrics.get(Metric::SeatAw);
        assert!(((got - linear) / linear).abs() > 0.05, "{road}: the stops change a_w: {got} vs linear {linear}");
        // Inside its range the rule changes nothing: every response metric is the linear model's.
        let mut lin = huge.clone();
        lin.links.iter_mut().for_each(|l| {
            l.stops = None;
            l.contact = Default::default();
        });
        assert!(!lin.is_nonlinear());
        let plain = &ev.evaluate_model(&lin).unwrap()[0];
        for m in [Metric::SeatAw, Metric::HeadRms, Metric::SeatTravelRms, Metric::TyreLoadRms, Metric::SeatVdv] {
            let (x, y) = (inside.metrics.get(m), plain.metrics.get(m));
            assert!(x.is_nan() && y.is_nan() || (x - y).abs() <= 1e-12 * y.abs(), "{road} {}: {x} vs {y}", m.name());
        }
    }
}

#[test]
fn the_search_counts_the_candidates_simulated_nonlinearly() {
    let spec = stroke_spec("sine", "seat_aw");
    let out = optimize::optimize(&spec, &AtomicBool::new(false), &mut |_| {}).unwrap();
    // Strokes from 1 mm to 1 m, log-uniform: some candidates are within 8 mm, some beyond.
    assert!(out.nonlinear_evaluations > 0 && out.nonlinear_evaluations < out.evaluations, "{} of {}", out.nonlinear_evaluations, out.evaluations);
    let ev = optimize::Evaluator::full(&spec).unwrap();
    let again = optimize::evaluate(&spec, &ev, &out.optimum.values).unwrap();
    assert_eq!(again.nonlinear, out.optimum.nonlinear);
}

#[test]
fn the_spec_takes_endstop_impacts_per_hour_as_objective_and_bounded_constraint() {
    let spec = stroke_spec("sine", "endstop_impacts_per_hour");
    assert_eq!(spec.objectives[0].metric, Metric::EndstopImpactsPerHour);
    let text = format!("{}\n[[constraint]]\nmetric = \"endstop_impacts_per_hour\"\nmax = 10.0\n", stroke_text("sine", "seat_aw"));
    let spec = parse_spec("stroke.toml", &text, None).unwrap();
    let c = spec.constraints.last().unwrap();
    assert_eq!((c.metric, c.bound), (Metric::EndstopImpactsPerHour, Bound::AtMost(10.0)));
    assert_eq!(c.label(&spec.scenario_names()), "endstop_impacts_per_hour ≤ 10 1/h");
    assert_eq!(Metric::parse("endstop_impacts_per_hour").unwrap().unit(), "1/h");
    // A bound must be a positive number.
    let bad = text.replace("max = 10.0", "max = -1.0");
    let e = parse_spec("stroke.toml", &bad, None).unwrap_err().to_string();
    assert!(e.contains("positive"), "{e}");
}

#[test]
fn a_candidate_resting_on_a_stop_keeps_its_linear_answer_unless_the_impacts_are_asked_for() {
    // Stops measured from the unloaded length, the paper's seat sagging 216 mm onto a 50 mm
    // compression stop: no equilibrium inside the stroke to judge or simulate from.
    let spec = stroke_spec("sine", "seat_aw");
    let mut on_stop = spec.base.clone();
    let seat = on_stop.links.iter_mut().find(|l| l.name() == "seat-body").unwrap();
    seat.stops.as_mut().unwrap().from = wbv::model::StopsFrom::Unloaded;
    // The search's evaluator of a spec on seat a_w (a report's, which wants the sag, refuses
    // such a model as before).
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let e = &ev.evaluate_model(&on_stop).unwrap()[0];
    assert!(!e.nonlinear && e.metrics.get(Metric::SeatAw) > 0.0);
    // A spec that asks for the impacts cannot evaluate it.
    let asks = stroke_spec("sine", "endstop_impacts_per_hour");
    assert!(optimize::Evaluator::new(&asks).unwrap().evaluate_model(&on_stop).is_err());
}
