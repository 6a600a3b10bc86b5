//! Exact discretisation with a first-order hold on the road input.
//!
//! For ẋ = A x + B u with u linear over each step h:
//! x_{k+1} = Φ x_k + Γ0 u_k + Γ1 (u_{k+1} − u_k), read off one matrix exponential
//! exp([[A, B, 0], [0, 0, I/h], [0, 0, 0]]·h) = [[Φ, Γ0, Γ1], [0, I, I], [0, 0, I]].

use crate::assembly::StateSpace;
use nalgebra::DMatrix;

/// The discrete-time system of one step.
#[derive(Debug, Clone)]
pub struct Discrete {
    /// Step, s.
    pub dt: f64,
    /// e^{A h}.
    pub phi: DMatrix<f64>,
    /// ∫₀ʰ e^{A s} ds · B.
    pub gamma0: DMatrix<f64>,
    /// ∫₀ʰ e^{A (h−s)} (s/h) ds · B.
    pub gamma1: DMatrix<f64>,
}

impl Discrete {
    /// Discretises `ss` with step `dt` seconds.
    pub fn new(ss: &StateSpace, dt: f64) -> Discrete {
        let ns = ss.a.nrows();
        let nc = ss.b.ncols();
        let big = ns + 2 * nc;
        let mut m = DMatrix::zeros(big, big);
        m.view_mut((0, 0), (ns, ns)).copy_from(&(&ss.a * dt));
        m.view_mut((0, ns), (ns, nc)).copy_from(&(&ss.b * dt));
        for j in 0..nc {
            m[(ns + j, ns + nc + j)] = 1.0;
        }
        let e = m.exp();
        Discrete { dt, phi: e.view((0, 0), (ns, ns)).into_owned(), gamma0: e.view((0, ns), (ns, nc)).into_owned(), gamma1: e.view((0, ns + nc), (ns, nc)).into_owned() }
    }
}
