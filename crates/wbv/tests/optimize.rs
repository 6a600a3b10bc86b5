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
        // Compared by their exact (round-trip) text, so that a metric the spec does not give
        // (NaN: the seat test's without a class) compares equal to itself.
        assert_eq!(format!("{:?}", a.optimum), format!("{:?}", b.optimum), "{kind}");
        assert_eq!(format!("{:?}", a.front), format!("{:?}", b.front), "{kind}");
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
fn the_evaluator_plans_each_scenario_and_refuses_a_time_run_that_would_fail() {
    use optimize::Method;
    // A sine road: the steady response, unless time simulation is asked for.
    let spec = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    assert!(matches!(optimize::Evaluator::new(&spec).unwrap().method(0), Method::Steady(_)));
    let timed = parse_spec("seat.toml", &SEAT_SPEC.replace("road = \"sine\"", "road = \"sine\"\nmethod = \"time\""), None).unwrap();
    assert_eq!(optimize::Evaluator::new(&timed).unwrap().methods(), [Method::Time]);
    // An ISO 8608 road: the frequency integral, unless a metric needs the time series.
    let random = parse_spec("seat.toml", &SEAT_SPEC.replace("road = \"sine\"", "road = \"iso8608:C\""), None).unwrap();
    assert!(matches!(optimize::evaluate::methods(&random)[0], Method::Random { independent: false, points_per_decade: 100, .. }));
    let vdv = parse_spec("seat.toml", &random_vdv(), None).unwrap();
    assert_eq!(optimize::evaluate::methods(&vdv), [Method::Time]);
    // The spec is valid; the planning refuses the time run the simulation would refuse.
    let slow = SEAT_SPEC.replace("road = \"sine\"", "road = \"sine\"\nmethod = \"time\"\nrate = 20");
    let spec = parse_spec("seat.toml", &slow, None).unwrap();
    let e = optimize::Evaluator::new(&spec).unwrap_err().to_string();
    assert!(e.contains("seat.toml") && e.contains("scenario 'paper': rate 20 Hz is too low"), "{e}");
    assert_eq!(optimize::evaluate::planned(&spec).unwrap_err().to_string(), e);
}

fn random_vdv() -> String {
    SEAT_SPEC.replace("road = \"sine\"", "road = \"iso8608:C\"").replace("metric = \"seat_aw\"", "metric = \"seat_vdv\"")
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

/// The mass the half car's seat link carries: the seat and the occupant above it, kg (from the
/// model's bodies).
fn seated_mass(model: &wbv::Model) -> f64 {
    ["head", "upper_torso", "viscera", "lower_torso", "seat"].iter().map(|b| model.bodies[model.body_index(b).unwrap()].mass).sum()
}

#[test]
fn seat_sag_and_natural_frequency_match_the_hand_calculation() {
    let spec = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let ev = optimize::Evaluator::full(&spec).unwrap();
    let g = wbv::model::STANDARD_GRAVITY;
    for k in [1000.0, 2943.0, 12000.0, 30000.0] {
        let model = ev.model_at(&[k, 500.0]);
        let m = seated_mass(&model);
        let got = ev.metrics(&model).unwrap();
        let sag = got[0].get(optimize::Metric::SeatStaticSag);
        let f = got[0].get(optimize::Metric::SeatNaturalFrequency);
        let (sag_hand, f_hand) = (m * g / k, (k / m).sqrt() / (2.0 * std::f64::consts::PI));
        assert!((sag - sag_hand).abs() <= 1e-9 * sag_hand, "k = {k}: sag {sag} vs m·g/k = {sag_hand}");
        assert!((f - f_hand).abs() <= 1e-9 * f_hand, "k = {k}: f {f} vs √(k/m)/2π = {f_hand}");
    }
}

#[test]
fn seat_optimum_under_a_sag_bound_respects_it_and_matches_the_grid() {
    // The unconstrained optimum sags more than the bound, so the bound binds.
    let free = parse_spec("seat.toml", SEAT_SPEC, None).unwrap();
    let unconstrained = optimize::optimize(&free, &no_stop(), &mut |_| {}).unwrap();
    let sag = unconstrained.optimum.metrics[0].get(optimize::Metric::SeatStaticSag);
    let limit = 0.05;
    assert!(sag > limit, "the free optimum sags {sag} m");
    let text = format!("{SEAT_SPEC}\n[[constraint]]\nmetric = \"seat_static_sag\"\nmax = {limit}\n");
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    assert!(out.feasible && out.optimum.feasible());
    let got = out.optimum.metrics[0].get(optimize::Metric::SeatStaticSag);
    assert!(got <= limit * (1.0 + 1e-9), "sag {got} > {limit}");
    let k_min = seated_mass(&spec.base) * wbv::model::STANDARD_GRAVITY / limit;
    assert!(out.optimum.values[0] >= k_min * (1.0 - 1e-6), "k_s {} below m·g/δ = {k_min}", out.optimum.values[0]);
    let (grid, _) = grid_best(&spec, 81);
    assert!(out.optimum.objectives[0] <= grid * 1.01, "GA {} vs grid {grid}", out.optimum.objectives[0]);
    assert!(out.optimum.objectives[0] > unconstrained.optimum.objectives[0], "the bound binds");
}

#[test]
fn a_natural_frequency_floor_is_a_lower_limit() {
    let f_min = 1.5;
    let text = format!("{SEAT_SPEC}\n[[constraint]]\nmetric = \"seat_natural_frequency\"\nmin = {f_min}\n");
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    assert_eq!(spec.constraints[0].bound, optimize::Bound::AtLeast(f_min));
    assert!(spec.constraints[0].label(&spec.scenario_names()).contains("≥ 1.5 Hz"));
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    assert!(out.optimum.feasible());
    assert!(out.optimum.constraints[0] >= f_min * (1.0 - 1e-9), "f {} < {f_min}", out.optimum.constraints[0]);
    let k_min = seated_mass(&spec.base) * (2.0 * std::f64::consts::PI * f_min).powi(2);
    assert!(out.optimum.values[0] >= k_min * (1.0 - 1e-6), "k_s {} below m·(2πf)² = {k_min}", out.optimum.values[0]);
    // Below the floor the violation is the relative shortfall.
    let c = &spec.constraints[0];
    assert!((c.violation(0.75 * f_min) - 0.25).abs() < 1e-12 && c.violation(2.0 * f_min) == 0.0);
}

#[test]
fn a_constraint_needs_exactly_one_of_max_and_min() {
    for (extra, says) in [("max = 0.05\nmin = 0.01\n", "not both"), ("", "max = …"), ("min = -1.0\n", "positive")] {
        let text = format!("{SEAT_SPEC}\n[[constraint]]\nmetric = \"seat_static_sag\"\n{extra}");
        let e = parse_spec("seat.toml", &text, None).unwrap_err().to_string();
        assert!(e.contains(says), "{extra:?}: {e}");
    }
}

#[test]
fn tyre_lift_off_on_a_random_road_is_the_gaussian_tail_of_the_tyre_force() {
    // P(load < 0) = Φ(−L₀/σ) of the worst tyre, which is also the one with the largest σ/L₀.
    // The Gaussian figure of a linear answer: the paper's seat passes its ±50 mm stroke on class
    // E (and a tyre may fly), so the half car with its stops and unilateral tyres would be
    // evaluated by the nonlinear simulation; the linear half car keeps its linear answer.
    let text = SEAT_SPEC.replace("road = \"sine\"", "road = \"iso8608:E\"\nspeed = 5.0");
    let mut spec = parse_spec("seat.toml", &text, None).unwrap();
    assert!(optimize::Evaluator::full(&spec).unwrap().evaluate_model(&spec.base).unwrap()[0].nonlinear);
    spec.base.links.iter_mut().for_each(|l| {
        l.stops = None;
        l.contact = Default::default();
    });
    let ev = optimize::Evaluator::full(&spec).unwrap();
    let m = ev.metrics(&spec.base).unwrap();
    let ratio = m[0].get(optimize::Metric::TyreLoadRms);
    let p = m[0].get(optimize::Metric::TyreLiftOffFraction);
    let want = wbv::sim::validity::normal_tail(1.0, ratio);
    assert!(p > 1e-6 && p < 0.5, "class E at 5 m/s should lift a tyre now and then: {p}");
    assert!((p - want).abs() <= 1e-9 * want, "lift-off {p} vs Φ(−L₀/σ) = {want}");
}

/// A box whose corner leaves a freedom unrestrained (both tyres under one point of a pitching
/// body) is a valid spec: reading it checks the corners' fields, not that they assemble. The
/// search then meets that corner as a candidate that fails (an error, which it scores worst),
/// while the base and the inside of the box evaluate.
#[test]
fn a_corner_that_does_not_assemble_is_a_failed_candidate_not_a_bad_spec() {
    let d = tempfile::tempdir().unwrap();
    let model = "[model]\nname = \"pitching\"\nseat = \"seat\"\n\n[[body]]\nname = \"body\"\nmass = 400.0\npitch_inertia = 500.0\n\n\
                 [[body]]\nname = \"seat\"\nmass = 5.0\n\n[[contact]]\nname = \"front\"\nx = 1.2\n\n[[contact]]\nname = \"rear\"\nx = -1.3\n\n\
                 [[link]]\nupper = \"seat\"\nlower = \"body\"\nlower_at = { x = -0.3 }\nk = 3000.0\nc = 180.0\n\n\
                 [[link]]\nname = \"front-tyre\"\nupper = \"body\"\nlower = \"front\"\nupper_at = { x = 1.2 }\nk = 1.8e5\nc = 500.0\n\n\
                 [[link]]\nname = \"rear-tyre\"\nupper = \"body\"\nlower = \"rear\"\nupper_at = { x = -1.3 }\nk = 1.8e5\nc = 500.0\n";
    std::fs::write(d.path().join("pitching.toml"), model).unwrap();
    let spec_text = "model = \"pitching.toml\"\n[[scenario]]\nname = \"paper\"\nroad = \"sine\"\n\
                     [[variable]]\npath = \"rear-tyre.upper_at.x\"\nmin = -1.3\nmax = 1.2\n\
                     [[objective]]\nmetric = \"seat_aw\"\n[algorithm]\nkind = \"ga\"\npopulation = 8\ngenerations = 2\nseed = 1\n";
    let spec = parse_spec("pitching-spec.toml", spec_text, Some(d.path())).unwrap_or_else(|e| panic!("{e}"));
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let at = |x: f64| optimize::evaluate(&spec, &ev, &[x]);
    assert!(at(-1.3).unwrap().objectives[0].is_finite(), "the base");
    assert!(at(0.0).unwrap().objectives[0].is_finite(), "inside the box");
    let corner = at(1.2).expect_err("both tyres under x = 1.2: the pitch is free");
    assert!(corner.to_string().contains("no elastic path"), "{corner}");
}
