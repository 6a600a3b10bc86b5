//! Time simulation of the linear model by exact discretisation (matrix exponential, first-order
//! hold on the road), stepped in modal coordinates when A is diagonalisable.

mod discrete;
mod fused;
mod modal;
mod outputs;
mod physical;
pub mod piecewise;
mod response;
mod stepping;
pub mod validity;

pub use discrete::Discrete;
use fused::{FusedPlan, RoadSeries};
pub use modal::{ModalStepper, Modes};
use outputs::{History, OutputWeights};
use physical::{BlockStats, PhysicalPlan};
pub use piecewise::{simulate_nonlinear, NonlinearOutcome, NonlinearRun, PiecewiseSimulator};
use response::Columns;
pub use response::{peak, rms, RmsPeak, TimeResponse};
use stepping::{step_dense, step_modal};

use crate::assembly::{LinearSystem, OutputMap};
use crate::cpu::{selected_path, Path};
use crate::error::{AnalysisError, Result};
use crate::road::RoadInput;
use nalgebra::{DMatrix, DVector};
use std::mem::MaybeUninit;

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
    ss.a.complex_eigenvalues().iter().filter(|l| l.im.abs() > 0.0).map(|l| l.norm()).fold(0.0, f64::max) / (2.0 * std::f64::consts::PI)
}

/// Checks duration and rate against each other and the model.
pub fn check_options(sys: &LinearSystem, opts: &SimOptions) -> Result<()> {
    if !(opts.duration_s.is_finite() && opts.duration_s > 0.0) {
        return Err(AnalysisError::OutOfRange { what: "duration", rule: "be positive and finite".into(), got: format!("{} s", opts.duration_s) }.into());
    }
    if !(opts.rate_hz.is_finite() && opts.rate_hz > 0.0) {
        return Err(AnalysisError::OutOfRange { what: "rate", rule: "be positive and finite".into(), got: format!("{} Hz", opts.rate_hz) }.into());
    }
    let fmax = highest_mode_hz(sys);
    let need = SAMPLES_PER_HIGHEST_MODE * fmax;
    if opts.rate_hz < need {
        return Err(AnalysisError::RateTooLow { rate_hz: opts.rate_hz, highest_mode_hz: fmax, per_period: SAMPLES_PER_HIGHEST_MODE, need_hz: need.ceil() }.into());
    }
    let samples = opts.duration_s * opts.rate_hz;
    if samples < 2.0 {
        return Err(AnalysisError::TooFewSamples { duration_s: opts.duration_s, rate_hz: opts.rate_hz }.into());
    }
    if samples > 2e9 {
        return Err(AnalysisError::TooManySamples { samples }.into());
    }
    Ok(())
}

/// The state stepper: modal when possible, dense otherwise.
enum Stepper {
    Modal(Box<ModalStepper>),
    Dense(Discrete),
}

/// A prepared simulation: discretised once, run many times (optimisers, benchmarks).
///
/// Each block of samples is stepped into a history (the stepped coordinates row by row, beside
/// the road's u and u̇), and every output is one product y = Σ_c W[c]·h_c with precomputed
/// weights W: the output work is a tiled, vectorised product, not a loop per sample and output.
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
    /// The state-space state on the stepped coordinates (width × 2n): stage one of the
    /// two-stage product ([`PhysicalPlan`]).
    phys: DMatrix<f64>,
    /// Whether whole tiles go through the fused pass (`fused`) where it has a kernel; off
    /// only to check it against the two stages.
    fuse: bool,
    /// Whether many outputs are formed through the state ([`PhysicalPlan`]) where that saves
    /// work; off only to check it against the direct product.
    two_stage: bool,
    /// The kernels' copy: [`selected_path`], or a weaker one in tests.
    path: Path,
}

/// Samples per block: the road is filled, the state stepped and the outputs formed this many
/// at a time, so a block's road and history (16 coordinates for the half car, 32 KiB) stay in
/// the L1 cache from one stage to the next.
const BLOCK: usize = 256;

/// Results larger than this are written with streaming stores (see `fused`): 4 MiB, twice
/// this machine's L2 cache per core. Smaller ones may still be in cache when read.
const STREAM_ABOVE_BYTES: usize = 4 << 20;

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
        // Output rows as functions of the stepped coordinates.
        let (stepper, width, coef, phys) = match Modes::new(&ss.a).filter(|_| modal) {
            Some(modes) => {
                let m = ModalStepper::new(modes, &d);
                let (width, coef, phys) = (m.width(), m.output_weights(&map.c), m.output_weights(&DMatrix::identity(2 * sys.n(), 2 * sys.n())));
                (Stepper::Modal(Box::new(m)), width, coef, phys)
            }
            None => (Stepper::Dense(d), 2 * sys.n(), map.c.transpose(), DMatrix::identity(2 * sys.n(), 2 * sys.n())),
        };
        let mut w = DMatrix::zeros(width + 2 * nc, ny);
        w.view_mut((0, 0), (width, ny)).copy_from(&coef);
        w.view_mut((width, 0), (nc, ny)).copy_from(&map.d.transpose());
        w.view_mut((width + nc, 0), (nc, ny)).copy_from(&map.e.transpose());
        Simulator { stepper, map, bc: sys.bc.clone(), n: sys.n(), nc, dt, width, w, phys, fuse: true, two_stage: true, path: selected_path() }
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
        let mut stats = vec![RmsPeak::default(); rows.len()];
        // Written in place, once: the output product fills every element of every block, so
        // the result is never zeroed first (a pass over memory as long as the run itself; with
        // a zeroed Vec the stored 8-output benchmark ran about 10 % slower at best, up to 1.5×
        // on a busy host: the allocator reuses the last run's memory and must clear it). `Columns::build` checks
        // that every sample was written whenever debug assertions are on.
        // SAFETY: `drive` returns Ok only after writing every sample of every output
        // (`OutputWeights::apply` and the fused pass write every element of each block).
        let data = unsafe { Columns::build(rows.len(), samples, |buf, ld| self.drive(road, samples, rows, Destination::Whole(buf, ld, &mut stats))) }?;
        Ok(TimeResponse::of_rows(&self.map, rows, self.dt, samples, data, stats))
    }

    /// Runs `samples` steps from rest, gathers the r.m.s. and peak of every output in `rows`,
    /// hands each block of the outputs in `watch` to `observe(position in rows, samples)` (the
    /// checks a caller makes as the run streams by), and keeps the series of `keep` only (both
    /// indices into [`Simulator::output_map`], each also in `rows`): what a run that writes no
    /// time series needs, without the memory of the rest. The other outputs are formed for
    /// their r.m.s. and peak, and not stored even for a block. Returns the kept series (their
    /// stats included) and the stats of `rows`, in its order.
    pub fn run_keeping(
        &self,
        road: &mut dyn RoadInput,
        samples: usize,
        rows: &[usize],
        keep: &[usize],
        watch: &[usize],
        observe: &mut dyn FnMut(usize, &[f64]),
    ) -> Result<(TimeResponse, Vec<RmsPeak>)> {
        let position = |k: &usize| rows.iter().position(|r| r == k).ok_or(AnalysisError::OutputNotRun { output: *k });
        let slot: Vec<usize> = keep.iter().map(position).collect::<std::result::Result<_, _>>()?;
        let watched: Vec<usize> = watch.iter().map(position).collect::<std::result::Result<_, _>>()?;
        let mut stored = vec![false; rows.len()];
        slot.iter().chain(&watched).for_each(|&r| stored[r] = true);
        let mut stats = vec![RmsPeak::default(); rows.len()];
        // The kept series are written straight where the response keeps them, block by block.
        // SAFETY: `run_blocks` returns Ok only after handing every sample 0..samples to the sink,
        // which copies each kept row's samples of the block into its series.
        let data = unsafe {
            Columns::build(keep.len(), samples, |buf, ld| {
                let sink = &mut |k0, len, block: &[f64]| {
                    for &r in &watched {
                        observe(r, &block[r * BLOCK_LEN..r * BLOCK_LEN + len]);
                    }
                    for (j, &r) in slot.iter().enumerate() {
                        for (dst, &v) in buf[j * ld + k0..j * ld + k0 + len].iter_mut().zip(&block[r * BLOCK_LEN..r * BLOCK_LEN + len]) {
                            *dst = MaybeUninit::new(v);
                        }
                    }
                };
                self.drive(road, samples, rows, Destination::Blocks(sink, Some(&mut stats), Some(&stored)))
            })
        }?;
        let response = TimeResponse::of_rows(&self.map, keep, self.dt, samples, data, slot.iter().map(|&s| stats[s]).collect());
        Ok((response, stats))
    }

    /// Runs `samples` steps from rest and hands the outputs in `rows` to `sink` block by block:
    /// `sink(k0, len, block)` gets samples k0..k0+len, output r at `block[r·BLOCK_LEN + i]`.
    /// Memory stays constant whatever the duration (hours of simulated time stream through).
    pub fn run_blocks(&self, road: &mut dyn RoadInput, samples: usize, rows: &[usize], sink: &mut dyn FnMut(usize, usize, &[f64])) -> Result<()> {
        self.drive(road, samples, rows, Destination::Blocks(sink, None, None))
    }

    fn drive(&self, road: &mut dyn RoadInput, samples: usize, rows: &[usize], mut dest: Destination) -> Result<()> {
        if road.contacts() != self.nc {
            return Err(AnalysisError::ContactCount { road: road.contacts(), model: self.nc }.into());
        }
        let (nc, width) = (self.nc, self.width);
        let weights = self.direct(rows);
        let physical = self.plan(rows);
        let plan = match &self.stepper {
            Stepper::Modal(m) if self.fuse && physical.is_none() => FusedPlan::new(self.path, m, &weights, nc),
            _ => None,
        };
        let mut scratch = vec![MaybeUninit::new(0.0); physical.as_ref().map_or(0, PhysicalPlan::scratch_len)];
        // The squares and peaks the two-stage product gathers as it writes a block.
        let mut gathered = BlockStats::new(if physical.is_some() { rows.len() } else { 0 });
        let mut block = match dest {
            Destination::Blocks(..) => vec![MaybeUninit::new(0.0); BLOCK * rows.len()],
            Destination::Whole(..) => Vec::new(),
        };
        let all = vec![true; rows.len()];
        let stored = match &dest {
            Destination::Blocks(_, _, Some(stored)) => stored,
            _ => &all[..],
        };
        let mut u = vec![0.0; nc * (BLOCK + 1)];
        let mut ud = vec![0.0; nc * (BLOCK + 1)];
        // History of one block: the stepped coordinates of sample i at hist[i·width..].
        let mut hist = vec![0.0; BLOCK * width];
        let mut state = Vec::new();
        let mut k0 = 0;
        while k0 < samples {
            let len = BLOCK.min(samples - k0);
            let stride = len + 1;
            road.fill(k0, self.dt, stride, &mut u[..nc * stride], &mut ud[..nc * stride]);
            if k0 == 0 {
                state = self.initial_state(|j| u[j * stride]);
            }
            if rows.is_empty() {
                // Nothing recorded: the state is still stepped (the road may be checked, timed).
                self.step(&mut state, &u, stride, len, &mut hist);
                k0 += len;
                continue;
            }
            // A whole result larger than the L2 cache would not be in cache when read anyway:
            // streamed past it, which saves reading each line before writing it.
            let stream = matches!(&dest, Destination::Whole(data, ..) if std::mem::size_of_val(*data) > STREAM_ABOVE_BYTES);
            let (out, ld, stats): (&mut [MaybeUninit<f64>], usize, Option<&mut [RmsPeak]>) = match &mut dest {
                Destination::Whole(data, ld, stats) => (&mut data[k0..], *ld, Some(&mut **stats)),
                Destination::Blocks(_, stats, _) => (&mut block, BLOCK, stats.as_deref_mut()),
            };
            // The whole tiles in one fused pass where there is a kernel for the shape, the
            // rest (or all) in two stages: step into the history, then the output product.
            let fused = match &self.stepper {
                Stepper::Modal(m) => plan.as_ref().map(|p| p.run(m, &mut state, &RoadSeries { u: &u, ud: &ud, stride }, len, out, ld, stream)),
                Stepper::Dense(_) => None,
            };
            let done = fused.as_ref().map_or(0, |f| f.done);
            if done < len {
                self.step(&mut state, &u[done..], stride, len - done, &mut hist);
                let h = History { state: &hist, width, u: &u[done..], ud: &ud[done..], stride, contacts: nc, len: len - done };
                match &physical {
                    Some(p) => {
                        gathered.reset();
                        p.apply(self.path, &h, &mut scratch, &mut out[done..], ld, stored, &mut gathered);
                    }
                    None => weights.apply(self.path, &h, &mut out[done..], ld),
                }
            }
            // Each output's r.m.s. and peak: what the fused pass and the two-stage product
            // gathered as they wrote, else a pass over what was written.
            for (r, s) in stats.into_iter().flatten().enumerate() {
                if let Some(f) = &fused {
                    s.add_reduced(f.sum_sq[r], f.peak[r], done);
                }
                if done < len && physical.is_some() {
                    s.add_lanes(&gathered.sum_sq[r], &gathered.peak[r], len - done);
                } else if done < len {
                    let written = &out[r * ld + done..r * ld + len];
                    // SAFETY: these len − done values have just been written (`apply`).
                    s.add(unsafe { std::slice::from_raw_parts(written.as_ptr().cast::<f64>(), len - done) });
                }
            }
            if let Destination::Blocks(sink, ..) = &mut dest {
                // SAFETY: initialised when made, and only ever written with values since (the
                // rows not stored keep their zeros, and the sink does not read them).
                sink(k0, len, unsafe { std::slice::from_raw_parts(block.as_ptr().cast::<f64>(), block.len()) });
            }
            k0 += len;
        }
        Ok(())
    }

    /// The direct product of output rows `rows`.
    fn direct(&self, rows: &[usize]) -> OutputWeights {
        OutputWeights::new(self.width + 2 * self.nc, rows.len(), |c, r| self.w[(c, rows[r])])
    }

    /// The two-stage product of output rows `rows`, where it saves work.
    fn plan(&self, rows: &[usize]) -> Option<PhysicalPlan> {
        self.two_stage.then(|| PhysicalPlan::new(&self.phys, &self.map.c, &self.map.d, &self.map.e, rows, &self.direct(rows))).flatten()
    }

    /// Steps the state through `len` samples of the road `u`, recording it in `hist`.
    fn step(&self, state: &mut [f64], u: &[f64], stride: usize, len: usize, hist: &mut [f64]) {
        match &self.stepper {
            Stepper::Modal(m) => step_modal(self.path, m, state, u, stride, len, self.nc, hist),
            Stepper::Dense(d) => step_dense(d, state, u, stride, len, self.nc, hist),
        }
    }

    /// The stepped coordinates at rest: q = 0, q̇ = 0, so p = M q̇ − B_c u = −B_c u(0).
    fn initial_state(&self, u0: impl Fn(usize) -> f64) -> Vec<f64> {
        let nc = self.nc;
        let mut x0 = DVector::zeros(2 * self.n);
        for j in 0..nc {
            for i in 0..self.n {
                x0[self.n + i] -= self.bc[(i, j)] * u0(j);
            }
        }
        match &self.stepper {
            Stepper::Modal(m) => m.coordinates(&x0),
            Stepper::Dense(_) => x0.iter().cloned().collect(),
        }
    }
}

/// Where the outputs of a run go.
enum Destination<'a> {
    /// The whole result, not yet initialised (output r's series from `r·ld`), and the
    /// r.m.s. and peak of each output, gathered as each block is written.
    Whole(&'a mut [MaybeUninit<f64>], usize, &'a mut [RmsPeak]),
    /// A block at a time, to a sink, and (if given) the r.m.s. and peak of each output,
    /// gathered as each block is written; and (if given) which outputs the sink reads, the
    /// others formed for their r.m.s. and peak only, their rows of the block left as they were
    /// (where the product allows: the two-stage one).
    Blocks(&'a mut dyn FnMut(usize, usize, &[f64]), Option<&'a mut [RmsPeak]>, Option<&'a [bool]>),
}

/// Simulates `sys` over `road` and records every output (DOF displacement, velocity and
/// acceleration; link deflection and force).
pub fn simulate(sys: &LinearSystem, road: &mut dyn RoadInput, opts: &SimOptions) -> Result<TimeResponse> {
    check_options(sys, opts)?;
    let sim = Simulator::new(sys, opts.rate_hz);
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    sim.run(road, (opts.duration_s * opts.rate_hz).round() as usize, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::OutputKind;
    use crate::road::{SineRoad, SineSpec};

    /// The fused pass against the two stages, on both cars, for up to eight outputs of every
    /// kind (each kind reads a different number of road series) and a mix. The arithmetic is
    /// the same; only the order of the output sums may differ from the general two-stage
    /// kernel, so the series agree to rounding (1e-13 of their peak) and the peaks exactly where
    /// they do. 1003 samples: whole blocks, then a part block whose last three samples are not a
    /// whole tile; and one run long enough to be written with streaming stores.
    #[test]
    fn fused_pass_equals_the_two_stages() {
        if selected_path() != Path::Avx512 {
            eprintln!("fused pass: this CPU lacks AVX-512, so the fused kernel does not run; only the two stages compared with themselves");
        }
        for preset in ["saravanan-half-car", "saravanan-full-car"] {
            let model = crate::presets::load(preset, &[]).unwrap();
            let sys = LinearSystem::assemble(&model).unwrap();
            let fused = Simulator::new(&sys, 1000.0);
            let two_stage = Simulator { fuse: false, ..Simulator::new(&sys, 1000.0) };
            let map = fused.output_map();
            let mut sets: Vec<Vec<usize>> = [OutputKind::Displacement, OutputKind::Velocity, OutputKind::Acceleration, OutputKind::Deflection, OutputKind::Force]
                .iter()
                .map(|&k| map.rows_of(k).take(8).collect())
                .collect();
            sets.push(vec![0, 3, map.names.len() - 1]);
            // A result above STREAM_ABOVE_BYTES, written with streaming stores.
            let long: Vec<usize> = map.rows_of(OutputKind::Acceleration).take(8).collect();
            let runs = sets.into_iter().map(|r| (r, 1003)).chain([(long, STREAM_ABOVE_BYTES / 64 + 3)]);
            for (rows, samples) in runs {
                let run = |sim: &Simulator| sim.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), samples, &rows).unwrap();
                let before = fused::kernel_runs();
                let (a, b) = (run(&fused), run(&two_stage));
                // The fused kernel is AVX-512 code: it runs exactly when that path is selected.
                assert_eq!(fused::kernel_runs() > before, selected_path() == Path::Avx512, "{preset} {rows:?}: fused kernel runs on {:?}", selected_path());
                for i in 0..rows.len() {
                    let (x, y) = (a.series(i), b.series(i));
                    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let err = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
                    assert!(scale > 0.0 && err <= 1e-13 * scale, "{preset}: {} {:?}: {err:e} of {scale:e}", a.names[i], a.kinds[i]);
                    let (ra, rb) = (a.stats(i).rms(), b.stats(i).rms());
                    assert!((ra - rb).abs() <= 1e-13 * rb, "{preset}: {} r.m.s. {ra} vs {rb}", a.names[i]);
                    assert!((a.stats(i).peak() - b.stats(i).peak()).abs() <= 1e-13 * scale);
                }
                // The streamed form (blocks to a sink) takes the same paths.
                let blocks = |sim: &Simulator| {
                    let mut all = Vec::new();
                    sim.run_blocks(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1003, &rows, &mut |_, len, b| {
                        all.extend((0..rows.len()).flat_map(|r| b[r * BLOCK_LEN..r * BLOCK_LEN + len].to_vec()));
                    })
                    .unwrap();
                    all
                };
                let (x, y) = (blocks(&fused), blocks(&two_stage));
                let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let err = x.iter().zip(&y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
                assert!(x.len() == y.len() && err <= 1e-13 * scale, "{preset}, blocks: {err:e} of {scale:e}");
            }
        }
    }
    /// A whole run on every path this CPU has against the portable run, which always runs: the
    /// vector copies fuse multiply-adds (and AVX-512 takes the fused pass), so the series agree
    /// to rounding of the outputs of each kind. Both cars, every output, 1003 samples (a part block, a part tile), whole
    /// and streamed.
    #[test]
    fn every_path_simulates_like_the_portable_one() {
        let paths = crate::cpu::paths_under_test("simulation");
        for preset in ["saravanan-half-car", "saravanan-full-car"] {
            let model = crate::presets::load(preset, &[]).unwrap();
            let sys = LinearSystem::assemble(&model).unwrap();
            let portable = Simulator { path: Path::Portable, ..Simulator::new(&sys, 1000.0) };
            let rows: Vec<usize> = (0..portable.output_map().names.len()).collect();
            let run = |sim: &Simulator| sim.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1003, &rows).unwrap();
            let want = run(&portable);
            for &path in &paths {
                let sim = Simulator { path, ..Simulator::new(&sys, 1000.0) };
                let got = run(&sim);
                let peak = |i: usize| want.series(i).iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for i in 0..rows.len() {
                    let (x, y) = (got.series(i), want.series(i));
                    // Rounding relative to the outputs of this kind: a series that is zero by
                    // symmetry (the half car's roll) is rounding alone.
                    let scale = (0..rows.len()).filter(|&k| want.kinds[k] == want.kinds[i]).map(peak).fold(0.0, f64::max);
                    let err = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
                    assert!(err <= 1e-11 * scale, "{preset} on {path:?}: {} {:?}: {err:e} of {scale:e}", want.names[i], want.kinds[i]);
                }
                let mut streamed = Vec::new();
                sim.run_blocks(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1003, &rows, &mut |_, len, b| {
                    streamed.push((0..rows.len()).map(|r| b[r * BLOCK_LEN..r * BLOCK_LEN + len].to_vec()).collect::<Vec<_>>());
                })
                .unwrap();
                for i in 0..rows.len() {
                    let series: Vec<f64> = streamed.iter().flat_map(|b| b[i].iter().copied()).collect();
                    assert_eq!(series, got.series(i), "{preset} on {path:?}: streamed {}", want.names[i]);
                }
            }
        }
    }
}
