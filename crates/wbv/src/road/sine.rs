//! Sinusoidal field profile: h(s) = A·sin(2π s/λ + φ_track), the paper's excitation.

use super::RoadError;
use super::{contact_delays, RoadInput};
use crate::error::Result;
use crate::model::{Model, Track};
use std::f64::consts::PI;

/// A sinusoidal road, as the user gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineSpec {
    /// Amplitude A, m.
    pub amplitude_m: f64,
    /// Wavelength λ, m.
    pub wavelength_m: f64,
    /// Speed v, m/s; the excitation frequency is v/λ.
    pub speed_mps: f64,
    /// Phase of the right track relative to the left, rad (0: identical tracks, no roll input).
    pub right_phase_rad: f64,
}

impl SineSpec {
    /// The default excitation of docs/models.md §6, wbv's choice (the paper gives none):
    /// A = 0.025 m, λ = 1.0 m, v = 2.0 m/s, i.e. 2 Hz.
    pub const PAPER_DEFAULT: SineSpec = SineSpec { amplitude_m: 0.025, wavelength_m: 1.0, speed_mps: 2.0, right_phase_rad: 0.0 };

    /// Excitation frequency v/λ, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.speed_mps / self.wavelength_m
    }
}

/// u_j(t) = A·sin(ω(t − τ_j) + φ_j), all contacts from t = 0 with the state at rest: the
/// paper's form (front A·sin ωt, rear A·sin(ωt − α), α = ωL/v).
#[derive(Debug, Clone)]
pub struct SineRoad {
    spec: SineSpec,
    omega: f64,
    /// Phase of each contact, rad: −ω τ_j + φ_track.
    phase: Vec<f64>,
    /// sin and cos of ω·i·dt for i within a block, for the dt they were made for.
    table: SinCosTable,
}

impl SineRoad {
    /// Builds the road for a model's contacts.
    pub fn new(model: &Model, spec: SineSpec) -> Result<SineRoad> {
        for (what, v, unit) in [("amplitude", spec.amplitude_m, "m"), ("wavelength", spec.wavelength_m, "m"), ("speed", spec.speed_mps, "m/s")] {
            let ok = if what == "amplitude" { v.is_finite() && v >= 0.0 } else { v.is_finite() && v > 0.0 };
            if !ok {
                return Err(
                    RoadError::range(what, if what == "amplitude" { "be non-negative and finite" } else { "be positive and finite" }, format!("{v} {unit}")).into()
                );
            }
        }
        if !spec.right_phase_rad.is_finite() {
            return Err(RoadError::range("right-track phase", "be finite", format!("{} rad", spec.right_phase_rad)).into());
        }
        let omega = 2.0 * PI * spec.frequency_hz();
        let delays = contact_delays(model, spec.speed_mps)?;
        let phase = model.contacts.iter().zip(&delays).map(|(c, tau)| -omega * tau + if c.track == Track::Right { spec.right_phase_rad } else { 0.0 }).collect();
        Ok(SineRoad { spec, omega, phase, table: SinCosTable::default() })
    }

    /// The spec it was built from.
    pub fn spec(&self) -> SineSpec {
        self.spec
    }

    /// Phase of each contact, rad.
    pub fn phases(&self) -> &[f64] {
        &self.phase
    }

    /// Angular frequency, rad/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }
}

impl RoadInput for SineRoad {
    fn contacts(&self) -> usize {
        self.phase.len()
    }

    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        let a = self.spec.amplitude_m;
        // sin(α + ωih) = sin α·cos ωih + cos α·sin ωih with a table of the second factors:
        // exact to rounding, no dependency between samples, so the loop vectorises.
        if self.table.dt != dt || self.table.sin.len() < len {
            let (sin, cos) = (0..len.max(1025)).map(|i| (self.omega * i as f64 * dt).sin_cos()).unzip();
            self.table = SinCosTable { dt, sin, cos };
        }
        let (ts, tc) = (&self.table.sin[..len], &self.table.cos[..len]);
        for (j, &ph) in self.phase.iter().enumerate() {
            let (s0, c0) = (self.omega * k0 as f64 * dt + ph).sin_cos();
            let (uj, vj) = (&mut u[j * len..(j + 1) * len], &mut udot[j * len..(j + 1) * len]);
            let aw = a * self.omega;
            shifted_sine(crate::cpu::selected_path(), a, aw, s0, c0, ts, tc, uj, vj);
        }
    }

    fn describe(&self) -> String {
        format!(
            "sinusoidal profile: amplitude {} m, wavelength {} m, speed {} m/s ({} Hz), right track phase {}°",
            self.spec.amplitude_m,
            self.spec.wavelength_m,
            self.spec.speed_mps,
            self.spec.frequency_hz(),
            self.spec.right_phase_rad.to_degrees()
        )
    }
}

crate::cpu::multiversion! {
    /// u_i = a·sin(α + ωih), u̇_i = aω·cos(α + ωih) from s0 = sin α, c0 = cos α and the
    /// tables ts, tc of sin ωih, cos ωih.
    #[allow(clippy::too_many_arguments)]
    fn shifted_sine(a: f64, aw: f64, s0: f64, c0: f64, ts: &[f64], tc: &[f64], u: &mut [f64], udot: &mut [f64]) -> () {
        for (((ui, vi), &si), &ci) in u.iter_mut().zip(udot.iter_mut()).zip(ts).zip(tc) {
            *ui = a * (s0 * ci + c0 * si);
            *vi = aw * (c0 * ci - s0 * si);
        }
    }
}

/// sin and cos of ω·i·dt, i = 0, 1, …
#[derive(Debug, Clone, Default)]
struct SinCosTable {
    dt: f64,
    sin: Vec<f64>,
    cos: Vec<f64>,
}

/// One sinusoid as a profile of distance: h(s) = A·sin(2π s/λ + φ_track). Several of them
/// added ([`super::profile::SumProfile`]) make a sum of sines; with one it equals [`SineRoad`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineProfile {
    /// Amplitude A, m.
    pub amplitude_m: f64,
    /// Wavelength λ, m.
    pub wavelength_m: f64,
    /// Phase of the left track, rad.
    pub left_phase_rad: f64,
    /// Phase of the right track, rad.
    pub right_phase_rad: f64,
}

impl SineProfile {
    /// The inline road form with every parameter written out, phases in degrees:
    /// `sine:amplitude=A,wavelength=L,phase=P,right_phase=R`.
    pub fn canonical(&self) -> String {
        format!(
            "sine:amplitude={},wavelength={},phase={},right_phase={}",
            self.amplitude_m,
            self.wavelength_m,
            self.left_phase_rad.to_degrees(),
            self.right_phase_rad.to_degrees()
        )
    }

    /// This profile driven at `speed_mps` in the paper's sine form: the right track's phase
    /// relative to the left (the left track's own phase only moves the time origin).
    pub fn at_speed(&self, speed_mps: f64) -> SineSpec {
        SineSpec { amplitude_m: self.amplitude_m, wavelength_m: self.wavelength_m, speed_mps, right_phase_rad: self.right_phase_rad - self.left_phase_rad }
    }

    /// Checks the numbers, naming the one at fault.
    pub fn check(&self) -> std::result::Result<(), RoadError> {
        if !(self.amplitude_m.is_finite() && self.amplitude_m >= 0.0) {
            return Err(RoadError::range("sine: amplitude", "be non-negative and finite", format!("{} m", self.amplitude_m)));
        }
        if !(self.wavelength_m.is_finite() && self.wavelength_m > 0.0) {
            return Err(RoadError::range("sine: wavelength", "be positive and finite", format!("{} m", self.wavelength_m)));
        }
        if !(self.left_phase_rad.is_finite() && self.right_phase_rad.is_finite()) {
            return Err(RoadError::Rule { what: "sine: phases", rule: "be finite" });
        }
        Ok(())
    }
}

impl super::profile::Profile for SineProfile {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        let k = 2.0 * PI / self.wavelength_m;
        let ph = if track == Track::Right { self.right_phase_rad } else { self.left_phase_rad };
        // Rotation by k·ds per sample: one sin_cos per block, exact to rounding over a block.
        let (mut s, mut c) = (k * s0 + ph).sin_cos();
        let (rs, rc) = (k * ds).sin_cos();
        for (hi, si) in h.iter_mut().zip(slope.iter_mut()) {
            *hi = self.amplitude_m * s;
            *si = self.amplitude_m * k * c;
            (s, c) = (s * rc + c * rs, c * rc - s * rs);
        }
    }

    fn describe(&self) -> String {
        format!(
            "sine: amplitude {} m, wavelength {} m, right track phase {}°",
            self.amplitude_m,
            self.wavelength_m,
            (self.right_phase_rad - self.left_phase_rad).to_degrees()
        )
    }
}
