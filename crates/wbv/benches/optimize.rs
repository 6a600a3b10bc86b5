//! Speed of the optimiser: a GA with population 100 over 100 generations (10 100 evaluations)
//! on a random-road objective, the paper's 12-DOF full car (saravanan-full-car) over an ISO
//! 8608 class C road with independent tracks at 4 m/s, seat a_w by the frequency integral
//! (100 points per decade) with a seat travel constraint. Target: under 2 s on two cores.
//! Also one candidate evaluation alone.
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::sync::atomic::AtomicBool;
use wbv::optimize::{self, parse_spec};

const SPEC: &str = r#"
model = "saravanan-full-car"
[[scenario]]
road = "iso8608:C,tracks=independent"
speed = 4.0
[[variable]]
path = "seat-body.k"
min = 1000.0
max = 30000.0
log = true
[[variable]]
path = "seat-body.c"
min = 50.0
max = 3000.0
log = true
[[variable]]
path = "body-front_left_wheel.c"
min = 300.0
max = 8000.0
log = true
[[variable]]
path = "body-rear_left_wheel.c"
min = 300.0
max = 8000.0
log = true
[[objective]]
metric = "seat_aw"
[[constraint]]
metric = "seat_travel_rms"
max = 0.025
[algorithm]
kind = "ga"
population = 100
generations = 100
seed = 1
threads = 2
"#;

fn bench(c: &mut Criterion) {
    let full = parse_spec("bench.toml", SPEC, None).unwrap();
    // The same problem on the 8-DOF half car (its suspension links are named differently).
    let half_text =
        SPEC.replace("saravanan-full-car", "saravanan-half-car").replace("body-front_left_wheel", "body-front_wheel").replace("body-rear_left_wheel", "body-rear_wheel");
    let half = parse_spec("bench.toml", &half_text, None).unwrap();
    for (name, spec) in [("full car", &full), ("half car", &half)] {
        let ev = optimize::Evaluator::new(spec).unwrap();
        let values = ev.baseline_values();
        c.bench_function(&format!("optimize: one {name} random-road evaluation"), |b| b.iter(|| black_box(optimize::evaluate(spec, &ev, black_box(&values)).unwrap())));
        // Where the time goes: the candidate model and its matrices alone.
        c.bench_function(&format!("optimize: {name} candidate model + assembly"), |b| {
            b.iter(|| {
                let m = ev.model_at(black_box(&values));
                let sys = wbv::LinearSystem::assemble(&m).unwrap();
                black_box(sys.outputs())
            })
        });
    }
    let mut g = c.benchmark_group("optimize");
    g.sample_size(10);
    for (name, spec) in [("full car", &full), ("half car", &half)] {
        g.bench_function(format!("ga 100 x 100, {name}, ISO 8608 C, 2 threads"), |b| {
            b.iter(|| black_box(optimize::optimize(spec, &AtomicBool::new(false), &mut |_| {}).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
