//! The SEAT value of a loaded seat for an input class (ISO 10326-1): the seat-surface
//! frequency-weighted r.m.s. acceleration over the platform's, both weighted with Wk (the
//! vertical weighting ISO 10326-1 and the machine standards name for the z axis).
//!
//! - [`seat_by_frequency`]: exact for a linear seat,
//!   SEAT² = ∫|H(f)|²·|W_k(f)|²·G(f) df / ∫|W_k(f)|²·G(f) df, with H the platform-to-seat
//!   transmissibility from the model's FRF evaluator and G the class's target PSD. End-stops
//!   are ignored here (the linear seat).
//! - [`seat_by_time_runs`]: `runs` seeded test signals of `duration_s`, each simulated (the
//!   piecewise-linear simulator when the seat has end-stops, which is where seats fail) after
//!   a warm-up, both accelerations weighted by the digital Wk filter; the SEAT of each run, the
//!   mean, and whether every run lies within ±5 % of the mean (the agreement ISO 10326-1 asks
//!   of its three runs).
//!
//! The signals are multisines with the target's line amplitudes (see [`super::signal`]); the
//! measured window is exactly one period of the signal, after a warm-up that plays the end of
//! the period first: faded in over its first half (the rig starts at rest), then
//! [`WARM_UP_TIME_CONSTANTS`] time constants of the slowest mode to let the fade-in's
//! transient die. For a linear seat the mean square over a whole period is then the sum over
//! the lines of |H|²·|W|²·power, whatever the phases: every seed gives the same SEAT to
//! rounding, and time and frequency domain differ only by the lines sampling the integral and
//! the digital filter's departure from the analog Wk. With end-stops the phases decide when the
//! stops are hit, and the runs differ.

use super::rig::TestRig;
use super::{generate, periodogram, InputClass, InputOptions, SeatTestError, Spectrum, TargetPsd};
use crate::assembly::OutputKind;
use crate::freq::frf::FrfEvaluator;
use crate::freq::C64;
use crate::model::{Statics, STANDARD_GRAVITY};
use crate::road::RoadInput;
use crate::sim::{check_options, PiecewiseSimulator, SimOptions, Simulator};
use std::f64::consts::PI;
use wbv_iso2631::{DigitalWeighting, Weighting};

/// The weighting of a vertical seat test: Wk (ISO 10326-1, ISO 2631-1 z axis).
pub const SEAT_WEIGHTING: Weighting = Weighting::Wk;
/// Lowest frequency of the frequency-domain integral, Hz (every class's PSD is below 10⁻⁸ of
/// its peak there).
pub const FREQ_MIN_HZ: f64 = 0.05;
/// Highest frequency of the frequency-domain integral, Hz (Wk and every class have fallen by
/// more than 10⁻⁵ in power).
pub const FREQ_MAX_HZ: f64 = 200.0;
/// Intervals of the Simpson rule in ln f (even).
pub const FREQ_INTERVALS: usize = 1200;
/// The agreement ISO 10326-1 asks of the runs: each within ±5 % of their mean.
pub const RUN_AGREEMENT: f64 = 0.05;
/// Decay after the fade-in, in time constants of the slowest mode (e⁻¹² ≈ 6·10⁻⁶); the
/// fade-in lasts as long.
pub const WARM_UP_TIME_CONSTANTS: f64 = 12.0;
/// Shortest warm-up, s (the Wk filter's slowest pole, 0.4 Hz at Q 0.71, decays by e⁻⁹ in it).
pub const MIN_WARM_UP_S: f64 = 5.0;
/// Default sample rate of the time runs, Hz (raised to the model's need).
pub const DEFAULT_RATE_HZ: f64 = 500.0;

/// The SEAT value by the frequency domain.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencySeat {
    /// SEAT value (dimensionless).
    pub seat: f64,
    /// Platform Wk-weighted r.m.s., m/s².
    pub platform_aw: f64,
    /// Seat-surface Wk-weighted r.m.s., m/s².
    pub seat_aw: f64,
    /// Frequencies of the integral, Hz (log-spaced).
    pub freq_hz: Vec<f64>,
    /// |H(f)|, seat over platform acceleration, on `freq_hz`.
    pub transmissibility: Vec<f64>,
    /// Largest |H| on the grid and its frequency: (Hz, value).
    pub peak: (f64, f64),
}

/// The weights of the frequency-domain SEAT of one class: prepared once, used for many seats
/// (an optimiser, a benchmark).
#[derive(Debug, Clone)]
pub struct FrequencyPlan {
    class: InputClass,
    freq_hz: Vec<f64>,
    omega: Vec<f64>,
    /// Simpson weight × f × |W_k|² × G at each frequency, (m/s²)².
    weight: Vec<f64>,
    platform_ms: f64,
}

impl FrequencyPlan {
    /// The plan of `class` on the standard grid.
    pub fn new(class: InputClass) -> FrequencyPlan {
        let target = TargetPsd::new(class);
        let n = FREQ_INTERVALS;
        let (a, b) = (FREQ_MIN_HZ.ln(), FREQ_MAX_HZ.ln());
        let h = (b - a) / n as f64;
        let mut freq_hz = Vec::with_capacity(n + 1);
        let mut weight = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let f = (a + h * i as f64).exp();
            let simpson = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let w = SEAT_WEIGHTING.analog_response(f).0;
            freq_hz.push(f);
            weight.push(simpson * h / 3.0 * f * w * w * target.at(f));
        }
        let platform_ms = weight.iter().sum();
        let omega = freq_hz.iter().map(|f| 2.0 * PI * f).collect();
        FrequencyPlan { class, freq_hz, omega, weight, platform_ms }
    }

    /// The class.
    pub fn class(&self) -> InputClass {
        self.class
    }

    /// Platform Wk-weighted r.m.s. of the class's target PSD, m/s².
    pub fn platform_aw(&self) -> f64 {
        self.platform_ms.sqrt()
    }

    /// The SEAT value of `rig` (its linear seat) for this class.
    pub fn seat(&self, rig: &TestRig) -> Result<FrequencySeat, SeatTestError> {
        let map = rig.sys.outputs();
        let row = map.row(&rig.seat_body, OutputKind::Displacement).ok_or_else(|| SeatTestError::NoSeatBody { seat: rig.model.model.name.clone() })?;
        let mut ev = FrfEvaluator::new(&rig.sys, &map, &[row]);
        let mut h = vec![C64::new(0.0, 0.0); self.omega.len()];
        ev.eval_many(&self.omega, &mut h)?;
        let transmissibility: Vec<f64> = h.iter().map(|z| z.norm()).collect();
        let seat_ms: f64 = transmissibility.iter().zip(&self.weight).map(|(t, w)| t * t * w).sum();
        let (i, &pk) = transmissibility.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap_or((0, &0.0));
        Ok(FrequencySeat {
            seat: (seat_ms / self.platform_ms).sqrt(),
            platform_aw: self.platform_ms.sqrt(),
            seat_aw: seat_ms.sqrt(),
            peak: (self.freq_hz[i], pk),
            freq_hz: self.freq_hz.clone(),
            transmissibility,
        })
    }
}

/// The SEAT value of `rig` for `class` by the frequency domain (see the module's text).
pub fn seat_by_frequency(rig: &TestRig, class: InputClass) -> Result<FrequencySeat, SeatTestError> {
    FrequencyPlan::new(class).seat(rig)
}

/// How the time runs are made.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Number of runs (ISO 10326-1: three).
    pub runs: usize,
    /// Measured duration of each run, s (one period of its signal).
    pub duration_s: f64,
    /// Seed of the first run; run i uses seed + i.
    pub seed: u64,
    /// Sample rate, Hz (None: [`DEFAULT_RATE_HZ`] or what the model needs).
    pub rate_hz: Option<f64>,
    /// Whether to estimate the first run's spectra ([`TimeSeat::platform_psd`]); without
    /// them those are empty.
    pub spectra: bool,
}

impl Default for RunOptions {
    /// Three runs of 60 s, seed 1 (wbv's defaults: the standards' run durations are not public).
    fn default() -> Self {
        RunOptions { runs: 3, duration_s: 60.0, seed: 1, rate_hz: None, spectra: true }
    }
}

/// One time run.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeRun {
    /// Seed of its signal.
    pub seed: u64,
    /// Platform Wk-weighted r.m.s. over the measured window, m/s².
    pub platform_aw: f64,
    /// Seat-surface Wk-weighted r.m.s., m/s².
    pub seat_aw: f64,
    /// SEAT value of the run.
    pub seat: f64,
    /// Impacts on the end-stops during the run, warm-up included (None: a seat without stops).
    pub stop_impacts: Option<usize>,
}

/// The SEAT value by time runs.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeat {
    /// Every run.
    pub runs: Vec<TimeRun>,
    /// Mean SEAT of the runs (ISO 10326-1 averages the runs).
    pub mean: f64,
    /// Sample standard deviation of the runs' SEAT (0 for one run).
    pub std_dev: f64,
    /// Standard error of the mean, std_dev/√runs.
    pub standard_error: f64,
    /// Largest |run − mean|/mean.
    pub max_deviation: f64,
    /// Whether every run lies within ±5 % of the mean.
    pub agree: bool,
    /// Whether the piecewise-linear simulator ran (a seat with end-stops).
    pub nonlinear: bool,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Warm-up before each measured window, s.
    pub warm_up_s: f64,
    /// Periodograms of the first run's measured window: platform and seat-surface
    /// acceleration, (m/s²)²/Hz on the signal's lines (empty without [`RunOptions::spectra`]).
    pub platform_psd: Spectrum,
    /// See [`TimeSeat::platform_psd`].
    pub seat_psd: Spectrum,
}

/// Plays one period of a signal, starting `offset` samples into it, for one contact, faded in
/// over the first `ramp` samples by a raised cosine r(t) (u = r·d, u̇ = r·v + ṙ·d), so that the
/// run starts at rest with the platform at rest.
struct Playback<'a> {
    d: &'a [f64],
    v: &'a [f64],
    offset: usize,
    ramp: usize,
}

impl RoadInput for Playback<'_> {
    fn contacts(&self) -> usize {
        1
    }

    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        let n = self.d.len();
        let tr = self.ramp as f64 * dt;
        for i in 0..len {
            let k = k0 + i;
            let j = (k + self.offset) % n;
            if k < self.ramp {
                let x = PI * k as f64 / self.ramp as f64;
                let (r, rdot) = (0.5 - 0.5 * x.cos(), 0.5 * PI / tr * x.sin());
                u[i] = r * self.d[j];
                udot[i] = r * self.v[j] + rdot * self.d[j];
            } else {
                u[i] = self.d[j];
                udot[i] = self.v[j];
            }
        }
    }

    fn describe(&self) -> String {
        "seat-test platform motion".into()
    }
}

/// Slowest decay rate of the model's free motion, 1/s (min −Re λ over the state matrix).
pub fn slowest_decay(rig: &TestRig) -> f64 {
    rig.sys.state_space().a.complex_eigenvalues().iter().map(|l| -l.re).filter(|s| *s > 0.0).fold(f64::INFINITY, f64::min)
}

/// Samples per period of the model's highest mode in the time runs (wbv's choice): the
/// first-order hold on the platform motion makes the seat's response err as 1/rate², most
/// where the seat attenuates most (a SEAT of 0.05 with an occupant mode at 33 Hz: 12 % at
/// 15 samples a period, 0.7 % at 60); at 100 the runs agree with the frequency domain within
/// 0.5 % on the tested cases.
pub const RUN_SAMPLES_PER_HIGHEST_MODE: f64 = 100.0;

/// The rate the runs use: the asked one, else [`DEFAULT_RATE_HZ`] raised to
/// [`RUN_SAMPLES_PER_HIGHEST_MODE`] samples per period of the highest mode (in whole 100 Hz).
pub fn run_rate(rig: &TestRig, asked: Option<f64>) -> f64 {
    asked.unwrap_or_else(|| {
        let need = RUN_SAMPLES_PER_HIGHEST_MODE * crate::sim::highest_mode_hz(&rig.sys);
        DEFAULT_RATE_HZ.max((need / 100.0).ceil() * 100.0)
    })
}

/// Runs `samples` steps of `road` and returns the seat body's acceleration, with the stop
/// impacts when the seat has end-stops.
pub(crate) fn simulate_seat(rig: &TestRig, road: &mut dyn RoadInput, rate_hz: f64, samples: usize) -> Result<(Vec<f64>, Option<usize>), SeatTestError> {
    check_options(&rig.sys, &SimOptions { duration_s: samples as f64 / rate_hz, rate_hz })?;
    if rig.model.is_nonlinear() {
        let statics = Statics::new(&rig.model, &rig.sys, STANDARD_GRAVITY).map_err(crate::WbvError::from)?;
        let sim = PiecewiseSimulator::new(&rig.model, &rig.sys, &statics, rate_hz)?;
        let row = sim.output_map().row(&rig.seat_body, OutputKind::Acceleration).ok_or_else(|| SeatTestError::NoSeatBody { seat: rig.model.model.name.clone() })?;
        let run = sim.run(road, samples, &[row])?;
        let impacts = run.outcome.stops.iter().map(|s| s.impacts).sum();
        Ok((run.response.series(0).to_vec(), Some(impacts)))
    } else {
        let sim = Simulator::new(&rig.sys, rate_hz);
        let row = sim.output_map().row(&rig.seat_body, OutputKind::Acceleration).ok_or_else(|| SeatTestError::NoSeatBody { seat: rig.model.model.name.clone() })?;
        let r = sim.run(road, samples, &[row])?;
        Ok((r.series(0).to_vec(), None))
    }
}

/// Wk-weighted r.m.s. of `x[skip..]` by (a fresh copy of) `w`, the filter run over the whole
/// of `x` (m/s²).
pub(crate) fn weighted_rms(w: &DigitalWeighting, x: &[f64], skip: usize) -> Result<f64, SeatTestError> {
    let mut w = w.clone();
    w.reset();
    let mut y = vec![0.0; x.len()];
    w.filter_block(x, &mut y);
    let tail = &y[skip.min(y.len())..];
    Ok((tail.iter().map(|v| v * v).sum::<f64>() / tail.len().max(1) as f64).sqrt())
}

/// The SEAT value of `rig` for `class` by time runs (see the module's text).
pub fn seat_by_time_runs(rig: &TestRig, class: InputClass, opts: &RunOptions) -> Result<TimeSeat, SeatTestError> {
    if opts.runs == 0 || opts.runs > 100 {
        return Err(SeatTestError::RunCount { runs: opts.runs });
    }
    let rate = run_rate(rig, opts.rate_hz);
    let decay = slowest_decay(rig);
    // A fade-in over as many time constants as the decay that follows it, and at least
    // MIN_WARM_UP_S (the Wk filter's own start-up), at most one period.
    let warm_up_s = if decay.is_finite() { (2.0 * WARM_UP_TIME_CONSTANTS / decay).max(MIN_WARM_UP_S).min(opts.duration_s) } else { opts.duration_s };
    let warm = ((warm_up_s * rate).ceil().max(0.0) as usize).min((opts.duration_s * rate).round().max(0.0) as usize);
    // Designed once (the fit to the analog Wk is the costly part), copied for each series.
    let wk = DigitalWeighting::new(SEAT_WEIGHTING, rate)?;
    let mut runs = Vec::with_capacity(opts.runs);
    let mut spectra = None;
    for i in 0..opts.runs {
        let seed = opts.seed.wrapping_add(i as u64);
        let input = generate(class, &InputOptions { duration_s: opts.duration_s, sample_rate_hz: rate, seed, period_s: None })?;
        let n = input.len();
        let warm = warm.min(n);
        let offset = n - warm;
        let mut road = Playback { d: &input.displacement, v: &input.velocity, offset: offset % n, ramp: warm / 2 };
        let (seat_acc, stop_impacts) = simulate_seat(rig, &mut road, rate, warm + n)?;
        let platform_acc: Vec<f64> = (0..warm + n).map(|k| input.acceleration[(k + offset) % n]).collect();
        let platform_aw = weighted_rms(&wk, &platform_acc, warm)?;
        let seat_aw = weighted_rms(&wk, &seat_acc, warm)?;
        if spectra.is_none() && opts.spectra {
            spectra = Some((periodogram(&platform_acc[warm..], rate)?, periodogram(&seat_acc[warm..], rate)?));
        }
        runs.push(TimeRun { seed, platform_aw, seat_aw, seat: seat_aw / platform_aw, stop_impacts });
    }
    let k = runs.len() as f64;
    let mean = runs.iter().map(|r| r.seat).sum::<f64>() / k;
    let std_dev = if runs.len() > 1 { (runs.iter().map(|r| (r.seat - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt() } else { 0.0 };
    let max_deviation = runs.iter().map(|r| (r.seat - mean).abs() / mean).fold(0.0, f64::max);
    let empty = || Spectrum { freq_hz: Vec::new(), psd: Vec::new(), segments: 0 };
    let (platform_psd, seat_psd) = spectra.unwrap_or_else(|| (empty(), empty()));
    Ok(TimeSeat {
        runs,
        mean,
        std_dev,
        standard_error: std_dev / k.sqrt(),
        max_deviation,
        agree: max_deviation <= RUN_AGREEMENT,
        nonlinear: rig.model.is_nonlinear(),
        rate_hz: rate,
        warm_up_s: warm as f64 / rate,
        platform_psd,
        seat_psd,
    })
}
