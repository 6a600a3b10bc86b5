//! Times the nonlinear (piecewise-linear) run of the issue-14 case: the paper's half car with
//! unilateral tyres and seat stops over ISO 8608 class E at 5 m/s, 120 s at 1 kHz, eight
//! accelerations stored; prints the outcome and percentiles of repeated runs.
//!
//! `cargo run --release -p wbv --example profile_nonlinear [RUNS]`

use std::time::Instant;
use wbv::assembly::OutputKind;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::road::RoadSpec;
use wbv::sim::PiecewiseSimulator;
use wbv::{presets, LinearSystem};

fn main() {
    let runs: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(30);
    let speed: f64 = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(5.0);
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let statics = Statics::new(&model, &sys, STANDARD_GRAVITY).unwrap();
    let sim = PiecewiseSimulator::new(&model, &sys, &statics, 1000.0).unwrap();
    let acc: Vec<usize> = sim.output_map().rows_of(OutputKind::Acceleration).collect();
    let spec = RoadSpec::parse("iso8608:E", &Default::default()).unwrap();
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let mut road = spec.road(&model, speed, 120.0).unwrap();
        let t = Instant::now();
        let r = sim.run(&mut road, 120_000, &acc).unwrap();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(r);
    }
    let r = last.unwrap();
    let o = &r.outcome;
    println!("{} switches, {} configurations, {} steps redone", o.switches, o.configurations, o.steps_redone);
    for t in &o.tyres {
        println!("  {}: {} flights, {:.3} s in the air, longest {:.4} s", t.link, t.flights, t.time_in_air_s, t.longest_flight_s);
    }
    for s in &o.stops {
        println!("  {} {:?}: {} impacts, peak force {:.0} N", s.link, s.side, s.impacts, s.peak_force_n);
    }
    times.sort_by(f64::total_cmp);
    let p = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
    println!(
        "120 s at 1 kHz, 8 accelerations: min {:.2} ms, p10 {:.2}, median {:.2}, p90 {:.2} ms ({} runs; the first includes discretising each configuration: {:.2} ms)",
        times[0],
        p(0.1),
        p(0.5),
        p(0.9),
        runs,
        times.last().unwrap()
    );
}
