//! WAV records through `hound`: integer or float samples, one channel per axis, times a
//! scale factor to m/s². Integer samples at the format's full scale are findings.

use super::findings::{AxisWatch, FindingKind, RecordFinding};
use super::{RecordSource, Units};
use crate::axes::Axis;
use crate::error::Iso2631Error;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

/// How to read a WAV record.
#[derive(Clone, Debug)]
pub struct WavOptions {
    /// Physical value of a full-scale sample (integer samples are normalised to ±1 first;
    /// float samples are used as they are), in `units`.
    pub scale: f64,
    /// Unit of `scale`. `Units::G` applies to the translational axes only: on a rotational
    /// channel, `scale` is in rad/s².
    pub units: Units,
    /// Axis of each channel in order; empty: x, y, z, rx, ry, rz for channels 1, 2, 3...
    pub channel_axes: Vec<Axis>,
}

impl Default for WavOptions {
    fn default() -> Self {
        WavOptions { scale: 1.0, units: Units::MetresPerSecondSquared, channel_axes: Vec::new() }
    }
}

/// A WAV record being streamed.
pub struct WavRecord {
    file: String,
    reader: hound::WavReader<BufReader<File>>,
    axes: Vec<Axis>,
    sources: Vec<String>,
    channels: usize,
    rate: f64,
    /// Per delivered channel: sample → output unit.
    factors: Vec<f64>,
    units: Units,
    float: bool,
    frame: u64,
    watches: Vec<AxisWatch>,
    findings: Vec<RecordFinding>,
    finished: bool,
}

impl WavRecord {
    /// Opens `path`.
    pub fn open(path: &Path, opts: &WavOptions) -> Result<Self, Iso2631Error> {
        let file = path.display().to_string();
        let reader = hound::WavReader::open(path).map_err(|e| match e {
            hound::Error::IoError(io) if io.kind() != std::io::ErrorKind::UnexpectedEof => Iso2631Error::Io { file: file.clone(), reason: io },
            other => Iso2631Error::Format { file: file.clone(), message: format!("not a readable WAV file: {other}") },
        })?;
        let spec = reader.spec();
        crate::error::check_rate(spec.sample_rate as f64)?;
        let channels = spec.channels as usize;
        if !(opts.scale.is_finite() && opts.scale != 0.0) {
            return Err(Iso2631Error::invalid("WAV scale", format!("must be a finite non-zero factor; got {}", opts.scale)));
        }
        let axes: Vec<Axis> = if opts.channel_axes.is_empty() {
            Axis::ALL.iter().copied().take(channels).collect()
        } else {
            if opts.channel_axes.len() > channels {
                return Err(Iso2631Error::invalid("channel mapping", format!("{} axes given for a {channels}-channel file", opts.channel_axes.len())));
            }
            for (i, a) in opts.channel_axes.iter().enumerate() {
                if let Some(j) = opts.channel_axes[..i].iter().position(|b| b == a) {
                    return Err(Iso2631Error::AxisNamedTwice { file, axis: a.to_string(), sources: format!("channel {} and channel {}", j + 1, i + 1) });
                }
            }
            opts.channel_axes.clone()
        };
        if axes.is_empty() || channels == 0 {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        if reader.duration() == 0 {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        let float = spec.sample_format == hound::SampleFormat::Float;
        let bits = spec.bits_per_sample.clamp(1, 32) as i32;
        let full = if float { 1.0 } else { 2f64.powi(bits - 1) };
        let factors: Vec<f64> = axes.iter().map(|&a| opts.scale * opts.units.factor(a) / full).collect();
        let watches = factors
            .iter()
            .map(|&f| {
                let w = AxisWatch::new();
                if float {
                    w
                } else {
                    // The codes −2^(b−1) and 2^(b−1) − 1 in output units, as the samples are
                    // converted (so equal samples compare equal).
                    w.with_full_scale(-full * f, (full - 1.0) * f)
                }
            })
            .collect();
        let mut findings = Vec::new();
        if opts.units == Units::G {
            for (i, a) in axes.iter().enumerate().filter(|(_, a)| a.is_rotational()) {
                findings.push(RecordFinding { axis: Some(*a), source: Some(format!("channel {}", i + 1)), kind: FindingKind::RotationalNotInG });
            }
        }
        Ok(WavRecord {
            file,
            reader,
            sources: (1..=axes.len()).map(|i| format!("channel {i}")).collect(),
            axes,
            channels,
            rate: spec.sample_rate as f64,
            factors,
            units: opts.units,
            float,
            frame: 0,
            watches,
            findings,
            finished: false,
        })
    }

    fn finish(&mut self) {
        if self.finished {
            return;
        }
        self.finished = true;
        for (k, w) in self.watches.iter().enumerate() {
            let f = w.finish(self.axes[k], &self.sources[k], self.units, self.units.factor(self.axes[k]));
            self.findings.extend(f);
        }
    }
}

impl RecordSource for WavRecord {
    fn rate_hz(&self) -> f64 {
        self.rate
    }
    fn axes(&self) -> &[Axis] {
        &self.axes
    }
    fn sources(&self) -> &[String] {
        &self.sources
    }
    fn findings(&self) -> &[RecordFinding] {
        &self.findings
    }
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error> {
        for o in out.iter_mut() {
            o.clear();
        }
        let naxes = self.axes.len().min(out.len());
        let (file, channels, float) = (self.file.clone(), self.channels, self.float);
        let factors = &self.factors;
        let mut n = 0;
        let mut ch = 0;
        let start_frame = self.frame;
        let read = |v: Result<f64, hound::Error>, frame: u64, ch: usize, out: &mut [Vec<f64>]| -> Result<(), Iso2631Error> {
            let v = v.map_err(|e| Iso2631Error::Format { file: file.clone(), message: format!("sample frame {frame}: {e}") })?;
            if !v.is_finite() {
                return Err(Iso2631Error::NonFinite { file: file.clone(), line: frame, column: format!("channel {}", ch + 1), value: v.to_string() });
            }
            if ch < naxes {
                out[ch].push(v * factors[ch]);
            }
            Ok(())
        };
        if float {
            let mut it = self.reader.samples::<f32>();
            while n < max {
                let Some(s) = it.next() else { break };
                read(s.map(f64::from), self.frame, ch, out)?;
                ch += 1;
                if ch == channels {
                    ch = 0;
                    n += 1;
                    self.frame += 1;
                }
            }
        } else {
            let mut it = self.reader.samples::<i32>();
            while n < max {
                let Some(s) = it.next() else { break };
                read(s.map(f64::from), self.frame, ch, out)?;
                ch += 1;
                if ch == channels {
                    ch = 0;
                    n += 1;
                    self.frame += 1;
                }
            }
        }
        if ch != 0 {
            return Err(Iso2631Error::Format { file: self.file.clone(), message: format!("truncated frame {} (missing channels)", self.frame) });
        }
        let rate = self.rate;
        for (w, o) in self.watches.iter_mut().zip(out.iter()) {
            w.push_block(o, |j| (start_frame + j as u64) as f64 / rate);
        }
        if n == 0 {
            self.finish();
        }
        Ok(n)
    }
}
