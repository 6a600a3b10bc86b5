//! The report of a simulation (`wbv run`, `wbv simulate --out`).

pub use super::Figure;
use super::{esc, inline_svg, schematic::schematic_svg, table, Figures, Report};
use crate::outcome::simulation::Outcome;
use crate::plot::{Chart, Scale, Series};
use anyhow::Result;
use std::fmt::Write;
use wbv::assembly::OutputKind;
use wbv::equations::equations;
use wbv::freq::C64 as Complex;
use wbv::LinearSystem;

/// What the report shows of the model itself, found by the command that ran it: the report
/// derives nothing (no assembly, no modal analysis of its own).
pub struct ModelFacts {
    /// Degrees of freedom.
    pub dofs: usize,
    /// The equations of motion, one line each.
    pub equations: Vec<String>,
    /// Each link's stiffness symbol as the equations print it, in the model's link order.
    pub link_symbols: Vec<String>,
    /// The modal analysis with each damped mode's character, or why it could not be made.
    pub modes: std::result::Result<(wbv::freq::modes::ModalAnalysis, Vec<String>), String>,
    /// Frequencies of the responses below, Hz.
    pub frequencies_hz: Vec<f64>,
    /// |displacement / road displacement| of every heave DOF, every contact moved with its delay.
    pub transmissibility: Vec<(String, Vec<f64>)>,
    /// |head / seat acceleration| of the occupant on a rigid seat, when the model has a head,
    /// or why it could not be computed.
    pub seat_to_head: Option<std::result::Result<Vec<f64>, String>>,
}

impl ModelFacts {
    /// The facts of `model`, assembled as `sys`, driven at `speed_mps` for the road's delays.
    pub fn of(model: &wbv::Model, sys: &LinearSystem, speed_mps: f64) -> Result<ModelFacts> {
        let freqs = wbv::freq::frf::log_grid(0.2, 50.0, 300)?;
        let delays = wbv::road::contact_delays(model, speed_mps)?;
        let map = sys.outputs();
        let mut mags: Vec<Vec<f64>> = vec![Vec::new(); sys.n()];
        for &f in &freqs {
            let w = 2.0 * std::f64::consts::PI * f;
            let u: Vec<Complex> = delays.iter().map(|tau| Complex::from_polar(1.0, -w * tau)).collect();
            if let Some(y) = wbv::freq::output_amplitudes(sys, &map, w, &u) {
                for (i, d) in sys.dofs.iter().enumerate() {
                    let row = map.row(&d.name, OutputKind::Displacement).unwrap_or(i);
                    mags[i].push(y[row].norm());
                }
            }
        }
        let transmissibility = mags.into_iter().zip(&sys.dofs).filter(|(m, d)| d.unit() == "m" && m.len() == freqs.len()).map(|(m, d)| (d.name.clone(), m)).collect();
        let seat_to_head = model
            .body_index("head")
            .is_some()
            .then(|| wbv::freq::occupant::occupant_response(model, "head", &freqs).map(|o| o.seat_to_head.iter().map(|z| z.norm()).collect()).map_err(|e| e.to_string()));
        Ok(ModelFacts {
            dofs: sys.n(),
            equations: equations(sys).iter().map(|e| e.to_text()).collect(),
            link_symbols: wbv::equations::link_symbols(model, sys),
            modes: wbv::freq::modes::modal_analysis(sys)
                .map(|m| {
                    let names = m.modes.iter().map(|d| wbv::freq::modes::mode_name(model, sys, &d.shape)).collect();
                    (m, names)
                })
                .map_err(|e| e.to_string()),
            frequencies_hz: freqs,
            transmissibility,
            seat_to_head,
        })
    }
}

/// Optional comparison with the paper's Table 2: (DOF, r.m.s. acceleration m/s²) and the
/// explanation of why they differ.
pub struct PaperTable<'a> {
    pub rows: &'a [(&'a str, f64)],
    pub why: &'a str,
}

/// Builds the page and the figures it contains.
pub fn simulation_report(outcome: &Outcome, facts: &ModelFacts, paper: Option<PaperTable>, png_dir: Option<&std::path::Path>) -> Result<(Report, Vec<Figure>)> {
    let model = &outcome.model;
    let sum = &outcome.summary;
    let r = &outcome.response;
    let mut rep = Report::new(&format!("wbv: {} — {} s over {}", sum.model, sum.duration_s, sum.road.kind));
    let mut figures = Figures { list: Vec::new(), png_dir };

    // Verdict first: what the driver needs to know.
    if let Some(iso) = &sum.iso2631 {
        rep.section("verdict", "Verdict", super::assessment::verdict_html(iso));
    }

    // Scenario and every assumption.
    let mut body = format!(
        "<p>Model <b>{}</b>, {} degrees of freedom; {} s at {} Hz, {} exact discretisation (matrix exponential, first-order hold on the road).</p><p>Road: {}</p>",
        esc(&sum.model),
        facts.dofs,
        sum.duration_s,
        sum.rate_hz,
        sum.stepper,
        esc(&sum.road.description)
    );
    if let Some(d) = &model.model.description {
        let _ = write!(body, "<p>{}</p>", esc(d));
    }
    body.push_str("<p>Sources, corrections and assumptions (an <i>Assumption</i> is wbv's choice, not a source):</p><ul>");
    for n in &sum.notes {
        let _ = write!(body, "<li>{}</li>", esc(n));
    }
    body.push_str("</ul>");
    rep.section("scenario", "Scenario and assumptions", body);

    rep.section("schematic", "Model schematic", format!("<figure>{}<figcaption>Drawn from the model's topology: blocks are masses, zigzags springs, pistons dampers; road contacts at the bottom.</figcaption></figure>", inline_svg(&schematic_svg(model, &facts.link_symbols))));

    // Where things are, to scale, when the model says: a length (contacts at different x) or a
    // width (right-track contacts). A quarter car has neither, and its schematic says it all.
    if super::views::has_extent(model) {
        let mut b = format!("<figure>{}", inline_svg(&super::views::side_view_svg(model)));
        if super::views::has_width(model) {
            b.push_str(&inline_svg(&super::views::rear_view_svg(model)));
        }
        let _ = write!(b, "<figcaption>{}</figcaption></figure>", esc(&super::views::caption(model)));
        rep.section("views", "Geometry: side and rear views", b);
    }

    let mut eq = String::from("<pre>");
    for e in &facts.equations {
        let _ = writeln!(eq, "{}", esc(e));
    }
    eq.push_str("</pre>");
    rep.section("equations", "Equations of motion", eq + "<p>Derived from the links, never typed by hand; coordinates from static equilibrium.</p>");

    // Modes.
    match &facts.modes {
        Ok((m, names)) => {
            let rows: Vec<Vec<String>> = m
                .modes
                .iter()
                .zip(names)
                .map(|(d, name)| vec![format!("{:.3}", d.frequency_hz), format!("{:.3}", d.damping_ratio), name.clone(), crate::render::modes::energy_text(&d.shape)])
                .collect();
            let mut b = table(&["natural frequency (Hz)", "damping ratio", "character", "most kinetic energy"], &rows);
            if !m.overdamped.is_empty() {
                let od: Vec<String> = m.overdamped.iter().map(|o| format!("{:.4} s", o.time_constant_s)).collect();
                let _ = write!(b, "<p>Overdamped roots, time constants: {}.</p>", esc(&od.join(", ")));
            }
            let und: Vec<String> = m.undamped_hz.iter().map(|f| format!("{f:.3}")).collect();
            let _ = write!(b, "<p>Undamped natural frequencies (Hz): {}.</p>", esc(&und.join(", ")));
            rep.section("modes", "Modes", b);
        }
        Err(e) => rep.section("modes", "Modes", format!("<p>Not computed: {}</p>", esc(e))),
    }

    // Accelerations against time, the paper's figures.
    let t: Vec<f64> = (0..r.samples).map(|k| r.time(k)).collect();
    let zoom_s = 5.0f64.min(r.duration_s());
    let z0 = r.samples - ((zoom_s / r.dt).round() as usize).min(r.samples);
    let mut b = String::new();
    for d in &sum.dofs {
        let Some(a) = r.get(&d.name, OutputKind::Acceleration) else { continue };
        let ylabel = format!("acceleration ({})", d.acceleration_unit);
        for (suffix, range, title) in [("", 0..r.samples, format!("{}: whole run", d.name)), ("_zoom", z0..r.samples, format!("{}: last {zoom_s} s", d.name))] {
            let chart = Chart {
                title: &title,
                x_label: "time (s)",
                y_label: &ylabel,
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                series: vec![Series { label: &d.name, x: &t[range.clone()], y: &a[range] }],
                x_range: None,
                y_range: None,
            };
            let s = figures.add(&chart, &format!("acceleration_{}{suffix}", d.name), 900, 300)?;
            let _ = write!(b, "<figure>{s}</figure>");
        }
    }
    rep.section("time-histories", "Acceleration against time", b);

    // r.m.s. table, beside Table 2 for the paper's presets.
    let mut header = crate::render::simulation::DOF_COLUMNS.to_vec();
    if paper.is_some() {
        header.push("paper Table 2 r.m.s. (m/s²)");
    }
    let rows: Vec<Vec<String>> = sum
        .dofs
        .iter()
        .map(|d| {
            let mut row = crate::render::simulation::dof_cells(d);
            if let Some(p) = &paper {
                row.push(p.rows.iter().find(|(n, _)| *n == d.name).map(|(_, a)| format!("{a:.2}")).unwrap_or_else(|| "–".into()));
            }
            row
        })
        .collect();
    let mut b = table(&header, &rows);
    if let Some(p) = &paper {
        let _ = write!(b, "<p class=\"note\">{}</p>", esc(p.why));
    }
    rep.section("rms", "r.m.s. and peak accelerations", b);

    // Tyres in the air and end-stop impacts (a nonlinear run), or where the linear answer
    // stops holding when no assessment carries it as findings.
    let validity = if sum.iso2631.is_none() { sum.linear_validity.as_ref() } else { None };
    if let Some((title, b)) = crate::render::nonlinear::report_section(sum.nonlinear.as_ref(), validity) {
        rep.section("nonlinear", title, b);
    }

    // ISO 2631.
    if let Some(iso) = &sum.iso2631 {
        let b = super::assessment::assessment_html(&mut figures, iso)?;
        rep.section("iso2631", "ISO 2631-1 assessment and Directive 2002/44/EC", b);
    }

    // Frequency responses: road to every mass, and seat to head.
    let freqs = &facts.frequencies_hz;
    let series: Vec<Series> = facts.transmissibility.iter().map(|(name, m)| Series { label: name, x: freqs, y: m }).collect();
    let chart = Chart {
        title: "Transmissibility from the road (all contacts, with their delays)",
        x_label: "frequency (Hz)",
        y_label: "|displacement / road displacement| (–)",
        x_scale: Scale::Log10,
        y_scale: Scale::Log10,
        series,
        x_range: None,
        y_range: None,
    };
    let road_svg = figures.add(&chart, "transmissibility_road", 900, 450)?;
    let mut b = format!("<p>Road moving every contact with its delay at {} m/s.</p><figure>{road_svg}</figure>", sum.road.speed_mps);
    if let Some(response) = &facts.seat_to_head {
        match response {
            Ok(m) => {
                let (ipk, pk) = m.iter().cloned().enumerate().fold((0, 0.0), |a, (i, v)| if v > a.1 { (i, v) } else { a });
                let chart = Chart {
                    title: "Seat-to-head transmissibility (occupant on a rigid seat)",
                    x_label: "frequency (Hz)",
                    y_label: "|head / seat acceleration| (–)",
                    x_scale: Scale::Log10,
                    y_scale: Scale::Linear,
                    series: vec![Series { label: "seat to head", x: freqs, y: m }],
                    x_range: None,
                    y_range: None,
                };
                let s = figures.add(&chart, "seat_to_head", 900, 400)?;
                let _ = write!(b, "<p>Seat-to-head transmissibility peaks at {pk:.2} near {:.2} Hz.</p><figure>{s}</figure>", freqs[ipk]);
            }
            Err(e) => {
                let _ = write!(b, "<p>Seat-to-head transmissibility not computed: {}</p>", esc(e));
            }
        }
    }
    rep.section("frequency-response", "Frequency responses", b);
    Ok((rep, figures.list))
}
