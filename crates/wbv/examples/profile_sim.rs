//! Where the time of one 120 s half-car run goes (a developer's probe; criterion has the figures).
use std::time::Instant;
use wbv::road::{RoadInput, SineRoad, SineSpec};
fn main() {
    let model = wbv::presets::load("saravanan-half-car", &[]).unwrap();
    let sys = wbv::LinearSystem::assemble(&model).unwrap();
    let sim = wbv::sim::Simulator::new(&sys, 1000.0);
    let acc: Vec<usize> = sim.output_map().rows_of(wbv::assembly::OutputKind::Acceleration).collect();
    let n = 120_000;
    let mut best = [f64::MAX; 4];
    for _ in 0..30 {
        for (b, rows) in best.iter_mut().zip([&acc[..], &[][..]]) {
            let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
            let t = Instant::now();
            let r = sim.run(&mut road, n, rows).unwrap();
            let s: f64 = (0..rows.len()).map(|i| r.stats(i).rms() + r.stats(i).peak()).sum();
            std::hint::black_box((&r, s));
            *b = b.min(t.elapsed().as_secs_f64() * 1e3);
        }
        let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
        let t = Instant::now();
        let mut acc_sum = 0.0;
        sim.run_blocks(&mut road, n, &acc, &mut |_, len, blk| acc_sum += blk[len - 1]).unwrap();
        std::hint::black_box(acc_sum);
        best[2] = best[2].min(t.elapsed().as_secs_f64() * 1e3);
        // The road alone, in the simulator's blocks.
        let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
        let (mut u, mut ud) = (vec![0.0; 2 * 257], vec![0.0; 2 * 257]);
        let t = Instant::now();
        for k0 in (0..n).step_by(256) {
            road.fill(k0, 1e-3, 257, &mut u, &mut ud);
            std::hint::black_box(&u);
        }
        best[3] = best[3].min(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "best of 30: 8 accelerations stored, r.m.s. and peak {:.3} ms, stepping only {:.3} ms, 8 accelerations streamed {:.3} ms, road alone {:.3} ms",
        best[0], best[1], best[2], best[3]
    );
}
