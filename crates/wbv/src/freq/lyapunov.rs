//! The continuous Lyapunov equation A X + X Aᵀ + Q = 0 by Bartels–Stewart on a real Schur form.
//!
//! A = U T Uᵀ with T upper quasi-triangular (1×1 blocks for real eigenvalues, 2×2 for complex
//! pairs). With Y = Uᵀ X U and F = Uᵀ Q U the equation becomes T Y + Y Tᵀ + F = 0, solved block by
//! block from the bottom-right corner: for row block I and column block J,
//! T_II Y_IJ + Y_IJ T_JJᵀ = −F_IJ − Σ_{K>I} T_IK Y_KJ − Σ_{L>J} Y_IL T_JLᵀ,
//! a Sylvester equation of size at most 2×2 solved through its 4×4 Kronecker form.

// Block indices into T, Y and the small Kronecker systems read best as explicit ranges.
#![allow(clippy::needless_range_loop)]

use crate::error::{AnalysisError, Result};
use nalgebra::DMatrix;

/// Solves A X + X Aᵀ + Q = 0 for X (symmetric when Q is). A must be stable (every eigenvalue
/// with negative real part), otherwise the steady covariance does not exist and this fails.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    assert!(a.is_square() && q.shape() == (n, n), "A and Q must be square of one size");
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    // Balance first: the augmented vehicle mixes kg·m/s momenta, metres and filter states whose
    // scales differ by 1e6; without it the solution loses ~5 digits (seen: 3e-5 in r.m.s.).
    let mut ab = a.clone();
    let d = balance(&mut ab);
    let qb = DMatrix::from_fn(n, n, |i, j| q[(i, j)] / (d[i] * d[j]));
    let schur = nalgebra::Schur::try_new(ab, f64::EPSILON, 0).ok_or(AnalysisError::SchurDiverged)?;
    let (u, t) = schur.unpack();
    let f = u.transpose() * qb * &u;
    let y = solve_quasi_triangular(&t, &f)?;
    let mut x = &u * y * u.transpose();
    for i in 0..n {
        for j in 0..n {
            x[(i, j)] *= d[i] * d[j];
        }
    }
    // Symmetrise away the rounding.
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (x[(i, j)] + x[(j, i)]);
            x[(i, j)] = s;
            x[(j, i)] = s;
        }
    }
    Ok(x)
}

/// Parlett–Reinsch balancing by powers of 2 (exact in floating point): replaces `a` by
/// D⁻¹ A D with rows and columns of similar norms and returns the diagonal of D.
pub(crate) fn balance(a: &mut DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
    }
    d
}

/// Block starts of a quasi-triangular T: a 2×2 block where the subdiagonal is not negligible.
fn blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let two = i + 1 < n && t[(i + 1, i)].abs() > 1e-15 * (t[(i, i)].abs() + t[(i + 1, i + 1)].abs()).max(f64::MIN_POSITIVE);
        let size = if two { 2 } else { 1 };
        out.push((i, size));
        i += size;
    }
    out
}

/// T Y + Y Tᵀ + F = 0 with T upper quasi-triangular.
fn solve_quasi_triangular(t: &DMatrix<f64>, f: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = t.nrows();
    let bl = blocks(t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    let scale = t.amax().max(f64::MIN_POSITIVE);
    for jb in (0..bl.len()).rev() {
        let (j0, q) = bl[jb];
        for ib in (0..bl.len()).rev() {
            let (i0, p) = bl[ib];
            // Right-hand side R = −F_IJ − Σ_{K>I} T_IK Y_KJ − Σ_{L>J} Y_IL T_JLᵀ (at most 2×2).
            let mut r = [[0.0f64; 2]; 2];
            for a in 0..p {
                for b in 0..q {
                    let (i, j) = (i0 + a, j0 + b);
                    let mut s = -f[(i, j)];
                    for k in i0 + p..n {
                        s -= t[(i, k)] * y[(k, j)];
                    }
                    for l in j0 + q..n {
                        s -= y[(i, l)] * t[(j, l)];
                    }
                    r[a][b] = s;
                }
            }
            // (I_q ⊗ T_II + T_JJ ⊗ I_p) vec(Y_IJ) = vec(R), column-major vec: index a + p·b.
            let m = p * q;
            let mut k = [[0.0f64; 5]; 4];
            for b in 0..q {
                for a in 0..p {
                    let row = a + p * b;
                    for d in 0..q {
                        for c in 0..p {
                            let col = c + p * d;
                            let mut v = 0.0;
                            if b == d {
                                v += t[(i0 + a, i0 + c)];
                            }
                            if a == c {
                                v += t[(j0 + b, j0 + d)];
                            }
                            k[row][col] = v;
                        }
                    }
                    k[row][4] = r[a][b];
                }
            }
            let sol = solve_small(&mut k, m, scale).ok_or(AnalysisError::LyapunovSingular)?;
            for b in 0..q {
                for a in 0..p {
                    y[(i0 + a, j0 + b)] = sol[a + p * b];
                }
            }
        }
    }
    Ok(y)
}

/// Gaussian elimination with partial pivoting on an m×(m+1) augmented system, m ≤ 4.
fn solve_small(k: &mut [[f64; 5]; 4], m: usize, scale: f64) -> Option<[f64; 4]> {
    for col in 0..m {
        let piv = (col..m).max_by(|&a, &b| k[a][col].abs().total_cmp(&k[b][col].abs()))?;
        if k[piv][col].abs() <= 1e-14 * scale {
            return None;
        }
        k.swap(col, piv);
        for row in col + 1..m {
            let factor = k[row][col] / k[col][col];
            for c in col..m {
                k[row][c] -= factor * k[col][c];
            }
            k[row][4] -= factor * k[col][4];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..m).rev() {
        let mut s = k[row][4];
        for c in row + 1..m {
            s -= k[row][c] * x[c];
        }
        x[row] = s / k[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64, uniform in [−1, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// Dense solve of (I ⊗ A + A ⊗ I) vec X = −vec Q.
    fn kronecker(a: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        let n = a.nrows();
        let mut big = DMatrix::zeros(n * n, n * n);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    // (A X)_{ij} = Σ_k A_ik X_kj ; (X Aᵀ)_{ij} = Σ_k X_ik A_jk; vec index i + n j.
                    big[(i + n * j, k + n * j)] += a[(i, k)];
                    big[(i + n * j, i + n * k)] += a[(j, k)];
                }
            }
        }
        let rhs = -nalgebra::DVector::from_column_slice(q.as_slice());
        let x = big.lu().solve(&rhs).unwrap();
        DMatrix::from_column_slice(n, n, x.as_slice())
    }

    #[test]
    fn random_stable_matrices_against_kronecker_solve() {
        let mut rng = Rng(7);
        for n in 1..=7 {
            for _ in 0..20 {
                let mut a = DMatrix::from_fn(n, n, |_, _| rng.next() * 3.0);
                // Shift the spectrum left of the imaginary axis: stable, with complex pairs.
                let shift = a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
                for i in 0..n {
                    a[(i, i)] -= shift + 0.1 + rng.next().abs();
                }
                let g = DMatrix::from_fn(n, 2, |_, _| rng.next());
                let q = &g * g.transpose();
                let x = lyapunov(&a, &q).unwrap();
                let want = kronecker(&a, &q);
                let err = (&x - &want).amax() / want.amax();
                assert!(err < 1e-10, "n = {n}: relative error {err}");
                let res = (&a * &x + &x * a.transpose() + &q).amax() / q.amax();
                assert!(res < 1e-10, "residual {res}");
            }
        }
    }

    #[test]
    fn unstable_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert!(lyapunov(&a, &DMatrix::identity(2, 2)).is_err());
    }
}
