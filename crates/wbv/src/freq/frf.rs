//! The frequency response matrix H(iω) from every road contact to chosen outputs, evaluated
//! without allocation: the fast path of sweeps, spectra and optimisers.
//!
//! Per frequency: (K − ω²M + iωC) Q = B_k + iωB_c is solved for all contacts at once (complex
//! LU with partial pivoting in a preallocated workspace), then each output row is
//! y = (C_q + iω C_p M) Q + (D − C_p B_c) + iω E, since p = M q̇ − B_c u = iωM q − B_c u.

use super::C64;
use crate::assembly::{LinearSystem, OutputMap};
use crate::error::{Result, WbvError};

/// Preallocated evaluator of H(iω) for `rows` of an [`OutputMap`].
#[derive(Debug, Clone)]
pub struct FrfEvaluator {
    n: usize,
    nc: usize,
    rows: Vec<usize>,
    /// M, C, K row-major (n×n).
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    /// B_k, B_c row-major (n×nc).
    bk: Vec<f64>,
    bc: Vec<f64>,
    /// Output weights per selected row: on Q (real part C_q, iω part C_p M), on u (D − C_p B_c,
    /// iω part E). Row-major (rows×n and rows×nc).
    gq: Vec<f64>,
    gqi: Vec<f64>,
    gu: Vec<f64>,
    gui: Vec<f64>,
    /// Largest entries of K, M, C: the scale of a negligible pivot.
    kmax: f64,
    mmax: f64,
    cmax: f64,
    /// Augmented system [Z | RHS], n×(n+nc) row-major.
    work: Vec<C64>,
    /// H of the last evaluation (rows×nc) for [`FrfEvaluator::eval_with_inputs`].
    h: Vec<C64>,
}

impl FrfEvaluator {
    /// Prepares the evaluator for `rows` (indices into `map`, which must be `sys.outputs()` or a
    /// map built the same way).
    pub fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
        let n = sys.n();
        let nc = sys.contacts.len();
        let rm = |mat: &nalgebra::DMatrix<f64>| {
            let (r, c) = mat.shape();
            (0..r * c).map(|x| mat[(x / c, x % c)]).collect::<Vec<f64>>()
        };
        let nr = rows.len();
        let (mut gq, mut gqi, mut gu, mut gui) = (vec![0.0; nr * n], vec![0.0; nr * n], vec![0.0; nr * nc], vec![0.0; nr * nc]);
        for (ri, &r) in rows.iter().enumerate() {
            for i in 0..n {
                gq[ri * n + i] = map.c[(r, i)];
                gqi[ri * n + i] = (0..n).map(|l| map.c[(r, n + l)] * sys.m[(l, i)]).sum();
            }
            for j in 0..nc {
                gu[ri * nc + j] = map.d[(r, j)] - (0..n).map(|l| map.c[(r, n + l)] * sys.bc[(l, j)]).sum::<f64>();
                gui[ri * nc + j] = map.e[(r, j)];
            }
        }
        FrfEvaluator {
            n,
            nc,
            rows: rows.to_vec(),
            kmax: sys.k.amax(),
            mmax: sys.m.amax(),
            cmax: sys.c.amax(),
            m: rm(&sys.m),
            c: rm(&sys.c),
            k: rm(&sys.k),
            bk: rm(&sys.bk),
            bc: rm(&sys.bc),
            gq,
            gqi,
            gu,
            gui,
            work: vec![C64::new(0.0, 0.0); n * (n + nc)],
            h: vec![C64::new(0.0, 0.0); nr * nc],
        }
    }

    /// Number of selected outputs.
    pub fn outputs(&self) -> usize {
        self.rows.len()
    }

    /// Number of road contacts.
    pub fn contacts(&self) -> usize {
        self.nc
    }

    /// The selected rows of the output map.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// Fills `out[r·contacts + j]` with H of selected output r per unit complex amplitude (1 m)
    /// at contact j, at angular frequency `omega` (rad/s). Fails only at an exact undamped
    /// resonance (singular dynamic stiffness). No allocation.
    pub fn eval(&mut self, omega: f64, out: &mut [C64]) -> Result<()> {
        let (n, nc) = (self.n, self.nc);
        let w = n + nc;
        let w2 = omega * omega;
        for i in 0..n {
            for j in 0..n {
                let x = i * n + j;
                self.work[i * w + j] = C64::new(self.k[x] - w2 * self.m[x], omega * self.c[x]);
            }
            for j in 0..nc {
                let x = i * nc + j;
                self.work[i * w + n + j] = C64::new(self.bk[x], omega * self.bc[x]);
            }
        }
        // Gaussian elimination with partial pivoting, then back substitution into the RHS columns.
        let a = &mut self.work;
        let scale = self.kmax + w2 * self.mmax + omega * self.cmax;
        for col in 0..n {
            let mut piv = col;
            let mut best = a[col * w + col].norm_sqr();
            for r in col + 1..n {
                let v = a[r * w + col].norm_sqr();
                if v > best {
                    best = v;
                    piv = r;
                }
            }
            if best.sqrt() <= 1e-300_f64.max(1e-15 * scale) {
                return Err(WbvError::Option(format!(
                    "the dynamic stiffness is singular at {:.6} Hz (an undamped resonance hit exactly)",
                    omega / (2.0 * std::f64::consts::PI)
                )));
            }
            if piv != col {
                for c in col..w {
                    a.swap(col * w + c, piv * w + c);
                }
            }
            let inv = a[col * w + col].inv();
            for r in col + 1..n {
                let f = a[r * w + col] * inv;
                if f == C64::new(0.0, 0.0) {
                    continue;
                }
                for c in col + 1..w {
                    let v = a[col * w + c];
                    a[r * w + c] -= f * v;
                }
            }
        }
        for j in 0..nc {
            for r in (0..n).rev() {
                let mut s = a[r * w + n + j];
                for c in r + 1..n {
                    s -= a[r * w + c] * a[c * w + n + j];
                }
                a[r * w + n + j] = s / a[r * w + r];
            }
        }
        let nr = self.rows.len();
        for ri in 0..nr {
            for j in 0..nc {
                let mut y = C64::new(self.gu[ri * nc + j], omega * self.gui[ri * nc + j]);
                for i in 0..n {
                    let g = C64::new(self.gq[ri * n + i], omega * self.gqi[ri * n + i]);
                    y += g * a[i * w + n + j];
                }
                out[ri * nc + j] = y;
            }
        }
        Ok(())
    }

    /// Fills `out[r]` with the steady complex amplitude of selected output r for complex road
    /// amplitudes `u` (m, one per contact) at `omega` (rad/s). No allocation.
    pub fn eval_with_inputs(&mut self, omega: f64, u: &[C64], out: &mut [C64]) -> Result<()> {
        let mut h = std::mem::take(&mut self.h);
        let res = self.eval(omega, &mut h);
        if res.is_ok() {
            for (r, o) in out.iter_mut().enumerate().take(self.rows.len()) {
                *o = (0..self.nc).map(|j| h[r * self.nc + j] * u[j]).sum();
            }
        }
        self.h = h;
        res
    }
}

/// A log-spaced frequency grid from `fmin_hz` to `fmax_hz` (both included), `points` ≥ 2, Hz.
pub fn log_grid(fmin_hz: f64, fmax_hz: f64, points: usize) -> Result<Vec<f64>> {
    if !(fmin_hz.is_finite() && fmin_hz > 0.0) {
        return Err(WbvError::Option(format!("the lowest frequency must be positive and finite, got {fmin_hz} Hz")));
    }
    if !(fmax_hz.is_finite() && fmax_hz > fmin_hz) {
        return Err(WbvError::Option(format!("the highest frequency must be finite and above the lowest ({fmin_hz} Hz), got {fmax_hz} Hz")));
    }
    if points < 2 {
        return Err(WbvError::Option(format!("a frequency sweep needs at least 2 points, got {points}")));
    }
    let r = (fmax_hz / fmin_hz).ln();
    Ok((0..points).map(|i| if i + 1 == points { fmax_hz } else { fmin_hz * (r * i as f64 / (points - 1) as f64).exp() }).collect())
}
