//! Streaming realisation of a weighting: a cascade of biquads in direct form I, fitted to the
//! analog definition in magnitude and phase (`fit.rs`), started in the steady state of its
//! first input sample.
//!
//! Direct form I is chosen for speed: in a cascade the input history of one section is the
//! output history of the previous, so the state is one pair per section plus the input pair,
//! and the only loop-carried dependency per section is one multiply-add on its last output.
//! f64 throughout: the high-pass poles at 0.4 Hz sit within 3·10⁻³ of z = 1 at 1 kHz.

use super::fit::FitBand;
use super::tolerance;
use super::Weighting;
use crate::complex::{unit, C64};
use crate::cpu::{selected_path, Path};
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

    /// The gain at DC, B(1)/A(1) (dimensionless).
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }
}

/// Most sections of any weighting (Hh, Hl, Ht, Hs).
const MAX_SECTIONS: usize = 4;

/// A streaming digital weighting filter for one signal.
///
/// **Start-up.** The filter starts as if its input had held its first sample value for ever:
/// on the first sample every section is put in its steady state for that constant input
/// (input history x0·K, each section's output history its DC gain times its input). So a
/// constant offset (a DC-coupled logger's 1 g) and a record that does not start at zero produce
/// no start-up transient; for the high-passed weightings the offset contributes exactly
/// nothing, since their first section has its zeros exactly at z = 1. [`Self::reset`] returns
/// to the not-yet-started state.
#[derive(Clone, Debug)]
pub struct DigitalWeighting {
    weighting: Weighting,
    fs_hz: f64,
    sections: [Biquad; MAX_SECTIONS],
    /// B(1)/A(1) of each section, from the fit's own parameters (exact 0 for the high-pass).
    dc_gains: [f64; MAX_SECTIONS],
    gain: f64,
    /// Output history (y[n−1], y[n−2]) of each section, after the input history at index 0.
    hist: [[f64; 2]; MAX_SECTIONS + 1],
    /// False until the first sample has set the steady state.
    started: bool,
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
        let (_, gain) = w.analog_sections();
        let fitted = super::stored::fitted(w, fs_hz, || super::stored::fit_afresh(w, fs_hz));
        // Unused slots stay identity sections so the per-sample loop has a fixed shape
        // (no branch on the section count); their cost is a few multiply-adds.
        let mut sections = [Biquad::IDENTITY; MAX_SECTIONS];
        let mut dc_gains = [1.0; MAX_SECTIONS];
        for (i, (s, g)) in fitted.sections.iter().zip(&fitted.dc_gains).enumerate() {
            sections[i] = *s;
            dc_gains[i] = *g;
        }
        DigitalWeighting { weighting: w, fs_hz, sections, dc_gains, gain, hist: [[0.0; 2]; MAX_SECTIONS + 1], started: false }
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
        if x.is_empty() || y.is_empty() {
            return;
        }
        if !self.started {
            self.start_at(x[0]);
        }
        self.filter_block_on(selected_path(), x, y)
    }

    /// [`Self::filter_block`] by the copy of `path`: the copies of the vector paths fuse each
    /// multiply-add (one FMA latency per section and sample on the recurrence instead of a
    /// multiply and an add), the portable one rounds them separately.
    ///
    /// # Panics
    /// If this CPU lacks the path (see [`Path::check`]).
    pub(crate) fn filter_block_on(&mut self, path: Path, x: &[f64], y: &mut [f64]) {
        match path.check() {
            // SAFETY: both vector paths have FMA, the only feature this copy is compiled for.
            #[cfg(target_arch = "x86_64")]
            Path::Avx2Fma | Path::Avx512 => unsafe { self.filter_block_fma(x, y) },
            _ => self.filter_block_with::<false>(x, y),
        }
    }

    /// # Safety
    /// The CPU has FMA.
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

    /// Puts every section in its steady state for the input held at `x0` for ever.
    fn start_at(&mut self, x0: f64) {
        let mut u = x0 * self.gain;
        self.hist[0] = [u, u];
        for (h, g) in self.hist[1..].iter_mut().zip(self.dc_gains) {
            u *= g;
            *h = [u, u];
        }
        self.started = true;
    }

    /// Returns to the not-yet-started state: the next sample filtered sets the steady state.
    pub fn reset(&mut self) {
        self.hist = [[0.0; 2]; MAX_SECTIONS + 1];
        self.started = false;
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

/// The frequency ranges the fit of `w` at `fs` Hz works on: from a quarter of the lower end of
/// the outer tolerance band; magnitude and phase up to 0.7·Nyquist (or twice the upper end of
/// the outer band, whichever is lower), then magnitude only, weight ½, up to 0.98·Nyquist (or
/// that same upper limit). Above twice the outer band the weighting is below 1/100 of its peak.
///
/// Wj is the exception: with no a–v transition its response stays flat up to its 100 Hz band
/// limit, so near Nyquist it carries a large share of a broadband signal's power, and the
/// phase-magnitude trade-off of a causal filter there is settled towards the magnitude:
/// magnitude and phase up to 0.5·Nyquist, then magnitude alone at full weight. That costs phase
/// at the top of the inner band, which is why its lowest rate is higher.
pub(super) fn fit_band(w: Weighting, fs: f64) -> FitBand {
    let (_, (olo, ohi)) = tolerance::tolerance_bands_hz(w);
    let nyq = fs / 2.0;
    let (complex_frac, mag_weight) = if w == Weighting::Wj { (0.5, 1.0) } else { (0.7, 0.5) };
    let f_lo = olo / 4.0;
    let f_top = (2.0 * ohi).min(0.98 * nyq).max(2.0 * f_lo);
    let f_complex = (2.0 * ohi).min(complex_frac * nyq).clamp(f_lo * 1.5, f_top);
    FitBand { f_lo, f_complex, f_top, mag_weight }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::paths_under_test;

    /// Every copy of the filter loop this CPU runs against the portable one, which always runs:
    /// the FMA copies differ from it by rounding only.
    #[test]
    fn every_path_filters_like_the_portable_one() {
        let fs = 1000.0;
        let x: Vec<f64> = (0..20_000).map(|i| 0.3 + (i as f64 * 0.013).sin() + 0.5 * (i as f64 * 0.41).cos()).collect();
        let paths = paths_under_test("digital weighting");
        for w in [Weighting::Wk, Weighting::Wd, Weighting::Wf, Weighting::Wj] {
            let run = |path: Path| {
                let mut f = DigitalWeighting::new(w, fs).unwrap();
                let mut y = vec![0.0; x.len()];
                f.start_at(x[0]);
                for (xc, yc) in x.chunks(997).zip(y.chunks_mut(997)) {
                    f.filter_block_on(path, xc, yc);
                }
                y
            };
            let portable = run(Path::Portable);
            let scale = portable.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(scale > 0.1, "{w}: no output");
            for &path in &paths {
                let err = run(path).iter().zip(&portable).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(err <= 1e-10 * scale, "{w} on {path:?}: {err:e} of {scale:e}");
            }
        }
    }

    /// The public call runs the selected path's copy: its output equals that copy's bit for bit.
    #[test]
    fn filter_block_runs_the_selected_path() {
        let x: Vec<f64> = (0..5000).map(|i| (i as f64 * 0.07).sin()).collect();
        let mut a = DigitalWeighting::new(Weighting::Wk, 1000.0).unwrap();
        let mut b = a.clone();
        let (mut ya, mut yb) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        a.filter_block(&x, &mut ya);
        b.start_at(x[0]);
        b.filter_block_on(selected_path(), &x, &mut yb);
        assert_eq!(ya, yb, "{:?}", selected_path());
        if selected_path() == Path::Portable {
            eprintln!("digital weighting: only the portable path on this CPU");
        } else {
            // The vector copies fuse their multiply-adds: some sample rounds differently, which
            // shows the call did not fall back to the portable loop.
            let mut c = DigitalWeighting::new(Weighting::Wk, 1000.0).unwrap();
            let mut yc = vec![0.0; x.len()];
            c.start_at(x[0]);
            c.filter_block_on(Path::Portable, &x, &mut yc);
            assert_ne!(ya, yc, "the {:?} call ran the portable loop", selected_path());
        }
    }
}
