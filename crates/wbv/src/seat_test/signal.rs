//! Seeded seat-test signals: a random-phase multisine whose lines carry the target PSD.
//!
//! The platform acceleration is a(t) = Σₖ aₖ·cos(2π fₖ t + φₖ) on the lines fₖ = k/T
//! (T the period: the duration unless a shorter repetition period is asked), from the first
//! line to below the Nyquist frequency, with aₖ = √(2·G(fₖ)·Δf) and the phases φₖ uniform in
//! [0, 2π) from ChaCha20 seeded with the user's seed. The lines are then scaled by a common
//! factor (within 0.1 % of 1, [`SeatInput::line_correction`]) so that the lines inside the
//! class's band carry exactly the target mean square. Velocity and displacement are the same
//! lines integrated exactly (aₖ/ωₖ, aₖ/ωₖ²): zero-mean, no drift, consistent with the
//! acceleration to rounding.
//!
//! Why a multisine and not filtered noise: the amplitude of every line is the target's, so the
//! record's spectrum meets the ±10 %-of-peak tolerance by construction, on any seed; filtered
//! noise of 60–180 s has a PSD estimate whose scatter at a useful resolution (0.1 Hz) is of
//! order ±20 % at the peak, beyond the tolerance. Across seeds the signals differ only in
//! their phases (the waveform, its crest factor, the order of events), not in their spectrum.
//!
//! The signal is periodic with its period T: it starts in its periodic steady state (a(0) is
//! not 0, nor the platform velocity or displacement). A simulation that starts at rest sees a
//! start-up transient; run one period first, or discard the first seconds.
//!
//! Same seed, same signal: ChaCha20's stream is specified, the phases are drawn in a fixed
//! order (one per line, first line first), and the FFT is rustfft's scalar planner, the same
//! algorithm on every CPU.

use super::classes::InputClass;
use super::psd::TargetPsd;
use super::SeatInputError;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;
use std::f64::consts::PI;

/// Shortest duration (and period), s: a line spacing of at most 0.1 Hz, ten lines across the
/// narrowest class (AG1's half-power width is about 1 Hz). wbv's choice.
pub const MIN_DURATION_S: f64 = 10.0;
/// Longest duration, s (wbv's choice: an hour).
pub const MAX_DURATION_S: f64 = 3600.0;
/// Lowest sample rate, Hz: `hvtestsignal.m` asks at least 100 samples/s for seat tests.
pub const MIN_SAMPLE_RATE_HZ: f64 = 100.0;
/// Highest sample rate, Hz (wbv's choice).
pub const MAX_SAMPLE_RATE_HZ: f64 = 20000.0;
/// Most samples in one signal (three vectors of this length are kept), wbv's choice.
pub const MAX_SAMPLES: usize = 1 << 25;

/// How to generate a signal.
#[derive(Debug, Clone, PartialEq)]
pub struct InputOptions {
    /// Duration, s.
    pub duration_s: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Seed of the phases.
    pub seed: u64,
    /// Repetition period, s (None: the duration, the finest line spacing). A period that holds
    /// a whole number of times in the duration lets a Welch estimate over segments of one
    /// period see every line exactly.
    pub period_s: Option<f64>,
}

impl Default for InputOptions {
    /// 120 s at 500 Hz, seed 1, no repetition (wbv's defaults; the standards' run durations
    /// are not public).
    fn default() -> Self {
        InputOptions { duration_s: 120.0, sample_rate_hz: 500.0, seed: 1, period_s: None }
    }
}

/// A generated platform motion.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatInput {
    /// Class it was generated for.
    pub class: InputClass,
    /// Seed of the phases.
    pub seed: u64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Repetition period, s (the duration unless a shorter period was asked).
    pub period_s: f64,
    /// Line spacing 1/period, Hz.
    pub line_spacing_hz: f64,
    /// The common factor on the line powers that makes the in-band lines sum to the target
    /// mean square exactly (the lines sample G on a grid; the target is its integral).
    pub line_correction: f64,
    /// Platform acceleration, m/s², at t = k/fs.
    pub acceleration: Vec<f64>,
    /// Platform velocity, m/s.
    pub velocity: Vec<f64>,
    /// Platform displacement from its mean position, m.
    pub displacement: Vec<f64>,
}

impl SeatInput {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.acceleration.len()
    }

    /// Whether there are no samples (never, for a generated signal).
    pub fn is_empty(&self) -> bool {
        self.acceleration.is_empty()
    }

    /// Sample interval, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    /// Duration, s (samples × interval).
    pub fn duration_s(&self) -> f64 {
        self.len() as f64 / self.sample_rate_hz
    }

    /// R.m.s. of the whole acceleration record, m/s² (all frequencies).
    pub fn rms(&self) -> f64 {
        (self.acceleration.iter().map(|a| a * a).sum::<f64>() / self.len().max(1) as f64).sqrt()
    }

    /// Largest |displacement|, m: the stroke the platform needs is twice this.
    pub fn peak_displacement(&self) -> f64 {
        self.displacement.iter().fold(0.0, |m, d| m.max(d.abs()))
    }
}

/// A uniform draw in [0, 1) from the top 53 bits: the conversion is stated here, not left to a
/// library version.
fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn samples(seconds: f64, fs: f64) -> Option<usize> {
    let n = (seconds * fs).round();
    // A whole number of samples, to a part in 10⁹.
    ((n - seconds * fs).abs() <= 1e-9 * n.max(1.0)).then_some(n as usize)
}

/// Generates the platform motion of `class` (see the module's documentation).
pub fn generate(class: InputClass, opts: &InputOptions) -> Result<SeatInput, SeatInputError> {
    let (t, fs) = (opts.duration_s, opts.sample_rate_hz);
    if !(t.is_finite() && (MIN_DURATION_S..=MAX_DURATION_S).contains(&t)) {
        return Err(SeatInputError::Duration { got_s: t, min_s: MIN_DURATION_S, max_s: MAX_DURATION_S });
    }
    if !(fs.is_finite() && (MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&fs)) {
        return Err(SeatInputError::SampleRate { got_hz: fs, min_hz: MIN_SAMPLE_RATE_HZ, max_hz: MAX_SAMPLE_RATE_HZ });
    }
    let n = (t * fs).round() as usize;
    if n > MAX_SAMPLES {
        return Err(SeatInputError::TooLong { samples: n, max: MAX_SAMPLES });
    }
    let np = match opts.period_s {
        None => n,
        Some(p) => {
            let bad = || SeatInputError::Period { period_s: p, duration_s: t, min_s: MIN_DURATION_S };
            if !(p.is_finite() && p >= MIN_DURATION_S && p <= t) {
                return Err(bad());
            }
            let np = samples(p, fs).ok_or_else(bad)?;
            if np == 0 || !n.is_multiple_of(np) {
                return Err(bad());
            }
            np
        }
    };
    let target = TargetPsd::new(class);
    let spec = class.spec();
    let df = fs / np as f64;
    // Lines 1 … below Nyquist (a line at Nyquist would be a real-only bin, left out).
    let lines = (np - 1) / 2;
    let mut rng = ChaCha20Rng::seed_from_u64(opts.seed);
    let mut power = Vec::with_capacity(lines); // aₖ²/2 = G(fₖ)·Δf, (m/s²)²
    let mut phase = Vec::with_capacity(lines);
    for k in 1..=lines {
        power.push(target.at(k as f64 * df) * df);
        phase.push(2.0 * PI * uniform(&mut rng));
    }
    let (f1, f2) = spec.band_hz;
    let in_band: f64 = power.iter().enumerate().filter(|(i, _)| (f1..=f2).contains(&((i + 1) as f64 * df))).map(|(_, p)| p).sum();
    let correction = spec.target_rms * spec.target_rms / in_band;
    // Acceleration and velocity share one transform: both spectra are Hermitian, so the
    // inverse DFT of A + i·V is a(t) + i·v(t), the acceleration in the real part and the
    // velocity in the imaginary one.
    let mut acc_vel = vec![Complex::new(0.0, 0.0); np];
    let mut dis = acc_vel.clone();
    let i = Complex::new(0.0, 1.0);
    for k in 1..=lines {
        let amp = (2.0 * power[k - 1] * correction).sqrt();
        let x = Complex::from_polar(0.5 * amp, phase[k - 1]);
        let w = 2.0 * PI * k as f64 * df;
        let v = x / Complex::new(0.0, w);
        let d = -x / (w * w);
        acc_vel[k] = x + i * v;
        acc_vel[np - k] = x.conj() + i * v.conj();
        dis[k] = d;
        dis[np - k] = d.conj();
    }
    // Unnormalised inverse DFT: x_n = Σ X_k e^{+2πikn/N} = Σ aₖ cos(ωₖ t_n + φₖ).
    let ifft = FftPlannerScalar::<f64>::new().plan_fft_inverse(np);
    for buf in [&mut acc_vel, &mut dis] {
        ifft.process(buf);
    }
    let tile = |one: &[Complex<f64>], part: fn(&Complex<f64>) -> f64| -> Vec<f64> { (0..n).map(|i| part(&one[i % np])).collect() };
    Ok(SeatInput {
        class,
        seed: opts.seed,
        sample_rate_hz: fs,
        period_s: np as f64 / fs,
        line_spacing_hz: df,
        line_correction: correction,
        acceleration: tile(&acc_vel, |c| c.re),
        velocity: tile(&acc_vel, |c| c.im),
        displacement: tile(&dis, |c| c.re),
    })
}
