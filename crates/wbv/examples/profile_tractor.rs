//! Where the time of one 120 s tractor run goes, and whether it steps modally (a developer's
//! probe; criterion has the figures). Arguments are `--set` overrides, e.g. `front_pivot_lateral.k=5e5`.
use std::time::Instant;
use wbv::road::{RoadInput, SineRoad, SineSpec};

fn main() {
    let sets: Vec<String> = std::env::args().skip(1).collect();
    let model = wbv::presets::load("saravanan-tractor", &sets).unwrap();
    let sys = wbv::LinearSystem::assemble(&model).unwrap();
    let sim = wbv::sim::Simulator::new(&sys, 1000.0);
    println!("modal: {}", sim.is_modal());
    let axes: Vec<usize> = sim.output_map().seat_axes().into_iter().map(|(_, r)| r).collect();
    let n = 120_000;
    let road = || SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
    let best = |f: &mut dyn FnMut()| {
        (0..10)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .fold(f64::INFINITY, f64::min)
    };
    let all = best(&mut || {
        std::hint::black_box(sim.run(&mut road(), n, &axes).unwrap());
    });
    let road_only = best(&mut || {
        let mut r = road();
        let (mut u, mut ud) = (vec![0.0; 4 * 257], vec![0.0; 4 * 257]);
        for k in (0..n).step_by(256) {
            r.fill(k, 1e-3, 257, &mut u, &mut ud);
        }
        std::hint::black_box(&u);
    });
    println!("best of 10: run with 3 seat axes {all:.2} ms, road only {road_only:.2} ms");
}
