//! `wbv assess` and `wbv exposure` end to end: closed-form sines, WAV, column mapping,
//! exposure arithmetic, output folders, and one test per refused input.

mod support;
use approx::{abs_diff_eq, assert_relative_eq, relative_eq};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use support::{json, refused, stderr, stdout, wbv};
use wbv_iso2631::Weighting;

const FS: f64 = 1000.0;
/// Amplitudes (m/s²) and frequencies (Hz) of the test sines.
const X: (f64, f64) = (0.2, 2.0);
const Y: (f64, f64) = (0.1, 8.0);
const Z: (f64, f64) = (1.0, 4.0);

fn sine(a: (f64, f64), t: f64) -> f64 {
    a.0 * (2.0 * PI * a.1 * t).sin()
}

/// Closed-form a_w of a sine: A·|W(f)|/√2.
fn aw(a: (f64, f64), w: Weighting) -> f64 {
    a.0 * w.analog_response(a.1).0 / 2f64.sqrt()
}

/// Writes `header` and `rows` rows of `row(k)` to `dir/name`.
fn write_csv(dir: &Path, name: &str, header: &str, rows: usize, row: impl Fn(usize) -> String) -> PathBuf {
    let mut s = String::with_capacity(rows * 40);
    s.push_str(header);
    s.push('\n');
    for k in 0..rows {
        s.push_str(&row(k));
        s.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

/// 1 kHz, three axes, `secs` s, time column t.
fn three_axis_csv(dir: &Path, secs: f64) -> PathBuf {
    let n = (secs * FS) as usize;
    write_csv(dir, "ride.csv", "t,x,y,z", n, |k| {
        let t = k as f64 / FS;
        let mut r = String::new();
        write!(r, "{t:.3},{:.6},{:.6},{:.6}", sine(X, t), sine(Y, t), sine(Z, t)).unwrap();
        r
    })
}

fn axis<'a>(v: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    v["axes"].as_array().unwrap().iter().find(|a| a["axis"] == name).unwrap_or_else(|| panic!("no axis {name}: {v}"))
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn three_axis_sine_matches_closed_forms() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 20.0);
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--json", "--hours", "8"]));
    assert_relative_eq!(f(&v["rate_hz"]), FS, max_relative = 1e-6);
    assert_relative_eq!(f(&v["duration_s"]), 20.0, max_relative = 1e-9);
    let (awx, awy, awz) = (aw(X, Weighting::Wd), aw(Y, Weighting::Wd), aw(Z, Weighting::Wk));
    for (name, want, w, k) in [("x", awx, "Wd", 1.4), ("y", awy, "Wd", 1.4), ("z", awz, "Wk", 1.0)] {
        let a = axis(&v, name);
        assert!(relative_eq!(f(&a["aw"]), want, max_relative = 0.01), "a_w {name}: got {}, want {}", f(&a["aw"]), want);
        assert_eq!(a["weighting"], w);
        assert_eq!(f(&a["k"]), k);
        // A steady sine: MTVV = a_w and peak = √2·a_w, but the filter starts at rest, so the
        // first second's transient may lift MTVV and the peak by a few %.
        let (mtvv, cf) = (f(&a["mtvv"]), f(&a["crest_factor"]));
        assert!(mtvv > 0.99 * want && mtvv < 1.08 * want, "MTVV {name}: {mtvv} vs a_w {want}");
        assert!(cf > 0.99 * 2f64.sqrt() && cf < 1.6 * 2f64.sqrt(), "crest factor {name}: {cf}");
        // VDV of a sine: A·|W|·(3T/8)^¼.
        let vdv_sine = want * 2f64.sqrt() * (3.0 / 8.0f64 * 20.0).powf(0.25);
        assert!(relative_eq!(f(&a["vdv"]), vdv_sine, max_relative = 0.02), "VDV {name}: got {}, want {}", f(&a["vdv"]), vdv_sine);
        assert!(a["peak"].is_number());
    }
    // MSDV only on the vertical axis (Wf path).
    assert!(f(&axis(&v, "z")["msdv"]) > 0.0);
    assert!(axis(&v, "x")["msdv"].is_null());
    let av = ((1.4 * awx).powi(2) + (1.4 * awy).powi(2) + awz.powi(2)).sqrt();
    assert_relative_eq!(f(&v["total_value"]), av, max_relative = 0.01);
    let e = &v["exposure"];
    assert_eq!(e["governing_axis"], "z");
    assert_relative_eq!(f(&e["a8"]), awz, max_relative = 0.01);
    let ex = e["axes"].as_array().unwrap().iter().find(|a| a["axis"] == "x").unwrap();
    assert_relative_eq!(f(&ex["a8"]), 1.4 * awx, max_relative = 0.01);
    assert_relative_eq!(f(&e["hours_to_action_a8"]), 8.0 * (0.5 / awz).powi(2), max_relative = 0.01);
    assert_relative_eq!(f(&e["hours_to_limit_a8"]), 8.0 * (1.15 / awz).powi(2), max_relative = 0.01);
    assert!(f(&e["vdv_day"]) > f(&axis(&v, "z")["vdv"]));
    assert_eq!(v["zones"]["sqrt"]["zone"], "inside");
    assert!(v["verdict"]["text"].as_str().unwrap().contains("action value"));
}

#[test]
fn hours_scale_a8_and_without_hours_no_day_is_assumed() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 5.0);
    let awz = aw(Z, Weighting::Wk);
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--json", "--hours", "2"]));
    assert_relative_eq!(f(&v["exposure"]["a8"]), awz * (2.0f64 / 8.0).sqrt(), max_relative = 0.01);
    assert_relative_eq!(f(&v["exposure"]["hours_per_day"]), 2.0, max_relative = 1e-12);
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--json"]));
    assert!(v["hours_per_day"].is_null() && v["exposure"]["a8"].is_null() && v["exposure"]["hours_per_day"].is_null());
    // 5 s: the weighting's start-up on a sine moves a_w by about 1 %, the hours by twice that
    assert_relative_eq!(f(&v["exposure"]["hours_to_action_a8"]), 8.0 * (0.5 / awz).powi(2), max_relative = 0.025);
    assert_eq!(v["verdict"]["state"], "per_day");
    assert!(v["verdict"]["text"].as_str().unwrap().starts_with("At this level the Directive's exposure action value is reached after"));
}

#[test]
fn human_report_has_table_exposure_and_verdict() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 3.0);
    let o = wbv(&["assess", p.to_str().unwrap(), "--hours", "8"]);
    let s = stdout(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    for frag in [
        "a_w",
        "MTVV",
        "m/s² (VDV m/s^1.75, MSDV m/s^1.5)",
        "Wk",
        "Wd",
        "A(8) =",
        "caution zone",
        "Verdict: At this level the Directive's exposure action value is reached after",
    ] {
        assert!(s.contains(frag), "lacks '{frag}':\n{s}");
    }
}

#[test]
fn columns_mapping_and_units_g() {
    let d = tempfile::tempdir().unwrap();
    let g = 9.80665;
    let p = write_csv(d.path(), "mapped.csv", "time,fwd,lat,vert", 10_000, |k| {
        let t = k as f64 / FS;
        format!("{t:.3},{:.8},{:.8},{:.8}", sine(X, t) / g, sine(Y, t) / g, sine(Z, t) / g)
    });
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--columns", "x=fwd,y=lat,z=vert", "--units", "g", "--json"]));
    assert_relative_eq!(f(&axis(&v, "z")["aw"]), aw(Z, Weighting::Wk), max_relative = 0.01);
    assert_eq!(axis(&v, "z")["source"], "vert");
    assert_relative_eq!(f(&axis(&v, "x")["aw"]), aw(X, Weighting::Wd), max_relative = 0.02);
}

#[test]
fn single_column_with_axis_and_rate() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "seat.csv", "accel", 10_000, |k| format!("{:.6}", sine(Z, k as f64 / FS)));
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--axis", "z", "--rate", "1000", "--json"]));
    assert_eq!(v["axes"].as_array().unwrap().len(), 1);
    assert_eq!(axis(&v, "z")["source"], "accel");
    assert_relative_eq!(f(&axis(&v, "z")["aw"]), aw(Z, Weighting::Wk), max_relative = 0.01);
    assert_relative_eq!(f(&v["duration_s"]), 10.0, max_relative = 1e-9);
}

#[test]
fn weighting_override() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "seat.csv", "t,z", 10_000, |k| {
        let t = k as f64 / FS;
        format!("{t:.3},{:.6}", sine(Z, t))
    });
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--weighting", "z=Wd", "--json"]));
    assert_eq!(axis(&v, "z")["weighting"], "Wd");
    assert_relative_eq!(f(&axis(&v, "z")["aw"]), aw(Z, Weighting::Wd), max_relative = 0.01);
}

#[test]
fn comfort_at_another_position() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 3.0);
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--position", "feet", "--json"]));
    assert_eq!(v["purpose"], "comfort");
    assert_eq!(f(&axis(&v, "z")["k"]), 0.4);
    assert!(v["zones"].is_null());
    assert!(v["comfort"]["labels"].is_array());
}

#[test]
fn wav_with_scale() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("seat.wav");
    let spec = hound::WavSpec { channels: 1, sample_rate: 1000, bits_per_sample: 16, sample_format: hound::SampleFormat::Int };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    // Half of full scale; --scale 2 m/s² per full-scale unit gives 1 m/s².
    for k in 0..5000 {
        let t = k as f64 / 1000.0;
        w.write_sample((0.5 * 32768.0 * (2.0 * PI * 4.0 * t).sin()).round() as i16).unwrap();
    }
    w.finalize().unwrap();
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--axis", "z", "--scale", "2", "--json"]));
    assert_relative_eq!(f(&v["rate_hz"]), 1000.0, max_relative = 1e-12);
    assert_relative_eq!(f(&axis(&v, "z")["aw"]), aw(Z, Weighting::Wk), max_relative = 0.01);
    assert_eq!(axis(&v, "z")["source"], "channel 1");
}

#[test]
fn out_writes_summary_and_metrics_and_leaves_no_temp_folder() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 3.0);
    let out = d.path().join("report");
    let o = wbv(&["assess", p.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"]);
    let v = json(&o);
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["total_value"], v["total_value"]);
    let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(csv.lines().next().unwrap().starts_with("axis,"));
    let leftovers: Vec<_> = std::fs::read_dir(d.path()).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().starts_with(".wbv-tmp")).collect();
    assert!(leftovers.is_empty());
    // A failing run leaves neither the folder nor a temporary one.
    let bad = write_csv(d.path(), "short.csv", "t,z", 100, |k| format!("{:.3},0.1", k as f64 / FS));
    let out2 = d.path().join("report2");
    let o = wbv(&["assess", bad.to_str().unwrap(), "--out", out2.to_str().unwrap()]);
    refused(&o, 1, &["MTVV"]);
    assert!(!out2.exists());
    let leftovers: Vec<_> = std::fs::read_dir(d.path()).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().starts_with(".wbv-tmp")).collect();
    assert!(leftovers.is_empty());
}

// ---- wbv exposure ----

#[test]
fn exposure_two_operations() {
    let v = json(&wbv(&["exposure", "--op", "0.8:3h", "--op", "0.4:2.5h", "--json"]));
    let a8 = ((0.8f64.powi(2) * 3.0 + 0.4f64.powi(2) * 2.5) / 8.0).sqrt();
    assert_relative_eq!(f(&v["a8"]), a8, max_relative = 1e-9);
    assert_relative_eq!(f(&v["operations"][0]["partial_a8"]), 0.8 * (3.0f64 / 8.0).sqrt(), max_relative = 1e-9);
    assert_relative_eq!(f(&v["operations"][1]["partial_a8"]), 0.4 * (2.5f64 / 8.0).sqrt(), max_relative = 1e-9);
    assert_eq!(v["exceeds_action_value"], true);
    assert_eq!(v["exceeds_limit_value"], false);
    let eq = (a8 * a8 * 8.0 / 5.5).sqrt();
    assert_relative_eq!(f(&v["equivalent_aw"]), eq, max_relative = 1e-9);
    assert_relative_eq!(f(&v["hours_to_action_value"]), 8.0 * (0.5 / eq).powi(2), max_relative = 1e-9);
    assert_relative_eq!(f(&v["hours_to_limit_value"]), 8.0 * (1.15 / eq).powi(2), max_relative = 1e-9);
    // The same day written in minutes, seconds and a compound duration.
    let w = json(&wbv(&["exposure", "--op", "0.8:180min", "--op", "0.4:2h30min", "--json"]));
    assert_relative_eq!(f(&w["a8"]), a8, max_relative = 1e-12);
    let w = json(&wbv(&["exposure", "--op", "0.8:10800s", "--op", "0.4:9000s", "--json"]));
    assert_relative_eq!(f(&w["a8"]), a8, max_relative = 1e-12);
    let o = wbv(&["exposure", "--op", "0.8:3h", "--op", "0.4:2.5h"]);
    assert!(stdout(&o).contains("A(8) = 0.539 m/s²"), "{}", stdout(&o));
}

#[test]
fn exposure_vdv_route() {
    let v = json(&wbv(&["exposure", "--vdv", "12:30min:4h", "--vdv", "6:1h:2h", "--json"]));
    let want = (12f64.powi(4) * 8.0 + 6f64.powi(4) * 2.0).powf(0.25);
    assert_relative_eq!(f(&v["vdv"]["vdv_day"]), want, max_relative = 1e-9);
    assert!(v["a8"].is_null());
    assert_eq!(v["vdv"]["exceeds_action_value"], true);
}

/// A malformed operation is a usage error (exit 2), its message naming what is wrong.
#[test]
fn exposure_bad_op_syntax() {
    refused(&wbv(&["exposure", "--op", "0.8-3h"]), 2, &["0.8-3h", "AW:DURATION"]);
    refused(&wbv(&["exposure", "--op", "0.8:3"]), 2, &["no unit"]);
    refused(&wbv(&["exposure", "--op", "abc:3h"]), 2, &["'abc' is not a number"]);
    refused(&wbv(&["exposure", "--op", "0.8:3days"]), 2, &["unknown unit 'days'"]);
    refused(&wbv(&["exposure", "--vdv", "12:30min"]), 2, &["VDV:MEASURED:EXPOSURE"]);
}

#[test]
fn exposure_negative_duration() {
    refused(&wbv(&["exposure", "--op", "0.5:-2h"]), 2, &["-2h", "negative"]);
    refused(&wbv(&["exposure", "--op", "-0.5:2h"]), 2, &["-0.5", "negative"]);
}

#[test]
fn exposure_usage_errors() {
    refused(&wbv(&["exposure"]), 2, &["--op"]);
    refused(&wbv(&["exposure", "--op", "0.5:1h", "--bogus"]), 2, &["--bogus"]);
}

// ---- refused records ----

#[test]
fn usage_errors_are_exit_2() {
    refused(&wbv(&["assess"]), 2, &["FILE"]);
    refused(&wbv(&["assess", "x.csv", "--frobnicate"]), 2, &["--frobnicate"]);
}

#[test]
fn missing_file() {
    refused(&wbv(&["assess", "/nonexistent/ride.csv"]), 1, &["/nonexistent/ride.csv"]);
}

#[test]
fn empty_file() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("empty.csv");
    std::fs::write(&p, "").unwrap();
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["empty.csv", "empty"]);
    let p = d.path().join("header_only.csv");
    std::fs::write(&p, "t,x,y,z\n").unwrap();
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["header_only.csv", "empty"]);
}

#[test]
fn no_header_row() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "bare.csv", "0.0,0.1", 10, |k| format!("{},{}", k as f64 / FS, 0.1));
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["bare.csv", "header"]);
}

#[test]
fn non_numeric_cell() {
    let d = tempfile::tempdir().unwrap();
    // Header on line 1, data from line 2: row k is on line k + 2.
    let p = write_csv(d.path(), "bad.csv", "t,z", 2000, |k| if k == 3 { "0.003,abc".into() } else { format!("{:.3},0.1", k as f64 / FS) });
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["bad.csv:5", "'z'", "'abc' is not a number"]);
}

#[test]
fn nan_or_infinity() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "nan.csv", "t,z", 2000, |k| if k == 10 { "0.010,NaN".into() } else { format!("{:.3},0.1", k as f64 / FS) });
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["nan.csv:12", "not finite"]);
    let p = write_csv(d.path(), "inf.csv", "t,z", 2000, |k| if k == 10 { "0.010,inf".into() } else { format!("{:.3},0.1", k as f64 / FS) });
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["inf.csv:12", "not finite"]);
}

#[test]
fn time_not_increasing() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "back.csv", "t,z", 2000, |k| {
        let t = if k == 20 { 0.005 } else { k as f64 / FS };
        format!("{t:.3},0.1")
    });
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["back.csv:22", "not increasing"]);
}

#[test]
fn time_not_uniform() {
    let d = tempfile::tempdir().unwrap();
    // One step 30 % long at row 700 (line 702), the rest uniform.
    let p = write_csv(d.path(), "jitter.csv", "t,z", 2000, |k| {
        let t = k as f64 / FS + if k >= 700 { 0.0003 } else { 0.0 };
        format!("{t:.4},0.1")
    });
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["jitter.csv", "not uniform", "jitter 30.00 % of the 1.0000 ms step", "line 702"]);
}

#[test]
fn rate_too_low_for_the_weighting() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "slow.csv", "t,z", 500, |k| format!("{:.2},0.1", k as f64 / 100.0));
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["slow.csv", "Wk", "at least 180 Hz", "100 Hz", "Nyquist"]);
}

#[test]
fn record_too_short_for_mtvv() {
    let d = tempfile::tempdir().unwrap();
    let p = write_csv(d.path(), "short.csv", "t,z", 500, |k| format!("{:.3},0.1", k as f64 / FS));
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["short.csv", "MTVV", "1 s", "0.500 s"]);
    let p = write_csv(d.path(), "one.csv", "t,z", 1, |_| "0,0.1".into());
    refused(&wbv(&["assess", p.to_str().unwrap()]), 1, &["one.csv", "one data row"]);
}

#[test]
fn unknown_column() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 1.5);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--columns", "z=vertical"]), 1, &["ride.csv", "unknown column 'vertical'", "t, x, y, z"]);
    let q = write_csv(d.path(), "odd.csv", "t,foo,bar", 1500, |k| format!("{:.3},0.1,0.2", k as f64 / FS));
    refused(&wbv(&["assess", q.to_str().unwrap()]), 1, &["odd.csv", "no column is named after an axis", "t, foo, bar", "--columns"]);
}

#[test]
fn unknown_axis() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 1.5);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--axis", "q"]), 1, &["unknown axis 'q'"]);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--columns", "w=z"]), 1, &["unknown axis 'w'"]);
}

#[test]
fn unknown_weighting() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 1.5);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--weighting", "z=Wq"]), 1, &["unknown weighting 'Wq'", "Wk"]);
}

#[test]
fn unknown_position_or_purpose() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 1.5);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--position", "roof"]), 1, &["unknown position 'roof'", "seat-back"]);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--purpose", "fun"]), 1, &["'fun'", "health, comfort"]);
}

#[test]
fn negative_hours() {
    let d = tempfile::tempdir().unwrap();
    let p = three_axis_csv(d.path(), 1.5);
    refused(&wbv(&["assess", p.to_str().unwrap(), "--hours", "-2"]), 1, &["--hours", "-2"]);
}

/// A 30 s vertical record at 500 Hz: a small 3 Hz sine with a sharp 30 m/s² jolt every 5 s
/// on top of `offset` (e.g. gravity), so the crest factor is well above 9.
fn jolts_csv(dir: &std::path::Path, offset: f64) -> std::path::PathBuf {
    let mut s = String::from("t,az\n");
    for i in 0..15_000 {
        let t = i as f64 / 500.0;
        let mut a = offset + 0.05 * (2.0 * std::f64::consts::PI * 3.0 * t).sin();
        let phase = t % 5.0;
        if (2.0..2.04).contains(&phase) {
            a += 30.0 * (std::f64::consts::PI * (phase - 2.0) / 0.04).sin();
        }
        s += &format!("{t},{a}\n");
    }
    let p = dir.join(format!("jolts-{offset}.csv"));
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn iso2631_5_is_computed_when_the_crest_factor_calls_for_it() {
    let d = tempfile::tempdir().unwrap();
    let dose = |offset: f64| {
        let f = jolts_csv(d.path(), offset);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_wbv")).args(["assess", f.to_str().unwrap(), "--axis", "z", "--hours", "8", "--json"]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let v = dose(9.81);
    assert!(v["axes"][0]["crest_factor"].as_f64().unwrap() > 9.0);
    let sh = &v["iso2631_5"];
    assert_eq!(sh["recommended"], true);
    let (dz, dzd) = (sh["dz"].as_f64().unwrap(), sh["dzd"].as_f64().unwrap());
    // The daily dose scales the record's by (8 h / 30 s)^(1/6), whatever the coefficients.
    assert!(abs_diff_eq!(dzd / dz, (8.0 * 3600.0 / 30.0f64).powf(1.0 / 6.0), epsilon = 1e-9), "{dz} {dzd}");
    assert!(sh["peaks"].as_u64().unwrap() >= 6);
    // The mean is removed before the spinal model: gravity does not change the dose.
    let without_gravity = dose(0.0)["iso2631_5"]["dz"].as_f64().unwrap();
    assert!(relative_eq!(dz, without_gravity, max_relative = 1e-6), "with 1 g {dz}, without {without_gravity}");
}

#[test]
fn iso2631_5_is_left_out_of_a_smooth_record_unless_asked() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("smooth.csv");
    let mut s = String::from("t,az\n");
    for i in 0..10_000 {
        let t = i as f64 / 500.0;
        s += &format!("{t},{}\n", (2.0 * std::f64::consts::PI * 4.0 * t).sin());
    }
    std::fs::write(&p, s).unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["assess", p.to_str().unwrap(), "--axis", "z", "--json"];
        args.extend_from_slice(extra);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_wbv")).args(&args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    assert!(run(&[])["iso2631_5"].is_null());
    let v = run(&["--shock"]);
    assert_eq!(v["iso2631_5"]["recommended"], false);
    assert!(v["iso2631_5"]["dz"].as_f64().unwrap() > 0.0);
}

#[test]
fn exposure_combines_assess_summaries_axis_by_axis() {
    let d = tempfile::tempdir().unwrap();
    // condition A: the three-axis sine record; condition B: z only, twice as strong
    let a = three_axis_csv(d.path(), 10.0);
    let b = write_csv(d.path(), "b.csv", "t,z", (10.0 * FS) as usize, |k| {
        let t = k as f64 / FS;
        format!("{t:.3},{:.6}", 2.0 * sine(Z, t))
    });
    let sa = d.path().join("a.json");
    let sb = d.path().join("b.json");
    std::fs::write(&sa, stdout(&wbv(&["assess", a.to_str().unwrap(), "--json"]))).unwrap();
    std::fs::write(&sb, stdout(&wbv(&["assess", b.to_str().unwrap(), "--json"]))).unwrap();
    let (ja, jb) = (json(&wbv(&["assess", a.to_str().unwrap(), "--json"])), json(&wbv(&["assess", b.to_str().unwrap(), "--json"])));
    let v = json(&wbv(&["exposure", "--summary", &format!("{}:5h", sa.display()), "--summary", &format!("{}:2h", sb.display()), "--json"]));
    // per axis: A(8)² = Σ (k·a_w)² T / 8 h; x only in A, z in both
    let (ax, az_a, az_b) = (f(&axis(&ja, "x")["aw"]), f(&axis(&ja, "z")["aw"]), f(&axis(&jb, "z")["aw"]));
    let e = &v["exposure"];
    let a8 = |axis: &str| f(&e["axes"].as_array().unwrap().iter().find(|a| a["axis"] == axis).unwrap()["a8"]);
    assert_relative_eq!(a8("x"), (1.4f64 * 1.4 * ax * ax * 5.0 / 8.0).sqrt(), max_relative = 1e-9);
    assert_relative_eq!(a8("z"), ((az_a * az_a * 5.0 + az_b * az_b * 2.0) / 8.0).sqrt(), max_relative = 1e-9);
    assert_relative_eq!(f(&v["hours_per_day"]), 7.0, max_relative = 1e-12);
    // the daily VDV of z: (Σ VDV⁴ T/T_meas)^¼
    let (va, vb) = (f(&axis(&ja, "z")["vdv"]), f(&axis(&jb, "z")["vdv"]));
    let vz = f(&e["axes"].as_array().unwrap().iter().find(|a| a["axis"] == "z").unwrap()["vdv_day"]);
    assert_relative_eq!(vz, (va.powi(4) * 5.0 * 360.0 + vb.powi(4) * 2.0 * 360.0).powf(0.25), max_relative = 1e-9);
    assert!(v["verdict"]["text"].as_str().unwrap().contains("For 7 h a day"));
    // mixing with --op is a usage error; a file that is no summary is named
    assert_eq!(wbv(&["exposure", "--summary", &format!("{}:5h", sa.display()), "--op", "0.5:1h"]).status.code(), Some(2));
    refused(&wbv(&["exposure", "--summary", &format!("{}:5h", a.display())]), 1, &["not the summary of `wbv assess`"]);
}

#[path = "../../wbv-iso2631/examples/logger_record.rs"]
#[allow(dead_code)]
mod logger_record;

/// The README's example: a DC-coupled logger in g, ';'-separated with decimal commas and the time
/// in ms. The weighted values of its three sines are closed forms; gravity is named, the units
/// are not questioned, and 1.4·a_wx governs.
#[test]
fn readme_logger_example_gives_the_closed_form_and_says_what_it_found() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("logger.csv");
    logger_record::write_logger_record(&p).unwrap();
    let v = json(&wbv(&["assess", p.to_str().unwrap(), "--units", "g", "--json"]));
    let g = wbv_iso2631::record::G;
    let [sx, sy, sz] = logger_record::SINES;
    let (awx, awy, awz) = (aw((sx.0 * g, sx.1), Weighting::Wd), aw((sy.0 * g, sy.1), Weighting::Wd), aw((sz.0 * g, sz.1), Weighting::Wk));
    assert_relative_eq!(f(&v["rate_hz"]), logger_record::RATE_HZ, max_relative = 1e-9);
    // five-decimal g values quantise by 5e-6 g; the sines' start-up is over in 300 s
    assert_relative_eq!(f(&axis(&v, "x")["aw"]), awx, max_relative = 0.002);
    assert_relative_eq!(f(&axis(&v, "y")["aw"]), awy, max_relative = 0.002);
    assert_relative_eq!(f(&axis(&v, "z")["aw"]), awz, max_relative = 0.002);
    assert_relative_eq!(f(&axis(&v, "z")["mean"]), logger_record::GRAVITY_Z_G * g, max_relative = 1e-4);
    let e = &v["exposure"];
    assert_eq!(e["governing_axis"], "x");
    assert_relative_eq!(f(&e["hours_to_action_a8"]), 8.0 * (0.5 / (1.4 * awx)).powi(2), max_relative = 0.005);
    assert!(e["a8"].is_null(), "no day assumed");
    let kinds: Vec<(&str, &str)> = v["findings"].as_array().unwrap().iter().map(|x| (x["kind"].as_str().unwrap(), x["axis"].as_str().unwrap_or("-"))).collect();
    assert_eq!(kinds, vec![("gravity", "z")], "{:#}", v["findings"]);
    let notes = v["notes"].to_string();
    assert!(notes.contains("decimal commas") && notes.contains("ms"), "{notes}");
    // and in the terminal, the checks come before the verdict
    let out = stdout(&wbv(&["assess", p.to_str().unwrap(), "--units", "g"]));
    let (checks, verdict) = (out.find("z carries 1.00 g of gravity").expect(&out), out.find("Verdict").or_else(|| out.find("verdict")).expect(&out));
    assert!(checks < verdict, "{out}");
}
