//! Metric identities through the streaming filter and accumulator.
use std::f64::consts::PI;
use wbv_iso2631::{weighted_metrics, DigitalWeighting, Iso2631Error, MetricsAccumulator, Weighting};

fn sine(a: f64, f: f64, fs: f64, secs: f64) -> Vec<f64> {
    (0..(secs * fs) as usize).map(|i| a * (2.0 * PI * f * i as f64 / fs).sin()).collect()
}

/// Filter, drop the first `settle` seconds (transient), accumulate the rest.
fn settled(x: &[f64], fs: f64, w: Weighting, settle: f64) -> wbv_iso2631::AxisMetrics {
    let mut d = DigitalWeighting::new(w, fs).unwrap();
    let mut y = vec![0.0; x.len()];
    d.filter_block(x, &mut y);
    let mut acc = MetricsAccumulator::new(fs).with_motion_sickness(w == Weighting::Wf);
    acc.push_block(&y[(settle * fs) as usize..]);
    acc.finish().unwrap()
}

#[test]
fn sine_identities() {
    let (fs, a, f) = (1000.0, 1.5, 4.0);
    let x = sine(a, f, fs, 70.0);
    let m = settled(&x, fs, Weighting::Wk, 10.0);
    let aw = a * Weighting::Wk.analog_response(f).0 / 2f64.sqrt();
    let t = m.duration_s;
    assert!((t - 60.0).abs() < 1e-9);
    assert!((m.aw / aw - 1.0).abs() < 0.003, "aw {} vs {aw}", m.aw);
    let vdv = a * Weighting::Wk.analog_response(f).0 * (3.0 * t / 8.0).powf(0.25);
    assert!((m.vdv / vdv - 1.0).abs() < 0.003, "vdv {} vs {vdv}", m.vdv);
    assert!((m.crest_factor / 2f64.sqrt() - 1.0).abs() < 0.005, "cf {}", m.crest_factor);
    assert!((m.mtvv / aw - 1.0).abs() < 0.005, "mtvv {}", m.mtvv);
    assert!(m.warnings.is_empty());
    assert!(m.msdv.is_none());
}

#[test]
fn streaming_equals_whole_record() {
    let fs = 500.0;
    let x: Vec<f64> = (0..20_000)
        .map(|i| {
            let t = i as f64 / fs;
            (3.0 * t).sin() + 0.3 * (17.0 * t).cos() + if i == 7000 { 8.0 } else { 0.0 }
        })
        .collect();
    let whole = weighted_metrics(&x, fs, Weighting::Wk).unwrap();
    let mut d = DigitalWeighting::new(Weighting::Wk, fs).unwrap();
    let mut acc = MetricsAccumulator::new(fs);
    // odd block sizes that do not line up with the running-r.m.s. blocks
    let mut i = 0;
    let mut k = 1;
    while i < x.len() {
        let n = (k * 37 % 251 + 1).min(x.len() - i);
        let mut y = vec![0.0; n];
        d.filter_block(&x[i..i + n], &mut y);
        for v in &y[..n / 2] {
            acc.push(*v);
        }
        acc.push_block(&y[n / 2..]);
        i += n;
        k += 1;
    }
    let s = acc.finish().unwrap();
    for (a, b) in [(whole.aw, s.aw), (whole.vdv, s.vdv), (whole.mtvv, s.mtvv), (whole.peak, s.peak), (whole.mtvv_exponential, s.mtvv_exponential)] {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn shock_triggers_the_warnings() {
    let fs = 500.0;
    let mut x = sine(0.1, 5.0, fs, 30.0);
    for v in &mut x[7000..7010] {
        *v += 30.0;
    }
    let m = weighted_metrics(&x, fs, Weighting::Wk).unwrap();
    assert!(m.crest_factor > 9.0, "{}", m.crest_factor);
    assert!(m.mtvv_ratio > 1.5 && m.vdv_ratio > 1.75, "{} {}", m.mtvv_ratio, m.vdv_ratio);
    assert_eq!(m.warnings.len(), 3, "{:?}", m.warnings);
    assert!(m.warnings.iter().all(|w| w.contains("not sufficient")));
}

#[test]
fn msdv_for_wf() {
    let (fs, a, f) = (20.0, 1.0, 0.2);
    let x = sine(a, f, fs, 1300.0);
    let m = settled(&x, fs, Weighting::Wf, 100.0);
    let w = Weighting::Wf.analog_response(f).0;
    let msdv = a * w / 2f64.sqrt() * m.duration_s.sqrt();
    assert!((m.msdv.unwrap() / msdv - 1.0).abs() < 0.01, "{:?} vs {msdv}", m.msdv);
    assert!((m.msi_percent.unwrap() - msdv / 3.0).abs() < 0.01 * msdv);
}

#[test]
fn too_short_and_empty_records_are_errors() {
    assert!(matches!(weighted_metrics(&[], 500.0, Weighting::Wk), Err(Iso2631Error::EmptyRecord { .. })));
    match weighted_metrics(&vec![0.1; 400], 500.0, Weighting::Wk) {
        Err(Iso2631Error::TooShort { needed_s, got_s, .. }) => {
            assert_eq!(needed_s, 1.0);
            assert!((got_s - 0.8).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert!(MetricsAccumulator::new(f64::NAN).finish().is_err());
    let zero = weighted_metrics(&vec![0.0; 1000], 500.0, Weighting::Wk).unwrap();
    assert_eq!(zero.crest_factor, 0.0);
    assert!(zero.warnings.is_empty());
}
