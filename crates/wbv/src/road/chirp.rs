//! Swept sine (chirp) along distance: the spatial frequency rises linearly from 1/λ_from to
//! 1/λ_to over a length D, so at speed v the excitation sweeps v/λ_from → v/λ_to Hz.

use super::profile::Profile;
use super::RoadError;
use crate::model::Track;
use std::f64::consts::PI;

/// h(s) = A·sin(Φ(s) + φ_track), Φ(s) = 2π(n₁ s + (n₂ − n₁) s²/(2D)) on 0 ≤ s ≤ D; before 0 the
/// frequency stays n₁ and after D it stays n₂ (the phase and slope are continuous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChirpProfile {
    /// Amplitude A, m.
    pub amplitude_m: f64,
    /// Wavelength at the start, m.
    pub from_wavelength_m: f64,
    /// Wavelength at the end of the sweep, m.
    pub to_wavelength_m: f64,
    /// Length of the sweep D, m.
    pub length_m: f64,
    /// Phase of the right track relative to the left, rad.
    pub right_phase_rad: f64,
}

impl ChirpProfile {
    /// Checks the numbers, naming the one at fault.
    pub fn check(&self) -> std::result::Result<(), RoadError> {
        for (what, v) in [("from", self.from_wavelength_m), ("to", self.to_wavelength_m), ("length", self.length_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(RoadError::range(format!("chirp: {what}"), "be positive and finite", format!("{v} m")));
            }
        }
        if !(self.amplitude_m.is_finite() && self.amplitude_m >= 0.0) {
            return Err(RoadError::range("chirp: amplitude", "be non-negative and finite", format!("{} m", self.amplitude_m)));
        }
        Ok(())
    }

    /// Phase Φ(s), rad, and spatial frequency dΦ/ds / 2π, cycles/m.
    fn phase(&self, s: f64) -> (f64, f64) {
        let (n1, n2, d) = (1.0 / self.from_wavelength_m, 1.0 / self.to_wavelength_m, self.length_m);
        if s <= 0.0 {
            (2.0 * PI * n1 * s, n1)
        } else if s <= d {
            (2.0 * PI * (n1 * s + (n2 - n1) * s * s / (2.0 * d)), n1 + (n2 - n1) * s / d)
        } else {
            (2.0 * PI * (n1 * d + (n2 - n1) * d / 2.0 + n2 * (s - d)), n2)
        }
    }
}

impl Profile for ChirpProfile {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        let ph = if track == Track::Right { self.right_phase_rad } else { 0.0 };
        for (i, (hi, si)) in h.iter_mut().zip(slope.iter_mut()).enumerate() {
            let (phi, n) = self.phase(s0 + i as f64 * ds);
            let (s, c) = (phi + ph).sin_cos();
            *hi = self.amplitude_m * s;
            *si = self.amplitude_m * 2.0 * PI * n * c;
        }
    }

    fn describe(&self) -> String {
        format!("chirp: amplitude {} m, wavelength {} m → {} m over {} m", self.amplitude_m, self.from_wavelength_m, self.to_wavelength_m, self.length_m)
    }
}
