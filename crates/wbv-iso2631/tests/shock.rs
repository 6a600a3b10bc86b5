//! ISO 2631-5:2018: the Annex C example, the constants' cross-checks, Formula 5, the factor R,
//! offsets and start-up, the applicability limits and bad input.
//!
//! The Annex C figures (five response peaks of 40 m/s² a day; 82 kg man, exposure from age 20
//! for 20 years at 120 days a year: D_zd = 55.97 m/s², R = 1.22, P = 0.37; NOTE 5, 64 kg woman:
//! S_d = 1.40 MPa, R = 0.97) and the Annex D Table D.1 filter are as transcribed by the public
//! implementation phonometry; we have not seen the standard's text.
use std::f64::consts::PI;
use wbv_iso2631::shock::*;
use wbv_iso2631::Iso2631Error;

fn near(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol
}

/// Rounds to two decimals, as Annex C prints.
fn r2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

#[test]
fn annex_c_example_male() {
    // Formula 3: 1.07·(5·40⁶)^⅙ = 1.07·40·5^⅙ = 42.8·1.307660 = 55.968 m/s².
    let dose = ShockDose::from_peaks(&[40.0; 5], 8.0 * 3600.0).unwrap();
    assert!(near(dose.dz, 55.97, 0.005), "{}", dose.dz);
    // The peaks are the day's: t_d = t_m.
    let dzd = dose.daily(8.0 * 3600.0).unwrap();
    assert!(near(dzd, dose.dz, 1e-12));
    let a = ShockAssessment::new(dzd, Sex::Male, &ExposureHistory::default()).unwrap();
    // C.1: 0.029·55.968 = 1.6231 MPa.
    assert!(near(a.sed_mpa, 1.6231, 5e-5), "{}", a.sed_mpa);
    assert_eq!(r2(a.r), 1.22, "{}", a.r);
    assert_eq!(r2(a.probability), 0.37, "{}", a.probability);
    assert_eq!((a.history.start_age_years, a.history.years, a.history.days_per_year), (20.0, 20, 120.0));
}

#[test]
fn annex_c_note_5_female() {
    let dzd = dose_from_peaks(&[40.0; 5]);
    let a = ShockAssessment::new(dzd, Sex::Female, &ExposureHistory::ANNEX_C_EXAMPLE).unwrap();
    assert_eq!(r2(a.sed_mpa), 1.40, "{}", a.sed_mpa);
    assert_eq!(r2(a.r), 0.97, "{}", a.r);
}

#[test]
fn static_stress_0_281_reproduces_both_printed_examples_and_m_z_g_does_not() {
    // R by hand (Formula C.3) with a given S_stat, ages 20…39, N = 120.
    let r_with = |mz: f64, slope: f64, s_stat: f64| -> f64 {
        let sd = mz * dose_from_peaks(&[40.0; 5]);
        (0..20).map(|i| (sd * 120f64.powf(1.0 / 6.0) / (6.75 - slope * (20.0 + i as f64) - s_stat)).powi(6)).sum::<f64>().powf(1.0 / 6.0)
    };
    assert_eq!(S_STAT_MPA, 0.281);
    assert_eq!(r2(r_with(0.029, 0.052, 0.281)), 1.22);
    assert_eq!(r2(r_with(0.025, 0.039, 0.281)), 0.97);
    // m_z·g: the male still prints 1.22 but the female 0.96, not the 0.97 printed.
    assert_eq!(r2(r_with(0.029, 0.052, 0.029 * 9.81)), 1.22);
    assert_eq!(r2(r_with(0.025, 0.039, 0.025 * 9.81)), 0.96);
    // and the library is the first form
    let lib = r_factor(0.025 * dose_from_peaks(&[40.0; 5]), Sex::Female, &ExposureHistory::default()).unwrap();
    assert!(near(lib, r_with(0.025, 0.039, 0.281), 1e-12));
}

#[test]
fn weibull_constants_give_table_c2() {
    for sex in [Sex::Male, Sex::Female] {
        let c = sex.constants();
        for (r, p) in c.r_at_10_50_90_percent.iter().zip([0.1, 0.5, 0.9]) {
            // Table C.2 prints R to two decimals: ±0.005 in R is at most ±0.01 in P here.
            assert!(near(injury_probability(*r, sex), p, 0.01), "{sex} R {r}: P {}", injury_probability(*r, sex));
            assert!(near(r_for_probability(p, sex), *r, 0.005), "{sex} P {p}: R {}", r_for_probability(p, sex));
        }
        assert_eq!(injury_probability(0.0, sex), 0.0);
        assert_eq!(injury_probability(-1.0, sex), 0.0);
        assert!(near(injury_probability(c.weibull_alpha, sex), 1.0 - (-1.0f64).exp(), 1e-12));
    }
}

#[test]
fn r_is_accumulated_year_by_year_against_the_age_dependent_strength() {
    // One year at age 30, N = 64 (64^⅙ = 2): R = S_d·2/(6.75 − 0.052·30 − 0.281).
    let one = ExposureHistory::new(30.0, 1, 64.0).unwrap();
    let r = r_factor(0.5, Sex::Male, &one).unwrap();
    assert!(near(r, 1.0 / (6.75 - 1.56 - 0.281), 1e-12), "{r}");
    let rf = r_factor(0.5, Sex::Female, &one).unwrap();
    assert!(near(rf, 1.0 / (6.75 - 0.039 * 30.0 - 0.281), 1e-12), "{rf}");
    // Two years: the sixth-power sum of the two ages' terms.
    let two = ExposureHistory::new(30.0, 2, 64.0).unwrap();
    let want = ((1.0f64 / (6.75 - 1.56 - 0.281)).powi(6) + (1.0f64 / (6.75 - 0.052 * 31.0 - 0.281)).powi(6)).powf(1.0 / 6.0);
    assert!(near(r_factor(0.5, Sex::Male, &two).unwrap(), want, 1e-12));
    // R ∝ S_d and ∝ N^⅙; older start and longer exposure raise it.
    let h = ExposureHistory::new(25.0, 30, 200.0).unwrap();
    let base = r_factor(0.8, Sex::Male, &h).unwrap();
    assert!(near(r_factor(1.6, Sex::Male, &h).unwrap(), 2.0 * base, 1e-12));
    let quarter = ExposureHistory { days_per_year: 50.0, ..h };
    assert!(near(r_factor(0.8, Sex::Male, &quarter).unwrap(), base * 0.25f64.powf(1.0 / 6.0), 1e-12));
    assert!(r_factor(0.8, Sex::Male, &ExposureHistory { start_age_years: 35.0, ..h }).unwrap() > base);
    assert!(r_factor(0.8, Sex::Male, &ExposureHistory { years: 40, ..h }).unwrap() > base);
}

#[test]
fn formula_5_combines_daily_conditions_by_the_sixth_power() {
    // Ploughing: D_z 50 m/s² in 1 h measured, 2 h a day; road: 30 m/s² in 30 min, 4 h a day.
    let c = [DailyCondition { dz: 50.0, measured_s: 3600.0, daily_s: 7200.0 }, DailyCondition { dz: 30.0, measured_s: 1800.0, daily_s: 14400.0 }];
    let want = (50f64.powi(6) * 2.0 + 30f64.powi(6) * 8.0).powf(1.0 / 6.0);
    assert!(near(daily_dose(&c).unwrap(), want, 1e-9 * want));
    // One condition is Formula 4, and a zero daily duration adds nothing.
    assert!(near(daily_dose(&c[..1]).unwrap(), 50.0 * 2f64.powf(1.0 / 6.0), 1e-12));
    let with_idle = [c[0], DailyCondition { dz: 80.0, measured_s: 600.0, daily_s: 0.0 }];
    assert!(near(daily_dose(&with_idle).unwrap(), daily_dose(&c[..1]).unwrap(), 1e-12));
    // ShockDose::daily is Formula 4 on the measured duration.
    let d = ShockDose::from_peaks(&[10.0, 20.0], 3600.0).unwrap();
    assert!(near(d.daily(64.0 * 3600.0).unwrap(), 2.0 * d.dz, 1e-12));
    assert_eq!(daily_dose(&[d.condition(7200.0)]).unwrap(), d.daily(7200.0).unwrap());
}

#[test]
fn formula_5_refuses_unusable_conditions_naming_them() {
    assert!(daily_dose(&[]).is_err());
    let ok = DailyCondition { dz: 50.0, measured_s: 3600.0, daily_s: 7200.0 };
    for (bad, field) in [
        (DailyCondition { measured_s: 0.0, ..ok }, "measurement duration"),
        (DailyCondition { daily_s: -1.0, ..ok }, "daily duration"),
        (DailyCondition { dz: f64::NAN, ..ok }, "D_z"),
    ] {
        match daily_dose(&[ok, bad]) {
            Err(e @ Iso2631Error::DailyCondition { index: 2, .. }) => assert!(e.to_string().contains(field), "{e}"),
            other => panic!("{other:?}"),
        }
    }
}

/// Band-limited-looking test record: a 4 Hz and a 9 Hz sine plus a half-sine shock every
/// second, `seconds` long at `fs`, plus `offset`.
fn shocky(fs: f64, seconds: f64, offset: f64) -> Vec<f64> {
    let n = (fs * seconds) as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let ph = (t % 1.0) / 0.05;
            let shock = if ph < 1.0 { 8.0 * (PI * ph).sin() } else { 0.0 };
            offset + 0.7 * (2.0 * PI * 4.0 * t).sin() + 0.4 * (2.0 * PI * 9.0 * t + 1.0).sin() + shock
        })
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn dose_of(x: &[f64], fs: f64, offset: Option<f64>) -> ShockDose {
    let mut s = SpinalDose::new(fs).unwrap();
    if let Some(m) = offset {
        s = s.with_offset(m).unwrap();
    }
    for c in x.chunks(777) {
        s.push_block(c);
    }
    s.finish().unwrap()
}

#[test]
fn a_constant_added_to_the_record_changes_the_dose_by_less_than_0_1_percent_with_the_offset() {
    for fs in [MIN_RATE_HZ, 500.0] {
        let x = shocky(fs, 120.0, 0.0);
        let base = dose_of(&x, fs, Some(mean(&x)));
        assert!(base.notes.is_empty(), "{:?}", base.notes);
        assert!(base.residual_mean_m_s2.abs() < 1e-12);
        for c in [9.81, -9.81, 0.3, 100.0] {
            let y: Vec<f64> = x.iter().map(|v| v + c).collect();
            let d = dose_of(&y, fs, Some(mean(&y)));
            let rel = d.dz / base.dz - 1.0;
            assert!(rel.abs() < 1e-3, "{fs} Hz, +{c}: {rel}");
            assert_eq!(d.peaks, base.peaks);
            // Without the offset the constant passes into every peak (and a large one leaves a
            // single peak: the response no longer crosses zero), and the dose says so.
            let raw = dose_of(&y, fs, None);
            assert!(raw.peaks != base.peaks || (raw.dz / base.dz - 1.0).abs() > 0.02, "{c}: {} vs {}", raw.dz, base.dz);
            assert!(raw.notes.iter().any(|n| n.contains("conditioned")), "{:?}", raw.notes);
            if c.abs() == 9.81 {
                assert!(raw.notes.iter().any(|n| n.contains("gravity")), "{:?}", raw.notes);
            }
        }
    }
}

#[test]
fn the_filter_starts_in_the_steady_state_of_the_first_sample() {
    // A record holding 5 m/s²: the response is 5 throughout (one peak), with no overshoot from
    // a start at rest (which would ring at the 5 Hz resonance, ζ 0.21, to about 7.5).
    let d = dose_of(&vec![5.0; 2000], 500.0, None);
    assert_eq!(d.peaks, 1);
    assert!(near(d.largest_peak_m_s2, 5.0, 1e-9), "{}", d.largest_peak_m_s2);
    assert!(near(d.dz, 1.07 * 5.0, 1e-9));
    // A sine that starts at its crest: the same dose as the same sine after a lead-in of it.
    let fs = 500.0;
    let sine = |i: usize| 2.0 * (2.0 * PI * 1.0 * i as f64 / fs).cos();
    let x: Vec<f64> = (0..(60.0 * fs) as usize).map(sine).collect();
    let d1 = dose_of(&x, fs, Some(0.0));
    // The steady-state sine response is 2·|H(1 Hz)|; one peak a second.
    let amp = 2.0 * transfer_response(1.0).0;
    assert!(near(d1.largest_peak_m_s2, amp, 2e-3 * amp), "{} vs {amp}", d1.largest_peak_m_s2);
}

#[test]
fn the_2018_scope_is_checked_and_said() {
    // Peaks above 137.3 m/s² (14 g).
    let mut x = shocky(500.0, 20.0, 0.0);
    x[5000] = 150.0;
    let d = dose_of(&x, 500.0, Some(mean(&x)));
    assert!(d.notes.iter().any(|n| n.contains("137.3")), "{:?}", d.notes);
    // The 80 Hz bandwidth: below 160 Hz the dose is refused, naming the rate.
    match SpinalDose::new(159.0) {
        Err(e @ Iso2631Error::RateTooLow { .. }) => assert!(e.to_string().contains("160"), "{e}"),
        other => panic!("{other:?}"),
    }
    // The history: the default is named; ages outside 18–65 are flagged.
    let a = ShockAssessment::new(20.0, Sex::Male, &ExposureHistory::default()).unwrap();
    assert!(a.notes.iter().any(|n| n.contains("Annex C example")), "{:?}", a.notes);
    let young = ShockAssessment::new(20.0, Sex::Male, &ExposureHistory::new(16.0, 10, 200.0).unwrap()).unwrap();
    assert!(young.notes.iter().any(|n| n.contains("age 16")), "{:?}", young.notes);
    let old = ShockAssessment::new(20.0, Sex::Female, &ExposureHistory::new(30.0, 40, 200.0).unwrap()).unwrap();
    assert!(old.notes.iter().any(|n| n.contains("age 70")), "{:?}", old.notes);
    let plain = ShockAssessment::new(20.0, Sex::Female, &ExposureHistory::new(25.0, 30, 220.0).unwrap()).unwrap();
    assert!(plain.notes.is_empty(), "{:?}", plain.notes);
    assert!(plain.basis.contains("seated") && plain.basis.contains("137.3") && !plain.assumptions.is_empty());
}

#[test]
fn bad_input_gives_typed_errors_naming_the_value() {
    assert!(matches!("robot".parse::<Sex>(), Err(Iso2631Error::UnknownSex { .. })));
    assert_eq!("Female".parse::<Sex>().unwrap(), Sex::Female);
    assert_eq!(" m ".parse::<Sex>().unwrap(), Sex::Male);
    for (h, field) in [((20.0, 0, 120.0), "years"), ((20.0, 20, 400.0), "days a year"), ((f64::NAN, 20, 120.0), "age"), ((-3.0, 20, 120.0), "age")] {
        match ExposureHistory::new(h.0, h.1, h.2) {
            Err(e @ Iso2631Error::ExposureHistory { .. }) => assert!(e.to_string().contains(field), "{e}"),
            other => panic!("{other:?}"),
        }
    }
    // The male strength 6.75 − 0.052·age falls to S_stat = 0.281 MPa at age 124.4.
    match r_factor(1.0, Sex::Male, &ExposureHistory::new(110.0, 20, 100.0).unwrap()) {
        Err(Iso2631Error::StrengthExhausted { age, .. }) => assert_eq!(age, 125.0),
        other => panic!("{other:?}"),
    }
    assert!(ShockAssessment::new(f64::NAN, Sex::Male, &ExposureHistory::default()).is_err());
    assert!(ShockAssessment::new(-1.0, Sex::Male, &ExposureHistory::default()).is_err());
    assert!(SpinalDose::new(500.0).unwrap().with_offset(f64::INFINITY).is_err());
    assert!(matches!(SpinalDose::new(500.0).unwrap().finish(), Err(Iso2631Error::EmptyRecord { .. })));
    // A NaN sample would make every later comparison false and the dose read a safe zero.
    let mut s = SpinalDose::new(500.0).unwrap();
    s.push_block(&[0.1, 0.2]);
    s.push_block(&[0.3, f64::NAN, 0.5]);
    match s.finish() {
        Err(Iso2631Error::NonFinite { line, .. }) => assert_eq!(line, 4),
        other => panic!("{other:?}"),
    }
    assert!(ShockDose::from_peaks(&[1.0, -2.0], 10.0).is_err());
    assert!(ShockDose::from_peaks(&[1.0], -10.0).is_err());
}

/// ISO 2631-5:2018 Annex D, Table D.1: a digital realisation of Formula 1 at 256 Hz (b, a), as
/// transcribed by phonometry. Two transcriptions of the standard's figures checking each other.
const ANNEX_D_B: [f64; 12] =
    [-0.000005710, 0.000020010, 0.001373900, 0.014541920, 0.025152310, -0.014242050, -0.044262840, -0.008888510, 0.017715720, 0.010216420, 0.002030740, 0.000055980];
const ANNEX_D_A: [f64; 12] =
    [1.000000000, -3.323217600, 4.256126150, -1.980417270, -1.488735470, 3.329511290, -2.949072140, 1.653403410, -0.635677800, 0.167519420, -0.028076980, 0.002348730];

fn annex_d_magnitude(f: f64) -> f64 {
    let w = 2.0 * PI * f / 256.0;
    let eval = |c: &[f64]| {
        let (re, im) = c.iter().enumerate().fold((0.0, 0.0), |(re, im), (k, v)| (re + v * (k as f64 * w).cos(), im - v * (k as f64 * w).sin()));
        (re * re + im * im).sqrt()
    };
    eval(&ANNEX_D_B) / eval(&ANNEX_D_A)
}

#[test]
fn formula_1_matches_the_annex_d_digital_filter() {
    // Clause 5.2's tolerance as transcribed: ±0.04 up to 40 Hz, ±0.08 up to 80 Hz.
    let mut worst = [0.0f64; 2];
    for i in 1..=800 {
        let f = i as f64 * 0.1;
        let dev = (transfer_response(f).0 - annex_d_magnitude(f)).abs();
        let k = if f <= 40.0 { 0 } else { 1 };
        worst[k] = worst[k].max(dev);
    }
    eprintln!("|Formula 1| − |Annex D|: worst {:.4} to 40 Hz, {:.4} to 80 Hz; H(80 Hz) = {:?}", worst[0], worst[1], transfer_response(80.0));
    assert!(worst[0] <= 0.04 && worst[1] <= 0.08, "{worst:?}");
    // In fact they agree to 0.0016 everywhere (measured): the transcriptions are consistent.
    assert!(worst[0].max(worst[1]) < 0.003, "{worst:?}");
    assert!(near(annex_d_magnitude(0.0), 1.0, 0.003), "{}", annex_d_magnitude(0.0));
    // and so does the streaming filter at the Annex D rate
    let sd = SpinalDose::new(256.0).unwrap();
    for i in 0..=160 {
        let f = i as f64 * 0.5;
        assert!(near(sd.response(f).0, annex_d_magnitude(f), 0.003), "{f} Hz: {} vs {}", sd.response(f).0, annex_d_magnitude(f));
    }
}

#[test]
fn streaming_response_matches_formula_1_in_magnitude_and_phase() {
    assert!((transfer_response(0.0).0 - 1.0).abs() < 1e-12);
    for fs in [MIN_RATE_HZ, 200.0, 500.0, 1000.0, 5000.0] {
        let sd = SpinalDose::new(fs).unwrap();
        for f in [0.05, 0.5, 2.0, 5.0, 10.0, 20.0, 40.0, 60.0] {
            let (m, p) = sd.response(f);
            let (ma, pa) = transfer_response(f);
            // |H_d − H_a| is at most 6·10⁻³ at 160 Hz (at Nyquist), 6·10⁻⁴ at 200 Hz.
            let err = ((m * p.cos() - ma * pa.cos()).powi(2) + (m * p.sin() - ma * pa.sin()).powi(2)).sqrt();
            let tol = if fs < 200.0 {
                6e-3
            } else if fs < 500.0 {
                6e-4
            } else {
                1e-6
            };
            assert!(err < tol, "{fs} Hz at {f} Hz: {err:e}");
        }
    }
}

#[test]
fn the_assessment_serialises_with_its_basis_and_assumptions() {
    let h = ExposureHistory::new(22.0, 38, 200.0).unwrap();
    let a = ShockAssessment::new(30.0, Sex::Female, &h).unwrap();
    let v = serde_json::to_value(&a).unwrap();
    assert_eq!(v["sex"], "female");
    assert_eq!(v["history"]["years"], 38);
    assert_eq!(v["history"]["days_per_year"], 200.0);
    assert_eq!(v["constants"]["mz_mpa_per_m_s2"], 0.025);
    assert_eq!(v["s_stat_mpa"], 0.281);
    for k in ["dzd", "sed_mpa", "r", "probability", "notes", "basis", "assumptions", "strength_first_last_mpa"] {
        assert!(!v[k].is_null(), "{k}");
    }
    // S_d = 0.025·30 = 0.75 MPa; P from R by Formula C.5.
    assert!(near(v["sed_mpa"].as_f64().unwrap(), 0.75, 1e-12));
    assert!(near(a.probability, injury_probability(a.r, Sex::Female), 1e-15));
    let d = ShockDose::from_peaks(&[3.0], 60.0).unwrap();
    let dv = serde_json::to_value(&d).unwrap();
    assert!(dv["input_peak_m_s2"].is_null() && dv["dz"].as_f64().unwrap() > 3.2);
}
