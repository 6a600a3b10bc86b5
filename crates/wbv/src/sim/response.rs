//! Sampled outputs of a run, one series per output, with their names and SI units.

use crate::assembly::OutputKind;
use crate::cpu::{selected_path, Path};

/// Samples per cache line.
const LINE: usize = 8;

/// Equal-length series stored one after another, each starting on a cache line (its stride
/// rounded up to whole lines) where the allocator allows, so that the fused pass can write them
/// a line at a time with streaming stores, which skip reading the old contents.
#[derive(Debug, Clone)]
pub(crate) struct Columns {
    /// Series r at `data[start + r·ld..][..samples]`.
    data: Vec<f64>,
    /// Samples before the first cache line boundary (0 when not known: then no streaming).
    start: usize,
    /// Stride between series, samples (a multiple of LINE).
    ld: usize,
    samples: usize,
}

impl Columns {
    /// Makes room for `series` series of `samples` each and has `write(buf, ld)` fill them:
    /// series r at `buf[r·ld..r·ld + samples]`.
    pub(crate) fn build<E>(series: usize, samples: usize, write: impl FnOnce(&mut [f64], usize) -> Result<(), E>) -> Result<Columns, E> {
        let ld = samples.div_ceil(LINE) * LINE;
        // Zeroed by the allocator: a large result comes as fresh pages, which the system
        // hands out zeroed anyway, so this costs no pass over memory of its own. One line
        // more, to start on a line boundary whatever the allocator's alignment.
        let mut data = vec![0.0; series * ld + LINE];
        let start = match data.as_ptr().align_offset(64) {
            k if k < LINE => k,
            _ => 0,
        };
        write(&mut data[start..start + series * ld], ld)?;
        Ok(Columns { data, start, ld, samples })
    }

    /// Series r.
    fn series(&self, r: usize) -> &[f64] {
        &self.data[self.start + r * self.ld..][..self.samples]
    }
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
        self.sum_sq += sq.iter().sum::<f64>();
        self.peak = pk.iter().fold(self.peak, |m, &p| m.max(p));
        self.n += x.len();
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

    /// Series read back as written, each on a cache line boundary (what lets the fused pass
    /// stream them).
    #[test]
    fn columns_start_on_cache_lines() {
        let c = Columns::build(3, 1003, |buf, ld| {
            assert_eq!(ld, 1008);
            for r in 0..3 {
                for i in 0..1003 {
                    buf[r * ld + i] = (r * 10_000 + i) as f64;
                }
            }
            Ok::<(), ()>(())
        })
        .unwrap();
        for r in 0..3 {
            let s = c.series(r);
            assert!((s.as_ptr() as usize).is_multiple_of(64), "series {r} not on a line");
            assert!(s.iter().enumerate().all(|(i, &x)| x == (r * 10_000 + i) as f64), "series {r}");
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
    }
}
