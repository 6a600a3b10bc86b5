//! Convenience assessments: one axis from raw samples to metrics (streaming), and the seat z
//! assessment shown by `wbv simulate`.

use crate::error::{check_duration, Iso2631Error};
use crate::exposure::{self, Operation};
use crate::metrics::{AxisMetrics, MetricsAccumulator, CREST_FACTOR_LIMIT};
use crate::shock::{ShockDose, SpinalDose};
use crate::weighting::{DigitalWeighting, Weighting};
use crate::zones::{self, CautionZone};

/// Raw samples of one axis → weighted metrics, plus (optionally) the Wf path for MSDV and the
/// ISO 2631-5 spinal dose, all streaming.
#[derive(Clone, Debug)]
pub struct AxisProcessor {
    filter: DigitalWeighting,
    acc: MetricsAccumulator,
    sickness: Option<(DigitalWeighting, MetricsAccumulator)>,
    shock: Option<SpinalDose>,
    buf: Vec<f64>,
}

impl AxisProcessor {
    /// Weighting `w` at `fs_hz`. `motion_sickness` adds a Wf path (vertical axis);
    /// `shock` adds the ISO 2631-5 spinal dose (vertical seat axis, fs ≥ 160 Hz).
    pub fn new(w: Weighting, fs_hz: f64, motion_sickness: bool, shock: bool) -> Result<Self, Iso2631Error> {
        let filter = DigitalWeighting::new(w, fs_hz)?;
        let acc = MetricsAccumulator::new(fs_hz).with_motion_sickness(w == Weighting::Wf);
        let sickness = if motion_sickness && w != Weighting::Wf {
            Some((DigitalWeighting::new(Weighting::Wf, fs_hz)?, MetricsAccumulator::new(fs_hz).with_motion_sickness(true)))
        } else {
            None
        };
        let shock = if shock { Some(SpinalDose::new(fs_hz)?) } else { None };
        Ok(AxisProcessor { filter, acc, sickness, shock, buf: vec![0.0; 1024] })
    }

    /// Adds raw (unweighted) samples, m/s² (rad/s² for rotations).
    pub fn push_block(&mut self, x: &[f64]) {
        for chunk in x.chunks(1024) {
            let out = &mut self.buf[..chunk.len()];
            self.filter.filter_block(chunk, out);
            self.acc.push_block(out);
            if let Some((f, a)) = &mut self.sickness {
                f.filter_block(chunk, out);
                a.push_block(out);
            }
        }
        if let Some(s) = &mut self.shock {
            s.push_block(x);
        }
    }

    /// Metrics so far (MSDV filled from the Wf path when enabled).
    pub fn finish(&self) -> Result<AxisMetrics, Iso2631Error> {
        let mut m = self.acc.finish()?;
        if let Some((_, a)) = &self.sickness {
            let s = a.finish()?;
            m.msdv = s.msdv;
            m.msi_percent = s.msi_percent;
        }
        Ok(m)
    }

    /// ISO 2631-5 dose so far, when enabled.
    pub fn shock_dose(&self) -> Option<Result<ShockDose, Iso2631Error>> {
        self.shock.as_ref().map(|s| s.finish())
    }
}

/// The seat-z assessment shown by `wbv simulate`: ISO 2631-1 metrics of Wk-weighted seat
/// vertical acceleration, the day's exposure and the zones.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SeatAssessment {
    /// Metrics of the record (a_w, MTVV, VDV, peak, crest factor, MSDV, warnings).
    pub metrics: AxisMetrics,
    /// Daily exposure duration used, h.
    pub hours_per_day: f64,
    /// A(8) for that daily duration, m/s² (z axis, k = 1).
    pub a8: f64,
    /// VDV scaled to the daily duration, m/s^1.75.
    pub vdv_day: f64,
    /// Health guidance caution zone by eq. (B.1).
    pub zone_sqrt: CautionZone,
    /// Health guidance caution zone by eq. (B.2).
    pub zone_fourth: CautionZone,
    /// Zone of the daily VDV (8.5–17 m/s^1.75).
    pub zone_vdv: CautionZone,
    /// ISO 2631-1 Annex C comfort labels that apply to a_w.
    pub comfort: Vec<&'static str>,
    /// Hours for A(8) to reach the action value 0.5 m/s².
    pub hours_to_action_a8: f64,
    /// Hours for A(8) to reach the limit value 1.15 m/s².
    pub hours_to_limit_a8: f64,
    /// Hours for the VDV to reach 9.1 m/s^1.75.
    pub hours_to_action_vdv: f64,
    /// Hours for the VDV to reach 21 m/s^1.75.
    pub hours_to_limit_vdv: f64,
    /// ISO 2631-5 acceleration dose D_z (m/s²), when the rate allows (≥ 160 Hz).
    pub shock_dz: Option<f64>,
    /// Daily dose D_zd, m/s².
    pub shock_dzd: Option<f64>,
    /// Whether ISO 2631-5 is recommended (crest factor above 9).
    pub shock_recommended: bool,
    /// Metric warnings plus exposure ones, in plain language.
    pub warnings: Vec<String>,
}

/// Assesses seat vertical acceleration `samples` (m/s², unweighted) at `fs_hz` for
/// `hours_per_day` of daily exposure.
pub fn assess_seat_z(samples: &[f64], fs_hz: f64, hours_per_day: f64) -> Result<SeatAssessment, Iso2631Error> {
    check_duration("daily exposure (hours)", hours_per_day)?;
    let shock = fs_hz >= crate::shock::MIN_RATE_HZ;
    let mut p = AxisProcessor::new(Weighting::Wk, fs_hz, true, shock)?;
    // The spinal model expects a conditioned (zero-mean) record; the mean is one pass.
    let mean = if samples.is_empty() { 0.0 } else { samples.iter().sum::<f64>() / samples.len() as f64 };
    if shock {
        let mut tmp = Vec::with_capacity(1024);
        for c in samples.chunks(1024) {
            tmp.clear();
            tmp.extend(c.iter().map(|v| v - mean));
            p.push_block(&tmp);
        }
    } else {
        p.push_block(samples);
    }
    let metrics = p.finish()?;
    let day_s = hours_per_day * 3600.0;
    let a8 = exposure::a8(&[Operation { aw: metrics.aw, duration_s: day_s }]);
    let vdv_day = exposure::vdv_day(&[exposure::VdvOperation { vdv: metrics.vdv, measured_s: metrics.duration_s, exposure_s: day_s }])?;
    let (shock_dz, shock_dzd) = match p.shock_dose() {
        Some(Ok(d)) => (Some(d.dz), d.daily(day_s).ok()),
        _ => (None, None),
    };
    let mut warnings = metrics.warnings.clone();
    if a8 > exposure::LIMIT_A8 {
        warnings.push(format!("A(8) = {a8:.2} m/s² exceeds the Directive 2002/44/EC limit value {} m/s²", exposure::LIMIT_A8));
    } else if a8 > exposure::ACTION_A8 {
        warnings.push(format!("A(8) = {a8:.2} m/s² exceeds the Directive 2002/44/EC action value {} m/s²", exposure::ACTION_A8));
    }
    Ok(SeatAssessment {
        hours_per_day,
        a8,
        vdv_day,
        zone_sqrt: zones::health_caution_zone_sqrt(metrics.aw, hours_per_day),
        zone_fourth: zones::health_caution_zone_fourth(metrics.aw, hours_per_day),
        zone_vdv: zones::health_caution_zone_vdv(vdv_day),
        comfort: zones::comfort_labels(metrics.aw),
        hours_to_action_a8: exposure::hours_to_reach_a8(metrics.aw, exposure::ACTION_A8),
        hours_to_limit_a8: exposure::hours_to_reach_a8(metrics.aw, exposure::LIMIT_A8),
        hours_to_action_vdv: exposure::hours_to_reach_vdv(metrics.vdv, metrics.duration_s, exposure::ACTION_VDV),
        hours_to_limit_vdv: exposure::hours_to_reach_vdv(metrics.vdv, metrics.duration_s, exposure::LIMIT_VDV),
        shock_dz,
        shock_dzd,
        shock_recommended: metrics.crest_factor > CREST_FACTOR_LIMIT,
        warnings,
        metrics,
    })
}
