//! Start-up (issue 12 point 2): the weighting starts as if its input had held its first sample
//! for ever, so a constant offset changes no metric and a record that does not start at zero
//! has no start-up transient; checked against the exact analog weighting applied by FFT to the
//! record preceded by its first value held.
mod support;

use support::{band_noise, exact_held, metrics_of, METRIC_NAMES};
use wbv_iso2631::{weighted_metrics, DigitalWeighting, Weighting};

/// A rate for each weighting: 1 kHz for the whole-body ones, 20 Hz for Wf, 10 kHz for Wh.
fn rate(w: Weighting) -> f64 {
    match w {
        Weighting::Wf => 20.0,
        Weighting::Wh => 10_000.0,
        _ => 1000.0,
    }
}

/// Broadband noise over the weighting's band, not periodic over the record (a longer period
/// cut short), 1 m/s² r.m.s.
fn record(w: Weighting, fs: f64, secs: f64, seed: u64) -> Vec<f64> {
    let (f1, f2) = w.band_limits_hz();
    let mut x = band_noise(fs, secs * 1.37, f1 / 2.0, (2.0 * f2).min(0.45 * fs), 1.0, seed);
    x.truncate((secs * fs) as usize);
    x
}

#[test]
fn a_constant_offset_changes_no_metric_by_more_than_0_1_percent() {
    for w in Weighting::ALL {
        let fs = rate(w);
        let secs = 60.0 / w.band_limits_hz().0.min(1.0);
        let x = record(w, fs, secs, 3);
        let base = weighted_metrics(&x, fs, w).unwrap();
        for c in [9.80665, -9.80665, 50.0] {
            let shifted: Vec<f64> = x.iter().map(|v| v + c).collect();
            let m = weighted_metrics(&shifted, fs, w).unwrap();
            let pairs = [
                ("a_w", base.aw, m.aw),
                ("MTVV", base.mtvv, m.mtvv),
                ("MTVV (exponential)", base.mtvv_exponential, m.mtvv_exponential),
                ("VDV", base.vdv, m.vdv),
                ("peak", base.peak, m.peak),
                ("crest factor", base.crest_factor, m.crest_factor),
                ("MSDV", base.msdv.unwrap_or(1.0), m.msdv.unwrap_or(1.0)),
            ];
            for (name, a, b) in pairs {
                assert!((b / a - 1.0).abs() < 1e-3, "{w}: an offset of {c} m/s² moves {name} from {a} to {b}");
            }
        }
    }
}

#[test]
fn a_constant_input_gives_zero_output_from_the_first_sample() {
    // The high-pass zeros sit exactly at z = 1 and the filter starts in the steady state.
    for w in Weighting::ALL {
        let fs = rate(w);
        let mut d = DigitalWeighting::new(w, fs).unwrap();
        let x = vec![9.80665; (20.0 * fs) as usize];
        let mut y = vec![1.0; x.len()];
        d.filter_block(&x, &mut y);
        let worst = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst < 1e-9, "{w}: a constant 1 g gives up to {worst} m/s² out");
    }
}

#[test]
fn a_record_far_from_zero_matches_the_exact_weighting_of_its_held_first_value() {
    // Before this start-up, peak was +41 %, MTVV +13 %, VDV +5 % off on such records at 1 kHz.
    let pad_s = 40.0;
    for w in [Weighting::Wk, Weighting::Wd, Weighting::Wc, Weighting::We, Weighting::Wj, Weighting::Wb, Weighting::Wm] {
        for fs in [1000.0, 500.0] {
            let x: Vec<f64> = record(w, fs, 30.0, 5).iter().map(|v| v + 4.0).collect();
            let exact = metrics_of(&exact_held(&x, fs, w, pad_s), fs);
            let mut d = DigitalWeighting::new(w, fs).unwrap();
            let mut y = vec![0.0; x.len()];
            d.filter_block(&x, &mut y);
            let got = metrics_of(&y, fs);
            // At 500 Hz the record reaches 200 Hz, 0.8·Nyquist, where the digital phase is free
            // (docs/weighting.md); Wj, flat to its 100 Hz band limit, carries most there, and
            // its peak (a few samples) is 1.7 % low.
            let tol = match (fs >= 1000.0, w) {
                (true, _) => 0.0015,
                (false, Weighting::Wj) => 0.02,
                (false, _) => 0.003,
            };
            for ((name, g), e) in METRIC_NAMES.iter().zip(got).zip(exact) {
                assert!((g / e - 1.0).abs() < tol, "{w} at {fs} Hz: {name} {g} vs exact {e} ({:+.3} %)", (g / e - 1.0) * 100.0);
            }
        }
    }
    // Wf at 20 Hz: its 0.08 Hz band limit rings for minutes.
    let (w, fs) = (Weighting::Wf, 20.0);
    let x: Vec<f64> = record(w, fs, 1200.0, 5).iter().map(|v| v - 3.0).collect();
    let exact = metrics_of(&exact_held(&x, fs, w, 600.0), fs);
    let mut d = DigitalWeighting::new(w, fs).unwrap();
    let mut y = vec![0.0; x.len()];
    d.filter_block(&x, &mut y);
    for ((name, g), e) in METRIC_NAMES.iter().zip(metrics_of(&y, fs)).zip(exact) {
        assert!((g / e - 1.0).abs() < 0.003, "Wf: {name} {g} vs exact {e}");
    }
}

#[test]
fn reset_returns_to_the_not_yet_started_state() {
    let fs = 500.0;
    let x: Vec<f64> = record(Weighting::Wk, fs, 5.0, 9).iter().map(|v| v + 9.8).collect();
    let mut fresh = DigitalWeighting::new(Weighting::Wk, fs).unwrap();
    let mut want = vec![0.0; x.len()];
    fresh.filter_block(&x, &mut want);
    let mut used = DigitalWeighting::new(Weighting::Wk, fs).unwrap();
    let mut y = vec![0.0; x.len()];
    let other: Vec<f64> = x.iter().map(|v| -3.0 * v).collect();
    used.filter_block(&other, &mut y);
    used.reset();
    // Empty blocks neither start the filter nor change it.
    used.filter_block(&[], &mut y);
    used.filter_block(&x, &mut y);
    assert_eq!(y, want);
}
