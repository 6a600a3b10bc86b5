//! Time simulation of the linear model by exact discretisation (matrix exponential, first-order
//! hold on the road), stepped in modal coordinates when A is diagonalisable.

mod discrete;
mod modal;
mod response;

pub use discrete::Discrete;
pub use modal::{ModalStepper, Modes};
use modal::{Lanes, LANES};
pub use response::{peak, rms, TimeResponse};

use crate::assembly::{LinearSystem, OutputMap};
use crate::error::{Result, WbvError};
use crate::road::RoadInput;
use nalgebra::{Complex, DMatrix, DVector};

/// Length and sampling of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Output sample rate, Hz (also the step of the exact discretisation).
    pub rate_hz: f64,
}

impl Default for SimOptions {
    /// 120 s at 1000 Hz, the paper's run length.
    fn default() -> Self {
        SimOptions { duration_s: 120.0, rate_hz: 1000.0 }
    }
}

/// wbv requires this many samples per period of the highest mode, so that the peaks of the
/// fastest motion are sampled within 5 % (1 − cos(π/10)). A choice, not a standard.
pub const SAMPLES_PER_HIGHEST_MODE: f64 = 10.0;

/// Highest natural frequency of the model's oscillatory modes, |λ|/2π, Hz.
pub fn highest_mode_hz(sys: &LinearSystem) -> f64 {
    let ss = sys.state_space();
    ss.a.complex_eigenvalues().iter().filter(|l| l.im.abs() > 0.0).map(|l| l.norm()).fold(0.0, f64::max)
        / (2.0 * std::f64::consts::PI)
}

/// Checks duration and rate against each other and the model.
pub fn check_options(sys: &LinearSystem, opts: &SimOptions) -> Result<()> {
    if !(opts.duration_s.is_finite() && opts.duration_s > 0.0) {
        return Err(WbvError::Option(format!("duration must be positive and finite, got {} s", opts.duration_s)));
    }
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0) {
        return Err(WbvError::Option(format!("rate must be positive and finite, got {} Hz", opts.rate_hz)));
    }
    let fmax = highest_mode_hz(sys);
    let need = SAMPLES_PER_HIGHEST_MODE * fmax;
    if opts.rate_hz < need {
        return Err(WbvError::Option(format!(
            "rate {} Hz is too low for this model: its highest mode is at {:.1} Hz and wbv needs {} samples per period, \
             i.e. at least {:.0} Hz",
            opts.rate_hz, fmax, SAMPLES_PER_HIGHEST_MODE, need.ceil()
        )));
    }
    let samples = opts.duration_s * opts.rate_hz;
    if samples < 2.0 {
        return Err(WbvError::Option(format!("{} s at {} Hz is fewer than 2 samples", opts.duration_s, opts.rate_hz)));
    }
    if samples > 2e9 {
        return Err(WbvError::Option(format!("{samples:.0} samples is more than wbv holds in one run (2e9)")));
    }
    Ok(())
}

/// The state stepper: modal when possible, dense otherwise.
enum Stepper {
    Modal(ModalStepper),
    Dense(Discrete),
}

/// A prepared simulation: discretised once, run many times (optimisers, benchmarks).
///
/// Each block of samples is stepped into a history H (samples × columns: the stepped state,
/// then u, then u̇), and every output is one product Y = H·W with a precomputed W: the output
/// work is a matrix multiply, not a loop per sample and output.
pub struct Simulator {
    stepper: Stepper,
    map: OutputMap,
    /// p₀ = −B_c u(0): at rest, q = q̇ = 0.
    bc: DMatrix<f64>,
    n: usize,
    nc: usize,
    dt: f64,
    /// Number of stepped real coordinates (modal: re and im of each kept mode).
    width: usize,
    /// Output weights on the history columns (columns × every output).
    w: DMatrix<f64>,
}

/// Samples per block: the history of one block stays in the L2 cache.
const BLOCK: usize = 1024;

/// Leading dimension of the blocks `Simulator::run_blocks` hands out.
pub const BLOCK_LEN: usize = BLOCK;

impl Simulator {
    /// Discretises the model at `rate_hz`.
    pub fn new(sys: &LinearSystem, rate_hz: f64) -> Simulator {
        Self::build(sys, rate_hz, true)
    }

    /// The same simulator stepping the dense state (Φ x): slower, for checking the modal one.
    pub fn new_dense(sys: &LinearSystem, rate_hz: f64) -> Simulator {
        Self::build(sys, rate_hz, false)
    }

    fn build(sys: &LinearSystem, rate_hz: f64, modal: bool) -> Simulator {
        let ss = sys.state_space();
        let dt = 1.0 / rate_hz;
        let d = Discrete::new(&ss, dt);
        let map = sys.outputs();
        let nc = sys.contacts.len();
        let ny = map.names.len();
        // Output rows as functions of the stepped coordinates (re/im parts for modes).
        let (stepper, width, coef) = match Modes::new(&ss.a).filter(|_| modal) {
            Some(modes) => {
                let nk = modes.lambda.len();
                let padded = nk.div_ceil(LANES) * LANES;
                let cz = map.c.map(|x| Complex::new(x, 0.0)) * &modes.v;
                // y = Σ w_k Re(c_k z_k) = Σ w_k (Re c_k · Re z_k − Im c_k · Im z_k); padding is 0.
                let coef = DMatrix::from_fn(2 * padded, ny, |col, r| {
                    let k = col % padded;
                    if k >= nk {
                        return 0.0;
                    }
                    let c = cz[(r, k)] * modes.weight[k];
                    if col < padded { c.re } else { -c.im }
                });
                (Stepper::Modal(ModalStepper::new(modes, &d)), 2 * padded, coef)
            }
            None => (Stepper::Dense(d), 2 * sys.n(), map.c.transpose()),
        };
        let mut w = DMatrix::zeros(width + 2 * nc, ny);
        w.view_mut((0, 0), (width, ny)).copy_from(&coef);
        w.view_mut((width, 0), (nc, ny)).copy_from(&map.d.transpose());
        w.view_mut((width + nc, 0), (nc, ny)).copy_from(&map.e.transpose());
        Simulator { stepper, map, bc: sys.bc.clone(), n: sys.n(), nc, dt, width, w }
    }

    /// Whether the fast modal stepper is in use.
    pub fn is_modal(&self) -> bool {
        matches!(self.stepper, Stepper::Modal(_))
    }

    /// The map of every output the simulator can produce.
    pub fn output_map(&self) -> &OutputMap {
        &self.map
    }

    /// Runs `samples` steps from rest and records the outputs in `rows` (indices into
    /// [`Simulator::output_map`]).
    pub fn run(&self, road: &mut dyn RoadInput, samples: usize, rows: &[usize]) -> Result<TimeResponse> {
        let mut data = DMatrix::zeros(samples, rows.len());
        self.run_blocks(road, samples, rows, &mut |k0, len, block| {
            for r in 0..rows.len() {
                data.as_mut_slice()[r * samples + k0..r * samples + k0 + len].copy_from_slice(&block[r * BLOCK..r * BLOCK + len]);
            }
        })?;
        Ok(TimeResponse::new(
            self.dt,
            samples,
            rows.iter().map(|&r| self.map.names[r].clone()).collect(),
            rows.iter().map(|&r| self.map.kinds[r]).collect(),
            rows.iter().map(|&r| self.map.units[r]).collect(),
            data,
        ))
    }

    /// Runs `samples` steps from rest and hands the outputs in `rows` to `sink` block by block:
    /// `sink(k0, len, block)` gets samples k0..k0+len, output r at `block[r·BLOCK_LEN + i]`.
    /// Memory stays constant whatever the duration (hours of simulated time stream through).
    pub fn run_blocks(&self, road: &mut dyn RoadInput, samples: usize, rows: &[usize], sink: &mut dyn FnMut(usize, usize, &[f64])) -> Result<()> {
        if road.contacts() != self.nc {
            return Err(WbvError::Option(format!("the road drives {} contacts but the model has {}", road.contacts(), self.nc)));
        }
        let nc = self.nc;
        let cols = self.width + 2 * nc;
        let w = DMatrix::from_fn(cols, rows.len(), |c, r| self.w[(c, rows[r])]);
        let mut block = vec![0.0; BLOCK * rows.len()];
        let mut u = vec![0.0; nc * (BLOCK + 1)];
        let mut ud = vec![0.0; nc * (BLOCK + 1)];
        // History, time-major: row i holds the stepped coordinates, u and u̇ of sample i.
        let mut hist = vec![0.0; BLOCK * cols];
        let mut state: Vec<f64> = Vec::new();
        let mut k0 = 0;
        while k0 < samples {
            let len = BLOCK.min(samples - k0);
            let stride = len + 1;
            road.fill(k0, self.dt, stride, &mut u[..nc * stride], &mut ud[..nc * stride]);
            if k0 == 0 {
                // At rest: q = 0, q̇ = 0, so p = M q̇ − B_c u = −B_c u(0).
                let mut x0 = DVector::zeros(2 * self.n);
                for j in 0..nc {
                    for i in 0..self.n {
                        x0[self.n + i] -= self.bc[(i, j)] * u[j * stride];
                    }
                }
                state = match &self.stepper {
                    Stepper::Modal(m) => {
                        let z = &m.modes.w * x0.map(|x| Complex::new(x, 0.0));
                        let padded = self.width / 2;
                        let mut s = vec![0.0; 2 * padded];
                        for (k, zk) in z.iter().enumerate() {
                            s[k] = zk.re;
                            s[padded + k] = zk.im;
                        }
                        s
                    }
                    Stepper::Dense(_) => x0.iter().cloned().collect(),
                };
            }
            match &self.stepper {
                Stepper::Modal(m) => step_modal(m, &mut state, &u, stride, len, nc, &mut hist, cols),
                Stepper::Dense(d) => step_dense(d, &mut state, &u, stride, len, nc, &mut hist, cols),
            }
            for i in 0..len {
                let row = &mut hist[i * cols + self.width..(i + 1) * cols];
                for j in 0..nc {
                    row[j] = u[j * stride + i];
                    row[nc + j] = ud[j * stride + i];
                }
            }
            if !rows.is_empty() {
                // Y[k0.., :] = H (len × cols, row-major) · W (cols × outputs, column-major),
                // written straight into the column-major result.
                let ny = rows.len();
                // SAFETY: the strides describe `hist` (len × cols, row-major), `w` (cols × ny,
                // column-major) and `block` (len × ny, column-major with leading dimension
                // BLOCK), all in bounds: (len−1)·cols + cols−1 < hist.len() and
                // (ny−1)·BLOCK + len−1 < block.len().
                unsafe {
                    matrixmultiply::dgemm(
                        len, cols, ny, 1.0,
                        hist.as_ptr(), cols as isize, 1,
                        w.as_ptr(), 1, cols as isize,
                        0.0,
                        block.as_mut_ptr(), 1, BLOCK as isize,
                    );
                }
            }
            sink(k0, len, &block);
            k0 += len;
        }
        Ok(())
    }
}

/// Records the modal state (re parts of every group, then im parts) in row i of `h` at each
/// sample of the block, then steps it: z ← e^{λh} z + g0·u_i + g1·(u_{i+1} − u_i).
#[allow(clippy::too_many_arguments)]
fn step_modal(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64], cols: usize) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has the features this copy of the kernel is compiled for.
        unsafe { step_modal_avx2(m, z, u, stride, len, nc, h, cols) };
        return;
    }
    modal_kernel::<false>(m, z, u, stride, len, nc, h, cols)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn step_modal_avx2(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64], cols: usize) {
    modal_kernel::<true>(m, z, u, stride, len, nc, h, cols)
}

#[inline(always)]
fn fma<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Picks a kernel compiled for this model's number of lane groups and contacts, so the
/// coefficients stay in registers across the time loop; any other size takes the general one.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn modal_kernel<const FMA: bool>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64], cols: usize) {
    macro_rules! fixed {
        ($($g:literal, $c:literal);*) => {
            match (m.groups(), nc) {
                $(($g, $c) => modal_kernel_fixed::<FMA, $g, $c>(m, z, u, stride, len, h, cols),)*
                _ => modal_kernel_any::<FMA>(m, z, u, stride, len, nc, h, cols),
            }
        };
    }
    fixed!(1, 1; 1, 2; 1, 4; 2, 1; 2, 2; 2, 4; 3, 2; 3, 4; 4, 4)
}

#[inline(always)]
fn modal_kernel_fixed<const FMA: bool, const G: usize, const NC: usize>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, h: &mut [f64], cols: usize) {
    let padded = G * LANES;
    let load = |v: &[Lanes], off: usize| -> [Lanes; G] { std::array::from_fn(|g| v[off + g]) };
    let (dr, di) = (load(&m.decay_re, 0), load(&m.decay_im, 0));
    let g0r: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.g0_re, j * G));
    let g0i: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.g0_im, j * G));
    let g1r: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.g1_re, j * G));
    let g1i: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.g1_im, j * G));
    let mut zr: [Lanes; G] = std::array::from_fn(|g| z[g * LANES..(g + 1) * LANES].try_into().unwrap());
    let mut zi: [Lanes; G] = std::array::from_fn(|g| z[padded + g * LANES..padded + (g + 1) * LANES].try_into().unwrap());
    for i in 0..len {
        let row = &mut h[i * cols..i * cols + 2 * padded];
        for g in 0..G {
            row[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
            row[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
        }
        let u0: [f64; NC] = std::array::from_fn(|j| u[j * stride + i]);
        let du: [f64; NC] = std::array::from_fn(|j| u[j * stride + i + 1] - u0[j]);
        for g in 0..G {
            let (a, b) = (zr[g], zi[g]);
            // The road's contribution first: it does not depend on z, so only two FMAs per step
            // lie on the loop-carried chain through the state.
            let mut fr = [0.0; LANES];
            let mut fi = [0.0; LANES];
            for j in 0..NC {
                for l in 0..LANES {
                    fr[l] = fma::<FMA>(g1r[j][g][l], du[j], fma::<FMA>(g0r[j][g][l], u0[j], fr[l]));
                    fi[l] = fma::<FMA>(g1i[j][g][l], du[j], fma::<FMA>(g0i[j][g][l], u0[j], fi[l]));
                }
            }
            for l in 0..LANES {
                zr[g][l] = fma::<FMA>(dr[g][l], a[l], fma::<FMA>(-di[g][l], b[l], fr[l]));
                zi[g][l] = fma::<FMA>(dr[g][l], b[l], fma::<FMA>(di[g][l], a[l], fi[l]));
            }
        }
    }
    for g in 0..G {
        z[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
        z[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn modal_kernel_any<const FMA: bool>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64], cols: usize) {
    let groups = m.groups();
    let padded = groups * LANES;
    let mut zr: Vec<Lanes> = (0..groups).map(|g| z[g * LANES..(g + 1) * LANES].try_into().unwrap()).collect();
    let mut zi: Vec<Lanes> = (0..groups).map(|g| z[padded + g * LANES..padded + (g + 1) * LANES].try_into().unwrap()).collect();
    for i in 0..len {
        let row = &mut h[i * cols..i * cols + 2 * padded];
        for g in 0..groups {
            row[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
            row[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
        }
        for g in 0..groups {
            let (dr, di) = (&m.decay_re[g], &m.decay_im[g]);
            let (a, b) = (zr[g], zi[g]);
            let mut nr = [0.0; LANES];
            let mut ni = [0.0; LANES];
            for l in 0..LANES {
                nr[l] = fma::<FMA>(dr[l], a[l], -di[l] * b[l]);
                ni[l] = fma::<FMA>(dr[l], b[l], di[l] * a[l]);
            }
            for j in 0..nc {
                let u0 = u[j * stride + i];
                let du = u[j * stride + i + 1] - u0;
                let k = j * groups + g;
                let (g0r, g0i, g1r, g1i) = (&m.g0_re[k], &m.g0_im[k], &m.g1_re[k], &m.g1_im[k]);
                for l in 0..LANES {
                    nr[l] = fma::<FMA>(g1r[l], du, fma::<FMA>(g0r[l], u0, nr[l]));
                    ni[l] = fma::<FMA>(g1i[l], du, fma::<FMA>(g0i[l], u0, ni[l]));
                }
            }
            zr[g] = nr;
            zi[g] = ni;
        }
    }
    for g in 0..groups {
        z[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
        z[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
    }
}

#[allow(clippy::too_many_arguments)]
fn step_dense(d: &Discrete, x: &mut Vec<f64>, u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64], cols: usize) {
    let ns = x.len();
    let mut cur = DVector::from_column_slice(x);
    let mut next = DVector::zeros(ns);
    for i in 0..len {
        h[i * cols..i * cols + ns].copy_from_slice(cur.as_slice());
        d.phi.mul_to(&cur, &mut next);
        for j in 0..nc {
            let (u0, u1) = (u[j * stride + i], u[j * stride + i + 1]);
            for k in 0..ns {
                next[k] += d.gamma0[(k, j)] * u0 + d.gamma1[(k, j)] * (u1 - u0);
            }
        }
        std::mem::swap(&mut cur, &mut next);
    }
    x.copy_from_slice(cur.as_slice());
}

/// Simulates `sys` over `road` and records every output (DOF displacement, velocity and
/// acceleration; link deflection and force).
pub fn simulate(sys: &LinearSystem, road: &mut dyn RoadInput, opts: &SimOptions) -> Result<TimeResponse> {
    check_options(sys, opts)?;
    let sim = Simulator::new(sys, opts.rate_hz);
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    sim.run(road, (opts.duration_s * opts.rate_hz).round() as usize, &rows)
}
