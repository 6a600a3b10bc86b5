//! What a report draws of a record, gathered while it streams in constant memory: the weighted
//! time history as a min/max envelope, the 1 s running r.m.s., and the one-third-octave
//! spectrum beside the weighting.

use crate::axes::Axis;
use crate::error::Iso2631Error;
use crate::metrics::RUNNING_RMS_TAU_S;
use crate::weighting::bands::ThirdOctaveBank;
use crate::weighting::Weighting;

/// Points kept per trace at most; when full, neighbours merge and each point covers twice as
/// many samples.
pub const MAX_POINTS: usize = 2048;

/// A min/max envelope of a stream with a bounded number of points.
#[derive(Clone, Debug)]
struct Envelope {
    per_point: usize,
    min: Vec<f64>,
    max: Vec<f64>,
    cur: (f64, f64, usize),
}

impl Envelope {
    fn new() -> Self {
        Envelope { per_point: 1, min: Vec::new(), max: Vec::new(), cur: (f64::INFINITY, f64::NEG_INFINITY, 0) }
    }

    fn push(&mut self, v: f64) {
        self.cur = (self.cur.0.min(v), self.cur.1.max(v), self.cur.2 + 1);
        if self.cur.2 == self.per_point {
            self.min.push(self.cur.0);
            self.max.push(self.cur.1);
            self.cur = (f64::INFINITY, f64::NEG_INFINITY, 0);
            if self.min.len() == MAX_POINTS {
                let merge = |v: &mut Vec<f64>, f: fn(f64, f64) -> f64| *v = v.chunks(2).map(|c| c.iter().copied().reduce(f).unwrap_or(0.0)).collect();
                merge(&mut self.min, f64::min);
                merge(&mut self.max, f64::max);
                self.per_point *= 2;
            }
        }
    }
}

/// The pictures' data of one axis.
#[derive(Clone, Debug)]
pub struct AxisTrace {
    /// The axis.
    pub axis: Axis,
    /// Its weighting.
    pub weighting: Weighting,
    /// Time covered by one envelope point, s.
    pub dt_s: f64,
    /// Lowest weighted value in each point's span, in the axis's unit.
    pub weighted_min: Vec<f64>,
    /// Highest weighted value in each point's span.
    pub weighted_max: Vec<f64>,
    /// Time covered by one running-r.m.s. point, s (the first point ends 1 s into the record).
    pub running_dt_s: f64,
    /// The largest 1 s running r.m.s. in each point's span (its maximum is MTVV).
    pub running_rms: Vec<f64>,
    /// One-third-octave bands of the unweighted record: (centre Hz, band r.m.s., |W(f_c)|).
    pub bands: Vec<(f64, f64, f64)>,
}

/// Gathers one axis's trace.
#[derive(Clone, Debug)]
pub struct TraceRecorder {
    axis: Axis,
    weighting: Weighting,
    fs_hz: f64,
    env: Envelope,
    // 1 s running mean square from 10 ms sub-blocks: a ring of their sums
    sub_len: usize,
    sub: (f64, usize),
    ring: Vec<f64>,
    ring_pos: usize,
    ring_full: bool,
    ring_sum: f64,
    running: Envelope,
    bank: ThirdOctaveBank,
    first: Option<f64>,
    buf: Vec<f64>,
}

impl TraceRecorder {
    /// A recorder for `axis` weighted with `w` at `fs_hz` (Hz).
    pub fn new(axis: Axis, w: Weighting, fs_hz: f64) -> Result<Self, Iso2631Error> {
        let sub_len = ((fs_hz / 100.0).floor() as usize).max(1);
        let subs = ((RUNNING_RMS_TAU_S * fs_hz / sub_len as f64).round() as usize).max(1);
        Ok(TraceRecorder {
            axis,
            weighting: w,
            fs_hz,
            env: Envelope::new(),
            sub_len,
            sub: (0.0, 0),
            ring: vec![0.0; subs],
            ring_pos: 0,
            ring_full: false,
            ring_sum: 0.0,
            running: Envelope::new(),
            bank: ThirdOctaveBank::new(w, fs_hz)?,
            first: None,
            buf: Vec::new(),
        })
    }

    /// Adds raw samples (for the spectrum); the band filters see them less the first value, so
    /// a constant offset starts no transient in them.
    pub fn push_raw(&mut self, x: &[f64]) {
        let Some(&v0) = x.first() else { return };
        let off = *self.first.get_or_insert(v0);
        self.buf.clear();
        self.buf.extend(x.iter().map(|v| v - off));
        self.bank.push_block(&self.buf);
    }

    /// Adds weighted samples (for the time history and the running r.m.s.).
    pub fn push_weighted(&mut self, y: &[f64]) {
        for &v in y {
            self.env.push(v);
            self.sub.0 += v * v;
            self.sub.1 += 1;
            if self.sub.1 == self.sub_len {
                self.ring_sum += self.sub.0 - self.ring[self.ring_pos];
                self.ring[self.ring_pos] = self.sub.0;
                self.ring_pos = (self.ring_pos + 1) % self.ring.len();
                self.ring_full |= self.ring_pos == 0;
                if self.ring_full {
                    let n = (self.ring.len() * self.sub_len) as f64;
                    self.running.push((self.ring_sum.max(0.0) / n).sqrt());
                }
                self.sub = (0.0, 0);
            }
        }
    }

    /// The trace so far.
    pub fn finish(&self) -> AxisTrace {
        AxisTrace {
            axis: self.axis,
            weighting: self.weighting,
            dt_s: self.env.per_point as f64 / self.fs_hz,
            weighted_min: self.env.min.clone(),
            weighted_max: self.env.max.clone(),
            running_dt_s: (self.running.per_point * self.sub_len) as f64 / self.fs_hz,
            running_rms: self.running.max.clone(),
            bands: self.bank.band_rms().into_iter().map(|(f, r)| (f, r, self.weighting.analog_response(f).0)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_keeps_the_extremes_in_bounded_memory() {
        let mut e = Envelope::new();
        let n = 100_000;
        for i in 0..n {
            e.push(((i as f64) * 0.01).sin() * if i == 77_777 { 5.0 } else { 1.0 });
        }
        assert!(e.min.len() < MAX_POINTS && e.per_point.is_power_of_two());
        let top = e.max.iter().copied().fold(f64::MIN, f64::max);
        let exact = (77_777.0f64 * 0.01).sin() * 5.0;
        assert!(top >= exact.max(1.0) - 1e-3, "{top} {exact}");
    }

    #[test]
    fn running_rms_of_a_sine_is_its_rms() {
        let fs = 1000.0;
        let mut r = TraceRecorder::new(Axis::Z, Weighting::Wk, fs).unwrap();
        let x: Vec<f64> = (0..20_000).map(|i| (2.0 * std::f64::consts::PI * 5.0 * i as f64 / fs).sin()).collect();
        r.push_weighted(&x);
        let t = r.finish();
        for v in &t.running_rms {
            assert!((v - 0.5f64.sqrt()).abs() < 1e-3, "{v}");
        }
    }
}
