//! The seat test (issue 16, points 2, 3 and the bad inputs): a rigid seat's SEAT is 1, a
//! linear seat's time runs agree with the frequency domain, the damping test finds the FRF
//! peak, a measured pair of known ratio, and every bad input refused with its own error.

mod support;

use approx::assert_relative_eq;
use std::f64::consts::PI;
use wbv::seat_test::damping::frf_peak;
use wbv::seat_test::rig::{HEAVY_RANGE_KG, LIGHT_RANGE_KG};
use wbv::seat_test::{
    damping_test, measured_seat, seat_by_frequency, seat_by_time_runs, DampingOptions, InputClass, Occupant, RunOptions, SeatInputError, SeatTestError, TestPerson,
    TestRig,
};
use wbv::Model;

/// A seat part: `mass` kg on k and c over the base contact `floor`.
fn seat(mass: f64, k: f64, c: f64) -> Model {
    support::model(&format!(
        "[model]\nname = \"s\"\nseat = \"seat\"\n[[body]]\nname = \"seat\"\nmass = {mass}\n[[contact]]\nname = \"floor\"\n[[link]]\nupper = \"seat\"\nlower = \"floor\"\nk = {k}\nc = {c}\n"
    ))
}

fn preset(name: &str) -> Model {
    wbv::presets::load(name, &[]).unwrap()
}

/// The paper's seat without its end-stops: a linear seat.
fn linear_saravanan() -> Model {
    let mut m = preset("saravanan-seat");
    for l in &mut m.links {
        l.stops = None;
    }
    m
}

#[test]
fn rigid_seat_gives_seat_one_both_ways() {
    // 1e7 N/m under 60 kg: a mode at 65 Hz, far above every class's band.
    let s = seat(5.0, 1e7, 6e3);
    let rig = TestRig::new(&s, "stiff", TestPerson::light().mass_kg, &Occupant::Rigid).unwrap();
    let fn_hz = (1e7f64 / 60.0).sqrt() / (2.0 * PI);
    for class in [InputClass::Ag2, InputClass::Em6] {
        // Below its mode a stiff seat passes 1 + O((f/fn)²): bound it at the class's low-pass
        // corner doubled.
        let f = 2.0 * class.spec().low_pass.corner_hz;
        let tol = 3.0 * (f / fn_hz).powi(2);
        let fd = seat_by_frequency(&rig, class).unwrap();
        assert!((fd.seat - 1.0).abs() <= tol, "{class}: {} (tolerance {tol})", fd.seat);
        let td = seat_by_time_runs(&rig, class, &RunOptions { runs: 1, duration_s: 20.0, seed: 3, rate_hz: None, spectra: false }).unwrap();
        assert!((td.mean - 1.0).abs() <= tol, "{class}: {} (tolerance {tol})", td.mean);
        assert_relative_eq!(td.mean, fd.seat, max_relative = 2e-3);
    }
}

#[test]
fn frequency_domain_platform_aw_is_the_weighted_target() {
    // A check of the integral on its own: the platform's a_w from the plan against the time
    // signal's a_w (Wk digital filter) over a whole period.
    let rig = TestRig::new(&linear_saravanan(), "saravanan-seat", 55.0, &Occupant::Rigid).unwrap();
    let fd = seat_by_frequency(&rig, InputClass::Ag2).unwrap();
    let td = seat_by_time_runs(&rig, InputClass::Ag2, &RunOptions::default()).unwrap();
    for r in &td.runs {
        assert_relative_eq!(r.platform_aw, fd.platform_aw, max_relative = 5e-3);
    }
}

#[test]
fn linear_seat_time_runs_equal_frequency_domain() {
    for (class, person, occupant) in [
        (InputClass::Ag2, TestPerson::light(), Occupant::Rigid),
        (InputClass::Em3, TestPerson::heavy(), Occupant::Rigid),
        (InputClass::It1, TestPerson::heavy(), Occupant::Biodynamic { name: "wan-schimmels-4dof".into(), model: Box::new(preset("wan-schimmels-4dof")) }),
    ] {
        let rig = TestRig::new(&linear_saravanan(), "saravanan-seat", person.mass_kg, &occupant).unwrap();
        let fd = seat_by_frequency(&rig, class).unwrap();
        let td = seat_by_time_runs(&rig, class, &RunOptions::default()).unwrap();
        assert!(!td.nonlinear);
        assert!(td.agree, "{class}: runs disagree by {}", td.max_deviation);
        // The runs' statistical error (3 standard errors), plus what the time domain cannot
        // share with the integral: the lines sampling it (1/60 Hz apart) and the digital Wk
        // (within ISO 8041-1 tolerance of the analog one; 0.5 % of a ratio in the band).
        let allowed = 3.0 * td.standard_error + 5e-3 * fd.seat;
        assert!((td.mean - fd.seat).abs() <= allowed, "{class} {}: time {} vs frequency {} (allowed {allowed})", person.label, td.mean, fd.seat);
        // A suspension seat on these classes attenuates less than a rigid one would amplify:
        // the value is not trivially 1.
        assert!((fd.seat - 1.0).abs() > 0.05, "{class}: SEAT {}", fd.seat);
    }
}

#[test]
fn seeds_differ_only_where_end_stops_are_hit() {
    let rig = TestRig::new(&preset("saravanan-seat"), "saravanan-seat", 98.0, &Occupant::Rigid).unwrap();
    let td = seat_by_time_runs(&rig, InputClass::Em1, &RunOptions { runs: 3, duration_s: 30.0, seed: 5, rate_hz: None, spectra: false }).unwrap();
    assert!(td.nonlinear);
    assert_eq!(td.runs.len(), 3);
    assert!(td.runs.iter().all(|r| r.stop_impacts.is_some()));
    assert!(td.mean.is_finite() && td.mean > 0.0);
    // Agreement is what the runs show, computed, not assumed.
    assert_eq!(td.agree, td.max_deviation <= 0.05);
}

#[test]
fn damping_transmissibility_equals_frf_peak() {
    for (m, k, c) in [(4.537, 2943.0, 184.8), (10.0, 8000.0, 400.0)] {
        let s = seat(m, k, c);
        let d = damping_test(&s, "s", &DampingOptions::default()).unwrap();
        let rig = TestRig::new(&s, "s", 75.0, &Occupant::Rigid).unwrap();
        let (f_pk, t_pk) = frf_peak(&rig, d.range_hz.0, d.range_hz.1).unwrap();
        assert_relative_eq!(d.transmissibility, t_pk, max_relative = 1e-4);
        assert_relative_eq!(d.transmissibility, d.frf_peak.1, max_relative = 1e-4);
        // The peak is flat: its frequency is known less well than its height.
        assert_relative_eq!(d.resonance_hz, f_pk, max_relative = 2e-2);
        // Closed form of base excitation of one mass: peak of √((1+(2ζr)²)/((1−r²)²+(2ζr)²)).
        let mt = m + 75.0;
        let wn = (k / mt).sqrt();
        let z = c / (2.0 * (k * mt).sqrt());
        let t = |r: f64| ((1.0 + (2.0 * z * r).powi(2)) / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2))).sqrt();
        let r_pk = ((1.0 + 8.0 * z * z).sqrt() - 1.0).sqrt() / (2.0 * z);
        assert_relative_eq!(d.transmissibility, t(r_pk), max_relative = 1e-4);
        assert_relative_eq!(f_pk, r_pk * wn / (2.0 * PI), max_relative = 1e-3);
    }
}

#[test]
fn measured_pair_of_known_ratio() {
    let fs = 500.0;
    let n = 60 * 500;
    let platform: Vec<f64> = (0..n).map(|i| (2.0 * PI * 2.0 * i as f64 / fs).sin() + 0.5 * (2.0 * PI * 5.3 * i as f64 / fs).sin()).collect();
    let seat: Vec<f64> = platform.iter().map(|x| 0.63 * x).collect();
    let m = measured_seat(&platform, fs, &seat, fs).unwrap();
    assert_relative_eq!(m.seat, 0.63, max_relative = 1e-9);
    // a_w of the platform against the analog Wk at the two lines.
    let w = |f: f64| wbv_iso2631::Weighting::Wk.analog_response(f).0;
    let expect = ((w(2.0).powi(2) + 0.25 * w(5.3).powi(2)) / 2.0).sqrt();
    assert_relative_eq!(m.platform_aw, expect, max_relative = 0.03);
}

#[test]
fn bad_inputs_are_refused_with_their_errors() {
    // Unknown class: the list.
    match "AG4".parse::<InputClass>() {
        Err(SeatInputError::UnknownClass { known, .. }) => assert!(known.contains("AG1") && known.contains("EM9") && known.contains("IT4")),
        other => panic!("{other:?}"),
    }
    // A seat part without a base contact, and one with two (a vehicle).
    let mut none = seat(5.0, 3000.0, 200.0);
    none.contacts.clear();
    assert!(matches!(TestRig::new(&none, "none", 55.0, &Occupant::Rigid), Err(SeatTestError::BaseContact { count: 0, .. })));
    let car = preset("saravanan-half-car");
    let e = TestRig::new(&car, "saravanan-half-car", 55.0, &Occupant::Rigid).unwrap_err();
    assert!(matches!(e, SeatTestError::BaseContact { count: 2, .. }), "{e}");
    // Person masses outside the ranges, and the message says the ranges.
    for m in [51.9, 75.0, 103.5, f64::NAN, -1.0] {
        let e = TestPerson::with_mass(m).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains(&format!("{}–{} kg", LIGHT_RANGE_KG.0, LIGHT_RANGE_KG.1)) && text.contains(&format!("{}–{} kg", HEAVY_RANGE_KG.0, HEAVY_RANGE_KG.1)),
            "{text}"
        );
    }
    assert_relative_eq!(TestPerson::with_mass(53.0).unwrap().mass_kg, 53.0);
    // A sweep with no resonance in range (entirely above it).
    let e = damping_test(&linear_saravanan(), "saravanan-seat", &DampingOptions { range_hz: Some((3.0, 8.0)), ..Default::default() }).unwrap_err();
    assert!(matches!(e, SeatTestError::NoResonance { .. }), "{e}");
    // Measured pairs of different rates or lengths.
    let x = vec![0.1; 1000];
    assert!(matches!(measured_seat(&x, 500.0, &x, 400.0), Err(SeatTestError::Rates { .. })));
    assert!(matches!(measured_seat(&x, 500.0, &x[..900], 500.0), Err(SeatTestError::Lengths { platform: 1000, seat: 900 })));
    // Runs out of range.
    let rig = TestRig::new(&linear_saravanan(), "s", 55.0, &Occupant::Rigid).unwrap();
    assert!(matches!(seat_by_time_runs(&rig, InputClass::Ag1, &RunOptions { runs: 0, ..Default::default() }), Err(SeatTestError::RunCount { runs: 0 })));
    assert!(matches!(
        seat_by_time_runs(&rig, InputClass::Ag1, &RunOptions { duration_s: 1.0, ..Default::default() }),
        Err(SeatTestError::Input(SeatInputError::Duration { .. }))
    ));
}
