//! The optimiser on problems with known answers: ZDT1 for NSGA-II (hypervolume), the paper's
//! seat against dense grid searches, reproducibility across thread counts, constraints.

use std::sync::atomic::AtomicBool;
use wbv::optimize::{self, nsga2, parse_spec, Fitness, Settings};

fn no_stop() -> AtomicBool {
    AtomicBool::new(false)
}

/// ZDT1: 30 variables in [0, 1]; the Pareto front is f2 = 1 − √f1 with hypervolume
/// 1.1² − ∫₀¹ (1 − √x) dx = 1.21 − 1/3 ≈ 0.8767 with respect to (1.1, 1.1).
fn zdt1(x: &[f64]) -> Fitness {
    let f1 = x[0];
    let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
    Fitness { objectives: vec![f1, g * (1.0 - (f1 / g).sqrt())], violation: 0.0 }
}

#[test]
fn nsga2_reaches_the_zdt1_front() {
    let s = Settings { population: 60, generations: 100, seed: 11, threads: 2, variation: Default::default() };
    let r = nsga2::minimize(30, 2, &zdt1, &s, &[], &no_stop(), &mut |_| {}).unwrap();
    let pts: Vec<[f64; 2]> = r.front.iter().map(|i| [i.fitness.objectives[0], i.fitness.objectives[1]]).collect();
    let hv = nsga2::hypervolume_2d(&pts, [1.1, 1.1]);
    assert!(hv >= 0.60, "hypervolume {hv} (ideal 0.8767)");
    assert!(r.front.len() >= 20, "front of {}", r.front.len());
}

#[test]
fn nsga2_respects_a_constraint_on_zdt1() {
    // f1 ≥ 0.5 expressed as a violation: the whole front must lie at x0 ≥ 0.5.
    let f = |x: &[f64]| {
        let mut z = zdt1(x);
        z.violation = (0.5 - x[0]).max(0.0);
        z
    };
    let s = Settings { population: 40, generations: 40, seed: 3, threads: 1, variation: Default::default() };
    let r = nsga2::minimize(10, 2, &f, &s, &[], &no_stop(), &mut |_| {}).unwrap();
    assert!(r.front.iter().all(|i| i.fitness.feasible() && i.genes[0] >= 0.5));
}

const SEAT_SPEC: &str = r#"
model = "saravanan-half-car"
[[scenario]]
name = "paper"
road = "sine"
[[variable]]
path = "seat-body.k"
min = 1000.0
max = 30000.0
log = true
[[variable]]
path = "seat-body.c"
min = 50.0
max = 3000.0
log = true
[[objective]]
metric = "seat_aw"
[algorithm]
kind = "ga"
population = 30
generations = 30
seed = 5
"#;

/// Dense log grid of (k_s, c_s): the best objective value and where.
fn grid_best(spec: &optimize::Spec, n: usize) -> (f64, Vec<f64>) {
    let ev = optimize::Evaluator::new(spec).unwrap();
    let mut best = (f64::INFINITY, vec![]);
    for i in 0..n {
        for j in 0..n {
            let g = [i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64];
            let v: Vec<f64> = spec.variables.iter().zip(g).map(|(var, t)| var.value(t)).collect();
            let e = optimize::evaluate(spec, &ev, &v).unwrap();
            if e.feasible() && e.objectives[0] < best.0 {
                best = (e.objectives[0], v);
            }
        }
    }
    best
}

#[test]
fn seat_optimum_matches_a_dense_grid_search() {
    let spec = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    let (grid, at) = grid_best(&spec, 81);
    let ga = out.optimum.objectives[0];
    assert!(ga <= grid * 1.01, "GA {ga} vs grid {grid} at {at:?}; GA at {:?}", out.optimum.values);
    assert!(ga <= out.baseline.objectives[0], "never worse than the baseline");
}

#[test]
fn seat_optimum_under_a_travel_constraint_matches_the_grid_and_respects_it() {
    // The limit is set below the travel of the unconstrained optimum, so it binds.
    let free = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let unconstrained = optimize::optimize(&free, &no_stop(), &mut |_| {}).unwrap();
    let travel = unconstrained.optimum.metrics[0].get(optimize::Metric::SeatTravelRms);
    let limit = 0.8 * travel;
    let text = format!("{SEAT_SPEC}\n[[constraint]]\nmetric = \"seat_travel_rms\"\nmax = {limit}\n");
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    assert!(out.feasible && out.optimum.feasible());
    assert!(out.optimum.constraints[0] <= limit * (1.0 + 1e-9), "{} > {limit}", out.optimum.constraints[0]);
    let (grid, _) = grid_best(&spec, 81);
    assert!(out.optimum.objectives[0] <= grid * 1.01, "GA {} vs grid {grid}", out.optimum.objectives[0]);
    assert!(out.optimum.objectives[0] > unconstrained.optimum.objectives[0], "the constraint binds");
}

#[test]
fn one_variable_optimum_matches_a_fine_scan() {
    // One parameter (the seat damper) over a random road: the objective path of the frequency
    // integral against a 2001-point scan.
    let text = r#"
model = "saravanan-half-car"
[[scenario]]
road = "iso8608:C"
speed = 4.0
[[variable]]
path = "seat-body.c"
min = 50.0
max = 3000.0
[[objective]]
metric = "seat_aw"
[algorithm]
kind = "ga"
population = 16
generations = 20
"#;
    let spec = parse_spec("c.toml", text, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let scan = (0..2001).map(|i| optimize::evaluate(&spec, &ev, &[spec.variables[0].value(i as f64 / 2000.0)]).unwrap().objectives[0]).fold(f64::INFINITY, f64::min);
    assert!(out.optimum.objectives[0] <= scan * 1.001, "GA {} vs scan {scan}", out.optimum.objectives[0]);
}

#[test]
fn same_seed_same_answer_with_one_and_two_threads() {
    let run = |threads: usize, kind: &str| {
        let text = SEAT_SPEC.replace("kind = \"ga\"", &format!("kind = \"{kind}\"\nthreads = {threads}"));
        let text = if kind == "nsga2" { format!("{text}\n[[objective]]\nmetric = \"seat_travel_rms\"\n") } else { text };
        let spec = parse_spec("seat.toml", &text, None).unwrap();
        optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap()
    };
    for kind in ["ga", "nsga2"] {
        let (a, b) = (run(1, kind), run(2, kind));
        assert_eq!(a.optimum, b.optimum, "{kind}");
        assert_eq!(a.front, b.front, "{kind}");
        assert_eq!(a.history, b.history, "{kind}");
    }
}

#[test]
fn an_impossible_constraint_reports_the_least_violating_design_as_infeasible() {
    let text = format!("{SEAT_SPEC}\n[[constraint]]\nmetric = \"seat_travel_rms\"\nmax = 1e-7\n");
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    assert!(!out.feasible && !out.optimum.feasible());
    assert!(out.optimum.violation <= out.baseline.violation);
}

#[test]
fn candidate_models_equal_the_set_path_and_the_optimum_is_a_valid_model() {
    let spec = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let v = [4321.0, 765.0];
    let direct = ev.model_at(&v);
    let via_set = wbv::resolve_model("saravanan-half-car", &spec.sets_for(&v)).unwrap();
    assert_eq!(direct.links, via_set.links);
    assert_eq!(direct.bodies, via_set.bodies);
    let m = optimize::optimised_model(&spec, &ev, &v).unwrap();
    let again = wbv::model::parse_model(&wbv::model::ModelSource { name: "optimised".into(), text: m.to_toml() }, &[]).unwrap();
    assert_eq!(again.links, m.links);
}

#[test]
fn steady_metrics_agree_with_time_simulation() {
    // The same sine scenario evaluated by the steady response and by time simulation (whose
    // start-up transient dies out within the 120 s).
    let spec = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let timed = parse_spec("seat.toml", &SEAT_SPEC.replace("road = \"sine\"", "road = \"sine\"\nmethod = \"time\""), None).unwrap();
    let (a, b) = (optimize::Evaluator::full(&spec).unwrap(), optimize::Evaluator::full(&timed).unwrap());
    let (ma, mb) = (a.metrics(&spec.base).unwrap(), b.metrics(&timed.base).unwrap());
    for m in [optimize::Metric::SeatAw, optimize::Metric::SeatTravelRms, optimize::Metric::HeadRms, optimize::Metric::TyreLoadRms, optimize::Metric::SeatVdv] {
        let (x, y) = (ma[0].get(m), mb[0].get(m));
        // VDV, a fourth-power dose, keeps more of the start-up transient than an r.m.s. does.
        let tol = if m == optimize::Metric::SeatVdv { 0.06 } else { 0.03 };
        assert!(((x - y) / x).abs() < tol, "{}: steady {x} vs time {y}", m.name());
    }
}

#[test]
fn the_search_grid_of_the_frequency_integral_is_converged() {
    // The optimiser integrates random responses on a coarser grid than the 400 points per
    // decade of `wbv` elsewhere, for speed; this is what that costs, on both paper cars.
    for model in ["saravanan-half-car", "saravanan-full-car"] {
        let spec_at = |ppd: usize| {
            let text = format!(
                "model = \"{model}\"\n[[scenario]]\nroad = \"iso8608:D,tracks=independent\"\nspeed = 4.0\npoints_per_decade = {ppd}\n\
                 [[variable]]\npath = \"seat-body.c\"\nmin = 50.0\nmax = 3000.0\n[[objective]]\nmetric = \"seat_aw\"\n\
                 [algorithm]\nkind = \"ga\"\n"
            );
            parse_spec("grid.toml", &text, None).unwrap()
        };
        let fine = spec_at(400);
        let coarse = parse_spec(
            "grid.toml",
            &format!("model = \"{model}\"\n[[scenario]]\nroad = \"iso8608:D,tracks=independent\"\nspeed = 4.0\n[[variable]]\npath = \"seat-body.c\"\nmin = 50.0\nmax = 3000.0\n[[objective]]\nmetric = \"seat_aw\"\n[algorithm]\nkind = \"ga\"\n"),
            None,
        )
        .unwrap();
        let (ef, ec) = (optimize::Evaluator::full(&fine).unwrap(), optimize::Evaluator::full(&coarse).unwrap());
        for c in [60.0, 184.8, 1000.0, 3000.0] {
            let (mf, mc) = (ef.metrics(&ef.model_at(&[c])).unwrap(), ec.metrics(&ec.model_at(&[c])).unwrap());
            for m in [optimize::Metric::SeatAw, optimize::Metric::SeatTravelRms, optimize::Metric::HeadRms, optimize::Metric::TyreLoadRms] {
                let (x, y) = (mf[0].get(m), mc[0].get(m));
                assert!(((x - y) / x).abs() < 2e-3, "{model}, c = {c}: {} fine {x} vs default {y}", m.name());
            }
        }
    }
}
