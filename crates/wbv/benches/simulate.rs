//! Speed of the time simulation: the paper's 8-DOF half car, 120 s at 1 kHz (issue 2 target:
//! under 2 ms with outputs), and 1 h of simulated time to show it is linear in duration.
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use wbv::assembly::OutputKind;
use wbv::road::{SineRoad, SineSpec};
use wbv::sim::{RmsPeak, Simulator, BLOCK_LEN};
use wbv::{presets, LinearSystem};

fn half_car(c: &mut Criterion) {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let rate = 1000.0;
    c.bench_function("discretise half car (expm + modes) at 1 kHz", |b| b.iter(|| black_box(Simulator::new(&sys, rate))));
    let sim = Simulator::new(&sys, rate);
    let all: Vec<usize> = (0..sim.output_map().names.len()).collect();
    let acc: Vec<usize> = sim.output_map().rows_of(OutputKind::Acceleration).collect();
    let mut g = c.benchmark_group("simulate half car 1 kHz");
    g.sample_size(20);
    let samples = (120.0 * rate) as usize;
    g.bench_function("120 s, 8 DOF accelerations stored, r.m.s. and peak", |b| {
        b.iter(|| {
            let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
            let r = sim.run(&mut road, samples, &acc).unwrap();
            let s: f64 = (0..acc.len()).map(|i| r.stats(i).rms() + r.stats(i).peak()).sum();
            black_box((r, s))
        })
    });
    g.bench_function(format!("120 s, all {} outputs stored (disp., vel., accel., link deflection, force, seat axes)", all.len()), |b| {
        b.iter(|| {
            let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
            black_box(sim.run(&mut road, samples, &all).unwrap())
        })
    });
    // Linear in duration: stream the same outputs through r.m.s./peak accumulators, constant memory.
    for secs in [120.0, 3600.0] {
        let n = (secs * rate) as usize;
        g.bench_with_input(BenchmarkId::new("streamed 8 DOF accelerations, r.m.s. and peak", format!("{secs} s")), &n, |b, &n| {
            b.iter(|| {
                let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
                let mut stats = vec![RmsPeak::default(); acc.len()];
                sim.run_blocks(&mut road, n, &acc, &mut |_, len, block| {
                    for (r, s) in stats.iter_mut().enumerate() {
                        s.add(&block[r * BLOCK_LEN..r * BLOCK_LEN + len]);
                    }
                })
                .unwrap();
                black_box(stats)
            })
        });
    }
    g.finish();
}

/// The tractor (13 DOF, links along x, y, z) over the paper's sine on its four contacts: its
/// seat's three axes stored (issue 13 target: under 5 ms). A random road's generation (1024
/// sinusoids per track) costs more than the simulation and is left out, as for the half car.
fn tractor(c: &mut Criterion) {
    let model = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let rate = 1000.0;
    let sim = Simulator::new(&sys, rate);
    let axes: Vec<usize> = sim.output_map().seat_axes().into_iter().map(|(_, r)| r).collect();
    assert_eq!(axes.len(), 3);
    let mut g = c.benchmark_group("simulate tractor 1 kHz");
    g.sample_size(20);
    let samples = (120.0 * rate) as usize;
    g.bench_function("120 s, seat x, y, z stored", |b| {
        b.iter(|| {
            let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
            black_box(sim.run(&mut road, samples, &axes).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, half_car, tractor);
criterion_main!(benches);
