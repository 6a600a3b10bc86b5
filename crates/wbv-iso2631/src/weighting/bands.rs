//! a_w by the one-third-octave band method (ISO 2631-1 eq. 1 alternative): band r.m.s.
//! values times the weighting factors, root-sum-square.
//!
//! Implemented with a bank of streaming band-pass filters (no FFT, constant memory): each
//! band is a 6th-order Butterworth band-pass (three biquads; edges fc·10^±1/20, base-10
//! bands), designed by the bilinear transform with both edges pre-warped, and normalised to
//! unit gain at the centre. The weighting factor of band i is the analog |W(fc_i)|.
//! Bands run from the weighting's lower tolerance limit up to the highest band whose upper
//! edge is below 0.4·fs (the bilinear band-pass is badly warped closer to Nyquist).

use super::{Biquad, Weighting};
use crate::complex::C64;
use crate::error::{check_rate, Iso2631Error};
use std::f64::consts::PI;

/// One band filter and its energy.
#[derive(Clone, Debug)]
struct Band {
    fc: f64,
    factor: f64,
    sections: [Biquad; 3],
    gain: f64,
    hist: [[f64; 2]; 4],
    sum2: f64,
}

/// Streaming one-third-octave band analyser for weighting `w`.
#[derive(Clone, Debug)]
pub struct ThirdOctaveBank {
    bands: Vec<Band>,
    n: u64,
}

fn butter_bandpass(fc: f64, fs: f64) -> ([Biquad; 3], f64) {
    let fl = fc * 10f64.powf(-0.05);
    let fu = fc * 10f64.powf(0.05);
    let c = 2.0 * fs;
    let wl = c * (PI * fl / fs).tan();
    let wu = c * (PI * fu / fs).tan();
    let w0 = (wl * wu).sqrt();
    let bw = wu - wl;
    // Prototype poles of the 3rd-order Butterworth low-pass with non-negative imaginary part.
    let protos = [C64::from_polar(1.0, 2.0 * PI / 3.0), C64::new(-1.0, 0.0)];
    let mut poles = Vec::new();
    for (i, p) in protos.iter().enumerate() {
        // s² − p·B·s + ω0² = 0
        let pb = p * bw;
        let disc = (pb * pb - 4.0 * w0 * w0).sqrt();
        let r1 = (pb + disc) / 2.0;
        let r2 = (pb - disc) / 2.0;
        if i == 0 {
            poles.push(r1);
            poles.push(r2);
        } else {
            poles.push(if r1.im >= 0.0 { r1 } else { r2 });
        }
    }
    let mut secs = [Biquad::IDENTITY; 3];
    for (s, p) in secs.iter_mut().zip(poles) {
        let z = (C64::new(1.0, 0.0) + p / c) / (C64::new(1.0, 0.0) - p / c);
        *s = Biquad { b: [1.0, 0.0, -1.0], a: [-2.0 * z.re, z.norm_sqr()] };
    }
    let wc = 2.0 * (w0 / c).atan();
    let g = secs.iter().fold(1.0, |acc, s| acc * s.response_at(wc).norm());
    (secs, 1.0 / g)
}

impl ThirdOctaveBank {
    /// The band bank for `w` at `fs_hz` (Hz).
    pub fn new(w: Weighting, fs_hz: f64) -> Result<Self, Iso2631Error> {
        check_rate(fs_hz)?;
        let (_, (lo, hi)) = super::tolerance::tolerance_bands_hz(w);
        let top = (0.4 * fs_hz / 10f64.powf(0.05)).min(hi);
        let bands: Vec<Band> = super::tolerance::third_octave_grid(lo, top)
            .into_iter()
            .map(|fc| {
                let (sections, gain) = butter_bandpass(fc, fs_hz);
                Band { fc, factor: w.analog_response(fc).0, sections, gain, hist: [[0.0; 2]; 4], sum2: 0.0 }
            })
            .collect();
        if bands.is_empty() {
            return Err(Iso2631Error::RateTooLow {
                weighting: w.to_string(),
                fs_hz,
                min_hz: 2.5 * lo,
                reason: "no one-third-octave band of the weighting fits below 0.4·fs".into(),
            });
        }
        Ok(ThirdOctaveBank { bands, n: 0 })
    }

    /// Adds raw (unweighted) samples.
    pub fn push_block(&mut self, x: &[f64]) {
        for b in &mut self.bands {
            let mut h = b.hist;
            let mut s2 = 0.0;
            for &v in x {
                let mut u = v * b.gain;
                for (k, c) in b.sections.iter().enumerate() {
                    let [x1, x2] = h[k];
                    let [y1, y2] = h[k + 1];
                    let y = c.b[0] * u + c.b[1] * x1 + c.b[2] * x2 - c.a[0] * y1 - c.a[1] * y2;
                    h[k] = [u, x1];
                    u = y;
                }
                let [y1, _] = h[3];
                h[3] = [u, y1];
                s2 += u * u;
            }
            b.hist = h;
            b.sum2 += s2;
        }
        self.n += x.len() as u64;
    }

    /// (centre frequency Hz, band r.m.s. in the signal's unit) for every band.
    pub fn band_rms(&self) -> Vec<(f64, f64)> {
        let n = self.n.max(1) as f64;
        self.bands.iter().map(|b| (b.fc, (b.sum2 / n).sqrt())).collect()
    }

    /// a_w = √(Σ (W_i a_i)²), same unit as the signal. Errors on an empty record.
    pub fn aw(&self) -> Result<f64, Iso2631Error> {
        if self.n == 0 {
            return Err(Iso2631Error::EmptyRecord { file: "one-third-octave input".into() });
        }
        let n = self.n as f64;
        Ok(self.bands.iter().map(|b| b.factor * b.factor * b.sum2 / n).sum::<f64>().sqrt())
    }
}

/// Whole-record convenience of [`ThirdOctaveBank`].
pub fn aw_third_octave(samples: &[f64], fs_hz: f64, w: Weighting) -> Result<f64, Iso2631Error> {
    let mut bank = ThirdOctaveBank::new(w, fs_hz)?;
    bank.push_block(samples);
    bank.aw()
}
