//! The report of `wbv seat-test --out`: the input PSD against its target and tolerance band,
//! the platform and seat spectra, the transmissibility with each person, the SEAT values and
//! the damping test. It renders only what the outcome holds.

use super::{esc, table, Figures, Report};
use crate::outcome::seat_test::SeatTestOutcome;
use crate::plot::{Chart, Scale, Series};
use crate::render::seat_test::{crop, target_on};
use anyhow::Result;
use std::fmt::Write;

/// Frequencies the spectra are drawn over, Hz.
const SPECTRA_HZ: (f64, f64) = (0.2, 20.0);

/// Builds the page.
pub fn seat_test_report(o: &SeatTestOutcome) -> Result<Report> {
    let s = &o.summary;
    let mut rep = Report::new(&format!("wbv seat test: {} — input class {}", s.seat, s.input.class));
    let mut figures = Figures { list: Vec::new(), png_dir: None };

    // SEAT values first.
    let rows: Vec<Vec<String>> = s
        .persons
        .iter()
        .map(|p| {
            let t = &p.time_runs;
            vec![
                format!("{} ({} kg)", p.label, p.mass_kg),
                format!("{:.3}", p.frequency_domain.seat),
                format!("{:.3}", t.mean),
                t.runs.iter().map(|r| format!("{:.3}", r.seat)).collect::<Vec<_>>().join(", "),
                format!("±{:.2} %", 100.0 * t.max_deviation),
                if t.agree_within_5_percent { "yes".into() } else { "no".into() },
            ]
        })
        .collect();
    let mut b = table(&["person", "SEAT, frequency domain", "SEAT, time runs (mean)", "runs", "largest deviation from the mean", "runs within ±5 %"], &rows);
    let _ = write!(b, "<p class=\"note\">{}</p>", esc(&s.limits));
    rep.section("seat", "SEAT values", b);

    // The input and the persons.
    let i = &s.input;
    let mut b = format!(
        "<p>Class <b>{}</b> ({}): {}. Machines: {}.</p><p>Both accelerations weighted {}. Persons: {}.</p>",
        esc(&i.class),
        esc(&i.standard),
        esc(&i.shape_text()),
        esc(&i.machines),
        esc(&i.weighting),
        esc(&s.occupant)
    );
    if let Some(n) = &i.note {
        let _ = write!(b, "<p class=\"note\">{}</p>", esc(n));
    }
    b.push_str("<ul>");
    for n in &s.notes {
        let _ = write!(b, "<li>{}</li>", esc(n));
    }
    b.push_str("</ul>");
    rep.section("input", "Input and persons", b);

    // Input PSD against its target and band, and platform and seat spectra.
    let mut b = String::new();
    if let Some(first) = o.persons.first() {
        let (f, p) = crop(&first.time.platform_psd, SPECTRA_HZ.0, SPECTRA_HZ.1);
        let (t, lo, hi) = target_on(o.class, &f);
        let chart = Chart {
            title: &format!("Platform acceleration PSD of the first run (seed {}) against class {}", first.time.runs.first().map(|r| r.seed).unwrap_or(0), i.class),
            x_label: "frequency (Hz)",
            y_label: "PSD ((m/s²)²/Hz)",
            x_scale: Scale::Log10,
            y_scale: Scale::Linear,
            series: vec![
                Series { label: "platform (periodogram of one period)", x: &f, y: &p },
                Series { label: "target", x: &f, y: &t },
                Series { label: "target − 10 % of peak", x: &f, y: &lo },
                Series { label: "target + 10 % of peak", x: &f, y: &hi },
            ],
            x_range: None,
            y_range: None,
        };
        let svg = figures.add(&chart, "input_psd", 900, 420)?;
        let _ = write!(
            b,
            "<figure>{svg}<figcaption>The generated input on its lines (1/{} Hz apart) against the target PSD and its tolerance band.</figcaption></figure>",
            first.time.platform_psd.freq_hz.get(1).map(|d| format!("{:.0}", 1.0 / d)).unwrap_or_default()
        );
    }
    for pc in &o.persons {
        let (f, p) = crop(&pc.time.platform_psd, SPECTRA_HZ.0, SPECTRA_HZ.1);
        let (_, q) = crop(&pc.time.seat_psd, SPECTRA_HZ.0, SPECTRA_HZ.1);
        let chart = Chart {
            title: &format!("Platform and seat-surface acceleration PSD, {}", pc.label),
            x_label: "frequency (Hz)",
            y_label: "PSD ((m/s²)²/Hz)",
            x_scale: Scale::Log10,
            y_scale: Scale::Log10,
            series: vec![Series { label: "platform", x: &f, y: &p }, Series { label: "seat surface", x: &f, y: &q }],
            x_range: None,
            y_range: None,
        };
        let svg = figures.add(&chart, &format!("spectra_{}", pc.label.split_whitespace().next().unwrap_or("person")), 900, 380)?;
        let _ = write!(b, "<figure>{svg}</figure>");
    }
    rep.section("spectra", "Input PSD and spectra", b);

    // Transmissibility per person.
    let mags: Vec<(String, Vec<f64>, Vec<f64>)> = o
        .persons
        .iter()
        .map(|pc| {
            let (f, t): (Vec<f64>, Vec<f64>) =
                pc.frequency.freq_hz.iter().zip(&pc.frequency.transmissibility).filter(|(f, _)| **f >= 0.2 && **f <= 30.0).map(|(a, b)| (*a, *b)).unzip();
            (pc.label.clone(), f, t)
        })
        .collect();
    let chart = Chart {
        title: "Platform-to-seat transmissibility (linear seat)",
        x_label: "frequency (Hz)",
        y_label: "|seat / platform acceleration| (–)",
        x_scale: Scale::Log10,
        y_scale: Scale::Log10,
        series: mags.iter().map(|(l, f, t)| Series { label: l, x: f, y: t }).collect(),
        x_range: None,
        y_range: None,
    };
    let svg = figures.add(&chart, "transmissibility", 900, 420)?;
    let rows: Vec<Vec<String>> = s
        .persons
        .iter()
        .map(|p| {
            vec![format!("{} ({} kg)", p.label, p.mass_kg), format!("{:.3}", p.frequency_domain.peak_transmissibility), format!("{:.3}", p.frequency_domain.peak_hz)]
        })
        .collect();
    rep.section(
        "transmissibility",
        "Transmissibility with each person",
        format!("<figure>{svg}</figure>{}", table(&["person", "peak transmissibility", "at (Hz)"], &rows)),
    );

    // Damping test.
    let d = &o.damping;
    let (f, t): (Vec<f64>, Vec<f64>) = d.sweep.iter().cloned().unzip();
    let chart = Chart {
        title: &format!("Damping test: {} kg inert mass, sinusoidal sweep", d.mass_kg),
        x_label: "frequency (Hz)",
        y_label: "transmissibility (–)",
        x_scale: Scale::Log10,
        y_scale: Scale::Linear,
        series: vec![Series { label: "sweep", x: &f, y: &t }],
        x_range: None,
        y_range: None,
    };
    let svg = figures.add(&chart, "damping_sweep", 900, 380)?;
    let mut b = format!(
        "<figure>{svg}</figure><p>Transmissibility at resonance <b>{:.3}</b> at {:.3} Hz (the linear seat's FRF peak: {:.3} at {:.3} Hz); platform {:.1} mm peak to peak, {:.2}–{:.2} Hz swept.</p><ul>",
        d.transmissibility,
        d.resonance_hz,
        d.frf_peak.1,
        d.frf_peak.0,
        d.peak_to_peak_m * 1e3,
        d.range_hz.0,
        d.range_hz.1
    );
    for n in &d.notes {
        let _ = write!(b, "<li>{}</li>", esc(n));
    }
    b.push_str("</ul>");
    rep.section("damping", "Damping test", b);
    Ok(rep)
}
