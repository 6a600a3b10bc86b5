//! Rendering of what the nonlinear behaviour of a model says: a `--nonlinear` run's flights and
//! impacts, a linear answer's validity, the static sag warnings every verb prints. The physics
//! is in the library (`wbv::sim::piecewise`, `wbv::sim::validity`, `wbv::model::statics`).

use crate::table::Table;
use anyhow::Result;
use serde::Serialize;
use wbv::model::statics::SagWarning;
use wbv::model::Statics;
use wbv::road::RoadInput;
use wbv::sim::piecewise::{ElementKind, NonlinearOutcome, PiecewiseSimulator};
use wbv::sim::validity::LinearValidity;
use wbv::sim::TimeResponse;
use wbv::{LinearSystem, Model};

/// A `--nonlinear` run's outcome as `simulate --json` gives it (`"nonlinear": {…}`).
#[derive(Serialize, Debug, Clone)]
pub struct NonlinearSummary {
    /// How the run was made.
    pub method: &'static str,
    /// Flights, impacts, switches.
    #[serde(flatten)]
    pub outcome: NonlinearOutcome,
    /// Static deflections beyond their bounds.
    pub sag_warnings: Vec<SagWarning>,
}

/// How a nonlinear run is made, for people.
pub const METHOD: &str = "piecewise-linear, exact: one exact discretisation per configuration of tyres in contact and stops engaged, switching instants found on the exact solution within the step, samples on the uniform grid";

/// Runs `model` with its unilateral tyres and end-stops over `road`, every output recorded;
/// the seat's acceleration spikes on the stops annotated.
pub fn run(model: &Model, sys: &LinearSystem, statics: &Statics, road: &mut dyn RoadInput, samples: usize, rate_hz: f64) -> Result<(TimeResponse, NonlinearSummary)> {
    let sim = PiecewiseSimulator::new(model, sys, statics, rate_hz)?;
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    let mut run = sim.run(road, samples, &rows)?;
    if let Some(seat) = model.seat_body() {
        run.outcome.annotate_seat(&run.response, seat, sim.elements());
    }
    Ok((run.response, NonlinearSummary { method: METHOD, outcome: run.outcome, sag_warnings: statics.sag_warnings() }))
}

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
