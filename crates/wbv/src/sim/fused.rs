//! Stepping and output product in one pass, tile by tile (eight samples), on AVX-512 for up
//! to eight outputs and the lane groups and contacts of the common models.
//!
//! Apart, the two stages each leave half the machine idle: the stepping is a chain of
//! dependent multiply-adds (latency-bound, the FMA units mostly waiting) and the product is
//! independent multiply-adds (throughput-bound), writing the result in bursts. Interleaved,
//! tile t's outputs are formed while tile t+1 is stepped, so the product fills the
//! stepping's idle slots and the result is written evenly. The arithmetic is that of the two
//! stages' fixed-shape kernels ([`super::stepping`], [`super::outputs`]), in the same order;
//! a test checks the two ways agree to rounding.

use super::modal::{Lanes, ModalStepper, LANES};
use super::outputs::{OutputWeights, GROUP};
use crate::cpu::Path;
use std::mem::MaybeUninit;

/// Samples per tile: one 8 × 8 register transpose of eight outputs.
const TILE: usize = 8;

#[cfg(test)]
thread_local! {
    static KERNEL_RUNS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many blocks this thread has put through a fused kernel (tests check it ran).
#[cfg(test)]
pub(crate) fn kernel_runs() -> usize {
    KERNEL_RUNS.with(|c| c.get())
}

/// What the fused pass did with a block: how many samples it stepped and wrote (whole tiles;
/// the caller does the rest the two-stage way) and, lane r for output r, the sum of squares
/// and the largest absolute value of those samples.
pub(crate) struct FusedBlock {
    pub(crate) done: usize,
    pub(crate) sum_sq: Lanes,
    pub(crate) peak: Lanes,
}

/// The block's road series as the output product reads them (u of contact j is coordinate
/// width + j, u̇ is width + contacts + j).
pub(crate) struct RoadSeries<'a> {
    pub(crate) u: &'a [f64],
    pub(crate) ud: &'a [f64],
    pub(crate) stride: usize,
}

/// The fused pass for one selection of outputs, when this CPU and the shape have a kernel.
pub(crate) struct FusedPlan {
    groups: usize,
    contacts: usize,
    outputs: usize,
    /// The group's weights on every stepped coordinate (zero where an output does not read
    /// it, e.g. padding lanes), then on the road series it reads: w[k·GROUP + r].
    w: Vec<f64>,
    /// The road series read (coordinates width + j: u of contact j, then u̇).
    road: Vec<usize>,
}

impl FusedPlan {
    /// The plan for these outputs on `path`, or None (the two stages then do all the work):
    /// the kernels are AVX-512 code, so there is a plan only on that path (checked, see
    /// [`Path::check`]).
    pub(crate) fn new(path: Path, m: &ModalStepper, weights: &OutputWeights, contacts: usize) -> Option<FusedPlan> {
        if path.check() != Path::Avx512 {
            return None;
        }
        let (width, outputs, coords) = (m.width(), weights.outputs(), weights.coords());
        let ns = coords.partition_point(|&c| c < width);
        let road: Vec<usize> = coords[ns..].iter().map(|&c| c - width).collect();
        let plan = FusedPlan { groups: m.groups(), contacts, outputs, w: Vec::new(), road };
        if !(1..=GROUP).contains(&outputs) || !plan.has_kernel() {
            return None;
        }
        let group = weights.group(0);
        let mut w = vec![0.0; (width + plan.road.len()) * GROUP];
        for (k, &c) in coords.iter().enumerate() {
            let at = if c < width { c } else { width + k - ns };
            w[at * GROUP..(at + 1) * GROUP].copy_from_slice(&group[k * GROUP..(k + 1) * GROUP]);
        }
        Some(FusedPlan { w, ..plan })
    }

    /// Steps `z` through the whole tiles of a block of `len` samples and writes the outputs
    /// of sample i at `dst[r·ld + i]`. `stream`: the destination is a long result that will
    /// not be read soon, written with streaming stores where its lines allow.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(&self, m: &ModalStepper, z: &mut [f64], road: &RoadSeries, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize, stream: bool) -> FusedBlock {
        let (nc, tiles) = (self.contacts, len / TILE);
        if tiles == 0 {
            return FusedBlock { done: 0, sum_sq: [0.0; LANES], peak: [0.0; LANES] };
        }
        assert!(m.groups() == self.groups && z.len() == m.width(), "plan made for another stepper");
        assert!(ld >= len && dst.len() >= (self.outputs - 1) * ld + len, "destination too short");
        assert!(road.stride > len && road.u.len() >= nc * road.stride && road.ud.len() >= nc * road.stride, "road shorter than the block");
        // Pointers made from the series' slices, so that they may read the whole series.
        let series: Vec<*const f64> =
            self.road.iter().map(|&c| if c < nc { road.u[c * road.stride..].as_ptr() } else { road.ud[(c - nc) * road.stride..].as_ptr() }).collect();
        #[cfg(test)]
        KERNEL_RUNS.with(|c| c.set(c.get() + 1));
        // Whole lines only: every tile's eight samples of an output must be one line.
        let stream = stream && ld.is_multiple_of(TILE) && (dst.as_ptr() as usize).is_multiple_of(64);
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a plan is made only on the (checked) AVX-512 path and for a shape in SHAPES; z, u (len + 1
        // samples per contact), the road series and dst were bounds checked above.
        return unsafe {
            dispatch((self.groups, nc, series.len()), m, z, road.u, road.stride, tiles, &self.w, &series, self.outputs, dst.as_mut_ptr().cast(), ld, stream)
        };
        #[cfg(not(target_arch = "x86_64"))]
        unreachable!("FusedPlan::new makes plans only on x86-64");
    }

    /// Whether a kernel is compiled for this shape.
    fn has_kernel(&self) -> bool {
        SHAPES.contains(&(self.groups, self.contacts, self.road.len()))
    }
}

/// Compiles a kernel for each shape (lane groups, contacts, road series read) and lists them.
macro_rules! kernels {
    ($($g:literal, $c:literal, $r:literal);*) => {
        /// The shapes with a compiled kernel: one lane group (up to 8 modes) with one or two
        /// contacts (the half car), two groups with four contacts (the full car); each with
        /// the numbers of road series its outputs may read.
        const SHAPES: &[(usize, usize, usize)] = &[$(($g, $c, $r)),*];

        /// # Safety
        /// As [`kernel`], for a shape in SHAPES.
        #[cfg(target_arch = "x86_64")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn dispatch(shape: (usize, usize, usize), m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, tiles: usize, w: &[f64], road: &[*const f64], outputs: usize, dst: *mut f64, ld: usize, stream: bool) -> FusedBlock {
            match shape {
                $(($g, $c, $r) => kernel::<$g, $c, $r>(m, z, u, stride, tiles, w, std::array::from_fn(|j| road[j]), outputs, dst, ld, stream),)*
                _ => unreachable!("not a compiled shape"),
            }
        }
    };
}

kernels!(1, 1, 0; 1, 1, 1; 1, 1, 2; 1, 2, 0; 1, 2, 1; 1, 2, 2; 1, 2, 3; 1, 2, 4; 2, 4, 0; 2, 4, 1; 2, 4, 2; 2, 4, 3; 2, 4, 4; 2, 4, 8);

/// The stepped coordinates of one tile, sample by sample: re places of every group, then im.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct TileRows<const G: usize> {
    re: [[Lanes; G]; TILE],
    im: [[Lanes; G]; TILE],
}

/// G lane groups, NC contacts, NR road series in the outputs.
///
/// # Safety
/// AVX-512F; `z` holds 2·G·LANES coordinates; u holds NC series of `stride` > 8·tiles samples;
/// each `road` series 8·tiles samples; `w` the weights of one group on 2·G·LANES + NR
/// coordinates; dst + r·ld + i is writable for r < outputs ≤ 8, i < 8·tiles; if `stream`,
/// dst and ld·8 bytes are multiples of 64.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn kernel<const G: usize, const NC: usize, const NR: usize>(
    m: &ModalStepper,
    z: &mut [f64],
    u: &[f64],
    stride: usize,
    tiles: usize,
    w: &[f64],
    road: [*const f64; NR],
    outputs: usize,
    dst: *mut f64,
    ld: usize,
    stream: bool,
) -> FusedBlock {
    use std::arch::x86_64::*;
    use std::array::from_fn;
    let padded = G * LANES;
    let v = |x: &Lanes| _mm512_loadu_pd(x.as_ptr());
    let (ca, cb, cc, cd): ([__m512d; G], [__m512d; G], [__m512d; G], [__m512d; G]) =
        (from_fn(|g| v(&m.a[g])), from_fn(|g| v(&m.b[g])), from_fn(|g| v(&m.c[g])), from_fn(|g| v(&m.d[g])));
    let by_contact = |x: &[Lanes]| -> [[__m512d; G]; NC] { from_fn(|j| from_fn(|g| v(&x[j * G + g]))) };
    let (h0r, h0i, h1r, h1i) = (by_contact(&m.h0_re), by_contact(&m.h0_im), by_contact(&m.h1_re), by_contact(&m.h1_im));
    let w = w.as_ptr();
    let weight = |k: usize| _mm512_loadu_pd(w.add(k * GROUP));
    let wre: [[__m512d; LANES]; G] = from_fn(|g| from_fn(|l| weight(g * LANES + l)));
    let wim: [[__m512d; LANES]; G] = from_fn(|g| from_fn(|l| weight(padded + g * LANES + l)));
    let wr: [__m512d; NR] = from_fn(|j| weight(2 * padded + j));
    let mut zr: [__m512d; G] = from_fn(|g| _mm512_loadu_pd(z.as_ptr().add(g * LANES)));
    let mut zi: [__m512d; G] = from_fn(|g| _mm512_loadu_pd(z.as_ptr().add(padded + g * LANES)));
    let (mut sum_sq, mut peak) = (_mm512_setzero_pd(), _mm512_setzero_pd());
    let zero = [[[0.0; LANES]; G]; TILE];
    let mut rows = [TileRows::<G> { re: zero, im: zero }; 2];

    // Tile t is stepped into rows[t % 2] while tile t − 1 is read from the other.
    for t in 0..=tiles {
        if t < tiles {
            // Record then step each sample, exactly as `stepping::modal_kernel_fixed`.
            let rows = &mut rows[t % 2];
            for s in 0..TILE {
                for g in 0..G {
                    _mm512_storeu_pd(rows.re[s][g].as_mut_ptr(), zr[g]);
                    _mm512_storeu_pd(rows.im[s][g].as_mut_ptr(), zi[g]);
                }
                let i = t * TILE + s;
                let u0: [f64; NC] = from_fn(|j| *u.get_unchecked(j * stride + i));
                let u1: [f64; NC] = from_fn(|j| *u.get_unchecked(j * stride + i + 1));
                for g in 0..G {
                    let (mut fr, mut fi) = (_mm512_setzero_pd(), _mm512_setzero_pd());
                    for j in 0..NC {
                        let (a, e) = (_mm512_set1_pd(u0[j]), _mm512_set1_pd(u1[j]));
                        fr = _mm512_fmadd_pd(h1r[j][g], e, _mm512_fmadd_pd(h0r[j][g], a, fr));
                        fi = _mm512_fmadd_pd(h1i[j][g], e, _mm512_fmadd_pd(h0i[j][g], a, fi));
                    }
                    let (a, b) = (zr[g], zi[g]);
                    zr[g] = _mm512_fmadd_pd(ca[g], a, _mm512_fmadd_pd(cb[g], b, fr));
                    zi[g] = _mm512_fmadd_pd(cc[g], b, _mm512_fmadd_pd(cd[g], a, fi));
                }
            }
        }
        if t > 0 {
            // The outputs of tile t − 1, exactly as `outputs::apply_avx512_fixed`, and their
            // squares and magnitudes (lane r: output r) before the transpose.
            let (t, rows) = (t - 1, &rows[(t - 1) % 2]);
            let mut acc = [_mm512_setzero_pd(); TILE];
            for (s, a) in acc.iter_mut().enumerate() {
                let (mut x, mut y) = (_mm512_setzero_pd(), _mm512_setzero_pd());
                for (place, wp) in [(&rows.re[s], &wre), (&rows.im[s], &wim)] {
                    for g in 0..G {
                        for l in (0..LANES).step_by(2) {
                            x = _mm512_fmadd_pd(_mm512_set1_pd(place[g][l]), wp[g][l], x);
                            y = _mm512_fmadd_pd(_mm512_set1_pd(place[g][l + 1]), wp[g][l + 1], y);
                        }
                    }
                }
                for j in 0..NR {
                    x = _mm512_fmadd_pd(_mm512_set1_pd(*road[j].add(t * TILE + s)), wr[j], x);
                }
                *a = _mm512_add_pd(x, y);
                sum_sq = _mm512_fmadd_pd(*a, *a, sum_sq);
                peak = _mm512_max_pd(_mm512_abs_pd(*a), peak);
            }
            if stream {
                super::outputs::store_transposed::<true>(&acc, dst.add(t * TILE), ld, outputs);
            } else {
                super::outputs::store_transposed::<false>(&acc, dst.add(t * TILE), ld, outputs);
            }
        }
    }
    if stream {
        // Streaming stores are weakly ordered: fence them before anyone else may read.
        _mm_sfence();
    }
    for g in 0..G {
        _mm512_storeu_pd(z.as_mut_ptr().add(g * LANES), zr[g]);
        _mm512_storeu_pd(z.as_mut_ptr().add(padded + g * LANES), zi[g]);
    }
    let mut out = FusedBlock { done: tiles * TILE, sum_sq: [0.0; LANES], peak: [0.0; LANES] };
    _mm512_storeu_pd(out.sum_sq.as_mut_ptr(), sum_sq);
    _mm512_storeu_pd(out.peak.as_mut_ptr(), peak);
    out
}
