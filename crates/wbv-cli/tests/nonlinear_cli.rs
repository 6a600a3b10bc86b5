//! `wbv statics`, `wbv simulate --nonlinear` and the linear-validity findings end to end: JSON
//! fields against hand calculations, and one test per refused input (exit code 1 with a message
//! naming the thing; clap usage errors exit 2).

mod support;
use support::{json, refused, stderr, stdout, wbv_in as wbv};

/// The masses of a model file as `wbv presets show` prints it, kg: every `mass = …` line.
fn masses(toml: &str) -> Vec<f64> {
    toml.lines().filter_map(|l| l.trim().strip_prefix("mass = ")).map(|v| v.trim().parse().expect("a mass")).collect()
}

fn link<'a>(v: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    v["links"].as_array().unwrap().iter().find(|l| l["name"] == name).unwrap_or_else(|| panic!("no link {name}"))
}

#[test]
fn statics_of_the_half_car_carries_its_weight_on_its_tyres() {
    let d = tempfile::tempdir().unwrap();
    let shown = wbv(&["presets", "show", "saravanan-half-car"], d.path());
    let m = masses(&stdout(&shown));
    assert_eq!(m.len(), 8, "eight bodies");
    let g = 9.80665;
    let weight: f64 = m.iter().sum::<f64>() * g;
    let v = json(&wbv(&["statics", "saravanan-half-car", "--json"], d.path()));
    assert_eq!(v["g"].as_f64().unwrap(), g);
    // The tyres carry the whole weight: sum of static loads (compression, −force) = Σm·g.
    let tyres: Vec<&serde_json::Value> = v["links"].as_array().unwrap().iter().filter(|l| l["tyre"] == true).collect();
    assert_eq!(tyres.len(), 2);
    assert!(tyres.iter().all(|t| t["unilateral"] == true));
    let load: f64 = tyres.iter().map(|t| -t["force_n"].as_f64().unwrap()).sum();
    assert!((load - weight).abs() <= 1e-9 * weight, "tyre loads {load} N, weight {weight} N");
    // The seat spring carries the occupant and the seat (the five upper bodies, in file order).
    let above_seat: f64 = m[..5].iter().sum::<f64>() * g;
    let seat = -link(&v, "seat-body")["force_n"].as_f64().unwrap();
    assert!((seat - above_seat).abs() <= 1e-9 * above_seat, "seat load {seat} N, occupant and seat {above_seat} N");
    // Each tyre carries its suspension's load plus its own wheel: m_f = 87.15 kg, m_r = 140.4 kg.
    for (tyre, susp, wheel) in [("front_tyre", "body-front_wheel", m[6]), ("rear_tyre", "body-rear_wheel", m[7])] {
        let t = -link(&v, tyre)["force_n"].as_f64().unwrap();
        let s = -link(&v, susp)["force_n"].as_f64().unwrap();
        assert!((t - s - wheel * g).abs() <= 1e-9 * t, "{tyre}: {t} N = {s} N + {} N", wheel * g);
    }
    // Deflection = force / k: the front tyre, k_f = 101115 N/m.
    let ft = link(&v, "front_tyre");
    assert!((ft["deflection_m"].as_f64().unwrap() * 101115.0 - ft["force_n"].as_f64().unwrap()).abs() <= 1e-9 * 14000.0);
    // The seat's stops are ±50 mm from the equilibrium (the preset's assumption).
    let stops = link(&v, "seat-body")["stops_from_equilibrium"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>();
    assert_eq!(stops, vec![0.05, 0.05]);
    // Sag: every body settles (z up), the head most.
    for b in v["bodies"].as_array().unwrap() {
        assert!(b["sag_m"].as_f64().unwrap() > 0.0, "{b}");
        assert_eq!(b["sag_m"].as_f64().unwrap(), -b["heave_m"].as_f64().unwrap());
    }
    assert!(v["warnings"].is_array());
}

#[test]
fn statics_tables_say_their_units_and_a_unit_error_in_k_warns() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["statics", "saravanan-half-car"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    for s in ["sag (mm)", "force (N)", "deflection (mm)", "tyre, unilateral", "+50.0 / −50.0"] {
        assert!(t.contains(s), "missing {s:?} in\n{t}");
    }
    // A seat spring typed in kN/m: 4 N/m under 64.9 kg sags 159 m.
    let v = json(&wbv(&["statics", "saravanan-half-car", "--set", "seat-body.k=4", "--json"], d.path()));
    let w: Vec<&str> = v["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(w.iter().any(|w| w.contains("'seat-body'") && w.contains("unit (N/m)")), "{w:?}");
    let d_seat = link(&v, "seat-body")["deflection_m"].as_f64().unwrap();
    let expect = -64.857 * 9.80665 / 4.0;
    assert!((d_seat - expect).abs() <= 1e-9 * expect.abs(), "{d_seat} m against {expect} m");
}

#[test]
fn statics_refuses_bad_gravity_and_usage() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["statics", "saravanan-half-car", "--gravity", "0"], d.path()), 1, &["--gravity must be positive"]);
    refused(&wbv(&["statics", "saravanan-half-car", "--gravity", "-9.81"], d.path()), 1, &["--gravity must be positive"]);
    refused(&wbv(&["statics"], d.path()), 2, &["MODEL"]);
    refused(&wbv(&["statics", "no-such-model"], d.path()), 1, &["no-such-model"]);
}

/// A seat (80 kg) on a cab (500 kg) on one unilateral tyre: the seat link has ±50 mm stops.
const SEAT_ON_TYRE: &str = r#"[model]
name = "seat-on-tyre"
seat = "seat"

[[body]]
name = "seat"
mass = 80.0

[[body]]
name = "cab"
mass = 500.0

[[contact]]
name = "ground"

[[link]]
upper = "seat"
lower = "cab"
k = 20000.0
c = 800.0
stops = { extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0 }

[[link]]
name = "tyre"
upper = "cab"
lower = "ground"
contact = "unilateral"
k = 400000.0
c = 0.0
"#;

fn model_file(dir: &std::path::Path, name: &str, text: &str) -> String {
    std::fs::write(dir.join(name), text).unwrap();
    name.to_string()
}

fn model_findings(v: &serde_json::Value) -> Vec<String> {
    v["iso2631"]["findings"].as_array().unwrap().iter().filter(|f| f["kind"] == "model").map(|f| f["message"].as_str().unwrap().to_string()).collect()
}

/// The issue's case, shortened to 30 s at 10 m/s for the dev profile: the nonlinear run flies
/// and hits its stops, its counts agree with their own definitions, ISO 2631-5 is given, and
/// the linear run of the same case says its answer does not hold.
#[test]
fn nonlinear_run_reports_flights_impacts_and_the_shock_dose() {
    let d = tempfile::tempdir().unwrap();
    let case = ["simulate", "saravanan-half-car", "--road", "iso8608:E", "--speed", "10", "--duration", "30", "--json"];
    let v = json(&wbv(&[&case[..], &["--nonlinear"]].concat(), d.path()));
    assert_eq!(v["stepper"], "piecewise-linear");
    assert!(v.get("linear_validity").is_none());
    let n = &v["nonlinear"];
    let duration = n["duration_s"].as_f64().unwrap();
    assert!((duration - 30.0).abs() <= 1e-3 + 1e-9, "{duration}");
    let tyres = n["tyres"].as_array().unwrap();
    assert_eq!(tyres.len(), 2);
    let mut flights = 0;
    for t in tyres {
        let (air, frac, longest) = (t["time_in_air_s"].as_f64().unwrap(), t["fraction_in_air"].as_f64().unwrap(), t["longest_flight_s"].as_f64().unwrap());
        assert!((frac - air / duration).abs() <= 1e-12, "{t}");
        assert!(longest <= air + 1e-12 && (t["flights"].as_u64().unwrap() == 0) == (air == 0.0), "{t}");
        flights += t["flights"].as_u64().unwrap();
    }
    assert!(flights > 0, "a tyre flies at 10 m/s on class E: {n}");
    let stops = n["stops"].as_array().unwrap();
    assert_eq!(stops.len(), 2, "seat-body has an extension and a compression stop");
    let mut impacts = 0;
    for s in stops {
        assert_eq!(s["link"], "seat-body");
        assert_eq!(s["travel_m"].as_f64().unwrap(), 0.05);
        let k = s["impacts"].as_u64().unwrap();
        assert!((s["impacts_per_hour"].as_f64().unwrap() - k as f64 * 3600.0 / duration).abs() <= 1e-9 * (1.0 + k as f64 * 120.0), "{s}");
        if k > 0 {
            // A 2e5 N/m bumper pushes back with more than the seat spring's force at the stop.
            assert!(s["peak_force_n"].as_f64().unwrap() > 0.0 && s["max_impact_speed_mps"].as_f64().unwrap() > 0.0, "{s}");
            assert!(s["peak_seat_acceleration"].as_f64().unwrap() > 0.0, "{s}");
        }
        impacts += k;
    }
    assert!(impacts > 0, "the seat hits its stops: {n}");
    assert!(n["switches"].as_u64().unwrap() >= 2 * (flights + impacts) - 2);
    // The ISO 2631-5 dose is always computed for a nonlinear run.
    let dz = v["iso2631"]["iso2631_5"]["dz"].as_f64().unwrap_or_else(|| panic!("ISO 2631-5 D_z: {}", v["iso2631"]));
    assert!(dz > 0.0 && v["iso2631"]["iso2631_5"]["peaks"].as_u64().unwrap() > 0);

    // The linear run of the same case: its validity in JSON and its findings before the verdict.
    let lin = json(&wbv(&case, d.path()));
    assert!(lin.get("nonlinear").is_none());
    let lv = &lin["linear_validity"];
    assert_eq!(lv["basis"], "time_run");
    let min_loads: Vec<f64> = lv["tyres"].as_array().unwrap().iter().map(|t| t["min_load_n"].as_f64().unwrap()).collect();
    assert!(min_loads.iter().any(|&l| l < 0.0), "a tyre would pull: {min_loads:?}");
    let f = model_findings(&lin);
    assert!(f.iter().any(|m| m.contains("would lift off") && m.contains("simulate with --nonlinear")), "{f:?}");
    assert!(f.iter().any(|m| m.contains("'seat-body'") && m.contains("stop")), "{f:?}");
}

#[test]
fn linear_terminal_says_its_validity_before_the_verdict_and_nonlinear_shows_its_tables() {
    let d = tempfile::tempdir().unwrap();
    let f = model_file(d.path(), "m.toml", SEAT_ON_TYRE);
    let o = wbv(&["simulate", &f, "--duration", "10"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    let lift = t.find("would lift off").unwrap_or_else(|| panic!("no lift-off warning in\n{t}"));
    let verdict = t.find("Verdict:").expect("a verdict");
    assert!(lift < verdict, "the finding comes before the verdict:\n{t}");
    let o = wbv(&["simulate", &f, "--duration", "10", "--nonlinear"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    for s in ["Nonlinear run", "time in the air (s)", "longest flight (s)", "impacts", "per hour", "peak force (N)", "ISO 2631-5"] {
        assert!(t.contains(s), "missing {s:?} in\n{t}");
    }
    assert!(!t.contains("would lift off"), "a nonlinear run does not say its linear answer fails:\n{t}");
}

/// Within its linear range (a gentle sine: no flight, no stop) the nonlinear run is the linear
/// one: same seat a_w to rounding.
#[test]
fn nonlinear_within_its_linear_range_equals_the_linear_run() {
    let d = tempfile::tempdir().unwrap();
    let f = model_file(d.path(), "m.toml", SEAT_ON_TYRE);
    let case = ["simulate", f.as_str(), "--amplitude", "0.002", "--duration", "10", "--json"];
    let lin = json(&wbv(&case, d.path()));
    assert!(model_findings(&lin).is_empty(), "{:?}", model_findings(&lin));
    let nl = json(&wbv(&[&case[..], &["--nonlinear"]].concat(), d.path()));
    assert_eq!(nl["nonlinear"]["switches"].as_u64(), Some(0));
    // ISO 2631-5 is asked for always in a nonlinear run, even with a crest factor of a sine.
    assert!(nl["iso2631"]["iso2631_5"]["dz"].as_f64().unwrap() > 0.0, "{}", nl["iso2631"]);
    let aw = |v: &serde_json::Value| v["iso2631"]["axes"][0]["aw"].as_f64().unwrap();
    assert!((aw(&nl) - aw(&lin)).abs() <= 1e-10 * aw(&lin), "{} against {}", aw(&nl), aw(&lin));
    for (a, b) in lin["dofs"].as_array().unwrap().iter().zip(nl["dofs"].as_array().unwrap()) {
        let (x, y) = (a["rms_acceleration"].as_f64().unwrap(), b["rms_acceleration"].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-10 * x, "{}: {x} against {y}", a["name"]);
    }
}

#[test]
fn nonlinear_report_has_its_section() {
    let d = tempfile::tempdir().unwrap();
    let f = model_file(d.path(), "m.toml", SEAT_ON_TYRE);
    let o = wbv(&["simulate", &f, "--duration", "10", "--nonlinear", "--out", "res"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(d.path().join("res/report.html")).unwrap();
    for s in ["Tyres in the air and end-stop impacts", "longest flight (s)", "peak force (N)", "ISO 2631-5"] {
        assert!(html.contains(s), "report lacks {s:?}");
    }
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("res/summary.json")).unwrap()).unwrap();
    assert!(summary["nonlinear"]["tyres"].is_array());
}

/// The issue's bad inputs: each refused with a message naming the thing, exit code 1, no panic.
#[test]
fn bad_nonlinear_input_is_refused_clearly() {
    let d = tempfile::tempdir().unwrap();
    let bad = |name: &str, from: &str, to: &str| {
        assert!(SEAT_ON_TYRE.contains(from), "{from}");
        model_file(d.path(), name, &SEAT_ON_TYRE.replacen(from, to, 1))
    };
    let zero = bad("zero.toml", "extension = 0.05", "extension = 0.0");
    let negative = bad("negative.toml", "compression = 0.05", "compression = -0.02");
    let unilateral = bad("unilateral.toml", "c = 800.0\n", "c = 800.0\ncontact = \"unilateral\"\n");
    // 80 kg on 10 kN/m deflects 78.5 mm: past a compression travel of 50 mm from the unloaded length.
    let on_stop = bad(
        "on-stop.toml",
        "k = 20000.0\nc = 800.0\nstops = { extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0 }",
        "k = 10000.0\nc = 800.0\nstops = { extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0, from = \"unloaded\" }",
    );
    let free = bad("free.toml", "k = 20000.0", "k = 0.0");
    let pitch = bad("pitch.toml", "mass = 500.0", "mass = 500.0\npitch_inertia = 300.0");
    for verb in [&["statics"][..], &["simulate", "--duration", "5"], &["simulate", "--duration", "5", "--nonlinear"]] {
        let run = |f: &str| wbv(&[verb, &[f]].concat(), d.path());
        refused(&run(&zero), 1, &["zero.toml", "line 17", "stops.extension must be a positive free travel", "got 0 m"]);
        refused(&run(&negative), 1, &["negative.toml", "stops.compression must be a positive free travel", "-0.02 m"]);
        refused(&run(&unilateral), 1, &["unilateral.toml", "contact = \"unilateral\" is for a link standing on a road contact", "'cab' is a body"]);
        refused(&run(&free), 1, &["free.toml", "body 'seat' has no path through springs", "no static equilibrium"]);
        refused(&run(&pitch), 1, &["DOF 'cab_pitch' has no elastic path to the road"]);
    }
    for verb in [&["statics"][..], &["simulate", "--duration", "5", "--nonlinear"]] {
        refused(&wbv(&[verb, &[on_stop.as_str()]].concat(), d.path()), 1, &["link 'seat-cab'", "deflects -0.0785 m", "already on its compression stop", "stops.from"]);
    }
    // A linear run can still be made, and says why it cannot judge itself.
    let v = json(&wbv(&["simulate", &on_stop, "--duration", "5", "--json"], d.path()));
    assert!(model_findings(&v).iter().any(|m| m.contains("already on its compression stop")), "{:?}", model_findings(&v));
    refused(&wbv(&["simulate", "saravanan-half-car", "--steady", "--nonlinear"], d.path()), 2, &["--nonlinear", "--steady"]);
}

/// erfc by Numerical Recipes' Chebyshev fit (fractional error below 1.2e-7), independent of the
/// library's.
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.26551223
        + t * (1.00002368
            + t * (0.37409196 + t * (0.09678418 + t * (-0.18628806 + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// `wbv random` over class E at 10 m/s: the rear tyre's Gaussian P(total load < 0) follows from
/// its static load and the r.m.s. of its force (min_load = L₀ − 3σ), and is said as a finding.
#[test]
fn random_response_says_the_gaussian_lift_off_probability() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["random", "saravanan-half-car", "--class", "E", "--speed", "10", "--json"], d.path()));
    let lv = &v["linear_validity"];
    assert_eq!(lv["basis"], "random");
    for t in lv["tyres"].as_array().unwrap() {
        let l0 = t["static_load_n"].as_f64().unwrap();
        let sigma = (l0 - t["min_load_n"].as_f64().unwrap()) / 3.0;
        let p = 0.5 * erfc(l0 / (sigma * 2f64.sqrt()));
        let got = t["lift_off_fraction"].as_f64().unwrap();
        assert!((got - p).abs() <= 1e-6 * p.max(1e-12), "{}: {got} against Φ(−L₀/σ) = {p}", t["link"]);
    }
    let rear = lv["tyres"].as_array().unwrap().iter().find(|t| t["link"] == "rear_tyre").unwrap();
    assert!(rear["lift_off_fraction"].as_f64().unwrap() > 1e-3, "{rear}");
    let f = model_findings(&v);
    assert!(f.iter().any(|m| m.contains("'rear_tyre' would lift off") && m.contains("Gaussian")), "{f:?}");
    // A smooth road at walking pace: no tyre near lifting, no finding of it.
    let v = json(&wbv(&["random", "saravanan-half-car", "--class", "A", "--speed", "1", "--json"], d.path()));
    assert!(!model_findings(&v).iter().any(|m| m.contains("lift off")), "{:?}", model_findings(&v));
}

/// `simulate --steady`: a sinusoidal travel of amplitude δ̂ = √2·r.m.s. is beyond a stop at ±s
/// for arccos(s/δ̂)/π of each period on each side; the finding says so.
#[test]
fn steady_response_judges_its_stroke_from_the_amplitude() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["simulate", "saravanan-half-car", "--steady", "--frequency", "1.5", "--amplitude", "0.15", "--json"], d.path()));
    let lv = &v["linear_validity"];
    assert_eq!(lv["basis"], "steady");
    let rms = link(&v, "seat-body")["rms_deflection"].as_f64().unwrap();
    let amp = 2f64.sqrt() * rms;
    assert!(amp > 0.05, "this case passes the ±50 mm stroke: amplitude {amp} m");
    let t = &lv["travel"][0];
    assert_eq!(t["link"], "seat-body");
    assert!((t["max_extension_m"].as_f64().unwrap() - amp).abs() <= 1e-9 * amp);
    let expect = 2.0 * (0.05 / amp).acos() / std::f64::consts::PI;
    assert!((t["beyond_fraction"].as_f64().unwrap() - expect).abs() <= 1e-9, "{t} against {expect}");
    let f = model_findings(&v);
    assert!(f.iter().any(|m| m.contains("'seat-body'") && m.contains("of each period")), "{f:?}");
}
