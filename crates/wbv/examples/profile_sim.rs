use std::time::Instant;
use wbv::road::{RoadInput, SineRoad, SineSpec};
fn main() {
    let model = wbv::presets::load("saravanan-half-car", &[]).unwrap();
    let sys = wbv::LinearSystem::assemble(&model).unwrap();
    let sim = wbv::sim::Simulator::new(&sys, 1000.0);
    let acc: Vec<usize> = sim.output_map().rows_of(wbv::assembly::OutputKind::Acceleration).collect();
    let n = 120_000;
    for _ in 0..3 {
        let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
        let t = Instant::now();
        let (mut u, mut ud) = (vec![0.0; 2 * 1025], vec![0.0; 2 * 1025]);
        let mut k0 = 0; while k0 < n { road.fill(k0, 1e-3, 1025, &mut u, &mut ud); std::hint::black_box(&u); std::hint::black_box(&ud); k0 += 1024; }
        let t_road = t.elapsed();
        let t = Instant::now();
        let r = sim.run(&mut road, n, &acc).unwrap();
        let t_all = t.elapsed();
        let t = Instant::now();
        let r0 = sim.run(&mut road, n, &[]).unwrap();
        let t_none = t.elapsed();
        println!("road {:?}  run(8 acc) {:?}  run(0 rows) {:?} {}", t_road, t_all, t_none, r.samples + r0.samples);
    }
}
