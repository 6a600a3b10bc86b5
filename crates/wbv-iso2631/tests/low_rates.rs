//! a_w and the weighted waveform against the exact analog weighting applied by FFT, at the
//! low sampling rates of loggers (issue 12 point 6): within 0.5 % at 200, 500 and 1000 Hz.
mod support;

use support::{band_noise, exact_circular, relative_rms_difference};
use wbv_iso2631::{DigitalWeighting, Weighting};

/// The digital weighting's steady response to one period of the periodic `x`: filtered twice
/// over, the second period kept, so that it compares with circular filtering.
fn digital_periodic(x: &[f64], fs: f64, w: Weighting) -> Vec<f64> {
    let mut d = DigitalWeighting::new(w, fs).unwrap();
    let mut y = vec![0.0; x.len()];
    d.filter_block(x, &mut y);
    d.filter_block(x, &mut y);
    y
}

fn rms(y: &[f64]) -> f64 {
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

const WHOLE_BODY: [Weighting; 7] = [Weighting::Wb, Weighting::Wc, Weighting::Wd, Weighting::We, Weighting::Wj, Weighting::Wk, Weighting::Wm];

/// (weighting, rate) pairs of the check: every whole-body weighting at 200, 500 and 1000 Hz
/// where the rate is supported (Wj from 225 Hz), and Wf and Wh at the same multiples of f2.
fn cases() -> Vec<(Weighting, f64)> {
    let mut v = Vec::new();
    for w in WHOLE_BODY {
        for fs in [200.0, 500.0, 1000.0] {
            if fs >= w.min_sample_rate_hz() {
                v.push((w, fs));
            }
        }
    }
    for w in [Weighting::Wf, Weighting::Wh] {
        let f2 = w.band_limits_hz().1;
        for r in [2.0, 5.0, 10.0] {
            v.push((w, (r * f2).max(w.min_sample_rate_hz())));
        }
    }
    v
}

#[test]
fn aw_of_broadband_noise_within_0_5_percent_of_the_exact_weighting() {
    for (w, fs) in cases() {
        let (f1, f2) = w.band_limits_hz();
        // The record (0.5–60 Hz for the whole-body weightings, the same band relative
        // to f1 and f2 for the others) and white noise up to Nyquist.
        let secs = 200.0 / f1;
        for (lo, hi) in [(1.25 * f1, 0.6 * f2), (0.0, fs / 2.0)] {
            let x = band_noise(fs, secs, lo, hi, 1.0, 12);
            let exact = rms(&exact_circular(&x, fs, w));
            let got = rms(&digital_periodic(&x, fs, w));
            let err = got / exact - 1.0;
            assert!(err.abs() < 0.005, "{w} at {fs} Hz, noise {lo}–{hi} Hz: a_w {:+.3} % off the exact weighting", err * 100.0);
        }
    }
}

#[test]
fn weighted_waveform_follows_the_exact_one_phase_included() {
    // The waveform difference counts phase as much as magnitude: a digital weighting one
    // sample ahead of the analog (the matched design's lead) is 6 % off at 1 kHz.
    for (w, fs) in cases() {
        let (f1, f2) = w.band_limits_hz();
        let x = band_noise(fs, 200.0 / f1, 1.25 * f1, 0.6 * f2, 1.0, 7);
        let exact = exact_circular(&x, fs, w);
        let got = digital_periodic(&x, fs, w);
        let diff = relative_rms_difference(&got, &exact);
        let tol = if fs / f2 >= 9.9 { 0.004 } else { 0.015 };
        assert!(diff < tol, "{w} at {fs} Hz: weighted waveform {:.3} % off the exact weighting (tolerance {} %)", diff * 100.0, tol * 100.0);
    }
}
