//! Occupants against ISO 5982 (issue 16, point 5): the fitted mean seat-to-head
//! transmissibility of ISO 5982:2001 Annex C against its published figures, and every occupant
//! preset's transmissibility beside it (differences reported; ISO 5982 gives a range of
//! idealised values, not a tolerance, so nothing passes or fails on them).

use wbv::freq::occupant::{compare_with_iso5982, iso5982_seat_to_head, occupant_head, occupant_on_rigid_seat, occupant_response, ISO5982_RANGE_HZ};
use wbv::model::file::{parse_model, ModelSource};
use wbv::presets;

fn iso_peak() -> (f64, f64) {
    let mut best = (0.0, 0.0);
    for i in 0..=195_000 {
        let f = 0.5 + i as f64 * 1e-4;
        let m = iso5982_seat_to_head(f).norm();
        if m > best.1 {
            best = (f, m);
        }
    }
    best
}

#[test]
fn iso5982_fitted_mean_peaks_at_about_1_5_near_4_5_hz() {
    let (f, m) = iso_peak();
    assert!((m - 1.50).abs() < 0.02, "peak {m}");
    assert!((f - 4.5).abs() < 0.1, "peak at {f} Hz");
    // A transmissibility of a body resting on the seat: 1 at 0 Hz (K·ΠB/ΠD); a coefficient
    // misprint would move this.
    assert!((iso5982_seat_to_head(0.0).norm() - 1.0).abs() < 1e-3, "{}", iso5982_seat_to_head(0.0));
    assert!((iso5982_seat_to_head(ISO5982_RANGE_HZ.0).norm() - 1.0).abs() < 0.01);
    assert!(iso5982_seat_to_head(ISO5982_RANGE_HZ.1).norm() < 0.6);
}

#[test]
fn iso5982_fitted_mean_matches_table_3_means_as_quoted() {
    // Table 3's mean values at 4 and 5 Hz (1.45, 1.47) as the public source of the Annex C
    // coefficients quotes them; the fit stays within 0.05 of the table over 0.5–20 Hz there.
    for (f, want) in [(4.0, 1.45), (5.0, 1.47)] {
        let got = iso5982_seat_to_head(f).norm();
        assert!((got - want).abs() < 0.03, "{f} Hz: {got} vs {want}");
    }
}

#[test]
fn iso5982_fitted_mean_is_stable_and_rolls_off_as_k_over_f_squared() {
    // Degree 6 over degree 8 in s = j f: |H|·f² → K = 275 far above the band.
    let f = 2000.0;
    assert!((iso5982_seat_to_head(f).norm() * f * f / 275.0 - 1.0).abs() < 0.01);
    // Phase lags grow through the resonance (a passive body): below 0 from 3 Hz on.
    for f in [3.15, 4.0, 5.0, 8.0, 12.5, 20.0] {
        assert!(iso5982_seat_to_head(f).arg() < 0.0, "{f} Hz");
    }
}

#[test]
fn every_occupant_preset_beside_iso5982() {
    // (preset, head found, its peak from docs/models.md §4.4 when listed there, rounded: magnitude, Hz)
    #[allow(clippy::type_complexity)]
    let cases: [(&str, &str, Option<(f64, f64)>); 5] = [
        ("wan-schimmels-4dof", "head", Some((1.37, 4.0))),
        ("boileau-rakheja-4dof", "head_neck", Some((1.78, 4.65))),
        ("rigid-occupant", "occupant", None),
        ("saravanan-half-car", "head", None),
        ("full-car-boileau-rakheja", "head_neck", Some((1.78, 4.65))),
    ];
    let (fi, mi) = iso_peak();
    println!("occupant preset             head        rms |H|-|H_ISO|  largest (at Hz)     peak (at Hz)");
    for (name, head, peak) in cases {
        let m = presets::load(name, &[]).unwrap();
        assert_eq!(occupant_head(&m).unwrap(), head, "{name}");
        let c = compare_with_iso5982(&m, None, 400).unwrap();
        println!(
            "{name:27} {head:11} {:.3}            {:+.3} ({:.2})      {:.3} ({:.2})",
            c.rms_difference, c.max_difference.0, c.max_difference.1, c.model_peak.1, c.model_peak.0
        );
        assert!((c.iso_peak.1 - mi).abs() < 2e-3 && (c.iso_peak.0 - fi).abs() < 0.05, "{name}: ISO peak {:?}", c.iso_peak);
        if let Some((pm, pf)) = peak {
            assert!((c.model_peak.1 - pm).abs() < 0.02, "{name}: peak {:?}", c.model_peak);
            assert!((c.model_peak.0 - pf).abs() < 0.15, "{name}: peak {:?}", c.model_peak);
        }
        // The r.m.s. difference recomputed on another grid (linear in log f, 4000 points,
        // rectangle rule) from the occupant's own response.
        let n = 4000;
        let (f1, f2) = ISO5982_RANGE_HZ;
        let f: Vec<f64> = (0..n).map(|i| f1 * (f2 / f1).powf((i as f64 + 0.5) / n as f64)).collect();
        let r = occupant_response(&m, head, &f).unwrap();
        let ss: f64 = f.iter().zip(&r.seat_to_head).map(|(&fk, h)| (h.norm() - iso5982_seat_to_head(fk).norm()).powi(2)).sum();
        let rms = (ss / n as f64).sqrt();
        assert!((rms - c.rms_difference).abs() < 0.01 * rms + 1e-4, "{name}: {rms} vs {}", c.rms_difference);
        assert!(c.max_difference.0.abs() >= c.rms_difference);
    }
}

#[test]
fn a_rigid_occupant_differs_from_iso5982_as_its_closed_form_does() {
    // The rigid preset alone is one mass m on its holding link (k, c): on a driven seat its
    // transmissibility is (k + iωc)/(k − ω²m + iωc), known without assembling the model.
    let m = presets::load("rigid-occupant", &[]).unwrap();
    let (mass, k, c) = (m.bodies[0].mass, m.links[0].k, m.links[0].c);
    let cmp = compare_with_iso5982(&m, None, 400).unwrap();
    let n = 4000;
    let (f1, f2) = ISO5982_RANGE_HZ;
    let ss: f64 = (0..n)
        .map(|i| f1 * (f2 / f1).powf((i as f64 + 0.5) / n as f64))
        .map(|f| {
            let w = 2.0 * std::f64::consts::PI * f;
            let h = nalgebra::Complex::new(k, w * c) / nalgebra::Complex::new(k - w * w * mass, w * c);
            (h.norm() - iso5982_seat_to_head(f).norm()).powi(2)
        })
        .sum();
    let want = (ss / n as f64).sqrt();
    assert!((cmp.rms_difference - want).abs() < 0.01 * want, "{} vs {want}", cmp.rms_difference);
}

#[test]
fn occupant_parts_alone_are_their_own_occupant_and_bad_cases_are_named() {
    let m = presets::load("boileau-rakheja-4dof", &[]).unwrap();
    let occ = occupant_on_rigid_seat(&m).unwrap();
    assert_eq!(occ.seat, "seat");
    assert_eq!(occ.seat_links, ["thighs_pelvis-seat"]);
    // Two bodies side by side on the seat, neither called head: no single head.
    let text = r#"
[model]
name = "two-on-a-seat"
[[body]]
name = "left"
mass = 30.0
[[body]]
name = "right"
mass = 30.0
[[contact]]
name = "seat"
[[link]]
upper = "left"
lower = "seat"
k = 50000.0
c = 500.0
[[link]]
upper = "right"
lower = "seat"
k = 50000.0
c = 500.0
"#;
    let two = parse_model(&ModelSource { name: "two.toml".into(), text: text.into() }, &[]).unwrap();
    let e = occupant_head(&two).unwrap_err().to_string();
    assert!(e.contains("head") && e.contains("left, right"), "{e}");
    assert!(compare_with_iso5982(&two, None, 50).is_err());
    assert!(compare_with_iso5982(&m, None, 1).unwrap_err().to_string().contains("at least 2"));
    // A vehicle without a seat body and with several contacts has no occupant.
    let v = presets::load("saravanan-half-car-vehicle", &[]).unwrap();
    assert!(occupant_on_rigid_seat(&v).unwrap_err().to_string().contains("names no seat"));
}
