//! Welch-averaged periodogram of a sampled profile, to compare a road with its ISO 8608 line.
//!
//! Hann-windowed segments of 2^k samples, 50 % overlap, one-sided: P(n) = 2|X(n)|²·Δs/Σw²
//! (m³ when the profile is in m and Δs in m), so that Σ P·Δn equals the mean square.
//! A small in-place radix-2 FFT is enough here (lengths are powers of two).

use super::RoadError;
use crate::error::Result;
use std::f64::consts::PI;

/// In-place radix-2 FFT of (re, im); `re.len()` must be a power of two.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// One-sided PSD estimate: frequencies (cycles per unit of `step`) and densities.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Frequencies, from 0 in steps of 1/(segment·step).
    pub frequency: Vec<f64>,
    /// Density, (unit of x)² per (cycle per unit of step).
    pub density: Vec<f64>,
    /// Number of segments averaged.
    pub segments: usize,
}

/// Welch PSD of `x` sampled every `step` with segments of `segment` samples (a power of two,
/// at most x.len()). The mean of each segment is removed first.
pub fn welch(x: &[f64], step: f64, segment: usize) -> Result<Psd> {
    if !segment.is_power_of_two() || segment < 8 || segment > x.len() {
        return Err(RoadError::range("Welch segment", format!("be a power of two between 8 and the {} samples", x.len()), segment).into());
    }
    let w: Vec<f64> = (0..segment).map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos()).collect();
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let half = segment / 2;
    let mut acc = vec![0.0; half + 1];
    let mut count = 0;
    let (mut re, mut im) = (vec![0.0; segment], vec![0.0; segment]);
    let mut start = 0;
    while start + segment <= x.len() {
        let seg = &x[start..start + segment];
        let mean = seg.iter().sum::<f64>() / segment as f64;
        for i in 0..segment {
            re[i] = (seg[i] - mean) * w[i];
            im[i] = 0.0;
        }
        fft(&mut re, &mut im);
        for k in 0..=half {
            let p = re[k] * re[k] + im[k] * im[k];
            acc[k] += if k == 0 || k == half { p } else { 2.0 * p };
        }
        count += 1;
        start += half;
    }
    let scale = step / (wss * count as f64);
    Ok(Psd { frequency: (0..=half).map(|k| k as f64 / (segment as f64 * step)).collect(), density: acc.iter().map(|p| p * scale).collect(), segments: count })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sinusoid_s_power_is_its_mean_square() {
        // A sine of amplitude 2 at a bin centre: Σ P Δn = A²/2 = 2 within the Hann window's
        // exactness for a bin-centred tone (no leakage beyond the neighbouring bins).
        let (n, step) = (4096, 0.05);
        let f = 64.0 / (512.0 * step);
        let x: Vec<f64> = (0..n).map(|i| 2.0 * (2.0 * PI * f * i as f64 * step).sin()).collect();
        let p = welch(&x, step, 512).unwrap();
        let df = p.frequency[1];
        let total: f64 = p.density.iter().sum::<f64>() * df;
        assert!((total - 2.0).abs() < 1e-9, "{total}");
        let peak = p.density.iter().cloned().enumerate().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
        assert_eq!(peak, 64);
    }
}
