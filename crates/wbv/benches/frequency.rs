//! Speed of the frequency-domain fast paths: the frequency response at 1000 frequencies (target
//! under 1 ms) for the paper's 8-DOF half car and a synthetic 12-DOF full car, and one
//! random-road evaluation by the Lyapunov equation (target under 2 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wbv::assembly::OutputKind;
use wbv::freq::frf::{log_grid, FrfEvaluator};
use wbv::freq::random::{random_response_integral, random_response_lyapunov, DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum, TrackCorrelation};
use wbv::freq::C64;
use wbv::model::{parse_model, ModelSource};
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::{presets, LinearSystem, Model};

/// The half car's occupant and seat on a body with heave, pitch and roll and four wheels
/// (PRESETS.md §2 numbers): 12 DOF, 4 contacts.
const FULL_CAR: &str = r#"
[model]
name = "synthetic-full-car"
seat = "seat"
[[body]]
name = "head"
mass = 4.17
[[body]]
name = "upper_torso"
mass = 15.0
[[body]]
name = "viscera"
mass = 5.15
[[body]]
name = "lower_torso"
mass = 36.0
[[body]]
name = "seat"
mass = 4.537
[[body]]
name = "body"
mass = 1794.0
pitch_inertia = 3443.05
roll_inertia = 760.0
[[body]]
name = "fl"
mass = 43.575
[[body]]
name = "fr"
mass = 43.575
[[body]]
name = "rl"
mass = 70.2
[[body]]
name = "rr"
mass = 70.2
[[contact]]
name = "front_left"
x = 1.146
track = "left"
[[contact]]
name = "front_right"
x = 1.146
track = "right"
[[contact]]
name = "rear_left"
x = -0.764
track = "left"
[[contact]]
name = "rear_right"
x = -0.764
track = "right"
[[link]]
upper = "head"
lower = "upper_torso"
k = 134400.0
c = 250.0
[[link]]
upper = "upper_torso"
lower = "viscera"
k = 10000.0
c = 200.0
[[link]]
upper = "upper_torso"
lower = "lower_torso"
k = 192000.0
c = 909.1
[[link]]
upper = "viscera"
lower = "lower_torso"
k = 20000.0
c = 330.0
[[link]]
upper = "lower_torso"
lower = "seat"
k = 49340.0
c = 2475.0
[[link]]
upper = "seat"
lower = "body"
lower_at = { x = -0.3, y = 0.0 }
k = 2943.0
c = 184.8
[[link]]
upper = "body"
lower = "fl"
upper_at = { x = 1.146, y = 0.785 }
k = 33412.2
c = 595.0
[[link]]
upper = "body"
lower = "fr"
upper_at = { x = 1.146, y = -0.785 }
k = 33412.2
c = 595.0
[[link]]
upper = "body"
lower = "rl"
upper_at = { x = -0.764, y = 0.985 }
k = 9307.5
c = 500.0
[[link]]
upper = "body"
lower = "rr"
upper_at = { x = -0.764, y = -0.985 }
k = 9307.5
c = 500.0
[[link]]
upper = "fl"
lower = "front_left"
k = 50557.5
[[link]]
upper = "fr"
lower = "front_right"
k = 50557.5
[[link]]
upper = "rl"
lower = "rear_left"
k = 50557.5
[[link]]
upper = "rr"
lower = "rear_right"
k = 50557.5
"#;

fn full_car() -> Model {
    parse_model(&ModelSource { name: "bench".into(), text: FULL_CAR.into() }, &[]).unwrap()
}

fn frf(c: &mut Criterion) {
    let f = log_grid(0.1, 100.0, 1000).unwrap();
    let half = presets::load("saravanan-half-car", &[]).unwrap();
    for (label, model) in [("8-DOF half car", half), ("12-DOF synthetic full car", full_car())] {
        let sys = LinearSystem::assemble(&model).unwrap();
        assert!(sys.n() == 8 || sys.n() == 12);
        let map = sys.outputs();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
        let mut ev = FrfEvaluator::new(&sys, &map, &rows);
        let mut h = vec![C64::new(0.0, 0.0); rows.len() * sys.contacts.len()];
        c.bench_function(&format!("FRF of every DOF acceleration from every contact, 1000 frequencies, {label}"), |b| {
            b.iter(|| {
                let mut s = 0.0;
                for &fk in &f {
                    ev.eval(2.0 * std::f64::consts::PI * fk, &mut h).unwrap();
                    s += h[0].re;
                }
                black_box(s)
            })
        });
    }
}

fn random(c: &mut Criterion) {
    for (label, model, tracks) in [
        ("8-DOF half car", presets::load("saravanan-half-car", &[]).unwrap(), TrackCorrelation::Identical),
        ("12-DOF synthetic full car, independent tracks", full_car(), TrackCorrelation::Independent),
    ] {
        let sys = LinearSystem::assemble(&model).unwrap();
        let map = sys.outputs();
        let seat = map.row("seat", OutputKind::Acceleration).unwrap();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
        let road = RandomRoad { profile: Iso8608::class(RoadClass::C), speed_mps: 5.0, tracks, spectrum: RoadSpectrum::FirstOrder };
        let geom = RoadGeometry::new(&model, 5.0).unwrap();
        for order in [4, 6] {
            c.bench_function(&format!("random road by Lyapunov (build + solve), Padé {order}, all DOF accelerations + seat Wk, {label}"), |b| {
                b.iter(|| black_box(random_response_lyapunov(&sys, &map, &rows, Some(seat), road, &geom, order).unwrap()))
            });
        }
        let grid = FrequencyGrid::default_for(&road, &sys);
        c.bench_function(&format!("random road by frequency integral (default grid), all DOF accelerations + seat Wk, {label}"), |b| {
            b.iter(|| black_box(random_response_integral(&sys, &map, &rows, Some(seat), road, geom.clone(), DelayModel::Exact, grid).unwrap()))
        });
    }
}

criterion_group!(benches, frf, random);
criterion_main!(benches);
