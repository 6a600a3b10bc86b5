//! Running r.m.s. with τ = 1 s, linear and exponential (ISO 2631-1 §6.3.2, eq. 2 and note).
//!
//! Neither adds a start-up artefact: the linear window reports only full windows, and the
//! exponential mean square starts from zero and rises, so neither can read more than the
//! signal holds (the weighting itself starts in steady state, see `DigitalWeighting`). Both
//! are checked against the exact ISO 8041-1 burst responses in `tests/burst.rs`.

/// Linear (rectangular-window) running r.m.s., evaluated at block ends.
///
/// The squared signal is summed per block of `block` samples (≈10 ms); a ring of the last
/// `nblocks` block sums is the window, so the per-sample cost is one add and the window
/// advances in 10 ms steps — the maximum of a 1 s window sum moves by at most the energy of one
/// 10 ms block between steps. The window holds `nblocks·block` samples, as close to τ as whole
/// blocks allow; [`Self::window_s`] is the exact length used for the normalisation.
/// The window sum is kept by add-new/subtract-old and recomputed from the ring once per turn
/// so rounding cannot drift over a long record.
#[derive(Clone, Debug)]
pub struct LinearRunningRms {
    fs: f64,
    block: usize,
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    fill: usize,
    partial: f64,
    window: f64,
    total: f64,
    max_window: Option<f64>,
}

impl LinearRunningRms {
    /// Window τ (s) at rate `fs` (Hz), advancing by `block` samples.
    pub fn new(fs: f64, tau_s: f64, block: usize) -> Self {
        let block = block.max(1);
        let nblocks = ((fs * tau_s / block as f64).round() as usize).max(1);
        LinearRunningRms { fs, block, ring: vec![0.0; nblocks], head: 0, filled: 0, fill: 0, partial: 0.0, window: 0.0, total: 0.0, max_window: None }
    }

    /// Samples that still fit in the current block.
    pub fn room(&self) -> usize {
        self.block - self.fill
    }

    /// Adds the sum of squares `s2` of `n` ≤ [`Self::room`] samples.
    pub fn add_chunk(&mut self, s2: f64, n: usize) {
        self.partial += s2;
        self.fill += n;
        if self.fill < self.block {
            return;
        }
        let nb = self.ring.len();
        let old = self.ring[self.head];
        self.ring[self.head] = self.partial;
        self.total += self.partial;
        self.window += self.partial - old;
        self.head += 1;
        if self.head == nb {
            self.head = 0;
            self.window = self.ring.iter().sum();
        }
        self.partial = 0.0;
        self.fill = 0;
        if self.filled < nb {
            self.filled += 1;
        }
        if self.filled == nb {
            let w = self.window.max(0.0);
            self.max_window = Some(self.max_window.map_or(w, |m| m.max(w)));
        }
    }

    /// Σ of all squared samples added (including the open block).
    pub fn total(&self) -> f64 {
        self.total + self.partial
    }

    /// Window length, s.
    pub fn window_s(&self) -> f64 {
        (self.ring.len() * self.block) as f64 / self.fs
    }

    /// Maximum running r.m.s. so far, or `None` before the first full window.
    pub fn max_rms(&self) -> Option<f64> {
        let n = (self.ring.len() * self.block) as f64;
        self.max_window.map(|w| (w / n).sqrt())
    }
}

/// Exponential running mean square: m ← m + α(x² − m), α = 1 − e^{−1/(fs τ)}, the exact
/// discretisation of the first-order averager of ISO 2631-1 eq. 2 (note), starting from 0.
#[derive(Clone, Debug)]
pub struct ExponentialRms {
    alpha: f64,
    m: f64,
    max: f64,
}

impl ExponentialRms {
    /// Time constant τ (s) at rate `fs` (Hz).
    pub fn new(fs: f64, tau_s: f64) -> Self {
        ExponentialRms { alpha: -(-1.0 / (fs * tau_s)).exp_m1(), m: 0.0, max: 0.0 }
    }
    /// [α, β, β², β³, β⁴] with β = 1 − α.
    pub(crate) fn coefficients(&self) -> [f64; 5] {
        let b = 1.0 - self.alpha;
        [self.alpha, b, b * b, b * b * b, (b * b) * (b * b)]
    }
    pub(crate) fn state(&self) -> f64 {
        self.m
    }
    pub(crate) fn max_state(&self) -> f64 {
        self.max
    }
    pub(crate) fn set(&mut self, m: f64, max: f64) {
        self.m = m;
        self.max = max;
    }
    /// Adds one squared-able sample.
    pub fn push(&mut self, x: f64) {
        self.m += self.alpha * (x * x - self.m);
        self.max = self.max.max(self.m);
    }
    /// Current running r.m.s.
    pub fn rms(&self) -> f64 {
        self.m.sqrt()
    }
    /// Maximum running r.m.s. so far.
    pub fn max_rms(&self) -> f64 {
        self.max.sqrt()
    }
}
