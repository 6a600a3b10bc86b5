//! Frequency domain: the exact steady response to sinusoidal road inputs, frequency response
//! functions, modes, occupant figures and random response to ISO 8608 roads.

pub mod frf;
pub mod lyapunov;
pub mod modes;
pub mod occupant;
pub mod pade;
pub mod random;
pub mod ss;
pub mod steady;
pub mod weighting;

use crate::assembly::{LinearSystem, OutputMap};
use nalgebra::{Complex, DMatrix, DVector};

/// Complex amplitude, in the unit of its output per metre of road.
pub type C64 = Complex<f64>;

/// Steady complex amplitude of every DOF displacement for complex road amplitudes `u` (m) at
/// angular frequency `omega` (rad/s): (K − ω²M + iωC) X = (B_k + iωB_c) U. None when the
/// dynamic stiffness is singular (an undamped resonance hit exactly).
pub fn dof_amplitudes(sys: &LinearSystem, omega: f64, u: &[C64]) -> Option<DVector<C64>> {
    let n = sys.n();
    let z = DMatrix::from_fn(n, n, |i, j| C64::new(sys.k[(i, j)] - omega * omega * sys.m[(i, j)], omega * sys.c[(i, j)]));
    let mut rhs = DVector::zeros(n);
    for (j, uj) in u.iter().enumerate() {
        for i in 0..n {
            rhs[i] += C64::new(sys.bk[(i, j)], omega * sys.bc[(i, j)]) * uj;
        }
    }
    z.lu().solve(&rhs)
}

/// Steady complex amplitude of every output of `map` (same rows) for road amplitudes `u`.
pub fn output_amplitudes(sys: &LinearSystem, map: &OutputMap, omega: f64, u: &[C64]) -> Option<Vec<C64>> {
    let n = sys.n();
    let q = dof_amplitudes(sys, omega, u)?;
    let iw = C64::new(0.0, omega);
    // Output rows act on the state [q; p] with p = M q̇ − B_c u and on u, u̇.
    let qdot = q.map(|x| x * iw);
    let mut bcu = DVector::<C64>::zeros(n);
    for (j, uj) in u.iter().enumerate() {
        for i in 0..n {
            bcu[i] += sys.bc[(i, j)] * uj;
        }
    }
    let p = sys.m.map(|x| C64::new(x, 0.0)) * qdot - bcu;
    Some(
        (0..map.names.len())
            .map(|r| {
                let mut y = C64::new(0.0, 0.0);
                for i in 0..n {
                    y += q[i] * map.c[(r, i)] + p[i] * map.c[(r, n + i)];
                }
                for (j, uj) in u.iter().enumerate() {
                    y += uj * map.d[(r, j)] + uj * iw * map.e[(r, j)];
                }
                y
            })
            .collect(),
    )
}
