//! Rendering of what the nonlinear behaviour of a model says: a `--nonlinear` run's flights and
//! impacts, a linear answer's validity, for the terminal and the report. The physics is in the
//! library (`wbv::sim::piecewise`, `wbv::sim::validity`, `wbv::model::statics`).

use crate::outcome::simulation::{NonlinearSummary, METHOD};
use crate::table::Table;
use wbv::sim::piecewise::ElementKind;
use wbv::sim::validity::LinearValidity;

/// The nonlinear run's tables, for the terminal (the sag warnings are the assessment's
/// findings, said before its verdict).
pub fn outcome_text(s: &NonlinearSummary) -> String {
    let o = &s.outcome;
    let mut out = format!("Nonlinear run ({}): {} switching instants, {} configurations visited\n", METHOD, o.switches, o.configurations);
    if !o.tyres.is_empty() {
        let mut t = Table::new(["tyre", "static load (N)", "flights", "time in the air (s)", "in the air (%)", "longest flight (s)"]);
        for ty in &o.tyres {
            t.row([
                ty.link.clone(),
                format!("{:.0}", ty.static_load_n),
                ty.flights.to_string(),
                format!("{:.3}", ty.time_in_air_s),
                format!("{:.2}", 100.0 * ty.fraction_in_air),
                format!("{:.4}", ty.longest_flight_s),
            ]);
        }
        out += &t.render();
    }
    if !o.stops.is_empty() {
        let mut t = Table::new([
            "link",
            "stop",
            "travel (mm)",
            "impacts",
            "per hour",
            "time on stop (s)",
            "peak force (N)",
            "max impact speed (m/s)",
            "peak seat accel. on it (m/s²)",
        ]);
        for st in &o.stops {
            t.row([
                st.link.clone(),
                if st.side == ElementKind::ExtensionStop { "extension" } else { "compression" }.to_string(),
                format!("{:.1}", 1e3 * st.travel_m),
                st.impacts.to_string(),
                format!("{:.0}", st.impacts_per_hour),
                format!("{:.3}", st.time_on_stop_s),
                format!("{:.0}", st.peak_force_n),
                format!("{:.3}", st.max_impact_speed_mps),
                st.peak_seat_acceleration.map_or_else(|| "–".into(), |a| format!("{a:.2}")),
            ]);
        }
        out += &t.render();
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
            let rows: Vec<Vec<String>> = o
                .tyres
                .iter()
                .map(|t| {
                    vec![
                        esc(&t.link),
                        format!("{:.0}", t.static_load_n),
                        t.flights.to_string(),
                        format!("{:.3}", t.time_in_air_s),
                        format!("{:.2}", 100.0 * t.fraction_in_air),
                        format!("{:.4}", t.longest_flight_s),
                    ]
                })
                .collect();
            b += &table(&["tyre", "static load (N)", "flights", "time in the air (s)", "in the air (%)", "longest flight (s)"], &rows);
        }
        if !o.stops.is_empty() {
            let rows: Vec<Vec<String>> = o
                .stops
                .iter()
                .map(|st| {
                    vec![
                        esc(&st.link),
                        if st.side == ElementKind::ExtensionStop { "extension" } else { "compression" }.to_string(),
                        format!("{:.1}", 1e3 * st.travel_m),
                        st.impacts.to_string(),
                        format!("{:.0}", st.impacts_per_hour),
                        format!("{:.0}", st.peak_force_n),
                        format!("{:.3}", st.max_impact_speed_mps),
                        st.peak_seat_acceleration.map_or_else(|| "–".into(), |a| format!("{a:.2}")),
                    ]
                })
                .collect();
            b += &table(&["link", "stop", "travel (mm)", "impacts", "per hour", "peak force (N)", "max impact speed (m/s)", "peak seat accel. (m/s²)"], &rows);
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
