//! The standard seat-test inputs (issue 16, point 1): the class table against its public
//! source (the HVLab HRV Toolbox), the target PSD against its definition, and every generated
//! signal's spectrum against its class's tolerance band and target r.m.s.

use std::f64::consts::PI;
use std::str::FromStr;
use wbv::seat_test::{generate, periodogram, welch, Basis, InputClass, InputOptions, SeatInputError, Standard, TargetPsd, Window};

/// Exact Butterworth pole Q of the k-th second-order section (k = 1…n/2) of an n-pole filter.
fn butterworth_q(n: u32, k: u32) -> f64 {
    1.0 / (2.0 * ((2 * k - 1) as f64 * PI / (2 * n) as f64).sin())
}

/// |H|² of a Butterworth cascade built section by section, as `hvtestspectrum.m` builds it
/// (two-pole sections s²/(s² + ω s/Q + ω²) or ω²/(…), a one-pole ω/(s + ω) for n = 1).
fn cascade_gain2(n: u32, fc: f64, f: f64, high: bool) -> f64 {
    let s = nalgebra::Complex::new(0.0, 2.0 * PI * f);
    let w = 2.0 * PI * fc;
    let mut h = nalgebra::Complex::new(1.0, 0.0);
    if n == 1 {
        h *= if high { s / (s + w) } else { w / (s + w) };
    }
    for k in 1..=n / 2 {
        let q = butterworth_q(n, k);
        let den = s * s + s * (w / q) + w * w;
        h *= if high { s * s / den } else { w * w / den };
    }
    h.norm_sqr()
}

#[test]
fn classes_hold_the_published_examples_ag1_and_em3() {
    // Issue 16 quotes these two from the HVLab files; every other row was read there too.
    let ag1 = InputClass::Ag1.spec();
    assert_eq!((ag1.high_pass.order, ag1.high_pass.corner_hz, ag1.low_pass.order, ag1.low_pass.corner_hz), (8, 3.0, 8, 3.5));
    assert_eq!((ag1.target_rms, ag1.band_hz), (2.26, (0.89, 11.22)));
    let em3 = InputClass::Em3.spec();
    assert_eq!((em3.high_pass.order, em3.high_pass.corner_hz, em3.low_pass.order, em3.low_pass.corner_hz), (4, 1.5, 4, 3.0));
    assert_eq!((em3.target_rms, em3.band_hz), (1.73, (0.89, 11.22)));
    for c in InputClass::ALL {
        let s = c.spec();
        assert_eq!(s.tolerance_of_peak, 0.10, "{c}");
        let expect = match &s.name[..2] {
            "EM" => Standard::Iso7096,
            "AG" => Standard::Iso5007,
            _ => Standard::En13490,
        };
        assert_eq!(s.standard, expect, "{c}");
        // AG classes carry the mass inference; the others say their machines are not sourced.
        assert_eq!(s.machines_basis, if expect == Standard::Iso5007 { Basis::Inference } else { Basis::Unsourced }, "{c}");
    }
    assert_eq!(InputClass::ALL.len(), 16);
}

#[test]
#[allow(clippy::approx_constant)] // 0.7071 is HVLab's value as printed, not 1/√2
fn hvlab_section_q_values_are_butterworth() {
    // hvtestsignal.m / hvtestspectrum.m build n poles from sections of these Q (rounded to
    // 3–4 figures there); they must be the Butterworth poles wbv's closed form assumes.
    let hvlab = [(2, vec![0.7071]), (4, vec![0.541, 1.306]), (8, vec![0.510, 0.601, 0.900, 2.563])];
    for (n, qs) in hvlab {
        let mut exact: Vec<f64> = (1..=n / 2).map(|k| butterworth_q(n, k)).collect();
        exact.sort_by(f64::total_cmp);
        for (q, e) in qs.iter().zip(&exact) {
            assert!((q - e).abs() < 1.5e-3, "{n}-pole section Q {q} vs Butterworth {e}");
        }
    }
}

#[test]
fn target_shape_equals_the_section_cascade() {
    for c in InputClass::ALL {
        let t = TargetPsd::new(c);
        let s = c.spec();
        for i in 0..400 {
            let f = 0.1 * 1.02f64.powi(i);
            let want = cascade_gain2(s.high_pass.order, s.high_pass.corner_hz, f, true) * cascade_gain2(s.low_pass.order, s.low_pass.corner_hz, f, false);
            assert!((t.shape(f) - want).abs() <= 1e-12 + 1e-9 * want, "{c} at {f} Hz: {} vs {want}", t.shape(f));
        }
    }
}

#[test]
fn target_psd_integrates_to_the_target_rms_over_the_band() {
    // Trapezoid on a log grid (not the library's Simpson rule).
    for c in InputClass::ALL {
        let t = TargetPsd::new(c);
        let (f1, f2) = c.spec().band_hz;
        let n = 200_000;
        let r = (f2 / f1).powf(1.0 / n as f64);
        let mut ms = 0.0;
        let mut f = f1;
        for _ in 0..n {
            let g = f * r;
            ms += 0.5 * (t.at(f) + t.at(g)) * (g - f);
            f = g;
        }
        let rms = ms.sqrt();
        assert!((rms / c.spec().target_rms - 1.0).abs() < 1e-5, "{c}: {rms} vs {}", c.spec().target_rms);
        assert!((t.mean_square(f1, f2).sqrt() / c.spec().target_rms - 1.0).abs() < 1e-9, "{c}");
        // Platform velocity and displacement PSDs are G/ω² and G/ω⁴.
        let w = 2.0 * PI * 3.0;
        assert!((t.velocity_at(3.0) * w * w / t.at(3.0) - 1.0).abs() < 1e-12);
        assert!((t.displacement_at(3.0) * w.powi(4) / t.at(3.0) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn psd_scale_agrees_with_hvtestspectrum_except_em7() {
    for c in InputClass::ALL {
        let t = TargetPsd::new(c);
        let ratio = t.scale() / c.spec().hvlab_psd_scale;
        if c == InputClass::Em7 {
            // The documented disagreement: hvtestspectrum's EM7 is AG1's PSD, which gives
            // 2.26 m/s², not hvtestsignal's 2.36 m/s²; wbv follows 2.36.
            assert!((ratio - (2.36f64 / 2.255).powi(2)).abs() < 0.005, "EM7 ratio {ratio}");
            let ag1 = TargetPsd::new(InputClass::Ag1);
            assert!((ag1.scale() / t.scale() - (2.26f64 / 2.36).powi(2)).abs() < 1e-9);
            assert!(c.spec().note.is_some());
        } else {
            assert!((ratio - 1.0).abs() < 0.01, "{c}: wbv scale {} vs hvtestspectrum {}", t.scale(), c.spec().hvlab_psd_scale);
        }
    }
}

#[test]
fn peak_and_tolerance_band_are_ten_percent_of_the_peak() {
    for c in InputClass::ALL {
        let t = TargetPsd::new(c);
        let (fp, gp) = t.peak();
        assert!(fp > c.spec().high_pass.corner_hz * 0.5 && fp < c.spec().low_pass.corner_hz * 2.0, "{c} peak at {fp} Hz");
        for i in 0..2000 {
            let f = 0.2 + i as f64 * 0.01;
            assert!(t.at(f) <= gp * (1.0 + 1e-12), "{c}: {f} Hz above the peak");
            let (lo, hi) = t.tolerance(f);
            assert!((hi - t.at(f) - 0.1 * gp).abs() < 1e-12 * gp);
            assert!(lo == 0.0 || (t.at(f) - lo - 0.1 * gp).abs() < 1e-12 * gp);
        }
        assert!(t.within_tolerance(fp, 1.09 * gp) && !t.within_tolerance(fp, 1.11 * gp) && !t.within_tolerance(fp, 0.89 * gp));
    }
    // AG1's peak lies between its corners (3.0 and 3.5 Hz).
    let (fp, _) = TargetPsd::new(InputClass::Ag1).peak();
    assert!((3.0..3.5).contains(&fp), "{fp}");
}

#[test]
fn class_names_parse_and_unknown_names_list_every_class() {
    assert_eq!(InputClass::from_str("AG2").unwrap(), InputClass::Ag2);
    assert_eq!(InputClass::from_str("ag2").unwrap(), InputClass::Ag2);
    assert_eq!(InputClass::from_str(" em-3 ").unwrap(), InputClass::Em3);
    assert_eq!(InputClass::from_str("IT 4").unwrap(), InputClass::It4);
    for c in InputClass::ALL {
        assert_eq!(InputClass::from_str(&c.to_string()).unwrap(), c);
    }
    let e = InputClass::from_str("AG4").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, SeatInputError::UnknownClass { .. }));
    for c in InputClass::ALL {
        assert!(msg.contains(c.name()), "{msg}");
    }
    assert!(msg.contains("'AG4'") && msg.contains("did you mean"), "{msg}");
    let msg = InputClass::from_str("tractor").unwrap_err().to_string();
    assert!(!msg.contains("did you mean") && msg.contains("EM1, EM2"), "{msg}");
}

#[test]
fn tractor_mass_picks_the_iso5007_class() {
    assert_eq!(InputClass::for_tractor_mass(2500.0).unwrap(), InputClass::Ag1);
    assert_eq!(InputClass::for_tractor_mass(3600.0).unwrap(), InputClass::Ag1);
    assert_eq!(InputClass::for_tractor_mass(3600.1).unwrap(), InputClass::Ag2);
    assert_eq!(InputClass::for_tractor_mass(6500.0).unwrap(), InputClass::Ag2);
    assert_eq!(InputClass::for_tractor_mass(9000.0).unwrap(), InputClass::Ag3);
    for c in [InputClass::Ag1, InputClass::Ag2, InputClass::Ag3] {
        let (lo, hi) = c.spec().tractor_mass_kg.unwrap();
        let mid = if hi.is_finite() { 0.5 * (lo + hi) } else { lo + 1000.0 };
        assert_eq!(InputClass::for_tractor_mass(mid).unwrap(), c);
    }
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = InputClass::for_tractor_mass(bad).unwrap_err();
        assert!(matches!(e, SeatInputError::TractorMass { .. }) && e.to_string().contains("kg"), "{e}");
    }
}

/// A two-pole section by the bilinear transform prewarped at its corner, as `hvtestsignal.m`
/// filters (Highpass02 / Lowpass02), run over `x`.
fn biquad(x: &[f64], fs: f64, fc: f64, q: f64, high: bool) -> Vec<f64> {
    let w = 2.0 * PI * fc;
    let c = w / (w / (2.0 * fs)).tan();
    let a1 = c * c + w * c / q + w * w;
    let b = if high { [c * c / a1, -2.0 * c * c / a1, c * c / a1] } else { [w * w / a1, 2.0 * w * w / a1, w * w / a1] };
    let a = [(2.0 * w * w - 2.0 * c * c) / a1, (c * c - w * c / q + w * w) / a1];
    let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
    x.iter()
        .map(|&x0| {
            let y0 = b[0] * x0 + b[1] * x1 + b[2] * x2 - a[0] * y1 - a[1] * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            y0
        })
        .collect()
}

/// HVLab's band r.m.s. (`bandrms` of hvtestsignal.m): 8-pole Butterworth high- and low-pass at
/// the band's limits, then the r.m.s. of the last `tail` samples.
fn hvlab_band_rms(x: &[f64], fs: f64, f1: f64, f2: f64, tail: usize) -> f64 {
    let mut y = x.to_vec();
    for k in 1..=4 {
        y = biquad(&y, fs, f1, butterworth_q(8, k), true);
        y = biquad(&y, fs, f2, butterworth_q(8, k), false);
    }
    let t = &y[y.len() - tail..];
    (t.iter().map(|v| v * v).sum::<f64>() / tail as f64).sqrt()
}

#[test]
fn every_class_generated_input_meets_its_tolerance_and_band_rms() {
    // 120 s at 500 Hz, repeating every 60 s: the periodogram of one period sees each line,
    // and the HVLab time-domain band filter reaches its steady state within the first period.
    let opts = InputOptions { duration_s: 120.0, sample_rate_hz: 500.0, seed: 20240616, period_s: Some(60.0) };
    for c in InputClass::ALL {
        let s = generate(c, &opts).unwrap();
        let t = TargetPsd::new(c);
        let (f1, f2) = c.spec().band_hz;
        let target = c.spec().target_rms;
        assert_eq!(s.len(), 60_000);
        assert!((s.line_correction - 1.0).abs() < 2e-3, "{c}: line correction {}", s.line_correction);
        let np = (s.period_s * s.sample_rate_hz).round() as usize;
        let last = &s.acceleration[s.len() - np..];
        let p = periodogram(last, s.sample_rate_hz).unwrap();
        let mut worst: f64 = 0.0;
        for (f, g) in p.freq_hz.iter().zip(&p.psd) {
            if *f >= f1 && *f <= f2 {
                assert!(t.within_tolerance(*f, *g), "{c}: PSD {g} at {f} Hz outside {:?}", t.tolerance(*f));
                worst = worst.max(t.deviation_of_peak(*f, *g).abs());
            }
        }
        println!(
            "{c}: periodogram worst deviation {:.5} of the peak, band r.m.s. {:.5} m/s² (target {target}), HVLab band filter {:.5} m/s²",
            worst,
            p.rms(f1, f2),
            hvlab_band_rms(&s.acceleration, s.sample_rate_hz, f1, f2, np)
        );
        assert!(worst < 0.01, "{c}: worst deviation {worst} of the peak");
        let rms = p.rms(f1, f2);
        assert!((rms / target - 1.0).abs() < 0.01, "{c}: band r.m.s. by the spectrum {rms} vs {target}");
        // Independent of any FFT: HVLab's own band-r.m.s. rule on the second period. The
        // 8-pole band edges are not a brick wall, hence 1 %, not less.
        let hv = hvlab_band_rms(&s.acceleration, s.sample_rate_hz, f1, f2, np);
        assert!((hv / target - 1.0).abs() < 0.01, "{c}: HVLab band r.m.s. {hv} vs {target}");
        // The displacement carries the same lines over ω²: its periodogram is G/ω⁴.
        let pd = periodogram(&s.displacement[s.len() - np..], s.sample_rate_hz).unwrap();
        for (f, g) in pd.freq_hz.iter().zip(&pd.psd) {
            if *f >= f1 && *f <= f2 {
                let want = t.displacement_at(*f) * s.line_correction;
                assert!((g / want - 1.0).abs() < 1e-6, "{c}: displacement PSD at {f} Hz {g} vs {want}");
            }
        }
    }
}

#[test]
fn every_class_welch_estimate_meets_its_tolerance() {
    // 180 s at 200 Hz with a 20 s period; Welch with the usual Hann window, segments of one
    // period and 75 % overlap. A Hann-windowed segment of a multisine mixes each line with its
    // two neighbours (cross terms with random phases, ±2/3 of the line's power); segment starts
    // spread evenly over the four quarter periods cancel them, so the estimate is taken over
    // 32 segments (8 per quarter), the first 175 s. Left: the window's 3-bin smoothing.
    let opts = InputOptions { duration_s: 180.0, sample_rate_hz: 200.0, seed: 3, period_s: Some(20.0) };
    for c in InputClass::ALL {
        let s = generate(c, &opts).unwrap();
        let t = TargetPsd::new(c);
        let (f1, f2) = c.spec().band_hz;
        let seg = 4000;
        let w = welch(&s.acceleration[..s.len() - seg / 4], s.sample_rate_hz, seg, 3 * seg / 4, Window::Hann).unwrap();
        assert_eq!(w.segments, 32);
        let mut worst: f64 = 0.0;
        for (f, g) in w.freq_hz.iter().zip(&w.psd) {
            if *f >= f1 && *f <= f2 {
                assert!(t.within_tolerance(*f, *g), "{c}: Welch PSD {g} at {f} Hz outside {:?}", t.tolerance(*f));
                worst = worst.max(t.deviation_of_peak(*f, *g).abs());
            }
        }
        println!("{c}: Welch worst deviation {:.4} of the peak, band r.m.s. {:.4} m/s²", worst, w.rms(f1, f2));
        assert!(worst < 0.02, "{c}: worst Welch deviation {worst} of the peak");
        let rms = w.rms(f1, f2);
        assert!((rms / c.spec().target_rms - 1.0).abs() < 0.01, "{c}: Welch band r.m.s. {rms}");
    }
}

#[test]
fn welch_scaling_recovers_a_sinusoid_and_white_noise() {
    // A 2 m/s² amplitude sine on a bin: mean square 2; with a Hann window the power spreads
    // over three bins whose sum keeps it.
    let fs = 100.0;
    let x: Vec<f64> = (0..10_000).map(|n| 2.0 * (2.0 * PI * 5.0 * n as f64 / fs).sin()).collect();
    for win in [Window::Rectangular, Window::Hann] {
        let w = welch(&x, fs, 1000, 500, win).unwrap();
        assert!((w.mean_square(4.0, 6.0) - 2.0).abs() < 1e-9, "{win:?}: {}", w.mean_square(4.0, 6.0));
    }
    // Parseval on the whole record.
    let p = periodogram(&x, fs).unwrap();
    assert!((p.mean_square(0.0, 50.0) - 2.0).abs() < 1e-9);
    assert!(welch(&x, fs, 1, 0, Window::Hann).is_err());
    assert!(welch(&x, fs, 100, 100, Window::Hann).is_err());
    assert!(welch(&[1.0, f64::NAN, 0.0], fs, 2, 0, Window::Hann).unwrap_err().to_string().contains("sample 1"));
}

#[test]
fn same_seed_gives_the_same_signal_and_another_seed_another() {
    let opts = InputOptions { duration_s: 20.0, sample_rate_hz: 200.0, seed: 42, period_s: None };
    let a = generate(InputClass::Ag2, &opts).unwrap();
    let b = generate(InputClass::Ag2, &opts).unwrap();
    assert_eq!(a, b);
    let c = generate(InputClass::Ag2, &InputOptions { seed: 43, ..opts.clone() }).unwrap();
    let diff = a.acceleration.iter().zip(&c.acceleration).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    assert!(diff > 1.0, "seeds 42 and 43 give nearly the same signal");
    // Frozen samples: seed 42's signal as first generated (ChaCha20 stream, 53-bit uniform,
    // one phase per line, scalar FFT). A change here changes every user's test input.
    let frozen = [(0usize, -3.542_183_352_477_297), (1234, 3.250_084_403_513_805), (3999, -3.653_929_292_412_839)];
    for (k, v) in frozen {
        assert!((a.acceleration[k] - v).abs() < 1e-9 * (1.0 + v.abs()), "sample {k}: {} vs frozen {v}", a.acceleration[k]);
    }
}

#[test]
fn velocity_and_displacement_are_the_integrals_of_the_acceleration() {
    // Central differences are exact to (ω·dt)²/6 per line: at 2 kHz that is below 10⁻³ up to
    // 25 Hz. EM5's one-pole low-pass leaves acceleration lines up to the Nyquist frequency,
    // so only its displacement → velocity step is held to that.
    for c in [InputClass::Ag1, InputClass::Em5, InputClass::Em6] {
        let s = generate(c, &InputOptions { duration_s: 20.0, sample_rate_hz: 2000.0, seed: 5, period_s: None }).unwrap();
        let dt = s.dt();
        let n = s.len();
        let rel = |fd: &dyn Fn(usize) -> f64, exact: &[f64]| {
            let num: f64 = (1..n - 1).map(|k| (fd(k) - exact[k]).powi(2)).sum();
            let den: f64 = (1..n - 1).map(|k| exact[k].powi(2)).sum();
            (num / den).sqrt()
        };
        let dv = rel(&|k| (s.displacement[k + 1] - s.displacement[k - 1]) / (2.0 * dt), &s.velocity);
        let va = rel(&|k| (s.velocity[k + 1] - s.velocity[k - 1]) / (2.0 * dt), &s.acceleration);
        assert!(dv < 1e-3, "{c}: d→v {dv}");
        if c != InputClass::Em5 {
            assert!(va < 1e-2, "{c}: v→a {va}");
        }
        let mean: f64 = s.displacement.iter().sum::<f64>() / n as f64;
        assert!(mean.abs() < 1e-12 + 1e-9 * s.peak_displacement(), "{c}: mean displacement {mean}");
    }
}

#[test]
fn bad_generation_options_are_refused_with_their_range() {
    let ok = InputOptions::default();
    let cases = [
        (InputOptions { duration_s: 5.0, ..ok.clone() }, "between 10 and 3600 s"),
        (InputOptions { duration_s: f64::NAN, ..ok.clone() }, "duration"),
        (InputOptions { sample_rate_hz: 50.0, ..ok.clone() }, "at least 100 samples/s"),
        (InputOptions { sample_rate_hz: f64::INFINITY, ..ok.clone() }, "sample rate"),
        (InputOptions { period_s: Some(50.0), ..ok.clone() }, "whole periods"),
        (InputOptions { period_s: Some(5.0), ..ok.clone() }, "at least 10 s"),
        (InputOptions { period_s: Some(240.0), ..ok.clone() }, "period"),
        (InputOptions { duration_s: 3600.0, sample_rate_hz: 20000.0, ..ok.clone() }, "longer than"),
    ];
    for (o, want) in cases {
        let e = generate(InputClass::Ag1, &o).unwrap_err().to_string();
        assert!(e.contains(want), "{o:?}: {e}");
    }
    assert!(generate(InputClass::Ag1, &InputOptions { period_s: Some(40.0), ..ok }).is_ok());
}
