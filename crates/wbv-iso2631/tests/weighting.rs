//! Weightings against the ISO 8041-1 Annex B tables copied into tests/data.
use std::f64::consts::PI;
use wbv_iso2631::weighting::tolerance::{self, INNER_TOL, OUTER_TOL};
use wbv_iso2631::{DigitalWeighting, Iso2631Error, Weighting};

fn table(w: Weighting) -> Vec<(f64, f64)> {
    let path = format!("{}/tests/data/table_{}_iso8041.csv", env!("CARGO_MANIFEST_DIR"), w);
    let text = std::fs::read_to_string(&path).expect("reference table present");
    text.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].parse().unwrap(), c[1].parse().unwrap())
        })
        .collect()
}

#[test]
fn parameters_match_reference_csv() {
    let text = std::fs::read_to_string(format!("{}/tests/data/filter_parameters.csv", env!("CARGO_MANIFEST_DIR"))).unwrap();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let w: Weighting = c[0].parse().unwrap();
        let p = w.params();
        let num = |s: &str| if s == "inf" { f64::INFINITY } else { s.parse::<f64>().unwrap() };
        for (got, want) in [(p.f1, c[1]), (p.f2, c[3]), (p.f3, c[5]), (p.f4, c[6]), (p.f5, c[8]), (p.f6, c[10]), (p.k, c[12])] {
            assert_eq!(got, num(want), "{w}");
        }
    }
}

#[test]
fn analog_reproduces_annex_b_within_0_1_percent() {
    for w in Weighting::ALL {
        for (f, want) in table(w) {
            let got = w.analog_response(f).0;
            // the table has four significant figures: allow that rounding plus 0.1 %
            let tol = 1e-3 * want + 0.5 * 10f64.powf(want.log10().floor() - 3.0);
            assert!((got - want).abs() <= tol, "{w} at {f} Hz: {got} vs {want}");
        }
    }
}

fn tol_band(w: Weighting, f: f64) -> Option<(f64, f64)> {
    let ((ilo, ihi), (olo, ohi)) = tolerance::tolerance_bands_hz(w);
    if f >= ilo * 0.9999 && f <= ihi * 1.0001 {
        Some(INNER_TOL)
    } else if f >= olo * 0.9999 && f <= ohi * 1.0001 {
        Some(OUTER_TOL)
    } else {
        None
    }
}

#[test]
fn digital_within_iso8041_tolerance_at_lowest_rate_against_annex_b() {
    for w in Weighting::ALL {
        let fs = w.min_sample_rate_hz();
        let d = DigitalWeighting::new(w, fs).unwrap();
        let mut checked = 0;
        for (f, want) in table(w) {
            if f >= fs / 2.0 {
                continue;
            }
            if let Some((lo, hi)) = tol_band(w, f) {
                let r = d.response(f).0 / want;
                assert!(r >= lo * 0.999 && r <= hi * 1.001, "{w} at fs {fs}, {f} Hz: ratio {r}");
                checked += 1;
            }
        }
        assert!(checked >= 5, "{w}: only {checked} points checked");
    }
}

#[test]
fn below_lowest_rate_is_refused_with_the_figure() {
    // The minimum is the scanned edge rounded up by at most 5 %; 6 % below it the design fails
    // (at the edge the pass/fail is ragged by a few tenths of a per cent of rate).
    for w in Weighting::ALL {
        let fs = w.min_sample_rate_hz() * 0.94;
        assert!(!tolerance::check(w, fs).pass, "{w} would pass at {fs} Hz: the minimum is not tight");
        match DigitalWeighting::new(w, fs) {
            Err(Iso2631Error::RateTooLow { min_hz, reason, .. }) => {
                assert_eq!(min_hz, w.min_sample_rate_hz());
                assert!(reason.contains("Hz"), "{reason}");
            }
            other => panic!("{w}: expected RateTooLow, got {other:?}"),
        }
        assert!(tolerance::check(w, w.min_sample_rate_hz()).pass, "{w} fails at its own minimum");
    }
}

/// Worst magnitude deviation (fraction) and phase deviation (rad) of the digital `w` at `fs`
/// from the analog, on a dense grid from f1/4 to 0.8·f2 (80 Hz for the whole-body weightings).
fn worst_to_0_8_f2(w: Weighting, fs: f64) -> (f64, f64) {
    let (f1, f2) = w.band_limits_hz();
    let d = DigitalWeighting::new(w, fs).unwrap();
    let (lo, hi) = (f1 / 4.0, 0.8 * f2);
    let n = 400;
    (0..=n).fold((0.0f64, 0.0f64), |(m, p), i| {
        let f = lo * (hi / lo).powf(i as f64 / n as f64);
        let q = d.response(f);
        let a = w.analog_response(f);
        let dp = (q.1 - a.1 + 3.0 * PI).rem_euclid(2.0 * PI) - PI;
        (m.max((q.0 / a.0 - 1.0).abs()), p.max(dp.abs()))
    })
}

#[test]
fn digital_follows_analog_magnitude_and_phase_to_0_8_f2_from_5_f2_up() {
    // The fit's figures (docs/weighting.md): from fs = 5·f2 (500 Hz whole-body) within 1.5 %
    // (Wj 2.5 %) and 1.2°; from 10·f2 within 0.3 % and 0.3°; far above, exact to 10⁻⁴.
    for w in Weighting::ALL {
        let f2 = w.band_limits_hz().1;
        for (ratio, mag, ph) in [
            (5.0, if w == Weighting::Wj { 0.025 } else { 0.015 }, 1.2),
            (5.12, 0.025, 1.2),
            (10.0, 0.003, 0.3),
            (10.24, 0.003, 0.3),
            (20.0, 3e-4, 0.03),
            (40.96, 1e-4, 0.01),
            (480.0, 1e-4, 0.01),
        ] {
            let (m, p) = worst_to_0_8_f2(w, ratio * f2);
            assert!(m < mag && p.to_degrees() < ph, "{w} at {} Hz: magnitude {:.3} %, phase {:.3}°", ratio * f2, m * 100.0, p.to_degrees());
        }
    }
}

#[test]
fn digital_within_0_35_percent_of_annex_b_at_1khz() {
    for w in Weighting::ALL.into_iter().filter(|w| *w != Weighting::Wh && *w != Weighting::Wf) {
        let d = DigitalWeighting::new(w, 1000.0).unwrap();
        for (f, want) in table(w) {
            if f > 80.0 || tol_band(w, f).is_none() {
                continue;
            }
            let r = d.response(f).0 / want;
            // the table's four figures round by up to 0.05 %
            assert!((r - 1.0).abs() < 0.0035, "{w} at {f} Hz: {r}");
        }
    }
}

#[test]
fn every_rate_above_the_lowest_meets_magnitude_and_phase_tolerance() {
    for w in Weighting::ALL {
        let (min, f2) = (w.min_sample_rate_hz(), w.band_limits_hz().1);
        let top = 100.0 * f2;
        let n = 14;
        for i in 0..=n {
            let fs = min * (top / min).powf(i as f64 / n as f64);
            let rep = tolerance::check(w, fs);
            assert!(rep.pass, "{w} at {fs} Hz: {:?}", rep.reason);
            assert!(rep.worst_phase_rad <= tolerance::INNER_PHASE_TOL_RAD);
        }
    }
}

#[test]
fn wf_works_at_20_hz_and_wh_at_its_rates() {
    assert!(tolerance::check(Weighting::Wf, 20.0).pass);
    assert!(tolerance::check(Weighting::Wh, 5000.0).pass);
    for fs in [180.0, 200.0, 256.0, 400.0, 48000.0] {
        assert!(tolerance::check(Weighting::Wk, fs).pass, "Wk at {fs}");
    }
}

#[test]
fn the_phase_tolerance_is_the_magnitude_tolerance_on_the_unit_circle() {
    // 2 sin(Δφ/2) = 0.11: a pure phase error moves H_d as far from H_a as the smaller side of
    // the inner magnitude tolerance.
    let d = 2.0 * (tolerance::INNER_PHASE_TOL_RAD / 2.0).sin();
    assert!((d - (1.0 - INNER_TOL.0)).abs() < 1e-12, "{d}");
    assert!((tolerance::INNER_PHASE_TOL_RAD.to_degrees() - 6.31).abs() < 0.01);
}

#[test]
fn the_lowest_rate_is_refused_for_phase_and_wj_not_at_200_hz() {
    // Just below the whole-body minimum the inner-band phase is what fails, at the top of the
    // inner band.
    let rep = tolerance::check(Weighting::Wk, 165.0);
    assert!(!rep.pass);
    assert!(rep.reason.as_deref().unwrap_or("").contains("phase"), "{:?}", rep.reason);
    assert!(rep.worst_phase_at_hz > 50.0, "{}", rep.worst_phase_at_hz);
    assert!(matches!(DigitalWeighting::new(Weighting::Wj, 200.0), Err(Iso2631Error::RateTooLow { .. })));
    assert_eq!(Weighting::Wk.full_band_rate_hz().round(), 317.0);
}

#[test]
fn filtering_a_sine_gives_the_analog_magnitude_and_phase() {
    // In the time domain, independent of `response`: the settled output of sin(2πft) is fitted
    // by a·sin + b·cos over whole periods; |a + jb| and atan2(b, a) are the filter's gain and
    // phase at f, to be compared with the analog definition.
    for (w, fs, f, mag_tol, ph_tol_deg) in [
        (Weighting::Wk, 1000.0, 5.0, 0.003, 0.2),
        (Weighting::Wd, 1000.0, 1.0, 0.003, 0.2),
        (Weighting::Wk, 1000.0, 63.0, 0.003, 0.2),
        (Weighting::Wk, 200.0, 31.5, 0.02, 1.0),
        (Weighting::Wk, 200.0, 63.0, 0.02, 2.0),
        (Weighting::Wb, 500.0, 16.0, 0.01, 1.0),
    ] {
        let mut d = DigitalWeighting::new(w, fs).unwrap();
        let n = (40.0 * fs) as usize;
        let x: Vec<f64> = (0..n).map(|i| (2.0 * PI * f * i as f64 / fs).sin()).collect();
        let mut y = vec![0.0; n];
        d.filter_block(&x, &mut y);
        let start = (20.0 * fs) as usize;
        let periods = ((n - start) as f64 * f / fs).floor();
        let len = (periods * fs / f).round() as usize;
        let (mut a, mut b) = (0.0, 0.0);
        for (i, v) in y.iter().enumerate().skip(start).take(len) {
            let ph = 2.0 * PI * f * i as f64 / fs;
            a += v * ph.sin();
            b += v * ph.cos();
        }
        let (a, b) = (2.0 * a / len as f64, 2.0 * b / len as f64);
        let (mag, phase) = ((a * a + b * b).sqrt(), b.atan2(a));
        let (want_mag, want_phase) = w.analog_response(f);
        let dphi = ((phase - want_phase + 3.0 * PI).rem_euclid(2.0 * PI) - PI).to_degrees();
        assert!((mag / want_mag - 1.0).abs() < mag_tol, "{w} at {fs} Hz, {f} Hz: gain {mag} vs {want_mag}");
        assert!(dphi.abs() < ph_tol_deg, "{w} at {fs} Hz, {f} Hz: phase {dphi:.3}° off the analog");
    }
}

#[test]
fn sample_and_block_filtering_agree_and_reset_restarts() {
    let mut a = DigitalWeighting::new(Weighting::Wk, 500.0).unwrap();
    let mut b = a.clone();
    let x: Vec<f64> = (0..3000).map(|i| ((i * 7919) % 113) as f64 / 56.0 - 1.0).collect();
    let mut yb = vec![0.0; x.len()];
    b.filter_block(&x, &mut yb);
    let ya: Vec<f64> = x.iter().map(|v| a.filter(*v)).collect();
    assert_eq!(ya, yb);
    b.reset();
    let mut yc = vec![0.0; x.len()];
    b.filter_block(&x, &mut yc);
    assert_eq!(yb, yc);
}

#[test]
fn names_parse_case_insensitively_and_unknown_lists_valid() {
    assert_eq!("wK".parse::<Weighting>().unwrap(), Weighting::Wk);
    assert_eq!(Weighting::Wk.to_string(), "Wk");
    match "Wz".parse::<Weighting>() {
        Err(e) => assert!(e.to_string().contains("Wb, Wc, Wd"), "{e}"),
        Ok(_) => panic!(),
    }
    assert!(DigitalWeighting::new(Weighting::Wk, f64::NAN).is_err());
    assert!(DigitalWeighting::new(Weighting::Wk, -5.0).is_err());
}

#[test]
fn third_octave_method_agrees_with_time_domain_for_a_sine() {
    use wbv_iso2631::weighting::bands::aw_third_octave;
    let fs = 500.0;
    let f = 10f64.powf(0.8); // a band centre: 6.31 Hz
    let n = (60.0 * fs) as usize;
    let x: Vec<f64> = (0..n).map(|i| 2.0 * (2.0 * PI * f * i as f64 / fs).sin()).collect();
    let band = aw_third_octave(&x, fs, Weighting::Wk).unwrap();
    let want = 2.0 * Weighting::Wk.analog_response(f).0 / 2f64.sqrt();
    assert!((band / want - 1.0).abs() < 0.03, "{band} vs {want}");
}
