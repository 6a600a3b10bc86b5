//! ISO 8608 random profiles, generated in streaming fashion by harmonic superposition.
//!
//! Method (wbv's choice): the band [n_min, n_max] is cut into N bins of equal width in ln n.
//! Bin k carries one sinusoid at a frequency n_k drawn log-uniformly inside the bin (so the
//! profile never repeats), with amplitude A_k = √(2·∫_bin Gd(n) dn) (the bin's exact share of
//! the variance) and a uniform random phase. The profile of a track is
//!
//!   h(s) = Σ_k Re(a_k·e^{i2π n_k s}),
//!
//! a function of distance alone: any contact, at any time, evaluates the same road, so a rear
//! contact sees exactly what the front contact of its track saw. A block of samples costs one
//! sin_cos per component, then per component and chunk of four samples the products z·r⁰…z·r³
//! (independent of one another, the powers of the rotation r = e^{i2π n ds} each from its own
//! sin_cos) and one product z·r⁴ to the next chunk: memory is O(N) whatever the length of the
//! road.
//!
//! Tracks: the right track uses a_k^R = γ_k·a_k^L + √(1 − γ_k²)·A_k·e^{iψ_k} with ψ_k an
//! independent phase, so its expected PSD equals the left's and the expected coherence between
//! the tracks is γ(n_k): 1 (identical), 0 (independent) or exp(−ρ·n·B).
//!
//! Start: the road begins at the front contact's position at t = 0 (s = 0). Behind it, where
//! the rear contacts stand, it is flat, and it fades in over the first `fade` metres with a
//! raised cosine, so that a run from rest starts without a jolt (a model at rest on a road
//! already displaced would get a step at t = 0). `fade = 0` gives the stationary profile on
//! the whole line.
//!
//! Randomness: ChaCha20 seeded from the user's seed (rand_chacha, portable, never the OS), the
//! draws in a fixed order (frequency, left phase, right phase per bin) so that a seed gives the
//! same left track whatever the track relation.

use super::iso8608::Iso8608;
use super::profile::Profile;
use super::RoadError;
use crate::error::Result;
use crate::model::Track;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use std::f64::consts::PI;

/// Default number of sinusoids: about 40 per third octave over ISO 8608's band.
pub const DEFAULT_COMPONENTS: usize = 1024;

/// Default fade-in length at the start of the road, m.
pub const DEFAULT_FADE_M: f64 = 5.0;

/// How the left and right tracks of a random road relate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackRelation {
    /// One profile under both tracks (no roll input).
    Identical,
    /// Two independent profiles of the same PSD.
    Independent,
    /// Isotropic-road approximation γ(n) = exp(−ρ·n·B): ρ (dimensionless) and the lateral
    /// distance between the tracks B (m) are both required.
    Exponential {
        /// Decay constant ρ, dimensionless.
        rho: f64,
        /// Distance between the tracks B, m.
        width_m: f64,
    },
}

impl TrackRelation {
    /// Coherence of the tracks at spatial frequency `n` cycles/m.
    pub fn coherence(&self, n: f64) -> f64 {
        match *self {
            TrackRelation::Identical => 1.0,
            TrackRelation::Independent => 0.0,
            TrackRelation::Exponential { rho, width_m } => (-rho * n * width_m).exp(),
        }
    }

    /// Checks the parameters, naming the one at fault.
    pub fn check(&self) -> std::result::Result<(), RoadError> {
        if let TrackRelation::Exponential { rho, width_m } = *self {
            if !(rho.is_finite() && rho >= 0.0) {
                return Err(RoadError::range("tracks=exponential: rho", "be finite and not negative", rho));
            }
            if !(width_m.is_finite() && width_m > 0.0) {
                return Err(RoadError::range("tracks=exponential: width", "be positive and finite", format!("{width_m} m")));
            }
        }
        Ok(())
    }
}

impl std::fmt::Display for TrackRelation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackRelation::Identical => f.write_str("identical"),
            TrackRelation::Independent => f.write_str("independent"),
            TrackRelation::Exponential { rho, width_m } => write!(f, "exponential:rho={rho},width={width_m}"),
        }
    }
}

/// A random ISO 8608 profile (see the module documentation for the method).
#[derive(Debug, Clone)]
pub struct RandomProfile {
    psd: Iso8608,
    seed: u64,
    relation: TrackRelation,
    /// Spatial frequency of each component, cycles/m (padded to a multiple of 4 with zero
    /// amplitudes, so the kernel runs on groups of four).
    n: Vec<f64>,
    /// Complex amplitude of each component per track (re, im), m.
    left: Vec<(f64, f64)>,
    right: Vec<(f64, f64)>,
    /// −2π n per component, rad/m: the slope of a component is its height's phase rate.
    w: Vec<f64>,
    /// The powers of each component's rotation e^{i2π n ds} for the ds they were made for.
    rotation: (f64, Vec<Powers>),
    /// Each component's complex value at the next sample of the block being filled.
    zr: Vec<f64>,
    zi: Vec<f64>,
    /// Fade-in length from s = 0, m (flat before s = 0).
    fade_m: Option<f64>,
}

/// Uniform on [0, 1) from 53 bits: the same number on every machine.
fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

impl RandomProfile {
    /// Draws the components of a profile with PSD `psd` from `seed`.
    pub fn new(psd: Iso8608, seed: u64, relation: TrackRelation, components: usize) -> Result<RandomProfile> {
        psd.check()?;
        relation.check()?;
        if components == 0 || components > 1_000_000 {
            return Err(RoadError::range("iso8608: components", "be between 1 and 1000000", components).into());
        }
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let ratio = (psd.n_max / psd.n_min).ln() / components as f64;
        let padded = components.div_ceil(4) * 4;
        let (mut n, mut left, mut right) = (vec![0.0; padded], vec![(0.0, 0.0); padded], vec![(0.0, 0.0); padded]);
        for k in 0..components {
            let (lo, hi) = (psd.n_min * (ratio * k as f64).exp(), psd.n_min * (ratio * (k + 1) as f64).exp());
            let (u_n, u_l, u_r) = (uniform(&mut rng), uniform(&mut rng), uniform(&mut rng));
            let nk = lo * (ratio * u_n).exp();
            let amp = (2.0 * band_variance(&psd, lo, hi)).sqrt();
            let (sl, cl) = (2.0 * PI * u_l).sin_cos();
            let (sr, cr) = (2.0 * PI * u_r).sin_cos();
            let g = relation.coherence(nk).clamp(0.0, 1.0);
            let h = (1.0 - g * g).sqrt();
            n[k] = nk;
            left[k] = (amp * cl, amp * sl);
            right[k] = (amp * (g * cl + h * cr), amp * (g * sl + h * sr));
        }
        let w = n.iter().map(|&n| -2.0 * PI * n).collect();
        Ok(RandomProfile { psd, seed, relation, n, left, right, w, rotation: (f64::NAN, Vec::new()), zr: vec![0.0; padded], zi: vec![0.0; padded], fade_m: None })
    }

    /// Makes the road flat before s = 0 and fade in over `fade_m` metres from there (0: full
    /// height from s = 0 on, a step there). Without it the profile is stationary everywhere.
    pub fn with_start(mut self, fade_m: f64) -> Result<RandomProfile> {
        if !(fade_m.is_finite() && fade_m >= 0.0) {
            return Err(RoadError::range("iso8608: fade", "be finite and not negative", format!("{fade_m} m")).into());
        }
        self.fade_m = Some(fade_m);
        Ok(self)
    }

    /// The PSD it realises.
    pub fn psd(&self) -> &Iso8608 {
        &self.psd
    }

    /// Number of sinusoids.
    pub fn components(&self) -> usize {
        self.n.iter().filter(|&&n| n > 0.0).count()
    }

    /// Variance of one track by design, m²: Σ A_k²/2, equal to ∫ Gd dn over the band.
    pub fn design_variance(&self) -> f64 {
        self.left.iter().map(|(re, im)| (re * re + im * im) / 2.0).sum()
    }
}

/// ∫_lo^hi Gd(n) dn for Gd = Gd(n0)(n/n0)^−w, m², in closed form.
fn band_variance(psd: &Iso8608, lo: f64, hi: f64) -> f64 {
    let w = psd.waviness;
    let g = psd.gd_n0_m3 * super::iso8608::N0.powf(w);
    if (w - 1.0).abs() < 1e-12 {
        g * (hi / lo).ln()
    } else {
        g * (hi.powf(1.0 - w) - lo.powf(1.0 - w)) / (1.0 - w)
    }
}

/// The rotation of one component over 0–3 samples (r⁰…r³, re and im) and over four (`step`):
/// a chunk of four samples is z·rʲ, independent of one another, and the chain from chunk to
/// chunk is one product in four samples.
#[derive(Debug, Clone, Copy)]
struct Powers {
    re: [f64; 4],
    im: [f64; 4],
    step: (f64, f64),
}

crate::cpu::multiversion! {
    /// Adds Σ_k Re z_k·rʲ (height, m) and Σ_k w_k·Im z_k·rʲ (slope) to every sample of `h` and
    /// `slope`, four samples at a time, advancing each z_k by four samples per chunk. Four
    /// components in flight, each with its own sums, so no sum waits on the one before; the
    /// components come in multiples of four (padded with silent ones).
    fn superpose(zr: &mut [f64], zi: &mut [f64], powers: &[Powers], w: &[f64], h: &mut [f64], slope: &mut [f64]) -> () {
        for (hc, sc) in h.chunks_mut(4).zip(slope.chunks_mut(4)) {
            let mut ah = [[0.0; 4]; 4];
            let mut asl = [[0.0; 4]; 4];
            for (((zr, zi), p), w) in zr.chunks_exact_mut(4).zip(zi.chunks_exact_mut(4)).zip(powers.chunks_exact(4)).zip(w.chunks_exact(4)) {
                for l in 0..4 {
                    let (a, b) = (zr[l], zi[l]);
                    for j in 0..4 {
                        ah[l][j] += a * p[l].re[j] - b * p[l].im[j];
                        asl[l][j] += w[l] * (a * p[l].im[j] + b * p[l].re[j]);
                    }
                    let (qr, qi) = p[l].step;
                    zr[l] = a * qr - b * qi;
                    zi[l] = a * qi + b * qr;
                }
            }
            for (j, (hj, sj)) in hc.iter_mut().zip(sc.iter_mut()).enumerate() {
                *hj += (ah[0][j] + ah[1][j]) + (ah[2][j] + ah[3][j]);
                *sj += (asl[0][j] + asl[1][j]) + (asl[2][j] + asl[3][j]);
            }
        }
    }
}

impl Profile for RandomProfile {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        if self.rotation.0 != ds {
            // Each power exactly from sin_cos, not by repeated products.
            let power = |n: f64, j: f64| {
                let (s, c) = (2.0 * PI * n * ds * j).sin_cos();
                (c, s)
            };
            self.rotation = (
                ds,
                self.n
                    .iter()
                    .map(|&n| {
                        let r: [(f64, f64); 5] = std::array::from_fn(|j| power(n, j as f64));
                        Powers { re: std::array::from_fn(|j| r[j].0), im: std::array::from_fn(|j| r[j].1), step: r[4] }
                    })
                    .collect(),
            );
        }
        h.fill(0.0);
        slope.fill(0.0);
        let end = s0 + h.len() as f64 * ds;
        if self.fade_m.is_some() && end <= 0.0 {
            return; // all before the start of the road
        }
        let amps = if track == Track::Right { &self.right } else { &self.left };
        for (k, &(ar, ai)) in amps.iter().enumerate() {
            // z_k(s0) = a_k·e^{i2π n_k s0}, exactly, at the start of every block.
            let (s, c) = (2.0 * PI * self.n[k] * s0).sin_cos();
            self.zr[k] = ar * c - ai * s;
            self.zi[k] = ar * s + ai * c;
        }
        superpose(crate::cpu::selected_path(), &mut self.zr, &mut self.zi, &self.rotation.1, &self.w, h, slope);
        if let Some(fade) = self.fade_m {
            if s0 < fade {
                for (i, (hi, si)) in h.iter_mut().zip(slope.iter_mut()).enumerate() {
                    let s = s0 + i as f64 * ds;
                    // w = (1 − cos πs/F)/2 on [0, F]: h → w·h, h' → w·h' + w'·h.
                    let (w, dw) = if s <= 0.0 {
                        (0.0, 0.0)
                    } else if s >= fade {
                        (1.0, 0.0)
                    } else {
                        let x = PI * s / fade;
                        ((1.0 - x.cos()) / 2.0, PI / (2.0 * fade) * x.sin())
                    };
                    *si = w * *si + dw * *hi;
                    *hi *= w;
                }
            }
        }
    }

    fn describe(&self) -> String {
        let class = super::iso8608::RoadClass::ALL
            .iter()
            .find(|c| (c.gd_n0() - self.psd.gd_n0_m3).abs() <= 1e-12 * c.gd_n0() && self.psd.waviness == 2.0)
            .map(|c| format!("class {c}, "))
            .unwrap_or_default();
        format!(
            "ISO 8608 random profile: {class}Gd(n0) = {:e} m³, w = {}, {}–{} cycles/m, r.m.s. {:.2} mm, seed {}, tracks {}, {} sinusoids{}",
            self.psd.gd_n0_m3,
            self.psd.waviness,
            self.psd.n_min,
            self.psd.n_max,
            self.psd.rms_height_m() * 1e3,
            self.seed,
            self.relation,
            self.components(),
            match self.fade_m {
                Some(f) if f > 0.0 => format!(", flat behind the front contact's start, fading in over {f} m"),
                Some(_) => ", flat behind the front contact's start".to_string(),
                None => String::new(),
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::iso8608::RoadClass;

    fn profile() -> RandomProfile {
        // 1021 components: not a multiple of four, so the padding is exercised.
        RandomProfile::new(Iso8608::class(RoadClass::E), 7, TrackRelation::Independent, 1021).unwrap()
    }

    /// Every sample against the sum written out, each component's phase by its own sin_cos at
    /// that distance: the chunked rotations drift from it by rounding only.
    #[test]
    fn the_superposition_is_the_sum_of_its_sinusoids() {
        let mut p = profile();
        let (s0, ds, len) = (12.345, 0.005, 1000);
        let (mut h, mut slope) = (vec![0.0; len], vec![0.0; len]);
        p.fill(Track::Right, s0, ds, &mut h, &mut slope);
        let rms = p.design_variance().sqrt();
        let (mut worst_h, mut worst_s, mut slope_scale) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..len {
            let s = s0 + i as f64 * ds;
            let (mut hh, mut ss) = (0.0, 0.0);
            for (k, &(ar, ai)) in p.right.iter().enumerate() {
                let (sn, cs) = (2.0 * PI * p.n[k] * s).sin_cos();
                hh += ar * cs - ai * sn;
                ss += -2.0 * PI * p.n[k] * (ar * sn + ai * cs);
            }
            worst_h = worst_h.max((h[i] - hh).abs());
            worst_s = worst_s.max((slope[i] - ss).abs());
            slope_scale = slope_scale.max(ss.abs());
        }
        assert!(worst_h < 1e-12 * rms, "height off by {worst_h:e} m (r.m.s. {rms:e} m)");
        assert!(worst_s < 1e-11 * slope_scale, "slope off by {worst_s:e} (largest {slope_scale:e})");
    }

    /// Every vector copy of the kernel gives the portable one's bits (plain arithmetic, no
    /// fused multiply-adds), and the portable one always runs.
    #[test]
    fn every_path_superposes_like_the_portable_one() {
        let mut p = profile();
        let (mut h, mut slope) = (vec![0.0; 301], vec![0.0; 301]);
        p.fill(Track::Left, 3.0, 0.01, &mut h, &mut slope);
        let start: Vec<(f64, f64)> = p
            .left
            .iter()
            .enumerate()
            .map(|(k, &(ar, ai))| {
                let (s, c) = (2.0 * PI * p.n[k] * 3.0).sin_cos();
                (ar * c - ai * s, ar * s + ai * c)
            })
            .collect();
        let run = |path| {
            let (mut zr, mut zi): (Vec<f64>, Vec<f64>) = start.iter().copied().unzip();
            let (mut h, mut slope) = (vec![0.0; 301], vec![0.0; 301]);
            superpose(path, &mut zr, &mut zi, &p.rotation.1, &p.w, &mut h, &mut slope);
            (h, slope)
        };
        let portable = run(crate::cpu::Path::Portable);
        assert_eq!(portable, (h, slope), "fill runs the kernel");
        for path in crate::cpu::paths_under_test("road superposition") {
            let got = run(path);
            assert!(got.0.iter().zip(&portable.0).all(|(a, b)| a.to_bits() == b.to_bits()), "{path:?}: heights");
            assert!(got.1.iter().zip(&portable.1).all(|(a, b)| a.to_bits() == b.to_bits()), "{path:?}: slopes");
        }
    }
}
