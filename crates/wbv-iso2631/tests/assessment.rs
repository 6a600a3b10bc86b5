//! The one multi-axis assessment: the Directive's bases and governing axes, hours, zones,
//! findings about the data, the frequency-domain forms, and offset invariance.

use rand::{Rng, SeedableRng};
use std::f64::consts::{PI, SQRT_2};
use wbv_iso2631::assessment::*;
use wbv_iso2631::record::G;
use wbv_iso2631::{Axis, Position, Purpose, Weighting};

const FS: f64 = 500.0;

fn sine(amp: f64, f: f64, secs: f64) -> Vec<f64> {
    (0..(secs * FS) as usize).map(|i| amp * (2.0 * PI * f * i as f64 / FS).sin()).collect()
}

fn noise(seed: u64, sigma: f64, secs: f64) -> Vec<f64> {
    // Band-limited Gaussian-ish noise: a sum of 200 random-phase sines from 0.5 to 60 Hz.
    let mut rng = rand_chacha::ChaCha20Rng::seed_from_u64(seed);
    let comps: Vec<(f64, f64)> = (0..200).map(|i| (0.5 + 59.5 * (i as f64 + rng.random::<f64>()) / 200.0, rng.random::<f64>() * 2.0 * PI)).collect();
    let a = sigma * (2.0 / comps.len() as f64).sqrt();
    (0..(secs * FS) as usize)
        .map(|i| {
            let t = i as f64 / FS;
            comps.iter().map(|(f, p)| a * (2.0 * PI * f * t + p).sin()).sum()
        })
        .collect()
}

fn assess(axes: &[(Axis, &[f64])], hours: Option<f64>) -> Assessment {
    let series: Vec<(AxisSpec, &[f64])> = axes.iter().map(|(a, x)| (AxisSpec::new(*a, a.name()), *x)).collect();
    assess_series(Setup::seat_health(hours), FS, &series, Vec::new(), Vec::new(), 0.0).unwrap()
}

/// a_w of a sine from the analog weighting: A·|W(f)|/√2.
fn sine_aw(amp: f64, f: f64, w: Weighting) -> f64 {
    amp * w.analog_response(f).0 / SQRT_2
}

#[test]
fn directive_annex_b_governing_axis_is_the_highest_of_1_4_awx_1_4_awy_awz() {
    // x at 1.5 Hz (Wd near its plateau), z at 6 Hz: 1.4·a_wx beats a_wz although a_wz > a_wx.
    let (x, y, z) = (sine(0.6, 1.5, 60.0), sine(0.1, 2.0, 60.0), sine(0.7, 6.0, 60.0));
    let a = assess(&[(Axis::X, &x), (Axis::Y, &y), (Axis::Z, &z)], Some(6.0));
    let (awx, awz) = (sine_aw(0.6, 1.5, Weighting::Wd), sine_aw(0.7, 6.0, Weighting::Wk));
    assert!(awz > awx && 1.4 * awx > awz, "the case must need the factor: {awx} {awz}");
    // the metrics against the analog weighting (digital filter within 1 %)
    assert!((a.axis(Axis::X).unwrap().aw / awx - 1.0).abs() < 0.01);
    assert!((a.axis(Axis::Z).unwrap().aw / awz - 1.0).abs() < 0.01);
    let e = a.exposure.as_ref().unwrap();
    assert_eq!(e.governing_axis, Axis::X);
    let lx = 1.4 * a.axis(Axis::X).unwrap().aw;
    assert!((e.level - lx).abs() < 1e-12);
    assert!((e.a8.unwrap() - lx * (6.0f64 / 8.0).sqrt()).abs() < 1e-12);
    assert!((e.hours_to_action_a8.unwrap() - 8.0 * (0.5 / lx).powi(2)).abs() < 1e-9);
    assert!((e.hours_to_limit_a8.unwrap() - 8.0 * (1.15 / lx).powi(2)).abs() < 1e-9);
    // the verdict names the governing axis and the factor
    assert!(a.verdict.text.contains("x governs: 1.4·a_wx"), "{}", a.verdict.text);
}

#[test]
fn directive_vdv_basis_has_its_own_governing_axis() {
    // z steady; x quiet but with shocks: x governs on VDV (fourth power) while z governs on a_w.
    let z = sine(0.8, 5.0, 60.0);
    let mut x = sine(0.05, 2.0, 60.0);
    // three 0.4 s half-sines of 3 m/s² (about 1.25 Hz, where Wd is near 1)
    for k in 0..3 {
        let at = (k * 20 * FS as usize) + 1000;
        for (i, v) in x[at..at + 200].iter_mut().enumerate() {
            *v += 3.0 * (PI * i as f64 / 200.0).sin();
        }
    }
    let a = assess(&[(Axis::X, &x), (Axis::Z, &z)], None);
    let e = a.exposure.as_ref().unwrap();
    assert_eq!(e.governing_axis, Axis::Z);
    assert_eq!(e.vdv_governing_axis, Axis::X);
    let vx = 1.4 * a.axis(Axis::X).unwrap().vdv;
    assert!((e.vdv_level - vx).abs() < 1e-12);
    // hours for the daily VDV to reach 9.1: T_meas·(9.1/VDV)⁴
    assert!((e.hours_to_action_vdv.unwrap() - 60.0 / 3600.0 * (9.1 / vx).powi(4)).abs() < 1e-9);
}

#[test]
fn without_hours_no_a8_and_the_verdict_leads_with_the_hours_to_the_values() {
    let z = sine(1.0, 5.0, 30.0);
    let a = assess(&[(Axis::Z, &z)], None);
    let e = a.exposure.as_ref().unwrap();
    assert!(a.hours_per_day.is_none() && e.a8.is_none() && e.vdv_day.is_none() && e.a8_state.is_none());
    assert_eq!(a.verdict.state, VerdictState::PerDay);
    assert!(a.verdict.text.starts_with("At this level the Directive's exposure action value is reached after"), "{}", a.verdict.text);
    let j = serde_json::to_value(&a).unwrap();
    assert!(j["hours_per_day"].is_null() && j["exposure"]["a8"].is_null());
    // with hours: the state follows A(8)
    let b = assess(&[(Axis::Z, &z)], Some(8.0));
    let lz = b.axis(Axis::Z).unwrap().aw;
    assert!(lz > 0.5 && lz < 1.15);
    assert_eq!(b.verdict.state, VerdictState::AboveAction);
}

#[test]
fn annex_b_zones_each_from_their_own_definition() {
    let z = sine(0.9, 5.0, 30.0);
    let a = assess(&[(Axis::Z, &z)], Some(6.0));
    let zn = a.zones.as_ref().unwrap();
    let level = zn.level;
    // B.1: a level held for its enter time sits on the lower B.1 bound: a·√T = 0.45·√8
    let t1 = zn.sqrt.enters_after_h.unwrap();
    assert!((level * t1.sqrt() - 0.45 * 8f64.sqrt()).abs() < 1e-12);
    // B.2: eVDV = 1.4·a_w·T^¼ equals 8.5 at the enter time, 17 at the upper one
    let t2 = zn.fourth.enters_after_h.unwrap();
    assert!((1.4 * level * (t2 * 3600.0).powf(0.25) - 8.5).abs() < 1e-9);
    assert!((1.4 * level * (zn.fourth.above_after_h.unwrap() * 3600.0).powf(0.25) - 17.0).abs() < 1e-9);
    assert!((zn.fourth.bounds_8h.0 - 0.4661).abs() < 1e-4 && (zn.fourth.bounds_8h.1 - 0.9322).abs() < 1e-4);
    // the zone at the day is consistent with the enter/above times
    let expect = |enter: f64, above: f64| {
        if 6.0 < enter {
            "below"
        } else if 6.0 <= above {
            "inside"
        } else {
            "above"
        }
    };
    assert_eq!(zn.sqrt.zone.unwrap().word(), expect(t1, zn.sqrt.above_after_h.unwrap()));
    assert_eq!(zn.fourth.zone.unwrap().word(), expect(t2, zn.fourth.above_after_h.unwrap()));
    // outside 4–8 h a note says the zone is an extrapolation
    assert!(!a.notes.iter().any(|n| n.contains("4 h to 8 h")));
    let b = assess(&[(Axis::Z, &z)], Some(1.0));
    assert!(b.notes.iter().any(|n| n.contains("4 h to 8 h")), "{:?}", b.notes);
}

#[test]
fn gravity_and_unit_findings() {
    let z = noise(1, 0.5, 30.0);
    let with_g: Vec<f64> = z.iter().map(|v| v + G).collect();
    let a = assess(&[(Axis::Z, &with_g)], None);
    let f: Vec<&Finding> = a.findings.iter().filter(|f| f.kind == FindingKind::Gravity).collect();
    assert_eq!(f.len(), 1, "{:?}", a.findings);
    assert!(f[0].message.contains("1.00 g of gravity") && f[0].axis == Some(Axis::Z), "{}", f[0].message);
    assert!((a.axis(Axis::Z).unwrap().mean.unwrap() - G).abs() < 0.05);
    // a file in g read as m/s²: mean ≈ 1
    let in_g: Vec<f64> = z.iter().map(|v| v / G + 1.0).collect();
    let b = assess(&[(Axis::Z, &in_g)], None);
    assert!(b.findings.iter().any(|f| f.kind == FindingKind::UnitsLookLikeG && f.message.contains("--units g")), "{:?}", b.findings);
    // a file in m/s² read with --units g: mean ≈ 9.81 g
    let mut setup = Setup::seat_health(None);
    setup.units = DeclaredUnits::G;
    let si_as_g: Vec<f64> = with_g.iter().map(|v| v * G).collect();
    let c = assess_series(setup, FS, &[(AxisSpec::new(Axis::Z, "z"), &si_as_g)], Vec::new(), Vec::new(), 0.0).unwrap();
    assert!(c.findings.iter().any(|f| f.kind == FindingKind::UnitsLookLikeSi), "{:?}", c.findings);
    // zero-mean data: silence
    let d = assess(&[(Axis::Z, &z)], None);
    assert!(d.findings.is_empty(), "{:?}", d.findings);
}

#[test]
fn iso2631_5_dose_ignores_a_constant_offset() {
    // a shocky z record (crest factor above 9) so the dose is computed
    let mut z = noise(2, 0.3, 60.0);
    for k in 0..10 {
        let at = k * 6 * FS as usize + 50;
        for (i, v) in z[at..at + 40].iter_mut().enumerate() {
            *v += 15.0 * (PI * i as f64 / 40.0).sin();
        }
    }
    let shifted: Vec<f64> = z.iter().map(|v| v + G).collect();
    let a = assess(&[(Axis::Z, &z)], Some(8.0));
    let b = assess(&[(Axis::Z, &shifted)], Some(8.0));
    let (da, db) = (a.iso2631_5.as_ref().unwrap(), b.iso2631_5.as_ref().unwrap());
    assert!(da.recommended);
    assert!((db.dz / da.dz - 1.0).abs() < 1e-3, "{} {}", da.dz, db.dz);
}

#[test]
fn unscaled_records_get_metrics_and_no_exposure_verdict() {
    let z = sine(0.3, 5.0, 20.0);
    let mut setup = Setup::seat_health(Some(8.0));
    setup.units = DeclaredUnits::FullScale;
    let a = assess_series(setup, FS, &[(AxisSpec::new(Axis::Z, "channel 1"), &z)], Vec::new(), Vec::new(), 0.0).unwrap();
    assert!(a.exposure.is_none() && a.zones.is_none() && a.comfort.is_none());
    assert_eq!(a.verdict.state, VerdictState::NotJudged);
    assert_eq!(a.axes[0].unit, "FS");
    assert!(a.findings.iter().any(|f| f.kind == FindingKind::Unscaled));
}

#[test]
fn comfort_purpose_judges_the_total_value() {
    let (x, z) = (sine(0.5, 2.0, 20.0), sine(0.5, 5.0, 20.0));
    let setup = Setup { purpose: Purpose::Comfort, ..Setup::seat_health(None) };
    let a = assess_series(setup, FS, &[(AxisSpec::new(Axis::X, "x"), &x), (AxisSpec::new(Axis::Z, "z"), &z)], Vec::new(), Vec::new(), 0.0).unwrap();
    let c = a.comfort.as_ref().unwrap();
    let (ax, az) = (a.axis(Axis::X).unwrap().aw, a.axis(Axis::Z).unwrap().aw);
    assert!((c.value - (ax * ax + az * az).sqrt()).abs() < 1e-12, "comfort k = 1 on x");
    assert_eq!(a.verdict.state, VerdictState::Comfort);
    assert!(a.zones.is_none());
}

#[test]
fn steady_sine_levels_equal_the_time_domain_sine() {
    let (amp, f, secs) = (1.2, 4.0, 100.0);
    let time = assess(&[(Axis::Z, &sine(amp, f, secs))], Some(8.0));
    let aw = sine_aw(amp, f, Weighting::Wk);
    let lev = assess_levels(Setup::seat_health(Some(8.0)), secs, &[(AxisSpec::new(Axis::Z, "seat"), AxisLevels { aw, basis: VdvBasis::Sine })], Vec::new(), Vec::new())
        .unwrap();
    let (t, l) = (time.axis(Axis::Z).unwrap(), lev.axis(Axis::Z).unwrap());
    assert!((t.vdv / l.vdv - 1.0).abs() < 0.01, "{} {}", t.vdv, l.vdv);
    // the peak also sees the weighting's own start-up on a sine that starts with a slope (the
    // filter starts from the steady state of a constant, not of a sine): a few per cent at most
    let r = t.peak.unwrap() / l.peak.unwrap();
    assert!((0.99..1.04).contains(&r), "{:?} {:?}", t.peak, l.peak);
    assert!((time.exposure.as_ref().unwrap().a8.unwrap() / lev.exposure.as_ref().unwrap().a8.unwrap() - 1.0).abs() < 0.01);
}

#[test]
fn gaussian_levels_vdv_matches_gaussian_noise_within_its_statistics() {
    let secs = 400.0;
    let x = noise(3, 1.0, secs);
    let time = assess(&[(Axis::Z, &x)], None);
    let t = time.axis(Axis::Z).unwrap();
    let lev =
        assess_levels(Setup::seat_health(None), secs, &[(AxisSpec::new(Axis::Z, "seat"), AxisLevels { aw: t.aw, basis: VdvBasis::Gaussian })], Vec::new(), Vec::new())
            .unwrap();
    // the sample kurtosis of 200 random-phase sines over 400 s is 3 within a few per cent; VDV ∝ kurtosis^¼
    assert!((t.vdv / lev.axes[0].vdv - 1.0).abs() < 0.03, "{} {}", t.vdv, lev.axes[0].vdv);
    assert!(lev.notes.iter().any(|n| n.contains("Gaussian")));
}

#[test]
fn an_axis_given_twice_is_refused() {
    let z = sine(1.0, 5.0, 5.0);
    let r = assess_series(Setup::seat_health(None), FS, &[(AxisSpec::new(Axis::Z, "a"), &z), (AxisSpec::new(Axis::Z, "b"), &z)], Vec::new(), Vec::new(), 0.0);
    assert!(r.unwrap_err().to_string().contains("axis z is given twice"));
}

#[test]
fn a_constant_added_to_any_axis_changes_no_metric_by_more_than_0_1_percent() {
    let secs = 120.0;
    for (axis, seed) in [(Axis::X, 4), (Axis::Y, 5), (Axis::Z, 6)] {
        let x = noise(seed, 0.6, secs);
        let shifted: Vec<f64> = x.iter().map(|v| v + 3.0).collect();
        let (a, b) = (assess(&[(axis, &x)], None), assess(&[(axis, &shifted)], None));
        let (a, b) = (&a.axes[0], &b.axes[0]);
        for (name, u, v) in [
            ("a_w", a.aw, b.aw),
            ("MTVV", a.mtvv.unwrap(), b.mtvv.unwrap()),
            ("MTVV exp", a.mtvv_exponential.unwrap(), b.mtvv_exponential.unwrap()),
            ("VDV", a.vdv, b.vdv),
            ("peak", a.peak.unwrap(), b.peak.unwrap()),
            ("crest factor", a.crest_factor.unwrap(), b.crest_factor.unwrap()),
        ] {
            assert!((v / u - 1.0).abs() < 1e-3, "{axis} {name}: {u} → {v}");
        }
        if axis == Axis::Z {
            assert!((b.msdv.unwrap() / a.msdv.unwrap() - 1.0).abs() < 1e-3, "MSDV");
        }
    }
}

#[test]
fn position_and_purpose_are_serialised_by_name() {
    let z = sine(1.0, 5.0, 5.0);
    let a = assess(&[(Axis::Z, &z)], None);
    let j = serde_json::to_value(&a).unwrap();
    assert_eq!(j["position"], "seat");
    assert_eq!(j["purpose"], "health");
    assert_eq!(j["axes"][0]["weighting"], "Wk");
    assert_eq!(j["axes"][0]["axis"], "z");
    let _ = Position::Seat;
}
