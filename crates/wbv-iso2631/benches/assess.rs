//! Kernel throughput: Wk biquad cascade + a_w / VDV / peak / running-r.m.s. accumulation.
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wbv_iso2631::{DigitalWeighting, MetricsAccumulator, Weighting};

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

criterion_group!(benches, kernel);
criterion_main!(benches);
