//! WAV records through `hound`: integer or float samples, one channel per axis, times a
//! scale factor to m/s².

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
    /// Unit of `scale`.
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
    channels: usize,
    rate: f64,
    factor: f64,
    float: bool,
    frame: u64,
}

impl WavRecord {
    /// Opens `path`.
    pub fn open(path: &Path, opts: &WavOptions) -> Result<Self, Iso2631Error> {
        let file = path.display().to_string();
        let reader = hound::WavReader::open(path).map_err(|e| match e {
            hound::Error::IoError(io) => Iso2631Error::Io { file: file.clone(), source: io },
            other => Iso2631Error::Format { file: file.clone(), message: format!("not a readable WAV file: {other}") },
        })?;
        let spec = reader.spec();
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
            opts.channel_axes.clone()
        };
        if axes.is_empty() || channels == 0 {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        if reader.duration() == 0 {
            return Err(Iso2631Error::EmptyRecord { file });
        }
        let float = spec.sample_format == hound::SampleFormat::Float;
        let full = if float { 1.0 } else { 2f64.powi(spec.bits_per_sample as i32 - 1) };
        Ok(WavRecord { file, reader, axes, channels, rate: spec.sample_rate as f64, factor: opts.scale * opts.units.to_si() / full, float, frame: 0 })
    }
}

impl RecordSource for WavRecord {
    fn rate_hz(&self) -> f64 {
        self.rate
    }
    fn axes(&self) -> &[Axis] {
        &self.axes
    }
    fn next_block(&mut self, out: &mut [Vec<f64>], max: usize) -> Result<usize, Iso2631Error> {
        for o in out.iter_mut() {
            o.clear();
        }
        let naxes = self.axes.len();
        let (file, factor, channels, float) = (self.file.clone(), self.factor, self.channels, self.float);
        let mut n = 0;
        let mut ch = 0;
        let read = |v: Result<f64, hound::Error>, frame: u64, ch: usize, out: &mut [Vec<f64>]| -> Result<(), Iso2631Error> {
            let v = v.map_err(|e| Iso2631Error::Format { file: file.clone(), message: format!("sample frame {frame}: {e}") })?;
            if !v.is_finite() {
                return Err(Iso2631Error::NonFinite { file: file.clone(), line: frame, column: format!("channel {}", ch + 1), value: v.to_string() });
            }
            if ch < naxes.min(out.len()) {
                out[ch].push(v * factor);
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
        Ok(n)
    }
}
