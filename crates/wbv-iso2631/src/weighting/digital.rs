//! Streaming realisation of a weighting: a cascade of biquads in direct form I.
//!
//! Direct form I is chosen for speed: in a cascade the input history of one section is the
//! output history of the previous, so the state is one pair per section plus the input pair,
//! and the only loop-carried dependency per section is one multiply-add on its last output.
//! f64 throughout: the high-pass poles at 0.4 Hz sit within 3·10⁻³ of z = 1 at 1 kHz.

use super::design::{default_match, design_section, design_section_at};
use super::tolerance;
use super::Weighting;
use crate::complex::{unit, C64};
use crate::error::{check_rate, Iso2631Error};
use std::f64::consts::PI;

/// A second-order section H(z) = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Biquad {
    /// Numerator b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

impl Biquad {
    /// The identity section.
    pub const IDENTITY: Biquad = Biquad { b: [1.0, 0.0, 0.0], a: [0.0, 0.0] };

    /// Complex response at the normalised angular frequency `w` (rad/sample).
    pub fn response_at(&self, w: f64) -> C64 {
        let z1 = unit(-w);
        let z2 = z1 * z1;
        let num = C64::new(self.b[0], 0.0) + z1 * self.b[1] + z2 * self.b[2];
        let den = C64::new(1.0, 0.0) + z1 * self.a[0] + z2 * self.a[1];
        num / den
    }
}

/// Most sections of any weighting (Hh, Hl, Ht, Hs).
const MAX_SECTIONS: usize = 4;

/// A streaming digital weighting filter for one signal.
#[derive(Clone, Debug)]
pub struct DigitalWeighting {
    weighting: Weighting,
    fs_hz: f64,
    sections: [Biquad; MAX_SECTIONS],
    gain: f64,
    /// Output history (y[n−1], y[n−2]) of each section, after the input history at index 0.
    hist: [[f64; 2]; MAX_SECTIONS + 1],
}

impl DigitalWeighting {
    /// Designs the weighting `w` for sampling rate `fs_hz` (Hz).
    ///
    /// Refuses rates below [`Weighting::min_sample_rate_hz`] with [`Iso2631Error::RateTooLow`],
    /// whose reason gives the worst deviation from the analog weighting at that rate.
    pub fn new(w: Weighting, fs_hz: f64) -> Result<Self, Iso2631Error> {
        check_rate(fs_hz)?;
        let min = w.min_sample_rate_hz();
        if fs_hz < min {
            let reason = tolerance::explain_failure(w, fs_hz);
            return Err(Iso2631Error::RateTooLow { weighting: w.to_string(), fs_hz, min_hz: min, reason });
        }
        Ok(Self::design_unchecked(w, fs_hz))
    }

    /// The design without the rate check, for the tolerance scan.
    pub(crate) fn design_unchecked(w: Weighting, fs_hz: f64) -> Self {
        let (secs, gain) = w.analog_sections();
        // Unused slots stay identity sections so the per-sample loop has a fixed shape
        // (no branch on the section count); their cost is a few multiply-adds.
        let mut sections = [Biquad::IDENTITY; MAX_SECTIONS];
        for (slot, sec) in sections.iter_mut().zip(secs.iter()) {
            *slot = design_section(sec, fs_hz);
        }
        optimise_matches(w, fs_hz, &secs, &mut sections);
        DigitalWeighting { weighting: w, fs_hz, sections, gain, hist: [[0.0; 2]; MAX_SECTIONS + 1] }
    }

    /// The weighting realised.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// Sampling rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The second-order sections (the overall gain is in [`Self::gain`]).
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Overall gain applied to the input (dimensionless).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// Filters one sample (same unit in and out, m/s² or rad/s²).
    #[inline]
    pub fn filter(&mut self, x: f64) -> f64 {
        let mut y = 0.0;
        self.filter_block(std::slice::from_ref(&x), std::slice::from_mut(&mut y));
        y
    }

    /// Filters a block: `y[i]` is the weighted `x[i]`. Processes `min(x.len(), y.len())`
    /// samples; state carries over to the next call.
    pub fn filter_block(&mut self, x: &[f64], y: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has FMA, the only feature this copy is compiled for.
            unsafe { self.filter_block_fma(x, y) };
            return;
        }
        self.filter_block_with::<false>(x, y)
    }

    /// The same loop compiled with fused multiply-adds: each section's recurrence then costs one
    /// FMA latency per sample instead of a multiply and a subtraction.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    unsafe fn filter_block_fma(&mut self, x: &[f64], y: &mut [f64]) {
        self.filter_block_with::<true>(x, y)
    }

    #[inline(always)]
    fn filter_block_with<const FMA: bool>(&mut self, x: &[f64], y: &mut [f64]) {
        let [s0, s1, s2, s3] = self.sections;
        let g = self.gain;
        let [[mut x1, mut x2], [mut u1, mut u2], [mut v1, mut v2], [mut w1, mut w2], [mut z1, mut z2]] = self.hist;
        #[inline(always)]
        fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
            if FMA {
                a.mul_add(b, c)
            } else {
                a * b + c
            }
        }
        #[inline(always)]
        fn step<const FMA: bool>(c: &Biquad, x0: f64, x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
            // Feed-forward first, so the recurrence on y1 — the value of the previous
            // iteration — enters last: one operation on the loop-carried path.
            let ff = madd::<FMA>(c.b[0], x0, madd::<FMA>(c.b[1], x1, madd::<FMA>(c.b[2], x2, -c.a[1] * y2)));
            madd::<FMA>(-c.a[0], y1, ff)
        }
        for (xi, yo) in x.iter().zip(y.iter_mut()) {
            let x0 = *xi * g;
            let u0 = step::<FMA>(&s0, x0, x1, x2, u1, u2);
            let v0 = step::<FMA>(&s1, u0, u1, u2, v1, v2);
            let w0 = step::<FMA>(&s2, v0, v1, v2, w1, w2);
            let z0 = step::<FMA>(&s3, w0, w1, w2, z1, z2);
            x2 = x1;
            x1 = x0;
            u2 = u1;
            u1 = u0;
            v2 = v1;
            v1 = v0;
            w2 = w1;
            w1 = w0;
            z2 = z1;
            z1 = z0;
            *yo = z0;
        }
        self.hist = [[x1, x2], [u1, u2], [v1, v2], [w1, w2], [z1, z2]];
    }

    /// Clears the filter state (as if the input had been zero forever).
    pub fn reset(&mut self) {
        self.hist = [[0.0; 2]; MAX_SECTIONS + 1];
    }

    /// Response of the digital filter at `f_hz` (Hz), evaluated from the transfer function at
    /// e^{j2πf/fs}: magnitude (dimensionless) and phase (rad, principal value).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let h = self.complex_response(f_hz);
        (h.norm(), h.arg())
    }

    pub(crate) fn complex_response(&self, f_hz: f64) -> C64 {
        let w = 2.0 * PI * f_hz / self.fs_hz;
        self.sections.iter().fold(C64::new(self.gain, 0.0), |acc, s| acc * s.response_at(w))
    }
}

/// Joint choice of the middle match frequency of each section (coordinate descent, two
/// passes, 40 log-spaced candidates between 0.3× the corner and 0.95·π), minimising the worst
/// relative error |H_d/H_a − 1| of the whole cascade on a one-sixth-octave grid from the lower
/// end of the tolerance band to 0.8·f2 (80 Hz for the whole-body weightings, the top of
/// ISO 2631-1's range), clipped at 0.45·fs. Above that the response only has to meet the wide
/// outer tolerance, which the tolerance check verifies separately.
///
/// Why jointly: the section errors have opposite signs (the low-pass reads low near Nyquist,
/// the a–v transition high) and partly cancel; optimising each section alone destroys that and
/// doubles the error. Matched at its corner only, Wk at 500 Hz is 2.6 % off at 80 Hz; after
/// this search it is within 1 % (see the test suite). A candidate is kept only if it lowers
/// the worst error, so the result is never worse than corner matching.
fn optimise_matches(w: Weighting, fs: f64, secs: &[super::AnalogSection], sections: &mut [Biquad; MAX_SECTIONS]) {
    let (_, (lo, _)) = tolerance::tolerance_bands_hz(w);
    let hi = (0.8 * w.params().f2).min(0.45 * fs);
    if !(hi > lo) {
        return;
    }
    let n = ((hi / lo).log2() * 6.0).ceil().max(2.0) as usize;
    let grid: Vec<f64> = (0..=n).map(|i| lo * (hi / lo).powf(i as f64 / n as f64)).collect();
    let analog: Vec<f64> = grid.iter().map(|&f| w.analog_response(f).0).collect();
    let worst = |s: &[Biquad; MAX_SECTIONS]| -> f64 {
        grid.iter()
            .zip(&analog)
            .map(|(&f, &ha)| {
                let om = 2.0 * PI * f / fs;
                let hd = s.iter().fold(1.0, |acc, q| acc * q.response_at(om).norm());
                // the overall gain K multiplies both H_d and H_a; it cancels in the ratio
                (hd * w.params().k / ha - 1.0).abs()
            })
            .fold(0.0, f64::max)
    };
    let mut best = worst(sections);
    for _pass in 0..2 {
        for (i, sec) in secs.iter().enumerate() {
            let Some(w0) = default_match(sec, fs) else { continue };
            let (clo, chi) = ((0.3 * w0).max(1e-9), 0.95 * PI);
            for k in 0..40 {
                let wm = clo * (chi / clo).powf(k as f64 / 39.0);
                let mut trial = *sections;
                trial[i] = design_section_at(sec, fs, wm);
                let e = worst(&trial);
                if e < best {
                    best = e;
                    *sections = trial;
                }
            }
        }
    }
}
