//! Sampled outputs of a run, one series per output, with their names and SI units.

use crate::assembly::OutputKind;
use crate::cpu::{selected_path, Path};
use std::mem::MaybeUninit;

/// One cache line of samples.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(crate) struct Line([f64; 8]);

/// Samples per [`Line`].
pub(crate) const LINE: usize = 8;

/// A quiet NaN whose payload no arithmetic produces: what an unwritten sample holds while
/// debug assertions check [`Columns::build`]'s invariant.
#[cfg(debug_assertions)]
const UNWRITTEN: u64 = 0x7ff8_dead_beef_0bad;

/// Equal-length series stored one after another, each starting on a cache line (its stride
/// rounded up to whole lines), so that the fused pass can write them a line at a time with
/// streaming stores, which skip reading the old contents.
#[derive(Debug, Clone)]
pub(crate) struct Columns {
    lines: Vec<Line>,
    /// Stride between series, samples (a multiple of LINE).
    ld: usize,
    samples: usize,
}

impl Columns {
    /// Makes room for `series` series of `samples` each and has `write(buf, ld)` fill them:
    /// series r at `buf[r·ld..r·ld + samples]`.
    ///
    /// # Safety
    /// When `write` returns Ok, it has written every sample of every series.
    pub(crate) unsafe fn build<E>(series: usize, samples: usize, write: impl FnOnce(&mut [MaybeUninit<f64>], usize) -> Result<(), E>) -> Result<Columns, E> {
        let ld = samples.div_ceil(LINE) * LINE;
        let n = series * ld / LINE;
        let mut lines: Vec<Line> = Vec::with_capacity(n);
        // SAFETY: the spare capacity is n lines of 8 f64 each, viewed as n·8 uninitialised f64.
        let buf = unsafe { std::slice::from_raw_parts_mut(lines.spare_capacity_mut().as_mut_ptr().cast::<MaybeUninit<f64>>(), n * LINE) };
        map_result_pages(buf);
        // The invariant checked wherever debug assertions are on (every test run): each sample
        // starts as a NaN no arithmetic makes, and none is left once `write` has returned Ok.
        #[cfg(debug_assertions)]
        buf.fill(MaybeUninit::new(f64::from_bits(UNWRITTEN)));
        write(buf, ld)?;
        #[cfg(debug_assertions)]
        for r in 0..series {
            // SAFETY: filled above, so initialised whether or not `write` wrote it.
            let s = unsafe { std::slice::from_raw_parts(buf[r * ld..].as_ptr().cast::<f64>(), samples) };
            assert!(s.iter().all(|x| x.to_bits() != UNWRITTEN), "series {r}: sample {} not written", s.iter().position(|x| x.to_bits() == UNWRITTEN).unwrap_or(0));
        }
        for r in 0..series {
            // The padding after each series, so that every line is initialised.
            buf[r * ld + samples..(r + 1) * ld].fill(MaybeUninit::new(0.0));
        }
        // SAFETY: `write` returned Ok, so it wrote every sample of every series, and the
        // padding was written above: all n lines are initialised.
        unsafe { lines.set_len(n) };
        Ok(Columns { lines, ld, samples })
    }

    /// Series r.
    fn series(&self, r: usize) -> &[f64] {
        // SAFETY: the lines are initialised f64s, contiguous; the range lies within them.
        let all = unsafe { std::slice::from_raw_parts(self.lines.as_ptr().cast::<f64>(), self.lines.len() * LINE) };
        &all[r * self.ld..r * self.ld + self.samples]
    }
}

/// Asks the kernel to back a result of 2 MiB or more with 2 MiB pages, or to map a smaller one
/// now, in one call. A result of every output is tens of MB, usually fresh from the system:
/// with 4 KiB pages, zeroing and mapping them one fault at a time costs several times the
/// simulation itself. A small one (a kept seat series, 1 MB for 120 s) would still fault once
/// per 4 KiB page as it is written: 234 faults, which mapped in one call take about 0.5 ms less
/// of a 10 ms process on the AVX2 host (docs/performance.md). A large one is not mapped ahead,
/// whether or not a whole 2 MiB page lies inside it: that would be a pass over memory before
/// the run's own (the stored 8-output benchmark ran 0.1–0.3 ms slower). (A result the
/// allocator takes from its heap instead leaves that part of the heap so advised; harmless.)
/// Advice only: without it (other systems, older kernels, huge pages off) the run is the same,
/// just slower.
fn map_result_pages(buf: &mut [MaybeUninit<f64>]) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        const PAGE: usize = 4096;
        let (start, end) = (buf.as_ptr() as usize, buf.as_ptr() as usize + std::mem::size_of_val(buf));
        if end - start >= HUGE {
            let (from, to) = (start.div_ceil(HUGE) * HUGE, end / HUGE * HUGE);
            if to > from {
                // SAFETY: [from, to) lies inside `buf`, memory this process owns; MADV_HUGEPAGE
                // changes how pages are backed, never their contents.
                unsafe { libc::madvise(from as *mut libc::c_void, to - from, libc::MADV_HUGEPAGE) };
            }
        } else {
            let (from, to) = (start.div_ceil(PAGE) * PAGE, end / PAGE * PAGE);
            if to > from {
                // SAFETY: as above; MADV_POPULATE_WRITE maps the pages now and leaves their
                // contents as they are.
                unsafe { libc::madvise(from as *mut libc::c_void, to - from, libc::MADV_POPULATE_WRITE) };
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = buf;
}

/// The recorded outputs of a simulation, sampled at t_k = k·dt.
#[derive(Debug, Clone)]
pub struct TimeResponse {
    /// Sample interval, s.
    pub dt: f64,
    /// Samples per series.
    pub samples: usize,
    /// Output names.
    pub names: Vec<String>,
    /// What each output measures.
    pub kinds: Vec<OutputKind>,
    /// SI unit of each output.
    pub units: Vec<&'static str>,
    /// Each series contiguous.
    data: Columns,
    /// r.m.s. and peak of each series, gathered while the run was written.
    stats: Vec<RmsPeak>,
}

impl TimeResponse {
    /// The series `data` of the outputs `rows` of `map` (their names, kinds and units taken from
    /// it), with their `stats`.
    pub(crate) fn of_rows(map: &crate::assembly::OutputMap, rows: &[usize], dt: f64, samples: usize, data: Columns, stats: Vec<RmsPeak>) -> Self {
        TimeResponse {
            dt,
            samples,
            names: rows.iter().map(|&r| map.names[r].clone()).collect(),
            kinds: rows.iter().map(|&r| map.kinds[r]).collect(),
            units: rows.iter().map(|&r| map.units[r]).collect(),
            data,
            stats,
        }
    }

    /// r.m.s. and peak of series `i` (its unit), gathered block by block as the run was
    /// written, while each block was still in cache: no second pass over the series.
    pub fn stats(&self, i: usize) -> RmsPeak {
        self.stats[i]
    }

    /// Index of the series with this name and kind.
    pub fn index(&self, name: &str, kind: OutputKind) -> Option<usize> {
        (0..self.names.len()).find(|&i| self.names[i] == name && self.kinds[i] == kind)
    }

    /// Series `i`.
    pub fn series(&self, i: usize) -> &[f64] {
        self.data.series(i)
    }

    /// The series of `name` and `kind`, if recorded.
    pub fn get(&self, name: &str, kind: OutputKind) -> Option<&[f64]> {
        self.index(name, kind).map(|i| self.series(i))
    }

    /// Time of sample k, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// Duration covered, s.
    pub fn duration_s(&self) -> f64 {
        self.samples as f64 * self.dt
    }
}

/// Running sum of squares and peak of a series fed in pieces (a streamed run's blocks).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RmsPeak {
    sum_sq: f64,
    peak: f64,
    n: usize,
}

impl RmsPeak {
    /// Takes in the next samples.
    pub fn add(&mut self, x: &[f64]) {
        let (sq, pk) = lane_sums(selected_path(), x);
        self.add_lanes(&sq, &pk, x.len());
    }

    /// Takes in `n` samples already summed in eight lanes: their squares and largest |x| per
    /// lane (as [`lane_sums`] and the two-stage product gather them).
    pub(crate) fn add_lanes(&mut self, sum_sq: &[f64; 8], peak: &[f64; 8], n: usize) {
        self.sum_sq += sum_sq.iter().sum::<f64>();
        self.peak = peak.iter().fold(self.peak, |m, &p| m.max(p));
        self.n += n;
    }

    /// Takes in `n` samples already reduced to their sum of squares and largest magnitude.
    pub(crate) fn add_reduced(&mut self, sum_sq: f64, peak: f64, n: usize) {
        self.sum_sq += sum_sq;
        self.peak = self.peak.max(peak);
        self.n += n;
    }

    /// Root mean square so far (0 before any sample), unit of the series.
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    /// Largest absolute value so far, unit of the series.
    pub fn peak(&self) -> f64 {
        self.peak
    }
}

/// Eight running sums of squares and maxima of |x|: eight lanes, so the loop vectorises (one
/// sum would chain every add) and the sum is split into eight shorter ones (no less accurate).
/// By the copy of `path` (see [`Path::check`]); only AVX-512 has its own.
fn lane_sums(path: Path, x: &[f64]) -> ([f64; 8], [f64; 8]) {
    match path.check() {
        // SAFETY: `check` found AVX-512F.
        #[cfg(target_arch = "x86_64")]
        Path::Avx512 => unsafe { lane_sums_avx512(x) },
        // SAFETY: `check` found AVX2 (and FMA).
        #[cfg(target_arch = "x86_64")]
        Path::Avx2Fma => unsafe { lane_sums_avx2(x) },
        _ => lane_sums_portable(x),
    }
}

fn lane_sums_portable(x: &[f64]) -> ([f64; 8], [f64; 8]) {
    let (mut sq, mut pk) = ([0.0; 8], [0.0f64; 8]);
    for (i, v) in x.iter().enumerate() {
        sq[i % 8] += v * v;
        pk[i % 8] = pk[i % 8].max(v.abs());
    }
    (sq, pk)
}

/// The same sums as [`lane_sums_portable`], bit for bit (a multiply then an add, no fused
/// multiply-add; the same maximum), by AVX2: lanes 0–3 and 4–7 in two registers. The plain
/// loop does not vectorise (`f64::max` is not a vector maximum), and costs as much as the
/// output product in a nonlinear run.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn lane_sums_avx2(x: &[f64]) -> ([f64; 8], [f64; 8]) {
    use std::arch::x86_64::*;
    let (mut s0, mut s1, mut p0, mut p1) = (_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd());
    // |v|: the sign bit cleared.
    let mask = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let chunks = x.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        // SAFETY: c holds 8 values.
        let (v0, v1) = (_mm256_loadu_pd(c.as_ptr()), _mm256_loadu_pd(c.as_ptr().add(4)));
        s0 = _mm256_add_pd(s0, _mm256_mul_pd(v0, v0));
        s1 = _mm256_add_pd(s1, _mm256_mul_pd(v1, v1));
        // max(a, b) returns b when a is NaN, as `f64::max` keeps the peak.
        p0 = _mm256_max_pd(_mm256_and_pd(v0, mask), p0);
        p1 = _mm256_max_pd(_mm256_and_pd(v1, mask), p1);
    }
    let (mut s, mut p) = ([0.0; 8], [0.0; 8]);
    _mm256_storeu_pd(s.as_mut_ptr(), s0);
    _mm256_storeu_pd(s.as_mut_ptr().add(4), s1);
    _mm256_storeu_pd(p.as_mut_ptr(), p0);
    _mm256_storeu_pd(p.as_mut_ptr().add(4), p1);
    for (l, v) in rest.iter().enumerate() {
        s[l] += v * v;
        p[l] = p[l].max(v.abs());
    }
    (s, p)
}

/// The same sums, lane i % 8 for sample i, by AVX-512 (the compiler's own vectorisation of
/// the plain loop shuffles needlessly).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn lane_sums_avx512(x: &[f64]) -> ([f64; 8], [f64; 8]) {
    use std::arch::x86_64::*;
    let (mut sq, mut pk) = (_mm512_setzero_pd(), _mm512_setzero_pd());
    let chunks = x.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        // SAFETY: c holds 8 values.
        let v = _mm512_loadu_pd(c.as_ptr());
        sq = _mm512_fmadd_pd(v, v, sq);
        // max(a, b) returns b when a is NaN: a NaN sample leaves the peak as it was.
        pk = _mm512_max_pd(_mm512_abs_pd(v), pk);
    }
    let (mut s, mut p) = ([0.0; 8], [0.0; 8]);
    _mm512_storeu_pd(s.as_mut_ptr(), sq);
    _mm512_storeu_pd(p.as_mut_ptr(), pk);
    for (l, v) in rest.iter().enumerate() {
        s[l] += v * v;
        p[l] = p[l].max(v.abs());
    }
    (s, p)
}

/// Root mean square of a series (same unit as the series).
pub fn rms(x: &[f64]) -> f64 {
    let mut a = RmsPeak::default();
    a.add(x);
    a.rms()
}

/// Largest absolute value of a series.
pub fn peak(x: &[f64]) -> f64 {
    let mut a = RmsPeak::default();
    a.add(x);
    a.peak()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that skips a sample is caught wherever debug assertions are on; one that
    /// writes them all passes.
    #[test]
    #[cfg(debug_assertions)]
    fn columns_catch_an_unwritten_sample() {
        let fill = |skip: Option<(usize, usize)>| {
            std::panic::catch_unwind(|| {
                // SAFETY: with debug assertions the buffer is filled before `write`, so a writer
                // that skips a sample leaves nothing uninitialised, and the check panics before
                // the lines are taken as written.
                unsafe {
                    Columns::build(3, 1003, |buf, ld| {
                        for r in 0..3 {
                            for i in (0..1003).filter(|&i| Some((r, i)) != skip) {
                                buf[r * ld + i] = MaybeUninit::new((r * 10_000 + i) as f64);
                            }
                        }
                        Ok::<(), ()>(())
                    })
                }
            })
        };
        let c = fill(None).unwrap().unwrap();
        assert!((0..3).all(|r| c.series(r).iter().enumerate().all(|(i, &x)| x == (r * 10_000 + i) as f64)));
        for skip in [(0, 0), (1, 500), (2, 1002)] {
            assert!(fill(Some(skip)).is_err(), "missed the unwritten sample {skip:?}");
        }
    }

    #[test]
    fn rms_and_peak_of_pieces_equal_those_of_the_whole() {
        let x: Vec<f64> = (0..1003).map(|i| ((i * 37) % 101) as f64 - 50.0).collect();
        let want_rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        assert!((rms(&x) - want_rms).abs() < 1e-12 * want_rms);
        assert_eq!(peak(&x), 50.0);
        let mut a = RmsPeak::default();
        for piece in x.chunks(97) {
            a.add(piece);
        }
        assert!((a.rms() - want_rms).abs() < 1e-12 * want_rms);
        assert_eq!(a.peak(), 50.0);
        assert_eq!((rms(&[]), peak(&[])), (0.0, 0.0));
        // A NaN sample does not hide the peak.
        let mut y = x.clone();
        y[5] = f64::NAN;
        assert_eq!(peak(&y), 50.0);
    }

    /// Every copy of the lane sums this CPU runs against the portable one (exact squares and
    /// sums here, so equal), with a NaN and a tail that is not a whole line.
    #[test]
    fn every_path_sums_like_the_portable_one() {
        let mut x: Vec<f64> = (0..1003).map(|i| ((i * 37) % 101) as f64 * 0.5 - 25.0).collect();
        x[9] = f64::NAN;
        let want = lane_sums_portable(&x);
        assert!(want.0[1].is_nan() && !want.1[1].is_nan());
        let same = |a: [f64; 8], b: [f64; 8]| a.iter().zip(&b).all(|(p, q)| p == q || (p.is_nan() && q.is_nan()));
        for path in crate::cpu::paths_under_test("lane sums") {
            let got = lane_sums(path, &x);
            assert!(same(got.0, want.0) && same(got.1, want.1), "{path:?}: {got:?} vs {want:?}");
        }
        // Values whose squares round: the AVX2 copy (multiply, then add) is the portable one
        // bit for bit; only AVX-512 fuses.
        let z: Vec<f64> = (0..1003).map(|i| (i as f64 * 0.7311).sin() * 1.37e-2).collect();
        let want = lane_sums_portable(&z);
        for path in crate::cpu::paths_under_test("lane sums") {
            if path != Path::Avx512 {
                assert_eq!(lane_sums(path, &z), want, "{path:?}");
            }
        }
    }
}
