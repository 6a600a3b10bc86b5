//! Speed of the frequency-domain fast paths: the frequency response at 1000 frequencies (target
//! under 1 ms) for the paper's 8-DOF half car and the paper's 12-DOF full car, and one
//! random-road evaluation by the Lyapunov equation (target under 2 ms).
// A benchmark is no public API, and criterion_group! defines a public function without docs.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wbv::assembly::OutputKind;
use wbv::freq::frf::{log_grid, FrfEvaluator};
use wbv::freq::random::{
    random_response_integral, random_response_lyapunov, DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum, TrackCorrelation, WeightedRow,
};
use wbv::freq::C64;
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::{presets, LinearSystem};

fn frf(c: &mut Criterion) {
    let f = log_grid(0.1, 100.0, 1000).unwrap();
    let half = presets::load("saravanan-half-car", &[]).unwrap();
    for (label, model) in [("8-DOF half car", half), ("12-DOF full car (saravanan-full-car)", presets::load("saravanan-full-car", &[]).unwrap())] {
        let sys = LinearSystem::assemble(&model).unwrap();
        assert!(sys.n() == 8 || sys.n() == 12);
        let map = sys.outputs();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
        let mut ev = FrfEvaluator::new(&sys, &map, &rows);
        let mut h = vec![C64::new(0.0, 0.0); f.len() * rows.len() * sys.contacts.len()];
        c.bench_function(&format!("FRF of every DOF acceleration from every contact, 1000 frequencies, {label}"), |b| {
            b.iter(|| {
                let omegas: Vec<f64> = f.iter().map(|fk| 2.0 * std::f64::consts::PI * fk).collect();
                ev.eval_many(&omegas, &mut h).unwrap();
                black_box(h[0].re)
            })
        });
    }
}

fn random(c: &mut Criterion) {
    for (label, model, tracks) in [
        ("8-DOF half car", presets::load("saravanan-half-car", &[]).unwrap(), TrackCorrelation::Identical),
        ("12-DOF full car (saravanan-full-car), independent tracks", presets::load("saravanan-full-car", &[]).unwrap(), TrackCorrelation::Independent),
    ] {
        let sys = LinearSystem::assemble(&model).unwrap();
        let map = sys.outputs();
        let seat = map.row("seat", OutputKind::Acceleration).unwrap();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
        let road = RandomRoad { profile: Iso8608::class(RoadClass::C), speed_mps: 5.0, tracks, spectrum: RoadSpectrum::FirstOrder };
        let geom = RoadGeometry::new(&model, 5.0).unwrap();
        for order in [4, 6] {
            c.bench_function(&format!("random road by Lyapunov (build + solve), Padé {order}, all DOF accelerations + seat Wk, {label}"), |b| {
                b.iter(|| black_box(random_response_lyapunov(&sys, &map, &rows, &[WeightedRow::wk(seat)], road, &geom, order).unwrap()))
            });
        }
        let grid = FrequencyGrid::default_for(&road, &sys);
        c.bench_function(&format!("random road by frequency integral (default grid), all DOF accelerations + seat Wk, {label}"), |b| {
            b.iter(|| black_box(random_response_integral(&sys, &map, &rows, &[WeightedRow::wk(seat)], road, geom.clone(), DelayModel::Exact, grid).unwrap()))
        });
    }
}

/// The tractor's three seat axes on a random road (issue 13 target: under 3 ms): the seat's x, y
/// (Wd) and z (Wk) weighted r.m.s. by the frequency integral (the optimiser's evaluator) and by
/// the Lyapunov equation.
fn tractor(c: &mut Criterion) {
    let model = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let map = sys.outputs();
    let axes = wbv::seat_axes::seat_axes(&sys, &map);
    let weighted: Vec<WeightedRow> = axes.iter().map(|a| a.weighted()).collect();
    let rows: Vec<usize> = axes.iter().map(|a| a.row).collect();
    let road = RandomRoad { profile: Iso8608::class(RoadClass::D), speed_mps: 3.0, tracks: TrackCorrelation::Independent, spectrum: RoadSpectrum::FirstOrder };
    let geom = RoadGeometry::new(&model, 3.0).unwrap();
    let grid = FrequencyGrid::default_for(&road, &sys);
    c.bench_function("tractor 3 seat axes (Wd Wd Wk), random road, integral", |b| {
        b.iter(|| black_box(random_response_integral(&sys, &map, &rows, &weighted, road, geom.clone(), DelayModel::Exact, grid).unwrap()))
    });
    c.bench_function("tractor 3 seat axes (Wd Wd Wk), random road, Lyapunov Pade 4", |b| {
        b.iter(|| black_box(random_response_lyapunov(&sys, &map, &rows, &weighted, road, &geom, 4).unwrap()))
    });
}

criterion_group!(benches, frf, random, tractor);
criterion_main!(benches);
