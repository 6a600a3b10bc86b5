//! Diagonal (modal) form of the discrete system: one complex multiply per mode and step
//! instead of a dense matrix–vector product.
//!
//! A = V Λ V⁻¹, z = V⁻¹ x: z_{k+1} = e^{λh} z_k + V⁻¹Γ0 u_k + V⁻¹Γ1 Δu. For a real system the
//! modes come in conjugate pairs; only one of each is stepped and its output counted twice.

use super::discrete::Discrete;
use crate::assembly::StateSpace;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The eigen-decomposition of A, with the half of each conjugate pair kept.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Eigenvalues of the kept modes, 1/s.
    pub lambda: Vec<C64>,
    /// Output weight of each kept mode: 2 for a conjugate pair, 1 for a real mode.
    pub weight: Vec<f64>,
    /// Right eigenvectors (columns) of the kept modes.
    pub v: DMatrix<C64>,
    /// Rows of V⁻¹ of the kept modes.
    pub w: DMatrix<C64>,
}

impl Modes {
    /// Diagonalises A. Returns None when A is defective or badly conditioned (repeated roots,
    /// critical damping), in which case the caller steps the dense form instead.
    pub fn new(a: &DMatrix<f64>) -> Option<Modes> {
        let ns = a.nrows();
        let fa = faer::Mat::<f64>::from_fn(ns, ns, |i, j| a[(i, j)]);
        let eig = fa.eigen().ok()?;
        let (u, s) = (eig.U(), eig.S());
        let s = s.column_vector();
        let lam: Vec<C64> = (0..ns).map(|j| C64::new(s[j].re, s[j].im)).collect();
        let v = DMatrix::<C64>::from_fn(ns, ns, |i, j| {
            let x = u[(i, j)];
            C64::new(x.re, x.im)
        });
        let vinv = v.clone().try_inverse()?;
        // Reconstruction check: V Λ V⁻¹ must give A back.
        let mut vl = v.clone();
        for j in 0..ns {
            for i in 0..ns {
                vl[(i, j)] *= lam[j];
            }
        }
        let back = &vl * &vinv;
        let err = (0..ns * ns).map(|k| (back[k] - C64::new(a[k], 0.0)).norm()).fold(0.0, f64::max);
        if !(err <= 1e-9 * a.amax().max(1.0)) {
            return None;
        }
        let scale: f64 = lam.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1.0);
        let mut keep = Vec::new();
        let mut weight = Vec::new();
        for (j, l) in lam.iter().enumerate() {
            if l.im.abs() <= 1e-12 * scale {
                keep.push(j);
                weight.push(1.0);
            } else if l.im > 0.0 {
                keep.push(j);
                weight.push(2.0);
            }
        }
        let count: f64 = weight.iter().sum();
        if count as usize != ns {
            return None;
        }
        Some(Modes {
            lambda: keep.iter().map(|&j| lam[j]).collect(),
            weight,
            v: DMatrix::from_fn(ns, keep.len(), |i, k| v[(i, keep[k])]),
            w: DMatrix::from_fn(keep.len(), ns, |k, i| vinv[(keep[k], i)]),
        })
    }
}

/// The discrete system in modal coordinates, ready to step.
#[derive(Debug, Clone)]
pub struct ModalStepper {
    /// e^{λh} per kept mode.
    pub(crate) decay: Vec<C64>,
    /// V⁻¹Γ0, kept modes × contacts (row-major: [mode·nc + contact]).
    pub(crate) g0: Vec<C64>,
    /// V⁻¹Γ1, same layout.
    pub(crate) g1: Vec<C64>,
    pub(crate) modes: Modes,
}

impl ModalStepper {
    /// Builds the stepper from the modes and the exact discretisation.
    pub fn new(ss: &StateSpace, modes: Modes, d: &Discrete) -> ModalStepper {
        let _ = ss;
        let to_c = |m: &DMatrix<f64>| m.map(|x| C64::new(x, 0.0));
        let g0 = &modes.w * to_c(&d.gamma0);
        let g1 = &modes.w * to_c(&d.gamma1);
        let nk = modes.lambda.len();
        let nc = d.gamma0.ncols();
        let flat = |g: &DMatrix<C64>| (0..nk * nc).map(|k| g[(k / nc.max(1), k % nc.max(1))]).collect();
        ModalStepper {
            decay: modes.lambda.iter().map(|l| (l * d.dt).exp()).collect(),
            g0: if nc == 0 { Vec::new() } else { flat(&g0) },
            g1: if nc == 0 { Vec::new() } else { flat(&g1) },
            modes,
        }
    }
}
