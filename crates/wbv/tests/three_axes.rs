//! Models in three dimensions (docs/models.md §9–10): links along x, y and z, points with a
//! height, the seat surface's x, y, z accelerations as a seat-pad accelerometer reads them, the
//! tractor preset, and the bad inputs of each, each against a hand calculation.

use approx::assert_relative_eq;
use nalgebra::DVector;
use wbv::assembly::OutputKind;
use wbv::freq::random::{
    random_response_integral, random_response_lyapunov, DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum, TrackCorrelation, WeightedRow,
};
use wbv::freq::steady::steady_response;
use wbv::freq::C64;
use wbv::model::{parse_model, ModelSource, Statics, STANDARD_GRAVITY};
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::road::{ProfileRoad, RandomProfile, RoadInput, TrackRelation};
use wbv::seat_axes::seat_axes;
use wbv::sim::Simulator;
use wbv::{presets, LinearSystem, Model};

const G: f64 = STANDARD_GRAVITY;

fn model(text: &str) -> Model {
    parse_model(&ModelSource { name: "test".into(), text: text.into() }, &[]).unwrap()
}

fn refused(text: &str) -> String {
    match parse_model(&ModelSource { name: "test".into(), text: text.into() }, &[]).and_then(|m| LinearSystem::assemble(&m).map(|_| m)) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A cab that only pitches (and heaves) on two springs 1 m either side of its CG, a seat on it
/// at its CG's x, `H` m above it.
const PITCH: &str = r#"
[model]
name = "pitch"
seat = "seat"
[[body]]
name = "cab"
mass = 1000.0
pitch_inertia = 800.0
[[body]]
name = "seat"
mass = 80.0
[[contact]]
name = "front"
x = 1.0
[[contact]]
name = "rear"
x = -1.0
[[link]]
upper = "cab"
lower = "front"
upper_at = { x = 1.0 }
k = 1.0e5
c = 1.0e3
[[link]]
upper = "cab"
lower = "rear"
upper_at = { x = -1.0 }
k = 1.0e5
c = 1.0e3
[[link]]
upper = "seat"
lower = "cab"
lower_at = { x = 0.0, z = 0.8 }
k = 1.0e4
c = 500.0
"#;

/// The same in roll: springs 0.8 m either side, left and right tracks.
const ROLL: &str = r#"
[model]
name = "roll"
seat = "seat"
[[body]]
name = "cab"
mass = 1000.0
roll_inertia = 400.0
[[body]]
name = "seat"
mass = 80.0
[[contact]]
name = "left"
x = 0.0
track = "left"
[[contact]]
name = "right"
x = 0.0
track = "right"
[[link]]
upper = "cab"
lower = "left"
upper_at = { y = 0.8 }
k = 1.0e5
c = 1.0e3
[[link]]
upper = "cab"
lower = "right"
upper_at = { y = -0.8 }
k = 1.0e5
c = 1.0e3
[[link]]
upper = "seat"
lower = "cab"
lower_at = { y = 0.0, z = 0.8 }
k = 1.0e4
c = 500.0
"#;

const H: f64 = 0.8;

/// Steady complex amplitudes of (the rotation of `dof`, seat x, seat y, seat z) under the
/// antisymmetric input u = (A, −A) at `f` Hz.
fn antisymmetric(m: &Model, dof: &str, f: f64) -> (C64, Option<C64>, Option<C64>, C64) {
    let sys = LinearSystem::assemble(m).unwrap();
    let map = sys.outputs();
    let a = 0.01;
    let y = steady_response(&sys, &map, 2.0 * std::f64::consts::PI * f, &[C64::new(a, 0.0), C64::new(-a, 0.0)]).unwrap();
    let row = |n: &str, k| map.row(n, k).map(|r| y[r]);
    (row(dof, OutputKind::Displacement).unwrap(), row("seat_x", OutputKind::SeatAxis), row("seat_y", OutputKind::SeatAxis), row("seat_z", OutputKind::SeatAxis).unwrap())
}

#[test]
fn a_pure_pitch_gives_the_seat_fore_aft_acceleration_of_the_hand_calculation() {
    for f in [0.7, 2.0, 6.0] {
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        // x = X + z·θ, so ẍ = −ω²·h·Θ; the accelerometer tilting with the cab adds −g·θ.
        let (theta, x, y, z) = antisymmetric(&model(PITCH), "cab_pitch", f);
        assert!(theta.norm() > 1e-4, "the cab pitches: {theta}");
        let want = -(w2 * H + G) * theta;
        assert!((x.unwrap() - want).norm() <= 1e-9 * want.norm(), "{f} Hz: x {} vs {want}", x.unwrap());
        assert!(y.is_none(), "a cab without roll or sway gives the seat no lateral axis");
        assert!(z.norm() <= 1e-9 * want.norm(), "pure pitch under a seat at the CG's x: z {z}");
        let inertial = model(&PITCH.replace("seat = \"seat\"", "seat = \"seat\"\nseat_axes = \"inertial\""));
        let (theta, x, _, _) = antisymmetric(&inertial, "cab_pitch", f);
        let want = -w2 * H * theta;
        assert!((x.unwrap() - want).norm() <= 1e-9 * want.norm(), "{f} Hz inertial: x {} vs {want}", x.unwrap());
    }
}

#[test]
fn a_pure_roll_gives_the_seat_lateral_acceleration_of_the_hand_calculation() {
    for f in [0.7, 2.0, 6.0] {
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        // y = Y − z·φ, so ÿ = ω²·h·Φ; the tilt adds +g·φ.
        let (phi, x, y, z) = antisymmetric(&model(ROLL), "cab_roll", f);
        assert!(phi.norm() > 1e-4, "the cab rolls: {phi}");
        let want = (w2 * H + G) * phi;
        assert!((y.unwrap() - want).norm() <= 1e-9 * want.norm(), "{f} Hz: y {} vs {want}", y.unwrap());
        assert!(x.is_none());
        assert!(z.norm() <= 1e-9 * want.norm(), "pure roll under a seat on the centre line: z {z}");
        let inertial = model(&ROLL.replace("seat = \"seat\"", "seat = \"seat\"\nseat_axes = \"inertial\""));
        let (phi, _, y, _) = antisymmetric(&inertial, "cab_roll", f);
        let want = w2 * H * phi;
        assert!((y.unwrap() - want).norm() <= 1e-9 * want.norm(), "{f} Hz inertial: y {} vs {want}", y.unwrap());
    }
}

fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |a, v| a.max(v.abs()))
}

#[test]
fn with_identical_tracks_the_tractor_neither_rolls_nor_sways() {
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let sim = Simulator::new(&sys, 500.0);
    let map = sim.output_map();
    let rows: Vec<usize> =
        [("body_roll", OutputKind::Displacement), ("body_sway", OutputKind::Displacement), ("seat_y", OutputKind::SeatAxis), ("seat_x", OutputKind::SeatAxis)]
            .iter()
            .map(|(n, k)| map.row(n, *k).unwrap())
            .collect();
    let run = |tracks| {
        let random = RandomProfile::new(Iso8608::class(RoadClass::D), 3, tracks, 256).unwrap();
        let mut road = ProfileRoad::new(&m, Box::new(random), 3.0, 20.0).unwrap();
        let r = sim.run(&mut road as &mut dyn RoadInput, 10_000, &rows).unwrap();
        (0..rows.len()).map(|i| amax(r.series(i))).collect::<Vec<f64>>()
    };
    let same = run(TrackRelation::Identical);
    let x = same[3];
    assert!(x > 0.05, "pitch gives the seat fore-aft motion: {x} m/s²");
    // Symmetric matrices and inputs: what is left is rounding of the modal stepper.
    for (i, what) in ["roll (rad)", "sway (m)", "seat y (m/s²)"].iter().enumerate() {
        assert!(same[i] <= 1e-7 * x, "{what}: {} against seat x {x}", same[i]);
    }
    let apart = run(TrackRelation::Independent);
    assert!(apart[2] > 0.1 * apart[3], "independent tracks shake the seat sideways: y {} x {}", apart[2], apart[3]);
}

/// A body on two vertical springs and two lateral tyre links at the ground, `h` below its CG.
fn roll_centre_model(ky: f64) -> String {
    format!(
        r#"
[model]
name = "roll centre"
[[body]]
name = "body"
mass = 1000.0
roll_inertia = 500.0
sway = true
[[contact]]
name = "left"
x = 0.0
track = "left"
[[contact]]
name = "right"
x = 0.0
track = "right"
[[link]]
upper = "body"
lower = "left"
upper_at = {{ y = 0.75, z = -0.6 }}
k = 4.0e4
[[link]]
upper = "body"
lower = "right"
upper_at = {{ y = -0.75, z = -0.6 }}
k = 4.0e4
[[link]]
name = "left_lateral"
upper = "body"
lower = "left"
axis = "y"
upper_at = {{ y = 0.75, z = -0.6 }}
k = {ky}
[[link]]
name = "right_lateral"
upper = "body"
lower = "right"
axis = "y"
upper_at = {{ y = -0.75, z = -0.6 }}
k = {ky}
"#
    )
}

#[test]
fn a_lateral_tyre_link_below_the_cg_puts_the_roll_centre_where_the_hand_calculation_does() {
    let (h, half_track, kz) = (0.6, 0.75, 4.0e4);
    for ky in [2.0e4, 1.0e5, 1.0e8] {
        let sys = LinearSystem::assemble(&model(&roll_centre_model(ky))).unwrap();
        // A side force F at the CG: K q = f.
        let (iy, iphi) = (sys.dof_index("body_sway").unwrap(), sys.dof_index("body_roll").unwrap());
        let mut f = DVector::zeros(sys.n());
        f[iy] = 1000.0;
        let q = sys.k.clone().lu().solve(&f).unwrap();
        // By hand: the lateral links deflect δ = Y + h·φ and carry F = 2·ky·δ; their moment
        // about the CG, −2·ky·δ·h, is held by the vertical springs' roll stiffness K_φ = 2·kz·t²:
        // φ = −F·h/K_φ. The point that does not move sideways, Y − z·φ = 0, is the roll centre.
        let k_phi = 2.0 * kz * half_track * half_track;
        let phi = -1000.0 * h / k_phi;
        let y = 1000.0 / (2.0 * ky) - h * phi;
        assert_relative_eq!(q[iphi], phi, max_relative = 1e-9);
        assert_relative_eq!(q[iy], y, max_relative = 1e-9);
        let z_rc = q[iy] / q[iphi];
        let want = -k_phi / (2.0 * ky * h) - h;
        assert_relative_eq!(z_rc, want, max_relative = 1e-9);
        eprintln!("ky = {ky:e} N/m: roll centre {z_rc:.4} m from the CG (ground at −{h} m)");
    }
    // Rigid lateral tyres: the roll centre is on the ground.
    let sys = LinearSystem::assemble(&model(&roll_centre_model(1e12))).unwrap();
    let mut f = DVector::zeros(sys.n());
    f[sys.dof_index("body_sway").unwrap()] = 1000.0;
    let q = sys.k.clone().lu().solve(&f).unwrap();
    assert!((q[sys.dof_index("body_sway").unwrap()] / q[sys.dof_index("body_roll").unwrap()] + h).abs() < 1e-6);
}

#[test]
fn the_tractor_s_static_equilibrium_is_the_hand_calculation() {
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let st = Statics::new(&m, &sys, G).unwrap();
    let load = |name: &str| -st.links.iter().find(|l| l.name == name).unwrap_or_else(|| panic!("{name}")).force_n;
    // Statically determinate: the occupant and seat (64.857 kg) stand on the seat link at
    // x = −0.5 m; the chassis (1934.4 kg) on the front pivot (x = 1.146 m) and the rear tyres
    // (x = −0.764 m). Moments about the chassis CG: 1.146·F_p = 0.764·F_r − 0.5·W_o.
    let w_o = (4.17 + 15.0 + 5.15 + 36.0 + 4.537) * G;
    let w = w_o + 1934.4 * G;
    let f_p = (0.764 * w - 0.5 * w_o) / 1.91;
    let f_r = w - f_p;
    assert_relative_eq!(load("seat-body"), w_o, max_relative = 1e-9);
    assert_relative_eq!(load("front_pivot"), f_p, max_relative = 1e-9);
    assert_relative_eq!(load("rear_left_tyre"), f_r / 2.0, max_relative = 1e-9);
    assert_relative_eq!(load("rear_right_tyre"), f_r / 2.0, max_relative = 1e-9);
    assert_relative_eq!(load("front_left_tyre"), (f_p + 87.15 * G) / 2.0, max_relative = 1e-9);
    // No gravity along x or y: the fore-aft and lateral links carry nothing.
    for l in st.links.iter().filter(|l| l.name.ends_with("lateral") || l.name.ends_with("fore_aft")) {
        assert!(l.force_n.abs() < 1e-6, "{}: {} N", l.name, l.force_n);
    }
    // The chassis pitches nose-up-negative by the difference of its end deflections over the wheelbase.
    let dz_front = -f_p / 66824.4 - (f_p + 87.15 * G) / 2.0 / 50557.5;
    let dz_rear = -f_r / 2.0 / 50557.5;
    let theta = -(dz_front - dz_rear) / 1.91;
    let body = st.bodies.iter().find(|b| b.name == "body").unwrap();
    assert_relative_eq!(body.pitch_rad.unwrap(), theta, max_relative = 1e-9);
}

#[test]
fn the_three_axis_random_response_by_the_integral_equals_lyapunov() {
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let map = sys.outputs();
    let axes = seat_axes(&sys, &map);
    assert_eq!(axes.iter().map(|a| a.axis.to_string()).collect::<Vec<_>>(), ["x", "y", "z"]);
    let weighted: Vec<WeightedRow> = axes.iter().map(|a| a.weighted()).collect();
    let rows: Vec<usize> = axes.iter().map(|a| a.row).collect();
    let v = 3.0;
    let road = RandomRoad { profile: Iso8608::class(RoadClass::D), speed_mps: v, tracks: TrackCorrelation::Independent, spectrum: RoadSpectrum::FirstOrder };
    let geom = RoadGeometry::new(&m, v).unwrap();
    let ly = random_response_lyapunov(&sys, &map, &rows, &weighted, road, &geom, 8).unwrap();
    let grid = FrequencyGrid { points_per_decade: 400, ..FrequencyGrid::default_for(&road, &sys) };
    let int = random_response_integral(&sys, &map, &rows, &weighted, road, geom, DelayModel::Pade(8), grid).unwrap();
    for (i, a) in axes.iter().enumerate() {
        eprintln!("seat {} ({}): integral {:.6} m/s², Lyapunov {:.6} m/s²", a.axis, weighted[i].weighting, int.weighted_rms[i], ly.weighted_rms[i]);
        assert!(ly.weighted_rms[i] > 0.01);
        assert_relative_eq!(int.weighted_rms[i], ly.weighted_rms[i], max_relative = 1e-4);
        assert_relative_eq!(int.rms[i], ly.rms[i], max_relative = 1e-4);
    }
}

#[test]
fn the_seat_s_axes_are_the_same_rows_in_time_and_frequency() {
    // The seat's x, y rows are g_acc·q̈ + g_disp·q: the time run's steady state equals the
    // frequency response for a sine on one contact.
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let map = sys.outputs();
    let f = 2.5;
    let w = 2.0 * std::f64::consts::PI * f;
    let mut u = vec![C64::new(0.0, 0.0); sys.contacts.len()];
    u[2] = C64::new(0.01, 0.0);
    let y = steady_response(&sys, &map, w, &u).unwrap();
    struct Sine(f64, usize, usize);
    impl RoadInput for Sine {
        fn contacts(&self) -> usize {
            self.2
        }
        fn fill(&mut self, k0: usize, dt: f64, len: usize, uu: &mut [f64], ud: &mut [f64]) {
            for i in 0..len {
                let t = (k0 + i) as f64 * dt;
                for j in 0..self.2 {
                    let on = if j == self.1 { 1.0 } else { 0.0 };
                    uu[j * len + i] = on * 0.01 * (self.0 * t).cos();
                    ud[j * len + i] = -on * 0.01 * self.0 * (self.0 * t).sin();
                }
            }
        }
        fn describe(&self) -> String {
            "sine".into()
        }
    }
    let rate = 2000.0;
    let sim = Simulator::new(&sys, rate);
    let rows: Vec<usize> = seat_axes(&sys, &map).iter().map(|a| a.row).collect();
    // The slowest mode (pitch–surge, 0.69 Hz, ζ 0.02) decays in 11.5 s: 200 s leave e^−17 of the start.
    let n = (200.0 * rate) as usize;
    let r = sim.run(&mut Sine(w, 2, sys.contacts.len()), n, &rows).unwrap();
    for (i, &row) in rows.iter().enumerate() {
        let s = r.series(i);
        let k = n - 1;
        let t = k as f64 / rate;
        let want = (y[row] * C64::from_polar(1.0, w * t)).re;
        let scale = y[row].norm();
        // The hold is linear between samples: (ω·dt)²/12 ≈ 5e-6 of the cosine's amplitude.
        assert!((s[k] - want).abs() < 2e-5 * scale, "{}: time {} vs frequency {want}", map.names[row], s[k]);
    }
}

#[test]
fn bad_three_dimensional_inputs_are_refused_with_their_reason() {
    let e = refused(&PITCH.replace("lower_at = { x = 0.0, z = 0.8 }", "lower_at = { x = 0.0, z = 0.8 }\naxis = \"w\""));
    assert!(e.contains("unknown variant `w`") && e.contains("`x`, `y`, `z`"), "{e}");
    // A height on a link along x of a body that cannot pitch.
    let e = refused(&ROLL.replace(
        "[[link]]\nupper = \"seat\"",
        "[[link]]\nname = \"fa\"\nupper = \"cab\"\nlower = \"left\"\naxis = \"x\"\nupper_at = { z = -0.5 }\nk = 1e4\n\n[[link]]\nupper = \"seat\"",
    ));
    assert!(e.contains("link 'fa'") && e.contains("no pitch (pitch_inertia)") && e.contains("height"), "{e}");
    // A freedom no link restrains.
    let e = refused(&PITCH.replace("pitch_inertia = 800.0", "pitch_inertia = 800.0\nsurge = true"));
    assert!(e.contains("surge (fore-aft) of body 'cab' is restrained by no link") && e.contains("cab_surge"), "{e}");
    // A link along an axis neither end can move along.
    let e = refused(
        &PITCH
            .replace("[[link]]\nupper = \"seat\"", "[[link]]\nname = \"side\"\nupper = \"cab\"\nlower = \"front\"\naxis = \"y\"\nk = 1e4\n\n[[link]]\nupper = \"seat\""),
    );
    assert!(e.contains("link 'side' acts along y but neither of its ends can move along y"), "{e}");
    // A seat point off the vehicle.
    let e = refused(&PITCH.replace("seat = \"seat\"", "seat = \"seat\"\nseat_point = { body = \"seat\", z = 0.5 }"));
    assert!(e.contains("seat_point body 'seat' is not on the vehicle under the seat 'seat' (the seat stands on: cab)"), "{e}");
    // A unilateral lateral link.
    let e = refused(&roll_centre_model(1e5).replace("axis = \"y\"\nupper_at = { y = 0.75", "axis = \"y\"\ncontact = \"unilateral\"\nupper_at = { y = 0.75"));
    assert!(e.contains("left_lateral") && e.contains("acts along y"), "{e}");
    // A misspelt coordinate of a point.
    let e = refused(&PITCH.replace("lower_at = { x = 0.0, z = 0.8 }", "lower_at = { x = 0.0, zz = 0.8 }"));
    assert!(e.contains("unknown field `zz`") && e.contains("did you mean `z`"), "{e}");
}

#[test]
fn an_explicit_seat_point_moves_the_seat_with_that_point() {
    // The seat point overrides the mount: at z = 1.6 instead of 0.8 the fore-aft term doubles.
    let high = model(&PITCH.replace("seat = \"seat\"", "seat = \"seat\"\nseat_axes = \"inertial\"\nseat_point = { body = \"cab\", x = 0.0, z = 1.6 }"));
    let (theta, x, _, _) = antisymmetric(&high, "cab_pitch", 2.0);
    let w2 = (2.0 * std::f64::consts::PI * 2.0f64).powi(2);
    let want = -w2 * 1.6 * theta;
    assert!((x.unwrap() - want).norm() <= 1e-9 * want.norm());
}

#[test]
fn the_three_axis_weighted_rms_of_long_time_runs_agrees_with_the_integral() {
    // The ISO 8608 band road of the time runs (harmonic superposition) against the frequency
    // integral over the same band with exact delays. A seed's variance is fixed by its draws
    // of frequency and phase (a long run does not average them out), so the spread is over
    // seeds; 4096 components put about 25 of them across the tractor's pitch–surge resonance
    // (0.69 Hz, ζ = 0.02), which 1024 sample too coarsely for ten seeds to settle.
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let map = sys.outputs();
    let axes = seat_axes(&sys, &map);
    let weighted: Vec<WeightedRow> = axes.iter().map(|a| a.weighted()).collect();
    let rows: Vec<usize> = axes.iter().map(|a| a.row).collect();
    let v = 3.0;
    let class = Iso8608::class(RoadClass::D);
    let road = RandomRoad { profile: class, speed_mps: v, tracks: TrackCorrelation::Independent, spectrum: RoadSpectrum::IsoBand };
    let geom = RoadGeometry::new(&m, v).unwrap();
    let int = random_response_integral(&sys, &map, &rows, &weighted, road, geom, DelayModel::Exact, FrequencyGrid::default_for(&road, &sys)).unwrap();
    let (rate, secs, skip) = (250.0, 180.0, 60.0);
    let sim = Simulator::new(&sys, rate);
    let seeds = [1u64, 2, 3, 4, 5, 6, 7, 8, 9, 10];
    let mut vars = vec![Vec::new(); axes.len()];
    for seed in seeds {
        let random = RandomProfile::new(class, seed, TrackRelation::Independent, 4096).unwrap();
        let mut road = ProfileRoad::new(&m, Box::new(random), v, secs).unwrap();
        let r = sim.run(&mut road as &mut dyn RoadInput, (secs * rate) as usize, &rows).unwrap();
        for (i, w) in weighted.iter().enumerate() {
            let aw = wbv_iso2631::weighted_metrics(&r.series(i)[(skip * rate) as usize..], rate, w.weighting).unwrap().aw;
            vars[i].push(aw * aw);
        }
    }
    for (i, a) in axes.iter().enumerate() {
        let n = seeds.len() as f64;
        let mean = vars[i].iter().sum::<f64>() / n;
        let se = (vars[i].iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() / n.sqrt();
        let want = int.weighted_rms[i].powi(2);
        eprintln!("seat {}: time runs a_w² {mean:.5e} ± {se:.1e}, integral {want:.5e} ({:+.2} standard errors)", a.axis, (mean - want) / se);
        // 4 standard errors, plus 1 % for the digital weighting's fit and the hold between samples.
        assert!((mean - want).abs() < 4.0 * se + 0.01 * want, "seat {}", a.axis);
    }
}

/// The tractor without its nonlinear behaviours (no stops, two-sided tyres), so that the
/// optimiser's evaluator stays on its linear paths.
fn linear_tractor() -> Model {
    let text = presets::find("saravanan-tractor")
        .unwrap()
        .toml
        .replace("stops = { extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0 }\n", "")
        .replace("contact = \"unilateral\"\n", "");
    let m = model(&text);
    assert!(!m.is_nonlinear());
    m
}

const TRACTOR_SPEC: &str = r#"
model = "saravanan-tractor"
[[scenario]]
name = "field"
road = "iso8608:D,tracks=independent"
speed = 3.0
points_per_decade = 1000
[[scenario]]
name = "sine"
road = "sine"
speed = 2.0
[[variable]]
path = "seat-body.c"
min = 50.0
max = 3000.0
[[objective]]
metric = "seat_a8"
[[constraint]]
metric = "seat_av"
max = 100.0
[algorithm]
kind = "ga"
population = 8
generations = 2
seed = 1
"#;

#[test]
fn the_optimiser_s_three_axis_metrics_equal_the_frequency_domain_and_the_standard_s_combination() {
    use wbv_iso2631::assessment::{assess_levels, AxisLevels, Setup, VdvBasis};
    use wbv_iso2631::Axis;
    let spec = wbv::optimize::parse_spec("tractor.toml", TRACTOR_SPEC, None).unwrap();
    let ev = wbv::optimize::Evaluator::new(&spec).unwrap();
    let m = linear_tractor();
    let got = ev.metrics(&m).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let map = sys.outputs();
    let axes = seat_axes(&sys, &map);
    let weighted: Vec<WeightedRow> = axes.iter().map(|a| a.weighted()).collect();
    let rows: Vec<usize> = axes.iter().map(|a| a.row).collect();
    // Random road: the integral over the ISO band with exact delays, on a finer grid.
    let road = RandomRoad { profile: Iso8608::class(RoadClass::D), speed_mps: 3.0, tracks: TrackCorrelation::Independent, spectrum: RoadSpectrum::IsoBand };
    let grid = FrequencyGrid { points_per_decade: 1000, ..FrequencyGrid::default_for(&road, &sys) };
    let int = random_response_integral(&sys, &map, &rows, &weighted, road, RoadGeometry::new(&m, 3.0).unwrap(), DelayModel::Exact, grid).unwrap();
    // Sine: |Y|·|W(f)|/√2 of each axis's steady amplitude.
    let sine = wbv::road::SineRoad::new(&m, wbv::road::SineSpec { speed_mps: 2.0, ..wbv::road::SineSpec::PAPER_DEFAULT }).unwrap();
    let y = steady_response(&sys, &map, sine.omega(), &wbv::freq::steady::sine_amplitudes(&sine)).unwrap();
    let f = sine.omega() / (2.0 * std::f64::consts::PI);
    let steady: Vec<f64> = axes.iter().zip(&weighted).map(|(a, w)| y[a.row].norm() * w.weighting.analog_response(f).0 / 2f64.sqrt()).collect();
    use wbv::optimize::Metric::*;
    // The paper's sine runs on both tracks alike: no lateral motion, a_wy = 0 (to rounding).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-3 * a.abs().max(b.abs()) + 1e-12;
    for (scenario, want) in [(0, &int.weighted_rms), (1, &steady)] {
        let g = &got[scenario];
        for (metric, i) in [(SeatAwX, 0), (SeatAwY, 1), (SeatAw, 2)] {
            assert!(close(g.get(metric), want[i]), "scenario {scenario} {}: {} vs {}", metric.name(), g.get(metric), want[i]);
        }
        // The standard's own combination of the same three levels.
        let levels: Vec<_> = axes.iter().zip(want.iter()).map(|(a, &aw)| (a.spec(), AxisLevels { aw, basis: VdvBasis::Gaussian })).collect();
        let iso = assess_levels(Setup::seat_health(Some(8.0)), 8.0 * 3600.0, &levels, Vec::new(), Vec::new()).unwrap();
        assert_relative_eq!(g.get(SeatAv), iso.total_value, max_relative = 1e-3);
        let exposure = iso.exposure.unwrap();
        assert_relative_eq!(g.get(SeatA8), exposure.a8.unwrap(), max_relative = 1e-3);
        if scenario == 0 {
            assert_eq!(exposure.governing_axis, Axis::X, "on the field the tractor's fore-aft axis governs");
        }
    }
}

#[test]
fn a_stiff_bushing_leaves_the_tractor_on_the_modal_stepper_which_equals_the_dense_one() {
    // The front pivot's 5e6 N/m bushing made the raw eigenvectors ill-conditioned (momenta and
    // displacements orders of magnitude apart); balanced, the modes are well conditioned.
    let m = presets::load("saravanan-tractor", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let (modal, dense) = (Simulator::new(&sys, 1000.0), Simulator::new_dense(&sys, 1000.0));
    assert!(modal.is_modal(), "the tractor is stepped in modal coordinates");
    let rows: Vec<usize> = (0..modal.output_map().names.len()).collect();
    let run = |sim: &Simulator| {
        let random = RandomProfile::new(Iso8608::class(RoadClass::D), 3, TrackRelation::Independent, 256).unwrap();
        let mut road = ProfileRoad::new(&m, Box::new(random), 3.0, 10.0).unwrap();
        sim.run(&mut road as &mut dyn RoadInput, 10_000, &rows).unwrap()
    };
    let (a, b) = (run(&modal), run(&dense));
    for i in 0..rows.len() {
        let (x, y) = (a.series(i), b.series(i));
        let scale = amax(y);
        let err = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        // A link between two bodies is the difference of their motions: 1e-8 of its own scale
        // leaves room for that cancellation (the modal stepper promises 1e-6).
        assert!(err <= 1e-8 * scale.max(1e-300), "{} {:?}: {err:e} of {scale:e}", a.names[i], a.kinds[i]);
    }
}
