//! Outputs of a block of samples from its history: y_r(t_i) = Σ_c W[c, r]·h_c(t_i), where the
//! h_c are the stepped coordinates (recorded row by row) and the road's u and u̇.
//!
//! The product is vectorised over outputs (eight to a register): each coordinate's sample is
//! broadcast against its row of weights, a tile of eight samples is transposed in registers,
//! and each output series is written straight where it belongs (the caller's column-major
//! result). Coordinates whose weight is zero for every selected output (padding modes) are
//! never read.

use crate::cpu::Path;
use std::mem::MaybeUninit;

/// Outputs are formed this many at a time (one AVX-512 register).
pub(crate) const GROUP: usize = 8;

/// One block of history.
pub(crate) struct History<'a> {
    /// The stepped coordinates, row i at `state[i·width..]`.
    pub(crate) state: &'a [f64],
    /// Coordinates per row.
    pub(crate) width: usize,
    /// Road displacement of contact j at `u[j·stride + i]`, m.
    pub(crate) u: &'a [f64],
    /// Road velocity of contact j at `ud[j·stride + i]`, m/s.
    pub(crate) ud: &'a [f64],
    /// Spacing of the contacts' series in `u` and `ud`.
    pub(crate) stride: usize,
    /// Number of contacts.
    pub(crate) contacts: usize,
    /// Samples in the block.
    pub(crate) len: usize,
}

/// A block's coordinates as the kernels read them: state coordinate `state_coords[k]` of
/// sample i at `state[i·width + state_coords[k]]`, road coordinate k of sample i at
/// `road[k][i]`; all bounds checked when made, so the vector kernels may read them unchecked.
struct Sources<'a> {
    state: &'a [f64],
    width: usize,
    state_coords: &'a [usize],
    road: Vec<&'a [f64]>,
}

impl<'a> History<'a> {
    /// The used coordinates `coords` (ascending: state, then u, then u̇ of each contact) of
    /// this block, after checking that all `len` samples of each lie in the history.
    fn sources<'c>(&self, coords: &'c [usize]) -> Sources<'c>
    where
        'a: 'c,
    {
        let (w, nc) = (self.width, self.contacts);
        let ns = coords.partition_point(|&c| c < w);
        if let (Some(&last), true) = (coords[..ns].last(), self.len > 0) {
            assert!((self.len - 1) * w + last < self.state.len(), "history shorter than the block");
        }
        let road = coords[ns..]
            .iter()
            .map(|&c| {
                let s = if c < w + nc { &self.u[(c - w) * self.stride..] } else { &self.ud[(c - w - nc) * self.stride..] };
                assert!(s.len() >= self.len, "road series shorter than the block");
                &s[..self.len]
            })
            .collect();
        Sources { state: self.state, width: w, state_coords: &coords[..ns], road }
    }
}

/// The weights of the selected outputs on the coordinates they use.
#[derive(Debug, Clone)]
pub(crate) struct OutputWeights {
    /// History coordinate of each used row.
    coords: Vec<usize>,
    /// By group of [`GROUP`] outputs, then used coordinate: the group's weights padded with
    /// zeros, w[(g·coords + c)·GROUP + r].
    w: Vec<f64>,
    outputs: usize,
}

impl OutputWeights {
    /// Keeps the rows of `weight(coordinate, output)` that are not all zero.
    pub(crate) fn new(coordinates: usize, outputs: usize, weight: impl Fn(usize, usize) -> f64) -> OutputWeights {
        let coords: Vec<usize> = (0..coordinates).filter(|&c| (0..outputs).any(|r| weight(c, r) != 0.0)).collect();
        let mut w = Vec::new();
        for g in 0..outputs.div_ceil(GROUP) {
            for &c in &coords {
                w.extend((0..GROUP).map(|l| g * GROUP + l).map(|r| if r < outputs { weight(c, r) } else { 0.0 }));
            }
        }
        OutputWeights { coords, w, outputs }
    }

    /// Writes output r of sample i at `dst[r·ld + i]`, i < h.len: every one of those elements
    /// is written (so `dst` may start uninitialised), no other. By the copy of `path` (see
    /// [`Path::check`]).
    pub(crate) fn apply(&self, path: Path, h: &History, dst: &mut [MaybeUninit<f64>], ld: usize) {
        assert!(self.outputs == 0 || h.len == 0 || (ld >= h.len && dst.len() >= (self.outputs - 1) * ld + h.len), "destination too short");
        // Bounds checked once here for the whole block.
        let src = h.sources(&self.coords);
        // SAFETY: `check` found the features each copy is compiled for; `src` and `dst` were
        // bounds checked above; the fixed shape is the one matched here.
        match path.check() {
            #[cfg(target_arch = "x86_64")]
            Path::Avx512 => unsafe {
                let all_state = src.state_coords.iter().enumerate().all(|(k, &c)| k == c);
                match (all_state, src.state_coords.len(), src.road.len()) {
                    (true, 16, 2) => apply_avx512_fixed::<16, 2>(self, &src, h.len, dst, ld),
                    (true, 16, 4) => apply_avx512_fixed::<16, 4>(self, &src, h.len, dst, ld),
                    _ => apply_avx512(self, &src, h.len, dst, ld),
                }
            },
            #[cfg(target_arch = "x86_64")]
            Path::Avx2Fma => unsafe { apply_avx2(self, &src, h.len, dst, ld) },
            _ => apply_plain(self, &src, h.len, dst, ld),
        }
    }

    /// Number of selected outputs.
    pub(crate) fn outputs(&self) -> usize {
        self.outputs
    }

    /// The history coordinates the outputs use, ascending.
    pub(crate) fn coords(&self) -> &[usize] {
        &self.coords
    }

    /// The padded weights of group g, coordinate by coordinate.
    pub(crate) fn group(&self, g: usize) -> &[f64] {
        let n = self.coords.len() * GROUP;
        &self.w[g * n..(g + 1) * n]
    }
}

/// Samples from..len of the outputs of group g, one at a time: the tiles' remainder, and the
/// whole product on the portable path. Safe slice code: the bounds checks cost little here.
#[inline(always)]
fn tail(ow: &OutputWeights, src: &Sources, g: usize, from: usize, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize) {
    let w = ow.group(g);
    let ns = src.state_coords.len();
    for l in 0..GROUP.min(ow.outputs - g * GROUP) {
        let r = g * GROUP + l;
        for i in from..len {
            let mut y = 0.0;
            for (k, &c) in src.state_coords.iter().enumerate() {
                y += w[k * GROUP + l] * src.state[i * src.width + c];
            }
            for (k, p) in src.road.iter().enumerate() {
                y += w[(ns + k) * GROUP + l] * p[i];
            }
            dst[r * ld + i].write(y);
        }
    }
}

/// The portable product: every sample by [`tail`].
fn apply_plain(ow: &OutputWeights, src: &Sources, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize) {
    for g in 0..ow.outputs.div_ceil(GROUP) {
        tail(ow, src, g, 0, len, dst, ld);
    }
}

/// # Safety
/// AVX-512F; every `src` series holds `len` samples; `dst` holds (outputs−1)·ld + len.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn apply_avx512(ow: &OutputWeights, src: &Sources, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize) {
    use std::arch::x86_64::*;
    const TILE: usize = 8;
    for g in 0..ow.outputs.div_ceil(GROUP) {
        let w = ow.group(g).as_ptr();
        let outputs = GROUP.min(ow.outputs - g * GROUP);
        let mut i = 0;
        while i + TILE <= len {
            // a[s]: the group's eight outputs at sample i + s.
            let mut a = [_mm512_setzero_pd(); TILE];
            // One pointer per sample row, so each state coordinate is one indexed load per row.
            let rows: [*const f64; TILE] = std::array::from_fn(|s| src.state.as_ptr().add((i + s) * src.width));
            for (k, &c) in src.state_coords.iter().enumerate() {
                let wc = _mm512_loadu_pd(w.add(k * GROUP));
                for (s, acc) in a.iter_mut().enumerate() {
                    *acc = _mm512_fmadd_pd(_mm512_set1_pd(*rows[s].add(c)), wc, *acc);
                }
            }
            let ns = src.state_coords.len();
            for (k, p) in src.road.iter().enumerate() {
                let wc = _mm512_loadu_pd(w.add((ns + k) * GROUP));
                let q = p.as_ptr().add(i);
                for (s, acc) in a.iter_mut().enumerate() {
                    *acc = _mm512_fmadd_pd(_mm512_set1_pd(*q.add(s)), wc, *acc);
                }
            }
            store_transposed::<false>(&a, dst.as_mut_ptr().add(g * GROUP * ld + i).cast(), ld, outputs);
            i += TILE;
        }
        tail(ow, src, g, i, len, dst, ld);
    }
}

/// Writes the 8 × 8 tile a[s][l] (output l at sample s) as eight series: output l's eight
/// samples at `dst + l·ld`, for l < outputs. STREAM: with streaming stores, which write the
/// line without reading it first and leave it out of the cache.
///
/// # Safety
/// AVX-512F; dst + l·ld + 8 in bounds for l < outputs; if STREAM, each dst + l·ld on a 64-byte
/// boundary.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
pub(super) unsafe fn store_transposed<const STREAM: bool>(a: &[std::arch::x86_64::__m512d; 8], dst: *mut f64, ld: usize, outputs: usize) {
    use std::arch::x86_64::*;
    // y[l] = output l at the tile's eight samples.
    let t: [__m512d; 8] = std::array::from_fn(|k| if k % 2 == 0 { _mm512_unpacklo_pd(a[k], a[k + 1]) } else { _mm512_unpackhi_pd(a[k - 1], a[k]) });
    let v = [
        _mm512_shuffle_f64x2::<0x88>(t[0], t[2]),
        _mm512_shuffle_f64x2::<0xDD>(t[0], t[2]),
        _mm512_shuffle_f64x2::<0x88>(t[1], t[3]),
        _mm512_shuffle_f64x2::<0xDD>(t[1], t[3]),
        _mm512_shuffle_f64x2::<0x88>(t[4], t[6]),
        _mm512_shuffle_f64x2::<0xDD>(t[4], t[6]),
        _mm512_shuffle_f64x2::<0x88>(t[5], t[7]),
        _mm512_shuffle_f64x2::<0xDD>(t[5], t[7]),
    ];
    let y = [
        _mm512_shuffle_f64x2::<0x88>(v[0], v[4]),
        _mm512_shuffle_f64x2::<0x88>(v[2], v[6]),
        _mm512_shuffle_f64x2::<0x88>(v[1], v[5]),
        _mm512_shuffle_f64x2::<0x88>(v[3], v[7]),
        _mm512_shuffle_f64x2::<0xDD>(v[0], v[4]),
        _mm512_shuffle_f64x2::<0xDD>(v[2], v[6]),
        _mm512_shuffle_f64x2::<0xDD>(v[1], v[5]),
        _mm512_shuffle_f64x2::<0xDD>(v[3], v[7]),
    ];
    for (l, yl) in y.iter().enumerate().take(outputs) {
        if STREAM {
            _mm512_stream_pd(dst.add(l * ld), *yl);
        } else {
            _mm512_storeu_pd(dst.add(l * ld), *yl);
        }
    }
}

/// The same product for one shape, NS state coordinates 0..NS and NR road series, with every
/// weight held in registers across the block: per sample, only the broadcasts are loaded. The
/// half car (16 stepped coordinates; u or u̇, or both, of two contacts) takes this path.
///
/// # Safety
/// As [`apply_avx512`]; `src` has exactly state coordinates 0..NS and NR road series.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn apply_avx512_fixed<const NS: usize, const NR: usize>(ow: &OutputWeights, src: &Sources, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize) {
    use std::arch::x86_64::*;
    const TILE: usize = 8;
    let road: [*const f64; NR] = std::array::from_fn(|j| src.road[j].as_ptr());
    for g in 0..ow.outputs.div_ceil(GROUP) {
        let w = ow.group(g).as_ptr();
        let ws: [__m512d; NS] = std::array::from_fn(|k| _mm512_loadu_pd(w.add(k * GROUP)));
        let wr: [__m512d; NR] = std::array::from_fn(|j| _mm512_loadu_pd(w.add((NS + j) * GROUP)));
        let outputs = GROUP.min(ow.outputs - g * GROUP);
        let mut i = 0;
        while i + TILE <= len {
            let mut a = [_mm512_setzero_pd(); TILE];
            for (s, acc) in a.iter_mut().enumerate() {
                let row = src.state.as_ptr().add((i + s) * src.width);
                // Two partial sums halve the chain of dependent FMAs.
                let (mut x, mut y) = (_mm512_setzero_pd(), _mm512_setzero_pd());
                for k in (0..NS).step_by(2) {
                    x = _mm512_fmadd_pd(_mm512_set1_pd(*row.add(k)), ws[k], x);
                    if k + 1 < NS {
                        y = _mm512_fmadd_pd(_mm512_set1_pd(*row.add(k + 1)), ws[k + 1], y);
                    }
                }
                for j in 0..NR {
                    x = _mm512_fmadd_pd(_mm512_set1_pd(*road[j].add(i + s)), wr[j], x);
                }
                *acc = _mm512_add_pd(x, y);
            }
            store_transposed::<false>(&a, dst.as_mut_ptr().add(g * GROUP * ld + i).cast(), ld, outputs);
            i += TILE;
        }
        tail(ow, src, g, i, len, dst, ld);
    }
}

/// # Safety
/// AVX2 and FMA; `src` and `dst` as for [`apply_avx512`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn apply_avx2(ow: &OutputWeights, src: &Sources, len: usize, dst: &mut [MaybeUninit<f64>], ld: usize) {
    use std::arch::x86_64::*;
    const TILE: usize = 4;
    for g in 0..ow.outputs.div_ceil(GROUP) {
        let w = ow.group(g).as_ptr();
        let outputs = GROUP.min(ow.outputs - g * GROUP);
        let mut i = 0;
        while i + TILE <= len {
            // lo[s], hi[s]: the group's outputs 0–3 and 4–7 at sample i + s.
            let mut lo = [_mm256_setzero_pd(); TILE];
            let mut hi = [_mm256_setzero_pd(); TILE];
            let rows: [*const f64; TILE] = std::array::from_fn(|s| src.state.as_ptr().add((i + s) * src.width));
            for (k, &c) in src.state_coords.iter().enumerate() {
                let (wl, wh) = (_mm256_loadu_pd(w.add(k * GROUP)), _mm256_loadu_pd(w.add(k * GROUP + 4)));
                for s in 0..TILE {
                    let x = _mm256_set1_pd(*rows[s].add(c));
                    lo[s] = _mm256_fmadd_pd(x, wl, lo[s]);
                    hi[s] = _mm256_fmadd_pd(x, wh, hi[s]);
                }
            }
            let ns = src.state_coords.len();
            for (k, p) in src.road.iter().enumerate() {
                let (wl, wh) = (_mm256_loadu_pd(w.add((ns + k) * GROUP)), _mm256_loadu_pd(w.add((ns + k) * GROUP + 4)));
                let q = p.as_ptr().add(i);
                for s in 0..TILE {
                    let x = _mm256_set1_pd(*q.add(s));
                    lo[s] = _mm256_fmadd_pd(x, wl, lo[s]);
                    hi[s] = _mm256_fmadd_pd(x, wh, hi[s]);
                }
            }
            for (half, a) in [lo, hi].iter().enumerate() {
                // Transpose the 4 × 4 tile: y[l] = output 4·half + l at samples i..i+4.
                let (t0, t1) = (_mm256_unpacklo_pd(a[0], a[1]), _mm256_unpackhi_pd(a[0], a[1]));
                let (t2, t3) = (_mm256_unpacklo_pd(a[2], a[3]), _mm256_unpackhi_pd(a[2], a[3]));
                let y = [
                    _mm256_permute2f128_pd::<0x20>(t0, t2),
                    _mm256_permute2f128_pd::<0x20>(t1, t3),
                    _mm256_permute2f128_pd::<0x31>(t0, t2),
                    _mm256_permute2f128_pd::<0x31>(t1, t3),
                ];
                for (l, yl) in y.iter().enumerate() {
                    if 4 * half + l < outputs {
                        _mm256_storeu_pd(dst.as_mut_ptr().add((g * GROUP + 4 * half + l) * ld + i).cast(), *yl);
                    }
                }
            }
            i += TILE;
        }
        tail(ow, src, g, i, len, dst, ld);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every copy of the product this CPU runs (portable always) against the plain double sum,
    /// for sizes that exercise every group size, a tail of samples, state and road
    /// coordinates, a dropped all-zero coordinate, and the half car's shape (16 state
    /// coordinates, all used; two road series) that has its own AVX-512 copy.
    #[test]
    fn every_path_equals_the_plain_sum() {
        let paths = crate::cpu::paths_under_test("output product");
        for (width, dropped) in [(5, Some(3)), (16, None)] {
            let (contacts, len, stride, ld) = (2, 37, 39, 40);
            let coords = width + 2 * contacts;
            let weight = |c: usize, r: usize| if Some(c) == dropped { 0.0 } else { ((c * 31 + r * 17) % 13) as f64 - 6.0 + 0.5 };
            let value = |c: usize, i: usize| ((c * 7 + i * 3) % 11) as f64 * 0.25 - 1.0;
            let state: Vec<f64> = (0..len * width).map(|k| value(k % width, k / width)).collect();
            let road = |off: usize| -> Vec<f64> { (0..contacts * stride).map(|k| value(width + off + k / stride, k % stride)).collect() };
            let (u, ud) = (road(0), road(contacts));
            let h = History { state: &state, width, u: &u, ud: &ud, stride, contacts, len };
            for outputs in 1..=19 {
                let ow = OutputWeights::new(coords, outputs, weight);
                assert_eq!(ow.coords, (0..coords).filter(|&c| Some(c) != dropped).collect::<Vec<_>>());
                for &path in &paths {
                    let mut dst = vec![MaybeUninit::new(f64::NAN); outputs * ld];
                    ow.apply(path, &h, &mut dst, ld);
                    // SAFETY: initialised (NaN) from the start.
                    let dst: Vec<f64> = dst.iter().map(|x| unsafe { x.assume_init() }).collect();
                    for r in 0..outputs {
                        for i in 0..len {
                            let want: f64 = (0..coords).map(|c| weight(c, r) * value(c, i)).sum();
                            // Halves times quarters: exact in any order of summation.
                            assert_eq!(dst[r * ld + i], want, "{path:?}, width {width}: output {r}, sample {i}");
                        }
                        assert!(dst[r * ld + len..(r + 1) * ld].iter().all(|x| x.is_nan()), "{path:?}: wrote past the series");
                    }
                }
            }
        }
    }
}
