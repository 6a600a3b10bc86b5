//! The exact steady response to a sinusoidal road, from the frequency response: no transient,
//! no time step. A sine road u_j(t) = A·sin(ωt + φ_j) = Im(A e^{iφ_j} e^{iωt}) gives
//! y(t) = Im(Y e^{iωt}) with Y = Σ_j H_j(iω) A e^{iφ_j}; its r.m.s. is |Y|/√2.

use super::frf::FrfEvaluator;
use super::C64;
use crate::assembly::{LinearSystem, OutputKind, OutputMap};
use crate::error::{AnalysisError, Result, WbvError};
use crate::road::SineRoad;
use std::f64::consts::PI;
use wbv_iso2631::Weighting;

/// Steady complex amplitude of every row of `map` for complex road amplitudes `u` (m, one per
/// contact) at `omega` (rad/s); the time signal is Im(Y e^{iωt}), in each row's unit.
pub fn steady_response(sys: &LinearSystem, map: &OutputMap, omega: f64, u: &[C64]) -> Result<Vec<C64>> {
    if u.len() != sys.contacts.len() {
        return Err(AnalysisError::AmplitudeCount { given: u.len(), contacts: sys.contacts.len() }.into());
    }
    let rows: Vec<usize> = (0..map.names.len()).collect();
    let mut ev = FrfEvaluator::new(sys, map, &rows);
    let mut out = vec![C64::new(0.0, 0.0); rows.len()];
    ev.eval_with_inputs(omega, u, &mut out)?;
    Ok(out)
}

/// Complex amplitudes of the contacts of a sine road, m: A e^{iφ_j}.
pub fn sine_amplitudes(road: &SineRoad) -> Vec<C64> {
    let a = road.spec().amplitude_m;
    road.phases().iter().map(|&p| C64::from_polar(a, p)).collect()
}

/// Steady r.m.s. of every row of `sys.outputs()` (same order, each row's unit) over the sine
/// road: |Y|/√2, exact.
pub fn steady_rms(sys: &LinearSystem, road: &SineRoad) -> Result<Vec<f64>> {
    let y = steady_response(sys, &sys.outputs(), road.omega(), &sine_amplitudes(road))?;
    Ok(y.iter().map(|v| v.norm() / 2f64.sqrt()).collect())
}

/// Exact Wk-weighted r.m.s. of the steady acceleration of DOF `dof` (the seat), m/s²:
/// |Y|·|Wk(f)|/√2 with the analog weighting of ISO 2631-1.
pub fn steady_weighted_rms(sys: &LinearSystem, dof: &str, road: &SineRoad) -> Result<f64> {
    let y = steady_amplitude(sys, dof, road)?;
    let f = road.omega() / (2.0 * PI);
    Ok(y.norm() * Weighting::Wk.analog_response(f).0 / 2f64.sqrt())
}

fn steady_amplitude(sys: &LinearSystem, dof: &str, road: &SineRoad) -> Result<C64> {
    let map = sys.outputs();
    let row = map.row(dof, OutputKind::Acceleration).ok_or_else(|| unknown_dof(sys, dof))?;
    let mut ev = FrfEvaluator::new(sys, &map, &[row]);
    let mut out = [C64::new(0.0, 0.0)];
    ev.eval_with_inputs(road.omega(), &sine_amplitudes(road), &mut out)?;
    Ok(out[0])
}

/// `periods` whole periods of the steady acceleration of DOF `dof` (m/s² or rad/s²) sampled at
/// `rate_hz` from t = 0, for ISO 2631 figures computed from a time record. The number of
/// samples is rounded to the nearest integer, so a period that is not a whole number of samples
/// is off by at most half a sample; ask for several periods to make that negligible.
pub fn steady_acceleration_series(sys: &LinearSystem, dof: &str, road: &SineRoad, rate_hz: f64, periods: usize) -> Result<Vec<f64>> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(AnalysisError::OutOfRange { what: "rate", rule: "be positive and finite".into(), got: format!("{rate_hz} Hz") }.into());
    }
    let y = steady_amplitude(sys, dof, road)?;
    let w = road.omega();
    if w <= 0.0 {
        return Err(AnalysisError::NoExcitation.into());
    }
    let samples = ((periods.max(1) as f64) * 2.0 * PI / w * rate_hz).round().max(1.0) as usize;
    Ok((0..samples).map(|k| (y * C64::from_polar(1.0, w * k as f64 / rate_hz)).im).collect())
}

pub(crate) fn unknown_dof(sys: &LinearSystem, name: &str) -> WbvError {
    AnalysisError::UnknownDof { name: name.to_string(), known: sys.dofs.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ") }.into()
}
