//! ISO 2631-5:2018, vertical multiple shocks: spinal response, acceleration dose D_z, daily
//! dose D_zd, daily compressive stress S_ed, the factor R and the probability of injury.
//!
//! **What is sourced and what is assumed.** We have not had the text of ISO 2631-5:2018.
//! The structure (linear seat-to-spine transfer function replacing the 2004 neural network
//! for z; dose over the positive response peaks with exponent 6; daily dose scaled by
//! (t_d/t_m)^⅙; S_ed = m_z·D_zd; R accumulated over the years of exposure against the
//! age-dependent ultimate strength; Weibull probability) follows the standard as summarised
//! in public sources. The *coefficients* — the transfer-function zero (34 rad/s, ζ 0.35) and
//! six poles, the dose factor 1.07, m_z = 0.029 MPa/(m/s²) (male), S_u = 6.75 − 0.052·age MPa,
//! S_stat = m_z·9.81, Weibull α = 1.613, β = 2.799 (male) — are taken from an open-source
//! implementation of the 2018 edition (phonometry, J. M. Requena Plens) and have **not** been
//! checked against the standard. Treat results as indicative.
//!
//! Differences from that implementation: the transfer function is applied as a streaming IIR
//! cascade (matched-pole biquads, as the weightings) instead of by FFT over the whole record,
//! so memory stays constant; the record must be conditioned (mean removed), as the standard
//! requires, because the response is unity at 0 Hz.

use crate::complex::C64;
use crate::error::{check_duration, check_rate, Iso2631Error};
use crate::weighting::Biquad;

/// Transfer-function zero (ω rad/s, ζ) — assumed, see module notes.
pub const TRANSFER_ZERO: (f64, f64) = (34.0, 0.35);
/// Transfer-function poles (ω rad/s, ζ) — assumed, see module notes.
pub const TRANSFER_POLES: [(f64, f64); 6] = [(31.0, 0.21), (230.0, 0.88), (260.0, 0.80), (320.0, 0.40), (380.0, 0.75), (420.0, 0.65)];
/// Dose amplitude factor of D_z — assumed.
pub const DOSE_FACTOR: f64 = 1.07;
/// Stress conversion m_z for men, MPa per m/s² — assumed.
pub const MZ_MALE: f64 = 0.029;
/// Age slope of the ultimate strength, MPa/year (men) — assumed.
pub const STRENGTH_AGE_SLOPE: f64 = 0.052;
/// Ultimate strength at age 0, MPa — assumed.
pub const STRENGTH_INTERCEPT: f64 = 6.75;
/// Weibull (α, β) of the probability of injury, men — assumed.
pub const WEIBULL: (f64, f64) = (1.613, 2.799);
/// Lowest sampling rate accepted, Hz: the fastest pole is 67 Hz; the 2004 edition asked for
/// at least 160 Hz.
pub const MIN_RATE_HZ: f64 = 160.0;

fn analog_sections() -> Vec<crate::weighting::AnalogSectionPub> {
    let q = |(w, z): (f64, f64)| [1.0, 2.0 * z / w, 1.0 / (w * w)];
    let mut v = Vec::new();
    for (i, p) in TRANSFER_POLES.iter().enumerate() {
        let n = if i == 0 { q(TRANSFER_ZERO) } else { [1.0, 0.0, 0.0] };
        v.push(crate::weighting::AnalogSectionPub { n, d: q(*p) });
    }
    v
}

/// The analog seat-to-spine transfer function at `f_hz` (Hz): (magnitude, phase rad).
pub fn transfer_response(f_hz: f64) -> (f64, f64) {
    let s = C64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
    let h = analog_sections().iter().fold(C64::new(1.0, 0.0), |acc, sec| acc * sec.eval(s));
    (h.norm(), h.arg())
}

/// Streaming spinal-response filter and positive-peak dose accumulator.
#[derive(Clone, Debug)]
pub struct SpinalDose {
    fs_hz: f64,
    sections: Vec<Biquad>,
    hist: Vec<[f64; 2]>,
    n: u64,
    in_peak: bool,
    peak: f64,
    sum6: f64,
    peaks: u64,
}

impl SpinalDose {
    /// A new accumulator at `fs_hz` (Hz, at least [`MIN_RATE_HZ`]).
    pub fn new(fs_hz: f64) -> Result<Self, Iso2631Error> {
        check_rate(fs_hz)?;
        if fs_hz < MIN_RATE_HZ {
            return Err(Iso2631Error::RateTooLow {
                weighting: "ISO 2631-5 spinal response".into(),
                fs_hz,
                min_hz: MIN_RATE_HZ,
                reason: "its fastest pole is at 67 Hz".into(),
            });
        }
        let sections: Vec<Biquad> = analog_sections().iter().map(|s| s.design(fs_hz)).collect();
        let hist = vec![[0.0; 2]; sections.len() + 1];
        Ok(SpinalDose { fs_hz, sections, hist, n: 0, in_peak: false, peak: 0.0, sum6: 0.0, peaks: 0 })
    }

    /// Digital response at `f_hz` (magnitude, phase rad).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let w = 2.0 * std::f64::consts::PI * f_hz / self.fs_hz;
        let h = self.sections.iter().fold(C64::new(1.0, 0.0), |acc, s| acc * s.response_at(w));
        (h.norm(), h.arg())
    }

    /// Adds a block of conditioned (zero-mean) seat z acceleration, m/s².
    pub fn push_block(&mut self, x: &[f64]) {
        for &v in x {
            let mut u = v;
            for (k, c) in self.sections.iter().enumerate() {
                let [x1, x2] = self.hist[k];
                let [y1, y2] = self.hist[k + 1];
                let y = c.b[0] * u + c.b[1] * x1 + c.b[2] * x2 - c.a[0] * y1 - c.a[1] * y2;
                self.hist[k] = [u, x1];
                u = y;
            }
            let last = self.sections.len();
            let [y1, _] = self.hist[last];
            self.hist[last] = [u, y1];
            // A peak is the maximum between two zero crossings; only positive ones count.
            if u > 0.0 {
                self.in_peak = true;
                self.peak = self.peak.max(u);
            } else if self.in_peak {
                self.close_peak();
            }
        }
        self.n += x.len() as u64;
    }

    fn close_peak(&mut self) {
        let p3 = self.peak * self.peak * self.peak;
        self.sum6 += p3 * p3;
        self.peaks += 1;
        self.in_peak = false;
        self.peak = 0.0;
    }

    /// The dose so far. Errors on an empty record.
    pub fn finish(&self) -> Result<ShockDose, Iso2631Error> {
        if self.n == 0 {
            return Err(Iso2631Error::EmptyRecord { file: "ISO 2631-5 input".into() });
        }
        let mut sum6 = self.sum6;
        let mut peaks = self.peaks;
        if self.in_peak {
            let p3 = self.peak.powi(3);
            sum6 += p3 * p3;
            peaks += 1;
        }
        Ok(ShockDose { duration_s: self.n as f64 / self.fs_hz, dz: DOSE_FACTOR * sum6.powf(1.0 / 6.0), peaks })
    }
}

/// The acceleration dose of a measurement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ShockDose {
    /// Measurement duration t_m, s.
    pub duration_s: f64,
    /// D_z = 1.07·(Σ A_zi⁶)^⅙, m/s².
    pub dz: f64,
    /// Number of positive response peaks.
    pub peaks: u64,
}

impl ShockDose {
    /// Daily dose D_zd = D_z·(t_d/t_m)^⅙, m/s², for `daily_s` (s) of exposure.
    pub fn daily(&self, daily_s: f64) -> Result<f64, Iso2631Error> {
        check_duration("daily exposure", daily_s)?;
        if !(self.duration_s > 0.0) {
            return Err(Iso2631Error::invalid("measurement duration", "must be positive"));
        }
        Ok(self.dz * (daily_s / self.duration_s).powf(1.0 / 6.0))
    }
}

/// Daily compressive stress S_ed = m_z·D_zd, MPa.
pub fn daily_stress(dzd: f64) -> f64 {
    MZ_MALE * dzd
}

/// R = [Σ_{i=0}^{n−1} (S_ed·N^⅙ / (S_u(b+i) − S_stat))⁶]^⅙ for a start age `b` (years),
/// `years` of exposure and `days_per_year` days a year. Errors when the model runs out of
/// strength (S_u − S_stat ≤ 0) or on invalid arguments.
pub fn r_factor(sed_mpa: f64, start_age: f64, years: u32, days_per_year: f64) -> Result<f64, Iso2631Error> {
    if years == 0 || !(days_per_year > 0.0) || !start_age.is_finite() || !sed_mpa.is_finite() {
        return Err(Iso2631Error::invalid("R factor input", "years and days per year must be positive, values finite"));
    }
    let s_stat = MZ_MALE * 9.81;
    let num = sed_mpa * days_per_year.powf(1.0 / 6.0);
    let mut s = 0.0;
    for i in 0..years {
        let su = STRENGTH_INTERCEPT - STRENGTH_AGE_SLOPE * (start_age + i as f64) - s_stat;
        if su <= 0.0 {
            return Err(Iso2631Error::invalid("R factor input", "the age range exceeds the model's validity (no strength left)"));
        }
        s += (num / su).powi(6);
    }
    Ok(s.powf(1.0 / 6.0))
}

/// Probability of lumbar injury P = 1 − exp(−(R/α)^β) (0…1).
pub fn injury_probability(r: f64) -> f64 {
    let (a, b) = WEIBULL;
    1.0 - (-(r.max(0.0) / a).powf(b)).exp()
}
