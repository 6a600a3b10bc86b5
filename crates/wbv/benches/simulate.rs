//! Speed of the time simulation: the paper's 8-DOF half car, 120 s at 1 kHz (issue 2 target:
//! under 2 ms with outputs), and 1 h of simulated time to show it is linear in duration.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use wbv::assembly::OutputKind;
use wbv::road::{SineRoad, SineSpec};
use wbv::sim::{peak, rms, Simulator};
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
    for (label, secs) in [("120 s", 120.0), ("3600 s", 3600.0)] {
        let samples = (secs * rate) as usize;
        g.bench_with_input(BenchmarkId::new("accelerations of 8 DOFs + r.m.s./peak", label), &samples, |b, &n| {
            b.iter(|| {
                let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
                let r = sim.run(&mut road, n, &acc).unwrap();
                let s: f64 = (0..acc.len()).map(|i| rms(r.series(i)) + peak(r.series(i))).sum();
                black_box(s)
            })
        });
        if secs <= 120.0 {
            g.bench_with_input(BenchmarkId::new("all 44 outputs (disp., vel., accel., link deflection and force)", label), &samples, |b, &n| {
                b.iter(|| {
                    let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
                    black_box(sim.run(&mut road, n, &all).unwrap())
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, half_car);
criterion_main!(benches);
