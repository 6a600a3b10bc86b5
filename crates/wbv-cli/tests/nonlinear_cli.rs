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
