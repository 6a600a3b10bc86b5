//! Static equilibrium under gravity: how far each DOF settles and each link deflects when the
//! model is put down on a flat road.

use crate::assembly::{DofKind, LinearSystem};
use crate::error::{Result, WbvError};
use nalgebra::DVector;

/// Static displacement of every DOF under gravity `g` (m/s², e.g. 9.81), m and rad:
/// q = K⁻¹·f with f = −m·g on each heave DOF (z up) and zero moments (gravity acts at each
/// body's centre of gravity). The road is flat (u = 0).
pub fn static_deflection(sys: &LinearSystem, g: f64) -> Result<DVector<f64>> {
    if !g.is_finite() {
        return Err(WbvError::Option(format!("gravity must be finite, got {g} m/s²")));
    }
    let f = DVector::from_iterator(sys.n(), sys.dofs.iter().enumerate().map(|(i, d)| if d.kind == DofKind::Heave { -sys.m[(i, i)] * g } else { 0.0 }));
    sys.k
        .clone()
        .cholesky()
        .map(|c| c.solve(&f))
        .ok_or_else(|| WbvError::Option("the stiffness matrix is not positive definite: the model has no static equilibrium".into()))
}

/// Static deflection of every link under gravity, m (upper point minus lower point: negative
/// when compressed), with its name, in model order.
pub fn static_link_deflections(sys: &LinearSystem, g: f64) -> Result<Vec<(String, f64)>> {
    let q = static_deflection(sys, g)?;
    Ok(sys.links.iter().map(|l| (l.name.clone(), l.a.dot(&q))).collect())
}
