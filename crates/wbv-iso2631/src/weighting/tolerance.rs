//! ISO 8041-1 tolerance of a digital weighting, magnitude and phase, and the search for the
//! lowest sampling rate that meets it.
//!
//! **Magnitude** (ISO 8041-1, whole-body): |H_d|/|H_a| within +12 %/−11 % between 10^−0.2 and
//! 10^1.8 Hz (the "inner" band) and within +26 %/−21 % out to 10^−0.6 and 10^2.2 Hz (the
//! "outer" band). Those limits are f1·10^±0.2 and f2·10^±0.2 for f1 = 0.4 Hz, f2 = 100 Hz;
//! for the weightings with other band limits (Wf, Wm, Wh) the same relation to f1 and f2 is
//! used (an assumption: ISO 8041-1 gives per-weighting ranges we do not have in the reference).
//!
//! **Phase** (our own requirement, an assumption: the reference tables give magnitudes only).
//! The weightings are defined as transfer functions, so with phase; a phase error alone moves
//! the weighted waveform, and with it peak, VDV and MTVV of transient signals, even where the
//! magnitude is exact. A phase error Δφ at exact magnitude puts the complex response at a
//! distance |e^{jΔφ} − 1| = 2 sin(Δφ/2) from the analog one; we allow no more than the
//! magnitude tolerance allows, the smaller side of it: 2 sin(Δφ/2) ≤ 0.11, Δφ ≤ 6.3°, over the
//! inner band. It is not applied in the outer band: there the top end meets Nyquist at the low
//! rates, where a real digital filter's response is forced real, and no causal filter of any
//! order can follow the analog phase.
//!
//! **Where.** On a dense grid (48 points an octave, with the one-third-octave centres) over the
//! whole part of the tolerance band below Nyquist, not only up to some frequency; and the whole
//! inner band must lie below Nyquist — a rate that cannot carry the inner band is not a rate at
//! which the weighting exists, however good the response below Nyquist.

use super::{DigitalWeighting, Weighting};

/// Inner-band tolerance on |H_d|/|H_a|.
pub const INNER_TOL: (f64, f64) = (0.89, 1.12);
/// Outer-band tolerance on |H_d|/|H_a|.
pub const OUTER_TOL: (f64, f64) = (0.79, 1.26);
/// Inner-band tolerance on the phase of H_d/H_a, rad: 2·asin(0.11/2) = 6.3° (see the module
/// notes: an assumption, not from ISO 8041-1).
pub const INNER_PHASE_TOL_RAD: f64 = 0.110_055_533_962_201_76;
/// Grid points an octave of the check.
const CHECK_PER_OCTAVE: f64 = 48.0;

/// The inner and outer tolerance bands of `w`, Hz: ((inner_lo, inner_hi), (outer_lo, outer_hi)).
pub fn tolerance_bands_hz(w: Weighting) -> ((f64, f64), (f64, f64)) {
    let (f1, f2) = w.band_limits_hz();
    let k = 10f64.powf(0.2);
    ((f1 * k, f2 / k), (f1 / k, f2 * k))
}

/// The exact one-third-octave frequencies 10^(n/10) Hz in `[lo, hi]` (small slack for rounding).
pub fn third_octave_grid(lo: f64, hi: f64) -> Vec<f64> {
    let n0 = (10.0 * lo.log10() - 1e-6).ceil() as i32;
    let n1 = (10.0 * hi.log10() + 1e-6).floor() as i32;
    (n0..=n1).map(|n| 10f64.powf(n as f64 / 10.0)).collect()
}

/// Result of checking a design against the tolerance.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ToleranceReport {
    /// Whether every checked grid point is within tolerance (and the inner band is below Nyquist).
    pub pass: bool,
    /// Largest relative magnitude deviation ||H_d/H_a| − 1| found on the grid (dimensionless).
    pub worst_deviation: f64,
    /// Where, Hz.
    pub worst_at_hz: f64,
    /// Largest phase deviation |arg(H_d/H_a)| in the inner band, rad.
    pub worst_phase_rad: f64,
    /// Where, Hz.
    pub worst_phase_at_hz: f64,
    /// Highest frequency checked, Hz: the top of the outer band or just below Nyquist.
    pub checked_to_hz: f64,
    /// Explanation when it fails.
    pub reason: Option<String>,
}

/// The frequencies of the check from `lo` to `hi` (Hz): a dense log grid and the exact
/// one-third-octave centres, ascending.
fn check_grid(lo: f64, hi: f64) -> Vec<f64> {
    let n = ((hi / lo).log2() * CHECK_PER_OCTAVE).ceil().max(1.0) as usize;
    let mut f: Vec<f64> = (0..=n).map(|i| lo * (hi / lo).powf(i as f64 / n as f64)).collect();
    f.extend(third_octave_grid(lo, hi));
    f.sort_by(f64::total_cmp);
    f
}

/// Checks the digital design of `w` at `fs_hz` against the ISO 8041-1 magnitude tolerance over
/// the whole tolerance band below Nyquist and the phase tolerance over the inner band.
pub fn check(w: Weighting, fs_hz: f64) -> ToleranceReport {
    let ((ilo, ihi), (olo, ohi)) = tolerance_bands_hz(w);
    let nyq = fs_hz / 2.0;
    // written so that a NaN rate fails too
    if nyq.partial_cmp(&(ihi * 1.0001)) != Some(std::cmp::Ordering::Greater) {
        return ToleranceReport {
            pass: false,
            worst_deviation: f64::INFINITY,
            worst_at_hz: ihi,
            worst_phase_rad: f64::INFINITY,
            worst_phase_at_hz: ihi,
            checked_to_hz: 0.0,
            reason: Some(format!("at {fs_hz} Hz the Nyquist frequency, {nyq:.4} Hz, is below the upper end of the inner tolerance band, {ihi:.4} Hz")),
        };
    }
    let d = DigitalWeighting::design_unchecked(w, fs_hz);
    let top = ohi.min(nyq * (1.0 - 1e-6));
    let mut rep = ToleranceReport { pass: true, worst_deviation: 0.0, worst_at_hz: 0.0, worst_phase_rad: 0.0, worst_phase_at_hz: 0.0, checked_to_hz: top, reason: None };
    let mut first_fail: Option<String> = None;
    for f in check_grid(olo, top) {
        let q = d.complex_response(f) / w.analog_complex(f);
        let ratio = q.norm();
        let inner = f >= ilo * 0.9999 && f <= ihi * 1.0001;
        let (lo, hi) = if inner { INNER_TOL } else { OUTER_TOL };
        let dev = (ratio - 1.0).abs();
        if dev > rep.worst_deviation {
            rep.worst_deviation = dev;
            rep.worst_at_hz = f;
        }
        if !(ratio >= lo && ratio <= hi) && first_fail.is_none() {
            first_fail = Some(format!(
                "at {fs_hz} Hz sampling the digital {w} is {:+.1} % off the analog at {f:.3} Hz, outside the ISO 8041-1 \
                 tolerance {:+.0} %/{:+.0} %",
                (ratio - 1.0) * 100.0,
                (hi - 1.0) * 100.0,
                (lo - 1.0) * 100.0
            ));
        }
        if inner {
            let ph = q.arg().abs();
            if ph > rep.worst_phase_rad {
                rep.worst_phase_rad = ph;
                rep.worst_phase_at_hz = f;
            }
            if (ph > INNER_PHASE_TOL_RAD || ph.is_nan()) && first_fail.is_none() {
                first_fail = Some(format!(
                    "at {fs_hz} Hz sampling the digital {w}'s phase is {:.1}° off the analog at {f:.3} Hz, outside the \
                     phase tolerance ±{:.1}° of the inner band",
                    q.arg().to_degrees(),
                    INNER_PHASE_TOL_RAD.to_degrees()
                ));
            }
        }
    }
    if let Some(r) = first_fail {
        rep.pass = false;
        rep.reason = Some(r);
    }
    rep
}

/// A user-facing reason why `fs_hz` is refused for `w`, with the figure.
pub(crate) fn explain_failure(w: Weighting, fs_hz: f64) -> String {
    let rep = check(w, fs_hz);
    match rep.reason {
        Some(r) => r,
        None => format!("below the lowest rate verified against ISO 8041-1 tolerance; worst deviation {:.1} % at {:.3} Hz", rep.worst_deviation * 100.0, rep.worst_at_hz),
    }
}

/// Scans down from 20·f2 in 1 % steps and returns the lowest rate (Hz) above which every step
/// passes. Used to derive [`Weighting::min_sample_rate_hz`] (see the `scan_rates` example).
pub fn scan_min_rate(w: Weighting) -> f64 {
    let (_, f2) = w.band_limits_hz();
    let mut fs = 20.0 * f2;
    let mut last_pass = fs;
    while fs > f2 / 10.0 {
        if check(w, fs).pass {
            last_pass = fs;
        } else {
            break;
        }
        fs *= 0.99;
    }
    last_pass
}
