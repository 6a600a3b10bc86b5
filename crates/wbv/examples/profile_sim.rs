//! Where the time of one 120 s half-car run goes, and how it spreads (a developer's probe;
//! criterion has the figures). The spread matters on a shared VM: the same binary runs in fast
//! and slow phases of the host, a few hundred milliseconds each.
use std::time::Instant;
use wbv::road::{RoadInput, SineRoad, SineSpec};

fn main() {
    let model = wbv::presets::load("saravanan-half-car", &[]).unwrap();
    let sys = wbv::LinearSystem::assemble(&model).unwrap();
    let sim = wbv::sim::Simulator::new(&sys, 1000.0);
    let acc: Vec<usize> = sim.output_map().rows_of(wbv::assembly::OutputKind::Acceleration).collect();
    let n = 120_000;
    let road = || SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
    let timed = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1e3
    };
    let (mut stored, mut stepping, mut streamed, mut road_only) = (vec![], vec![], vec![], vec![]);
    for _ in 0..300 {
        stored.push(timed(&mut || {
            let r = sim.run(&mut road(), n, &acc).unwrap();
            let s: f64 = (0..acc.len()).map(|i| r.stats(i).rms() + r.stats(i).peak()).sum();
            std::hint::black_box((&r, s));
        }));
        stepping.push(timed(&mut || {
            std::hint::black_box(sim.run(&mut road(), n, &[]).unwrap());
        }));
        streamed.push(timed(&mut || {
            let mut last = 0.0;
            sim.run_blocks(&mut road(), n, &acc, &mut |_, len, blk| last += blk[len - 1]).unwrap();
            std::hint::black_box(last);
        }));
        road_only.push(timed(&mut || {
            // The road alone, in the simulator's blocks.
            let mut r = road();
            let (mut u, mut ud) = (vec![0.0; 2 * 257], vec![0.0; 2 * 257]);
            for k0 in (0..n).step_by(256) {
                r.fill(k0, 1e-3, 257, &mut u, &mut ud);
                std::hint::black_box(&u);
            }
        }));
    }
    println!("ms per 120 s run, 300 runs: p10 / median / p90 / mean");
    for (what, mut t) in
        [("8 accelerations stored, r.m.s. and peak", stored), ("stepping only", stepping), ("8 accelerations streamed", streamed), ("road alone", road_only)]
    {
        let mean = t.iter().sum::<f64>() / t.len() as f64;
        t.sort_by(f64::total_cmp);
        println!("  {what:40} {:.3} / {:.3} / {:.3} / {mean:.3}", t[30], t[150], t[270]);
    }
}
