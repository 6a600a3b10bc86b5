//! The frequency response matrix H(iω) from every road contact to chosen outputs, evaluated
//! without allocation: the fast path of sweeps, spectra and optimisers.
//!
//! Two paths, chosen at construction:
//!
//! * modal (default when the state matrix is diagonalisable and well conditioned): with
//!   A = V Λ V⁻¹, H(iω) = Σ_k R_k/(iω − λ_k) + D + iωE, R_k = (C v_k)(w_k B); a conjugate pair
//!   is summed in real arithmetic, so a frequency costs ~6 flops per mode and matrix entry;
//! * direct (fallback, and the reference in tests): (K − ω²M + iωC) Q = B_k + iωB_c solved for
//!   all contacts at once by complex LU with partial pivoting in a preallocated workspace, then
//!   y = (C_q + iω C_p M) Q + (D − C_p B_c) + iω E, since p = M q̇ − B_c u = iωM q − B_c u.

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
    /// The modal path, when available.
    modal: Option<ModalFrf>,
}

/// Residues and poles of the modal path; entries e = r·nc + j.
#[derive(Debug, Clone)]
struct ModalFrf {
    /// Kept poles (one of each conjugate pair), 1/s.
    sigma: Vec<f64>,
    nu: Vec<f64>,
    /// Whether the kept pole is real (no conjugate partner).
    real: Vec<bool>,
    /// R_k by mode then entry.
    res_re: Vec<f64>,
    res_im: Vec<f64>,
    /// D and E of the selected rows (rows×nc).
    d: Vec<f64>,
    e: Vec<f64>,
    /// Accumulators (rows×nc).
    acc_re: Vec<f64>,
    acc_im: Vec<f64>,
}

impl ModalFrf {
    fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> Option<ModalFrf> {
        let ss = sys.state_space();
        // Balanced first (D⁻¹AD, D⁻¹B, CD): metres and kg·m/s momenta differ in scale by ~1e4,
        // and the eigenvectors of the raw A carry that into the residues (seen: 2e-7 errors).
        let mut ab = ss.a.clone();
        let dg = super::lyapunov::balance(&mut ab);
        let modes = crate::sim::Modes::new(&ab)?;
        let nc = sys.contacts.len();
        let m = rows.len() * nc;
        let kept = modes.lambda.len();
        let cmat = nalgebra::DMatrix::from_fn(rows.len(), ss.a.nrows(), |r, i| C64::new(map.c[(rows[r], i)] * dg[i], 0.0));
        let cv = cmat * &modes.v;
        let bb = nalgebra::DMatrix::from_fn(ss.b.nrows(), nc, |i, j| C64::new(ss.b[(i, j)] / dg[i], 0.0));
        let wb = &modes.w * bb;
        let (mut res_re, mut res_im) = (vec![0.0; kept * m], vec![0.0; kept * m]);
        for k in 0..kept {
            for r in 0..rows.len() {
                for j in 0..nc {
                    let v = cv[(r, k)] * wb[(k, j)];
                    res_re[k * m + r * nc + j] = v.re;
                    res_im[k * m + r * nc + j] = v.im;
                }
            }
        }
        let d = (0..m).map(|e| map.d[(rows[e / nc], e % nc)]).collect();
        let ee = (0..m).map(|e| map.e[(rows[e / nc], e % nc)]).collect();
        Some(ModalFrf {
            sigma: modes.lambda.iter().map(|l| l.re).collect(),
            nu: modes.lambda.iter().map(|l| l.im).collect(),
            real: modes.weight.iter().map(|&w| w == 1.0).collect(),
            res_re,
            res_im,
            d,
            e: ee,
            acc_re: vec![0.0; m],
            acc_im: vec![0.0; m],
        })
    }

    fn eval(&mut self, omega: f64, out: &mut [C64]) {
        let m = self.d.len();
        let (are, aim) = (&mut self.acc_re[..m], &mut self.acc_im[..m]);
        for e in 0..m {
            are[e] = self.d[e];
            aim[e] = omega * self.e[e];
        }
        for k in 0..self.sigma.len() {
            let (s, v) = (self.sigma[k], self.nu[k]);
            let (rr, ri) = (&self.res_re[k * m..(k + 1) * m], &self.res_im[k * m..(k + 1) * m]);
            // d1 = 1/(iω − λ), d2 = 1/(iω − λ̄).
            let x1 = omega - v;
            let n1 = 1.0 / (s * s + x1 * x1);
            let (p, q) = (-s * n1, -x1 * n1);
            if self.real[k] {
                for e in 0..m {
                    are[e] += rr[e] * p - ri[e] * q;
                    aim[e] += rr[e] * q + ri[e] * p;
                }
            } else {
                let x2 = omega + v;
                let n2 = 1.0 / (s * s + x2 * x2);
                let (ps, pt) = (-s * n2, -x2 * n2);
                // R d1 + R̄ d2 = a(p+s) − b(q−t) + i(a(q+t) + b(p−s)).
                let (c1, c2, c3, c4) = (p + ps, q - pt, q + pt, p - ps);
                for e in 0..m {
                    are[e] += rr[e] * c1 - ri[e] * c2;
                    aim[e] += rr[e] * c3 + ri[e] * c4;
                }
            }
        }
        for e in 0..m {
            out[e] = C64::new(are[e], aim[e]);
        }
    }
}

impl FrfEvaluator {
    /// Prepares the evaluator for `rows` (indices into `map`, which must be `sys.outputs()` or a
    /// map built the same way): modal when the state matrix is diagonalisable, direct otherwise.
    pub fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
        let mut ev = Self::new_direct(sys, map, rows);
        ev.modal = ModalFrf::new(sys, map, rows);
        ev
    }

    /// Whether the modal path is in use.
    pub fn is_modal(&self) -> bool {
        self.modal.is_some()
    }

    /// The evaluator on the direct (complex LU) path only: slower, robust for defective or
    /// badly conditioned systems, and the reference for the modal one.
    pub fn new_direct(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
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
            modal: None,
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
        if let Some(m) = &mut self.modal {
            m.eval(omega, out);
            return Ok(());
        }
        self.eval_direct(omega, out)
    }

    fn eval_direct(&mut self, omega: f64, out: &mut [C64]) -> Result<()> {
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
