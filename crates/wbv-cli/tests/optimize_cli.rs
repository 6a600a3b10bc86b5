//! `wbv optimize` end to end: the outputs of a run, and one test per refused input.

mod support;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use support::{refused, stderr, wbv};

const BASE: &str = r#"model = "saravanan-half-car"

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

[[objective]]
metric = "seat_aw"

[algorithm]
kind = "ga"
population = 12
generations = 4
seed = 1
"#;

fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run_spec(text: &str, extra: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let p = write_spec(dir.path(), "spec.toml", text);
    let mut args = vec!["optimize", p.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    wbv(&args)
}

#[test]
fn a_run_writes_every_output_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{BASE}\n[[constraint]]\nmetric = \"seat_travel_rms\"\nmax = 0.05\n");
    let spec = write_spec(dir.path(), "spec.toml", &text);
    let out = dir.path().join("out");
    let o = wbv(&["optimize", spec.to_str().unwrap(), "--json", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["algorithm"], "ga");
    assert_eq!(j["variables"].as_array().unwrap().len(), 2);
    assert!(j["objectives"][0]["optimum"].as_f64().unwrap() <= j["objectives"][0]["baseline"].as_f64().unwrap());
    assert!(j["scenarios"][0]["iso_optimum"]["axes"][0]["aw"].as_f64().unwrap() > 0.0);
    assert_eq!(j["history"].as_array().unwrap().len(), 5);
    for f in ["optimised-model.toml", "summary.json", "convergence.csv", "convergence.svg", "report.html"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    roxmltree::Document::parse_with_options(&html, opts).expect("report.html is well-formed");
    assert!(html.contains("Before and after") && html.contains("Convergence"));
    // The optimised model is ready for `wbv simulate`.
    let s = wbv(&["simulate", out.join("optimised-model.toml").to_str().unwrap(), "--duration", "5", "--json"]);
    assert!(s.status.success(), "{}", stderr(&s));
}

#[test]
fn nsga2_writes_the_pareto_front() {
    let text = BASE.replace("kind = \"ga\"", "kind = \"nsga2\"") + "\n[[objective]]\nmetric = \"seat_travel_rms\"\n";
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), "spec.toml", &text);
    let out = dir.path().join("out");
    let o = wbv(&["optimize", spec.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Pareto front"));
    for f in ["pareto.csv", "pareto.svg"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
}

#[test]
fn the_same_seed_gives_the_same_json_with_one_or_two_threads() {
    let strip = |o: &Output| {
        let mut j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        // Wall time and the temporary spec path differ between runs; nothing else may.
        j["elapsed_s"] = serde_json::Value::Null;
        j["spec"] = serde_json::Value::Null;
        j["optimised_model"] = serde_json::Value::Null;
        j
    };
    let a = run_spec(BASE, &["--json", "--threads", "1"]);
    let b = run_spec(BASE, &["--json", "--threads", "2"]);
    assert_eq!(strip(&a), strip(&b));
}

#[test]
fn reversed_or_infinite_bounds_are_refused_with_their_line() {
    let o = run_spec(&BASE.replace("min = 1000.0\nmax = 30000.0", "min = 30000.0\nmax = 1000.0"), &[]);
    refused(&o, 1, &["spec.toml, line 8", "seat-body.k", "min = 30000 must be below max = 1000"]);
    let o = run_spec(&BASE.replace("max = 3000.0", "max = inf"), &[]);
    refused(&o, 1, &["seat-body.c", "bounds must be finite"]);
}

#[test]
fn an_unknown_variable_or_metric_lists_the_valid_ones() {
    let o = run_spec(&BASE.replace("seat-body.k", "seat-body.kk"), &[]);
    refused(&o, 1, &["seat-body.kk", "fields are", "k, c"]);
    let o = run_spec(&BASE.replace("seat-body.k", "seat-bod.k"), &[]);
    refused(&o, 1, &["did you mean 'seat-body'"]);
    let o = run_spec(&BASE.replace("metric = \"seat_aw\"", "metric = \"seat_aww\""), &[]);
    refused(&o, 1, &["unknown metric 'seat_aww'", "did you mean 'seat_aw'", "seat_travel_rms", "tyre_load_rms"]);
}

#[test]
fn seat_factor_without_or_with_an_unknown_class_is_refused_with_its_line() {
    let seat = BASE.replace("metric = \"seat_aw\"", "metric = \"seat_factor\"");
    let o = run_spec(&seat, &[]);
    refused(&o, 1, &["spec.toml, line 19", "seat_factor needs the seat-test input class", "seat_class", "AG2"]);
    let o = run_spec(&seat.replacen("\n", "\nseat_class = \"AG7\"\n", 1), &[]);
    refused(&o, 1, &["spec.toml, line 2", "unknown seat-test input class 'AG7'", "EM1", "IT4"]);
}

#[test]
fn no_objective_is_refused() {
    let o = run_spec(&BASE.replace("[[objective]]\nmetric = \"seat_aw\"\n", ""), &[]);
    refused(&o, 1, &["no objective", "seat_aw"]);
}

#[test]
fn ga_with_several_objectives_needs_weights() {
    let o = run_spec(&format!("{BASE}\n[[objective]]\nmetric = \"seat_travel_rms\"\n"), &[]);
    refused(&o, 1, &["ga minimises one number", "weight", "nsga2"]);
    // With weights it runs.
    let text = BASE.replace("metric = \"seat_aw\"", "metric = \"seat_aw\"\nweight = 1.0") + "\n[[objective]]\nmetric = \"seat_travel_rms\"\nweight = 0.5\n";
    let o = run_spec(&text, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn tiny_populations_and_generations_are_refused_with_the_minimum() {
    let o = run_spec(&BASE.replace("population = 12", "population = 4"), &[]);
    refused(&o, 1, &["population = 4", "at least 8"]);
    let o = run_spec(&BASE.replace("generations = 4", "generations = 1"), &[]);
    refused(&o, 1, &["generations = 1", "at least 2"]);
}

#[test]
fn unmet_constraints_write_the_least_violating_design_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{BASE}\n[[constraint]]\nmetric = \"seat_travel_rms\"\nmax = 1e-6\n");
    let spec = write_spec(dir.path(), "spec.toml", &text);
    let out = dir.path().join("out");
    let o = wbv(&["optimize", spec.to_str().unwrap(), "--quiet", "--json", "--out", out.to_str().unwrap()]);
    refused(&o, 1, &["no design met every constraint", "least-violating"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["feasible"], false);
    assert!(out.join("optimised-model.toml").exists());
}

#[test]
fn other_bad_inputs_are_refused_clearly() {
    let o = run_spec(&BASE.replace("kind = \"ga\"", "kind = \"pso\""), &[]);
    refused(&o, 1, &["kind = \"pso\" is unknown", "nsga2"]);
    let o = run_spec(&BASE.replace("model = \"saravanan-half-car\"", "model = \"no-such-car\""), &[]);
    refused(&o, 1, &["no-such-car", "presets:"]);
    let o = run_spec(&BASE.replace("road = \"sine\"", "road = \"sine:amplitude=-1\""), &[]);
    refused(&o, 1, &["scenario 'paper'", "amplitude"]);
    // A time run the simulation would refuse is refused before the search.
    let o = run_spec(&BASE.replace("road = \"sine\"", "road = \"sine\"\nmethod = \"time\"\nrate = 20"), &[]);
    refused(&o, 1, &["spec.toml", "scenario 'paper': rate 20 Hz is too low"]);
    let o = run_spec(&BASE.replace("seed = 1", "seed = 1\nsped = 2"), &[]);
    refused(&o, 1, &["spec.toml, line", "unknown field `sped`"]);
    let o = wbv(&["optimize", "/no/such/spec.toml"]);
    refused(&o, 1, &["/no/such/spec.toml"]);
    let o = wbv(&["optimize"]);
    assert_eq!(o.status.code(), Some(2), "usage error: {}", stderr(&o));
    let o = wbv(&["optimize", "x.toml", "--threads", "many"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_shipped_examples_parse() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for f in ["optimize-paper-seat.toml", "optimize-paper-pareto.toml"] {
        let p = root.join(f);
        let spec = wbv::optimize::load_spec(&p).unwrap_or_else(|e| panic!("{f}: {e}"));
        wbv::optimize::evaluate::planned(&spec).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
}

#[cfg(unix)]
#[test]
fn ctrl_c_writes_the_best_so_far_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(dir.path(), "spec.toml", &BASE.replace("generations = 4", "generations = 100000"));
    let out = dir.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_wbv"))
        .args(["optimize", spec.to_str().unwrap(), "--quiet", "--json", "--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Long enough for the handler to be installed and a few generations to run.
    std::thread::sleep(std::time::Duration::from_millis(2500));
    // SAFETY: signalling a child process we started and still own.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let o = child.wait_with_output().unwrap();
    refused(&o, 130, &["interrupted"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["interrupted"], true);
    assert!(j["generations_run"].as_u64().unwrap() < 100000);
    assert!(out.join("optimised-model.toml").exists() && out.join("report.html").exists());
}

#[test]
fn a_lower_limit_is_reported_as_min() {
    let text = format!("{BASE}\n[[constraint]]\nmetric = \"seat_natural_frequency\"\nmin = 1.5\n");
    let o = run_spec(&text, &["--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = &j["constraints"][0];
    assert_eq!(c["min"].as_f64(), Some(1.5));
    assert!(c["max"].is_null());
    assert!(c["label"].as_str().unwrap().contains("≥ 1.5 Hz"), "{c}");
    assert!(c["optimum"].as_f64().unwrap() >= 1.5 && c["optimum_ok"] == true);
}

#[test]
fn the_paper_seat_example_finds_a_seat_within_its_sag_bound() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let p = root.join("optimize-paper-seat.toml");
    let o = wbv(&["optimize", p.to_str().unwrap(), "--json", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["feasible"], true);
    let sag = j["constraints"].as_array().unwrap().iter().find(|c| c["metric"] == "seat_static_sag").expect("the example bounds the sag");
    let limit = sag["max"].as_f64().unwrap();
    assert!(sag["optimum"].as_f64().unwrap() <= limit * (1.0 + 1e-9), "{sag}");
    assert!(sag["baseline_ok"] == false, "the paper's seat sags beyond the bound: {sag}");
}

#[test]
fn candidates_leaving_the_linear_range_are_counted_and_named() {
    // Seat strokes from 1 mm to 1 m on the paper's sine (about 8 mm of travel): some candidates
    // hit their stops and are simulated nonlinearly, the ±1 mm baseline among them.
    let text = BASE
        .replace("name = \"paper\"\nroad = \"sine\"", "name = \"paper\"\nroad = \"sine\"\nduration = 10.0")
        .replace("path = \"seat-body.k\"\nmin = 1000.0\nmax = 30000.0", "path = \"seat-body.stops.extension\"\nmin = 0.001\nmax = 1.0")
        .replace("path = \"seat-body.c\"\nmin = 50.0\nmax = 3000.0", "path = \"seat-body.stops.compression\"\nmin = 0.001\nmax = 1.0\nlog = true")
        .replace("set = []", "")
        + "\n[[constraint]]\nmetric = \"endstop_impacts_per_hour\"\nmax = 100000.0\n";
    let text = text.replacen(
        "model = \"saravanan-half-car\"",
        "model = \"saravanan-half-car\"\nset = [\"seat-body.stops.extension=0.001\", \"seat-body.stops.compression=0.001\"]",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let p = write_spec(dir.path(), "spec.toml", &text);
    let o = wbv(&["optimize", p.to_str().unwrap(), "--json", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (n, of) = (j["nonlinear_evaluations"].as_u64().unwrap(), j["evaluations"].as_u64().unwrap());
    assert!(n > 0 && n < of, "{n} of {of}");
    assert_eq!(j["scenarios"][0]["nonlinear_baseline"], true);
    let impacts = j["scenarios"][0]["metrics_baseline"].as_array().unwrap().iter().find(|m| m[0] == "endstop_impacts_per_hour").unwrap()[1].as_f64().unwrap();
    assert!(impacts > 0.0, "the ±1 mm baseline hits its stops");
    let notes = j["notes"].as_array().unwrap().iter().map(|n| n.as_str().unwrap().to_string()).collect::<Vec<_>>().join("\n");
    assert!(notes.contains(&format!("{n} of {of} candidates left the linear range")), "{notes}");
    assert!(notes.contains("The baseline leaves the linear range in scenario 'paper'"), "{notes}");
    let t = wbv(&["optimize", p.to_str().unwrap(), "--quiet"]);
    assert!(String::from_utf8_lossy(&t.stdout).contains(&format!("({n} simulated with end-stops and lift-off)")));
}
