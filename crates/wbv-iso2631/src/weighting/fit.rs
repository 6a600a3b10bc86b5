//! A biquad cascade fitted to an analog transfer function, magnitude **and** phase.
//!
//! Why a fit: mapping each analog section on its own (matched poles, numerator matched in
//! magnitude) gets the magnitude right but not the phase: the digital filter then leads the
//! analog by about one sample (22° at 60 Hz at 1 kHz), and at 200 Hz sampling, where the 100 Hz
//! band limit is at Nyquist, even the magnitude is several per cent off. Here every pole and
//! zero of the cascade is adjusted jointly so that the complex ratio q = H_d/H_a is as close to 1
//! as a causal filter of that order allows.
//!
//! * Start: poles by the matched z-transform z = e^{pT} (exact positions), analog zeros mapped
//!   the same way, zeros at infinity put at z = −1, each section's gain matched at DC (or, for
//!   the sections with zeros at s = 0, well above their corner).
//! * Residuals on a log-spaced grid (12 points an octave): Re and Im of q − 1 from `f_lo` to
//!   `f_complex`; above it, up to `f_top`, only |q| − 1 (with a weight). Close to Nyquist a real
//!   digital filter's response is forced real at Nyquist itself, so there the phase cannot follow
//!   the analog and asking for it would spoil the fit everywhere else; the magnitude can.
//! * Levenberg–Marquardt on all free coefficients, with analytic derivatives and columns scaled
//!   to unit norm. A step is taken only if it lowers the cost and keeps every pole inside the
//!   unit circle, so the result is stable and never worse than the start.
//! * Zeros at s = 0 (the high-pass) stay exactly at z = 1: a constant input then gives exactly
//!   zero output, whatever the rounding of the fitted coefficients.
//!
//! Coefficients are held in powers of δ = 1 − z⁻¹ rather than z⁻¹: near DC, where the
//! high-pass poles of a 0.4 Hz corner sit within 10⁻³ of z = 1 at 1 kHz, the δ-coefficients are
//! of the size of the analog ones (δ ≈ jωT) and the fit stays well conditioned at any rate.

use super::design::match_poles;
use super::{AnalogSection, Biquad};
use crate::complex::{unit, C64};
use std::f64::consts::PI;

/// The frequency ranges of a fit, Hz (0 < `f_lo` < `f_complex` ≤ `f_top` < fs/2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FitBand {
    /// Lowest grid frequency.
    pub f_lo: f64,
    /// Magnitude and phase are fitted up to here.
    pub f_complex: f64,
    /// Only the magnitude is fitted from `f_complex` up to here.
    pub f_top: f64,
    /// Weight of a magnitude-only residual against a complex one.
    pub mag_weight: f64,
}

/// Grid points per octave.
const PER_OCTAVE: f64 = 12.0;
/// Levenberg–Marquardt iterations at most.
const MAX_ITER: usize = 150;
/// A step that lowers the cost by less than this fraction counts as a stall; three in a row end
/// the fit (the response then changes by far less than 10⁻⁴).
const STALL: f64 = 1e-6;

/// The free structure of one section.
#[derive(Clone, Copy, Debug)]
struct Shape {
    /// Zeros fixed at z = 1 (analog zeros at s = 0).
    dc_zeros: usize,
    /// Number of poles (0, 1 or 2).
    poles: usize,
}

impl Shape {
    fn of(sec: &AnalogSection) -> Shape {
        let dc_zeros = if sec.n[0] == 0.0 {
            if sec.n[1] == 0.0 {
                2
            } else {
                1
            }
        } else {
            0
        };
        let poles = if sec.d[2] != 0.0 {
            2
        } else if sec.d[1] != 0.0 {
            1
        } else {
            0
        };
        Shape { dc_zeros, poles }
    }
    fn n_num(&self) -> usize {
        3 - self.dc_zeros
    }
    fn n_par(&self) -> usize {
        self.n_num() + self.poles
    }
}

/// The numerator (in z⁻¹) of δ-coefficients c0 + c1 δ + c2 δ².
fn num_from_delta(c: [f64; 3]) -> [f64; 3] {
    [c[0] + c[1] + c[2], -c[1] - 2.0 * c[2], c[2]]
}

/// δ-coefficients of a numerator b0 + b1 z⁻¹ + b2 z⁻².
fn delta_from_num(b: [f64; 3]) -> [f64; 3] {
    [b[0] + b[1] + b[2], -b[1] - 2.0 * b[2], b[2]]
}

/// Denominator parameters of a section: A = e0 + e1 δ + (1 − e0 − e1) δ² for two poles,
/// e0 + (1 − e0) δ for one (so that the z⁰ coefficient is 1).
fn den_from_params(poles: usize, e: &[f64]) -> [f64; 2] {
    match poles {
        2 => {
            let e2 = 1.0 - e[0] - e[1];
            [-e[1] - 2.0 * e2, e2]
        }
        1 => [-(1.0 - e[0]), 0.0],
        _ => [0.0, 0.0],
    }
}

fn params_from_den(poles: usize, a: [f64; 2]) -> Vec<f64> {
    match poles {
        2 => {
            let e2 = a[1];
            let e1 = -a[0] - 2.0 * e2;
            vec![1.0 - e1 - e2, e1]
        }
        1 => vec![1.0 + a[0]],
        _ => vec![],
    }
}

fn stable(a: [f64; 2]) -> bool {
    a[1].abs() < 1.0 && a[0].abs() < 1.0 + a[1]
}

/// The starting section: matched poles and zeros, zeros at infinity at z = −1, gain matched.
fn initial(sec: &AnalogSection, shape: Shape, fs: f64) -> Biquad {
    let t = 1.0 / fs;
    let a = match_poles(sec.d, t);
    // Analog zeros other than those at s = 0: roots of n[dz] + n[dz+1] s + … .
    let rest: Vec<f64> = sec.n[shape.dc_zeros..].to_vec();
    let mut zeros: Vec<C64> = Vec::new();
    match rest.iter().rposition(|&c| c != 0.0) {
        Some(2) => {
            let (c0, c1, c2) = (rest[0], rest[1], rest[2]);
            let disc = C64::new(c1 * c1 - 4.0 * c2 * c0, 0.0).sqrt();
            zeros.push(((-c1 + disc) / (2.0 * c2) * t).exp());
            zeros.push(((-c1 - disc) / (2.0 * c2) * t).exp());
        }
        Some(1) => zeros.push(C64::new((-rest[0] / rest[1] * t).exp(), 0.0)),
        _ => {}
    }
    for _ in 0..shape.dc_zeros {
        zeros.push(C64::new(1.0, 0.0));
    }
    while zeros.len() < 2 {
        zeros.push(C64::new(-1.0, 0.0));
    }
    // (1 − z1 z⁻¹)(1 − z2 z⁻¹); the pair is real or conjugate, so the coefficients are real.
    let b = [1.0, -(zeros[0] + zeros[1]).re, (zeros[0] * zeros[1]).re];
    let unit_gain = Biquad { b, a };
    let w_ref = if shape.dc_zeros == 0 { 1e-9 } else { (10.0 * corner_rad_s(sec) * t).min(0.5 * PI) };
    let ha = sec.eval(C64::new(0.0, w_ref * fs)).norm();
    let hd = unit_gain.response_at(w_ref).norm();
    let g = if hd > 0.0 && ha.is_finite() { ha / hd } else { 1.0 };
    Biquad { b: b.map(|c| c * g), a }
}

/// Natural frequency of the section's denominator, rad/s (or of its numerator when the
/// denominator is constant).
fn corner_rad_s(sec: &AnalogSection) -> f64 {
    let w = |p: [f64; 3]| {
        if p[2] > 0.0 {
            (p[0] / p[2]).sqrt()
        } else if p[1] > 0.0 {
            p[0] / p[1]
        } else {
            0.0
        }
    };
    let wd = w(sec.d);
    if wd > 0.0 {
        wd
    } else {
        w(sec.n)
    }
}

/// One point of the grid.
struct Point {
    /// Analog response gain·ΠH_i there.
    ha: C64,
    /// δ, δ² at z = e^{jωT}.
    d1: C64,
    d2: C64,
    /// Magnitude and phase (true) or magnitude only (false).
    complex: bool,
}

struct Problem {
    shapes: Vec<Shape>,
    points: Vec<Point>,
    gain: f64,
    mag_weight: f64,
}

impl Problem {
    fn n_par(&self) -> usize {
        self.shapes.iter().map(Shape::n_par).sum()
    }

    fn rows(&self) -> usize {
        self.points.iter().map(|p| if p.complex { 2 } else { 1 }).sum()
    }

    fn delta_basis(p: &Point, k: usize) -> C64 {
        match k {
            0 => C64::new(1.0, 0.0),
            1 => p.d1,
            _ => p.d2,
        }
    }

    /// Numerator and denominator of section `i` at point `p`.
    fn section_at(&self, shape: Shape, par: &[f64], p: &Point) -> (C64, C64) {
        let mut b = C64::new(0.0, 0.0);
        for (j, &c) in par[..shape.n_num()].iter().enumerate() {
            b += Self::delta_basis(p, j + shape.dc_zeros) * c;
        }
        let e = &par[shape.n_num()..];
        let a = match shape.poles {
            2 => C64::new(e[0], 0.0) + p.d1 * e[1] + p.d2 * (1.0 - e[0] - e[1]),
            1 => C64::new(e[0], 0.0) + p.d1 * (1.0 - e[0]),
            _ => C64::new(1.0, 0.0),
        };
        (b, a)
    }

    /// Weighted residuals, and the Jacobian (row-major, rows × n_par) when asked.
    fn residuals(&self, v: &[f64], jac: Option<&mut Vec<f64>>) -> Vec<f64> {
        let np = self.n_par();
        let mut r = Vec::with_capacity(self.rows());
        let mut jrows: Vec<f64> = Vec::new();
        let want_j = jac.is_some();
        let mut dq = vec![C64::new(0.0, 0.0); np];
        let mut parts = vec![(C64::new(0.0, 0.0), C64::new(0.0, 0.0)); self.shapes.len()];
        for p in &self.points {
            let mut hd = C64::new(self.gain, 0.0);
            let mut off = 0;
            for (s, part) in self.shapes.iter().zip(parts.iter_mut()) {
                let (b, a) = self.section_at(*s, &v[off..off + s.n_par()], p);
                hd *= b / a;
                *part = (b, a);
                off += s.n_par();
            }
            let q = hd / p.ha;
            if want_j {
                let mut off = 0;
                for (s, (b, a)) in self.shapes.iter().zip(&parts) {
                    for j in 0..s.n_num() {
                        dq[off + j] = q * Self::delta_basis(p, j + s.dc_zeros) / b;
                    }
                    let o = off + s.n_num();
                    match s.poles {
                        2 => {
                            dq[o] = -q * (C64::new(1.0, 0.0) - p.d2) / a;
                            dq[o + 1] = -q * (p.d1 - p.d2) / a;
                        }
                        1 => dq[o] = -q * (C64::new(1.0, 0.0) - p.d1) / a,
                        _ => {}
                    }
                    off += s.n_par();
                }
            }
            if p.complex {
                r.push(q.re - 1.0);
                r.push(q.im);
                if want_j {
                    jrows.extend(dq.iter().map(|d| d.re));
                    jrows.extend(dq.iter().map(|d| d.im));
                }
            } else {
                let m = q.norm();
                r.push(self.mag_weight * (m - 1.0));
                if want_j {
                    jrows.extend(dq.iter().map(|d| self.mag_weight * (q.conj() * d).re / m));
                }
            }
        }
        if let Some(j) = jac {
            *j = jrows;
        }
        r
    }

    fn sections(&self, v: &[f64]) -> Vec<Biquad> {
        let mut off = 0;
        self.shapes
            .iter()
            .map(|s| {
                let par = &v[off..off + s.n_par()];
                off += s.n_par();
                let mut c = [0.0; 3];
                c[s.dc_zeros..].copy_from_slice(&par[..s.n_num()]);
                Biquad { b: num_from_delta(c), a: den_from_params(s.poles, &par[s.n_num()..]) }
            })
            .collect()
    }

    fn all_stable(&self, v: &[f64]) -> bool {
        let mut off = 0;
        self.shapes.iter().all(|s| {
            let e = &v[off + s.n_num()..off + s.n_par()];
            off += s.n_par();
            e.iter().all(|x| x.is_finite()) && (s.poles == 0 || stable(den_from_params(s.poles, e)))
        })
    }
}

/// The result of a fit: the sections and each one's gain at DC (B(1)/A(1), exact 0 for the
/// sections with zeros at z = 1), for starting the filter in steady state.
#[derive(Clone, Debug)]
pub(crate) struct Fitted {
    pub sections: Vec<Biquad>,
    pub dc_gains: Vec<f64>,
}

/// Fits a cascade of `secs.len()` biquads at `fs` (Hz) to gain·Πsecs over `band`.
pub(crate) fn fit_cascade(secs: &[AnalogSection], gain: f64, fs: f64, band: FitBand) -> Fitted {
    let shapes: Vec<Shape> = secs.iter().map(Shape::of).collect();
    let n = ((band.f_top / band.f_lo).log2() * PER_OCTAVE).ceil().max(2.0) as usize;
    let points: Vec<Point> = (0..=n)
        .map(|i| {
            let f = band.f_lo * (band.f_top / band.f_lo).powf(i as f64 / n as f64);
            let s = C64::new(0.0, 2.0 * PI * f);
            let ha = secs.iter().fold(C64::new(gain, 0.0), |acc, sec| acc * sec.eval(s));
            let d1 = C64::new(1.0, 0.0) - unit(-2.0 * PI * f / fs);
            Point { ha, d1, d2: d1 * d1, complex: f <= band.f_complex * (1.0 + 1e-12) }
        })
        .collect();
    let prob = Problem { shapes, points, gain, mag_weight: band.mag_weight };
    let mut v: Vec<f64> = Vec::with_capacity(prob.n_par());
    for (sec, s) in secs.iter().zip(&prob.shapes) {
        let b0 = initial(sec, *s, fs);
        v.extend_from_slice(&delta_from_num(b0.b)[s.dc_zeros..]);
        v.extend(params_from_den(s.poles, b0.a));
    }
    levenberg_marquardt(&prob, &mut v);
    let sections = prob.sections(&v);
    let mut off = 0;
    let dc_gains = prob
        .shapes
        .iter()
        .map(|s| {
            let par = &v[off..off + s.n_par()];
            off += s.n_par();
            // At z = 1, δ = 0: B(1) = c0 (0 with a zero there), A(1) = e0 (1 without poles).
            let b1 = if s.dc_zeros == 0 { par[0] } else { 0.0 };
            let a1 = if s.poles == 0 { 1.0 } else { par[s.n_num()] };
            b1 / a1
        })
        .collect();
    Fitted { sections, dc_gains }
}

fn levenberg_marquardt(prob: &Problem, v: &mut [f64]) {
    let np = prob.n_par();
    let sumsq = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let mut jac = Vec::new();
    let mut r = prob.residuals(v, Some(&mut jac));
    let mut cost = sumsq(&r);
    let mut lambda = 1e-3;
    let mut slow = 0;
    let (mut it_n, mut tries) = (0, 0);
    for _ in 0..MAX_ITER {
        it_n += 1;
        let rows = r.len();
        // Column scaling, then the normal equations of the scaled problem.
        let mut scale = vec![0.0; np];
        for row in 0..rows {
            for (k, sc) in scale.iter_mut().enumerate() {
                *sc += jac[row * np + k] * jac[row * np + k];
            }
        }
        for sc in &mut scale {
            *sc = if *sc > 0.0 { sc.sqrt() } else { 1.0 };
        }
        let mut ntn = vec![0.0; np * np];
        let mut g = vec![0.0; np];
        for row in 0..rows {
            let jr = &jac[row * np..(row + 1) * np];
            for i in 0..np {
                let ji = jr[i] / scale[i];
                g[i] += ji * r[row];
                for k in 0..=i {
                    ntn[i * np + k] += ji * jr[k] / scale[k];
                }
            }
        }
        let mut accepted = false;
        while lambda < 1e10 {
            let mut m = ntn.clone();
            for i in 0..np {
                m[i * np + i] += lambda;
            }
            if let Some(step) = cholesky_solve(&mut m, &g, np) {
                let trial: Vec<f64> = v.iter().zip(&step).zip(&scale).map(|((x, d), s)| x - d / s).collect();
                if prob.all_stable(&trial) {
                    let ct = sumsq(&prob.residuals(&trial, None));
                    if ct.is_finite() && ct < cost {
                        let gain = (cost - ct) / cost;
                        v.copy_from_slice(&trial);
                        r = prob.residuals(v, Some(&mut jac));
                        cost = ct;
                        lambda = (lambda / 3.0).max(1e-12);
                        accepted = true;
                        slow = if gain < STALL { slow + 1 } else { 0 };
                        break;
                    }
                }
            }
            lambda *= 4.0;
            tries += 1;
        }
        if !accepted || slow >= 3 {
            break;
        }
    }
    if std::env::var_os("WBV_FIT_DEBUG").is_some() {
        eprintln!("fit: {it_n} iterations, {tries} rejected, cost {cost:.3e}");
    }
}

/// Solves the symmetric positive definite system (lower triangle of `m`, row-major n×n)
/// m·x = b in place by Cholesky; `None` if it is not positive definite.
fn cholesky_solve(m: &mut [f64], b: &[f64], n: usize) -> Option<Vec<f64>> {
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= m[j * n + k] * m[j * n + k];
        }
        if d <= 0.0 || d.is_nan() {
            return None;
        }
        let d = d.sqrt();
        m[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= m[i * n + k] * m[j * n + k];
            }
            m[i * n + j] = s / d;
        }
    }
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            y[i] -= m[i * n + k] * y[k];
        }
        y[i] /= m[i * n + i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            y[i] -= m[k * n + i] * y[k];
        }
        y[i] /= m[i * n + i];
    }
    Some(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delta_and_z_coefficients_round_trip() {
        let b = [0.3, -0.7, 0.2];
        let back = num_from_delta(delta_from_num(b));
        for (x, y) in b.iter().zip(back) {
            assert!((x - y).abs() < 1e-15);
        }
        let a = [-1.6, 0.7];
        let back = den_from_params(2, &params_from_den(2, a));
        assert!((back[0] - a[0]).abs() < 1e-15 && (back[1] - a[1]).abs() < 1e-15);
    }

    #[test]
    fn cholesky_solves_a_known_system() {
        // [[4, 2], [2, 3]] x = [2, 1] → x = [0.5, 0]
        let mut m = vec![4.0, 0.0, 2.0, 3.0];
        let x = cholesky_solve(&mut m, &[2.0, 1.0], 2).unwrap();
        assert!((x[0] - 0.5).abs() < 1e-15 && x[1].abs() < 1e-15);
        let mut bad = vec![-1.0, 0.0, 0.0, 1.0];
        assert!(cholesky_solve(&mut bad, &[1.0, 1.0], 2).is_none());
    }
}
