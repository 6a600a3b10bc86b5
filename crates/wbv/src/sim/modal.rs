//! Diagonal (modal) form of the discrete system: one complex multiply per mode and step
//! instead of a dense matrix–vector product.
//!
//! A = V Λ V⁻¹, z = V⁻¹ x: z_{k+1} = e^{λh} z_k + V⁻¹(Γ0 − Γ1) u_k + V⁻¹Γ1 u_{k+1}. For a real system the
//! modes come in conjugate pairs; only one of each is stepped and its output counted twice.

use super::discrete::Discrete;
use nalgebra::{Complex, DMatrix, DVector};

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

/// Diagonal scaling D (powers of two) that balances the rows and columns of A (Parlett and
/// Reinsch, as LAPACK's gebal without permutation): D⁻¹·A·D has rows and columns of like norm.
fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    for _ in 0..32 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += (a[(j, i)] * d[i] / d[j]).abs();
                r += (a[(i, j)] * d[j] / d[i]).abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = c + r;
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 {
                c2 *= 2.0;
                r2 /= 2.0;
                f *= 2.0;
            }
            while c2 >= r2 * 2.0 {
                c2 /= 2.0;
                r2 *= 2.0;
                f /= 2.0;
            }
            if c2 + r2 < 0.95 * s {
                converged = false;
                d[i] *= f;
            }
        }
        if converged {
            break;
        }
    }
    d
}

impl Modes {
    /// Diagonalises A. Returns None when A is defective or badly conditioned (repeated roots,
    /// critical damping), in which case the caller steps the dense form instead.
    pub fn new(a: &DMatrix<f64>) -> Option<Modes> {
        let ns = a.nrows();
        // Balanced first (A = D·Ab·D⁻¹ with D diagonal powers of two, exact in floating point):
        // displacements (m) and momenta (N·s) differ by orders of magnitude in a stiff mode (a
        // 5e6 N/m bushing), which makes V ill-conditioned in the raw state without any physical
        // near-defect. The condition test below is on the balanced eigenvectors, where rounding
        // acts; V = D·Vb and V⁻¹ = Vb⁻¹·D⁻¹ carry the scaling exactly.
        let d = balance(a);
        let fa = faer::Mat::<f64>::from_fn(ns, ns, |i, j| a[(i, j)] * d[j] / d[i]);
        let eig = fa.eigen().ok()?;
        let (u, s) = (eig.U(), eig.S());
        let s = s.column_vector();
        let lam: Vec<C64> = (0..ns).map(|j| C64::new(s[j].re, s[j].im)).collect();
        let vb = DMatrix::<C64>::from_fn(ns, ns, |i, j| {
            let x = u[(i, j)];
            C64::new(x.re, x.im)
        });
        let vbinv = vb.clone().try_inverse()?;
        // A defective or nearly defective A (repeated roots, critical damping) shows as a
        // nearly singular V: refuse when its condition number (Frobenius) passes 1e8, so that
        // rounding amplified by it stays far below the accuracy the tests ask (1e-6).
        let norm = |m: &DMatrix<C64>| m.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let cond = norm(&vb) * norm(&vbinv);
        if !(cond.is_finite() && cond < 1e8) {
            return None;
        }
        let v = DMatrix::<C64>::from_fn(ns, ns, |i, j| vb[(i, j)] * d[i]);
        let vinv = DMatrix::<C64>::from_fn(ns, ns, |i, j| vbinv[(i, j)] / d[j]);
        let scale: f64 = lam.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1.0);
        let mut keep = Vec::new();
        let mut weight = Vec::new();
        for (j, l) in lam.iter().enumerate() {
            if crate::assembly::is_real_eigenvalue(l.im, scale) {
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

/// Modes are stepped in groups of this many lanes (one AVX-512 register, two AVX2 ones).
pub(crate) const LANES: usize = 8;

/// One group of modes.
pub(crate) type Lanes = [f64; LANES];

/// What one lane of the stepped coordinates holds in its re and im places.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// A conjugate pair (kept mode k): Re z_k and Im z_k.
    Pair(usize),
    /// Real modes (kept modes k₁ and, if any, k₂), one in each place: two real roots share a
    /// lane, so an overdamped root does not leave half a lane stepping zeros.
    Reals(usize, Option<usize>),
    /// Padding after the last mode.
    Empty,
}

/// The discrete system in modal coordinates, ready to step. Each lane l of a group holds two
/// real coordinates (re, im): z_re ← a·z_re + b·z_im + f_re and z_im ← c·z_im + d·z_re + f_im,
/// which is the complex product e^{λh} z for a conjugate pair (a = c = Re e^{λh},
/// d = −b = Im e^{λh}) and two independent decays for two real roots (b = d = 0). Lanes are
/// padded to whole groups of [`LANES`] (padding is zero), so one step is a few vector
/// operations.
#[derive(Debug, Clone)]
pub struct ModalStepper {
    /// The step's coefficients by group: a, b, c, d above.
    pub(crate) a: Vec<Lanes>,
    pub(crate) b: Vec<Lanes>,
    pub(crate) c: Vec<Lanes>,
    pub(crate) d: Vec<Lanes>,
    /// Weight of the road at the step's start, u_k: V⁻¹(Γ0 − Γ1) of each lane's re and im
    /// places, by contact then group: [contact·groups + group]. (Weights on u_k and u_{k+1},
    /// rather than on u_k and Δu, save a subtraction and a broadcast per contact and step.)
    pub(crate) h0_re: Vec<Lanes>,
    pub(crate) h0_im: Vec<Lanes>,
    /// Weight of the road at the step's end, u_{k+1}: V⁻¹Γ1, same layout.
    pub(crate) h1_re: Vec<Lanes>,
    pub(crate) h1_im: Vec<Lanes>,
    /// The lanes, group by group.
    slots: Vec<Slot>,
    /// Modes with real roots' eigenvectors turned real (a unit phase moved from V to V⁻¹).
    modes: Modes,
}

impl ModalStepper {
    /// Builds the stepper from the modes and the exact discretisation.
    pub fn new(mut modes: Modes, d: &Discrete) -> ModalStepper {
        let nk = modes.lambda.len();
        let (pairs, reals): (Vec<usize>, Vec<usize>) = (0..nk).partition(|&k| modes.weight[k] == 2.0);
        for &k in &reals {
            // V⁻¹ row of a real root may come with any unit phase; remove it so its modal
            // coordinate is real and only its real part need be stepped.
            let big = (0..modes.w.ncols()).max_by(|&i, &j| modes.w[(k, i)].norm().total_cmp(&modes.w[(k, j)].norm())).unwrap_or(0);
            let p = modes.w[(k, big)];
            if p.norm() > 0.0 {
                let unit = p / p.norm();
                modes.w.row_mut(k).iter_mut().for_each(|x| *x /= unit);
                modes.v.column_mut(k).iter_mut().for_each(|x| *x *= unit);
            }
        }
        let mut slots: Vec<Slot> = pairs.iter().map(|&k| Slot::Pair(k)).collect();
        slots.extend(reals.chunks(2).map(|r| Slot::Reals(r[0], r.get(1).copied())));
        let groups = slots.len().div_ceil(LANES).max(1);
        slots.resize(groups * LANES, Slot::Empty);
        let to_c = |m: &DMatrix<f64>| m.map(|x| C64::new(x, 0.0));
        let h0 = &modes.w * to_c(&(&d.gamma0 - &d.gamma1));
        let h1 = &modes.w * to_c(&d.gamma1);
        let nc = d.gamma0.ncols();
        let e: Vec<C64> = modes.lambda.iter().map(|l| (l * d.dt).exp()).collect();
        let by_group = |f: &dyn Fn(Slot) -> f64| -> Vec<Lanes> { (0..groups).map(|g| std::array::from_fn(|l| f(slots[g * LANES + l]))).collect() };
        let by_contact = |f: &dyn Fn(Slot, usize) -> f64| -> Vec<Lanes> { (0..nc).flat_map(|j| by_group(&|s| f(s, j))).collect() };
        // The re and im places of V⁻¹Γ's row for each lane.
        fn re_place(m: &DMatrix<C64>, s: Slot, j: usize) -> f64 {
            match s {
                Slot::Pair(k) | Slot::Reals(k, _) => m[(k, j)].re,
                Slot::Empty => 0.0,
            }
        }
        fn im_place(m: &DMatrix<C64>, s: Slot, j: usize) -> f64 {
            match s {
                Slot::Pair(k) => m[(k, j)].im,
                Slot::Reals(_, Some(k)) => m[(k, j)].re,
                _ => 0.0,
            }
        }
        ModalStepper {
            a: by_group(&|s| match s {
                Slot::Pair(k) | Slot::Reals(k, _) => e[k].re,
                Slot::Empty => 0.0,
            }),
            b: by_group(&|s| if let Slot::Pair(k) = s { -e[k].im } else { 0.0 }),
            c: by_group(&|s| match s {
                Slot::Pair(k) | Slot::Reals(_, Some(k)) => e[k].re,
                _ => 0.0,
            }),
            d: by_group(&|s| if let Slot::Pair(k) = s { e[k].im } else { 0.0 }),
            h0_re: by_contact(&|s, j| re_place(&h0, s, j)),
            h0_im: by_contact(&|s, j| im_place(&h0, s, j)),
            h1_re: by_contact(&|s, j| re_place(&h1, s, j)),
            h1_im: by_contact(&|s, j| im_place(&h1, s, j)),
            slots,
            modes,
        }
    }

    /// Number of lane groups.
    pub(crate) fn groups(&self) -> usize {
        self.a.len()
    }

    /// Number of stepped real coordinates: the re places of every lane, then the im places.
    pub(crate) fn width(&self) -> usize {
        2 * self.slots.len()
    }

    /// The stepped coordinates of the state x.
    pub(crate) fn coordinates(&self, x: &DVector<f64>) -> Vec<f64> {
        let z = &self.modes.w * x.map(|v| C64::new(v, 0.0));
        let n = self.slots.len();
        let mut out = vec![0.0; 2 * n];
        for (l, s) in self.slots.iter().enumerate() {
            match *s {
                Slot::Pair(k) => (out[l], out[n + l]) = (z[k].re, z[k].im),
                Slot::Reals(k1, k2) => (out[l], out[n + l]) = (z[k1].re, k2.map_or(0.0, |k| z[k].re)),
                Slot::Empty => {}
            }
        }
        out
    }

    /// Weight of each stepped coordinate (rows, as [`ModalStepper::coordinates`]) in each
    /// output y = C x (columns).
    pub(crate) fn output_weights(&self, c: &DMatrix<f64>) -> DMatrix<f64> {
        let cv = c.map(|x| C64::new(x, 0.0)) * &self.modes.v;
        let n = self.slots.len();
        // A pair contributes 2 Re(c_k z_k) = 2 (Re c_k · Re z_k − Im c_k · Im z_k).
        DMatrix::from_fn(2 * n, c.nrows(), |col, r| match (self.slots[col % n], col < n) {
            (Slot::Pair(k), true) => 2.0 * cv[(r, k)].re,
            (Slot::Pair(k), false) => -2.0 * cv[(r, k)].im,
            (Slot::Reals(k, _), true) | (Slot::Reals(_, Some(k)), false) => cv[(r, k)].re,
            _ => 0.0,
        })
    }
}
