//! Speed of the exact piecewise-linear simulation (issue 14 target: under 10 ms): the paper's
//! half car with unilateral tyres and ±50 mm seat stops (the preset's assumptions) over an
//! ISO 8608 class E road at 5 m/s, 120 s at 1 kHz, flights and impacts counted; the outputs the
//! outcome reads stored, and every output stored. The seed of the random road decides whether a
//! tyre flies: on the default seed (1) only the seat hits its stops, on seed 5 the rear tyre
//! also leaves the road; the bench prints what happened in each case, so the figure is read
//! beside the number of switches it had to find.
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::hint::black_box;
use wbv::assembly::OutputKind;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::road::{RoadDefaults, RoadInput, RoadSpec};
use wbv::sim::piecewise::PiecewiseSimulator;
use wbv::{presets, LinearSystem};

/// The road sampled once beforehand and replayed: the simulator's own time, without the
/// generation of the random profile (1024 sinusoids per track, timed separately).
struct Replay {
    contacts: usize,
    /// Per contact, every sample of the run and one more: height (m), rate (m/s).
    u: Vec<Vec<f64>>,
    ud: Vec<Vec<f64>>,
}

impl Replay {
    fn record(road: &mut dyn RoadInput, dt: f64, samples: usize) -> Replay {
        let (nc, len) = (road.contacts(), samples + 2);
        let (mut u, mut ud) = (vec![0.0; nc * len], vec![0.0; nc * len]);
        road.fill(0, dt, len, &mut u, &mut ud);
        Replay { contacts: nc, u: u.chunks(len).map(<[f64]>::to_vec).collect(), ud: ud.chunks(len).map(<[f64]>::to_vec).collect() }
    }
}

impl RoadInput for Replay {
    fn contacts(&self) -> usize {
        self.contacts
    }
    fn fill(&mut self, k0: usize, _dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        for j in 0..self.contacts {
            u[j * len..(j + 1) * len].copy_from_slice(&self.u[j][k0..k0 + len]);
            udot[j * len..(j + 1) * len].copy_from_slice(&self.ud[j][k0..k0 + len]);
        }
    }
    fn describe(&self) -> String {
        "a road sampled beforehand".into()
    }
}

const RATE_HZ: f64 = 1000.0;
const DURATION_S: f64 = 120.0;
const SPEED_MPS: f64 = 5.0;

fn half_car_class_e(c: &mut Criterion) {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let statics = Statics::new(&model, &sys, STANDARD_GRAVITY).unwrap();
    let sim = PiecewiseSimulator::new(&model, &sys, &statics, RATE_HZ).unwrap();
    let map = sim.output_map();
    let all: Vec<usize> = (0..map.names.len()).collect();
    // What the run's outcome reads: every DOF's acceleration, the tyres' forces and the seat
    // link's deflection and force.
    let mut read: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
    read.extend(["front_tyre", "rear_tyre", "seat-body"].iter().filter_map(|n| map.row(n, OutputKind::Force)));
    read.extend(map.row("seat-body", OutputKind::Deflection));
    let samples = (DURATION_S * RATE_HZ).round() as usize;
    let mut g = c.benchmark_group("nonlinear half car, class E at 5 m/s, 120 s at 1 kHz");
    g.sample_size(10);
    for spec_text in ["iso8608:E", "iso8608:E,seed=5"] {
        let spec = RoadSpec::parse(spec_text, &RoadDefaults::default()).unwrap();
        let road = || spec.road(&model, SPEED_MPS, DURATION_S).unwrap();
        let o = sim.run(&mut road(), samples, &all).unwrap().outcome;
        let flights: usize = o.tyres.iter().map(|t| t.flights).sum();
        let impacts: usize = o.stops.iter().map(|s| s.impacts).sum();
        eprintln!(
            "{spec_text}: {flights} tyre flights, {impacts} stop impacts, {} switches, {} configurations, {} steps redone",
            o.switches, o.configurations, o.steps_redone
        );
        let replay = Replay::record(&mut road(), 1.0 / RATE_HZ, samples);
        let again = sim.run(&mut replay_clone(&replay), samples, &all).unwrap().outcome;
        assert_eq!((again.switches, again.configurations), (o.switches, o.configurations), "the replayed road is the road");
        g.bench_function(format!("{spec_text}, road sampled beforehand: accelerations, tyre forces, seat travel stored ({} outputs)", read.len()), |b| {
            b.iter_batched(|| replay_clone(&replay), |mut r| black_box(sim.run(&mut r, samples, &read).unwrap()), BatchSize::LargeInput)
        });
        g.bench_function(format!("{spec_text}, road sampled beforehand: all {} outputs stored", all.len()), |b| {
            b.iter_batched(|| replay_clone(&replay), |mut r| black_box(sim.run(&mut r, samples, &all).unwrap()), BatchSize::LargeInput)
        });
        if spec_text == "iso8608:E" {
            // The linear run of the same outputs over the same replayed road, for scale.
            let lin = wbv::sim::Simulator::new(&sys, RATE_HZ);
            g.bench_function(format!("{spec_text}, road sampled beforehand: LINEAR run, same {} outputs", read.len()), |b| {
                b.iter_batched(|| replay_clone(&replay), |mut r| black_box(lin.run(&mut r, samples, &read).unwrap()), BatchSize::LargeInput)
            });
        }
        g.bench_function(format!("{spec_text}, road generated during the run (1024 sinusoids per track): {} outputs stored", read.len()), |b| {
            b.iter_batched(road, |mut r| black_box(sim.run(&mut r, samples, &read).unwrap()), BatchSize::SmallInput)
        });
    }
    g.finish();
}

fn replay_clone(r: &Replay) -> Replay {
    Replay { contacts: r.contacts, u: r.u.clone(), ud: r.ud.clone() }
}

criterion_group!(benches, half_car_class_e);
criterion_main!(benches);
