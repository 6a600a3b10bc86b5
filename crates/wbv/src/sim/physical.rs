//! Many outputs through the physical state, in two stages: first the state-space state
//! s = V·z (displacements and momenta, from the stepped modal coordinates z), then every output
//! from the few terms of s and the road it reads, y_r = Σ C[r, c]·s_c + D[r, j]·u_j + E[r, j]·u̇_j.
//!
//! The direct product reads every stepped coordinate for every output: the half car's 44
//! outputs are 44 × 20 = 880 multiply-adds a sample. Through the state it is 16 × 16 for s and
//! then 112 for the outputs, since C is sparse: a displacement or velocity is one state
//! coordinate, a link's deflection two, its force four, an acceleration the few links on its
//! body. [`PhysicalPlan::new`] is taken only where it saves work (many outputs); a test checks
//! it against the direct product.

use super::outputs::{History, OutputWeights};
use crate::cpu::Path;
use nalgebra::DMatrix;
use std::mem::MaybeUninit;

/// Samples whose outputs are summed together, in registers (four AVX-512 registers, eight
/// AVX2): each term's weight and series are then looked up once per 32 samples.
const CHUNK: usize = 32;

/// Eight lanes of each output's sum of squares and largest |y| over the samples
/// [`PhysicalPlan::apply`] wrote since [`BlockStats::reset`]: gathered while the outputs are
/// still in registers, so the run need not read them again.
#[derive(Debug, Clone)]
pub(crate) struct BlockStats {
    pub(crate) sum_sq: Vec<[f64; 8]>,
    pub(crate) peak: Vec<[f64; 8]>,
}

impl BlockStats {
    /// Zeroed lanes for `outputs` outputs.
    pub(crate) fn new(outputs: usize) -> BlockStats {
        BlockStats { sum_sq: vec![[0.0; 8]; outputs], peak: vec![[0.0; 8]; outputs] }
    }

    /// Zeroes every lane.
    pub(crate) fn reset(&mut self) {
        self.sum_sq.iter_mut().chain(self.peak.iter_mut()).for_each(|l| *l = [0.0; 8]);
    }
}

/// Adds the squares and |y| of `y` to the lanes (sample i to lane i % 8). The maxima are
/// comparisons, `a > b ? a : b`, which vectorise where `f64::max` does not.
#[inline(always)]
fn gather(y: &[f64], sq: &mut [f64; 8], pk: &mut [f64; 8]) {
    let add = |l: usize, v: f64, sq: &mut [f64; 8], pk: &mut [f64; 8]| {
        sq[l] = v.mul_add(v, sq[l]);
        let a = v.abs();
        pk[l] = if a > pk[l] { a } else { pk[l] };
    };
    let mut eights = y.chunks_exact(8);
    for c in &mut eights {
        for (l, &v) in c.iter().enumerate() {
            add(l, v, sq, pk);
        }
    }
    for (l, &v) in eights.remainder().iter().enumerate() {
        add(l, v, sq, pk);
    }
}

/// The two-stage product of one selection of outputs.
#[derive(Debug, Clone)]
pub(crate) struct PhysicalPlan {
    /// Stage one: the state coordinates the outputs read, from the history.
    state: OutputWeights,
    /// Stage two, output r: its terms `terms[starts[r]..starts[r + 1]]`, each (series, weight):
    /// series k < states is stage one's state k, then u of each contact, then u̇.
    starts: Vec<usize>,
    terms: Vec<(usize, f64)>,
    contacts: usize,
}

impl PhysicalPlan {
    /// The plan for output rows `rows` of the map (c on the state, d on u, e on u̇), with the
    /// state `s_c = Σ_k phys[(k, c)]·h_k` on the history's stepped coordinates; None when the
    /// direct product `direct` needs no more multiply-adds (few outputs: then stage one alone
    /// costs as much).
    pub(crate) fn new(phys: &DMatrix<f64>, c: &DMatrix<f64>, d: &DMatrix<f64>, e: &DMatrix<f64>, rows: &[usize], direct: &OutputWeights) -> Option<PhysicalPlan> {
        let (width, ns, nc) = (phys.nrows(), phys.ncols(), d.ncols());
        // The state coordinates some output reads, each formed once.
        let used: Vec<usize> = (0..ns).filter(|&k| rows.iter().any(|&r| c[(r, k)] != 0.0)).collect();
        let state = OutputWeights::new(width, used.len(), |h, k| phys[(h, used[k])]);
        let states = used.len();
        let mut starts = vec![0];
        let mut terms = Vec::new();
        for &r in rows {
            terms.extend(used.iter().enumerate().filter(|&(_, &k)| c[(r, k)] != 0.0).map(|(i, &k)| (i, c[(r, k)])));
            terms.extend((0..nc).filter(|&j| d[(r, j)] != 0.0).map(|j| (states + j, d[(r, j)])));
            terms.extend((0..nc).filter(|&j| e[(r, j)] != 0.0).map(|j| (states + nc + j, e[(r, j)])));
            starts.push(terms.len());
        }
        let two_stage = state.outputs() * state.coords().len() + terms.len();
        let one_stage = direct.outputs() * direct.coords().len();
        // A margin for stage two's loads and stores, which the direct product has not.
        (3 * two_stage < 2 * one_stage).then_some(PhysicalPlan { state, starts, terms, contacts: nc })
    }

    /// Number of state coordinates stage one forms.
    pub(crate) fn states(&self) -> usize {
        self.state.outputs()
    }

    /// Writes output r of sample i at `dst[r·ld + i]`, i < h.len, every one of them for each r
    /// with `stored[r]` (as [`OutputWeights::apply`] does; the others are formed for their
    /// r.m.s. and peak only and never stored), and adds each output's squares and |y| to `stats`;
    /// `scratch` holds stage one's states of a chunk (at least [`PhysicalPlan::scratch_len`]
    /// values).
    ///
    /// A chunk of samples at a time, both stages: the chunk's states (4 KiB for the half car)
    /// stay in the L1 cache for stage two. (A block's states, 2 KiB apart, would not: series
    /// at such a stride share the cache's sets and evict one another.)
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn apply(
        &self,
        path: Path,
        h: &History,
        scratch: &mut [MaybeUninit<f64>],
        dst: &mut [MaybeUninit<f64>],
        ld: usize,
        stored: &[bool],
        stats: &mut BlockStats,
    ) {
        let (len, nc, states) = (h.len, self.contacts, self.states());
        assert!(scratch.len() >= self.scratch_len(), "scratch too short");
        let outputs = self.starts.len() - 1;
        assert!(stored.len() == outputs, "a store flag per output");
        assert!(outputs == 0 || len == 0 || (ld >= len && dst.len() >= (outputs - 1) * ld + len), "destination too short");
        for c0 in (0..len).step_by(CHUNK) {
            let n = CHUNK.min(len - c0);
            let chunk = History { state: &h.state[c0 * h.width..], width: h.width, u: &h.u[c0..], ud: &h.ud[c0..], stride: h.stride, contacts: nc, len: n };
            self.state.apply(path, &chunk, scratch, n);
            // SAFETY: `apply` wrote the first states·n values.
            let s = unsafe { std::slice::from_raw_parts(scratch.as_ptr().cast::<f64>(), states * n) };
            let road = Road { u: chunk.u, ud: chunk.ud, stride: h.stride, contacts: nc };
            combine(path, s, n, &road, &self.starts, &self.terms, &mut dst[c0..], ld, stored, stats);
        }
    }

    /// Scratch [`PhysicalPlan::apply`] needs, values.
    pub(crate) fn scratch_len(&self) -> usize {
        self.states() * CHUNK
    }
}

/// A chunk's road series: u of contact j at `u[j·stride..]`, u̇ at `ud[j·stride..]`.
struct Road<'a> {
    u: &'a [f64],
    ud: &'a [f64],
    stride: usize,
    contacts: usize,
}

/// Series k of a chunk of n samples: state k (`s[k·n..]`), then u of each contact, then u̇.
#[inline(always)]
fn series<'a>(s: &'a [f64], n: usize, road: &Road<'a>, k: usize) -> &'a [f64] {
    let states = s.len() / n;
    if k < states {
        &s[k * n..(k + 1) * n]
    } else if k < states + road.contacts {
        &road.u[(k - states) * road.stride..][..n]
    } else {
        &road.ud[(k - states - road.contacts) * road.stride..][..n]
    }
}

crate::cpu::multiversion! {
    /// y_r[i] = Σ_t w_t·x_t[i] over output r's terms (k_t, w_t) = terms[starts[r]..starts[r + 1]]
    /// (x_t the chunk's series k_t: [`series`]), written at dst[r·ld + i] for every i < n where
    /// `stored[r]`, its square and |y_r[i]| added to lane i % 8 of `stats`. Every term is summed into the chunk
    /// before it is stored: the sums stay in registers. (On the portable path `mul_add` is exact
    /// but may be slow where the CPU has no fused multiply-add; the vector copies have one.)
    #[allow(clippy::too_many_arguments)]
    fn combine(s: &[f64], n: usize, road: &Road, starts: &[usize], terms: &[(usize, f64)], dst: &mut [MaybeUninit<f64>], ld: usize, stored: &[bool], stats: &mut BlockStats) -> () {
        for (r, span) in starts.windows(2).enumerate() {
            let terms = &terms[span[0]..span[1]];
            if n == CHUNK {
                let mut acc = [0.0; CHUNK];
                for &(k, w) in terms {
                    let x: &[f64; CHUNK] = series(s, n, road, k).try_into().expect("a whole chunk");
                    for l in 0..CHUNK {
                        acc[l] = w.mul_add(x[l], acc[l]);
                    }
                }
                if stored[r] {
                    for (o, a) in dst[r * ld..r * ld + CHUNK].iter_mut().zip(acc) {
                        o.write(a);
                    }
                }
                // Lanes copied in and out, so that they stay in registers.
                let (mut sq, mut pk) = (stats.sum_sq[r], stats.peak[r]);
                gather(&acc, &mut sq, &mut pk);
                (stats.sum_sq[r], stats.peak[r]) = (sq, pk);
            } else {
                // A part chunk: the same sums over its n samples (a loop, not an iterator's fold,
                // so that the multiply-add is compiled for this copy's CPU, not called).
                let mut acc = [0.0; CHUNK];
                for &(k, w) in terms {
                    let x = series(s, n, road, k);
                    for l in 0..n {
                        acc[l] = w.mul_add(x[l], acc[l]);
                    }
                }
                if stored[r] {
                    for (o, &y) in dst[r * ld..r * ld + n].iter_mut().zip(&acc[..n]) {
                        o.write(y);
                    }
                }
                gather(&acc[..n], &mut stats.sum_sq[r], &mut stats.peak[r]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::assembly::{LinearSystem, OutputKind};
    use crate::road::{SineRoad, SineSpec};
    use crate::sim::Simulator;

    /// Every output of the three presets through the state against the direct product, on
    /// every path this CPU runs (portable always): the same sums in another order, so they
    /// agree to rounding (1e-12 of the largest output of the kind). 1003 samples: whole
    /// blocks, a part block, a part chunk. And the plan is taken only where it saves work:
    /// every output, not eight accelerations.
    #[test]
    fn through_the_state_equals_the_direct_product() {
        for preset in ["saravanan-half-car", "saravanan-full-car", "saravanan-tractor"] {
            let model = crate::presets::load(preset, &[]).unwrap();
            let sys = LinearSystem::assemble(&model).unwrap();
            for path in crate::cpu::paths_under_test("output product through the state") {
                let two = Simulator { path, ..Simulator::new(&sys, 1000.0) };
                let direct = Simulator { two_stage: false, ..Simulator::new(&sys, 1000.0) };
                let map = two.output_map();
                let all: Vec<usize> = (0..map.names.len()).collect();
                let accelerations: Vec<usize> = map.rows_of(OutputKind::Acceleration).take(8).collect();
                assert!(two.plan(&all).is_some(), "{preset}: every output goes through the state");
                assert!(two.plan(&accelerations).is_none(), "{preset}: eight accelerations do not");
                let run = |sim: &Simulator| sim.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1003, &all).unwrap();
                let (a, b) = (run(&two), run(&direct));
                let peak = |i: usize| b.series(i).iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for i in 0..all.len() {
                    let scale = (0..all.len()).filter(|&k| b.kinds[k] == b.kinds[i]).map(peak).fold(0.0, f64::max);
                    let err = a.series(i).iter().zip(b.series(i)).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
                    assert!(scale > 0.0 && err <= 1e-12 * scale, "{preset} on {path:?}: {} {:?}: {err:e} of {scale:e}", b.names[i], b.kinds[i]);
                    // The r.m.s. and peak gathered in registers, against the direct run's pass
                    // over its written series.
                    let (ra, rb, pa, pb) = (a.stats(i).rms(), b.stats(i).rms(), a.stats(i).peak(), b.stats(i).peak());
                    assert!(
                        (ra - rb).abs() <= 1e-12 * scale && (pa - pb).abs() <= 1e-12 * scale,
                        "{preset} on {path:?}: {}: r.m.s. {ra} vs {rb}, peak {pa} vs {pb}",
                        b.names[i]
                    );
                }
                // The same through a run that keeps one series, hands two others to an observer
                // block by block, and forms the rest for their r.m.s. and peak only.
                let watch = [all[2], all[all.len() - 1]];
                let mut seen = vec![Vec::new(); all.len()];
                let (kept, stats) = two
                    .run_keeping(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1003, &all, &all[..1], &watch, &mut |r, block| {
                        seen[r].extend_from_slice(block)
                    })
                    .unwrap();
                assert_eq!(kept.series(0), a.series(0), "{preset}: the kept series");
                for (i, s) in seen.iter().enumerate() {
                    if watch.contains(&all[i]) {
                        assert_eq!(s, a.series(i), "{preset}: the observed series {}", a.names[i]);
                    } else {
                        assert!(s.is_empty(), "{preset}: {} observed but not watched", a.names[i]);
                    }
                }
                for (i, st) in stats.iter().enumerate() {
                    assert_eq!((st.rms(), st.peak()), (a.stats(i).rms(), a.stats(i).peak()), "{preset}: streamed stats of {}", a.names[i]);
                }
            }
        }
    }
}
