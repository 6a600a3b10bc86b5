//! Kernel throughput: Wk biquad cascade + a_w / VDV / peak / running-r.m.s. accumulation; and
//! the CSV reader alone on a 30-minute three-axis 1 kHz record (about 72 MB, t,x,y,z).
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wbv_iso2631::record::{CsvOptions, CsvRecord, RecordSource};
use wbv_iso2631::{DigitalWeighting, MetricsAccumulator, Weighting};

#[path = "../examples/big_record.rs"]
#[allow(dead_code)]
mod big_record;

fn kernel(c: &mut Criterion) {
    let fs = 1000.0;
    let n = 1 << 22; // 4.2 M samples (70 min at 1 kHz)
                     // Deterministic broadband-ish input without a dependency: sum of incommensurate sines.
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (2.0 * t).sin() + 0.5 * (13.7 * t).sin() + 0.2 * (91.3 * t).sin()
        })
        .collect();
    let mut g = c.benchmark_group("assess");
    g.throughput(Throughput::Elements(n as u64));
    // The design (a few hundred microseconds of match-frequency search) is done once, as a
    // measurement does; the loop measures the per-sample kernel.
    let designed = DigitalWeighting::new(Weighting::Wk, fs).expect("rate supported");
    g.bench_function("wk_filter_plus_metrics", |b| {
        b.iter(|| {
            let mut f = designed.clone();
            let mut acc = MetricsAccumulator::new(fs);
            let mut buf = vec![0.0; 4096];
            for chunk in x.chunks(4096) {
                let out = &mut buf[..chunk.len()];
                f.filter_block(chunk, out);
                acc.push_block(out);
            }
            black_box(acc.finish().expect("long record"))
        })
    });
    g.finish();
}

/// Opening and streaming the whole record in blocks of 4096 samples, as `wbv assess` does,
/// with every finding computed. The file is written once (to the temporary folder) and read
/// from the page cache, so this measures parsing, not the disk.
fn csv_reader(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("big.csv");
    let bytes = big_record::write_record(&path, 30.0, 1000.0).expect("write the record");
    let mut g = c.benchmark_group("record");
    g.throughput(Throughput::Bytes(bytes));
    g.sample_size(10);
    g.bench_function("csv_30min_3axis_1khz", |b| {
        b.iter(|| {
            let mut r = CsvRecord::open(&path, &CsvOptions::default()).expect("valid record");
            let mut bufs = vec![Vec::with_capacity(4096); r.axes().len()];
            let mut n = 0usize;
            let mut sum = 0.0;
            loop {
                let k = r.next_block(&mut bufs, 4096).expect("valid record");
                if k == 0 {
                    break;
                }
                n += k;
                sum += bufs[2][k - 1];
            }
            assert_eq!(n, 1_800_000);
            black_box((sum, r.findings().len()))
        })
    });
    g.finish();
}

criterion_group!(benches, kernel, csv_reader);
criterion_main!(benches);
