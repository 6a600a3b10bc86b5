//! Tyres that leave the ground and seats that hit their stops (issue 14): the piecewise-linear
//! simulation against closed forms, an independent integrator with event location, the energy
//! balance across switches (driven and free) and the linear run. The format's bad inputs (stops
//! with zero or negative travel, a unilateral link between bodies, an equilibrium already on a
//! stop, a body with no path to ground) are tested through the CLI, in
//! `crates/wbv-cli/tests/nonlinear_cli.rs` (`bad_nonlinear_input_is_refused_clearly`).

mod support;

use support::{model, Step};
use wbv::assembly::OutputKind;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::road::{RoadInput, SineRoad, SineSpec};
use wbv::sim::piecewise::{ElementKind, PiecewiseSimulator};
use wbv::sim::validity::LinearValidity;
use wbv::sim::Simulator;
use wbv::{presets, LinearSystem, Model};

const G: f64 = STANDARD_GRAVITY;

fn prepared(m: &Model, rate: f64) -> (LinearSystem, PiecewiseSimulator) {
    let sys = LinearSystem::assemble(m).unwrap();
    let statics = Statics::new(m, &sys, G).unwrap();
    let sim = PiecewiseSimulator::new(m, &sys, &statics, rate).unwrap();
    (sys, sim)
}

fn drop_model(c: f64) -> Model {
    model(&format!(
        r#"
[model]
name = "drop"
[[body]]
name = "mass"
mass = 100.0
[[contact]]
name = "ground"
[[link]]
name = "tyre"
upper = "mass"
lower = "ground"
k = 1.0e5
c = {c}
contact = "unilateral"
"#
    ))
}

/// The closed form of one bounce of a mass m on a unilateral spring k and damper c, landing at
/// speed v0: y = gap (negative in contact), m ÿ = −k y − c ẏ − m g from y = 0, ẏ = −v0, until the
/// force k y + c ẏ returns to zero. Returns (contact time, gap and its rate at separation).
fn bounce(m: f64, k: f64, c: f64, v0: f64) -> (f64, f64, f64) {
    let w = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let yeq = -m * G / k;
    let a = -yeq;
    let b = (-v0 + zeta * w * a) / wd;
    let y = |t: f64| yeq + (-zeta * w * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
    let yd = |t: f64| (-zeta * w * t).exp() * ((-zeta * w * a + wd * b) * (wd * t).cos() + (-zeta * w * b - wd * a) * (wd * t).sin());
    let force = |t: f64| k * y(t) + c * yd(t);
    // The force is compressive (negative) from just after landing until the first zero.
    let (mut lo, mut hi) = (1e-9, 1e-9);
    while force(hi) < 0.0 {
        lo = hi;
        hi += 1e-4;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if force(mid) < 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let t = 0.5 * (lo + hi);
    (t, y(t), yd(t))
}

/// A mass dropped on a unilateral spring-damper: the first landing, the contact time, the
/// rebound speed and the flight after it against the closed forms (free fall, the damped
/// oscillator until the force returns to zero, the ballistic flight from where that left it).
#[test]
fn dropped_mass_lands_bounces_and_flies_as_the_closed_form() {
    for c in [0.0, 400.0] {
        let m = drop_model(c);
        let (_, sim) = prepared(&m, 1000.0);
        // The road drops 50 mm at t = 0: the mass, at rest 9.8 mm above its unloaded spring,
        // falls from 40.2 mm.
        let d = 0.05;
        let run = sim.run(&mut Step(-d, 1), 3000, &[0, 1, 2]).unwrap();
        let flights: Vec<_> = run.outcome.intervals.iter().filter(|iv| iv.element == 0).collect();
        assert!(flights.len() >= 3, "c = {c}: flights {flights:?}");
        let (k, mass) = (1.0e5, 100.0);
        let h0 = d - mass * G / k;
        let tf = (2.0 * h0 / G).sqrt();
        let v0 = G * tf;
        let (tc, yc, vc) = bounce(mass, k, c, v0);
        // Flight from the separation (gap yc ≤ 0, rate vc) back to gap 0.
        let tfl = (vc + (vc * vc + 2.0 * G * yc).sqrt()) / G;
        let close =
            |what: &str, got: f64, want: f64, tol: f64| assert!((got - want).abs() <= tol, "c = {c}: {what} {got} s or m/s, closed form {want} (error {:e})", got - want);
        close("first flight start", flights[0].start_s, 0.0, 0.0);
        close("first landing", flights[0].end_s, tf, 1e-12);
        close("contact time", flights[1].start_s - flights[0].end_s, tc, 1e-10);
        close("rebound speed", flights[1].speed_mps, vc, 1e-9);
        close("flight time", flights[1].end_s - flights[1].start_s, tfl, 1e-10);
        eprintln!("c = {c}: landing {tf:.6} s at {v0:.4} m/s, contact {tc:.6} s, rebound {vc:.4} m/s, flight {tfl:.6} s; {} switches", run.outcome.switches);
        // While in the air the mass falls freely: its acceleration is −g at every sample of
        // the first flight but the last (the landing sample may be in contact).
        let acc = run.response.get("mass", OutputKind::Acceleration).unwrap();
        let last = (flights[0].end_s * 1000.0).floor() as usize;
        for (i, a) in acc.iter().enumerate().take(last) {
            assert!((a + G).abs() < 1e-9, "c = {c}: sample {i}: acceleration {a} in free fall");
        }
    }
}

/// A nonlinear model that never leaves its linear range equals the linear run: the paper's
/// half car with unilateral tyres and seat stops over a 2 mm sine, every output, to 1e-12 of
/// each series' peak, with no switch at all.
#[test]
fn nonlinear_model_within_its_linear_range_equals_the_linear_run() {
    let m = presets::load("saravanan-half-car", &[]).unwrap();
    assert!(m.is_nonlinear(), "the preset declares unilateral tyres and seat stops");
    let (sys, sim) = prepared(&m, 1000.0);
    let lin = Simulator::new(&sys, 1000.0);
    let rows: Vec<usize> = (0..lin.output_map().names.len()).collect();
    let spec = SineSpec { amplitude_m: 0.002, ..SineSpec::PAPER_DEFAULT };
    let samples = 20_000;
    let a = lin.run(&mut SineRoad::new(&m, spec).unwrap(), samples, &rows).unwrap();
    let b = sim.run(&mut SineRoad::new(&m, spec).unwrap(), samples, &rows).unwrap();
    assert_eq!(b.outcome.switches, 0);
    let mut worst: f64 = 0.0;
    for i in 0..rows.len() {
        let (x, y) = (a.series(i), b.response.series(i));
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(err <= 1e-12 * scale, "{} {:?}: {err:e} of {scale:e}", a.names[i], a.kinds[i]);
        worst = worst.max(err / scale);
        let (ra, rb) = (a.stats(i).rms(), b.response.stats(i).rms());
        assert!((ra - rb).abs() <= 1e-12 * ra.max(1e-300), "{} r.m.s.", a.names[i]);
    }
    eprintln!("linear range: worst difference {worst:.1e} of the peak");
    // Each tyre's lowest and largest load, tracked by the guard scan on its gap, against the
    // linear run's force series of the link: load = static load − dynamic force (tension
    // positive), at every sample but the last (whose step is not taken).
    for t in &b.outcome.tyres {
        let f = a.get(&t.link, OutputKind::Force).unwrap();
        let f = &f[..samples - 1];
        let lowest = t.static_load_n - f.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
        let largest = t.static_load_n - f.iter().fold(f64::INFINITY, |m, &x| m.min(x));
        assert!(lowest > 0.0 && lowest < t.static_load_n && largest > t.static_load_n, "{}: {lowest} < {} < {largest} N", t.link, t.static_load_n);
        assert!((t.min_load_n - lowest).abs() <= 1e-9 * t.static_load_n, "{}: lowest load {} N, linear run {lowest} N", t.link, t.min_load_n);
        assert!((t.peak_load_n - largest).abs() <= 1e-9 * t.static_load_n, "{}: peak load {} N, linear run {largest} N", t.link, t.peak_load_n);
    }
}

/// A road input given sample by sample.
struct Samples(Vec<f64>);

impl RoadInput for Samples {
    fn contacts(&self) -> usize {
        1
    }
    fn fill(&mut self, k0: usize, _dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        for i in 0..len {
            u[i] = self.0[(k0 + i).min(self.0.len() - 1)];
            udot[i] = 0.0;
        }
    }
    fn describe(&self) -> String {
        "samples".into()
    }
}

fn seat_model() -> Model {
    model(
        r#"
[model]
name = "seat on stops"
seat = "seat"
[[body]]
name = "seat"
mass = 80.0
[[contact]]
name = "floor"
[[link]]
name = "suspension"
upper = "seat"
lower = "floor"
k = 6000.0
c = 300.0
stops = { extension = 0.03, compression = 0.03, k = 2.0e5, c = 500.0 }
"#,
    )
}

/// The seat's law for the reference integrator: its acceleration from the gap δ = q − u, its
/// rate and which stops are engaged, with the same rule as the simulator's (engaged while gap
/// and force are negative).
struct SeatLaw {
    m: f64,
    k: f64,
    c: f64,
    kb: f64,
    cb: f64,
    travel: f64,
}

impl SeatLaw {
    /// (gap, force) of the compression (0) and extension (1) stops at deflection d, rate v.
    fn stop(&self, side: usize, d: f64, v: f64) -> (f64, f64) {
        let (s, sd) = if side == 0 { (d + self.travel, v) } else { (self.travel - d, -v) };
        (s, self.kb * s + self.cb * sd)
    }
    fn accel(&self, d: f64, v: f64, engaged: [bool; 2]) -> f64 {
        let mut f = -(self.k * d + self.c * v);
        for (side, &on) in engaged.iter().enumerate() {
            if on {
                let (_, phi) = self.stop(side, d, v);
                // φ acts against the gap's direction: +φ pushes up for compression, down for extension.
                f += if side == 0 { -phi } else { phi };
            }
        }
        f / self.m
    }
}

/// Dormand–Prince 5(4) step of y' = f(t, y) for a 2-vector: (y at t + h, error estimate).
fn dopri(f: &dyn Fn(f64, [f64; 2]) -> [f64; 2], t: f64, y: [f64; 2], h: f64) -> ([f64; 2], f64) {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
    const B4: [f64; 7] = [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];
    let mut k = [[0.0; 2]; 7];
    for s in 0..7 {
        let mut ys = y;
        for (j, kj) in k.iter().enumerate().take(s) {
            for d in 0..2 {
                ys[d] += h * A[s][j] * kj[d];
            }
        }
        k[s] = f(t + C[s] * h, ys);
    }
    let mut y5 = y;
    let mut err: f64 = 0.0;
    for d in 0..2 {
        let (mut a5, mut a4) = (0.0, 0.0);
        for s in 0..7 {
            a5 += B5[s] * k[s][d];
            a4 += B4[s] * k[s][d];
        }
        y5[d] += h * a5;
        err = err.max((h * (a5 - a4)).abs() / (1e-13 + 1e-12 * y5[d].abs()));
    }
    (y5, err)
}

/// The reference: the seat (q, q̇) integrated by adaptive Dormand–Prince at a 1e-12 relative
/// tolerance, sample interval by sample interval (the road is linear within each, as the
/// simulator's hold makes it), every switch located by bisection of the step to 1e-14 s.
/// Returns q at the samples and the instants at which a stop was engaged.
fn reference(law: &SeatLaw, u: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let mut y = [0.0, 0.0];
    let mut engaged = [false; 2];
    let mut out = vec![0.0];
    let mut impacts = Vec::new();
    let mut h = dt / 8.0;
    for k in 0..u.len() - 1 {
        let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
        let r = (u[k + 1] - u[k]) / dt;
        let road = |t: f64| u[k] + r * (t - t0);
        let state_of = |t: f64, y: [f64; 2], engaged: [bool; 2]| {
            let (d, v) = (y[0] - road(t), y[1] - r);
            std::array::from_fn::<bool, 2, _>(|s| {
                let (gap, phi) = law.stop(s, d, v);
                if engaged[s] {
                    !(gap >= 0.0 || phi >= 0.0)
                } else {
                    gap < 0.0 && phi < 0.0
                }
            })
        };
        let mut t = t0;
        // The slope of the road changes at the sample, and with it a damped bumper's force.
        let start = state_of(t0, y, engaged);
        for s in 0..2 {
            let gap = law.stop(s, y[0] - road(t0), y[1] - r).0;
            if start[s] && !engaged[s] && gap > -1e-12 {
                impacts.push(t0);
            }
        }
        engaged = start;
        while t < t1 - 1e-15 {
            let f = |tt: f64, yy: [f64; 2]| [yy[1], law.accel(yy[0] - road(tt), yy[1] - r, engaged)];
            let step = h.min(t1 - t);
            let (yn, err) = dopri(&f, t, y, step);
            if err > 1.0 {
                h = step * (0.9 * err.powf(-0.2)).max(0.2);
                continue;
            }
            let now = state_of(t + step, yn, engaged);
            if now != engaged {
                // Bisect the step for the first instant the state differs.
                let (mut lo, mut hi) = (0.0, step);
                while hi - lo > 1e-14 {
                    let mid = 0.5 * (lo + hi);
                    let (ym, _) = dopri(&f, t, y, mid);
                    if state_of(t + mid, ym, engaged) == engaged {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let (yh, _) = dopri(&f, t, y, hi);
                let next = state_of(t + hi, yh, engaged);
                for s in 0..2 {
                    // An impact closes the gap; a bumper released by its force while still
                    // compressed and taken up again is the same contact.
                    let gap = law.stop(s, yh[0] - road(t + hi), yh[1] - r).0;
                    if next[s] && !engaged[s] && gap > -1e-12 {
                        impacts.push(t + hi);
                    }
                }
                engaged = next;
                y = yh;
                t += hi;
                continue;
            }
            y = yn;
            t += step;
            h = step * (0.9 * err.max(1e-10).powf(-0.2)).min(5.0);
        }
        out.push(y[0]);
    }
    (out, impacts)
}

/// A seat on its stops under a large sine (40 mm at 2 Hz on a ±30 mm stroke): the impact
/// instants and the seat's motion against the independent integrator above, to 1e-6 of the
/// stroke (an instant's error counted as the distance the seat covers in it).
#[test]
fn seat_on_stops_matches_an_independent_integrator_with_events() {
    let m = seat_model();
    let rate = 1000.0;
    let (_, sim) = prepared(&m, rate);
    let samples = 4000;
    let mut road = SineRoad::new(&m, SineSpec { amplitude_m: 0.04, wavelength_m: 1.0, speed_mps: 2.0, right_phase_rad: 0.0 }).unwrap();
    let (mut u, mut ud) = (vec![0.0; samples], vec![0.0; samples]);
    road.fill(0, 1.0 / rate, samples, &mut u, &mut ud);
    let run = sim.run(&mut Samples(u.clone()), samples, &[0, 1]).unwrap();
    let law = SeatLaw { m: 80.0, k: 6000.0, c: 300.0, kb: 2.0e5, cb: 500.0, travel: 0.03 };
    let (q_ref, impacts_ref) = reference(&law, &u, 1.0 / rate);
    let stroke = 0.06;
    let q = run.response.series(0);
    let v = run.response.series(1);
    let worst = q.iter().zip(&q_ref).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-6 * stroke, "seat displacement differs by {worst:e} m");
    let mut impacts: Vec<(f64, f64)> =
        run.outcome.intervals.iter().filter(|iv| sim.elements()[iv.element].kind != ElementKind::Tyre && !iv.resumed).map(|iv| (iv.start_s, iv.speed_mps)).collect();
    assert_eq!(impacts.len(), run.outcome.stops.iter().map(|s| s.impacts).sum::<usize>());
    impacts.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(impacts.len() >= 10, "expected many impacts, got {}", impacts.len());
    assert_eq!(impacts.len(), impacts_ref.len(), "impacts {impacts:?} vs reference {impacts_ref:?}");
    let mut worst_t: f64 = 0.0;
    for ((t, speed), tr) in impacts.iter().zip(&impacts_ref) {
        let dist = (t - tr).abs() * speed;
        worst_t = worst_t.max((t - tr).abs());
        assert!(dist <= 1e-6 * stroke, "impact at {t} s vs reference {tr} s: {:e} s at {speed} m/s", t - tr);
    }
    let vmax = v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    eprintln!("seat on stops: {} impacts, instants within {worst_t:.1e} s, displacement within {worst:.1e} m (peak speed {vmax:.3} m/s)", impacts.len());
}

/// The issue's case: the paper's half car over ISO 8608 class E at 5 m/s for 120 s. The tyres
/// leave the road and the seat hits its stops; while a tyre is in the air its force output is
/// minus its preload (it carries nothing), in contact its total load is never tensile, and the
/// seat never passes its stops by more than the bumpers yield. Road seed 5: on the default
/// seed (1) of today's road generator no tyre leaves the road at 5 m/s (the rear tyre's
/// smallest load in the linear run is 930 N), only the seat hits its stops; seed 5 lifts the
/// rear tyre once.
#[test]
fn half_car_over_class_e_flies_and_hits_its_stops() {
    let m = presets::load("saravanan-half-car", &[]).unwrap();
    let (sys, sim) = prepared(&m, 1000.0);
    let statics = Statics::new(&m, &sys, G).unwrap();
    let spec = wbv::road::RoadSpec::parse("iso8608:E,seed=5", &Default::default()).unwrap();
    let mut road = spec.road(&m, 5.0, 120.0).unwrap();
    let map = sim.output_map();
    let rows: Vec<usize> = ["front_tyre", "rear_tyre", "seat-body"]
        .iter()
        .map(|n| map.row(n, OutputKind::Force).unwrap())
        .chain([map.row("seat-body", OutputKind::Deflection).unwrap(), map.row("seat", OutputKind::Acceleration).unwrap()])
        .collect();
    let t = std::time::Instant::now();
    let _linear = Simulator::new(&sys, 1000.0).run(&mut spec.road(&m, 5.0, 120.0).unwrap(), 120_000, &rows).unwrap();
    eprintln!("linear run: {:.2?}", t.elapsed());
    let t = std::time::Instant::now();
    let run = sim.run(&mut road, 120_000, &rows).unwrap();
    let took = t.elapsed();
    let lv = LinearValidity::from_time_run(&m, &statics, &{
        let all: Vec<usize> = (0..map.names.len()).collect();
        Simulator::new(&sys, 1000.0).run(&mut spec.road(&m, 5.0, 120.0).unwrap(), 120_000, &all).unwrap()
    });
    for w in &lv.warnings {
        eprintln!("linear: {}", w.message());
    }
    eprintln!("{:?}", lv.tyres);
    let o = &run.outcome;
    eprintln!("class E, 5 m/s, 120 s: {} switches, {} configurations, {} steps redone, {took:.2?} (dev profile)", o.switches, o.configurations, o.steps_redone);
    for ty in &o.tyres {
        eprintln!(
            "  {}: {} flights, {:.3} s in the air ({:.2} %), longest {:.4} s",
            ty.link,
            ty.flights,
            ty.time_in_air_s,
            100.0 * ty.fraction_in_air,
            ty.longest_flight_s
        );
    }
    for st in &o.stops {
        eprintln!(
            "  {} {:?}: {} impacts ({:.0}/h), peak force {:.0} N, max speed {:.3} m/s",
            st.link, st.side, st.impacts, st.impacts_per_hour, st.peak_force_n, st.max_impact_speed_mps
        );
    }
    assert!(o.tyres.iter().any(|t| t.flights > 0), "a tyre leaves the road");
    assert!(o.stops.iter().any(|s| s.impacts > 0), "the seat hits a stop");
    for (i, name) in ["front_tyre", "rear_tyre"].iter().enumerate() {
        let load0 = -statics.link(name).unwrap().force_n;
        let min = run.response.series(i).iter().map(|f| load0 - f).fold(f64::INFINITY, f64::min);
        assert!(min >= -1e-6 * load0, "{name}: total load {min} N");
    }
}

/// A base sine sampled on the grid, with u̇ at each sample the slope of the step that starts
/// there: the first-order hold the simulator steps on is then the base motion itself (u linear
/// within each step, u̇ = r_k), so the recorded link forces are the ones acting just after each
/// sample.
struct HeldSine {
    amplitude: f64,
    omega: f64,
}

impl HeldSine {
    fn u(&self, k: usize, dt: f64) -> f64 {
        self.amplitude * (self.omega * k as f64 * dt).sin()
    }
}

impl RoadInput for HeldSine {
    fn contacts(&self) -> usize {
        1
    }
    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        for i in 0..len {
            u[i] = self.u(k0 + i, dt);
            udot[i] = (self.u(k0 + i + 1, dt) - u[i]) / dt;
        }
    }
    fn describe(&self) -> String {
        "held sine".into()
    }
}

/// ∫ f dt over a run of steps in which f is smooth but for jumps at the instants `switches`
/// (sorted): `left[k]` and `right[k]` are f at the start and the end of step k in the
/// configuration of that end. Switch-free steps by the trapezoid; a step holding a switch at t*
/// as its two pieces, each the straight line through its end value with the slope of the
/// neighbouring step on its side (that step must itself hold no switch), so the jump is
/// integrated exactly and the pieces to O(dt³).
fn integrate_across(dt: f64, left: &[f64], right: &[f64], switches: &[f64]) -> f64 {
    let steps = left.len();
    let mut at: Vec<Option<f64>> = vec![None; steps];
    for &t in switches {
        let k = (t / dt).floor() as usize;
        assert!(k >= 1 && k + 2 < steps, "a switch at {t} s too near the run's ends");
        assert!(at[k].is_none() && at[k - 1].is_none() && at[k + 1].is_none(), "two switches within two steps near {t} s");
        at[k] = Some(t);
    }
    let mut sum = 0.0;
    for k in 0..steps {
        sum += match at[k] {
            None => 0.5 * dt * (left[k] + right[k]),
            Some(t) => {
                let (a, b) = (t - k as f64 * dt, (k + 1) as f64 * dt - t);
                let slope_l = (right[k - 1] - left[k - 1]) / dt;
                let slope_r = (right[k + 1] - left[k + 1]) / dt;
                a * (left[k] + 0.5 * slope_l * a) + b * (right[k] - 0.5 * slope_r * b)
            }
        };
    }
    sum
}

/// Energy balance across switches: a seat on its stops driven by a large base sine (50 mm at
/// 2 Hz on a ±30 mm stroke), recorded at 20 kHz for 4 s. The work the base does, −∫F·u̇ dt with
/// F the suspension's recorded force (static + dynamic, bumper included) and u̇ the held slope,
/// equals the change of the seat's energy (kinetic, gravity, the suspension spring, the
/// bumpers' springs while engaged) plus what is lost: the main damper's ∫c·δ̇² dt, the bumpers'
/// ∫c_b·ṡ² dt while engaged, and the energy ½k_b·s² a damped bumper still holds when its force
/// turns round and it lets go (the contact law drops it; taken back when a bumper is taken up
/// again while compressed). Each term from the recorded series; the switch instants from the
/// outcome. The quadrature is second order away from the switches and integrates the jumps at
/// them exactly, so the residual is the trapezoid's O(dt²) error: a tolerance of 1e-6 of the
/// input work, and the residual at 10 kHz about four times the one at 20 kHz (were a jump
/// mishandled, it would fall only as dt).
#[test]
fn energy_balances_across_the_switches_of_a_seat_on_its_stops() {
    let m = seat_model();
    let (mass, k, c, kb, cb) = (80.0, 6000.0, 300.0, 2.0e5, 500.0);
    let balance = |rate: f64| -> (f64, f64, usize) {
        let (sys, sim) = prepared(&m, rate);
        let statics = Statics::new(&m, &sys, G).unwrap();
        let d0 = statics.link("suspension").unwrap().deflection_m;
        let f0 = k * d0;
        assert!((f0 + mass * G).abs() < 1e-9 * mass * G, "static force {f0} N");
        let dt = 1.0 / rate;
        let samples = (4.0 * rate) as usize + 1;
        let map = sim.output_map();
        let rows = [
            map.row("seat", OutputKind::Displacement).unwrap(),
            map.row("seat", OutputKind::Velocity).unwrap(),
            map.row("suspension", OutputKind::Deflection).unwrap(),
            map.row("suspension", OutputKind::Force).unwrap(),
        ];
        let mut base = HeldSine { amplitude: 0.05, omega: 2.0 * std::f64::consts::PI * 2.0 };
        let run = sim.run(&mut base, samples, &rows).unwrap();
        let (q, v, d, f) = (run.response.series(0), run.response.series(1), run.response.series(2), run.response.series(3));
        let u: Vec<f64> = (0..samples).map(|i| base.u(i, dt)).collect();
        let r: Vec<f64> = (0..samples).map(|i| (base.u(i + 1, dt) - u[i]) / dt).collect();
        // The stops' elements and their stays.
        let stops: Vec<(usize, f64, f64)> = sim.elements().iter().enumerate().filter(|(_, e)| e.kind != ElementKind::Tyre).map(|(i, e)| (i, e.sign, e.offset)).collect();
        let end = (samples - 1) as f64 * dt;
        let stays: Vec<_> = run.outcome.intervals.iter().filter(|iv| stops.iter().any(|s| s.0 == iv.element)).collect();
        let impacts = stays.iter().filter(|iv| !iv.resumed).count();
        assert!(impacts > 10, "only {impacts} impacts");
        let mut switches: Vec<f64> = stays.iter().flat_map(|iv| [iv.start_s, iv.end_s]).filter(|&t| t > 0.0 && t < end).collect();
        switches.sort_by(f64::total_cmp);
        // The engaged stop (sign, offset) at t in the configuration of the step ending there
        // (`end_side`) or starting there.
        let engaged = |t: f64, end_side: bool| -> Option<(f64, f64)> {
            stays.iter().find(|iv| if end_side { iv.start_s < t && t <= iv.end_s } else { iv.start_s <= t && t < iv.end_s }).map(|iv| {
                let s = stops.iter().find(|s| s.0 == iv.element).unwrap();
                (s.1, s.2)
            })
        };
        // δ = q − u, and the recorded force is the law's, bumper included.
        for i in 0..samples {
            assert!((d[i] - (q[i] - u[i])).abs() < 1e-12, "sample {i}: deflection");
            let t = i as f64 * dt;
            let rate_d = v[i] - r[i];
            let mut want = k * d[i] + c * rate_d;
            if let Some((sign, off)) = engaged(t, false) {
                want += sign * (kb * (sign * d[i] + off) + cb * sign * rate_d);
            }
            assert!((f[i] - want).abs() < 1e-9 * (1.0 + want.abs()), "sample {i}: force {} N, law {want} N", f[i]);
        }
        // Each integrand at both ends of every step, in the step's configuration (δ̇ = q̇ − r_k
        // within step k; the force at its end with that slope).
        let steps = samples - 1;
        let (mut w_l, mut w_r, mut dm_l, mut dm_r, mut db_l, mut db_r) =
            (vec![0.0; steps], vec![0.0; steps], vec![0.0; steps], vec![0.0; steps], vec![0.0; steps], vec![0.0; steps]);
        for i in 0..steps {
            let (ta, tb) = (i as f64 * dt, (i + 1) as f64 * dt);
            let (ra, rb) = (v[i] - r[i], v[i + 1] - r[i]);
            let ce_b = c + engaged(tb, true).map_or(0.0, |_| cb);
            w_l[i] = -(f0 + f[i]) * r[i];
            w_r[i] = -(f0 + f[i + 1] + ce_b * (r[i + 1] - r[i])) * r[i];
            dm_l[i] = c * ra * ra;
            dm_r[i] = c * rb * rb;
            db_l[i] = engaged(ta, false).map_or(0.0, |_| cb * ra * ra);
            db_r[i] = engaged(tb, true).map_or(0.0, |_| cb * rb * rb);
        }
        let work = integrate_across(dt, &w_l, &w_r, &switches);
        let damper = integrate_across(dt, &dm_l, &dm_r, &switches);
        let bumpers = integrate_across(dt, &db_l, &db_r, &switches);
        // A bumper's gap where it let go (or was taken up again), from the cubic through the
        // step's deflections and rates.
        let gap_at = |t: f64, sign: f64, off: f64| -> f64 {
            let i = (t / dt).floor() as usize;
            let h = (t - i as f64 * dt) / dt;
            let (h00, h10, h01, h11) = (2.0 * h.powi(3) - 3.0 * h * h + 1.0, h.powi(3) - 2.0 * h * h + h, -2.0 * h.powi(3) + 3.0 * h * h, h.powi(3) - h * h);
            let delta = h00 * d[i] + h10 * dt * (v[i] - r[i]) + h01 * d[i + 1] + h11 * dt * (v[i + 1] - r[i]);
            sign * delta + off
        };
        let mut dropped = 0.0;
        for iv in &stays {
            let s = stops.iter().find(|s| s.0 == iv.element).unwrap();
            if iv.end_s < end {
                dropped += 0.5 * kb * gap_at(iv.end_s, s.1, s.2).powi(2);
            }
            if iv.resumed {
                dropped -= 0.5 * kb * gap_at(iv.start_s, s.1, s.2).powi(2);
            }
        }
        let energy = |i: usize| {
            let t = i as f64 * dt;
            let bump = engaged(t, i > 0).map_or(0.0, |(sign, off)| 0.5 * kb * (sign * d[i] + off).powi(2));
            0.5 * mass * v[i] * v[i] + mass * G * q[i] + 0.5 * k * (d0 + d[i]).powi(2) + bump
        };
        let de = energy(samples - 1) - energy(0);
        let residual = work - (de + damper + bumpers + dropped);
        eprintln!(
            "{rate} Hz: work in {work:.6} J = ΔE {de:.6} + damper {damper:.6} + bumpers {bumpers:.6} + let go {dropped:.3e} J; residual {residual:.3e} J ({:.2e} of the work), {impacts} impacts, {} switches",
            residual / work,
            switches.len()
        );
        (work, residual, impacts)
    };
    let (work, residual, _) = balance(20_000.0);
    assert!(residual.abs() <= 1e-6 * work, "residual {residual:e} J of {work} J");
    let (_, coarse, _) = balance(10_000.0);
    let ratio = coarse / residual;
    assert!((3.0..5.0).contains(&ratio), "residual falls by {ratio} when dt halves, not by four");
}

/// The unforced case: the mass dropped on a damped unilateral spring (40 mm, c = 400 N·s/m),
/// recorded at 20 kHz for 1.5 s. Its energy (kinetic, gravity, the tyre's spring while on the
/// road) never grows from sample to sample; in each flight it is constant; and from one flight
/// to the next it falls by exactly what the contact between them dissipated: the damper's
/// ∫c·ẏ² dt from the landing to the lift-off, plus the ½k·s² the spring still held when the
/// force k·s + c·ṡ reached zero (s = −c·ṡ/k, ṡ the lift-off speed the outcome gives), which
/// the contact law drops. The dissipation is integrated by the trapezoid corrected with the
/// recorded accelerations (error O(dt⁴)), its end pieces (under a step) the same way from the
/// instants of the outcome, the free fall on their flight side and the law's acceleration at
/// the instant: a tolerance of 1e-9 of each bounce's loss, far above that error and the
/// rounding (1e-16 of the energy's parts), far below what a switch mislocated by 1e-9 s or a
/// dropped ½k·s² (1e-2 of the loss) would leave.
#[test]
fn dropped_mass_loses_at_each_bounce_what_the_contact_dissipates() {
    let (mass, k, c) = (100.0, 1.0e5, 400.0);
    let m = drop_model(c);
    let rate = 20_000.0;
    let dt = 1.0 / rate;
    let (sys, sim) = prepared(&m, rate);
    let d0 = Statics::new(&m, &sys, G).unwrap().link("tyre").unwrap().deflection_m;
    let map = sim.output_map();
    let rows = [
        map.row("mass", OutputKind::Displacement).unwrap(),
        map.row("mass", OutputKind::Velocity).unwrap(),
        map.row("mass", OutputKind::Acceleration).unwrap(),
        map.row("tyre", OutputKind::Deflection).unwrap(),
    ];
    let samples = 30_001;
    let run = sim.run(&mut Step(-0.05, 1), samples, &rows).unwrap();
    let (q, v, a, d) = (run.response.series(0), run.response.series(1), run.response.series(2), run.response.series(3));
    let flights: Vec<_> = run.outcome.intervals.iter().filter(|iv| iv.element == 0).collect();
    let end = (samples - 1) as f64 * dt;
    assert!(flights.len() >= 4, "flights {flights:?}");
    let flying = |i: usize| {
        let t = i as f64 * dt;
        flights.iter().any(|iv| iv.start_s <= t && t < iv.end_s)
    };
    let energy: Vec<f64> = (0..samples).map(|i| 0.5 * mass * v[i] * v[i] + mass * G * q[i] + if flying(i) { 0.0 } else { 0.5 * k * (d0 + d[i]).powi(2) }).collect();
    let e0 = energy[0] - energy[samples - 1];
    // Rounding of the states (~1e-16 of the energy's parts, a few joules) is all it may gain.
    let rounding = 1e-12 * (mass * G * 0.05);
    let worst_gain = energy.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max);
    assert!(worst_gain <= rounding, "the energy grows by {worst_gain:e} J in a step");
    let mut worst_flight: f64 = 0.0;
    for iv in &flights {
        let (i0, i1) = ((iv.start_s / dt).ceil() as usize, ((iv.end_s / dt).ceil() as usize).min(samples));
        let (lo, hi) = energy[i0..i1].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), e| (l.min(*e), h.max(*e)));
        worst_flight = worst_flight.max(hi - lo);
    }
    assert!(worst_flight <= rounding, "energy not constant in flight: spread {worst_flight:e} J");
    let mut worst: f64 = 0.0;
    for pair in flights.windows(2) {
        let (landing, lift_off) = (pair[0].end_s, pair[1].start_s);
        if lift_off >= end {
            break;
        }
        let flight_energy = |iv: &wbv::sim::piecewise::Interval| {
            let i = ((iv.start_s / dt).ceil() as usize).min(samples - 1);
            energy[i]
        };
        let (e_before, e_after) = (flight_energy(pair[0]), flight_energy(pair[1]));
        let (ia, ib) = ((landing / dt).floor() as usize, (lift_off / dt).floor() as usize);
        assert!(ib > ia + 1, "a contact shorter than a step");
        let f = |i: usize| c * v[i] * v[i];
        let fd = |i: usize| 2.0 * c * v[i] * a[i];
        // Velocities at the switch instants from the flight side: free fall is exact.
        let v_land = v[ia] - G * (landing - ia as f64 * dt);
        let v_lift = v[ib + 1] + G * ((ib + 1) as f64 * dt - lift_off);
        // The end pieces by the same corrected trapezoid, the acceleration at the instants from
        // the law: at the landing the spring is unloaded and the damper pushes, −g − c·ẏ/m; at
        // the lift-off the force is zero, −g.
        let piece = |h: f64, f0: f64, fd0: f64, f1: f64, fd1: f64| 0.5 * h * (f0 + f1) + h * h / 12.0 * (fd0 - fd1);
        let mut dissipated = piece((ia + 1) as f64 * dt - landing, c * v_land * v_land, 2.0 * c * v_land * (-G - c * v_land / mass), f(ia + 1), fd(ia + 1))
            + piece(lift_off - ib as f64 * dt, f(ib), fd(ib), c * v_lift * v_lift, -2.0 * c * v_lift * G);
        for i in ia + 1..ib {
            dissipated += 0.5 * dt * (f(i) + f(i + 1)) + dt * dt / 12.0 * (fd(i) - fd(i + 1));
        }
        let s = -c * pair[1].speed_mps / k;
        assert!((v_lift - pair[1].speed_mps).abs() < 1e-9, "lift-off speed {v_lift} vs {}", pair[1].speed_mps);
        let held = 0.5 * k * s * s;
        let loss = e_before - e_after;
        let err = loss - (dissipated + held);
        worst = worst.max((err / loss).abs());
        eprintln!(
            "bounce at {landing:.6}–{lift_off:.6} s: energy {e_before:.6} → {e_after:.6} J, damper {dissipated:.6} J + spring let go {held:.6} J, residual {err:.2e} J"
        );
        assert!(err.abs() <= 1e-9 * loss, "bounce at {landing} s: lost {loss} J, dissipated {} J", dissipated + held);
    }
    eprintln!("drop: {} flights, energy lost {e0:.6} J, worst gain in a step {worst_gain:.1e} J, in-flight spread {worst_flight:.1e} J, worst bounce residual {worst:.1e} of its loss", flights.len());
}

/// The checks of a linear run gathered block by block as it streams (what `wbv simulate` does
/// without an output folder) equal those read from the stored series, on a run that breaks
/// them: class E at 5 m/s lifts the rear tyre and passes the seat's stroke.
#[test]
fn linear_validity_streamed_equals_stored() {
    let m = presets::load("saravanan-half-car", &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let statics = Statics::new(&m, &sys, G).unwrap();
    let spec = wbv::road::RoadSpec::parse("iso8608:E,seed=5", &Default::default()).unwrap();
    let sim = Simulator::new(&sys, 1000.0);
    let all: Vec<usize> = (0..sim.output_map().names.len()).collect();
    let stored = LinearValidity::from_time_run(&m, &statics, &sim.run(&mut spec.road(&m, 5.0, 60.0).unwrap(), 60_000, &all).unwrap());
    let mut checks = wbv::sim::validity::TimeRunChecks::new(&m, &statics);
    let reader: Vec<Option<usize>> = all.iter().map(|&r| checks.outputs.iter().position(|(n, k)| sim.output_map().row(n, *k) == Some(r))).collect();
    let watch: Vec<usize> = all.iter().copied().filter(|&r| reader[r].is_some()).collect();
    let (_, _) = sim
        .run_keeping(&mut spec.road(&m, 5.0, 60.0).unwrap(), 60_000, &all, &[], &watch, &mut |r, block| {
            if let Some(i) = reader[r] {
                checks.push(i, block);
            }
        })
        .unwrap();
    let streamed = checks.finish(&statics, 60_000);
    assert!(!stored.holds() && stored.tyres.len() == 2 && stored.travel.len() == 1, "{stored:?}");
    assert_eq!(streamed, stored);
}
