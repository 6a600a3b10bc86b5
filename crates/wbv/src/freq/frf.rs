//! The frequency response matrix H(iω) from every road contact to chosen outputs, evaluated
//! without allocation: the fast path of sweeps, spectra and optimisers.
//!
//! Three paths:
//!
//! * modal ([`FrfEvaluator::new`], when every pole is well conditioned): with the poles λ_k
//!   of A, H(iω) = Σ_k R_k/(iω − λ_k) + D + iωE, R_k = (C φ_k)(ψ_kᵀ B)/(ψ_kᵀ φ_k) with φ_k, ψ_k
//!   the right and left eigenvectors. The poles come from the eigenvalues of A alone and the
//!   eigenvectors from the second-order form (M, C, K symmetric: each mode shape gives both),
//!   half the cost of a full eigen-decomposition of A. A conjugate pair is summed in real
//!   arithmetic, so a frequency costs ~6 flops per mode and matrix entry;
//! * Hessenberg ([`FrfEvaluator::new_hessenberg`], and the fallback): A balanced and reduced
//!   once to upper Hessenberg form T = Qᵀ A Q, then per frequency (iωI − T) solved in O(n²)
//!   with [`LANES`] frequencies at a time in SIMD lanes ([`FrfEvaluator::eval_many`]). Exact for
//!   any A (defective, critically damped), cheapest to set up (a few frequencies), dearer per
//!   frequency than modal;
//! * direct (the reference in tests): (K − ω²M + iωC) Q = B_k + iωB_c solved for all contacts
//!   at once by complex LU with partial pivoting in a preallocated workspace, then
//!   y = (C_q + iω C_p M) Q + (D − C_p B_c) + iω E, since p = M q̇ − B_c u = iωM q − B_c u.

use super::C64;
use crate::assembly::{LinearSystem, OutputMap};
use crate::error::{AnalysisError, Result, WbvError};

/// Preallocated evaluator of H(iω) for `rows` of an [`OutputMap`].
#[derive(Debug, Clone)]
pub struct FrfEvaluator {
    nc: usize,
    rows: Vec<usize>,
    /// H of the last evaluation (rows×nc) for [`FrfEvaluator::eval_with_inputs`].
    h: Vec<C64>,
    path: Path,
}

/// How H is computed (see the module documentation).
#[derive(Debug, Clone)]
enum Path {
    Modal(ModalFrf),
    Hessenberg(Box<HessenbergFrf>),
    Direct(DirectFrf),
}

/// The second-order system of the direct path.
#[derive(Debug, Clone)]
struct DirectFrf {
    n: usize,
    nc: usize,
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
    /// Accumulators (rows×nc), a frequency per lane.
    lanes: Vec<Cv>,
    /// Per kept pole, the coefficients of R's real and imaginary parts (see eval_chunk).
    coef: Vec<[V; 4]>,
}

impl ModalFrf {
    /// Poles and residues from the second-order form, for symmetric M, C, K (what assembly
    /// makes): the eigenvalues of the balanced A alone (no eigenvectors of A, no V⁻¹), then
    /// for each kept pole λ the mode shape q, the null vector of Z(λ) = λ²M + λC + K, by two
    /// steps of inverse iteration. Symmetry makes the left eigenvector of A known from q:
    /// φ = [q; λMq] and ψ = [λMq + Cq; q], so R = (C_q + λC_pM)q · qᵀ(B_k + λB_c) / qᵀ(2λM + C)q.
    /// None (the caller falls back) when a pole is ill-conditioned, as [`crate::sim::Modes`].
    fn from_second_order(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> Option<ModalFrf> {
        let n = sys.n();
        let nc = sys.contacts.len();
        let symmetric = |a: &nalgebra::DMatrix<f64>| (0..n).all(|i| (0..i).all(|j| a[(i, j)] == a[(j, i)]));
        if !(symmetric(&sys.m) && symmetric(&sys.c) && symmetric(&sys.k)) {
            return None;
        }
        let ss = sys.state_space();
        let mut ab = ss.a.clone();
        let dg = super::lyapunov::balance(&mut ab);
        let lam = ab.complex_eigenvalues();
        let scale = lam.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1.0);
        let mut kept = Vec::new();
        let mut count = 0;
        for l in lam.iter() {
            if crate::assembly::is_real_eigenvalue(l.im, scale) {
                kept.push((C64::new(l.re, 0.0), true));
                count += 1;
            } else if l.im > 0.0 {
                kept.push((*l, false));
                count += 2;
            }
        }
        if count != 2 * n {
            return None;
        }
        let nr = rows.len();
        let m = nr * nc;
        // Output weights on q of a mode: C_q + λ C_p M (p = λMq in a free mode).
        let cq_w = |r: usize, i: usize| map.c[(rows[r], i)];
        let cpm: Vec<f64> = (0..nr * n).map(|x| (0..n).map(|l| map.c[(rows[x / n], n + l)] * sys.m[(l, x % n)]).sum()).collect();
        let (mut res_re, mut res_im) = (vec![0.0; kept.len() * m], vec![0.0; kept.len() * m]);
        let zero = C64::new(0.0, 0.0);
        let (mut mq, mut cq) = (vec![zero; n], vec![zero; n]);
        let (mut z, mut piv, mut q) = (vec![zero; n * n], vec![0; n], vec![zero; n]);
        for (k, &(l, _)) in kept.iter().enumerate() {
            for i in 0..n {
                for j in 0..n {
                    z[i * n + j] = l * l * sys.m[(i, j)] + l * sys.c[(i, j)] + sys.k[(i, j)];
                }
            }
            if !lu_in_place(&mut z, n, &mut piv) {
                return None;
            }
            // Inverse iteration from a vector of ones, twice: Z(λ)⁻¹ magnifies the mode shape
            // by 1/σ_min (the pole is accurate to rounding), so two steps leave rounding only.
            q.fill(C64::new(1.0, 0.0));
            for _ in 0..2 {
                lu_solve(&z, n, &piv, &mut q);
                let norm = q.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
                if !(norm.is_finite() && norm > 0.0) {
                    return None;
                }
                q.iter_mut().for_each(|v| *v /= norm);
            }
            for i in 0..n {
                mq[i] = (0..n).map(|j| q[j] * sys.m[(i, j)]).sum();
                cq[i] = (0..n).map(|j| q[j] * sys.c[(i, j)]).sum();
            }
            // ψᵀφ, and the pole's condition number ‖ψ‖‖φ‖/|ψᵀφ| in the balanced coordinates.
            let (mut den, mut nphi, mut npsi) = (zero, 0.0, 0.0);
            for i in 0..n {
                let (phi_q, phi_p, psi_q, psi_p) = (q[i], l * mq[i], l * mq[i] + cq[i], q[i]);
                den += psi_q * phi_q + psi_p * phi_p;
                nphi += (phi_q / dg[i]).norm_sqr() + (phi_p / dg[n + i]).norm_sqr();
                npsi += (psi_q * dg[i]).norm_sqr() + (psi_p * dg[n + i]).norm_sqr();
            }
            let cond = (nphi * npsi).sqrt() / den.norm();
            if !(cond.is_finite() && cond < 1e8) {
                return None;
            }
            for r in 0..nr {
                let yq: C64 = (0..n).map(|i| q[i] * (cq_w(r, i) + l * cpm[r * n + i])).sum();
                for j in 0..nc {
                    let ub: C64 = (0..n).map(|i| q[i] * (sys.bk[(i, j)] + l * sys.bc[(i, j)])).sum();
                    let v = yq * ub / den;
                    res_re[k * m + r * nc + j] = v.re;
                    res_im[k * m + r * nc + j] = v.im;
                }
            }
        }
        Some(ModalFrf {
            sigma: kept.iter().map(|p| p.0.re).collect(),
            nu: kept.iter().map(|p| p.0.im).collect(),
            real: kept.iter().map(|p| p.1).collect(),
            res_re,
            res_im,
            d: (0..m).map(|e| map.d[(rows[e / nc], e % nc)]).collect(),
            e: (0..m).map(|e| map.e[(rows[e / nc], e % nc)]).collect(),
            lanes: vec![Cv::default(); m],
            coef: vec![[V::default(); 4]; kept.len()],
        })
    }

    /// H at up to [`LANES`] angular frequencies `omegas` (rad/s) at once, into `out[k·m + e]`,
    /// by the partial fractions: d1 = 1/(iω − λ), d2 = 1/(iω − λ̄) and, for a pair,
    /// R d1 + R̄ d2 = a(p+s) − b(q−t) + i(a(q+t) + b(p−s)) with R = a + ib, d1 = p + iq,
    /// d2 = s + it. The same operations in every lane, so a frequency's value does not depend
    /// on its lane.
    fn eval_chunk(&mut self, omegas: &[f64], out: &mut [C64]) {
        let mut omega = [omegas[omegas.len() - 1]; LANES];
        omega[..omegas.len()].copy_from_slice(omegas);
        modal_lanes(crate::cpu::selected_path(), self, V(omega), omegas.len(), out)
    }

    #[inline(always)]
    fn eval_lanes(&mut self, omega: V, used: usize, out: &mut [C64]) {
        let m = self.d.len();
        let one = V::splat(1.0);
        let zero = V::splat(0.0);
        let coef = &mut self.coef[..self.sigma.len()];
        for (k, c) in coef.iter_mut().enumerate() {
            let (s, v) = (V::splat(self.sigma[k]), V::splat(self.nu[k]));
            let x1 = omega - v;
            let n1 = one / (s * s + x1 * x1);
            let (p, q) = (zero - s * n1, zero - x1 * n1);
            *c = if self.real[k] {
                [p, q, q, p]
            } else {
                let x2 = omega + v;
                let n2 = one / (s * s + x2 * x2);
                let (ps, pt) = (zero - s * n2, zero - x2 * n2);
                [p + ps, q - pt, q + pt, p - ps]
            };
        }
        // Entries outside, modes inside: the inner loop is then an ordered floating-point sum,
        // which LLVM keeps as it is written (lane operations in SIMD registers) instead of
        // vectorising across entries with gathers.
        let acc = &mut self.lanes[..m];
        for (e, a) in acc.iter_mut().enumerate() {
            let (mut re, mut im) = (V::splat(self.d[e]), omega * V::splat(self.e[e]));
            for (k, c) in coef.iter().enumerate() {
                let (r, i) = (V::splat(self.res_re[k * m + e]), V::splat(self.res_im[k * m + e]));
                re = re + (r * c[0] - i * c[1]);
                im = im + (r * c[2] + i * c[3]);
            }
            *a = Cv { re, im };
        }
        lanes_to_out(acc, used, out);
    }
}

impl FrfEvaluator {
    /// Prepares the evaluator for `rows` (indices into `map`, which must be `sys.outputs()` or a
    /// map built the same way): modal when every pole is well conditioned (and M, C, K are
    /// symmetric, as assembled), Hessenberg otherwise.
    pub fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
        match ModalFrf::from_second_order(sys, map, rows) {
            Some(m) => Self::with_path(sys, rows, Path::Modal(m)),
            None => Self::new_hessenberg(sys, map, rows),
        }
    }

    /// The evaluator on the Hessenberg path: no eigenvalues, O(n²) per frequency, for any A
    /// (defective too); the cheaper choice for a few dozen frequencies, at its best through
    /// [`FrfEvaluator::eval_many`].
    pub fn new_hessenberg(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
        Self::with_path(sys, rows, Path::Hessenberg(Box::new(HessenbergFrf::new(sys, map, rows))))
    }

    /// The evaluator on the direct (complex LU of the dynamic stiffness) path: slow, and the
    /// reference for the others.
    pub fn new_direct(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> FrfEvaluator {
        Self::with_path(sys, rows, Path::Direct(DirectFrf::new(sys, map, rows)))
    }

    fn with_path(sys: &LinearSystem, rows: &[usize], path: Path) -> FrfEvaluator {
        let nc = sys.contacts.len();
        FrfEvaluator { nc, rows: rows.to_vec(), h: vec![C64::new(0.0, 0.0); rows.len() * nc], path }
    }

    /// Whether the modal path is in use.
    pub fn is_modal(&self) -> bool {
        matches!(self.path, Path::Modal(_))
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
        match &mut self.path {
            Path::Modal(md) => {
                // One frequency in the lanes: the values eval_many gives.
                md.eval_chunk(&[omega], &mut out[..self.rows.len() * self.nc]);
                Ok(())
            }
            Path::Hessenberg(h) => {
                // One frequency in every lane: the result of lane 0 is the one of eval_many.
                let m = self.rows.len() * self.nc;
                h.eval_chunk(&[omega], &mut out[..m]).map_err(singular)
            }
            Path::Direct(d) => d.eval(omega, out),
        }
    }

    /// Fills `out[k·m + r·contacts + j]` (m = outputs × contacts) with H at each angular
    /// frequency `omegas[k]` (rad/s): the same values as [`FrfEvaluator::eval`] frequency by
    /// frequency, the Hessenberg path [`LANES`] at a time. No allocation.
    pub fn eval_many(&mut self, omegas: &[f64], out: &mut [C64]) -> Result<()> {
        let m = self.rows.len() * self.nc;
        assert!(out.len() >= omegas.len() * m, "eval_many: output too short");
        match &mut self.path {
            Path::Hessenberg(h) => {
                for (w, o) in omegas.chunks(LANES).zip(out.chunks_mut(LANES * m)) {
                    h.eval_chunk(w, o).map_err(singular)?;
                }
                Ok(())
            }
            Path::Modal(md) => {
                for (w, o) in omegas.chunks(LANES).zip(out.chunks_mut(LANES * m)) {
                    md.eval_chunk(w, o);
                }
                Ok(())
            }
            Path::Direct(_) => {
                for (&w, o) in omegas.iter().zip(out.chunks_mut(m)) {
                    self.eval(w, o)?;
                }
                Ok(())
            }
        }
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

/// The error of an exactly singular iωI − A (or dynamic stiffness) at `omega` (rad/s).
fn singular(omega: f64) -> WbvError {
    AnalysisError::SingularAt { freq_hz: omega / (2.0 * std::f64::consts::PI) }.into()
}

impl DirectFrf {
    fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> DirectFrf {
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
        DirectFrf {
            n,
            nc,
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
        }
    }

    fn eval(&mut self, omega: f64, out: &mut [C64]) -> Result<()> {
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
                return Err(singular(omega));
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
        let nr = self.gu.len() / nc.max(1);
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
}

/// Frequencies evaluated together by the Hessenberg path, one per SIMD lane (one AVX-512
/// register, two AVX2 ones).
pub const LANES: usize = 8;

/// One f64 per lane: a frequency each.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct V([f64; LANES]);

/// One complex number per lane.
#[derive(Debug, Clone, Copy, Default)]
struct Cv {
    re: V,
    im: V,
}

impl V {
    #[inline(always)]
    fn splat(x: f64) -> V {
        V([x; LANES])
    }

    #[inline(always)]
    fn map2(self, o: V, f: impl Fn(f64, f64) -> f64) -> V {
        V(std::array::from_fn(|l| f(self.0[l], o.0[l])))
    }
}

impl std::ops::Add for V {
    type Output = V;
    #[inline(always)]
    fn add(self, o: V) -> V {
        self.map2(o, |a, b| a + b)
    }
}

impl std::ops::Sub for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, o: V) -> V {
        self.map2(o, |a, b| a - b)
    }
}

impl std::ops::Mul for V {
    type Output = V;
    #[inline(always)]
    fn mul(self, o: V) -> V {
        self.map2(o, |a, b| a * b)
    }
}

impl std::ops::Div for V {
    type Output = V;
    #[inline(always)]
    fn div(self, o: V) -> V {
        self.map2(o, |a, b| a / b)
    }
}

impl Cv {
    #[inline(always)]
    fn real(x: f64) -> Cv {
        Cv { re: V::splat(x), im: V::splat(0.0) }
    }

    #[inline(always)]
    fn mul(self, o: Cv) -> Cv {
        Cv { re: self.re * o.re - self.im * o.im, im: self.re * o.im + self.im * o.re }
    }

    /// self − a·b.
    #[inline(always)]
    fn sub_mul(self, a: Cv, b: Cv) -> Cv {
        Cv { re: self.re - (a.re * b.re - a.im * b.im), im: self.im - (a.re * b.im + a.im * b.re) }
    }

    /// self + a·b.
    #[inline(always)]
    fn add_mul(self, a: Cv, b: Cv) -> Cv {
        Cv { re: self.re + (a.re * b.re - a.im * b.im), im: self.im + (a.re * b.im + a.im * b.re) }
    }

    #[inline(always)]
    fn norm_sqr(self) -> V {
        self.re * self.re + self.im * self.im
    }

    /// `b` in the lanes where `mask` is set, else `self`; exact (bitwise).
    #[inline(always)]
    fn select(self, mask: [u64; LANES], b: Cv) -> Cv {
        let pick = |x: V, y: V| {
            let mut r = [0.0; LANES];
            for l in 0..LANES {
                r[l] = f64::from_bits((x.0[l].to_bits() & !mask[l]) | (y.0[l].to_bits() & mask[l]));
            }
            V(r)
        };
        Cv { re: pick(self.re, b.re), im: pick(self.im, b.im) }
    }
}

/// The Hessenberg path: the balanced state matrix reduced once, D⁻¹AD = Q T Qᵀ with T upper
/// Hessenberg and Q orthogonal, so H(iω) = C̃ (iωI − T)⁻¹ B̃ + D + iωE with C̃ = C D Q and
/// B̃ = Qᵀ D⁻¹ B. Per frequency, iωI − T is factored by Gaussian elimination with pivoting
/// between adjacent rows, the only ones a Hessenberg column has: O(n²) instead of O(n³), with
/// no eigenvectors (so exact for defective A too), [`LANES`] frequencies solved in step.
#[derive(Debug, Clone)]
struct HessenbergFrf {
    /// State dimension, selected rows, contacts.
    ns: usize,
    nr: usize,
    nc: usize,
    /// −T row-major (ns×ns): the real part of iωI − T.
    neg_t: Vec<f64>,
    /// C̃ transposed (ns×nr: C̃_rk at k·nr + r), B̃ column-major (column j at j·ns).
    ctt: Vec<f64>,
    bt: Vec<f64>,
    /// D and E of the selected rows (nr×nc).
    d: Vec<f64>,
    e: Vec<f64>,
    /// Largest |T_ij|: with ω, the scale of a negligible pivot.
    tmax: f64,
    /// The upper triangle U of the elimination of iωI − T (ns×ns row-major).
    u: Vec<Cv>,
    /// The row carried down the elimination, and its right-hand side (ns, nc).
    cur: Vec<Cv>,
    rcur: Vec<Cv>,
    /// B̃ with the elimination applied (column-major like `bt`), then, when solving by
    /// columns, U⁻¹ of it.
    r: Vec<Cv>,
    /// 1/U_kk (ns).
    dinv: Vec<Cv>,
    /// The row solutions wᵀ = c̃ᵀU⁻¹ (ns×nr, like `ctt`), when solving by rows.
    w: Vec<Cv>,
    /// H (nr×nc).
    y: Vec<Cv>,
}

impl HessenbergFrf {
    fn new(sys: &LinearSystem, map: &OutputMap, rows: &[usize]) -> HessenbergFrf {
        let ss = sys.state_space();
        // Balanced first, as for the modes: it keeps metres and momenta on one scale, so the
        // reduction's rounding is relative to each entry's own size.
        let mut ab = ss.a.clone();
        let dg = super::lyapunov::balance(&mut ab);
        let ns = ab.nrows();
        let nc = sys.contacts.len();
        let nr = rows.len();
        let (q, t) = nalgebra::linalg::Hessenberg::new(ab).unpack();
        let mut neg_t = vec![0.0; ns * ns];
        let mut tmax: f64 = 0.0;
        for i in 0..ns {
            // Below the subdiagonal T is zero by construction and never read.
            for j in i.saturating_sub(1)..ns {
                neg_t[i * ns + j] = -t[(i, j)];
                tmax = tmax.max(t[(i, j)].abs());
            }
        }
        let ctm = nalgebra::DMatrix::from_fn(nr, ns, |r, i| map.c[(rows[r], i)] * dg[i]) * &q;
        let btm = q.transpose() * nalgebra::DMatrix::from_fn(ns, nc, |i, j| ss.b[(i, j)] / dg[i]);
        HessenbergFrf {
            ns,
            nr,
            nc,
            neg_t,
            ctt: (0..ns * nr).map(|x| ctm[(x % nr, x / nr)]).collect(),
            bt: (0..nc * ns).map(|x| btm[(x % ns, x / ns)]).collect(),
            d: (0..nr * nc).map(|x| map.d[(rows[x / nc], x % nc)]).collect(),
            e: (0..nr * nc).map(|x| map.e[(rows[x / nc], x % nc)]).collect(),
            tmax,
            u: vec![Cv::default(); ns * ns],
            cur: vec![Cv::default(); ns],
            rcur: vec![Cv::default(); nc],
            r: vec![Cv::default(); ns * nc],
            dinv: vec![Cv::default(); ns],
            w: vec![Cv::default(); ns * nr],
            y: vec![Cv::default(); nr * nc],
        }
    }

    /// H at the angular frequencies `omegas` (rad/s, at most [`LANES`]) into
    /// `out[k·m + r·nc + j]`; on a singular pivot, the ω at which it occurred.
    fn eval_chunk(&mut self, omegas: &[f64], out: &mut [C64]) -> std::result::Result<(), f64> {
        debug_assert!(!omegas.is_empty() && omegas.len() <= LANES);
        // Unused lanes repeat the last frequency: the same work, results not stored.
        let mut omega = [omegas[omegas.len() - 1]; LANES];
        omega[..omegas.len()].copy_from_slice(omegas);
        hessenberg_lanes(crate::cpu::selected_path(), self, V(omega), omegas.len(), out)
    }

    /// The elimination and solves on lanes of frequencies: the same operations in the same
    /// order in every lane, so a frequency's result does not depend on its lane.
    #[inline(always)]
    fn eval_block(&mut self, omega: V, used: usize, out: &mut [C64]) -> std::result::Result<(), f64> {
        let (ns, nr, nc) = (self.ns, self.nr, self.nc);
        let u = &mut self.u[..ns * ns];
        let cur = &mut self.cur[..ns];
        let rr = &mut self.r[..nc * ns];
        let rcur = &mut self.rcur[..nc];
        let dinv = &mut self.dinv[..ns];
        let (neg_t, bt) = (&self.neg_t[..ns * ns], &self.bt[..nc * ns]);
        let tol2: [f64; LANES] = std::array::from_fn(|l| (1e-300_f64.max(1e-15 * (self.tmax + omega.0[l].abs()))).powi(2));
        // A pivot not above the tolerance, NaN included, is singular.
        let singular = |p2: V| (0..used).find(|&l| p2.0[l].partial_cmp(&tol2[l]) != Some(std::cmp::Ordering::Greater)).map(|l| omega.0[l]);
        // Row k of iωI − T is untouched until step k − 1 reaches it, so it is read from T
        // directly; only the row carried down (`cur`, `rcur`) is a running quantity.
        for (x, &t) in cur.iter_mut().zip(&neg_t[..ns]) {
            *x = Cv::real(t);
        }
        cur[0].im = omega;
        for j in 0..nc {
            rcur[j] = Cv::real(bt[j * ns]);
        }
        for k in 0..ns {
            let kk = k * ns + k;
            let a = cur[k];
            if k + 1 == ns {
                let p2 = a.norm_sqr();
                if let Some(w) = singular(p2) {
                    return Err(w);
                }
                dinv[k] = Cv { re: a.re / p2, im: V::splat(0.0) - a.im / p2 };
                u[kk] = a;
                for j in 0..nc {
                    rr[j * ns + k] = rcur[j];
                }
                break;
            }
            // Pivot: the larger of the carried row's entry and the next row's subdiagonal one.
            let next = &neg_t[(k + 1) * ns..(k + 2) * ns];
            let b = Cv::real(next[k]);
            let (a2, b2) = (a.norm_sqr(), b.norm_sqr());
            let mask: [u64; LANES] = std::array::from_fn(|l| if b2.0[l] > a2.0[l] { u64::MAX } else { 0 });
            let (p, s) = (a.select(mask, b), b.select(mask, a));
            let p2 = p.norm_sqr();
            if let Some(w) = singular(p2) {
                return Err(w);
            }
            let pinv = Cv { re: p.re / p2, im: V::splat(0.0) - p.im / p2 };
            dinv[k] = pinv;
            // f = s/p, the multiple of the pivot row taken from the other one.
            let f = s.mul(pinv);
            u[kk] = p;
            let urow = &mut u[kk + 1..(k + 1) * ns];
            let crow = &mut cur[k + 1..];
            let trow = &next[k + 1..];
            {
                // The next row's diagonal entry carries the iω.
                let (x, y) = (crow[0], Cv { re: V::splat(trow[0]), im: omega });
                let (top, other) = (x.select(mask, y), y.select(mask, x));
                urow[0] = top;
                crow[0] = other.sub_mul(f, top);
            }
            for ((uc, cc), &t) in urow[1..].iter_mut().zip(&mut crow[1..]).zip(&trow[1..]) {
                let (x, y) = (*cc, Cv::real(t));
                let (top, other) = (x.select(mask, y), y.select(mask, x));
                *uc = top;
                *cc = other.sub_mul(f, top);
            }
            for j in 0..nc {
                let (x, y) = (rcur[j], Cv::real(bt[j * ns + k + 1]));
                let (top, other) = (x.select(mask, y), y.select(mask, x));
                rr[j * ns + k] = top;
                rcur[j] = other.sub_mul(f, top);
            }
        }
        let yb = &mut self.y[..nr * nc];
        let mut store = |x: usize, y: Cv| {
            yb[x] = Cv { re: y.re + V::splat(self.d[x]), im: y.im + omega * V::splat(self.e[x]) };
        };
        if nr <= nc {
            // By rows, all at once (w[k·nr + row]): wᵀU = c̃ᵀ by forward substitution along U's
            // rows, then H_rj = w·(E B̃)_j.
            let w = &mut self.w[..ns * nr];
            for (x, &c) in w.iter_mut().zip(&self.ctt[..ns * nr]) {
                *x = Cv::real(c);
            }
            for k in 0..ns {
                let (done, rest) = w.split_at_mut((k + 1) * nr);
                let xk = &mut done[k * nr..];
                for x in xk.iter_mut() {
                    *x = x.mul(dinv[k]);
                }
                for (wc, uc) in rest.chunks_exact_mut(nr).zip(&u[k * ns + k + 1..(k + 1) * ns]) {
                    for (a, x) in wc.iter_mut().zip(xk.iter()) {
                        *a = a.sub_mul(*x, *uc);
                    }
                }
            }
            for row in 0..nr {
                for j in 0..nc {
                    let y = w.iter().skip(row).step_by(nr).zip(&rr[j * ns..(j + 1) * ns]).fold(Cv::default(), |acc, (a, b)| acc.add_mul(*a, *b));
                    store(row * nc + j, y);
                }
            }
        } else {
            // By columns: U x_j = (E B̃)_j (back substitution in place), then H_rj = c̃_r·x_j.
            for j in 0..nc {
                let x = &mut rr[j * ns..(j + 1) * ns];
                for k in (0..ns).rev() {
                    let s = u[k * ns + k + 1..(k + 1) * ns].iter().zip(&x[k + 1..]).fold(x[k], |acc, (uc, xc)| acc.sub_mul(*uc, *xc));
                    x[k] = s.mul(dinv[k]);
                }
            }
            for row in 0..nr {
                for j in 0..nc {
                    let y = (0..ns).fold(Cv::default(), |acc, k| {
                        let (c, x) = (V::splat(self.ctt[k * nr + row]), rr[j * ns + k]);
                        Cv { re: acc.re + c * x.re, im: acc.im + c * x.im }
                    });
                    store(row * nc + j, y);
                }
            }
        }
        lanes_to_out(&self.y[..nr * nc], used, out);
        Ok(())
    }
}

crate::cpu::multiversion! {
    /// [`ModalFrf::eval_lanes`] compiled for this CPU's vector extensions.
    fn modal_lanes(md: &mut ModalFrf, omega: V, used: usize, out: &mut [C64]) -> () {
        md.eval_lanes(omega, used, out)
    }
}

crate::cpu::multiversion! {
    /// [`HessenbergFrf::eval_block`] compiled for this CPU's vector extensions.
    fn hessenberg_lanes(h: &mut HessenbergFrf, omega: V, used: usize, out: &mut [C64]) -> std::result::Result<(), f64> {
        h.eval_block(omega, used, out)
    }
}

/// Writes lane l of `acc[e]` to `out[l·m + e]` (m = acc.len()) for the first `used` lanes.
/// Kept apart from the lane kernels so that it is compiled without AVX-512, whose scatter
/// instructions LLVM would otherwise pick for these strided stores (seen: 4× slower).
#[inline(never)]
fn lanes_to_out(acc: &[Cv], used: usize, out: &mut [C64]) {
    let m = acc.len();
    for (l, o) in out.chunks_mut(m).take(used).enumerate() {
        for (x, a) in o.iter_mut().zip(acc) {
            *x = C64::new(a.re.0[l], a.im.0[l]);
        }
    }
}

/// LU factorisation with partial pivoting of the n×n row-major `a` in place: the multipliers
/// of step k below the diagonal in column k (left where they were made: later interchanges
/// move only columns ≥ their step, which is how [`lu_solve`] replays them), the interchange
/// of step k in `piv[k]`; false at an exactly zero pivot.
fn lu_in_place(a: &mut [C64], n: usize, piv: &mut [usize]) -> bool {
    for col in 0..n {
        let p = (col..n).max_by(|&x, &y| a[x * n + col].norm_sqr().total_cmp(&a[y * n + col].norm_sqr())).expect("col < n");
        piv[col] = p;
        if a[p * n + col].norm_sqr() == 0.0 {
            return false;
        }
        if p != col {
            for c in col..n {
                a.swap(col * n + c, p * n + c);
            }
        }
        let inv = a[col * n + col].inv();
        let (top, rest) = a.split_at_mut((col + 1) * n);
        let prow = &top[col * n..];
        for row in rest.chunks_exact_mut(n) {
            let f = row[col] * inv;
            row[col] = f;
            for (x, &y) in row[col + 1..].iter_mut().zip(&prow[col + 1..]) {
                *x -= f * y;
            }
        }
    }
    true
}

/// Solves A x = b in place (`b` becomes x) with the factors of [`lu_in_place`].
fn lu_solve(a: &[C64], n: usize, piv: &[usize], b: &mut [C64]) {
    for col in 0..n {
        b.swap(col, piv[col]);
        let bc = b[col];
        for row in col + 1..n {
            b[row] -= a[row * n + col] * bc;
        }
    }
    for row in (0..n).rev() {
        let s = (row + 1..n).fold(b[row], |acc, c| acc - a[row * n + c] * b[c]);
        b[row] = s / a[row * n + row];
    }
}

/// A log-spaced frequency grid from `fmin_hz` to `fmax_hz` (both included), `points` ≥ 2, Hz.
pub fn log_grid(fmin_hz: f64, fmax_hz: f64, points: usize) -> Result<Vec<f64>> {
    if !(fmin_hz.is_finite() && fmin_hz > 0.0) {
        return Err(AnalysisError::OutOfRange { what: "the lowest frequency", rule: "be positive and finite".into(), got: format!("{fmin_hz} Hz") }.into());
    }
    if !(fmax_hz.is_finite() && fmax_hz > fmin_hz) {
        return Err(AnalysisError::OutOfRange {
            what: "the highest frequency",
            rule: format!("be finite and above the lowest ({fmin_hz} Hz)"),
            got: format!("{fmax_hz} Hz"),
        }
        .into());
    }
    if points < 2 {
        return Err(AnalysisError::TooFewPoints { what: "a frequency sweep", points_are: "points", points }.into());
    }
    let r = (fmax_hz / fmin_hz).ln();
    Ok((0..points).map(|i| if i + 1 == points { fmax_hz } else { fmin_hz * (r * i as f64 / (points - 1) as f64).exp() }).collect())
}
