//! The seat-to-spine transfer function of ISO 2631-5:2018 (Formula 1) as a streaming
//! digital filter whose response matches the analog one, magnitude and phase, over the whole
//! band 0…fs/2 of the record.
//!
//! Why not the weightings' design (matched poles, numerator fitted in magnitude at three
//! frequencies): the spinal dose is taken from the *peaks* of the response, so the phase
//! counts as much as the magnitude, and at low rates the fastest poles (420 rad/s, 67 Hz) sit
//! close to Nyquist. At 160 Hz that design gives a dose 0.75 % below the frequency-domain
//! definition (Formula 2, the transfer function applied to the record's spectrum).
//!
//! The design used here:
//! * the six pole pairs and the zero pair by the matched z-transform z = e^{sT} (exact pole
//!   and zero positions), each section scaled to unity gain at 0 Hz;
//! * a short FIR correction C(z) fitted by weighted least squares so that C·M equals the
//!   analog H on a dense grid of 0…fs/2, where M is the matched cascade. The weight is |M|²,
//!   so what is minimised is the output error energy for a white input; C(1) = 1 is imposed
//!   so the whole filter keeps H(0) = 1 exactly. The correction is causal with no delay, so
//!   the response is computed at the record's own instants, as the definition does.
//!
//! Every stage has unity gain at 0 Hz, so the filter starts in the steady state of the first
//! sample (as if the signal had held it for ever) by filling every history with that value.

use crate::complex::{unit, C64};
use std::f64::consts::PI;

/// Length of the FIR correction (taps).
pub(crate) const CORRECTION_TAPS: usize = 12;

/// One all-pole section 1/(1 + a1 z⁻¹ + a2 z⁻²), scaled by `g` = 1 + a1 + a2 for unity DC gain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PoleSection {
    pub a: [f64; 2],
    pub g: f64,
}

/// The streaming realisation: FIR numerator (zero pair convolved with the correction), then
/// the all-pole sections.
#[derive(Clone, Debug)]
pub(crate) struct SpinalFilter {
    /// FIR taps b[0..], DC gain 1.
    pub fir: Vec<f64>,
    pub poles: Vec<PoleSection>,
    /// Input history x[n−1], x[n−2], … (length fir.len() − 1), newest first.
    xh: Vec<f64>,
    /// Output history (y[n−1], y[n−2]) of each pole section.
    yh: Vec<[f64; 2]>,
    started: bool,
}

/// Quadratic 1 + 2ζ s/ω + s²/ω² of Formula 1, s in rad/s.
pub(crate) fn quadratic(s: C64, (w, z): (f64, f64)) -> C64 {
    let u = s / w;
    C64::new(1.0, 0.0) + u * (2.0 * z) + u * u
}

/// Matched-z coefficients (a1, a2) of the roots of 1 + 2ζ s/ω + s²/ω² at step `t` (s).
fn matched(w: f64, z: f64, t: f64) -> [f64; 2] {
    if z < 1.0 {
        let re = -z * w;
        let im = w * (1.0 - z * z).sqrt();
        let r = (re * t).exp();
        [-2.0 * r * (im * t).cos(), r * r]
    } else {
        let sq = w * (z * z - 1.0).sqrt();
        let (p1, p2) = (-z * w + sq, -z * w - sq);
        [-((p1 * t).exp() + (p2 * t).exp()), ((p1 + p2) * t).exp()]
    }
}

fn poly2(c: [f64; 3], z1: C64) -> C64 {
    C64::new(c[0], 0.0) + z1 * (c[1] + z1 * c[2])
}

impl SpinalFilter {
    /// Designs the filter for `zero`, `poles` (ω rad/s, ζ) at `fs` Hz.
    pub(crate) fn design(zero: (f64, f64), poles: &[(f64, f64)], fs: f64, taps: usize) -> Self {
        let t = 1.0 / fs;
        let pole_secs: Vec<PoleSection> = poles
            .iter()
            .map(|&(w, z)| {
                let a = matched(w, z, t);
                PoleSection { a, g: 1.0 + a[0] + a[1] }
            })
            .collect();
        let za = matched(zero.0, zero.1, t);
        let zg = 1.0 + za[0] + za[1];
        let zfir = [1.0 / zg, za[0] / zg, za[1] / zg];
        let matched_resp = |om: f64| -> C64 {
            let z1 = unit(-om);
            let mut h = poly2(zfir, z1);
            for p in &pole_secs {
                h *= p.g / poly2([1.0, p.a[0], p.a[1]], z1);
            }
            h
        };
        let analog = |om: f64| -> C64 {
            let s = C64::new(0.0, om * fs);
            let mut h = quadratic(s, zero);
            for &p in poles {
                h /= quadratic(s, p);
            }
            h
        };
        let c = if taps <= 1 { vec![1.0] } else { fit_correction(&matched_resp, &analog, fs, taps) };
        // Numerator = zero pair ∗ correction.
        let mut fir = vec![0.0; c.len() + 2];
        for (i, &ci) in c.iter().enumerate() {
            for (j, &zj) in zfir.iter().enumerate() {
                fir[i + j] += ci * zj;
            }
        }
        let n = fir.len();
        SpinalFilter { fir, yh: vec![[0.0; 2]; pole_secs.len()], poles: pole_secs, xh: vec![0.0; n - 1], started: false }
    }

    /// The filter of Formula 1 at `fs` Hz.
    pub(crate) fn new(fs: f64) -> Self {
        Self::design(crate::shock::TRANSFER_ZERO, &crate::shock::TRANSFER_POLES, fs, CORRECTION_TAPS)
    }

    /// Complex response at `om` (rad/sample).
    pub(crate) fn response_at(&self, om: f64) -> C64 {
        let z1 = unit(-om);
        let mut zk = C64::new(1.0, 0.0);
        let mut num = C64::new(0.0, 0.0);
        for &b in &self.fir {
            num += zk * b;
            zk *= z1;
        }
        self.poles.iter().fold(num, |h, p| h * p.g / poly2([1.0, p.a[0], p.a[1]], z1))
    }

    /// Fills every history with `u`: the steady state for a constant input `u`.
    fn settle(&mut self, u: f64) {
        self.xh.iter_mut().for_each(|v| *v = u);
        self.yh.iter_mut().for_each(|v| *v = [u, u]);
    }

    /// Filters one sample.
    #[inline]
    pub(crate) fn step(&mut self, x: f64) -> f64 {
        if !self.started {
            self.settle(x);
            self.started = true;
        }
        let mut u = self.fir[0] * x;
        for (b, h) in self.fir[1..].iter().zip(&self.xh) {
            u += b * h;
        }
        let m = self.xh.len();
        if m > 0 {
            self.xh.copy_within(0..m - 1, 1);
            self.xh[0] = x;
        }
        for (p, h) in self.poles.iter().zip(self.yh.iter_mut()) {
            let y = p.g * u - p.a[0] * h[0] - p.a[1] * h[1];
            *h = [y, h[0]];
            u = y;
        }
        u
    }
}

/// Weighted least-squares FIR C (length `taps`, C(1) = 1) with C·M ≈ H over 0…fs/2, weight |M|².
fn fit_correction(m: &dyn Fn(f64) -> C64, h: &dyn Fn(f64) -> C64, fs: f64, taps: usize) -> Vec<f64> {
    // Grid in Hz: 0.05 Hz steps to 200 Hz (where the response lives), coarser above.
    let nyq = fs / 2.0;
    let mut grid: Vec<(f64, f64)> = Vec::new(); // (ω rad/sample, Δf weight)
    let fine_top = nyq.min(200.0);
    let n1 = (fine_top / 0.05).ceil() as usize;
    for i in 0..=n1 {
        let f = fine_top * i as f64 / n1 as f64;
        grid.push((2.0 * PI * f / fs, fine_top / n1 as f64));
    }
    if nyq > fine_top {
        let n2 = 2000;
        for i in 1..=n2 {
            let f = fine_top + (nyq - fine_top) * i as f64 / n2 as f64;
            grid.push((2.0 * PI * f / fs, (nyq - fine_top) / n2 as f64));
        }
    }
    // Unknowns c1..c_{K−1}; c0 = 1 − Σ ck. C(ω) = 1 + Σ ck (e^{−jkω} − 1).
    let k = taps - 1;
    let mut ata = vec![vec![0.0; k]; k];
    let mut atb = vec![0.0; k];
    let mut basis = vec![C64::new(0.0, 0.0); k];
    for &(om, df) in &grid {
        let mo = m(om);
        let w = mo.norm_sqr() * df;
        let target = h(om) / mo - 1.0;
        for (j, bj) in basis.iter_mut().enumerate() {
            *bj = unit(-(j as f64 + 1.0) * om) - 1.0;
        }
        for r in 0..k {
            for c in 0..k {
                ata[r][c] += w * (basis[r].conj() * basis[c]).re;
            }
            atb[r] += w * (basis[r].conj() * target).re;
        }
    }
    let x = solve(ata, atb);
    let mut c = vec![1.0 - x.iter().sum::<f64>()];
    c.extend(x);
    c
}

/// Gaussian elimination with partial pivoting (small dense systems).
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs())).unwrap_or(col);
        a.swap(col, piv);
        b.swap(col, piv);
        let d = a[col][col];
        if d == 0.0 {
            continue;
        }
        let (top, rest) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for (r, row) in rest.iter_mut().enumerate() {
            let f = row[col] / d;
            if f != 0.0 {
                for (v, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *v -= f * p;
                }
                b[col + 1 + r] -= f * b[col];
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|c| a[r][c] * x[c]).sum();
        x[r] = if a[r][r] != 0.0 { (b[r] - s) / a[r][r] } else { 0.0 };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shock::{transfer_complex, TRANSFER_POLES, TRANSFER_ZERO};

    /// Relative r.m.s. and worst absolute deviation of the digital response from Formula 1
    /// over 0…fs/2 (4001 points).
    fn deviation(fs: f64) -> (f64, f64) {
        let f = SpinalFilter::design(TRANSFER_ZERO, &TRANSFER_POLES, fs, CORRECTION_TAPS);
        let (mut e2, mut h2, mut emax) = (0.0, 0.0, 0.0f64);
        for i in 0..=4000 {
            let fr = fs / 2.0 * i as f64 / 4000.0;
            let ha = transfer_complex(fr);
            let e = (f.response_at(2.0 * PI * fr / fs) - ha).norm();
            e2 += e * e;
            h2 += ha.norm_sqr();
            emax = emax.max(e);
        }
        ((e2 / h2).sqrt(), emax)
    }

    #[test]
    fn complex_response_matches_formula_1_over_the_whole_band() {
        // At 160 Hz the floor is Nyquist itself: a real filter is real at fs/2, H(80 Hz) is not
        // (|Im H| = 5.6·10⁻³ there).
        for (fs, rms, max) in [(160.0, 2.0e-3, 6e-3), (200.0, 3e-4, 6e-4), (256.0, 2e-5, 4e-5), (500.0, 1e-6, 1e-6), (1000.0, 1e-6, 1e-6), (20000.0, 1e-6, 1e-6)] {
            let (r, m) = deviation(fs);
            assert!(r < rms && m < max, "{fs} Hz: rms {r:e}, max {m:e}");
        }
    }

    #[test]
    fn unity_at_dc_and_steady_start() {
        let mut f = SpinalFilter::design(TRANSFER_ZERO, &TRANSFER_POLES, 160.0, CORRECTION_TAPS);
        assert!((f.response_at(0.0).re - 1.0).abs() < 1e-12);
        // A constant input from the first sample on gives that constant out, no transient.
        for _ in 0..1000 {
            assert!((f.step(9.81) - 9.81).abs() < 1e-9);
        }
    }
}
