//! The simulation against closed forms, conservation of energy and the frequency domain.

mod support;

use approx::{assert_abs_diff_eq, assert_relative_eq, relative_eq};
use nalgebra::Complex;
use support::{amplitude, model, Step};
use wbv::assembly::OutputKind;
use wbv::road::{RoadInput, SineRoad, SineSpec};
use wbv::sim::{rms, SimOptions, Simulator};
use wbv::{freq, presets, LinearSystem};

const SINGLE: &str = r#"
[[body]]
name = "mass"
mass = 10.0
[[contact]]
name = "ground"
[[link]]
upper = "mass"
lower = "ground"
k = 4000.0
c = 40.0
"#;

#[test]
fn single_mass_free_decay_matches_closed_form() {
    let sys = LinearSystem::assemble(&model(SINGLE)).unwrap();
    let (m, k, c, h) = (10.0f64, 4000.0f64, 40.0f64, 0.01f64);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let rate = 1000.0;
    let r = Simulator::new(&sys, rate).run(&mut Step(h, 1), 3000, &[0]).unwrap();
    let x = r.series(0);
    let mut worst: f64 = 0.0;
    for (i, xi) in x.iter().enumerate() {
        let t = i as f64 / rate;
        let exact = h - h * (-zeta * wn * t).exp() * ((wd * t).cos() + zeta * wn / wd * (wd * t).sin());
        worst = worst.max((xi - exact).abs());
    }
    // Exact discretisation: only rounding error remains.
    assert!(worst < 1e-10 * h, "worst error {worst} m");
}

#[test]
fn single_mass_transmissibility_matches_closed_form() {
    let sys = LinearSystem::assemble(&model(SINGLE)).unwrap();
    let (m, k, c) = (10.0f64, 4000.0f64, 40.0f64);
    for f in [1.0, 3.18, 6.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let exact = ((k * k + (c * w).powi(2)) / ((k - m * w * w).powi(2) + (c * w).powi(2))).sqrt();
        let q = freq::dof_amplitudes(&sys, w, &[Complex::new(1.0, 0.0)]).unwrap();
        assert_relative_eq!(q[0].norm(), exact, max_relative = 1e-12);
        // Time domain: drive with a sine through the same model (contact at x = none: no delay).
        let model = model(SINGLE);
        let mut road = SineRoad::new(&model, SineSpec { amplitude_m: 1.0, wavelength_m: 1.0, speed_mps: f, right_phase_rad: 0.0 }).unwrap();
        let rate = 20000.0;
        let r = Simulator::new(&sys, rate).run(&mut road, (15.0 * rate) as usize, &[0]).unwrap();
        let amp = amplitude(r.series(0), rate, w, 5.0).norm();
        assert!(relative_eq!(amp, exact, max_relative = 1e-6), "f={f}: time {amp} vs closed form {exact}");
    }
}

#[test]
fn quarter_car_frequency_response_matches_closed_form() {
    let text = r#"
[[body]]
name = "sprung"
mass = 400.0
[[body]]
name = "wheel"
mass = 40.0
[[contact]]
name = "road"
[[link]]
upper = "sprung"
lower = "wheel"
k = 20000.0
c = 1500.0
[[link]]
upper = "wheel"
lower = "road"
k = 180000.0
"#;
    let sys = LinearSystem::assemble(&model(text)).unwrap();
    let (ms, mu, ks, cs, kt) = (400.0, 40.0, 20000.0, 1500.0, 180000.0);
    for f in [0.5, 1.2, 4.0, 10.0, 25.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let s = Complex::new(0.0, w);
        // Closed form: Zs/Zu from the two equations with Ks = ks + cs·s.
        let kss = Complex::new(ks, 0.0) + cs * s;
        let den = (ms * s * s + kss) * (mu * s * s + kss + kt) - kss * kss;
        let zs = kss * kt / den;
        let zu = (ms * s * s + kss) * kt / den;
        let q = freq::dof_amplitudes(&sys, w, &[Complex::new(1.0, 0.0)]).unwrap();
        assert!((q[0] - zs).norm() < 1e-10 * zs.norm(), "sprung at {f} Hz");
        assert!((q[1] - zu).norm() < 1e-10 * zu.norm(), "wheel at {f} Hz");
    }
}

#[test]
fn half_car_time_domain_equals_steady_state_after_transients() {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let spec = SineSpec::PAPER_DEFAULT;
    let mut road = SineRoad::new(&model, spec).unwrap();
    let omega = road.omega();
    let u: Vec<Complex<f64>> = road.phases().iter().map(|p| Complex::from_polar(spec.amplitude_m, *p)).collect();
    // The first-order hold's interpolation error is ~(ωh)²/12 of the input; the wheels'
    // accelerations, k_f(u − y)/m_f, magnify it about 13 times by cancellation. 40 kHz keeps it
    // near 1e-7, below the 1e-6 asked of the comparison (at 10 kHz it is 1.8e-6).
    // The slowest mode (body bounce, 0.85 Hz, ζ = 0.067) decays as e^(−0.357 t): after 100 s
    // the start-up transient is below 1e-14 of itself.
    let rate = 40000.0;
    for sim in [Simulator::new(&sys, rate), Simulator::new_dense(&sys, rate)] {
        let map = sim.output_map().clone();
        let rows: Vec<usize> = map.rows_of(OutputKind::Acceleration).chain(map.rows_of(OutputKind::Force)).collect();
        let r = sim.run(&mut road, (100.0 * rate) as usize, &rows).unwrap();
        let steady = freq::output_amplitudes(&sys, &map, omega, &u).unwrap();
        for (i, &row) in rows.iter().enumerate() {
            let got = amplitude(r.series(i), rate, omega, 20.0);
            let want = steady[row];
            let rel = (got - want).norm() / want.norm();
            assert!(rel < 1e-6, "modal={} {} {:?}: time {got} vs steady {want}: {rel:e}", sim.is_modal(), map.names[row], map.kinds[row]);
        }
    }
}

#[test]
fn the_runs_own_rms_and_peak_equal_those_of_its_series() {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let sim = Simulator::new(&sys, 1000.0);
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    // 1000 samples: three whole blocks and a part one.
    let r = sim.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 1000, &rows).unwrap();
    for i in 0..rows.len() {
        let x = r.series(i);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((r.stats(i).rms() - rms).abs() <= 1e-12 * rms.max(1e-300), "{}: {} vs {rms}", r.names[i], r.stats(i).rms());
        assert_eq!(r.stats(i).peak(), peak, "{}", r.names[i]);
    }
}

#[test]
fn modal_and_dense_stepping_agree() {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let rows: Vec<usize> = (0..sys.outputs().names.len()).collect();
    let modal = Simulator::new(&sys, 1000.0);
    assert!(modal.is_modal());
    let dense = Simulator::new_dense(&sys, 1000.0);
    let a = modal.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 5000, &rows).unwrap();
    let b = dense.run(&mut SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap(), 5000, &rows).unwrap();
    for i in 0..rows.len() {
        let scale = wbv::sim::peak(b.series(i)).max(1e-30);
        let err = a.series(i).iter().zip(b.series(i)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        // Both are exact discretisations; they differ by rounding, amplified by the conditioning of
        // the eigenvectors and, for accelerations, by the cancellation in k(u − y)/m (seen: 1e-7).
        assert!(err < 1e-6 * scale, "{}: {err} vs scale {scale}", a.names[i]);
    }
}

#[test]
fn energy_is_conserved_work_in_equals_stored_plus_dissipated() {
    let model = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&model).unwrap();
    let rate = 20000.0;
    let opts = SimOptions { duration_s: 5.0, rate_hz: rate };
    let mut road = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
    let r = wbv::sim::simulate(&sys, &mut road, &opts).unwrap();
    let n = r.samples;
    let dt = r.dt;
    // Road velocity at each contact, from the same road.
    let nc = sys.contacts.len();
    let (mut u, mut ud) = (vec![0.0; nc * n], vec![0.0; nc * n]);
    SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap().fill(0, dt, n, &mut u, &mut ud);
    let mut power_in = vec![0.0; n];
    let mut dissipated = vec![0.0; n];
    for l in &sys.links {
        let f = r.get(&l.name, OutputKind::Force).unwrap();
        let d = r.get(&l.name, OutputKind::Deflection).unwrap();
        for k in 0..n {
            if let Some(j) = l.contact {
                // The road pushes the link's lower end with −f while moving at u̇.
                power_in[k] += -f[k] * ud[j * n + k];
            }
            if l.c > 0.0 {
                let ddot = (f[k] - l.k * d[k]) / l.c;
                dissipated[k] += l.c * ddot * ddot;
            }
        }
    }
    let energy = |k: usize| {
        let mut e = 0.0;
        for (i, dof) in sys.dofs.iter().enumerate() {
            let v = r.get(&dof.name, OutputKind::Velocity).unwrap()[k];
            e += 0.5 * sys.m[(i, i)] * v * v;
        }
        for l in &sys.links {
            let d = r.get(&l.name, OutputKind::Deflection).unwrap()[k];
            e += 0.5 * l.k * d * d;
        }
        e
    };
    let trapz = |x: &[f64]| x.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dt).sum::<f64>();
    let work = trapz(&power_in);
    let lost = trapz(&dissipated);
    let stored = energy(n - 1) - energy(0);
    let total_in: f64 = power_in.iter().map(|p| p.abs() * dt).sum();
    assert!((work - lost - stored).abs() < 1e-5 * total_in, "work {work} J, dissipated {lost} J, stored {stored} J");
}

#[test]
fn half_car_follows_the_road_quasi_statically() {
    // At ω → 0 every body moves with the road: K⁻¹ B_k · 1 = 1.
    let sys = LinearSystem::assemble(&presets::load("saravanan-half-car", &[]).unwrap()).unwrap();
    let one = [Complex::new(1.0, 0.0); 2];
    let q = freq::dof_amplitudes(&sys, 1e-9, &one).unwrap();
    for (i, d) in sys.dofs.iter().enumerate() {
        assert!((q[i] - 1.0).norm() < 1e-9, "{}: {}", d.name, q[i]);
    }
}

#[test]
fn rms_of_a_sine_is_amplitude_over_root_two() {
    let x: Vec<f64> = (0..1000).map(|i| (2.0 * std::f64::consts::PI * i as f64 / 100.0).sin()).collect();
    assert_abs_diff_eq!(rms(&x), 1.0 / 2f64.sqrt(), epsilon = 1e-12);
}
