//! The optimiser's seat-test metrics: `seat_factor` and `damping_transmissibility` equal what
//! the seat-test library gives for the same seat, a search respects a damping-test bound, and
//! a missing or unknown class is refused with its line.

use std::sync::atomic::AtomicBool;
use wbv::optimize::{self, parse_spec, Metric};
use wbv::seat_test::{damping_test, seat_by_frequency, DampingOptions, InputClass, Occupant, TestPerson, TestRig};

fn no_stop() -> AtomicBool {
    AtomicBool::new(false)
}

fn spec_text(model: &str, class: &str, constraint: &str) -> String {
    format!(
        r#"
model = "{model}"
{class}
[[scenario]]
name = "paper"
road = "sine"
[[variable]]
path = "seat-body.k"
min = 1500.0
max = 30000.0
log = true
[[variable]]
path = "seat-body.c"
min = 50.0
max = 3000.0
log = true
[[objective]]
metric = "seat_factor"
{constraint}
[algorithm]
kind = "ga"
population = 16
generations = 12
seed = 3
"#
    )
}

/// The library's values for the seat part `seat` (a preset) with overrides `sets`:
/// (mean SEAT of the light and heavy person for `class`, damping-test FRF peak, damping-test
/// transmissibility by its time sweep).
fn library_values(seat: &str, sets: &[String], class: InputClass) -> (f64, f64, f64) {
    let model = wbv::resolve_model(seat, sets).unwrap();
    let seat_of = |p: TestPerson| seat_by_frequency(&TestRig::new(&model, seat, p.mass_kg, &Occupant::Rigid).unwrap(), class).unwrap().seat;
    let mean = 0.5 * (seat_of(TestPerson::light()) + seat_of(TestPerson::heavy()));
    let d = damping_test(&model, seat, &DampingOptions::default()).unwrap();
    (mean, d.frf_peak.1, d.transmissibility)
}

#[test]
fn seat_metrics_equal_the_seat_test_library() {
    let spec =
        parse_spec("seat.toml", &spec_text("saravanan-seat", "seat_class = \"AG2\"", "[[constraint]]\nmetric = \"damping_transmissibility\"\nmax = 5.0"), None).unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    for values in [[2943.0, 184.8], [8000.0, 600.0]] {
        let e = optimize::evaluate(&spec, &ev, &values).unwrap();
        let sets: Vec<String> = vec![format!("seat-body.k={}", values[0]), format!("seat-body.c={}", values[1])];
        let (seat, _, sweep) = library_values("saravanan-seat", &sets, InputClass::Ag2);
        let got_seat = e.metrics[0].get(Metric::SeatFactor);
        let got_damping = e.metrics[0].get(Metric::DampingTransmissibility);
        assert!((got_seat - seat).abs() <= 1e-9 * seat, "seat_factor {got_seat} vs library {seat}");
        // The preset has end-stops: the library's time sweep.
        assert!((got_damping - sweep).abs() <= 1e-9 * sweep, "damping_transmissibility {got_damping} vs library {sweep}");
    }
}

#[test]
fn a_linear_seat_s_damping_metric_is_the_damping_test_s_frf_peak() {
    // saravanan-seat without its end-stops, as a model file.
    let preset = wbv::model_source("saravanan-seat", None).unwrap();
    let linear: String = preset.text.lines().filter(|l| !l.starts_with("stops")).map(|l| format!("{l}\n")).collect();
    let dir = std::env::temp_dir().join(format!("wbv-optimize-seat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("linear-seat.toml"), &linear).unwrap();
    let spec =
        parse_spec("seat.toml", &spec_text("linear-seat.toml", "seat_class = \"IT2\"", "[[constraint]]\nmetric = \"damping_transmissibility\"\nmax = 5.0"), Some(&dir))
            .unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let values = [5000.0, 300.0];
    let e = optimize::evaluate(&spec, &ev, &values).unwrap();
    let model = ev.model_at(&values);
    assert!(!model.is_nonlinear());
    let d = damping_test(&model, "linear-seat", &DampingOptions::default()).unwrap();
    let got = e.metrics[0].get(Metric::DampingTransmissibility);
    assert!((got - d.frf_peak.1).abs() <= 1e-9 * d.frf_peak.1, "{got} vs FRF peak {}", d.frf_peak.1);
    // and the sweep itself agrees with it (the library's own check, to the sweep's accuracy).
    assert!((got - d.transmissibility).abs() <= 0.01 * got, "{got} vs sweep {}", d.transmissibility);
    let seat_of = |p: TestPerson| seat_by_frequency(&TestRig::new(&model, "linear-seat", p.mass_kg, &Occupant::Rigid).unwrap(), InputClass::It2).unwrap().seat;
    let mean = 0.5 * (seat_of(TestPerson::light()) + seat_of(TestPerson::heavy()));
    assert!((e.metrics[0].get(Metric::SeatFactor) - mean).abs() <= 1e-9 * mean);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn seat_metrics_of_a_whole_vehicle_use_its_seat_part() {
    // saravanan-half-car's seat split from the vehicle and the occupant is the paper's seat:
    // the same values as the saravanan-seat preset.
    let spec =
        parse_spec("seat.toml", &spec_text("saravanan-half-car", "seat_class = \"EM3\"", "[[constraint]]\nmetric = \"damping_transmissibility\"\nmax = 5.0"), None)
            .unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let e = optimize::evaluate(&spec, &ev, &[2943.0, 184.8]).unwrap();
    let part = optimize::evaluate::seat_part(&ev.model_at(&[2943.0, 184.8])).unwrap();
    let seat_of = |p: TestPerson| seat_by_frequency(&TestRig::new(&part, "seat", p.mass_kg, &Occupant::Rigid).unwrap(), InputClass::Em3).unwrap().seat;
    let mean = 0.5 * (seat_of(TestPerson::light()) + seat_of(TestPerson::heavy()));
    assert!((e.metrics[0].get(Metric::SeatFactor) - mean).abs() <= 1e-9 * mean);
    let sweep = damping_test(&part, "seat", &DampingOptions::default()).unwrap().transmissibility;
    assert!((e.metrics[0].get(Metric::DampingTransmissibility) - sweep).abs() <= 1e-9 * sweep);
}

#[test]
fn a_seat_optimisation_respects_the_damping_bound() {
    // The bound is set below the damping transmissibility of the unconstrained optimum, so it
    // binds.
    let free = parse_spec("seat.toml", &spec_text("saravanan-seat", "seat_class = \"AG2\"", ""), None).unwrap();
    let ev = optimize::Evaluator::new(&free).unwrap();
    let unconstrained = optimize::optimize(&free, &no_stop(), &mut |_| {}).unwrap();
    let part = optimize::evaluate::seat_part(&ev.model_at(&unconstrained.optimum.values)).unwrap();
    let t_free = optimize::evaluate::damping_transmissibility(&part).unwrap();
    let limit = 0.8 * t_free;
    let text = spec_text("saravanan-seat", "seat_class = \"AG2\"", &format!("[[constraint]]\nmetric = \"damping_transmissibility\"\nmax = {limit}"));
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    let out = optimize::optimize(&spec, &no_stop(), &mut |_| {}).unwrap();
    assert!(out.feasible && out.optimum.feasible());
    assert!(out.optimum.constraints[0] <= limit * (1.0 + 1e-9), "{} > {limit}", out.optimum.constraints[0]);
    assert!(out.optimum.objectives[0] >= unconstrained.optimum.objectives[0], "the bound costs SEAT");
    assert!(out.optimum.objectives[0] <= out.baseline.objectives[0] || !out.baseline.feasible(), "no worse than a feasible baseline");
}

#[test]
fn a_missing_or_unknown_class_is_refused_with_its_line() {
    let missing = parse_spec("seat.toml", &spec_text("saravanan-seat", "", ""), None).unwrap_err().to_string();
    assert!(missing.contains("seat_class") && missing.contains("line "), "{missing}");
    let unknown = parse_spec("seat.toml", &spec_text("saravanan-seat", "seat_class = \"AG9\"", ""), None).unwrap_err().to_string();
    assert!(unknown.contains("AG9") && unknown.contains("line 3") && unknown.contains("EM1"), "{unknown}");
}

/// The stroke is a design variable: `LINK.stops.extension` and `.compression` set the free
/// travel of the candidate's stops, and the damping metric of a candidate equals the library's
/// damping test of the seat with that stroke set by `--set`. The damping test drives the
/// platform at an amplitude proportional to the stroke (docs/seat-test.md), and a seat whose
/// only nonlinearity is its stops is homogeneous (scale every travel and the input by the same
/// factor and the response scales with them), so its transmissibility does not depend on the
/// stroke: a check of the sweep as much as of the variable.
#[test]
fn the_stroke_is_a_design_variable() {
    let base = spec_text("saravanan-seat", "seat_class = \"AG2\"", "[[constraint]]\nmetric = \"damping_transmissibility\"\nmax = 5.0");
    let text = base.replace(
        "[[objective]]",
        "[[variable]]\npath = \"seat-body.stops.extension\"\nmin = 0.02\nmax = 0.08\n[[variable]]\npath = \"seat-body.stops.compression\"\nmin = 0.02\nmax = 0.08\n[[objective]]",
    );
    let spec = parse_spec("seat.toml", &text, None).unwrap();
    let ev = optimize::Evaluator::new(&spec).unwrap();
    let mut seen = Vec::new();
    for stroke in [0.03, 0.06] {
        let e = optimize::evaluate(&spec, &ev, &[2943.0, 184.8, stroke, stroke]).unwrap();
        let sets = [
            "seat-body.k=2943".to_string(),
            "seat-body.c=184.8".to_string(),
            format!("seat-body.stops.extension={stroke}"),
            format!("seat-body.stops.compression={stroke}"),
        ];
        let (_, _, sweep) = library_values("saravanan-seat", &sets, InputClass::Ag2);
        let got = e.metrics[0].get(Metric::DampingTransmissibility);
        assert!((got - sweep).abs() <= 1e-9 * sweep, "stroke {stroke} m: metric {got} vs library {sweep}");
        seen.push(got);
    }
    // Homogeneity: the same transmissibility at both strokes, to the sweep's resolution.
    assert!((seen[0] - seen[1]).abs() <= 1e-6 * seen[1], "{seen:?}");
    // A link without stops has no stroke to vary: the path is not a number.
    let no_stops = text.replace("seat-body.stops.extension", "seat-body.stops.k_typo");
    assert!(parse_spec("seat.toml", &no_stops, None).is_err());
}
