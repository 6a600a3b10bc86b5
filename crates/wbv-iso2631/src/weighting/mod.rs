//! ISO 8041-1 / ISO 2631-1 Annex A frequency weightings.
//!
//! The analog definition H(s) = K·Hh·Hl·Ht·Hs (high-pass and low-pass band limits, the
//! acceleration–velocity transition and the upward step) is the reference, given once here as
//! [`Weighting::analog_sections`]; [`DigitalWeighting`] is its streaming biquad realisation,
//! fitted to that definition in magnitude and phase, and [`bands`] the one-third-octave band
//! method. The design and its limits are described in `docs/weighting.md`.

pub mod bands;
mod design;
mod digital;
mod fit;
mod stored;
pub mod tolerance;

pub use digital::{Biquad, DigitalWeighting};

use crate::complex::C64;
use crate::error::Iso2631Error;
use std::f64::consts::{PI, SQRT_2};
use std::fmt;
use std::str::FromStr;

/// A frequency weighting of ISO 8041-1 (whole-body Wb…Wm, hand-arm Wh).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub enum Weighting {
    /// Vertical, BS 6841 / ISO 2631-4 (rail comfort).
    Wb,
    /// Seat-back x (ISO 2631-1 Table 2).
    Wc,
    /// Horizontal x, y (seated, standing, recumbent).
    Wd,
    /// Rotational rx, ry, rz (seat).
    We,
    /// Motion sickness, vertical (0.1–0.5 Hz).
    Wf,
    /// Hand-arm (ISO 5349-1).
    Wh,
    /// Recumbent, vertical under the head.
    Wj,
    /// Vertical z (seated, standing, recumbent pelvis).
    Wk,
    /// Buildings, all axes (ISO 2631-2:2003).
    Wm,
}

/// The analog parameters of one weighting (ISO 8041-1 Table 3 / ISO 2631-1 Tables 3, 4).
/// Frequencies in Hz; `f64::INFINITY` removes the stage or term, as 'inf' does in the tables.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct WeightingParams {
    /// High-pass band limit, Hz.
    pub f1: f64,
    /// Its quality factor.
    pub q1: f64,
    /// Low-pass band limit, Hz.
    pub f2: f64,
    /// Its quality factor.
    pub q2: f64,
    /// Acceleration–velocity transition: numerator corner, Hz.
    pub f3: f64,
    /// Acceleration–velocity transition: denominator corner, Hz.
    pub f4: f64,
    /// Its quality factor.
    pub q4: f64,
    /// Upward step: numerator corner, Hz.
    pub f5: f64,
    /// Its quality factor.
    pub q5: f64,
    /// Upward step: denominator corner, Hz.
    pub f6: f64,
    /// Its quality factor.
    pub q6: f64,
    /// Gain K (dimensionless).
    pub k: f64,
}

const INF: f64 = f64::INFINITY;
const Q_BW: f64 = 1.0 / SQRT_2;

/// One second-order factor of an analog weighting, (n0 + n1 s + n2 s²)/(d0 + d1 s + d2 s²) with
/// s in rad/s (coefficients in ascending powers of s; dimensionless overall, so n_k and d_k are
/// in s^k). The single definition of the ISO 8041-1 sections that every other part of the
/// project (the digital filters, the `wbv` state-space weighting) builds on.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AnalogSection {
    /// Numerator n0, n1, n2 (ascending powers of s).
    pub n: [f64; 3],
    /// Denominator d0, d1, d2 (ascending powers of s).
    pub d: [f64; 3],
}

impl AnalogSection {
    /// The factor's value at the complex frequency `s` (rad/s), dimensionless.
    pub fn eval(&self, s: num_complex::Complex64) -> num_complex::Complex64 {
        let num = C64::new(self.n[0], 0.0) + s * (self.n[1] + s * self.n[2]);
        let den = C64::new(self.d[0], 0.0) + s * (self.d[1] + s * self.d[2]);
        num / den
    }

    /// A quadratic 1 + s/(Qω) + s²/ω² in s (rad/s), or 1 when the corner is infinite.
    fn quadratic(f_hz: f64, q: f64) -> [f64; 3] {
        if f_hz.is_infinite() {
            [1.0, 0.0, 0.0]
        } else {
            let w = 2.0 * PI * f_hz;
            [1.0, 1.0 / (q * w), 1.0 / (w * w)]
        }
    }
}

impl Weighting {
    /// All nine weightings, in alphabetical order.
    pub const ALL: [Weighting; 9] =
        [Weighting::Wb, Weighting::Wc, Weighting::Wd, Weighting::We, Weighting::Wf, Weighting::Wh, Weighting::Wj, Weighting::Wk, Weighting::Wm];

    /// The name as printed in the standards ("Wk").
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wb => "Wb",
            Weighting::Wc => "Wc",
            Weighting::Wd => "Wd",
            Weighting::We => "We",
            Weighting::Wf => "Wf",
            Weighting::Wh => "Wh",
            Weighting::Wj => "Wj",
            Weighting::Wk => "Wk",
            Weighting::Wm => "Wm",
        }
    }

    /// The analog parameters, as in `iso8041/filter_parameters.csv` (ISO 8041-1 Table 3).
    pub fn params(self) -> WeightingParams {
        let p = |f1, f2, f3, f4, q4, f5, q5, f6, q6, k| WeightingParams { f1, q1: Q_BW, f2, q2: Q_BW, f3, f4, q4, f5, q5, f6, q6, k };
        match self {
            Weighting::Wk => p(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
            Weighting::Wd => p(0.4, 100.0, 2.0, 2.0, 0.63, INF, 0.0, INF, 0.0, 1.0),
            Weighting::Wf => p(0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.1, 0.80, 1.0),
            Weighting::Wc => p(0.4, 100.0, 8.0, 8.0, 0.63, INF, 0.0, INF, 0.0, 1.0),
            Weighting::We => p(0.4, 100.0, 1.0, 1.0, 0.63, INF, 0.0, INF, 0.0, 1.0),
            Weighting::Wj => p(0.4, 100.0, INF, INF, 0.0, 3.75, 0.91, 5.32, 0.91, 1.0),
            Weighting::Wb => p(0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
            Weighting::Wm => p(0.794328, 100.0, 5.68411, 5.68411, 0.5, INF, 0.0, INF, 0.0, 1.0),
            Weighting::Wh => p(6.30957, 1258.93, 15.9155, 15.9155, 0.64, INF, 0.0, INF, 0.0, 1.0),
        }
    }

    /// The factors of H(s) = K·Hh·Hl·Ht·Hs (ISO 8041-1 eq. for the band limits, the a–v
    /// transition and the upward step, in that order) and the gain K. Stages that the
    /// weighting removes ('inf' in Table 3) are left out, so the digital cascade has no
    /// identity sections to spend time on:
    /// Hh = (s²/ω1²)/(1 + s/(Q1ω1) + s²/ω1²), Hl = 1/(1 + s/(Q2ω2) + s²/ω2²),
    /// Ht = (1 + s/ω3)/(1 + s/(Q4ω4) + s²/ω4²), Hs = (ω5/ω6)²(1 + s/(Q5ω5) + s²/ω5²)/(1 + s/(Q6ω6) + s²/ω6²).
    pub fn analog_sections(self) -> (Vec<AnalogSection>, f64) {
        let p = self.params();
        let mut secs = Vec::with_capacity(4);
        // Hh = s²/ω1² / (1 + s/(Q1ω1) + s²/ω1²)
        let w1 = 2.0 * PI * p.f1;
        secs.push(AnalogSection { n: [0.0, 0.0, 1.0 / (w1 * w1)], d: AnalogSection::quadratic(p.f1, p.q1) });
        secs.push(AnalogSection { n: [1.0, 0.0, 0.0], d: AnalogSection::quadratic(p.f2, p.q2) });
        if p.f3.is_finite() || p.f4.is_finite() {
            let n = if p.f3.is_finite() { [1.0, 1.0 / (2.0 * PI * p.f3), 0.0] } else { [1.0, 0.0, 0.0] };
            secs.push(AnalogSection { n, d: AnalogSection::quadratic(p.f4, p.q4) });
        }
        if p.f5.is_finite() && p.f6.is_finite() {
            let r = (p.f5 / p.f6) * (p.f5 / p.f6);
            let n = AnalogSection::quadratic(p.f5, p.q5).map(|c| c * r);
            secs.push(AnalogSection { n, d: AnalogSection::quadratic(p.f6, p.q6) });
        }
        (secs, p.k)
    }

    /// The analog response at `f_hz` (Hz): magnitude (dimensionless; the weighting factor of
    /// ISO 8041-1 Annex B) and phase (rad, principal value in (−π, π]).
    pub fn analog_response(self, f_hz: f64) -> (f64, f64) {
        let h = self.analog_complex(f_hz);
        (h.norm(), h.arg())
    }

    pub(crate) fn analog_complex(self, f_hz: f64) -> C64 {
        let (secs, k) = self.analog_sections();
        let s = C64::new(0.0, 2.0 * PI * f_hz);
        secs.iter().fold(C64::new(k, 0.0), |acc, sec| acc * sec.eval(s))
    }

    /// The lowest sampling rate (Hz) that [`DigitalWeighting`] supports: the lowest rate, rounded
    /// up, from which every higher rate meets the ISO 8041-1 magnitude tolerance over the whole
    /// part of the tolerance band below Nyquist (inner and outer, checked densely, not only at
    /// the one-third-octave centres) and the phase tolerance of [`tolerance`] over the inner
    /// band, which must lie below Nyquist entirely. Found by `tolerance::scan_min_rate` (see the
    /// `scan_rates` example); the test suite checks that this rate passes, that 5 % below it
    /// fails, and that rates above it pass. Below it [`DigitalWeighting::new`] refuses.
    /// The whole tolerance band (up to f2·10^0.2) lies below Nyquist only from
    /// [`Self::full_band_rate_hz`] on.
    pub fn min_sample_rate_hz(self) -> f64 {
        match self {
            Weighting::Wb => MIN_RATES[0],
            Weighting::Wc => MIN_RATES[1],
            Weighting::Wd => MIN_RATES[2],
            Weighting::We => MIN_RATES[3],
            Weighting::Wf => MIN_RATES[4],
            Weighting::Wh => MIN_RATES[5],
            Weighting::Wj => MIN_RATES[6],
            Weighting::Wk => MIN_RATES[7],
            Weighting::Wm => MIN_RATES[8],
        }
    }

    /// The sampling rate (Hz) from which the whole ISO 8041-1 tolerance band, up to its upper
    /// end f2·10^0.2, lies below Nyquist: 2·f2·10^0.2 (317 Hz for the whole-body weightings).
    /// Between [`Self::min_sample_rate_hz`] and this rate the top of the outer band is cut off
    /// by Nyquist.
    pub fn full_band_rate_hz(self) -> f64 {
        2.0 * tolerance::tolerance_bands_hz(self).1 .1
    }

    /// The nominal band of the weighting (Hz): f1 and f2 of the band-limiting filters.
    pub fn band_limits_hz(self) -> (f64, f64) {
        let p = self.params();
        (p.f1, p.f2)
    }
}

/// Lowest supported rates, Hz, in the order of [`Weighting::ALL`].
const MIN_RATES: [f64; 9] = [180.0, 180.0, 180.0, 180.0, 0.97, 2250.0, 225.0, 180.0, 180.0];

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Weighting {
    type Err = Iso2631Error;

    /// Case-insensitive: "Wk", "wk", "WK".
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Weighting::ALL
            .iter()
            .copied()
            .find(|w| w.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| Iso2631Error::UnknownWeighting { name: s.to_string(), known: Weighting::ALL.iter().map(|w| w.name()).collect::<Vec<_>>().join(", ") })
    }
}
