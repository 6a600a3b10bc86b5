//! Where the time of one 120 s half-car run goes (a developer's probe; criterion has the figures).
use std::time::Instant;
use wbv::road::{SineRoad, SineSpec};
fn main() {
    let model = wbv::presets::load("saravanan-half-car", &[]).unwrap();
    let sys = wbv::LinearSystem::assemble(&model).unwrap();
    let sim = wbv::sim::Simulator::new(&sys, 1000.0);
    let acc: Vec<usize> = sim.output_map().rows_of(wbv::assembly::OutputKind::Acceleration).collect();
    let n = 120_000;
    let mut best = [f64::MAX; 3];
    for _ in 0..30 {
        for (b, rows) in best.iter_mut().zip([&acc[..], &[][..]]) {
            let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
            let t = Instant::now();
            let r = sim.run(&mut road, n, rows).unwrap();
            std::hint::black_box(&r);
            *b = b.min(t.elapsed().as_secs_f64() * 1e3);
        }
        let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
        let t = Instant::now();
        let mut acc_sum = 0.0;
        sim.run_blocks(&mut road, n, &acc, &mut |_, len, blk| acc_sum += blk[len - 1]).unwrap();
        std::hint::black_box(acc_sum);
        best[2] = best[2].min(t.elapsed().as_secs_f64() * 1e3);
    }
    println!("best of 30: 8 accelerations stored {:.3} ms, stepping only {:.3} ms, 8 accelerations streamed {:.3} ms", best[0], best[1], best[2]);
}
