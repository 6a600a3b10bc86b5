//! ISO 2631-5:2018, vertical multiple shocks: spinal response, acceleration dose D_z, daily
//! dose D_zd (one or several daily conditions), daily compressive stress S_d, the factor R and
//! the probability of an adverse health effect for men and women, with the standard's
//! applicability limits checked.
//!
//! The chain (symbols of the 2018 edition; accelerations m/s², stresses MPa):
//! 1. Formula 1–2: the seat z acceleration a_z(t), conditioned (mean removed), passes the
//!    seat-to-spine transfer function H(s) = q(s; ω₁, ζ₁) / Π_{k=2..7} q(s; ω_k, ζ_k) with
//!    q(s; ω, ζ) = 1 + 2ζ s/ω + s²/ω² ([`TRANSFER_ZERO`], [`TRANSFER_POLES`]); H(0) = 1.
//!    Streaming here ([`SpinalDose`], design in `filter`), checked against the definition
//!    applied by FFT.
//! 2. Formula 3: D_z = 1.07·(Σ A_zi⁶)^⅙ over the positive peaks A_zi of the response (the
//!    maximum between two zero crossings).
//! 3. Formula 4: D_zd = D_z·(t_d/t_m)^⅙; Formula 5 for several daily conditions j:
//!    D_zd = [Σ_j D_zj⁶·t_dj/t_mj]^⅙ ([`daily_dose`]).
//! 4. Annex C: S_d = m_z·D_zd (C.1); R = [Σ_{i=0}^{n−1} (S_d·N^⅙ / (S_u(b+i) − S_stat))⁶]^⅙
//!    with S_u(age) = 6.75 − S_age·age (C.3, C.4); P = 1 − exp(−(R/α)^β) (C.5, Table C.1)
//!    ([`ShockAssessment`]).
//!
//! **What is sourced and what is assumed.** We have not had the text of ISO 2631-5:2018. The
//! scope (seated persons; unweighted vertical acceleration at the seat beneath the ischial
//! tuberosities; peaks up to 137.3 m/s² (14 g); 0.01–80 Hz bandwidth; injury to the vertebral
//! end-plates of the lumbar spine by compression) is from the standard's published abstract.
//! Every *coefficient* — the transfer function, 1.07, m_z, the strength regression, the
//! Weibull constants, Table C.2 and the Annex C example itself — is as transcribed by the
//! open-source implementation phonometry (J. M. Requena Plens), **not checked against the
//! standard's text**. Cross-checks that do not depend on trusting one transcription: the
//! transcribed Annex D digital filter (256 Hz) matches Formula 1; the Weibull constants give
//! 10/50/90 % at the Table C.2 values of R; the Annex C example (male R 1.22, P 0.37; female
//! S_d 1.40 MPa, R 0.97) is reproduced. The one value chosen by us is S_stat = 0.281 MPa for
//! both sexes ([`S_STAT_MPA`]). Each constant's doc says which it is; [`ShockAssessment`]
//! returns the same in its `basis` and `assumptions` for output.

mod dose;
mod filter;
mod risk;

pub use dose::{daily_dose, dose_from_peaks, DailyCondition, ShockDose, SpinalDose};
pub use risk::{
    daily_stress, daily_stress_mpa, injury_probability, r_factor, r_for_probability, ultimate_strength_mpa, ExposureHistory, Sex, SexConstants, ShockAssessment,
};

use crate::complex::C64;

/// Transfer-function zero (ω₁ rad/s, ζ₁) of Formula 1 — transcribed (phonometry), not checked
/// against the text; cross-checked against the transcribed Annex D filter.
pub const TRANSFER_ZERO: (f64, f64) = (34.0, 0.35);
/// Transfer-function poles (ω_k rad/s, ζ_k), k = 2…7, of Formula 1 — transcribed, as above.
pub const TRANSFER_POLES: [(f64, f64); 6] = [(31.0, 0.21), (230.0, 0.88), (260.0, 0.80), (320.0, 0.40), (380.0, 0.75), (420.0, 0.65)];
/// Amplitude factor of D_z in Formula 3 (dimensionless) — transcribed, not checked.
pub const DOSE_FACTOR: f64 = 1.07;
/// Lowest sampling rate accepted, Hz: the 0.01–80 Hz measurement bandwidth of the scope needs a
/// Nyquist frequency of at least 80 Hz. At this rate the streaming filter matches Formula 1
/// within 0.19 % r.m.s. over 0…80 Hz (the floor: at exactly fs/2 a real digital filter is real,
/// while H(80 Hz) is not), and the dose of noise and shocks agrees with Formula 2 by FFT to
/// 0.01 % (tests/shock_fft.rs).
pub const MIN_RATE_HZ: f64 = 160.0;
/// Measurement bandwidth of the scope (Hz): 0.01 to 80 — sourced (published abstract).
pub const BANDWIDTH_HZ: (f64, f64) = (0.01, 80.0);
/// Largest unweighted peak of the seat acceleration the method applies to, m/s² (14 g) —
/// sourced (published abstract).
pub const MAX_PEAK_M_S2: f64 = 137.3;
/// Acceleration of gravity used by Annex C, m/s².
pub const GRAVITY_M_S2: f64 = 9.81;
/// Static compressive stress S_stat of the lumbar spine, MPa, used for both sexes —
/// **assumption**. Annex C prints 0.281 MPa (as reported by phonometry, which itself uses
/// m_z·9.81 instead). With 0.281 both printed examples are reproduced (male R = 1.219 → 1.22,
/// female R = 0.969 → 0.97); with m_z·9.81 the female gives 0.962 (→ 0.96).
pub const S_STAT_MPA: f64 = 0.281;

/// Formula 1 at `f_hz` (Hz), complex.
pub(crate) fn transfer_complex(f_hz: f64) -> C64 {
    let s = C64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
    TRANSFER_POLES.iter().fold(filter::quadratic(s, TRANSFER_ZERO), |h, &p| h / filter::quadratic(s, p))
}

/// The analog seat-to-spine transfer function (Formula 1) at `f_hz` (Hz): (magnitude, phase rad).
pub fn transfer_response(f_hz: f64) -> (f64, f64) {
    let h = transfer_complex(f_hz);
    (h.norm(), h.arg())
}
