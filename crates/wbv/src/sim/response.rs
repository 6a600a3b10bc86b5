//! Sampled outputs of a run, one series per output, with their names and SI units.

use crate::assembly::OutputKind;

/// The recorded outputs of a simulation, sampled at t_k = k·dt.
#[derive(Debug, Clone)]
pub struct TimeResponse {
    /// Sample interval, s.
    pub dt: f64,
    /// Samples per series.
    pub samples: usize,
    /// Output names.
    pub names: Vec<String>,
    /// What each output measures.
    pub kinds: Vec<OutputKind>,
    /// SI unit of each output.
    pub units: Vec<&'static str>,
    /// samples × outputs, column-major: each series is contiguous.
    data: nalgebra::DMatrix<f64>,
}

impl TimeResponse {
    pub(crate) fn new(dt: f64, samples: usize, names: Vec<String>, kinds: Vec<OutputKind>, units: Vec<&'static str>, data: nalgebra::DMatrix<f64>) -> Self {
        TimeResponse { dt, samples, names, kinds, units, data }
    }

    /// Index of the series with this name and kind.
    pub fn index(&self, name: &str, kind: OutputKind) -> Option<usize> {
        (0..self.names.len()).find(|&i| self.names[i] == name && self.kinds[i] == kind)
    }

    /// Series `i`.
    pub fn series(&self, i: usize) -> &[f64] {
        &self.data.as_slice()[i * self.samples..(i + 1) * self.samples]
    }

    /// The series of `name` and `kind`, if recorded.
    pub fn get(&self, name: &str, kind: OutputKind) -> Option<&[f64]> {
        self.index(name, kind).map(|i| self.series(i))
    }

    /// Time of sample k, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// Duration covered, s.
    pub fn duration_s(&self) -> f64 {
        self.samples as f64 * self.dt
    }
}

/// Root mean square of a series (same unit as the series).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Largest absolute value of a series.
pub fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}
