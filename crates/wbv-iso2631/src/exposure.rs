//! Daily exposure: A(8) and VDV over a working day, Directive 2002/44/EC action and limit
//! values, and the time to reach them.

use crate::error::{check_duration, Iso2631Error};

/// Reference duration of A(8), s (8 h).
pub const EIGHT_HOURS_S: f64 = 8.0 * 3600.0;
/// Directive 2002/44/EC Art. 3: daily exposure action value, A(8) in m/s².
pub const ACTION_A8: f64 = 0.5;
/// Directive 2002/44/EC Art. 3: daily exposure limit value, A(8) in m/s².
pub const LIMIT_A8: f64 = 1.15;
/// Directive 2002/44/EC Art. 3: action value expressed as VDV, m/s^1.75.
pub const ACTION_VDV: f64 = 9.1;
/// Directive 2002/44/EC Art. 3: limit value expressed as VDV, m/s^1.75.
pub const LIMIT_VDV: f64 = 21.0;
/// Multiplying factor of the horizontal axes in the Directive's assessment (Annex B.1).
pub const K_HORIZONTAL: f64 = 1.4;

/// One operation of a working day: a level held for a duration.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Operation {
    /// Weighted r.m.s. acceleration (already multiplied by any k factor), m/s².
    pub aw: f64,
    /// Daily duration, s.
    pub duration_s: f64,
}

impl Operation {
    /// Validated constructor: `aw` finite and ≥ 0, `duration_s` finite and ≥ 0.
    pub fn new(aw: f64, duration_s: f64) -> Result<Self, Iso2631Error> {
        check_duration("operation duration", duration_s)?;
        if !(aw.is_finite() && aw >= 0.0) {
            return Err(Iso2631Error::invalid("operation level", format!("must be a finite non-negative m/s²; got {aw}")));
        }
        Ok(Operation { aw, duration_s })
    }
}

/// A(8) = √(Σ a_i² T_i / 8 h), m/s². Operations with negative or non-finite values contribute
/// nothing; use [`a8_checked`] to reject them.
pub fn a8(ops: &[Operation]) -> f64 {
    let s: f64 = ops.iter().filter(|o| o.aw.is_finite() && o.duration_s.is_finite() && o.duration_s >= 0.0).map(|o| o.aw * o.aw * o.duration_s).sum();
    (s / EIGHT_HOURS_S).sqrt()
}

/// [`a8`] that rejects negative durations and invalid levels.
pub fn a8_checked(ops: &[Operation]) -> Result<f64, Iso2631Error> {
    for o in ops {
        Operation::new(o.aw, o.duration_s)?;
    }
    Ok(a8(ops))
}

/// One operation measured on three axes (unscaled a_w per axis, m/s²).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisOperation {
    /// a_wx, m/s² (Wd).
    pub awx: f64,
    /// a_wy, m/s² (Wd).
    pub awy: f64,
    /// a_wz, m/s² (Wk).
    pub awz: f64,
    /// Daily duration, s.
    pub duration_s: f64,
}

/// The Directive's daily exposure: A(8) of each axis (x and y with the 1.4 factor) and the
/// highest, which is the one compared with the action and limit values.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DirectiveA8 {
    /// A_x(8) = A(8) of 1.4·a_wx, m/s².
    pub x: f64,
    /// A_y(8) = A(8) of 1.4·a_wy, m/s².
    pub y: f64,
    /// A_z(8) = A(8) of a_wz, m/s².
    pub z: f64,
    /// The highest of the three, m/s².
    pub governing: f64,
    /// Which axis governs: 'x', 'y' or 'z'.
    pub governing_axis: char,
}

/// A(8) per axis on the Directive's basis (2002/44/EC Annex B.1): each axis separately over
/// all operations, x and y scaled by 1.4; the highest governs.
pub fn a8_directive(ops: &[AxisOperation]) -> Result<DirectiveA8, Iso2631Error> {
    let axis = |f: &dyn Fn(&AxisOperation) -> f64| -> Result<f64, Iso2631Error> {
        let v: Vec<Operation> = ops.iter().map(|o| Operation::new(f(o), o.duration_s)).collect::<Result<_, _>>()?;
        Ok(a8(&v))
    };
    let x = axis(&|o| K_HORIZONTAL * o.awx)?;
    let y = axis(&|o| K_HORIZONTAL * o.awy)?;
    let z = axis(&|o| o.awz)?;
    let (governing, governing_axis) = [(x, 'x'), (y, 'y'), (z, 'z')].into_iter().fold((f64::NEG_INFINITY, 'z'), |b, c| if c.0 > b.0 { c } else { b });
    Ok(DirectiveA8 { x, y, z, governing, governing_axis })
}

/// A VDV measured over `measured_s` and the daily time `exposure_s` at that condition.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VdvOperation {
    /// Measured VDV (with any k factor applied), m/s^1.75.
    pub vdv: f64,
    /// Measurement duration, s.
    pub measured_s: f64,
    /// Daily exposure at this condition, s.
    pub exposure_s: f64,
}

/// Daily VDV: (Σ VDV_i⁴ · T_exp,i/T_meas,i)^¼, m/s^1.75 — each VDV scaled to its daily
/// duration by VDV·(T_exp/T_meas)^¼, then fourth-power summed.
pub fn vdv_day(ops: &[VdvOperation]) -> Result<f64, Iso2631Error> {
    let mut s = 0.0;
    for o in ops {
        check_duration("exposure duration", o.exposure_s)?;
        check_duration("measurement duration", o.measured_s)?;
        if !(o.measured_s > 0.0) {
            return Err(Iso2631Error::invalid("measurement duration", "must be positive to scale a VDV"));
        }
        if !(o.vdv.is_finite() && o.vdv >= 0.0) {
            return Err(Iso2631Error::invalid("VDV", format!("must be finite and non-negative; got {}", o.vdv)));
        }
        let v2 = o.vdv * o.vdv;
        s += v2 * v2 * o.exposure_s / o.measured_s;
    }
    Ok(s.sqrt().sqrt())
}

/// Hours of exposure at level `aw` (m/s²) for A(8) to reach `threshold` (m/s²):
/// 8 h·(threshold/aw)². Infinite for `aw` ≤ 0.
pub fn hours_to_reach_a8(aw: f64, threshold: f64) -> f64 {
    if !(aw > 0.0) {
        return f64::INFINITY;
    }
    8.0 * (threshold / aw).powi(2)
}

/// Hours of exposure for a VDV of `vdv` (m/s^1.75) measured over `measured_s` (s) to reach
/// `threshold` (m/s^1.75): T_meas·(threshold/VDV)⁴. Infinite for `vdv` ≤ 0.
pub fn hours_to_reach_vdv(vdv: f64, measured_s: f64, threshold: f64) -> f64 {
    if !(vdv > 0.0) {
        return f64::INFINITY;
    }
    measured_s / 3600.0 * (threshold / vdv).powi(4)
}

/// Formats a duration in hours for people: "3 h 10 min", "45 min", "< 1 min", "> 24 h"
/// (a working day cannot be longer), and "never" for infinite or invalid values.
pub fn format_hours(h: f64) -> String {
    if h.is_nan() || h < 0.0 || h == f64::INFINITY {
        return "never".to_string();
    }
    if h > 24.0 {
        return "> 24 h".to_string();
    }
    let minutes = (h * 60.0).round() as u64;
    if minutes == 0 {
        return "< 1 min".to_string();
    }
    match (minutes / 60, minutes % 60) {
        (0, m) => format!("{m} min"),
        (hh, 0) => format!("{hh} h"),
        (hh, m) => format!("{hh} h {m} min"),
    }
}
