//! Rendering of what the nonlinear behaviour of a model says: a `--nonlinear` run's flights and
//! impacts, a linear answer's validity, for the terminal and the report. The physics is in the
//! library (`wbv::sim::piecewise`, `wbv::sim::validity`, `wbv::model::statics`).

use crate::outcome::simulation::{NonlinearSummary, METHOD};
use crate::table::Table;
use wbv::sim::piecewise::{ElementKind, NonlinearOutcome};
use wbv::sim::validity::LinearValidity;

/// The tyres' table of a nonlinear run: header and rows of text (the terminal's and the
/// report's, which escapes it).
fn tyre_rows(o: &NonlinearOutcome) -> ([&'static str; 8], Vec<Vec<String>>) {
    let rows = o
        .tyres
        .iter()
        .map(|t| {
            vec![
                t.link.clone(),
                format!("{:.0}", t.static_load_n),
                format!("{:.0}", t.min_load_n),
                format!("{:.0}", t.peak_load_n),
                t.flights.to_string(),
                format!("{:.3}", t.time_in_air_s),
                format!("{:.2}", 100.0 * t.fraction_in_air),
                format!("{:.4}", t.longest_flight_s),
            ]
        })
        .collect();
    (["tyre", "static load (N)", "lowest load (N)", "peak load (N)", "flights", "time in the air (s)", "in the air (%)", "longest flight (s)"], rows)
}

/// The stops' table of a nonlinear run, as [`tyre_rows`].
fn stop_rows(o: &NonlinearOutcome) -> ([&'static str; 9], Vec<Vec<String>>) {
    let rows = o
        .stops
        .iter()
        .map(|st| {
            vec![
                st.link.clone(),
                if st.side == ElementKind::ExtensionStop { "extension" } else { "compression" }.to_string(),
                format!("{:.1}", 1e3 * st.travel_m),
                st.impacts.to_string(),
                format!("{:.0}", st.impacts_per_hour),
                format!("{:.3}", st.time_on_stop_s),
                format!("{:.0}", st.peak_force_n),
                format!("{:.3}", st.max_impact_speed_mps),
                st.peak_seat_acceleration.map_or_else(|| "–".into(), |a| format!("{a:.2}")),
            ]
        })
        .collect();
    (["link", "stop", "travel (mm)", "impacts", "per hour", "time on stop (s)", "peak force (N)", "max impact speed (m/s)", "peak seat accel. on it (m/s²)"], rows)
}

/// The nonlinear run's tables, for the terminal (the sag warnings are the assessment's
/// findings, said before its verdict).
pub fn outcome_text(s: &NonlinearSummary) -> String {
    let o = &s.outcome;
    let mut out = format!("Nonlinear run ({}): {} switching instants, {} configurations visited\n", METHOD, o.switches, o.configurations);
    let mut text = |(header, rows): (&[&str], Vec<Vec<String>>)| {
        let mut t = Table::new(header.iter().copied());
        for r in rows {
            t.row(r);
        }
        out += &t.render();
    };
    if !o.tyres.is_empty() {
        let (h, r) = tyre_rows(o);
        text((&h, r));
    }
    if !o.stops.is_empty() {
        let (h, r) = stop_rows(o);
        text((&h, r));
    }
    out
}

/// The validity warnings of a linear answer, one `warning:` line each (empty when it holds and
/// the data raise nothing).
pub fn validity_text(v: &LinearValidity) -> String {
    let mut out = String::new();
    for w in &v.warnings {
        out += &format!("warning: {}\n", w.message());
    }
    out
}

/// The report's section on the nonlinear run or the linear answer's validity, HTML; `None` when
/// there is nothing to say. Give `validity` only when no assessment carries its warnings as
/// findings.
pub fn report_section(nonlinear: Option<&NonlinearSummary>, validity: Option<&LinearValidity>) -> Option<(&'static str, String)> {
    use crate::report::{esc, table};
    if let Some(s) = nonlinear {
        let o = &s.outcome;
        let mut b = format!("<p>{} ({} switching instants, {} configurations).</p>", esc(METHOD), o.switches, o.configurations);
        if !o.tyres.is_empty() {
            let (header, rows) = tyre_rows(o);
            b += &table(&header, &rows);
        }
        if !o.stops.is_empty() {
            let (header, rows) = stop_rows(o);
            b += &table(&header, &rows);
        }
        return Some(("Tyres in the air and end-stop impacts (nonlinear run)", b));
    }
    let v = validity?;
    if v.warnings.is_empty() {
        return None;
    }
    let mut b = String::from("<p>The linear answer linearises about the static equilibrium, where every tyre pushes and no stop is touched. It says of itself:</p>");
    for w in &v.warnings {
        b += &format!("<p class=\"note\">{}</p>", esc(&w.message()));
    }
    Some(("Where the linear answer stops holding", b))
}
