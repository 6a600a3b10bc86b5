//! The seat test's curves prepared for drawing: the class's target band on a grid and a
//! spectrum's part within a band.

use wbv::seat_test::{InputClass, Spectrum, TargetPsd};

/// The target PSD and its tolerance band on `f` (Hz): (target, lower, upper), (m/s²)²/Hz.
pub fn target_on(class: InputClass, f: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t = TargetPsd::new(class);
    let mut a = (Vec::new(), Vec::new(), Vec::new());
    for &x in f {
        let (lo, hi) = t.tolerance(x);
        a.0.push(t.at(x));
        a.1.push(lo);
        a.2.push(hi);
    }
    a
}

/// The part of `s` within [lo, hi] Hz: (frequencies, values).
pub fn crop(s: &Spectrum, lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    s.freq_hz.iter().zip(&s.psd).filter(|(f, _)| **f >= lo && **f <= hi).map(|(f, p)| (*f, *p)).unzip()
}
