//! Single-input single-output rational filters as state-space realisations, for augmenting the
//! vehicle with road shaping, delay (Padé) and ISO weighting filters.

use super::C64;
use nalgebra::{DMatrix, DVector, RowDVector};

/// ẋ = A x + B u, y = C x + D u (s in rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Siso {
    /// State matrix, 1/s.
    pub a: DMatrix<f64>,
    /// Input column.
    pub b: DVector<f64>,
    /// Output row.
    pub c: RowDVector<f64>,
    /// Feed-through.
    pub d: f64,
}

impl Siso {
    /// A pure gain (no states).
    pub fn gain(d: f64) -> Siso {
        Siso { a: DMatrix::zeros(0, 0), b: DVector::zeros(0), c: RowDVector::zeros(0), d }
    }

    /// num(s)/den(s), coefficients in ascending powers of s, deg num ≤ deg den, in controllable
    /// canonical form. Fine for the low orders used here (≤ 6 in a normalised time).
    pub fn from_rational(num: &[f64], den: &[f64]) -> Siso {
        let mut den = den.to_vec();
        while den.len() > 1 && *den.last().unwrap() == 0.0 {
            den.pop();
        }
        let nd = den.len() - 1;
        assert!(num.len() <= nd + 1 || num[nd + 1..].iter().all(|&x| x == 0.0), "improper transfer function");
        let lead = den[nd];
        let coef = |i: usize| num.get(i).copied().unwrap_or(0.0) / lead;
        let d = coef(nd);
        let mut a = DMatrix::zeros(nd, nd);
        for i in 0..nd.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        let mut c = RowDVector::zeros(nd);
        for k in 0..nd {
            a[(nd - 1, k)] = -den[k] / lead;
            c[k] = coef(k) - d * den[k] / lead;
        }
        let mut b = DVector::zeros(nd);
        if nd > 0 {
            b[nd - 1] = 1.0;
        }
        Siso { a, b, c, d }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// `self` followed by `next`: y = next(self(u)).
    pub fn then(&self, next: &Siso) -> Siso {
        let (n1, n2) = (self.order(), next.order());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.a);
        a.view_mut((n1, 0), (n2, n1)).copy_from(&(&next.b * &self.c));
        let mut b = DVector::zeros(n1 + n2);
        b.rows_mut(0, n1).copy_from(&self.b);
        b.rows_mut(n1, n2).copy_from(&(&next.b * self.d));
        let mut c = RowDVector::zeros(n1 + n2);
        c.columns_mut(0, n1).copy_from(&(&self.c * next.d));
        c.columns_mut(n1, n2).copy_from(&next.c);
        Siso { a, b, c, d: self.d * next.d }
    }

    /// Transfer function at complex frequency `s` (rad/s). Allocates: for checks, not loops.
    pub fn eval(&self, s: C64) -> C64 {
        let n = self.order();
        if n == 0 {
            return C64::new(self.d, 0.0);
        }
        let m = DMatrix::from_fn(n, n, |i, j| if i == j { s } else { C64::new(0.0, 0.0) } - self.a[(i, j)]);
        let x = m.lu().solve(&self.b.map(|x| C64::new(x, 0.0))).expect("s is not a pole");
        (0..n).map(|i| x[i] * self.c[i]).sum::<C64>() + self.d
    }
}
