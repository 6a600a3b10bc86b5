//! Metrics of a weighted signal (ISO 2631-1 §6): a_w, running r.m.s. and MTVV, VDV, MSDV,
//! peak, crest factor, and the standard's warnings that the basic method is not sufficient.
//!
//! Everything is accumulated sample by sample in constant memory, so an 8-hour record is
//! never held whole.

mod running;

pub use running::{ExponentialRms, LinearRunningRms};

use crate::error::{check_rate, Iso2631Error};
use crate::weighting::{DigitalWeighting, Weighting};

/// Integration time of the running r.m.s. for MTVV, s (ISO 2631-1 §6.3.2).
pub const RUNNING_RMS_TAU_S: f64 = 1.0;
/// Crest factor above which the basic method may underestimate (ISO 2631-1 §6.2.1).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// MTVV/a_w above which additional evaluation is recommended (ISO 2631-1 §6.3.3, eq. 5).
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// VDV/(a_w T^¼) above which additional evaluation is recommended (ISO 2631-1 §6.3.3, eq. 6).
pub const VDV_RATIO_LIMIT: f64 = 1.75;
/// Motion-sickness constant K_m for a mixed population of unadapted adults (ISO 2631-1 D.2),
/// % per m/s^1.5.
pub const K_M_MIXED_ADULTS: f64 = 1.0 / 3.0;

/// The metrics of one axis. All SI: accelerations in the signal's unit (m/s², or rad/s² for
/// rotational axes), VDV in m/s^1.75, MSDV in m/s^1.5.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AxisMetrics {
    /// Record duration, s.
    pub duration_s: f64,
    /// Weighted r.m.s. acceleration a_w, m/s².
    pub aw: f64,
    /// Maximum transient vibration value: max of the 1 s linear running r.m.s., m/s².
    pub mtvv: f64,
    /// The same with exponential averaging (τ = 1 s, ISO 2631-1 eq. 2 note), m/s².
    pub mtvv_exponential: f64,
    /// Vibration dose value (∫a_w⁴ dt)^¼, m/s^1.75.
    pub vdv: f64,
    /// Largest |a_w|, m/s².
    pub peak: f64,
    /// Crest factor peak/a_w (dimensionless; 0 for a zero signal).
    pub crest_factor: f64,
    /// MTVV/a_w (dimensionless; 0 for a zero signal).
    pub mtvv_ratio: f64,
    /// VDV/(a_w T^¼) (dimensionless; 0 for a zero signal).
    pub vdv_ratio: f64,
    /// Motion sickness dose value (∫a_wf² dt)^½, m/s^1.5 — only when the signal is Wf-weighted.
    pub msdv: Option<f64>,
    /// Motion sickness incidence K_m·MSDV, % (K_m = 1/3) — only with `msdv`.
    pub msi_percent: Option<f64>,
    /// The standard's warnings that the basic method alone is not sufficient.
    pub warnings: Vec<String>,
}

impl AxisMetrics {
    /// True when no warning says the basic (r.m.s.) method is insufficient.
    pub fn basic_method_sufficient(&self) -> bool {
        self.warnings.is_empty()
    }
}

/// Samples per running-r.m.s. block: the linear window advances in steps of about 10 ms.
fn block_len(fs_hz: f64) -> usize {
    ((fs_hz / 100.0).floor() as usize).max(1)
}

/// Streaming accumulator of the metrics of an already weighted signal.
#[derive(Clone, Debug)]
pub struct MetricsAccumulator {
    fs_hz: f64,
    n: u64,
    sum4: f64,
    peak: f64,
    linear: LinearRunningRms,
    exp: ExponentialRms,
    motion_sickness: bool,
}

impl MetricsAccumulator {
    /// A new accumulator for a signal sampled at `fs_hz` (Hz). A non-finite or non-positive
    /// rate is caught by [`Self::finish`] (as an error), not here, so this never panics.
    pub fn new(fs_hz: f64) -> Self {
        let fs = if fs_hz.is_finite() && fs_hz > 0.0 { fs_hz } else { 1.0 };
        MetricsAccumulator {
            fs_hz,
            n: 0,
            sum4: 0.0,
            peak: 0.0,
            linear: LinearRunningRms::new(fs, RUNNING_RMS_TAU_S, block_len(fs)),
            exp: ExponentialRms::new(fs, RUNNING_RMS_TAU_S),
            motion_sickness: false,
        }
    }

    /// Marks the signal as Wf-weighted so [`AxisMetrics::msdv`] and MSI are reported.
    pub fn with_motion_sickness(mut self, yes: bool) -> Self {
        self.motion_sickness = yes;
        self
    }

    /// Adds one weighted sample.
    #[inline]
    pub fn push(&mut self, aw_sample: f64) {
        self.push_block(std::slice::from_ref(&aw_sample));
    }

    /// Adds a block of weighted samples.
    pub fn push_block(&mut self, x: &[f64]) {
        let mut rest = x;
        while !rest.is_empty() {
            let take = self.linear.room().min(rest.len());
            let (chunk, tail) = rest.split_at(take);
            rest = tail;
            // One pass over the chunk for every per-sample quantity; independent accumulators
            // so the loop-carried chains (sum, max, exponential) overlap.
            let (mut s2, mut s4, mut pk) = (0.0f64, 0.0f64, self.peak);
            let mut e = self.exp.state();
            let mut emax = self.exp.max_state();
            let [a, b1, b2, b3, b4] = self.exp.coefficients();
            // Four samples per step: each of the four exponential states is computed from the
            // state before the group, so the loop-carried chain is one multiply-add per four
            // samples instead of per sample (exact, not an approximation).
            let quads = chunk.chunks_exact(4);
            let tail = quads.remainder();
            for q in quads {
                let (q0, q1, q2, q3) = (q[0] * q[0], q[1] * q[1], q[2] * q[2], q[3] * q[3]);
                s2 += (q0 + q1) + (q2 + q3);
                s4 += (q0 * q0 + q1 * q1) + (q2 * q2 + q3 * q3);
                pk = pk.max(q[0].abs().max(q[1].abs()).max(q[2].abs().max(q[3].abs())));
                let e1 = b1 * e + a * q0;
                let e2 = b2 * e + a * (b1 * q0 + q1);
                let e3 = b3 * e + a * (b2 * q0 + b1 * q1 + q2);
                let e4 = b4 * e + a * (b3 * q0 + b2 * q1 + b1 * q2 + q3);
                emax = emax.max(e1.max(e2).max(e3.max(e4)));
                e = e4;
            }
            for &v in tail {
                let v2 = v * v;
                s2 += v2;
                s4 += v2 * v2;
                pk = pk.max(v.abs());
                e = b1 * e + a * v2;
                emax = emax.max(e);
            }
            self.peak = pk;
            self.sum4 += s4;
            self.exp.set(e, emax);
            self.linear.add_chunk(s2, take);
            self.n += take as u64;
        }
    }

    /// Samples seen so far.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Duration of the samples seen, s.
    pub fn duration_s(&self) -> f64 {
        self.n as f64 / self.fs_hz
    }

    /// The metrics so far. Errors: no samples, an invalid rate, or a record shorter than the
    /// 1 s MTVV needs.
    pub fn finish(&self) -> Result<AxisMetrics, Iso2631Error> {
        check_rate(self.fs_hz)?;
        if self.n == 0 {
            return Err(Iso2631Error::EmptyRecord { file: "weighted signal".into() });
        }
        let t = self.duration_s();
        let window = self.linear.window_s();
        let Some(mtvv) = self.linear.max_rms() else {
            return Err(Iso2631Error::TooShort { metric: "MTVV (1 s running r.m.s.)".into(), needed_s: window, got_s: t });
        };
        let dt = 1.0 / self.fs_hz;
        let sum2 = self.linear.total();
        let aw = (sum2 / self.n as f64).sqrt();
        let vdv = (self.sum4 * dt).sqrt().sqrt();
        let mtvv_exp = self.exp.max_rms();
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        let crest = ratio(self.peak, aw);
        let mtvv_ratio = ratio(mtvv, aw);
        let vdv_ratio = ratio(vdv, aw * t.sqrt().sqrt());
        let mut warnings = Vec::new();
        if crest > CREST_FACTOR_LIMIT {
            warnings.push(format!(
                "crest factor {crest:.1} is above {CREST_FACTOR_LIMIT}: the basic method alone is not sufficient (ISO 2631-1 §6.2.1); use VDV or MTVV, and ISO 2631-5 for repeated shocks"
            ));
        }
        if mtvv_ratio > MTVV_RATIO_LIMIT {
            warnings.push(format!("MTVV/a_w = {mtvv_ratio:.2} is above {MTVV_RATIO_LIMIT}: the basic method alone is not sufficient (ISO 2631-1 §6.3.3)"));
        }
        if vdv_ratio > VDV_RATIO_LIMIT {
            warnings.push(format!("VDV/(a_w T^1/4) = {vdv_ratio:.2} is above {VDV_RATIO_LIMIT}: the basic method alone is not sufficient (ISO 2631-1 §6.3.3)"));
        }
        let msdv = self.motion_sickness.then(|| (sum2 * dt).sqrt());
        Ok(AxisMetrics {
            duration_s: t,
            aw,
            mtvv,
            mtvv_exponential: mtvv_exp,
            vdv,
            peak: self.peak,
            crest_factor: crest,
            mtvv_ratio,
            vdv_ratio,
            msdv,
            msi_percent: msdv.map(|m| K_M_MIXED_ADULTS * m),
            warnings,
        })
    }
}

/// Whole-record convenience: weights `samples` (m/s², or rad/s² for We) sampled at `fs_hz`
/// with `w` and returns the metrics (MSDV and MSI when `w` is Wf). The filter starts at rest,
/// as a measuring instrument does.
pub fn weighted_metrics(samples: &[f64], fs_hz: f64, w: Weighting) -> Result<AxisMetrics, Iso2631Error> {
    let mut filt = DigitalWeighting::new(w, fs_hz)?;
    let mut acc = MetricsAccumulator::new(fs_hz).with_motion_sickness(w == Weighting::Wf);
    let mut buf = [0.0f64; 1024];
    for chunk in samples.chunks(buf.len()) {
        let out = &mut buf[..chunk.len()];
        filt.filter_block(chunk, out);
        acc.push_block(out);
    }
    acc.finish()
}
