//! Speed of the seat test (issue 16): one class's SEAT value by the frequency domain (target
//! under 1 ms) and three 60 s time runs (target under 20 ms), for the paper's seat with the
//! light person as a rigid mass; the time runs also with the seat's end-stops (piecewise-linear).
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wbv::seat_test::{seat_by_frequency, seat_by_time_runs, FrequencyPlan, InputClass, Occupant, RunOptions, TestRig};

fn rig(stops: bool) -> TestRig {
    let mut seat = wbv::presets::load("saravanan-seat", &[]).unwrap();
    if !stops {
        for l in &mut seat.links {
            l.stops = None;
        }
    }
    TestRig::new(&seat, "saravanan-seat", 55.0, &Occupant::Rigid).unwrap()
}

fn frequency(c: &mut Criterion) {
    let r = rig(false);
    c.bench_function("SEAT by the frequency domain, AG2, plan included (1201 frequencies)", |b| {
        b.iter(|| black_box(seat_by_frequency(&r, InputClass::Ag2).unwrap().seat))
    });
    let plan = FrequencyPlan::new(InputClass::Ag2);
    c.bench_function("SEAT by the frequency domain, AG2, plan prepared", |b| b.iter(|| black_box(plan.seat(&r).unwrap().seat)));
}

fn time_runs(c: &mut Criterion) {
    let opts = RunOptions { runs: 3, duration_s: 60.0, seed: 1, rate_hz: None, spectra: false };
    for (label, stops) in [("linear seat", false), ("seat with end-stops (piecewise-linear)", true)] {
        let r = rig(stops);
        c.bench_function(&format!("SEAT by three 60 s time runs at 500 Hz, AG2, {label}"), |b| {
            b.iter(|| black_box(seat_by_time_runs(&r, InputClass::Ag2, &opts).unwrap().mean))
        });
    }
    let r = rig(false);
    let with = RunOptions { spectra: true, ..opts };
    c.bench_function("SEAT by three 60 s time runs at 500 Hz, AG2, linear seat, with the first run's spectra (as the CLI)", |b| {
        b.iter(|| black_box(seat_by_time_runs(&r, InputClass::Ag2, &with).unwrap().mean))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = frequency, time_runs
}
criterion_main!(benches);
