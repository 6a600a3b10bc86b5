//! ISO 2631-5:2018 clause 5: the streaming spinal filter against the standard's own definition
//! of the response, Formula 2: A_z(t) = F⁻¹[H(ω)·F[a_z(t)]], the transfer function applied to
//! the spectrum of the whole record. The reference here does exactly that with an FFT.
//!
//! Records: seeded white noise (flat to Nyquist, the hardest case for any discretisation) and
//! noise with shocks, mean removed, tapered to zero over 2 s at both ends and padded with 4 s
//! of zeros so that the FFT's circular wrap and the streaming filter's start from rest see the
//! same thing (the slowest pole, 31 rad/s with ζ 0.21, decays by e⁻²⁶ in 4 s).
use rustfft::{num_complex::Complex64, FftPlanner};
use std::f64::consts::PI;
use wbv_iso2631::shock::{transfer_response, SpinalDose, MIN_RATE_HZ};

/// xorshift64* and Box–Muller: a seeded Gaussian sequence without a dependency.
struct Gauss(u64);
impl Gauss {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}

/// The kinds of record compared.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// White noise, flat to Nyquist.
    White,
    /// Noise band-limited to 0.5–60 Hz (brick wall in the frequency domain).
    Band,
    /// Band-limited noise plus shocks.
    Shocks,
}

/// Zeroes the spectrum of `x` outside `lo`–`hi` Hz.
fn band_limit(x: &mut [f64], fs: f64, lo: f64, hi: f64) {
    let n = x.len();
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = k.min(n - k) as f64 * fs / n as f64;
        if f < lo || f > hi {
            *c = Complex64::new(0.0, 0.0);
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    for (v, c) in x.iter_mut().zip(&buf) {
        *v = c.re / n as f64;
    }
}

/// `seconds` of record at `fs`: noise of unit r.m.s. (white, or 0.5–60 Hz), plus for
/// [`Kind::Shocks`] one shock a second on average — a half-sine of 20–60 ms and 5–25 m/s² —
/// conditioned, tapered, padded.
fn record(fs: f64, seconds: f64, seed: u64, kind: Kind) -> Vec<f64> {
    let mut g = Gauss(seed);
    let n = (seconds * fs) as usize;
    let mut x: Vec<f64> = (0..n).map(|_| g.next()).collect();
    if kind != Kind::White {
        band_limit(&mut x, fs, 0.5, 60.0);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        x.iter_mut().for_each(|v| *v /= rms);
    }
    if kind == Kind::Shocks {
        let mut t = 1.0;
        while t < seconds - 1.0 {
            let dur = 0.02 + 0.04 * g.uniform();
            let amp = 5.0 + 20.0 * g.uniform();
            let (i0, len) = ((t * fs) as usize, (dur * fs).ceil() as usize);
            for k in 0..len.min(n - i0) {
                x[i0 + k] += amp * (PI * k as f64 / len as f64).sin();
            }
            t += 2.0 * g.uniform();
        }
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let taper = (2.0 * fs) as usize;
    for (i, v) in x.iter_mut().enumerate() {
        *v -= mean;
        let edge = i.min(n - 1 - i);
        if edge < taper {
            *v *= 0.5 - 0.5 * (PI * edge as f64 / taper as f64).cos();
        }
    }
    let pad = vec![0.0; (4.0 * fs) as usize];
    [pad.clone(), x, pad].concat()
}

/// Formula 2 by FFT, then the positive peaks between zero crossings and Formula 3.
fn fft_dose(x: &[f64], fs: f64) -> (f64, u64) {
    let n = x.len();
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        let kk = if k <= n / 2 { k as f64 } else { k as f64 - n as f64 };
        let (mag, phase) = transfer_response(kk.abs() * fs / n as f64);
        let (re, im) = (mag * phase.cos(), mag * phase.sin());
        // H(−f) = H(f)*; at the Nyquist bin of an even length only the real part is defined.
        let h = if 2 * k == n {
            Complex64::new(re, 0.0)
        } else if kk < 0.0 {
            Complex64::new(re, -im)
        } else {
            Complex64::new(re, im)
        };
        *c *= h;
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    let y: Vec<f64> = buf.iter().map(|c| c.re / n as f64).collect();
    let (mut sum6, mut peaks, mut peak, mut inside) = (0.0, 0u64, 0.0f64, false);
    for &v in &y {
        if v > 0.0 {
            inside = true;
            peak = peak.max(v);
        } else if inside {
            sum6 += peak.powi(6);
            peaks += 1;
            inside = false;
            peak = 0.0;
        }
    }
    if inside {
        sum6 += peak.powi(6);
        peaks += 1;
    }
    (1.07 * sum6.powf(1.0 / 6.0), peaks)
}

fn streaming_dose(x: &[f64], fs: f64) -> (f64, u64) {
    let mut s = SpinalDose::new(fs).unwrap();
    for c in x.chunks(1000) {
        s.push_block(c);
    }
    let d = s.finish().unwrap();
    (d.dz, d.peaks)
}

fn compare(fs: f64, kind: Kind) -> f64 {
    let x = record(fs, 600.0, 0x5eed ^ fs as u64, kind);
    let (want, np_ref) = fft_dose(&x, fs);
    let (got, np) = streaming_dose(&x, fs);
    let rel = got / want - 1.0;
    eprintln!("fs {fs} Hz, {kind:?}: D_z {got:.5} vs FFT {want:.5} m/s² ({:+.4} %), peaks {np} vs {np_ref}", 100.0 * rel);
    rel
}

// Tolerances. At 160 Hz the digital response is within 0.19 % r.m.s. of Formula 1 over 0…80 Hz
// for a white input, a floor set by Nyquist itself (a real filter is real at fs/2, H(80 Hz) is
// not) and concentrated near 80 Hz, where the spine's response (|H| < 0.01) and so its peaks
// are small; the dose, a sixth-power sum dominated by the largest peaks, moves far less:
// measured +0.005 to +0.010 % over the three kinds of record. 0.05 % leaves five times that.
// From 200 Hz the response error is 2.6·10⁻⁴ r.m.s. and below 2·10⁻⁵ from 256 Hz.
// (Before this design, the matched-pole biquads of the weightings gave +9.5 % at 160 Hz,
// +2.5 % at 200 Hz and +0.75 % at 256 Hz on the same records.)
#[test]
fn formula_2_by_fft_agrees_with_the_streaming_filter_at_the_lowest_rate() {
    let rel: Vec<f64> = [Kind::White, Kind::Band, Kind::Shocks].iter().map(|&k| compare(MIN_RATE_HZ, k)).collect();
    assert!(rel.iter().all(|r| r.abs() < 5e-4), "{rel:?}");
}

/// Annex C's example states its exposure as five response peaks of 40 m/s² a day. A seat record
/// with exactly that response: five Gaussian bumps (σ 30 ms) reaching 40 m/s² over a −0.5 m/s²
/// floor (so the response crosses zero between them), divided by H in the frequency domain.
/// Its dose through the streaming filter must be Formula 3's 1.07·40·5^⅙ = 55.968 m/s².
#[test]
fn annex_c_example_through_the_spinal_filter() {
    for fs in [MIN_RATE_HZ, 256.0] {
        let n = (12.0 * fs) as usize;
        let (floor, sigma) = (0.5, 0.03);
        let y: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                let bumps: f64 = (1..=5).map(|k| (-(t - 2.0 * k as f64).powi(2) / (2.0 * sigma * sigma)).exp()).sum();
                (40.0 + floor) * bumps - floor
            })
            .collect();
        let mut buf: Vec<Complex64> = y.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        let mut planner = FftPlanner::new();
        planner.plan_fft_forward(n).process(&mut buf);
        for (k, c) in buf.iter_mut().enumerate() {
            let kk = if k <= n / 2 { k as f64 } else { k as f64 - n as f64 };
            let (mag, phase) = transfer_response(kk.abs() * fs / n as f64);
            let ph = if kk < 0.0 { -phase } else { phase };
            *c /= Complex64::from_polar(mag, ph);
        }
        planner.plan_fft_inverse(n).process(&mut buf);
        let x: Vec<f64> = buf.iter().map(|c| c.re / n as f64).collect();
        // The record as it is (its mean is the response's, by H(0) = 1): no offset.
        let mut s = SpinalDose::new(fs).unwrap();
        s.push_block(&x);
        let d = s.finish().unwrap();
        let want = 1.07 * 40.0 * 5f64.powf(1.0 / 6.0);
        assert!((d.dz / want - 1.0).abs() < 1e-4, "{fs} Hz: {} vs {want}", d.dz);
        assert!((d.largest_peak_m_s2 / 40.0 - 1.0).abs() < 1e-4, "{}", d.largest_peak_m_s2);
        // Five peaks of 40, and nothing else that counts.
        assert!(d.peaks >= 5, "{}", d.peaks);
    }
}

#[test]
fn formula_2_by_fft_agrees_with_the_streaming_filter_at_common_rates() {
    let mut rel = Vec::new();
    for fs in [200.0, 256.0, 500.0, 1000.0] {
        for kind in [Kind::White, Kind::Band, Kind::Shocks] {
            rel.push(compare(fs, kind));
        }
    }
    // 200 Hz first (three kinds), then 256, 500, 1000 Hz.
    assert!(rel[..3].iter().all(|r| r.abs() < 1e-4) && rel[3..].iter().all(|r| r.abs() < 1e-5), "{rel:?}");
}
