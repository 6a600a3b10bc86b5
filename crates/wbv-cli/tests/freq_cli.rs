//! `wbv modes` and `wbv frf` end to end: JSON fields, output folders, and one test per refused
//! input (exit code 1 with a message naming the thing; clap usage errors exit 2).

mod support;
use approx::assert_abs_diff_eq;
use support::{json, refused, stderr, stdout, wbv_in as wbv};

const FREE: &str = "[[body]]\nname = \"floating\"\nmass = 10.0\n[[body]]\nname = \"mass\"\nmass = 10.0\n[[contact]]\nname = \"ground\"\n[[link]]\nupper = \"mass\"\nlower = \"ground\"\nk = 4000.0\n";

#[test]
fn modes_json_has_the_documented_fields() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["modes", "saravanan-half-car", "--json"], d.path()));
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    for m in modes {
        assert!(m["frequency_hz"].as_f64().unwrap() > 0.0);
        let z = m["damping_ratio"].as_f64().unwrap();
        assert!(z > 0.0 && z < 1.0);
        let shape = m["shape"].as_object().unwrap();
        assert_eq!(shape.len(), 8);
        assert!(shape.values().any(|a| (a.as_f64().unwrap() - 1.0).abs() < 1e-12));
    }
    assert_eq!(v["undamped_hz"].as_array().unwrap().len(), 8);
    assert_eq!(2 * modes.len() + v["overdamped"].as_array().unwrap().len(), 16);
}

#[test]
fn modes_table_has_units() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["modes", "saravanan-half-car"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = String::from_utf8_lossy(&o.stdout);
    for s in ["natural freq. (Hz)", "damping ratio", "Mode shapes", "head (m)", "Overdamped", "time constant (s)"] {
        assert!(t.contains(s), "missing {s:?} in\n{t}");
    }
}

#[test]
fn frf_json_and_folder() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["frf", "saravanan-half-car", "--to", "seat,seat-body", "--points", "50", "--out", "out", "--json"], d.path());
    let v = json(&o);
    assert_eq!(v["frequencies_hz"].as_array().unwrap().len(), 50);
    let outs = v["outputs"].as_array().unwrap();
    assert_eq!(outs.len(), 3, "seat, seat-body deflection and force");
    // Transmissibility → 1 at low frequency.
    assert_abs_diff_eq!(outs[0]["magnitude"][0].as_f64().unwrap(), 1.0, epsilon = 0.02);
    assert_eq!(v["contact_delays_s"][1][1].as_f64().unwrap(), 1.91 / 2.0);
    let dir = d.path().join("out");
    let csv = std::fs::read_to_string(dir.join("frf.csv")).unwrap();
    assert!(csv.starts_with("frequency [Hz],seat magnitude [1],seat phase [deg]"), "{}", &csv[..100]);
    assert_eq!(csv.lines().count(), 51);
    for f in ["frf_magnitude_ratio.svg", "frf_phase_ratio.svg", "frf_magnitude_m__m_s.svg", "frf_magnitude_N__m_s.svg"] {
        assert!(dir.join(f).exists(), "{f}: {:?}", std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect::<Vec<_>>());
    }
}

#[test]
fn frf_seat_to_head_of_the_wan_schimmels_occupant() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["frf", "saravanan-half-car", "--seat-to-head", "--set", "viscera.mass=5.5", "--fmin", "1", "--fmax", "10", "--points", "2000", "--json"], d.path());
    let v = json(&o);
    let s = &v["outputs"][0];
    assert_eq!(s["name"], "seat-to-head");
    let pk = s["peak_magnitude"].as_f64().unwrap();
    let f = s["peak_frequency_hz"].as_f64().unwrap();
    assert!((pk - 1.37).abs() < 0.03 && (f - 4.0).abs() < 0.25, "{pk} at {f} Hz");
    assert_eq!(v["outputs"][1]["name"], "ISO 5982 mean");
    assert_eq!(v["outputs"][2]["unit"], "kg");
}

#[test]
fn frf_from_one_contact_human_table() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["frf", "saravanan-half-car", "--from", "front", "--to", "body", "--quantity", "displacement"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.contains("peak magnitude") && t.contains("frequency (Hz)") && t.contains("Only contact 'front' moves"), "{t}");
}

#[test]
fn unknown_dof_lists_the_dofs_and_links() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "nose"], d.path()), 1, &["unknown DOF or link 'nose'", "head", "seat-body"]);
}

#[test]
fn unknown_contact_lists_the_contacts() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--from", "middle", "--to", "seat"], d.path()), 1, &["unknown contact 'middle'", "front, rear", "all"]);
}

#[test]
fn frequency_range_must_be_ordered_and_positive() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--fmin", "10", "--fmax", "5"], d.path()), 1, &["--fmax", "above --fmin"]);
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--fmin", "10", "--fmax", "10"], d.path()), 1, &["--fmax"]);
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--fmin", "0"], d.path()), 1, &["--fmin must be positive"]);
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--fmin", "-1"], d.path()), 1, &["--fmin must be positive"]);
}

#[test]
fn too_few_points() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--points", "1"], d.path()), 1, &["--points must be at least 2"]);
}

#[test]
fn bad_speed_for_delays() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--speed", "0"], d.path()), 1, &["--speed must be positive"]);
}

#[test]
fn nothing_to_compute() {
    let d = tempfile::tempdir().unwrap();
    // A usage error: the argument parser names the choices.
    refused(&wbv(&["frf", "saravanan-half-car"], d.path()), 2, &["--to", "--seat-to-head"]);
}

#[test]
fn rigid_body_mode_is_refused_by_modes_and_frf() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("free.toml");
    std::fs::write(&p, FREE).unwrap();
    let f = p.display().to_string();
    refused(&wbv(&["modes", &f], d.path()), 1, &["'floating'", "stiffness matrix is singular"]);
    refused(&wbv(&["frf", &f, "--to", "mass"], d.path()), 1, &["'floating'", "stiffness matrix is singular"]);
}

#[test]
fn seat_to_head_without_a_head_takes_the_top_body_and_says_so() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("one.toml");
    std::fs::write(&p, "[model]\nseat = \"mass\"\n[[body]]\nname = \"mass\"\nmass = 10.0\n[[body]]\nname = \"rider\"\nmass = 60.0\n[[contact]]\nname = \"ground\"\n[[link]]\nupper = \"mass\"\nlower = \"ground\"\nk = 4000.0\n[[link]]\nupper = \"rider\"\nlower = \"mass\"\nk = 40000.0\nc = 900.0\n").unwrap();
    let out = stdout(&wbv(&["frf", &p.display().to_string(), "--seat-to-head"], d.path()));
    assert!(out.contains("'rider' acceleration over seat acceleration"), "{out}");
}

#[test]
fn usage_errors_exit_2() {
    let d = tempfile::tempdir().unwrap();
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--quantity", "velocity"], d.path()), 2, &["velocity"]);
    refused(&wbv(&["frf", "saravanan-half-car", "--to", "seat", "--points", "many"], d.path()), 2, &["many"]);
    refused(&wbv(&["modes"], d.path()), 2, &["MODEL"]);
}

#[test]
fn random_response_by_integral_and_lyapunov_agree_without_delay() {
    // One contact: no wheelbase delay, so both routes model the same rational road exactly.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wbv"))
        .args(["random", "quarter-car", "--class", "C", "--speed", "5", "--method", "both", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let outs = v["outputs"].as_array().unwrap();
    assert!(!outs.is_empty());
    for r in outs {
        let (a, b) = (r["rms"].as_f64().unwrap(), r["rms_lyapunov"].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-4 * a.abs().max(1e-12), "{} {}: integral {a} vs Lyapunov {b}", r["name"], r["quantity"]);
    }
    assert!(v["method"].as_str().unwrap().contains("Lyapunov"));
}

#[test]
fn random_response_bad_input() {
    let run = |args: &[&str]| std::process::Command::new(env!("CARGO_BIN_EXE_wbv")).args(args).output().unwrap();
    let o = run(&["random", "saravanan-half-car", "--class", "Z"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains('Z'));
    let o = run(&["random", "saravanan-half-car", "--class", "C", "--speed", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--speed must be positive"));
    // No road at all is a usage error.
    let o = run(&["random", "saravanan-half-car"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--class"));
}
