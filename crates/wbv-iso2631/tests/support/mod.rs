//! An independent reference for the weighting tests: the exact analog weighting applied in the
//! frequency domain by FFT, and seeded band-limited noise.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use realfft::num_complex::Complex64;
use realfft::RealFftPlanner;
use std::f64::consts::PI;
use wbv_iso2631::{MetricsAccumulator, Weighting};

/// Circular filtering of `x` (one period of a periodic signal sampled at `fs` Hz) by the analog
/// weighting: X(f)·H_a(j2πf) for every bin below Nyquist; the Nyquist bin, which must be real,
/// gets Re H_a.
pub fn exact_circular(x: &[f64], fs: f64, w: Weighting) -> Vec<f64> {
    let n = x.len();
    let mut planner = RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let mut buf = x.to_vec();
    let mut spec = fwd.make_output_vec();
    fwd.process(&mut buf, &mut spec).unwrap();
    for (k, c) in spec.iter_mut().enumerate() {
        let f = k as f64 * fs / n as f64;
        let (m, p) = w.analog_response(f);
        let h = Complex64::from_polar(m, p);
        *c *= if k == 0 || (n.is_multiple_of(2) && k == n / 2) { Complex64::new(h.re, 0.0) } else { h };
    }
    spec[0].im = 0.0;
    if n.is_multiple_of(2) {
        spec[n / 2].im = 0.0;
    }
    let mut out = inv.make_output_vec();
    inv.process(&mut spec, &mut out).unwrap();
    out.iter_mut().for_each(|v| *v /= n as f64);
    out
}

/// The exact weighting of `x` as if it had held its first value for ever before the record and
/// its last value after it: `pad_s` seconds of each are added, the padded record is filtered
/// circularly (the wrap-around step then lies between the two pads, and its response dies out
/// within them) and the record's part is returned.
pub fn exact_held(x: &[f64], fs: f64, w: Weighting, pad_s: f64) -> Vec<f64> {
    let pad = (pad_s * fs).round() as usize;
    let mut p = vec![x[0]; pad];
    p.extend_from_slice(x);
    p.extend(std::iter::repeat_n(*x.last().unwrap(), pad));
    let y = exact_circular(&p, fs, w);
    y[pad..pad + x.len()].to_vec()
}

/// One period of seeded Gaussian noise, band-limited to [f_lo, f_hi] Hz (every FFT bin in the
/// band with a random complex Gaussian amplitude, none outside), `secs` long at `fs` Hz, scaled
/// to r.m.s. `rms`.
pub fn band_noise(fs: f64, secs: f64, f_lo: f64, f_hi: f64, rms: f64, seed: u64) -> Vec<f64> {
    let n = (secs * fs).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut planner = RealFftPlanner::<f64>::new();
    let inv = planner.plan_fft_inverse(n);
    let mut spec = inv.make_input_vec();
    for (k, c) in spec.iter_mut().enumerate() {
        let f = k as f64 * fs / n as f64;
        if k > 0 && f >= f_lo && f <= f_hi && !(n.is_multiple_of(2) && k == n / 2) {
            // Box–Muller for the two Gaussian parts.
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
            let r = (-2.0 * u1.ln()).sqrt();
            *c = Complex64::new(r * (2.0 * PI * u2).cos(), r * (2.0 * PI * u2).sin());
        }
    }
    let mut out = inv.make_output_vec();
    inv.process(&mut spec, &mut out).unwrap();
    let now = (out.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    out.iter_mut().for_each(|v| *v *= rms / now);
    out
}

/// a_w, MTVV (linear), MTVV (exponential), VDV and peak of an already weighted signal.
pub fn metrics_of(y: &[f64], fs: f64) -> [f64; 5] {
    let mut acc = MetricsAccumulator::new(fs);
    acc.push_block(y);
    let m = acc.finish().unwrap();
    [m.aw, m.mtvv, m.mtvv_exponential, m.vdv, m.peak]
}

/// The names of [`metrics_of`]'s entries.
pub const METRIC_NAMES: [&str; 5] = ["a_w", "MTVV", "MTVV (exponential)", "VDV", "peak"];

/// r.m.s. of `a − b` relative to the r.m.s. of `b`.
pub fn relative_rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}
