//! Clause 5: the spinal response of a record, its acceleration dose D_z (Formula 3) and the
//! daily dose D_zd (Formulae 4 and 5).

use super::filter::SpinalFilter;
use super::{DOSE_FACTOR, GRAVITY_M_S2, MAX_PEAK_M_S2, MIN_RATE_HZ};
use crate::error::{check_duration, check_rate, Iso2631Error};

/// Streaming spinal response (Formula 2) and positive-peak dose accumulator (Formula 3) of the
/// seat's vertical acceleration, in constant memory.
///
/// **Conditioning.** H(0) = 1, so a constant in the record (gravity on a DC-coupled sensor, an
/// offset) passes into the response and shifts every peak: the standard's input is the
/// conditioned (zero-mean) record. A streaming caller therefore makes two passes: the first
/// gives the record's mean, the second feeds the samples to `SpinalDose::new(fs)?
/// .with_offset(mean)?`, which subtracts it. The dose is then independent of any constant added
/// to the record (to rounding). In one pass without the offset the dose is that of the record
/// as given, and [`ShockDose::notes`] says how far its mean was from zero and what that does to
/// the dose.
///
/// The filter starts in the steady state of the first (offset-removed) sample, as if the record
/// had held that value for ever, so a record that does not start at zero gives no start-up
/// transient.
#[derive(Clone, Debug)]
pub struct SpinalDose {
    fs_hz: f64,
    offset: f64,
    filter: SpinalFilter,
    n: u64,
    in_peak: bool,
    peak: f64,
    sum6: f64,
    peaks: u64,
    largest: f64,
    /// Σ and max |·| of the conditioned input; the first non-finite sample (index, value).
    sum_in: f64,
    max_in: f64,
    bad: Option<(u64, f64)>,
}

impl SpinalDose {
    /// A new accumulator at `fs_hz` (Hz, at least [`MIN_RATE_HZ`]), offset 0.
    pub fn new(fs_hz: f64) -> Result<Self, Iso2631Error> {
        check_rate(fs_hz)?;
        if fs_hz < MIN_RATE_HZ {
            return Err(Iso2631Error::RateTooLow {
                weighting: "ISO 2631-5 spinal response".into(),
                fs_hz,
                min_hz: MIN_RATE_HZ,
                reason: "the standard's measurement bandwidth reaches 80 Hz, so the Nyquist frequency must too".into(),
            });
        }
        Ok(SpinalDose {
            fs_hz,
            offset: 0.0,
            filter: SpinalFilter::new(fs_hz),
            n: 0,
            in_peak: false,
            peak: 0.0,
            sum6: 0.0,
            peaks: 0,
            largest: 0.0,
            sum_in: 0.0,
            max_in: 0.0,
            bad: None,
        })
    }

    /// The same accumulator subtracting `offset_m_s2` (m/s²) from every sample: the record's mean,
    /// from a first pass, conditions the record as the standard requires. Set it before the
    /// first sample; errors when it is not finite.
    pub fn with_offset(mut self, offset_m_s2: f64) -> Result<Self, Iso2631Error> {
        if !offset_m_s2.is_finite() {
            return Err(Iso2631Error::invalid("ISO 2631-5 offset", format!("must be a finite acceleration in m/s²; got {offset_m_s2}")));
        }
        self.offset = offset_m_s2;
        Ok(self)
    }

    /// Sampling rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The offset subtracted from every sample, m/s².
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// Digital response at `f_hz` (magnitude, phase rad).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let h = self.filter.response_at(2.0 * std::f64::consts::PI * f_hz / self.fs_hz);
        (h.norm(), h.arg())
    }

    /// Adds a block of seat z acceleration, m/s² (the offset is subtracted here). A non-finite
    /// sample is remembered and makes [`finish`](Self::finish) fail; it is not filtered.
    pub fn push_block(&mut self, x: &[f64]) {
        for (i, &v) in x.iter().enumerate() {
            if !v.is_finite() {
                if self.bad.is_none() {
                    self.bad = Some((self.n + i as u64, v));
                }
                continue;
            }
            let c = v - self.offset;
            self.sum_in += c;
            self.max_in = self.max_in.max(c.abs());
            let u = self.filter.step(c);
            // A peak is the maximum between two zero crossings; only positive ones count.
            if u > 0.0 {
                self.in_peak = true;
                self.peak = self.peak.max(u);
            } else if self.in_peak {
                let p = self.peak;
                self.close(p);
            }
        }
        self.n += x.len() as u64;
    }

    fn close(&mut self, p: f64) {
        let p3 = p * p * p;
        self.sum6 += p3 * p3;
        self.peaks += 1;
        self.largest = self.largest.max(p);
        self.in_peak = false;
        self.peak = 0.0;
    }

    /// The dose so far (a peak still open at the end counts). Errors on an empty record or one
    /// with a non-finite sample.
    pub fn finish(&self) -> Result<ShockDose, Iso2631Error> {
        if let Some((i, v)) = self.bad {
            return Err(Iso2631Error::NonFinite { file: "ISO 2631-5 input".into(), line: i + 1, column: "z".into(), value: v.to_string() });
        }
        if self.n == 0 {
            return Err(Iso2631Error::EmptyRecord { file: "ISO 2631-5 input".into() });
        }
        let mut acc = self.clone();
        if acc.in_peak {
            let p = acc.peak;
            acc.close(p);
        }
        let residual_mean = acc.sum_in / acc.n as f64;
        let mut d = ShockDose {
            duration_s: acc.n as f64 / acc.fs_hz,
            dz: DOSE_FACTOR * acc.sum6.powf(1.0 / 6.0),
            peaks: acc.peaks,
            largest_peak_m_s2: acc.largest,
            input_peak_m_s2: Some(acc.max_in),
            offset_m_s2: acc.offset,
            residual_mean_m_s2: residual_mean,
            notes: Vec::new(),
        };
        d.notes = d.applicability_notes();
        Ok(d)
    }
}

/// The acceleration dose of one measurement (clause 5.3).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ShockDose {
    /// Measurement duration t_m, s.
    pub duration_s: f64,
    /// D_z = 1.07·(Σ A_zi⁶)^⅙, m/s² (Formula 3).
    pub dz: f64,
    /// Number of positive response peaks A_zi.
    pub peaks: u64,
    /// Largest response peak, m/s².
    pub largest_peak_m_s2: f64,
    /// Largest |a_z| of the conditioned (offset-removed) seat acceleration, m/s²; the method
    /// applies up to [`MAX_PEAK_M_S2`]. `None` for a dose made from peaks.
    pub input_peak_m_s2: Option<f64>,
    /// The offset subtracted from the record, m/s².
    pub offset_m_s2: f64,
    /// Mean of the record after the offset, m/s²: zero for a conditioned record.
    pub residual_mean_m_s2: f64,
    /// Where the record lies outside what the method applies to, in plain language.
    pub notes: Vec<String>,
}

impl ShockDose {
    /// A dose from response peaks A_zi (m/s²) already known, over `duration_s` (s) of
    /// measurement: how Annex C states its example.
    pub fn from_peaks(peaks: &[f64], duration_s: f64) -> Result<Self, Iso2631Error> {
        check_duration("ISO 2631-5 measurement duration", duration_s)?;
        if let Some(p) = peaks.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
            return Err(Iso2631Error::invalid("ISO 2631-5 response peak", format!("must be a finite positive acceleration in m/s²; got {p}")));
        }
        Ok(ShockDose {
            duration_s,
            dz: dose_from_peaks(peaks),
            peaks: peaks.len() as u64,
            largest_peak_m_s2: peaks.iter().fold(0.0, |a: f64, &b| a.max(b)),
            input_peak_m_s2: None,
            offset_m_s2: 0.0,
            residual_mean_m_s2: 0.0,
            notes: Vec::new(),
        })
    }

    /// Daily dose D_zd = D_z·(t_d/t_m)^⅙, m/s², for `daily_s` (s) of exposure a day (Formula 4).
    pub fn daily(&self, daily_s: f64) -> Result<f64, Iso2631Error> {
        daily_dose(&[self.condition(daily_s)])
    }

    /// This measurement as one daily condition of Formula 5, for `daily_s` (s) a day.
    pub fn condition(&self, daily_s: f64) -> DailyCondition {
        DailyCondition { dz: self.dz, measured_s: self.duration_s, daily_s }
    }

    /// The applicability limits that the record itself shows (see the module notes).
    fn applicability_notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        let m = self.residual_mean_m_s2;
        // A constant δ in the input shifts the steady response, hence every peak, by δ: the
        // dose moves by about δ relative to the largest peak. 0.1 % is the tolerance.
        let effect = if self.largest_peak_m_s2 > 0.0 { m.abs() / self.largest_peak_m_s2 } else { f64::INFINITY };
        if m != 0.0 && effect > 1e-3 {
            let gravity = ((m.abs() - GRAVITY_M_S2) / GRAVITY_M_S2).abs() < 0.05;
            notes.push(format!(
                "ISO 2631-5 needs a conditioned (zero-mean) record, and this one's mean is {m:.4} m/s²{}: it shifts every spinal \
                 response peak by about as much ({:.1} % of the largest, {:.3} m/s²). Give the record's mean as the offset \
                 (a second pass) for the standard's dose.",
                if gravity { " (gravity: the sensor is DC-coupled)" } else { "" },
                100.0 * effect.min(9.99),
                self.largest_peak_m_s2
            ));
        }
        if let Some(peak) = self.input_peak_m_s2.filter(|&p| p > MAX_PEAK_M_S2) {
            notes.push(format!(
                "The seat acceleration reaches {:.1} m/s² ({:.1} g), beyond the {MAX_PEAK_M_S2} m/s² (14 g) that ISO 2631-5:2018 \
                 applies to (its scope); the spine is close to its physical limit there.",
                peak,
                peak / GRAVITY_M_S2
            ));
        }
        if self.peaks == 0 {
            notes.push("The spinal response has no positive peak: the dose is zero.".into());
        }
        notes
    }
}

/// D_z = 1.07·(Σ A_zi⁶)^⅙ (m/s²) of positive response peaks A_zi (m/s²), Formula 3.
pub fn dose_from_peaks(peaks: &[f64]) -> f64 {
    DOSE_FACTOR * peaks.iter().map(|p| p.powi(6)).sum::<f64>().powf(1.0 / 6.0)
}

/// One daily exposure condition j of Formula 5: a measured dose and its durations.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DailyCondition {
    /// Acceleration dose D_zj measured in this condition, m/s².
    pub dz: f64,
    /// Measurement duration t_mj, s.
    pub measured_s: f64,
    /// Daily exposure duration t_dj in this condition, s.
    pub daily_s: f64,
}

/// Daily dose over several conditions, Formula 5: D_zd = [Σ_j D_zj⁶·t_dj/t_mj]^⅙, m/s².
/// With one condition it is Formula 4, D_z·(t_d/t_m)^⅙. Errors on an empty list or a value
/// that is negative or not finite (a zero measurement duration included).
pub fn daily_dose(conditions: &[DailyCondition]) -> Result<f64, Iso2631Error> {
    if conditions.is_empty() {
        return Err(Iso2631Error::invalid("ISO 2631-5 daily conditions", "at least one condition is needed"));
    }
    let mut s = 0.0;
    for (i, c) in conditions.iter().enumerate() {
        let bad = |field: &str, value: f64, reason: &str| Iso2631Error::DailyCondition { index: i + 1, field: field.into(), value, reason: reason.into() };
        if !(c.dz.is_finite() && c.dz >= 0.0) {
            return Err(bad("D_z", c.dz, "must be a finite, non-negative dose in m/s²"));
        }
        if !(c.measured_s.is_finite() && c.measured_s > 0.0) {
            return Err(bad("measurement duration", c.measured_s, "must be a positive number of seconds"));
        }
        if !(c.daily_s.is_finite() && c.daily_s >= 0.0) {
            return Err(bad("daily duration", c.daily_s, "must be a finite, non-negative number of seconds"));
        }
        s += c.dz.powi(6) * (c.daily_s / c.measured_s);
    }
    Ok(s.powf(1.0 / 6.0))
}
