//! The axes' metrics: from samples (streaming or in memory) or from frequency-domain levels.

use super::findings::mean_findings;
use super::traces::{AxisTrace, TraceRecorder};
use super::*;
use crate::assess::AxisProcessor;
use crate::axes::axis_weighting;
use crate::error::Iso2631Error;
use crate::metrics::CREST_FACTOR_LIMIT;
use crate::shock::{ShockDose, SpinalDose, MIN_RATE_HZ};

/// The weighting and k factor of `spec` under `setup` (an override keeps the position's k, or
/// 1 where the standard defines none, with a note).
pub fn weighting_for(setup: &Setup, spec: &AxisSpec, notes: &mut Vec<String>) -> Result<(Weighting, f64), Iso2631Error> {
    let table = axis_weighting(setup.position, spec.axis, setup.purpose);
    match (spec.weighting, table) {
        (Some(w), Ok((_, k))) => Ok((w, k)),
        (Some(w), Err(_)) => {
            notes.push(format!("Axis {}: ISO 2631-1 gives no {} factor at the {}; k = 1 with the weighting {w} asked for.", spec.axis, setup.purpose, setup.position));
            Ok((w, 1.0))
        }
        (None, t) => t,
    }
}

struct Channel {
    spec: AxisSpec,
    weighting: Weighting,
    k: f64,
    proc: AxisProcessor,
    sum: f64,
    n: u64,
    trace: Option<TraceRecorder>,
}

/// Streaming assessment of a record: push each axis's raw samples block by block (m/s², or
/// rad/s² for rotations; full-scale units for an unscaled WAV), then [`Assessor::finish`].
/// Memory is constant in the record's length.
pub struct Assessor {
    setup: Setup,
    rate_hz: f64,
    channels: Vec<Channel>,
    notes: Vec<String>,
}

/// The second pass ISO 2631-5 needs: its spinal response is unity at 0 Hz, so the record is
/// conditioned by removing the mean found in the first pass.
pub struct ShockPass {
    /// Which of the assessor's axes (its index) to push.
    pub axis_index: usize,
    dose: SpinalDose,
    recommended: bool,
}

impl ShockPass {
    /// Adds raw samples of the vertical axis (the same values as in the first pass).
    pub fn push(&mut self, block: &[f64]) {
        self.dose.push_block(block);
    }

    fn finish(&self) -> Result<(ShockDose, bool), Iso2631Error> {
        Ok((self.dose.finish()?, self.recommended))
    }
}

impl Assessor {
    /// An assessor of `axes` sampled at `rate_hz` (Hz). Errors: an axis the standard does not
    /// weight at this position and purpose (without an override), an axis given twice, a rate
    /// too low for a weighting.
    pub fn new(setup: Setup, rate_hz: f64, axes: Vec<AxisSpec>) -> Result<Assessor, Iso2631Error> {
        let mut notes = Vec::new();
        let mut channels: Vec<Channel> = Vec::new();
        for spec in axes {
            if channels.iter().any(|c| c.spec.axis == spec.axis) {
                return Err(Iso2631Error::invalid(
                    "axes",
                    format!(
                        "axis {} is given twice ({} and {})",
                        spec.axis,
                        channels.iter().find(|c| c.spec.axis == spec.axis).map(|c| c.spec.source.as_str()).unwrap_or(""),
                        spec.source
                    ),
                ));
            }
            let (weighting, k) = weighting_for(&setup, &spec, &mut notes)?;
            // Motion sickness (MSDV, Wf) concerns vertical motion only.
            let proc = AxisProcessor::new(weighting, rate_hz, spec.axis == Axis::Z, false)?;
            channels.push(Channel { spec, weighting, k, proc, sum: 0.0, n: 0, trace: None });
        }
        if channels.is_empty() {
            return Err(Iso2631Error::invalid("axes", "no axis to assess"));
        }
        Ok(Assessor { setup, rate_hz, channels, notes })
    }

    /// The axes, in the order given.
    pub fn axes(&self) -> Vec<Axis> {
        self.channels.iter().map(|c| c.spec.axis).collect()
    }

    /// Also gathers, per axis, what a report draws (the weighted time history, the running
    /// r.m.s., the one-third-octave spectrum), in constant memory.
    pub fn with_traces(mut self) -> Result<Assessor, Iso2631Error> {
        for c in &mut self.channels {
            c.trace = Some(TraceRecorder::new(c.spec.axis, c.weighting, self.rate_hz)?);
        }
        Ok(self)
    }

    /// The pictures' data, when [`Self::with_traces`] asked for it.
    pub fn traces(&self) -> Vec<AxisTrace> {
        self.channels.iter().filter_map(|c| c.trace.as_ref().map(|t| t.finish())).collect()
    }

    /// Adds raw samples of axis `index`.
    pub fn push(&mut self, index: usize, block: &[f64]) {
        let c = &mut self.channels[index];
        match &mut c.trace {
            Some(t) => {
                t.push_raw(block);
                c.proc.push_block_observed(block, |y| t.push_weighted(y));
            }
            None => c.proc.push_block(block),
        }
        c.sum += block.iter().sum::<f64>();
        c.n += block.len() as u64;
    }

    fn axis_results(&self, units: DeclaredUnits) -> Result<(Vec<AxisAssessment>, Vec<Finding>), Iso2631Error> {
        let unit = |a: Axis| if units == DeclaredUnits::FullScale { "FS" } else { a.unit() };
        let mut out = Vec::new();
        let mut findings = Vec::new();
        for c in &self.channels {
            let m = c.proc.finish()?;
            let mean = if c.n > 0 { c.sum / c.n as f64 } else { 0.0 };
            findings.extend(mean_findings(c.spec.axis, mean, m.aw, units));
            out.push(AxisAssessment {
                axis: c.spec.axis,
                source: c.spec.source.clone(),
                weighting: c.weighting,
                k: c.k,
                unit: unit(c.spec.axis),
                mean: Some(mean),
                aw: m.aw,
                mtvv: Some(m.mtvv),
                mtvv_exponential: Some(m.mtvv_exponential),
                vdv: m.vdv,
                vdv_basis: VdvBasis::Measured,
                msdv: m.msdv,
                msi_percent: m.msi_percent,
                peak: Some(m.peak),
                crest_factor: Some(m.crest_factor),
                mtvv_ratio: Some(m.mtvv_ratio),
                vdv_ratio: Some(m.vdv_ratio),
                warnings: m.warnings,
            });
        }
        Ok((out, findings))
    }

    /// After the first pass: the ISO 2631-5 pass, when the seat's z axis is assessed and the
    /// dose is asked for or called for (crest factor above 9) and the rate allows it. A note
    /// says why it was not computed where it was called for.
    pub fn shock_pass(&mut self) -> Result<Option<ShockPass>, Iso2631Error> {
        if self.setup.position != Position::Seat || self.setup.shock == ShockRequest::Never || self.setup.units == DeclaredUnits::FullScale {
            return Ok(None);
        }
        let Some(index) = self.channels.iter().position(|c| c.spec.axis == Axis::Z) else { return Ok(None) };
        let c = &self.channels[index];
        if c.n == 0 {
            return Ok(None);
        }
        let m = c.proc.finish()?;
        let recommended = m.crest_factor > CREST_FACTOR_LIMIT;
        if !(recommended || self.setup.shock == ShockRequest::Always) {
            return Ok(None);
        }
        if self.rate_hz < MIN_RATE_HZ {
            self.notes.push(format!("ISO 2631-5 not computed: its spinal model needs at least {MIN_RATE_HZ} Hz, the record has {} Hz.", self.rate_hz));
            return Ok(None);
        }
        Ok(Some(ShockPass { axis_index: index, dose: SpinalDose::new(self.rate_hz)?.with_offset(c.sum / c.n as f64)?, recommended }))
    }

    /// The assessment, with the ISO 2631-5 pass if one was made, the findings and notes of the
    /// caller (record reader, model), and the time `settle_s` (s) left out before the samples.
    pub fn finish(self, shock: Option<ShockPass>, findings: Vec<Finding>, notes: Vec<String>, settle_s: f64) -> Result<Assessment, Iso2631Error> {
        let (axes, mean_findings) = self.axis_results(self.setup.units)?;
        let n = self.channels.iter().map(|c| c.n).max().unwrap_or(0);
        let mut all_findings = findings;
        all_findings.extend(mean_findings);
        let mut all_notes = notes;
        all_notes.extend(self.notes);
        Ok(judge(JudgeInput {
            setup: self.setup,
            rate_hz: Some(self.rate_hz),
            duration_s: n as f64 / self.rate_hz,
            settle_s,
            axes,
            shock: shock.map(|s| s.finish()).transpose()?,
            findings: all_findings,
            notes: all_notes,
        }))
    }
}

/// Assesses series held in memory (a simulation): both passes over the slices.
pub fn assess_series(
    setup: Setup,
    rate_hz: f64,
    series: &[(AxisSpec, &[f64])],
    findings: Vec<Finding>,
    notes: Vec<String>,
    settle_s: f64,
) -> Result<Assessment, Iso2631Error> {
    let mut a = Assessor::new(setup, rate_hz, series.iter().map(|(s, _)| s.clone()).collect())?;
    for (i, (_, x)) in series.iter().enumerate() {
        for chunk in x.chunks(4096) {
            a.push(i, chunk);
        }
    }
    let mut shock = a.shock_pass()?;
    if let Some(p) = &mut shock {
        for chunk in series[p.axis_index].1.chunks(4096) {
            p.push(chunk);
        }
    }
    a.finish(shock, findings, notes, settle_s)
}

/// An axis's level found in the frequency domain: the weighted r.m.s. and the kind of signal
/// that fixes its VDV, peak and MTVV.
#[derive(Clone, Copy, Debug)]
pub struct AxisLevels {
    /// Weighted r.m.s. a_w (weighted with [`weighting_for`]'s weighting), m/s² or rad/s².
    pub aw: f64,
    /// Sine (steady response) or Gaussian (random road).
    pub basis: VdvBasis,
}

/// Assesses levels from the frequency domain over a stated `duration_s` (s): for a sine,
/// VDV = a_w·√2·(3T/8)^¼, peak √2·a_w, MTVV = a_w; for a Gaussian process VDV = a_w·(3T)^¼
/// (E[a⁴] = 3σ⁴, an assumption stated in the notes), no peak or MTVV.
pub fn assess_levels(
    setup: Setup,
    duration_s: f64,
    levels: &[(AxisSpec, AxisLevels)],
    findings: Vec<Finding>,
    mut notes: Vec<String>,
) -> Result<Assessment, Iso2631Error> {
    let mut axes = Vec::new();
    let mut gaussian = false;
    for (spec, l) in levels {
        let (weighting, k) = weighting_for(&setup, spec, &mut notes)?;
        let root2 = std::f64::consts::SQRT_2;
        let (vdv, peak, mtvv) = match l.basis {
            VdvBasis::Sine => (l.aw * root2 * (3.0 * duration_s / 8.0).powf(0.25), Some(root2 * l.aw), Some(l.aw)),
            _ => {
                gaussian = true;
                (l.aw * (3.0 * duration_s).powf(0.25), None, None)
            }
        };
        let ratio = |v: Option<f64>| v.map(|v| if l.aw > 0.0 { v / l.aw } else { 0.0 });
        axes.push(AxisAssessment {
            axis: spec.axis,
            source: spec.source.clone(),
            weighting,
            k,
            unit: spec.axis.unit(),
            mean: None,
            aw: l.aw,
            mtvv,
            mtvv_exponential: mtvv,
            vdv,
            vdv_basis: l.basis,
            msdv: None,
            msi_percent: None,
            peak,
            crest_factor: ratio(peak),
            mtvv_ratio: ratio(mtvv),
            vdv_ratio: Some(if l.aw > 0.0 && duration_s > 0.0 { vdv / (l.aw * duration_s.powf(0.25)) } else { 0.0 }),
            warnings: Vec::new(),
        });
    }
    if gaussian {
        notes.push(format!("VDV from the r.m.s. of a Gaussian process over {duration_s} s: VDV = a_w·(3T)^¼ (kurtosis 3; an assumption for a random road)."));
    }
    Ok(judge(JudgeInput { setup, rate_hz: None, duration_s, settle_s: 0.0, axes, shock: None, findings, notes }))
}
