//! Diagonal (modal) form of the discrete system: one complex multiply per mode and step
//! instead of a dense matrix–vector product.
//!
//! A = V Λ V⁻¹, z = V⁻¹ x: z_{k+1} = e^{λh} z_k + V⁻¹Γ0 u_k + V⁻¹Γ1 Δu. For a real system the
//! modes come in conjugate pairs; only one of each is stepped and its output counted twice.

use super::discrete::Discrete;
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
        // A defective or nearly defective A (repeated roots, critical damping) shows as a
        // nearly singular V: refuse when its condition number (Frobenius) passes 1e8, so that
        // rounding amplified by it stays far below the accuracy the tests ask (1e-6).
        let norm = |m: &DMatrix<C64>| m.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let cond = norm(&v) * norm(&vinv);
        if !(cond.is_finite() && cond < 1e8) {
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

/// Modes are stepped in groups of this many lanes (one AVX2 register).
pub(crate) const LANES: usize = 4;

/// One group of modes.
pub(crate) type Lanes = [f64; LANES];

/// The discrete system in modal coordinates, ready to step. Real and imaginary parts are
/// stored apart and the modes padded to whole groups of [`LANES`] (padding modes are zero), so
/// one step is a few vector operations.
#[derive(Debug, Clone)]
pub struct ModalStepper {
    /// e^{λh} per kept mode, by group.
    pub(crate) decay_re: Vec<Lanes>,
    pub(crate) decay_im: Vec<Lanes>,
    /// V⁻¹Γ0 by contact then group: [contact·groups + group].
    pub(crate) g0_re: Vec<Lanes>,
    pub(crate) g0_im: Vec<Lanes>,
    /// V⁻¹Γ1, same layout.
    pub(crate) g1_re: Vec<Lanes>,
    pub(crate) g1_im: Vec<Lanes>,
    pub(crate) modes: Modes,
}

impl ModalStepper {
    /// Builds the stepper from the modes and the exact discretisation.
    pub fn new(modes: Modes, d: &Discrete) -> ModalStepper {
        let to_c = |m: &DMatrix<f64>| m.map(|x| C64::new(x, 0.0));
        let g0 = &modes.w * to_c(&d.gamma0);
        let g1 = &modes.w * to_c(&d.gamma1);
        let nk = modes.lambda.len();
        let groups = nk.div_ceil(LANES);
        let nc = d.gamma0.ncols();
        let decay: Vec<C64> = modes.lambda.iter().map(|l| (l * d.dt).exp()).collect();
        let lanes = |f: &dyn Fn(usize) -> f64, g: usize| -> Lanes {
            let mut a = [0.0; LANES];
            for (l, v) in a.iter_mut().enumerate() {
                let k = g * LANES + l;
                if k < nk {
                    *v = f(k);
                }
            }
            a
        };
        let per_mode = |f: &dyn Fn(usize) -> f64| (0..groups).map(|g| lanes(f, g)).collect::<Vec<_>>();
        let per_input = |m: &DMatrix<C64>, re: bool| {
            (0..nc).flat_map(|j| (0..groups).map(move |g| (j, g))).map(|(j, g)| lanes(&|k| if re { m[(k, j)].re } else { m[(k, j)].im }, g)).collect::<Vec<_>>()
        };
        ModalStepper {
            decay_re: per_mode(&|k| decay[k].re),
            decay_im: per_mode(&|k| decay[k].im),
            g0_re: per_input(&g0, true),
            g0_im: per_input(&g0, false),
            g1_re: per_input(&g1, true),
            g1_im: per_input(&g1, false),
            modes,
        }
    }

    /// Number of lane groups.
    pub(crate) fn groups(&self) -> usize {
        self.decay_re.len()
    }
}
