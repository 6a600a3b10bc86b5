//! Modal analysis: damped modes (eigenvalues of the state matrix) with their shapes, overdamped
//! real roots, and the undamped natural frequencies of K φ = ω² M φ.

use super::C64;
use crate::assembly::LinearSystem;
use crate::error::{Result, WbvError};
use std::f64::consts::PI;

/// One DOF's part in a mode shape, normalised so that the largest DOF is 1∠0°.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeEntry {
    /// DOF name.
    pub dof: String,
    /// Relative amplitude, 0…1 (dimensionless; rotations in rad per unit of the largest DOF).
    pub amplitude: f64,
    /// Phase relative to the largest DOF, degrees in (−180, 180].
    pub phase_deg: f64,
}

/// An oscillatory (complex-pair) mode.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    /// Eigenvalue λ (the one with Im λ > 0), 1/s.
    pub lambda: C64,
    /// Natural frequency |λ|/2π, Hz.
    pub frequency_hz: f64,
    /// Damped frequency Im λ/2π, Hz.
    pub damped_frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| (dimensionless).
    pub damping_ratio: f64,
    /// Displacement part of the eigenvector, by DOF.
    pub shape: Vec<ShapeEntry>,
}

/// A real (overdamped) root: a decay without oscillation.
#[derive(Debug, Clone, PartialEq)]
pub struct RealRoot {
    /// Eigenvalue λ < 0, 1/s.
    pub lambda: f64,
    /// Time constant −1/λ, s.
    pub time_constant_s: f64,
    /// Displacement part of the eigenvector, by DOF.
    pub shape: Vec<ShapeEntry>,
}

/// Everything `wbv modes` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Oscillatory modes, by increasing natural frequency.
    pub modes: Vec<DampedMode>,
    /// Overdamped real roots, slowest first.
    pub overdamped: Vec<RealRoot>,
    /// Undamped natural frequencies √(eig(K, M))/2π, Hz, ascending.
    pub undamped_hz: Vec<f64>,
}

/// Damped modes, overdamped roots and undamped frequencies of `sys`.
pub fn modal_analysis(sys: &LinearSystem) -> Result<ModalAnalysis> {
    let n = sys.n();
    let a = sys.state_space().a;
    let ns = a.nrows();
    let fa = faer::Mat::<f64>::from_fn(ns, ns, |i, j| a[(i, j)]);
    let eig = fa.eigen().map_err(|_| WbvError::Option("the eigenvalues of the state matrix could not be computed".into()))?;
    let (u, s) = (eig.U(), eig.S());
    let s = s.column_vector();
    let scale = (0..ns).map(|j| C64::new(s[j].re, s[j].im).norm()).fold(0.0, f64::max).max(1.0);
    let mut modes = Vec::new();
    let mut overdamped = Vec::new();
    for j in 0..ns {
        let lam = C64::new(s[j].re, s[j].im);
        let q: Vec<C64> = (0..n).map(|i| C64::new(u[(i, j)].re, u[(i, j)].im)).collect();
        let shape = normalise(sys, &q);
        if crate::assembly::is_real_eigenvalue(lam.im, scale) {
            overdamped.push(RealRoot { lambda: lam.re, time_constant_s: -1.0 / lam.re, shape });
        } else if lam.im > 0.0 {
            let wn = lam.norm();
            modes.push(DampedMode { lambda: lam, frequency_hz: wn / (2.0 * PI), damped_frequency_hz: lam.im / (2.0 * PI), damping_ratio: -lam.re / wn, shape });
        }
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    overdamped.sort_by(|a, b| b.time_constant_s.total_cmp(&a.time_constant_s));
    Ok(ModalAnalysis { modes, overdamped, undamped_hz: undamped_frequencies(sys)? })
}

/// Scales the displacement part so the largest |q_i| is 1∠0°.
fn normalise(sys: &LinearSystem, q: &[C64]) -> Vec<ShapeEntry> {
    let big = q.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(C64::new(1.0, 0.0));
    let big = if big.norm() > 0.0 { big } else { C64::new(1.0, 0.0) };
    sys.dofs
        .iter()
        .zip(q)
        .map(|(d, x)| {
            let r = x / big;
            ShapeEntry { dof: d.name.clone(), amplitude: r.norm(), phase_deg: if r.norm() < 1e-12 { 0.0 } else { r.arg().to_degrees() } }
        })
        .collect()
}

/// Undamped natural frequencies, Hz: ω² = eig(M^{-1/2} K M^{-1/2}) (M = LLᵀ by Cholesky, which is
/// M^{1/2} for the diagonal mass matrix of lumped bodies), ascending.
pub fn undamped_frequencies(sys: &LinearSystem) -> Result<Vec<f64>> {
    let chol = sys.m.clone().cholesky().ok_or_else(|| WbvError::Option("the mass matrix is not positive definite".into()))?;
    let linv = chol.l().try_inverse().ok_or_else(|| WbvError::Option("the mass matrix is singular".into()))?;
    let mut s = &linv * &sys.k * linv.transpose();
    s = (&s + s.transpose()) * 0.5;
    let ev = nalgebra::SymmetricEigen::new(s).eigenvalues;
    let mut f: Vec<f64> = ev.iter().map(|&l| l.max(0.0).sqrt() / (2.0 * PI)).collect();
    f.sort_by(|a, b| a.total_cmp(b));
    Ok(f)
}

impl ModalAnalysis {
    /// Time for the slowest free motion to decay to `fraction` of its start, s:
    /// ln(1/fraction)·τ_max with τ = 1/(−Re λ) over every root (a start-up transient is a sum of
    /// such motions, so after this time it is at most `fraction` of its initial size, mode by mode).
    /// Infinite when a root does not decay.
    pub fn settling_time_s(&self, fraction: f64) -> f64 {
        let slowest = self.modes.iter().map(|m| -m.lambda.re).chain(self.overdamped.iter().map(|r| 1.0 / r.time_constant_s)).fold(f64::INFINITY, f64::min);
        if slowest > 0.0 {
            (1.0 / fraction).ln() / slowest
        } else {
            f64::INFINITY
        }
    }
}
