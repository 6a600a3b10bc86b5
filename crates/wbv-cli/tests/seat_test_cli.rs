//! `wbv seat-test` (issue 16): the seat test on a model (both persons, both methods, the
//! damping test, the report), the measured-pair path on records of known ratio, and every bad
//! input refused with a clear message, a non-zero exit and no panic.

mod support;

use approx::assert_relative_eq;
use std::f64::consts::PI;
use std::path::Path;
use support::{fails_with, json, refused, stdout, wbv};

/// A linear seat part (the paper's seat without end-stops).
const LINEAR_SEAT: &str = "[model]\nname = \"lin-seat\"\nseat = \"seat\"\n[[body]]\nname = \"seat\"\nmass = 4.537\n[[contact]]\nname = \"body\"\n[[link]]\nupper = \"seat\"\nlower = \"body\"\nk = 2943.0\nc = 184.8\n";

fn write_seat(dir: &Path) -> String {
    let p = dir.join("lin-seat.toml");
    std::fs::write(&p, LINEAR_SEAT).unwrap();
    p.display().to_string()
}

/// A CSV record `t,z` at `fs` Hz.
fn write_csv(path: &Path, fs: f64, z: &[f64]) {
    let mut s = String::from("t,z\n");
    for (i, v) in z.iter().enumerate() {
        s.push_str(&format!("{},{}\n", i as f64 / fs, v));
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn saravanan_seat_ag2_both_persons_and_damping_test() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("st");
    let o = wbv(&["seat-test", "saravanan-seat", "--class", "AG2", "--runs", "3", "--duration", "30", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", support::stderr(&o));
    let text = stdout(&o);
    for needle in ["input class AG2", "ISO 5007", "light (55 kg)", "heavy (98 kg)", "rigid mass", "Damping test: 75 kg", "No pass or fail"] {
        assert!(text.contains(needle), "missing {needle:?}:\n{text}");
    }
    let sum: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["input"]["class"], "AG2");
    assert_eq!(sum["persons"].as_array().unwrap().len(), 2);
    for p in sum["persons"].as_array().unwrap() {
        let fd = p["frequency_domain"]["seat"].as_f64().unwrap();
        let td = p["time_runs"]["mean"].as_f64().unwrap();
        assert!(fd > 0.0 && fd < 1.0, "a suspension seat attenuates AG2: {fd}");
        assert_eq!(p["time_runs"]["runs"].as_array().unwrap().len(), 3);
        // The stops are not reached on AG2 by these persons: the runs are the linear seat's.
        assert_relative_eq!(td, fd, max_relative = 0.01);
    }
    // The heavier person lowers the seat's frequency and so its SEAT on AG2.
    assert!(sum["persons"][1]["frequency_domain"]["seat"].as_f64().unwrap() < sum["persons"][0]["frequency_domain"]["seat"].as_f64().unwrap());
    assert!(sum["damping"]["transmissibility"].as_f64().unwrap() > 1.0);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    roxmltree::Document::parse_with_options(&html, opts).expect("report is well-formed XML");
    for needle in ["SEAT values", "Input PSD and spectra", "target + 10 % of peak", "Transmissibility with each person", "Damping test", "<svg"] {
        assert!(html.contains(needle), "report lacks {needle:?}");
    }
}

#[test]
fn linear_seat_json_time_equals_frequency_and_damping_equals_frf() {
    let dir = tempfile::tempdir().unwrap();
    let seat = write_seat(dir.path());
    let v = json(&wbv(&["seat-test", &seat, "--class", "EM3", "--person", "heavy", "--json"]));
    let p = &v["persons"][0];
    assert_eq!(p["mass_kg"].as_f64().unwrap(), 98.0);
    let fd = p["frequency_domain"]["seat"].as_f64().unwrap();
    let t = &p["time_runs"];
    let allowed = 3.0 * t["standard_error"].as_f64().unwrap() + 5e-3 * fd;
    assert!((t["mean"].as_f64().unwrap() - fd).abs() <= allowed);
    assert_eq!(t["agree_within_5_percent"], true);
    let d = &v["damping"];
    assert_relative_eq!(d["transmissibility"].as_f64().unwrap(), d["frf_peak"].as_f64().unwrap(), max_relative = 1e-3);
    assert_eq!(d["nonlinear"], false);
}

#[test]
fn scaled_occupant_and_custom_mass() {
    let dir = tempfile::tempdir().unwrap();
    let seat = write_seat(dir.path());
    let v = json(&wbv(&["seat-test", &seat, "--class", "AG1", "--person", "53", "--occupant", "wan-schimmels-4dof", "--runs", "1", "--duration", "20", "--json"]));
    assert!(v["occupant"].as_str().unwrap().contains("wan-schimmels-4dof"));
    assert_eq!(v["persons"][0]["mass_kg"].as_f64().unwrap(), 53.0);
    let fd = v["persons"][0]["frequency_domain"]["seat"].as_f64().unwrap();
    let td = v["persons"][0]["time_runs"]["mean"].as_f64().unwrap();
    assert_relative_eq!(td, fd, max_relative = 0.01);
}

#[test]
fn measured_pair_of_known_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let fs = 400.0;
    let z: Vec<f64> = (0..(60.0 * fs) as usize).map(|i| (2.0 * PI * 3.0 * i as f64 / fs).sin() + 0.4 * (2.0 * PI * 7.5 * i as f64 / fs).cos()).collect();
    let seat: Vec<f64> = z.iter().map(|x| 0.42 * x).collect();
    let (p, s) = (dir.path().join("platform.csv"), dir.path().join("seat.csv"));
    write_csv(&p, fs, &z);
    write_csv(&s, fs, &seat);
    let v = json(&wbv(&["seat-test", "--measured", p.to_str().unwrap(), "--seat", s.to_str().unwrap(), "--json"]));
    assert_relative_eq!(v["seat"].as_f64().unwrap(), 0.42, max_relative = 1e-6);
    assert_relative_eq!(v["rate_hz"].as_f64().unwrap(), fs, max_relative = 1e-9);
    let o = wbv(&["seat-test", "--measured", p.to_str().unwrap(), "--seat", s.to_str().unwrap()]);
    assert!(stdout(&o).contains("SEAT = 0.420"), "{}", stdout(&o));
    // Different rates, different lengths.
    let s2 = dir.path().join("seat200.csv");
    write_csv(&s2, 200.0, &seat[..12000]);
    fails_with(&wbv(&["seat-test", "--measured", p.to_str().unwrap(), "--seat", s2.to_str().unwrap()]), &["400 Hz", "200 Hz", "same rate"]);
    let s3 = dir.path().join("short.csv");
    write_csv(&s3, fs, &seat[..20000]);
    fails_with(&wbv(&["seat-test", "--measured", p.to_str().unwrap(), "--seat", s3.to_str().unwrap()]), &["24000 samples", "20000", "same length"]);
}

#[test]
fn bad_inputs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let seat = write_seat(dir.path());
    // Unknown class: the list.
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG4"]), &["unknown seat-test input class 'AG4'", "EM1", "AG3", "IT4"]);
    // A seat part without a base contact, and a whole vehicle.
    let none = dir.path().join("floating.toml");
    std::fs::write(&none, "[model]\nname = \"floating\"\nseat = \"seat\"\n[[body]]\nname = \"seat\"\nmass = 5.0\n").unwrap();
    // (The model's own validation refuses it first: nothing holds the seat up.)
    fails_with(&wbv(&["seat-test", none.to_str().unwrap(), "--class", "AG1"]), &["floating.toml", "road contact"]);
    fails_with(&wbv(&["seat-test", "saravanan-half-car", "--class", "AG1"]), &["exactly one base contact", "it has 2"]);
    // Person mass outside the standard's ranges.
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG1", "--person", "75"]), &["52–55 kg", "98–103 kg", "got 75 kg"]);
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG1", "--person", "giant"]), &["light, heavy or a mass"]);
    // A sweep with no resonance in range.
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG1", "--runs", "1", "--duration", "10", "--sweep", "3,8"]), &["finds no resonance", "lower end"]);
    // Usage errors: no class, no seat.
    refused(&wbv(&["seat-test", &seat]), 2, &["--class"]);
    refused(&wbv(&["seat-test", "--class", "AG1"]), 2, &[]);
    refused(&wbv(&["seat-test", "--measured", "p.csv"]), 2, &["--seat"]);
    // Out-of-range options.
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG1", "--runs", "0"]), &["number of runs"]);
    fails_with(&wbv(&["seat-test", &seat, "--class", "AG1", "--duration", "2"]), &["duration must be between"]);
}

#[test]
fn help_has_an_example() {
    let o = wbv(&["seat-test", "--help"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("wbv seat-test saravanan-seat --class AG2"));
}
