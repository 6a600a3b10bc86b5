//! Analog second-order section → digital biquad, by magnitude matching, one section at a time.
//!
//! The weightings no longer use this design (see `fit.rs`: it matches the magnitude only, and
//! its phase leads the analog by about one sample); it remains for the ISO 2631-5 spinal
//! transfer function, and its matched poles are the starting point of the fit.
//!
//! Why not the bilinear transform: its frequency warping is fatal near Nyquist. At 500 Hz
//! sampling, a bilinear Wk pre-warped per section is still 3 % low at 80 Hz (the 100 Hz
//! low-pass) and 8 % off in the 12.5 Hz a–v transition (tan warping of its 1/f tail).
//!
//! The design used here (after M. Vicanek, "Matched second order digital filters", 2016):
//! * poles by the matched z-transform z = e^{pT}: exact pole positions, so the resonances and
//!   the corner frequencies are where the analog ones are at any rate;
//! * zeros at s = 0 (the high-pass) go exactly to z = 1, and the gain is fitted to the analog
//!   magnitude at the section's corner frequency;
//! * any other numerator is fitted so that |H_d| equals |H_a| at three frequencies: DC, the
//!   section's corner frequency and Nyquist. |B(e^{jω})|² is linear in three parameters
//!   (B0 φ0 + B1 φ1 + B2 φ2 with φ1 = sin²(ω/2), φ0 = 1 − φ1, φ2 = 4 φ0 φ1), so the fit is a
//!   solve, and B(z) is recovered as its minimum-phase spectral factor.
//!
//! Matching at Nyquist is what keeps the 100 Hz band limit right at 500 Hz sampling: the
//! digital low-pass takes the analog's value at 250 Hz instead of the bilinear's zero.
//! When the corner frequency is at or above Nyquist (f2 = 100 Hz at fs ≤ 200 Hz) the middle
//! match point is moved to 0.8 × Nyquist, where φ2 is still well away from zero.

use super::{AnalogSection, Biquad};
use crate::complex::{unit, C64};
use std::f64::consts::PI;

/// Design one biquad for `sec` at sampling rate `fs` (Hz).
pub(crate) fn design_section(sec: &AnalogSection, fs: f64) -> Biquad {
    let t = 1.0 / fs;
    let a = match_poles(sec.d, t);
    let nyq = PI; // rad/sample
    let w_corner = corner_omega(sec) * t; // rad/sample
    let target2 = |w: f64| -> f64 {
        let ha = sec.eval(C64::new(0.0, w * fs)).norm_sqr();
        ha * poly_mag2(&[1.0, a[0], a[1]], w)
    };
    if sec.n[0] == 0.0 && sec.n[1] == 0.0 {
        // Double zero at DC: b = g (1 − z⁻¹)², |B|² = 16 g² sin⁴(ω/2); gain matched at the corner
        // (the high-pass corners are far below Nyquist at every supported rate).
        let wm = if w_corner < 0.9 * nyq { w_corner } else { 0.8 * nyq };
        let s = (wm / 2.0).sin();
        let g = (target2(wm) / (16.0 * s.powi(4))).sqrt();
        return Biquad { b: [g, -2.0 * g, g], a };
    }
    let wm = if w_corner < 0.9 * nyq { w_corner } else { 0.8 * nyq };
    three_point(sec, fs, a, wm)
}

fn three_point(sec: &AnalogSection, fs: f64, a: [f64; 2], wm: f64) -> Biquad {
    let target2 = |w: f64| -> f64 {
        let ha = sec.eval(C64::new(0.0, w * fs)).norm_sqr();
        ha * poly_mag2(&[1.0, a[0], a[1]], w)
    };
    let b0 = target2(0.0);
    let b1 = target2(PI);
    let phi1 = (wm / 2.0).sin().powi(2);
    let phi0 = 1.0 - phi1;
    let phi2 = 4.0 * phi0 * phi1;
    let b2 = (target2(wm) - b0 * phi0 - b1 * phi1) / phi2;
    Biquad { b: spectral_factor(b0, b1, b2), a }
}

/// The natural frequency of the section (rad/s): of the denominator, or of the numerator when
/// the denominator is constant.
fn corner_omega(sec: &AnalogSection) -> f64 {
    let q = |p: [f64; 3]| {
        if p[2] > 0.0 {
            (p[0] / p[2]).sqrt()
        } else if p[1] > 0.0 {
            p[0] / p[1]
        } else {
            0.0
        }
    };
    let w = q(sec.d);
    if w > 0.0 {
        w
    } else {
        q(sec.n)
    }
}

/// Denominator 1 + a1 z⁻¹ + a2 z⁻² with the roots e^{pT} of the analog poles p.
pub(crate) fn match_poles(d: [f64; 3], t: f64) -> [f64; 2] {
    let [d0, d1, d2] = d;
    if d2 == 0.0 {
        if d1 == 0.0 {
            return [0.0, 0.0];
        }
        // One real pole p = −d0/d1.
        return [-(-d0 / d1 * t).exp(), 0.0];
    }
    let disc = d1 * d1 - 4.0 * d2 * d0;
    if disc < 0.0 {
        let re = -d1 / (2.0 * d2);
        let im = (-disc).sqrt() / (2.0 * d2);
        let r = (re * t).exp();
        [-2.0 * r * (im * t).cos(), r * r]
    } else {
        let sq = disc.sqrt();
        let p1 = (-d1 + sq) / (2.0 * d2);
        let p2 = (-d1 - sq) / (2.0 * d2);
        [-((p1 * t).exp() + (p2 * t).exp()), ((p1 + p2) * t).exp()]
    }
}

/// |c0 + c1 z⁻¹ + c2 z⁻²|² at z = e^{jω}.
pub(crate) fn poly_mag2(c: &[f64; 3], w: f64) -> f64 {
    let z1 = unit(-w);
    let z2 = z1 * z1;
    (C64::new(c[0], 0.0) + z1 * c[1] + z2 * c[2]).norm_sqr()
}

/// The minimum-phase b with |B|² = B0 φ0 + B1 φ1 + B2 φ2.
fn spectral_factor(b0: f64, b1: f64, b2: f64) -> [f64; 3] {
    let w = b0.max(0.0).sqrt(); // b0 + b1 + b2
    let v = b1.max(0.0).sqrt(); // b0 − b1 + b2
    let s = 0.5 * (w + v); // b0 + b2
                           // b0·b2 = −B2/4; a negative discriminant means no real factor matches all three points
                           // exactly: keep DC and Nyquist exact and take the closest real factor.
    let disc = (s * s + b2).max(0.0).sqrt();
    let c0 = 0.5 * (s + disc);
    let c2 = s - c0;
    let c1 = 0.5 * (w - v);
    [c0, c1, c2]
}
