//! The SEAT value of a measured pair: platform and seat-surface vertical records, each assessed
//! by the one ISO 2631 assessment (`wbv_iso2631::assessment`, Wk on the z axis), SEAT the ratio
//! of their a_w. The records must be simultaneous: the same rate and the same length.

use super::SeatTestError;
use wbv_iso2631::assessment::{assess_series, AxisSpec, Setup, ShockRequest};
use wbv_iso2631::{Assessment, Axis};

/// Rates closer than this (relative) are the same rate.
pub const RATE_TOLERANCE: f64 = 1e-6;

/// The SEAT value of a measured pair.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredSeat {
    /// SEAT value: seat a_w over platform a_w (dimensionless).
    pub seat: f64,
    /// Platform a_w (Wk), m/s².
    pub platform_aw: f64,
    /// Seat-surface a_w (Wk), m/s².
    pub seat_aw: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Samples in each record.
    pub samples: usize,
    /// The assessment of the platform record.
    pub platform: Assessment,
    /// The assessment of the seat record.
    pub seat_assessment: Assessment,
}

/// The SEAT value of the platform record `platform` (m/s², at `platform_rate_hz` Hz) and the
/// seat record `seat` (m/s², at `seat_rate_hz`), both vertical.
pub fn measured_seat(platform: &[f64], platform_rate_hz: f64, seat: &[f64], seat_rate_hz: f64) -> Result<MeasuredSeat, SeatTestError> {
    if !(platform_rate_hz.is_finite()
        && seat_rate_hz.is_finite()
        && (platform_rate_hz - seat_rate_hz).abs() <= RATE_TOLERANCE * platform_rate_hz.abs().max(seat_rate_hz.abs()))
    {
        return Err(SeatTestError::Rates { platform_hz: platform_rate_hz, seat_hz: seat_rate_hz });
    }
    if platform.len() != seat.len() {
        return Err(SeatTestError::Lengths { platform: platform.len(), seat: seat.len() });
    }
    let setup = || Setup { shock: ShockRequest::Never, ..Setup::seat_health(None) };
    let assess = |x: &[f64], what: &str| assess_series(setup(), platform_rate_hz, &[(AxisSpec::new(Axis::Z, what), x)], Vec::new(), Vec::new(), 0.0);
    let p = assess(platform, "platform (z)")?;
    let s = assess(seat, "seat surface (z)")?;
    let aw = |a: &Assessment| a.axis(Axis::Z).map(|x| x.aw).unwrap_or(0.0);
    let (platform_aw, seat_aw) = (aw(&p), aw(&s));
    if !(platform_aw > 0.0) {
        return Err(SeatTestError::ZeroPlatformVibration);
    }
    Ok(MeasuredSeat { seat: seat_aw / platform_aw, platform_aw, seat_aw, rate_hz: platform_rate_hz, samples: platform.len(), platform: p, seat_assessment: s })
}
