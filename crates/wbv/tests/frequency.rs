//! Frequency-domain analyses against closed forms, the state matrix, the time domain and the
//! published occupant figures (docs/models.md §4.4), and the two random-road methods against each
//! other and against a long random run.

mod support;

use approx::{abs_diff_eq, assert_abs_diff_eq, assert_relative_eq};
use std::f64::consts::PI;
use support::{amplitude, model, Step};
use wbv::assembly::OutputKind;
use wbv::freq::frf::{log_grid, FrfEvaluator};
use wbv::freq::modes::modal_analysis;
use wbv::freq::occupant::{occupant_on_rigid_seat, occupant_response};
use wbv::freq::random::{
    random_response_integral, random_response_lyapunov, DelayModel, FrequencyGrid, RandomRoad, RoadGeometry, RoadSpectrum, TrackCorrelation, WeightedRow,
};
use wbv::freq::steady::{sine_amplitudes, steady_acceleration_series, steady_rms, steady_weighted_rms};
use wbv::freq::C64;
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::road::{RoadInput, SineRoad, SineSpec};
use wbv::sim::{rms, Simulator};
use wbv::{presets, LinearSystem, Model};

fn half_car() -> (Model, LinearSystem) {
    let m = presets::load("saravanan-half-car", &[]).unwrap();
    let s = LinearSystem::assemble(&m).unwrap();
    (m, s)
}

const SINGLE: &str = "[[body]]\nname = \"mass\"\nmass = 10.0\n[[contact]]\nname = \"ground\"\n[[link]]\nupper = \"mass\"\nlower = \"ground\"\nk = 4000.0\nc = 40.0\n";

const QUARTER: &str = r#"
[model]
seat = "sprung"
[[body]]
name = "sprung"
mass = 400.0
[[body]]
name = "wheel"
mass = 40.0
[[contact]]
name = "road"
[[link]]
name = "suspension"
upper = "sprung"
lower = "wheel"
k = 20000.0
c = 1500.0
[[link]]
name = "tyre"
upper = "wheel"
lower = "road"
k = 180000.0
"#;

#[test]
fn single_mass_modes_match_closed_form() {
    let sys = LinearSystem::assemble(&model(SINGLE)).unwrap();
    let (m, k, c) = (10.0f64, 4000.0f64, 40.0f64);
    let a = modal_analysis(&sys).unwrap();
    assert_eq!(a.modes.len(), 1);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    assert_abs_diff_eq!(a.modes[0].frequency_hz, wn / (2.0 * PI), epsilon = 1e-10);
    assert_abs_diff_eq!(a.modes[0].damping_ratio, zeta, epsilon = 1e-12);
    assert_abs_diff_eq!(a.modes[0].damped_frequency_hz, wn * (1.0 - zeta * zeta).sqrt() / (2.0 * PI), epsilon = 1e-10);
    assert_abs_diff_eq!(a.undamped_hz[0], wn / (2.0 * PI), epsilon = 1e-10);
    assert_eq!(a.modes[0].shape[0].amplitude, 1.0);
}

#[test]
fn overdamped_single_mass_has_two_real_roots() {
    let text = SINGLE.replace("c = 40.0", "c = 1000.0");
    let sys = LinearSystem::assemble(&model(&text)).unwrap();
    let a = modal_analysis(&sys).unwrap();
    assert!(a.modes.is_empty());
    assert_eq!(a.overdamped.len(), 2);
    // λ = (−c ± √(c² − 4km))/2m
    let (m, k, c) = (10.0f64, 4000.0f64, 1000.0f64);
    let d = (c * c - 4.0 * k * m).sqrt();
    let slow = (-c + d) / (2.0 * m);
    assert!((a.overdamped[0].lambda - slow).abs() < 1e-9 * slow.abs());
    assert!((a.overdamped[0].time_constant_s + 1.0 / slow).abs() < 1e-9);
}

#[test]
fn two_mass_modes_match_closed_form() {
    let sys = LinearSystem::assemble(&model(QUARTER)).unwrap();
    let (m1, m2, k1, k2) = (400.0f64, 40.0f64, 20000.0f64, 180000.0f64);
    // Undamped: m1 m2 ω⁴ − (m1 (k1 + k2) + m2 k1) ω² + k1 k2 = 0.
    let (a, b, c) = (m1 * m2, -(m1 * (k1 + k2) + m2 * k1), k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    let an = modal_analysis(&sys).unwrap();
    for (i, w2i) in w2.iter().enumerate() {
        let want = w2i.sqrt() / (2.0 * PI);
        assert!((an.undamped_hz[i] - want).abs() < 1e-10 * want, "{} vs {want}", an.undamped_hz[i]);
    }
    // The damped modes are the complex eigenvalues of the state matrix.
    let ev = sys.state_space().a.complex_eigenvalues();
    for m in &an.modes {
        assert!(ev.iter().any(|l| (l - m.lambda).norm() < 1e-9 * l.norm()));
    }
    // Body bounce: the sprung mass moves most; wheel hop: the wheel.
    assert_eq!(an.modes[0].shape[0].amplitude, 1.0);
    assert_eq!(an.modes[1].shape[1].amplitude, 1.0);
}

#[test]
fn half_car_damped_modes_are_the_state_matrix_eigenvalues() {
    let (_, sys) = half_car();
    let an = modal_analysis(&sys).unwrap();
    let ev = sys.state_space().a.complex_eigenvalues();
    assert_eq!(2 * an.modes.len() + an.overdamped.len(), ev.len());
    for m in &an.modes {
        let l = m.lambda;
        // Two eigen-solvers (faer here, nalgebra there) agree to the conditioning of A (~1e-8).
        assert!(ev.iter().any(|e| (e - l).norm() < 1e-7 * l.norm()), "{l}");
        assert_relative_eq!(m.frequency_hz, l.norm() / (2.0 * PI), max_relative = 1e-12);
        assert!((m.damping_ratio + l.re / l.norm()).abs() < 1e-12);
        // Eigenvector check on the full state: the shape is the displacement part.
        assert!(m.shape.iter().any(|s| (s.amplitude - 1.0).abs() < 1e-12));
    }
    assert_eq!(an.undamped_hz.len(), 8);
}

/// |DFT| of x at f (Hz), x sampled at rate.
fn dft(x: &[f64], rate: f64, f: f64) -> f64 {
    let (d, mut re, mut im) = (2.0 * PI * f / rate, 0.0, 0.0);
    let (sd, cd) = d.sin_cos();
    let (mut s, mut c) = (0.0f64, 1.0f64);
    for xi in x {
        re += xi * c;
        im -= xi * s;
        let s2 = s * cd + c * sd;
        c = c * cd - s * sd;
        s = s2;
    }
    (re * re + im * im).sqrt()
}

#[test]
fn half_car_free_decay_spectrum_peaks_at_the_modes() {
    let (_, sys) = half_car();
    let an = modal_analysis(&sys).unwrap();
    let rate = 500.0;
    let sim = Simulator::new(&sys, rate);
    let map = sim.output_map().clone();
    // The lightly damped modes dominated by the chassis and the rear wheel.
    for dof in ["body", "rear_wheel", "front_wheel"] {
        let di = sys.dof_index(dof).unwrap();
        // The mode in which this DOF moves most relative to the others.
        let mode = an.modes.iter().max_by(|a, b| a.shape[di].amplitude.total_cmp(&b.shape[di].amplitude)).unwrap();
        let row = map.row(dof, OutputKind::Displacement).unwrap();
        let r = sim.run(&mut Step(0.01, 2), (80.0 * rate) as usize, &[row]).unwrap();
        let x: Vec<f64> = r.series(0).iter().map(|v| v - 0.01).collect();
        let f0 = mode.frequency_hz;
        let (mut best, mut fbest) = (0.0, 0.0);
        let mut f = 0.6 * f0;
        while f < 1.4 * f0 {
            let a = dft(&x, rate, f);
            if a > best {
                best = a;
                fbest = f;
            }
            f += 0.0005 * f0;
        }
        // A decaying e^{λt}'s spectrum |1/(iω − λ)| peaks at the damped frequency Im λ.
        // The peak of a real decay mixing a conjugate pair (and its neighbours' tails) lies
        // within the mode's half-power band, ±ζ·f_n around f_n.
        let zeta = mode.damping_ratio;
        println!("{dof}: spectrum peak {fbest:.4} Hz, mode {f0:.4} Hz (damped {:.4} Hz, ζ = {zeta:.3})", mode.damped_frequency_hz);
        assert!((fbest - f0).abs() < zeta * f0, "{dof}: peak at {fbest} Hz, mode at {f0} Hz, ζ = {zeta}");
        let nearest = an.modes.iter().min_by(|a, b| (a.frequency_hz - fbest).abs().total_cmp(&(b.frequency_hz - fbest).abs())).unwrap();
        assert_eq!(nearest.frequency_hz, f0, "{dof}: the peak is nearest another mode");
    }
}

#[test]
fn frf_evaluator_equals_time_domain_steady_state() {
    let (model, sys) = half_car();
    for spec in [SineSpec::PAPER_DEFAULT, SineSpec { amplitude_m: 0.01, wavelength_m: 0.5, speed_mps: 3.0, right_phase_rad: 0.0 }] {
        let mut road = SineRoad::new(&model, spec).unwrap();
        let omega = road.omega();
        let u = sine_amplitudes(&road);
        // 40 kHz and 100 s: see physics.rs (first-order-hold error and transient below 1e-6).
        let rate = 40000.0;
        let sim = Simulator::new(&sys, rate);
        let map = sim.output_map().clone();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).chain(map.rows_of(OutputKind::Deflection)).chain(map.rows_of(OutputKind::Force)).collect();
        let r = sim.run(&mut road, (100.0 * rate) as usize, &rows).unwrap();
        let mut ev = FrfEvaluator::new(&sys, &map, &rows);
        let mut y = vec![C64::new(0.0, 0.0); rows.len()];
        ev.eval_with_inputs(omega, &u, &mut y).unwrap();
        let rms_all = steady_rms(&sys, &SineRoad::new(&model, spec).unwrap()).unwrap();
        for (i, &row) in rows.iter().enumerate() {
            let got = amplitude(r.series(i), rate, omega, 20.0);
            let rel = (got - y[i]).norm() / y[i].norm();
            assert!(rel < 1e-6, "{} {:?}: time {got} vs FRF {}: {rel:e}", map.names[row], map.kinds[row], y[i]);
            assert_relative_eq!(rms_all[row], y[i].norm() / 2f64.sqrt(), max_relative = 1e-12);
        }
    }
}

#[test]
fn steady_series_and_weighted_rms_agree() {
    let (model, sys) = half_car();
    let road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
    // 2 Hz at 1000 Hz: a period is exactly 500 samples.
    let x = steady_acceleration_series(&sys, "seat", &road, 1000.0, 1).unwrap();
    assert_eq!(x.len(), 500);
    let map = sys.outputs();
    let row = map.row("seat", OutputKind::Acceleration).unwrap();
    let all = steady_rms(&sys, &road).unwrap();
    assert_relative_eq!(rms(&x), all[row], max_relative = 1e-12);
    let aw = steady_weighted_rms(&sys, "seat", &road).unwrap();
    let wk = wbv_iso2631::Weighting::Wk.analog_response(2.0).0;
    assert_relative_eq!(aw, all[row] * wk, max_relative = 1e-12);
    assert!(steady_acceleration_series(&sys, "nose", &road, 1000.0, 1).unwrap_err().to_string().contains("head"));
}

/// Seat-to-head peak (magnitude, Hz) and apparent-mass peak frequency on a fine grid.
fn occupant_peaks(m: &Model) -> (f64, f64, f64, f64) {
    let f = log_grid(0.5, 20.0, 20001).unwrap();
    let r = occupant_response(m, "head", &f).unwrap();
    let (i, t) = r.seat_to_head.iter().enumerate().map(|(i, h)| (i, h.norm())).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    let (j, _) = r.apparent_mass.iter().enumerate().map(|(i, h)| (i, h.norm())).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    // Apparent mass → the occupant's mass at low frequency.
    let low = occupant_response(m, "head", &[1e-3]).unwrap();
    assert_relative_eq!(low.apparent_mass[0].norm(), r.occupant_mass_kg, max_relative = 1e-4);
    (t, f[i], f[j], r.occupant_mass_kg)
}

#[test]
fn wan_schimmels_occupant_matches_presets_section_3() {
    let m = presets::load("saravanan-half-car", &["viscera.mass=5.5".to_string()]).unwrap();
    let occ = occupant_on_rigid_seat(&m).unwrap();
    let mut names: Vec<&str> = occ.model.bodies.iter().map(|b| b.name.as_str()).collect();
    names.sort();
    assert_eq!(names, ["head", "lower_torso", "upper_torso", "viscera"]);
    assert_eq!(occ.seat_links, ["lower_torso-seat"]);
    let (t, ft, fm, mass) = occupant_peaks(&m);
    println!("Wan & Schimmels (viscera 5.5 kg): seat-to-head peak {t:.4} at {ft:.3} Hz; apparent-mass peak at {fm:.3} Hz; mass {mass} kg");
    assert!(abs_diff_eq!(t, 1.37, epsilon = 0.03), "peak {t}");
    assert!(abs_diff_eq!(ft, 4.0, epsilon = 0.25), "at {ft} Hz");
    assert!(abs_diff_eq!(fm, 3.7, epsilon = 0.3), "apparent mass peak at {fm} Hz");
}

const BOILEAU: &str = r#"
[model]
name = "boileau-rakheja-4dof"
seat = "seat"
[[body]]
name = "head"
mass = 5.31
[[body]]
name = "upper_torso"
mass = 28.49
[[body]]
name = "lower_torso"
mass = 8.62
[[body]]
name = "thighs_pelvis"
mass = 12.78
[[body]]
name = "seat"
mass = 5.0
[[contact]]
name = "floor"
[[link]]
upper = "head"
lower = "upper_torso"
k = 310000.0
c = 400.0
[[link]]
upper = "upper_torso"
lower = "lower_torso"
k = 183000.0
c = 4750.0
[[link]]
upper = "lower_torso"
lower = "thighs_pelvis"
k = 162800.0
c = 4585.0
[[link]]
upper = "thighs_pelvis"
lower = "seat"
k = 90000.0
c = 2064.0
[[link]]
upper = "seat"
lower = "floor"
k = 3000.0
c = 200.0
"#;

#[test]
fn boileau_rakheja_occupant_matches_presets_section_3() {
    let m = model(BOILEAU);
    let (t, ft, fm, _) = occupant_peaks(&m);
    println!("Boileau & Rakheja: seat-to-head peak {t:.4} at {ft:.3} Hz; apparent-mass peak at {fm:.3} Hz");
    assert!(abs_diff_eq!(t, 1.78, epsilon = 0.04), "peak {t}");
    assert!(abs_diff_eq!(ft, 4.65, epsilon = 0.25), "at {ft} Hz");
    assert!(abs_diff_eq!(fm, 4.6, epsilon = 0.3), "apparent mass peak at {fm} Hz");
}

#[test]
fn occupant_figures_equal_the_full_model_ratios() {
    let (model, sys) = half_car();
    let map = sys.outputs();
    let rows = [map.row("head", OutputKind::Acceleration).unwrap(), map.row("seat", OutputKind::Acceleration).unwrap()];
    let mut ev = FrfEvaluator::new(&sys, &map, &rows);
    let mut h = vec![C64::new(0.0, 0.0); 4];
    let f = [0.7, 2.0, 4.0, 9.0];
    let occ = occupant_response(&model, "head", &f).unwrap();
    let sub = LinearSystem::assemble(&occupant_on_rigid_seat(&model).unwrap().model).unwrap();
    let smap = sub.outputs();
    let acc: Vec<usize> = smap.rows_of(OutputKind::Acceleration).collect();
    let mut sev = FrfEvaluator::new(&sub, &smap, &acc);
    let mut sh = vec![C64::new(0.0, 0.0); acc.len()];
    for (k, &fk) in f.iter().enumerate() {
        let w = 2.0 * PI * fk;
        ev.eval(w, &mut h).unwrap();
        // Front contact alone: head/seat in the vehicle = the occupant's transmissibility.
        let ratio = h[0] / h[2];
        assert!((ratio - occ.seat_to_head[k]).norm() < 1e-9 * ratio.norm(), "{fk} Hz");
        // Apparent mass = Σ m_i T_i (Newton on the occupant).
        sev.eval(w, &mut sh).unwrap();
        let am: C64 = sub.dofs.iter().enumerate().map(|(i, d)| sh[i] / (-w * w) * sub.m[(i, i)] * if d.name.is_empty() { 0.0 } else { 1.0 }).sum();
        assert!((am - occ.apparent_mass[k]).norm() < 1e-9 * am.norm());
        assert!((occ.impedance[k] - am * C64::new(0.0, w)).norm() < 1e-9 * occ.impedance[k].norm());
    }
}

fn first_order_road(class: RoadClass, v: f64, tracks: TrackCorrelation) -> RandomRoad {
    RandomRoad { profile: Iso8608::class(class), speed_mps: v, tracks, spectrum: RoadSpectrum::FirstOrder }
}

#[test]
fn lyapunov_equals_frequency_integral_half_car_with_pade_delays() {
    let (model, sys) = half_car();
    let map = sys.outputs();
    let rows: Vec<usize> = vec![
        map.row("seat", OutputKind::Acceleration).unwrap(),
        map.row("head", OutputKind::Acceleration).unwrap(),
        map.row("body", OutputKind::Displacement).unwrap(),
        map.row("body", OutputKind::Velocity).unwrap(),
        map.row("seat-body", OutputKind::Deflection).unwrap(),
        map.row("front_tyre", OutputKind::Force).unwrap(),
        map.row("rear_tyre", OutputKind::Force).unwrap(),
    ];
    for v in [2.0, 8.0] {
        let road = first_order_road(RoadClass::C, v, TrackCorrelation::Identical);
        let geom = RoadGeometry::new(&model, v).unwrap();
        let lyap = random_response_lyapunov(&sys, &map, &rows, &[WeightedRow::wk(rows[0])], road, &geom, 6).unwrap();
        let grid = FrequencyGrid::default_for(&road, &sys);
        let int = random_response_integral(&sys, &map, &rows, &[WeightedRow::wk(rows[0])], road, geom.clone(), DelayModel::Pade(6), grid).unwrap();
        println!("{}\n{}", lyap.method, int.method);
        for i in 0..rows.len() {
            let rel = (lyap.rms[i] - int.rms[i]).abs() / lyap.rms[i];
            println!("v = {v}: {} {:?}: Lyapunov {:.6e}, integral {:.6e} ({rel:.1e})", lyap.names[i], lyap.kinds[i], lyap.rms[i], int.rms[i]);
            // r.m.s. within 5e-5 ⇔ variance within 1e-4.
            assert!(rel < 5e-5, "{} {:?}", lyap.names[i], lyap.kinds[i]);
        }
        let (a, b) = (lyap.weighted_rms[0], int.weighted_rms[0]);
        println!("v = {v}: seat a_w: Lyapunov {a:.6e}, integral {b:.6e}");
        assert_relative_eq!(a, b, max_relative = 5e-5);
        // The exact delay differs from Padé [6/6] only where ωτ is large: a small change.
        let exact = random_response_integral(&sys, &map, &rows, &[WeightedRow::wk(rows[0])], road, geom, DelayModel::Exact, grid).unwrap();
        assert_relative_eq!(exact.rms[0], int.rms[0], max_relative = 0.05);
    }
}

#[test]
fn frequency_integral_is_converged_on_its_default_grid() {
    let (model, sys) = half_car();
    let map = sys.outputs();
    let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).collect();
    let seat = map.row("seat", OutputKind::Acceleration).unwrap();
    for spectrum in [RoadSpectrum::IsoBand, RoadSpectrum::FirstOrder] {
        let road = RandomRoad { profile: Iso8608::class(RoadClass::B), speed_mps: 5.0, tracks: TrackCorrelation::Identical, spectrum };
        let geom = RoadGeometry::new(&model, 5.0).unwrap();
        let grid = FrequencyGrid::default_for(&road, &sys);
        let fine = FrequencyGrid { points_per_decade: 4 * grid.points_per_decade, ..grid };
        let a = random_response_integral(&sys, &map, &rows, &[WeightedRow::wk(seat)], road, geom.clone(), DelayModel::Exact, grid).unwrap();
        let b = random_response_integral(&sys, &map, &rows, &[WeightedRow::wk(seat)], road, geom, DelayModel::Exact, fine).unwrap();
        for i in 0..rows.len() {
            let rel = (a.rms[i] - b.rms[i]).abs() / b.rms[i];
            assert!(rel < 1e-6, "{spectrum:?} {}: {rel:e} ({} vs {})", a.names[i], a.rms[i], b.rms[i]);
        }
        let rel = (a.weighted_rms[0] - b.weighted_rms[0]).abs() / b.weighted_rms[0];
        assert!(rel < 1e-6, "{spectrum:?} weighted: {rel:e}");
    }
}

#[test]
fn independent_tracks_halve_nothing_on_a_half_car_but_coherence_interpolates() {
    // A half car runs on the left track only: the track relation must not matter.
    let (hc, sys) = half_car();
    let map = sys.outputs();
    let rows = vec![map.row("seat", OutputKind::Acceleration).unwrap()];
    let geom = RoadGeometry::new(&hc, 4.0).unwrap();
    let mk = |t| RandomRoad { tracks: t, ..first_order_road(RoadClass::A, 4.0, TrackCorrelation::Identical) };
    let grid = FrequencyGrid::default_for(&mk(TrackCorrelation::Identical), &sys);
    let a = random_response_integral(&sys, &map, &rows, &[], mk(TrackCorrelation::Identical), geom.clone(), DelayModel::Exact, grid).unwrap();
    let b = random_response_integral(&sys, &map, &rows, &[], mk(TrackCorrelation::Independent), geom.clone(), DelayModel::Exact, grid).unwrap();
    assert_relative_eq!(a.rms[0], b.rms[0], max_relative = 1e-12);
    // Two contacts side by side on a rigid beam: identical tracks give heave only, independent
    // tracks give half the heave variance of the centre.
    let text = r#"
[[body]]
name = "beam"
mass = 100.0
roll_inertia = 10.0
[[contact]]
name = "left"
track = "left"
[[contact]]
name = "right"
track = "right"
[[link]]
upper = "beam"
lower = "left"
upper_at = { x = 0.0, y = 0.5 }
k = 10000.0
c = 300.0
[[link]]
upper = "beam"
lower = "right"
upper_at = { x = 0.0, y = -0.5 }
k = 10000.0
c = 300.0
"#;
    let m = model(text);
    let s = LinearSystem::assemble(&m).unwrap();
    let map = s.outputs();
    // Displacements: the dampers sit on the road, so with a white road velocity (w = 2) the
    // accelerations c·u̇/m have infinite variance.
    let rows = vec![map.row("beam", OutputKind::Displacement).unwrap(), map.row("beam_roll", OutputKind::Displacement).unwrap()];
    let geom = RoadGeometry::new(&m, 4.0).unwrap();
    let grid = FrequencyGrid::default_for(&mk(TrackCorrelation::Identical), &s);
    let same = random_response_integral(&s, &map, &rows, &[], mk(TrackCorrelation::Identical), geom.clone(), DelayModel::Exact, grid).unwrap();
    let ind = random_response_integral(&s, &map, &rows, &[], mk(TrackCorrelation::Independent), geom.clone(), DelayModel::Exact, grid).unwrap();
    fn half(_: f64) -> f64 {
        0.5
    }
    let coh = random_response_integral(&s, &map, &rows, &[], mk(TrackCorrelation::Coherence(half)), geom.clone(), DelayModel::Exact, grid).unwrap();
    assert!(same.rms[1] < 1e-9 * same.rms[0], "identical tracks excite no roll: {} rad vs {} m", same.rms[1], same.rms[0]);
    assert!((ind.rms[0].powi(2) - 0.5 * same.rms[0].powi(2)).abs() < 1e-9 * same.rms[0].powi(2));
    assert!((coh.rms[0].powi(2) - 0.75 * same.rms[0].powi(2)).abs() < 1e-9 * same.rms[0].powi(2));
    // Lyapunov with independent tracks agrees with the integral.
    let ly = random_response_lyapunov(&s, &map, &rows, &[], mk(TrackCorrelation::Independent), &geom, 4).unwrap();
    for i in 0..2 {
        assert!((ly.rms[i] - ind.rms[i]).abs() < 5e-5 * ind.rms[i], "{}", ly.names[i]);
    }
}

/// splitmix64 for seeds, xorshift-free: uniform (0, 1) and Box–Muller normals.
struct Rng(u64, Option<f64>);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        if let Some(x) = self.1.take() {
            return x;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        self.1 = Some(r * (2.0 * PI * u2).sin());
        r * (2.0 * PI * u2).cos()
    }
}

/// The shaping filter's road sampled exactly: z_{k+1} = e^{−αh} z_k + ε_k, var ε = q(1 − e^{−2αh})/(2α).
struct RandomProfile {
    rng: Rng,
    z: f64,
    decay: f64,
    sd: f64,
    next: f64,
}
impl RoadInput for RandomProfile {
    fn contacts(&self) -> usize {
        1
    }
    fn fill(&mut self, _k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        // The simulator asks for len + 1 samples per block, the last being the first of the next.
        for i in 0..len {
            if i == len - 1 {
                u[i] = self.next;
                udot[i] = 0.0;
                break;
            }
            u[i] = self.z;
            self.z = self.decay * self.z + self.sd * self.rng.normal();
            self.next = self.z;
            udot[i] = (self.z - u[i]) / dt;
        }
    }
    fn describe(&self) -> String {
        "random".into()
    }
}

#[test]
fn lyapunov_variance_equals_a_long_random_run() {
    let m = model(QUARTER);
    let sys = LinearSystem::assemble(&m).unwrap();
    let map = sys.outputs();
    let rows =
        vec![map.row("sprung", OutputKind::Acceleration).unwrap(), map.row("suspension", OutputKind::Deflection).unwrap(), map.row("tyre", OutputKind::Force).unwrap()];
    let v = 10.0;
    let road = first_order_road(RoadClass::C, v, TrackCorrelation::Identical);
    let geom = RoadGeometry::new(&m, v).unwrap();
    let ly = random_response_lyapunov(&sys, &map, &rows, &[], road, &geom, 4).unwrap();
    let rate = 1000.0;
    let h = 1.0 / rate;
    let alpha = 2.0 * PI * road.profile.n_min * v;
    let q = road.velocity_psd() / 2.0;
    let mut prof =
        RandomProfile { rng: Rng(20261214, None), z: 0.0, decay: (-alpha * h).exp(), sd: (q * (1.0 - (-2.0 * alpha * h).exp()) / (2.0 * alpha)).sqrt(), next: 0.0 };
    // Start the road in its stationary distribution.
    prof.z = (q / (2.0 * alpha)).sqrt() * prof.rng.normal();
    let sim = Simulator::new(&sys, rate);
    let secs = 4000.0;
    let n = (secs * rate) as usize;
    let r = sim.run(&mut prof, n, &rows).unwrap();
    // Drop the first 20 s (the vehicle starts at rest), then batch means for the standard error.
    let skip = (20.0 * rate) as usize;
    let batches = 40;
    for i in 0..rows.len() {
        let x = &r.series(i)[skip..];
        let len = x.len() / batches;
        let vars: Vec<f64> = (0..batches).map(|b| x[b * len..(b + 1) * len].iter().map(|v| v * v).sum::<f64>() / len as f64).collect();
        let mean = vars.iter().sum::<f64>() / batches as f64;
        let sd = (vars.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (batches - 1) as f64).sqrt() / (batches as f64).sqrt();
        let want = ly.rms[i].powi(2);
        println!("{} {:?}: sample variance {mean:.5e} ± {sd:.2e}, Lyapunov {want:.5e} ({:+.2} standard errors)", ly.names[i], ly.kinds[i], (mean - want) / sd);
        // 4 standard errors, plus 0.5 % for the piecewise-linear road between samples.
        assert!((mean - want).abs() < 4.0 * sd + 5e-3 * want, "{}", ly.names[i]);
    }
}

/// Largest |a − b| of each entry over a sweep, relative to that entry's peak in `b`, with the
/// entry's description when it passes `tol`.
fn sweep_mismatch(a: &[C64], b: &[C64], m: usize, tol: f64) -> Option<(usize, f64)> {
    let nf = b.len() / m;
    (0..m).find_map(|e| {
        let scale = (0..nf).map(|k| b[k * m + e].norm()).fold(0.0, f64::max);
        let err = (0..nf).map(|k| (a[k * m + e] - b[k * m + e]).norm()).fold(0.0, f64::max);
        (scale > 0.0 && err > tol * scale).then_some((e, err / scale))
    })
}

#[test]
fn modal_hessenberg_and_direct_frf_paths_agree() {
    // Every output from every contact, on both paper cars, over 0.05–200 Hz: the modal path
    // (poles of A, mode shapes from the second-order form) and the Hessenberg one against the
    // complex LU of the dynamic stiffness.
    for name in ["saravanan-half-car", "saravanan-full-car"] {
        let sys = LinearSystem::assemble(&presets::load(name, &[]).unwrap()).unwrap();
        let map = sys.outputs();
        let rows: Vec<usize> = (0..map.names.len()).collect();
        let mut modal = FrfEvaluator::new(&sys, &map, &rows);
        assert!(modal.is_modal());
        let mut hess = FrfEvaluator::new_hessenberg(&sys, &map, &rows);
        let mut direct = FrfEvaluator::new_direct(&sys, &map, &rows);
        let m = rows.len() * sys.contacts.len();
        // 501 frequencies: not a multiple of the SIMD lanes, so a partial block is checked too.
        let omegas: Vec<f64> = log_grid(0.05, 200.0, 501).unwrap().iter().map(|f| 2.0 * PI * f).collect();
        let zero = C64::new(0.0, 0.0);
        let (mut hm, mut hh, mut hd) = (vec![zero; m * omegas.len()], vec![zero; m * omegas.len()], vec![zero; m * omegas.len()]);
        modal.eval_many(&omegas, &mut hm).unwrap();
        hess.eval_many(&omegas, &mut hh).unwrap();
        direct.eval_many(&omegas, &mut hd).unwrap();
        let nc = sys.contacts.len();
        for (path, h) in [("modal", &hm), ("Hessenberg", &hh)] {
            if let Some((e, rel)) = sweep_mismatch(h, &hd, m, 1e-9) {
                panic!("{name}, {path}: {} {:?} from contact {}: {rel:e}", map.names[rows[e / nc]], map.kinds[rows[e / nc]], e % nc);
            }
        }
        // One frequency at a time gives the very same numbers as the batched sweep.
        let mut one = vec![zero; m];
        for (k, &w) in omegas.iter().enumerate().step_by(37) {
            modal.eval(w, &mut one).unwrap();
            assert_eq!(one[..], hm[k * m..(k + 1) * m], "{name}: modal eval vs eval_many at {w} rad/s");
            hess.eval(w, &mut one).unwrap();
            assert_eq!(one[..], hh[k * m..(k + 1) * m], "{name}: Hessenberg eval vs eval_many at {w} rad/s");
        }
    }
}

#[test]
fn hessenberg_path_takes_a_critically_damped_mass() {
    // ζ = 1 exactly: a double pole, A defective. The Hessenberg path needs no eigenvectors and
    // gives the closed form H = (k + iωc)/(k − ω²m + iωc) of the mass's displacement.
    let (m, k) = (100.0_f64, 40000.0_f64);
    let c = 2.0 * (k * m).sqrt();
    let mdl = model(&SINGLE.replace("mass = 10.0", &format!("mass = {m}")).replace("k = 4000.0", &format!("k = {k}")).replace("c = 40.0", &format!("c = {c}")));
    let sys = LinearSystem::assemble(&mdl).unwrap();
    let map = sys.outputs();
    let row = map.row("mass", OutputKind::Displacement).unwrap();
    let mut ev = FrfEvaluator::new_hessenberg(&sys, &map, &[row]);
    for f in [0.01, 1.0, 3.18, 10.0, 100.0] {
        let w = 2.0 * PI * f;
        let mut h = [C64::new(0.0, 0.0)];
        ev.eval(w, &mut h).unwrap();
        let want = C64::new(k, w * c) / C64::new(k - w * w * m, w * c);
        assert!((h[0] - want).norm() < 1e-12 * want.norm(), "{f} Hz: {} vs {want}", h[0]);
    }
}
