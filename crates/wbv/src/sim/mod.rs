//! Time simulation of the linear model by exact discretisation (matrix exponential, first-order
//! hold on the road), stepped in modal coordinates when A is diagonalisable.

mod discrete;
mod modal;
mod response;

pub use discrete::Discrete;
pub use modal::{ModalStepper, Modes};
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
pub struct Simulator {
    stepper: Stepper,
    map: OutputMap,
    /// −M⁻¹... the p-part of the initial state: p₀ = −B_c u(0) (at rest, q = q̇ = 0).
    bc: DMatrix<f64>,
    n: usize,
    nc: usize,
    dt: f64,
    /// Output coefficients on the stepped coordinates, real and imaginary parts (ny × nk).
    cz_re: DMatrix<f64>,
    cz_im: DMatrix<f64>,
}

const BLOCK: usize = 512;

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
        let (stepper, cz_re, cz_im) = match Modes::new(&ss.a).filter(|_| modal) {
            Some(modes) => {
                let cz = map.c.map(|x| Complex::new(x, 0.0)) * &modes.v;
                let w = DMatrix::from_fn(cz.nrows(), cz.ncols(), |_, k| modes.weight[k]);
                let re = cz.map(|z| z.re).component_mul(&w);
                let im = cz.map(|z| z.im).component_mul(&w);
                (Stepper::Modal(ModalStepper::new(&ss, modes, &d)), re, im)
            }
            None => {
                let ns = ss.a.nrows();
                (Stepper::Dense(d), map.c.clone(), DMatrix::zeros(map.c.nrows(), ns))
            }
        };
        Simulator { stepper, map, bc: sys.bc.clone(), n: sys.n(), nc: sys.contacts.len(), dt, cz_re, cz_im }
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
        if road.contacts() != self.nc {
            return Err(WbvError::Option(format!("the road drives {} contacts but the model has {}", road.contacts(), self.nc)));
        }
        let nk = self.cz_re.ncols();
        let nc = self.nc;
        let mut data = vec![0.0; rows.len() * samples];
        let mut u = vec![0.0; nc * (BLOCK + 1)];
        let mut ud = vec![0.0; nc * (BLOCK + 1)];
        let mut zr = vec![0.0; nk * BLOCK];
        let mut zi = vec![0.0; nk * BLOCK];
        let mut state: Vec<Complex<f64>> = Vec::new();
        let mut dense_x = DVector::zeros(0);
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
                match &self.stepper {
                    Stepper::Modal(m) => {
                        let xc = x0.map(|x| Complex::new(x, 0.0));
                        state = (&m.modes.w * xc).iter().cloned().collect();
                    }
                    Stepper::Dense(_) => dense_x = x0,
                }
            }
            match &self.stepper {
                Stepper::Modal(m) => step_modal(m, &mut state, &u, stride, len, nc, &mut zr, &mut zi),
                Stepper::Dense(d) => step_dense(d, &mut dense_x, &u, stride, len, nc, &mut zr),
            }
            for (ri, &r) in rows.iter().enumerate() {
                let y = &mut data[ri * samples + k0..ri * samples + k0 + len];
                y.fill(0.0);
                for j in 0..nc {
                    let (dj, ej) = (self.map.d[(r, j)], self.map.e[(r, j)]);
                    if dj != 0.0 || ej != 0.0 {
                        let (uj, udj) = (&u[j * stride..j * stride + len], &ud[j * stride..j * stride + len]);
                        for i in 0..len {
                            y[i] += dj * uj[i] + ej * udj[i];
                        }
                    }
                }
                for m in 0..nk {
                    let (a, b) = (self.cz_re[(r, m)], self.cz_im[(r, m)]);
                    let (xr, xi) = (&zr[m * BLOCK..m * BLOCK + len], &zi[m * BLOCK..m * BLOCK + len]);
                    if b == 0.0 {
                        for i in 0..len {
                            y[i] += a * xr[i];
                        }
                    } else {
                        for i in 0..len {
                            y[i] += a * xr[i] - b * xi[i];
                        }
                    }
                }
            }
            k0 += len;
        }
        Ok(TimeResponse::new(
            self.dt,
            samples,
            rows.iter().map(|&r| self.map.names[r].clone()).collect(),
            rows.iter().map(|&r| self.map.kinds[r]).collect(),
            rows.iter().map(|&r| self.map.units[r]).collect(),
            data,
        ))
    }
}

/// Records the modal state at each sample of the block, then steps it.
#[allow(clippy::too_many_arguments)]
fn step_modal(m: &ModalStepper, z: &mut [Complex<f64>], u: &[f64], stride: usize, len: usize, nc: usize, zr: &mut [f64], zi: &mut [f64]) {
    for i in 0..len {
        for (k, zk) in z.iter_mut().enumerate() {
            zr[k * BLOCK + i] = zk.re;
            zi[k * BLOCK + i] = zk.im;
            let mut next = m.decay[k] * *zk;
            for j in 0..nc {
                let (u0, u1) = (u[j * stride + i], u[j * stride + i + 1]);
                next += m.g0[k * nc + j] * u0 + m.g1[k * nc + j] * (u1 - u0);
            }
            *zk = next;
        }
    }
}

fn step_dense(d: &Discrete, x: &mut DVector<f64>, u: &[f64], stride: usize, len: usize, nc: usize, zr: &mut [f64]) {
    let ns = x.len();
    let mut next = DVector::zeros(ns);
    for i in 0..len {
        for k in 0..ns {
            zr[k * BLOCK + i] = x[k];
        }
        d.phi.mul_to(x, &mut next);
        for j in 0..nc {
            let (u0, u1) = (u[j * stride + i], u[j * stride + i + 1]);
            for k in 0..ns {
                next[k] += d.gamma0[(k, j)] * u0 + d.gamma1[(k, j)] * (u1 - u0);
            }
        }
        std::mem::swap(x, &mut next);
    }
}

/// Simulates `sys` over `road` and records every output (DOF displacement, velocity and
/// acceleration; link deflection and force).
pub fn simulate(sys: &LinearSystem, road: &mut dyn RoadInput, opts: &SimOptions) -> Result<TimeResponse> {
    check_options(sys, opts)?;
    let sim = Simulator::new(sys, opts.rate_hz);
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    sim.run(road, (opts.duration_s * opts.rate_hz).round() as usize, &rows)
}
