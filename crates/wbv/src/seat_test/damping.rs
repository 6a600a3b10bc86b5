//! The damping test: the seat loaded by a 75 kg inert mass (ISO 7096), driven by a sinusoid
//! stepped through a range about its resonance; the transmissibility at resonance is the
//! largest ratio of seat-surface to platform r.m.s. acceleration (unweighted) in the sweep.
//!
//! Each step is a time run (the piecewise-linear simulator when the seat has end-stops) from
//! rest: a warm-up of [`super::run::WARM_UP_TIME_CONSTANTS`] time constants of the slowest
//! mode rounded up to whole periods, then whole periods measured. The sweep steps by
//! 2^(1/12) (a 12th of an octave); around its largest step a golden-section search on the
//! same time runs finds the resonance. For a linear seat the value is the peak of the FRF
//! (the steady state of a sine is the FRF exactly), which the tests check.
//!
//! Platform amplitude (wbv's choice, an assumption said in the notes): a peak-to-peak
//! displacement of 40 % of the seat's stroke, the platform amplitude ISO 7096:2000 §5.2 gives
//! for running in a seat at its natural frequency (public text); 40 mm peak to peak for a seat
//! without end-stops. The damping test's own amplitude was not available.
//!
//! Default range (wbv's choice): half to twice the lowest undamped natural frequency of the
//! loaded seat.

use super::rig::{Occupant, TestRig, DAMPING_TEST_MASS_KG};
use super::run::{run_rate, simulate_seat, slowest_decay, WARM_UP_TIME_CONSTANTS};
use super::SeatTestError;
use crate::assembly::OutputKind;
use crate::freq::frf::FrfEvaluator;
use crate::freq::C64;
use crate::model::Model;
use crate::road::RoadInput;
use std::f64::consts::PI;

/// Platform peak-to-peak displacement as a fraction of the seat's stroke (ISO 7096:2000 §5.2).
pub const AMPLITUDE_OF_STROKE: f64 = 0.40;
/// Platform peak-to-peak displacement for a seat without end-stops, m (wbv's choice).
pub const DEFAULT_PEAK_TO_PEAK_M: f64 = 0.040;
/// Steps a sweep takes per octave.
pub const STEPS_PER_OCTAVE: f64 = 12.0;
/// Golden-section steps of the refinement (the bracket of two steps shrinks to
/// 0.618¹⁶ ≈ 5·10⁻⁴ of it; the peak's height errs by the square of that).
pub const REFINE_STEPS: usize = 16;

/// How to run the damping test.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingOptions {
    /// Inert mass on the seat, kg (ISO 7096: 75 kg).
    pub mass_kg: f64,
    /// Sweep range, Hz (None: half to twice the lowest undamped natural frequency).
    pub range_hz: Option<(f64, f64)>,
    /// Platform peak-to-peak displacement, m (None: 40 % of the stroke, or 40 mm).
    pub peak_to_peak_m: Option<f64>,
    /// Sample rate, Hz (None: as the SEAT runs choose it, and at least 40 samples per period
    /// of the highest frequency swept).
    pub rate_hz: Option<f64>,
}

impl Default for DampingOptions {
    fn default() -> Self {
        DampingOptions { mass_kg: DAMPING_TEST_MASS_KG, range_hz: None, peak_to_peak_m: None, rate_hz: None }
    }
}

/// The damping test's result.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingTest {
    /// Inert mass, kg.
    pub mass_kg: f64,
    /// Platform peak-to-peak displacement, m.
    pub peak_to_peak_m: f64,
    /// Range swept, Hz.
    pub range_hz: (f64, f64),
    /// Resonance found, Hz.
    pub resonance_hz: f64,
    /// Transmissibility at resonance (dimensionless).
    pub transmissibility: f64,
    /// The steps: (frequency Hz, transmissibility).
    pub sweep: Vec<(f64, f64)>,
    /// The linear seat's FRF peak in the range: (Hz, value), for comparison.
    pub frf_peak: (f64, f64),
    /// Whether the piecewise-linear simulator ran (end-stops).
    pub nonlinear: bool,
    /// Impacts on the end-stops during the run at resonance (None: no stops).
    pub stop_impacts: Option<usize>,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Assumptions, in words.
    pub notes: Vec<String>,
}

struct Sine {
    amp: f64,
    omega: f64,
}

impl RoadInput for Sine {
    fn contacts(&self) -> usize {
        1
    }

    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        for i in 0..len {
            let t = (k0 + i) as f64 * dt;
            let (s, c) = (self.omega * t).sin_cos();
            u[i] = self.amp * s;
            udot[i] = self.amp * self.omega * c;
        }
    }

    fn describe(&self) -> String {
        format!("sinusoidal platform, {} m at {} Hz", self.amp, self.omega / (2.0 * PI))
    }
}

/// The seat's stroke: the smallest finite stroke of the links on its seat body, m.
pub fn seat_stroke(seat: &Model) -> Option<f64> {
    let body = seat.seat_body()?;
    seat.links.iter().filter(|l| l.upper == body || l.lower == body).filter_map(|l| l.stops.map(|s| s.stroke())).filter(|s| s.is_finite()).reduce(f64::min)
}

/// Transmissibility of one step at `f` Hz: r.m.s. of the seat over the platform acceleration
/// over whole periods after the warm-up (the step's rate is `rate` raised to a whole number of
/// samples per period).
fn step(rig: &TestRig, f: f64, amp: f64, rate: f64, warm_s: f64) -> Result<(f64, Option<usize>), SeatTestError> {
    // A whole number of samples per period: the rate raised to the next multiple of f.
    let per = (rate / f).ceil();
    let rate = per * f;
    let warm_periods = (warm_s * f).ceil().max(1.0);
    let measured_periods = (2.0 * f).ceil().max(4.0);
    let warm = (warm_periods * per) as usize;
    let total = ((warm_periods + measured_periods) * per) as usize;
    let mut road = Sine { amp, omega: 2.0 * PI * f };
    let (acc, impacts) = simulate_seat(rig, &mut road, rate, total)?;
    let tail = &acc[warm..];
    let seat = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
    let platform = amp * (2.0 * PI * f).powi(2) / std::f64::consts::SQRT_2;
    Ok((seat / platform, impacts))
}

/// Runs the damping test on the seat part `seat` (named `seat_name`).
pub fn damping_test(seat: &Model, seat_name: &str, opts: &DampingOptions) -> Result<DampingTest, SeatTestError> {
    let rig = TestRig::new(seat, seat_name, opts.mass_kg, &Occupant::Rigid)?;
    let mut notes = vec![format!("The seat loaded by a {} kg inert mass (ISO 7096), a rigid mass on the seat body.", opts.mass_kg)];
    let (lo, hi) = match opts.range_hz {
        Some(r) => r,
        None => {
            let (range, fn0) = default_range(&rig)?;
            notes.push(format!("Assumption (wbv): swept from half to twice the lowest undamped natural frequency of the loaded seat ({fn0:.3} Hz)."));
            range
        }
    };
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo * 1.01 && hi <= 100.0) {
        return Err(SeatTestError::SweepRange { lo_hz: lo, hi_hz: hi });
    }
    let pp = match (opts.peak_to_peak_m, seat_stroke(seat)) {
        (Some(p), _) => {
            if !(p.is_finite() && p > 0.0) {
                return Err(SeatTestError::PlatformDisplacement { metres: p });
            }
            p
        }
        (None, Some(stroke)) => {
            notes.push(format!(
                "Assumption (wbv): platform peak-to-peak displacement {:.1} mm, 40 % of the seat's {:.0} mm stroke (ISO 7096:2000 §5.2's platform amplitude for running in a seat at its natural frequency; the damping test's own amplitude was not available).",
                AMPLITUDE_OF_STROKE * stroke * 1e3,
                stroke * 1e3
            ));
            AMPLITUDE_OF_STROKE * stroke
        }
        (None, None) => {
            notes.push(format!(
                "Assumption (wbv): platform peak-to-peak displacement {} mm (the seat has no end-stops, so no stroke to take 40 % of).",
                DEFAULT_PEAK_TO_PEAK_M * 1e3
            ));
            DEFAULT_PEAK_TO_PEAK_M
        }
    };
    let amp = pp / 2.0;
    let rate = opts.rate_hz.unwrap_or_else(|| run_rate(&rig, None).max((40.0 * hi / 100.0).ceil() * 100.0));
    let decay = slowest_decay(&rig);
    let warm_s = if decay.is_finite() { WARM_UP_TIME_CONSTANTS / decay } else { 60.0 }.min(120.0);
    // The sweep.
    let steps = ((hi / lo).log2() * STEPS_PER_OCTAVE).ceil().max(2.0) as usize;
    let freqs: Vec<f64> = (0..=steps).map(|i| lo * (hi / lo).powf(i as f64 / steps as f64)).collect();
    let mut sweep = Vec::with_capacity(freqs.len());
    for &f in &freqs {
        sweep.push((f, step(&rig, f, amp, rate, warm_s)?.0));
    }
    let (ibest, &(fbest, tbest)) = sweep.iter().enumerate().max_by(|a, b| a.1 .1.total_cmp(&b.1 .1)).ok_or(SeatTestError::EmptySweep)?;
    if ibest == 0 || ibest == sweep.len() - 1 {
        return Err(SeatTestError::NoResonance { f_min_hz: lo, f_max_hz: hi, at_hz: fbest, peak: tbest });
    }
    // Golden section on ln f between the neighbours of the largest step.
    let eval = |lnf: f64| step(&rig, lnf.exp(), amp, rate, warm_s).map(|x| x.0);
    let (mut a, mut b) = (freqs[ibest - 1].ln(), freqs[ibest + 1].ln());
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (eval(c)?, eval(d)?);
    for _ in 0..REFINE_STEPS {
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            gc = eval(c)?;
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            gd = eval(d)?;
        }
    }
    let (mut resonance_hz, mut transmissibility) = if gc > gd { (c.exp(), gc) } else { (d.exp(), gd) };
    if tbest > transmissibility {
        (resonance_hz, transmissibility) = (fbest, tbest);
    }
    let stop_impacts = if rig.model.is_nonlinear() { step(&rig, resonance_hz, amp, rate, warm_s)?.1 } else { None };
    let frf_peak = frf_peak(&rig, lo, hi)?;
    if rig.model.is_nonlinear() {
        notes.push("The seat has end-stops: each step is a piecewise-linear run; where the stops are hit the transmissibility departs from the linear FRF peak.".into());
    }
    notes.push("Transmissibility: r.m.s. seat-surface over r.m.s. platform acceleration, unweighted, over whole periods after a warm-up.".into());
    Ok(DampingTest {
        mass_kg: opts.mass_kg,
        peak_to_peak_m: pp,
        range_hz: (lo, hi),
        resonance_hz,
        transmissibility,
        sweep,
        frf_peak,
        nonlinear: rig.model.is_nonlinear(),
        stop_impacts,
        rate_hz: rate,
        notes,
    })
}

/// The default sweep range of the damping test on `rig`: half to twice its lowest undamped
/// natural frequency, ((Hz, Hz), that frequency in Hz).
pub fn default_range(rig: &TestRig) -> Result<((f64, f64), f64), SeatTestError> {
    let modes = crate::freq::modes::modal_analysis(&rig.sys)?;
    let fn0 = modes.undamped_hz.iter().cloned().filter(|f| *f > 0.0).fold(f64::INFINITY, f64::min);
    if !fn0.is_finite() {
        return Err(SeatTestError::NoNaturalFrequency);
    }
    Ok(((0.5 * fn0, 2.0 * fn0), fn0))
}

/// The damping test of the linear seat (end-stops ignored) without the time sweep: the FRF
/// peak of `seat` (a seat part named `seat_name`) under the 75 kg inert mass in the default
/// sweep range, which is what [`damping_test`] reports as `frf_peak` and what its
/// transmissibility at resonance equals for a linear seat. (Hz, transmissibility).
pub fn linear_damping_peak(seat: &Model, seat_name: &str) -> Result<(f64, f64), SeatTestError> {
    let rig = TestRig::new(seat, seat_name, DAMPING_TEST_MASS_KG, &Occupant::Rigid)?;
    let ((lo, hi), _) = default_range(&rig)?;
    frf_peak(&rig, lo, hi)
}

/// The largest |H| of the rig's linear seat in [lo, hi] Hz: a 2000-point log grid, then a
/// golden-section search about its largest point. (Hz, value).
pub fn frf_peak(rig: &TestRig, lo: f64, hi: f64) -> Result<(f64, f64), SeatTestError> {
    let map = rig.sys.outputs();
    let row = map.row(&rig.seat_body, OutputKind::Displacement).ok_or_else(|| SeatTestError::NoSeatBody { seat: rig.model.model.name.clone() })?;
    let mut ev = FrfEvaluator::new(&rig.sys, &map, &[row]);
    let mut h = [C64::new(0.0, 0.0)];
    let mut mag = |lnf: f64| -> Result<f64, SeatTestError> {
        ev.eval(2.0 * PI * lnf.exp(), &mut h)?;
        Ok(h[0].norm())
    };
    let n = 2000;
    let (la, lb) = (lo.ln(), hi.ln());
    let mut best = (la, mag(la)?);
    for i in 1..=n {
        let x = la + (lb - la) * i as f64 / n as f64;
        let v = mag(x)?;
        if v > best.1 {
            best = (x, v);
        }
    }
    let dx = (lb - la) / n as f64;
    let (mut a, mut b) = ((best.0 - dx).max(la), (best.0 + dx).min(lb));
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if mag(c)? > mag(d)? {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    let v = mag(x)?;
    Ok(if v >= best.1 { (x.exp(), v) } else { (best.0.exp(), best.1) })
}
