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
    for w in Weighting::ALL {
        let fs = w.min_sample_rate_hz() * 0.95;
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

#[test]
fn digital_within_1_percent_to_80_hz_from_500_hz_up() {
    for w in Weighting::ALL.into_iter().filter(|w| *w != Weighting::Wh) {
        for fs in [500.0, 512.0, 1000.0, 1024.0, 2000.0, 4096.0, 10000.0] {
            let d = DigitalWeighting::new(w, fs).unwrap();
            for (f, want) in table(w) {
                if f > 80.0 || tol_band(w, f).is_none() {
                    continue;
                }
                let r = d.response(f).0 / w.analog_response(f).0;
                assert!((r - 1.0).abs() < 0.01, "{w} fs {fs} at {f} Hz: {r}");
                let _ = want;
            }
        }
    }
}

#[test]
fn digital_within_1_percent_of_annex_b_at_1khz() {
    for w in Weighting::ALL.into_iter().filter(|w| *w != Weighting::Wh) {
        let d = DigitalWeighting::new(w, 1000.0).unwrap();
        for (f, want) in table(w) {
            if f > 80.0 || tol_band(w, f).is_none() {
                continue;
            }
            let r = d.response(f).0 / want;
            assert!((r - 1.0).abs() < 0.011, "{w} at {f} Hz: {r}");
        }
    }
}

#[test]
fn wf_works_at_20_hz_and_wh_at_its_rates() {
    assert!(tolerance::check(Weighting::Wf, 20.0).pass);
    assert!(tolerance::check(Weighting::Wh, 5000.0).pass);
    for fs in [130.0, 160.0, 200.0, 256.0, 400.0, 48000.0] {
        assert!(tolerance::check(Weighting::Wk, fs).pass, "Wk at {fs}");
    }
}

#[test]
fn filtering_a_sine_gives_the_response_magnitude() {
    let fs = 1000.0;
    for (w, f) in [(Weighting::Wk, 5.0), (Weighting::Wd, 1.0), (Weighting::Wk, 63.0)] {
        let mut d = DigitalWeighting::new(w, fs).unwrap();
        let n = (40.0 * fs) as usize;
        let x: Vec<f64> = (0..n).map(|i| (2.0 * PI * f * i as f64 / fs).sin()).collect();
        let mut y = vec![0.0; n];
        d.filter_block(&x, &mut y);
        let tail = &y[(20.0 * fs) as usize..];
        let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
        let want = w.analog_response(f).0 / 2f64.sqrt();
        assert!((rms / want - 1.0).abs() < 0.005, "{w} {f} Hz: {rms} vs {want}");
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
