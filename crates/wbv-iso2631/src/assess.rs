//! One axis from raw samples to metrics, streaming: the building block of
//! [`crate::assessment::Assessor`].

use crate::error::Iso2631Error;
use crate::metrics::{AxisMetrics, MetricsAccumulator};
use crate::shock::{ShockDose, SpinalDose};
use crate::weighting::{DigitalWeighting, Weighting};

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
        self.push_block_observed(x, |_| {});
    }

    /// [`Self::push_block`] that also hands each block of weighted samples to `seen` (for the
    /// report's pictures).
    pub fn push_block_observed(&mut self, x: &[f64], mut seen: impl FnMut(&[f64])) {
        for chunk in x.chunks(1024) {
            let out = &mut self.buf[..chunk.len()];
            self.filter.filter_block(chunk, out);
            self.acc.push_block(out);
            seen(out);
            let out = &mut self.buf[..chunk.len()];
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
