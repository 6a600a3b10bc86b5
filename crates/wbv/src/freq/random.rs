//! Random response to an ISO 8608 road at constant speed: output PSDs and r.m.s. values,
//! unweighted and ISO 2631 (Wk) weighted, by two methods.
//!
//! (a) Frequency integral: S_y(f) = Σ_jk H_j(f) S_jk(f) H_k(f)*, with S_jk = G(f)·ρ_jk(n)·
//! P_j P_k*, P_j the delay of contact j (exact e^{−iωτ_j}, or its Padé approximant) and ρ_jk
//! the correlation of the tracks under j and k (1 on one track). σ² = ∫ S_y df by Simpson's
//! rule in ln f on a log grid.
//!
//! (b) Lyapunov: the vehicle augmented with the road's shaping filter (w = 2 makes the road
//! velocity white; a first-order high-pass at n_min, ż = −2π n_min v z + w, bounds the
//! displacement), Padé delays and the analog Wk filter; the steady state covariance P solves
//! A P + P Aᵀ + B q Bᵀ = 0 and σ² = C P Cᵀ. This is exact for the rational road (spectrum
//! [`RoadSpectrum::FirstOrder`]) and the Padé delay.

use super::frf::FrfEvaluator;
use super::lyapunov::lyapunov;
use super::pade::{pade_coefficients, pade_delay};
use super::ss::Siso;
use super::weighting::weighting_filter;
use super::C64;
use crate::assembly::{LinearSystem, OutputKind, OutputMap};
use crate::error::{AnalysisError, Result};
use crate::model::{Model, Track};
use crate::road::contact_delays;
use crate::road::iso8608::{Iso8608, N0};
use nalgebra::{DMatrix, RowDVector};
use std::f64::consts::PI;
use std::sync::Arc;
use wbv_iso2631::Weighting;

/// How the left and right tracks relate.
#[derive(Debug, Clone, Copy)]
pub enum TrackCorrelation {
    /// One profile under both tracks (no roll input).
    Identical,
    /// Two independent profiles of the same PSD.
    Independent,
    /// A real coherence γ(n) ∈ [0, 1] between the tracks as a function of spatial frequency n
    /// (cycles/m): the normalised cross-spectrum (1 identical, 0 independent). Frequency
    /// integral only (not rational, so no Lyapunov form).
    Coherence(fn(f64) -> f64),
}

/// The road displacement spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadSpectrum {
    /// ISO 8608 as defined: Gd(n0)(n/n0)^−w on [n_min, n_max], zero outside.
    IsoBand,
    /// The rational spectrum realised by the shaping filter (w = 2 only):
    /// Gd(n) = Gd(n0)·n0²/(n² + n_min²), all n. Equal to ISO 8608 for n ≫ n_min.
    FirstOrder,
}

/// How a contact's delay behind the front one is represented.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DelayModel {
    /// e^{−iωτ}, exact (frequency integral only).
    Exact,
    /// [N/N] Padé approximant of the given order.
    Pade(usize),
}

/// A random road driven over at constant speed.
#[derive(Debug, Clone, Copy)]
pub struct RandomRoad {
    /// The ISO 8608 profile (class level, waviness, band).
    pub profile: Iso8608,
    /// Forward speed, m/s.
    pub speed_mps: f64,
    /// Relation of the left and right tracks.
    pub tracks: TrackCorrelation,
    /// Spectrum shape.
    pub spectrum: RoadSpectrum,
}

impl RandomRoad {
    /// One-sided temporal displacement PSD of one track at `f_hz`, m²/Hz.
    pub fn temporal_psd(&self, f_hz: f64) -> f64 {
        let v = self.speed_mps;
        match self.spectrum {
            RoadSpectrum::IsoBand => self.profile.temporal_psd(f_hz, v),
            RoadSpectrum::FirstOrder => {
                let n = f_hz / v;
                self.profile.gd_n0_m3 * N0 * N0 / (n * n + self.profile.n_min * self.profile.n_min) / v
            }
        }
    }

    /// One-sided PSD of the road velocity for w = 2, (m/s)²/Hz: (2π n0)²·v·Gd(n0), white.
    pub fn velocity_psd(&self) -> f64 {
        (2.0 * PI * N0).powi(2) * self.speed_mps * self.profile.gd_n0_m3
    }

    /// Coherence between the tracks at `f_hz`.
    fn gamma(&self, f_hz: f64) -> f64 {
        match self.tracks {
            TrackCorrelation::Identical => 1.0,
            TrackCorrelation::Independent => 0.0,
            TrackCorrelation::Coherence(g) => g(f_hz / self.speed_mps),
        }
    }

    fn check(&self) -> Result<()> {
        self.profile.check()?;
        if !(self.speed_mps.is_finite() && self.speed_mps > 0.0) {
            return Err(AnalysisError::OutOfRange { what: "speed", rule: "be positive and finite".into(), got: format!("{} m/s", self.speed_mps) }.into());
        }
        Ok(())
    }
}

/// Where each contact is: its delay behind the front one (s) and its track.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadGeometry {
    /// Delay of each contact, s.
    pub delays_s: Vec<f64>,
    /// Whether each contact runs on the right track.
    pub right: Vec<bool>,
}

impl RoadGeometry {
    /// From the model's contacts at `speed_mps`.
    pub fn new(model: &Model, speed_mps: f64) -> Result<RoadGeometry> {
        Ok(RoadGeometry { delays_s: contact_delays(model, speed_mps)?, right: model.contacts.iter().map(|c| c.track == Track::Right).collect() })
    }
}

/// A log grid for the frequency integral, Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyGrid {
    /// Lowest frequency, Hz.
    pub f_min_hz: f64,
    /// Highest frequency, Hz.
    pub f_max_hz: f64,
    /// Points per decade (the total is made odd for Simpson's rule).
    pub points_per_decade: usize,
}

impl FrequencyGrid {
    /// wbv's default: the ISO band [n_min·v, n_max·v] for [`RoadSpectrum::IsoBand`]; for
    /// [`RoadSpectrum::FirstOrder`] from 1e-3 of the road corner n_min·v to 100 times the
    /// highest mode, with analytic tails. 400 points per decade resolve a mode of damping ratio
    /// ζ with about 350ζ points across its half-power band (a 5 % mode gets ~17): the test
    /// suite checks the r.m.s. is converged to 1e-6 at this density.
    pub fn default_for(road: &RandomRoad, sys: &LinearSystem) -> FrequencyGrid {
        let v = road.speed_mps;
        match road.spectrum {
            RoadSpectrum::IsoBand => FrequencyGrid { f_min_hz: road.profile.n_min * v, f_max_hz: road.profile.n_max * v, points_per_decade: 400 },
            RoadSpectrum::FirstOrder => {
                FrequencyGrid { f_min_hz: 1e-3 * road.profile.n_min * v, f_max_hz: 100.0 * crate::sim::highest_mode_hz(sys).max(1.0), points_per_decade: 400 }
            }
        }
    }

    /// The grid points (odd count ≥ 3), Hz.
    pub fn points(&self) -> Result<Vec<f64>> {
        let decades = (self.f_max_hz / self.f_min_hz).log10();
        let mut n = ((decades * self.points_per_decade as f64).ceil() as usize).max(2) + 1;
        if n.is_multiple_of(2) {
            n += 1;
        }
        super::frf::log_grid(self.f_min_hz, self.f_max_hz, n)
    }
}

/// r.m.s. values of a random response.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomResponse {
    /// Output names.
    pub names: Vec<String>,
    /// What each output measures.
    pub kinds: Vec<OutputKind>,
    /// SI unit of each output.
    pub units: Vec<&'static str>,
    /// r.m.s. of each output (its unit); infinite when the road velocity, white for w = 2,
    /// reaches the output directly (a damped tyre's acceleration or force).
    pub rms: Vec<f64>,
    /// Weighted r.m.s. of each requested acceleration ([`WeightedRow`], the seat's axes), in
    /// the order asked, m/s².
    pub weighted_rms: Vec<f64>,
    /// Which method produced it, for people.
    pub method: String,
}

/// An output row whose frequency-weighted r.m.s. is wanted (the seat's x and y with Wd, z with
/// Wk).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WeightedRow {
    /// Row of the output map (an acceleration, m/s²).
    pub row: usize,
    /// Its ISO 2631-1 frequency weighting.
    pub weighting: Weighting,
}

impl WeightedRow {
    /// Row `row` weighted by Wk (the seat's vertical axis).
    pub fn wk(row: usize) -> WeightedRow {
        WeightedRow { row, weighting: Weighting::Wk }
    }
}

/// Everything of a frequency integral that does not depend on the vehicle: the grid and its
/// quadrature weights, the road PSD, |Wk|², the track coherence and each contact's delay factor
/// at every grid point. Built once and shared by the evaluators of many candidate vehicles
/// on the same road and contact geometry (an optimiser's population).
#[derive(Debug, Clone)]
pub struct SpectralPlan {
    geometry: RoadGeometry,
    grid: FrequencyGrid,
    /// Grid frequencies, Hz, and angular frequencies, rad/s.
    freqs: Vec<f64>,
    omegas: Vec<f64>,
    /// Simpson weights in ln f times f, so Σ w_k S_k ≈ ∫ S df.
    weights: Vec<f64>,
    /// G(f_k), m²/Hz, |W(f_k)|² of each weighting asked for so far, and the coherence γ(f_k)
    /// of the tracks.
    road_psd: Vec<f64>,
    w2: Vec<(Weighting, Arc<Vec<f64>>)>,
    gamma: Vec<f64>,
    /// Delay factor of contact j at f_k, at k·contacts + j (exact or Padé).
    phasors: Vec<C64>,
    tails: bool,
}

impl SpectralPlan {
    /// The plan of `road` under contacts at `geometry`, delays by `delay`, on `grid`.
    pub fn new(road: RandomRoad, geometry: RoadGeometry, delay: DelayModel, grid: FrequencyGrid) -> Result<SpectralPlan> {
        road.check()?;
        let freqs = grid.points()?;
        let nf = freqs.len();
        let hl = (freqs[nf - 1] / freqs[0]).ln() / (nf - 1) as f64;
        let weights = (0..nf)
            .map(|k| {
                freqs[k] * hl / 3.0
                    * if k == 0 || k == nf - 1 {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
            })
            .collect();
        let pade = match delay {
            DelayModel::Exact => Vec::new(),
            DelayModel::Pade(n) => pade_coefficients(n),
        };
        let omegas: Vec<f64> = freqs.iter().map(|&f| 2.0 * PI * f).collect();
        let phasors = omegas.iter().flat_map(|&w| geometry.delays_s.iter().map(move |&t| (w, t))).map(|(w, t)| phasor(delay, &pade, w, t)).collect();
        Ok(SpectralPlan {
            road_psd: freqs.iter().map(|&f| road.temporal_psd(f)).collect(),
            // The seat's weightings, shared by every evaluator on this plan; others on demand.
            w2: [Weighting::Wk, Weighting::Wd].iter().map(|&w| (w, Arc::new(squared_response(w, &freqs)))).collect(),
            gamma: freqs.iter().map(|&f| road.gamma(f)).collect(),
            tails: road.spectrum == RoadSpectrum::FirstOrder,
            geometry,
            grid,
            freqs,
            omegas,
            weights,
            phasors,
        })
    }

    /// |W(f_k)|² on the grid, computed once per weighting and shared.
    fn weighting_squared(&self, w: Weighting) -> Arc<Vec<f64>> {
        match self.w2.iter().find(|(x, _)| *x == w) {
            Some((_, v)) => v.clone(),
            None => Arc::new(squared_response(w, &self.freqs)),
        }
    }

    /// Whether this plan is the one for contacts at `geometry` on `grid` (the road given).
    pub fn fits(&self, geometry: &RoadGeometry, grid: &FrequencyGrid) -> bool {
        self.geometry == *geometry && self.grid == *grid
    }

    /// The grid, Hz.
    pub fn frequencies(&self) -> &[f64] {
        &self.freqs
    }
}

/// Delay factor of a contact τ (s) behind the front one at ω (rad/s): exact or Padé, with
/// `pade` the coefficients of the Padé order.
fn phasor(delay: DelayModel, pade: &[f64], omega: f64, tau: f64) -> C64 {
    match delay {
        DelayModel::Exact => C64::from_polar(1.0, -omega * tau),
        DelayModel::Pade(_) => {
            let s = C64::new(0.0, omega * tau);
            let (mut num, mut den, mut p) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0), C64::new(1.0, 0.0));
            for (k, &c) in pade.iter().enumerate() {
                num += p * if k % 2 == 0 { c } else { -c };
                den += p * c;
                p *= s;
            }
            num / den
        }
    }
}

/// Grid points whose frequency responses are evaluated together: a multiple of the FRF's
/// SIMD lanes, and a buffer small enough to stay in cache.
const CHUNK: usize = 16 * super::frf::LANES;

/// Preallocated evaluator of output PSDs and the frequency integral (method a).
#[derive(Debug, Clone)]
pub struct SpectralEvaluator {
    frf: FrfEvaluator,
    plan: Arc<SpectralPlan>,
    /// Index (among the selected rows) of each weighted acceleration, with |W|² on the grid.
    weighted: Vec<(usize, Arc<Vec<f64>>)>,
    /// H at up to [`CHUNK`] grid points (point·rows·contacts + row·contacts + contact).
    h: Vec<C64>,
    psd: Vec<f64>,
    /// Incoherent sum G Σ_j |H_j|² per row at the last evaluation: the PSD averaged over the
    /// wheelbase interference ripple, smooth enough to fit the high-frequency tail's slope.
    env: Vec<f64>,
    /// The envelope at the last-but-one grid point.
    prev: Vec<f64>,
}

impl SpectralEvaluator {
    /// Prepares the PSDs of `rows` of `map` (and the weighted PSDs of `weighted`, whose rows
    /// must be among `rows`) over `road` on `grid`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        sys: &LinearSystem,
        map: &OutputMap,
        rows: &[usize],
        weighted: &[WeightedRow],
        road: RandomRoad,
        geometry: RoadGeometry,
        delay: DelayModel,
        grid: FrequencyGrid,
    ) -> Result<SpectralEvaluator> {
        Self::with_plan(sys, map, rows, weighted, Arc::new(SpectralPlan::new(road, geometry, delay, grid)?))
    }

    /// As [`SpectralEvaluator::new`] on a prepared (shared) plan.
    pub fn with_plan(sys: &LinearSystem, map: &OutputMap, rows: &[usize], weighted: &[WeightedRow], plan: Arc<SpectralPlan>) -> Result<SpectralEvaluator> {
        let nc = sys.contacts.len();
        if plan.geometry.delays_s.len() != nc {
            return Err(AnalysisError::GeometryContacts { road: plan.geometry.delays_s.len(), model: nc }.into());
        }
        let weighted = weighted
            .iter()
            .map(|w| {
                let i = rows.iter().position(|&x| x == w.row).ok_or(AnalysisError::WeightedNotSelected)?;
                Ok((i, plan.weighting_squared(w.weighting)))
            })
            .collect::<Result<Vec<_>>>()?;
        let nr = rows.len();
        Ok(SpectralEvaluator {
            frf: FrfEvaluator::new(sys, map, rows),
            h: vec![C64::new(0.0, 0.0); CHUNK.min(plan.freqs.len()) * nr * nc],
            plan,
            weighted,
            psd: vec![0.0; nr],
            prev: vec![0.0; nr],
            env: vec![0.0; nr],
        })
    }

    /// The grid, Hz.
    pub fn frequencies(&self) -> &[f64] {
        &self.plan.freqs
    }

    /// Variances of the selected outputs (into `var`, (unit)²) and of the first weighted output
    /// (returned, (m/s²)²). No allocation.
    pub fn variances(&mut self, var: &mut [f64]) -> Result<Option<f64>> {
        let mut w = [0.0; 3];
        let n = self.weighted.len().min(3);
        self.variances_weighted(var, &mut w[..n])?;
        Ok((n > 0).then_some(w[0]))
    }

    /// Variances of the selected outputs (into `var`, (unit)²) and of the weighted outputs
    /// (into `wvar`, (m/s²)², in the order asked; as many as fit). No allocation.
    pub fn variances_weighted(&mut self, var: &mut [f64], wvar: &mut [f64]) -> Result<()> {
        let nr = self.frf.outputs();
        let nc = self.frf.contacts();
        let m = nr * nc;
        var[..nr].fill(0.0);
        wvar.fill(0.0);
        let plan = &*self.plan;
        let (psd, env, prev) = (&mut self.psd[..nr], &mut self.env[..nr], &mut self.prev[..nr]);
        let nf = plan.freqs.len();
        for start in (0..nf).step_by(CHUNK) {
            let end = (start + CHUNK).min(nf);
            self.frf.eval_many(&plan.omegas[start..end], &mut self.h)?;
            for k in start..end {
                let f = plan.freqs[k];
                let h = &self.h[(k - start) * m..(k - start + 1) * m];
                psd_from_frf(h, &plan.phasors[k * nc..(k + 1) * nc], &plan.geometry.right, plan.gamma[k], plan.road_psd[k], psd, env);
                for r in 0..nr {
                    var[r] += plan.weights[k] * psd[r];
                }
                for ((i, w2), wv) in self.weighted.iter().zip(wvar.iter_mut()) {
                    *wv += plan.weights[k] * psd[*i] * w2[k];
                }
                if plan.tails && k == 0 {
                    // Below the grid the PSDs are flat (road PSD flat below n_min·v): ∫₀^f0 S df = S f0.
                    for r in 0..nr {
                        var[r] += psd[r] * f;
                    }
                }
                if plan.tails && k == nf - 2 {
                    prev.copy_from_slice(env);
                }
                if plan.tails && k == nf - 1 {
                    // Above the grid: a power law S ∝ f^−p, its slope fitted to the last two points
                    // of the envelope (the PSD itself ripples with the wheelbase delay), ∫_f^∞ S df
                    // = S f/(p − 1) with S the last PSD (not the envelope, which misses the
                    // cancellation of identical inputs); p ≤ 1 means the integral diverges.
                    let ratio = f / plan.freqs[nf - 2];
                    for r in 0..nr {
                        let e = env[r];
                        if e > 0.0 && prev[r] > 0.0 {
                            let p = (prev[r] / e).ln() / ratio.ln();
                            // Rounding makes the last PSDs of a fast-decaying output noisy: a
                            // negligible end value is a converged integral whatever its slope.
                            var[r] += if p > 1.05 {
                                psd[r] * f / (p - 1.0)
                            } else if e * f <= 1e-12 * var[r] {
                                0.0
                            } else {
                                f64::INFINITY
                            };
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// |W(f)|² of the analog weighting at each of `freqs`, Hz.
fn squared_response(w: Weighting, freqs: &[f64]) -> Vec<f64> {
    freqs.iter().map(|&f| w.analog_response(f).0.powi(2)).collect()
}

/// PSDs of the outputs (into `out`) and their incoherent envelopes G Σ_j |H_j|² (into `env`)
/// from H (rows×contacts), the contacts' delay factors `ph` and tracks `right`, the coherence
/// `gamma` of the tracks and the road PSD `g`.
fn psd_from_frf(h: &[C64], ph: &[C64], right: &[bool], gamma: f64, g: f64, out: &mut [f64], env: &mut [f64]) {
    let nc = ph.len();
    for (r, (o, e)) in out.iter_mut().zip(env.iter_mut()).enumerate() {
        let (mut left, mut rt) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let mut inc = 0.0;
        for j in 0..nc {
            let a = h[r * nc + j] * ph[j];
            inc += a.norm_sqr();
            if right[j] {
                rt += a;
            } else {
                left += a;
            }
        }
        *o = g * (left.norm_sqr() + rt.norm_sqr() + 2.0 * gamma * (left * rt.conj()).re);
        *e = g * inc;
    }
}

/// Random response by the frequency integral (method a), with the weighted r.m.s. of the rows
/// `weighted` (accelerations, the seat's axes).
#[allow(clippy::too_many_arguments)]
pub fn random_response_integral(
    sys: &LinearSystem,
    map: &OutputMap,
    rows: &[usize],
    weighted: &[WeightedRow],
    road: RandomRoad,
    geometry: RoadGeometry,
    delay: DelayModel,
    grid: FrequencyGrid,
) -> Result<RandomResponse> {
    let mut ev = SpectralEvaluator::new(sys, map, rows, weighted, road, geometry, delay, grid)?;
    let mut var = vec![0.0; rows.len()];
    let mut wv = vec![0.0; weighted.len()];
    ev.variances_weighted(&mut var, &mut wv)?;
    Ok(RandomResponse {
        names: rows.iter().map(|&r| map.names[r].clone()).collect(),
        kinds: rows.iter().map(|&r| map.kinds[r]).collect(),
        units: rows.iter().map(|&r| map.units[r]).collect(),
        rms: var.iter().map(|v| v.sqrt()).collect(),
        weighted_rms: wv.iter().map(|v| v.sqrt()).collect(),
        method: format!(
            "frequency integral: Simpson's rule in ln f, {} points from {} to {} Hz ({} per decade){}; delays {}",
            ev.frequencies().len(),
            crate::numbers::sig(grid.f_min_hz, 3),
            crate::numbers::sig(grid.f_max_hz, 3),
            grid.points_per_decade,
            if road.spectrum == RoadSpectrum::FirstOrder { ", analytic tails" } else { "" },
            match delay {
                DelayModel::Exact => "exact e^(−iωτ)".to_string(),
                DelayModel::Pade(n) => format!("Padé [{n}/{n}]"),
            }
        ),
    })
}

/// The vehicle augmented with road shaping, Padé delays and the Wk filter (method b).
#[derive(Debug, Clone)]
pub struct AugmentedSystem {
    /// State matrix of [road states; vehicle x; Wk states].
    pub a: DMatrix<f64>,
    /// Noise input matrix (one column per independent track).
    pub b: DMatrix<f64>,
    /// Two-sided intensity q of each white noise, (m/s)²/Hz·½: E[w(t)w(t+τ)] = q δ(τ).
    pub q: f64,
    /// Output rows on the augmented state.
    pub c: DMatrix<f64>,
    /// Whether each output has white-noise feed-through (infinite variance).
    pub white: Vec<bool>,
    /// The weighted output rows, in the order asked.
    pub cw: Vec<RowDVector<f64>>,
}

/// Builds the augmented system for `rows` of `map` (and the weighted rows, each with its own
/// analog weighting filter's states).
pub fn augment(
    sys: &LinearSystem,
    map: &OutputMap,
    rows: &[usize],
    weighted: &[WeightedRow],
    road: &RandomRoad,
    geometry: &RoadGeometry,
    pade_order: usize,
) -> Result<AugmentedSystem> {
    road.check()?;
    if (road.profile.waviness - 2.0).abs() > 1e-12 {
        return Err(AnalysisError::LyapunovWaviness { waviness: road.profile.waviness }.into());
    }
    if road.spectrum != RoadSpectrum::FirstOrder {
        return Err(AnalysisError::LyapunovSpectrum.into());
    }
    let nc = sys.contacts.len();
    let any_right = geometry.right.iter().any(|&r| r);
    let tracks = match road.tracks {
        TrackCorrelation::Identical => 1,
        TrackCorrelation::Independent => {
            if any_right {
                2
            } else {
                1
            }
        }
        TrackCorrelation::Coherence(_) => return Err(AnalysisError::CoherenceNotRational.into()),
    };
    let track_of = |j: usize| if tracks == 2 && geometry.right[j] { 1 } else { 0 };
    let alpha = 2.0 * PI * road.profile.n_min * road.speed_mps;
    let delays: Vec<Siso> = geometry.delays_s.iter().map(|&t| pade_delay(pade_order, t)).collect();
    let nr = tracks + delays.iter().map(|d| d.order()).sum::<usize>();
    // Road: ż_t = −α z_t + w_t; ξ̇_j = A_j ξ_j + B_j z_t; u_j = C_j ξ_j + D_j z_t.
    let mut ar = DMatrix::zeros(nr, nr);
    let mut br = DMatrix::zeros(nr, tracks);
    let mut cr = DMatrix::zeros(nc, nr);
    for t in 0..tracks {
        ar[(t, t)] = -alpha;
        br[(t, t)] = 1.0;
    }
    let mut off = tracks;
    for (j, d) in delays.iter().enumerate() {
        let (o, t) = (d.order(), track_of(j));
        ar.view_mut((off, off), (o, o)).copy_from(&d.a);
        for i in 0..o {
            ar[(off + i, t)] = d.b[i];
            cr[(j, off + i)] = d.c[i];
        }
        cr[(j, t)] = d.d;
        off += o;
    }
    let ss = sys.state_space();
    let nx = ss.a.nrows();
    // Outputs y = C x + D u + E u̇ with u = C_r r, u̇ = C_r (A_r r + B_r w).
    let crar = &cr * &ar;
    let crbr = &cr * &br;
    let row_parts = |r: usize| {
        let cy_r = map.d.row(r) * &cr + map.e.row(r) * &crar;
        let dy = map.e.row(r) * &crbr;
        (cy_r, map.c.row(r).into_owned(), dy)
    };
    let filters: Vec<Siso> = weighted.iter().map(|w| weighting_filter(w.weighting)).collect();
    let nw: usize = filters.iter().map(Siso::order).sum();
    let ntot = nr + nx + nw;
    let mut a = DMatrix::zeros(ntot, ntot);
    let mut b = DMatrix::zeros(ntot, tracks);
    a.view_mut((0, 0), (nr, nr)).copy_from(&ar);
    a.view_mut((nr, 0), (nx, nr)).copy_from(&(&ss.b * &cr));
    a.view_mut((nr, nr), (nx, nx)).copy_from(&ss.a);
    b.view_mut((0, 0), (nr, tracks)).copy_from(&br);
    let mut cw = Vec::new();
    let mut o = nr + nx;
    for (w, wf) in weighted.iter().zip(&filters) {
        let nw = wf.order();
        let (cy_r, cy_x, dy) = row_parts(w.row);
        a.view_mut((o, o), (nw, nw)).copy_from(&wf.a);
        a.view_mut((o, 0), (nw, nr)).copy_from(&(&wf.b * &cy_r));
        a.view_mut((o, nr), (nw, nx)).copy_from(&(&wf.b * &cy_x));
        b.view_mut((o, 0), (nw, tracks)).copy_from(&(&wf.b * &dy));
        let mut row = RowDVector::zeros(ntot);
        row.columns_mut(0, nr).copy_from(&(&cy_r * wf.d));
        row.columns_mut(nr, nx).copy_from(&(&cy_x * wf.d));
        row.columns_mut(o, nw).copy_from(&wf.c);
        if wf.d != 0.0 && dy.iter().any(|&x| x != 0.0) {
            return Err(AnalysisError::WhiteFeedThrough.into());
        }
        cw.push(row);
        o += nw;
    }
    let mut c = DMatrix::zeros(rows.len(), ntot);
    let mut white = Vec::with_capacity(rows.len());
    for (i, &r) in rows.iter().enumerate() {
        let (cy_r, cy_x, dy) = row_parts(r);
        c.view_mut((i, 0), (1, nr)).copy_from(&cy_r);
        c.view_mut((i, nr), (1, nx)).copy_from(&cy_x);
        white.push(dy.iter().any(|&x| x != 0.0));
    }
    Ok(AugmentedSystem { a, b, q: road.velocity_psd() / 2.0, c, white, cw })
}

/// Random response by the Lyapunov equation (method b), delays as Padé [N/N] of `pade_order`.
pub fn random_response_lyapunov(
    sys: &LinearSystem,
    map: &OutputMap,
    rows: &[usize],
    weighted: &[WeightedRow],
    road: RandomRoad,
    geometry: &RoadGeometry,
    pade_order: usize,
) -> Result<RandomResponse> {
    let aug = augment(sys, map, rows, weighted, &road, geometry, pade_order)?;
    let q = &aug.b * aug.b.transpose() * aug.q;
    let p = lyapunov(&aug.a, &q)?;
    let rms = (0..rows.len())
        .map(|i| {
            if aug.white[i] {
                f64::INFINITY
            } else {
                let c = aug.c.row(i);
                (c * &p * c.transpose())[(0, 0)].max(0.0).sqrt()
            }
        })
        .collect();
    let weighted_rms = aug.cw.iter().map(|c| (c * &p * c.transpose())[(0, 0)].max(0.0).sqrt()).collect();
    Ok(RandomResponse {
        names: rows.iter().map(|&r| map.names[r].clone()).collect(),
        kinds: rows.iter().map(|&r| map.kinds[r]).collect(),
        units: rows.iter().map(|&r| map.units[r]).collect(),
        rms,
        weighted_rms,
        method: format!(
            "Lyapunov equation (Bartels–Stewart) on the model augmented with a first-order road shaping filter \
             (high-pass at n_min = {} cycles/m), Padé [{pade_order}/{pade_order}] wheelbase delays and the analog weighting filters ({}) ({} states)",
            road.profile.n_min,
            if weighted.is_empty() { "none".to_string() } else { weighted.iter().map(|w| w.weighting.to_string()).collect::<Vec<_>>().join(", ") },
            aug.a.nrows()
        ),
    })
}
