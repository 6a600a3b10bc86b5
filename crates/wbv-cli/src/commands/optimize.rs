//! `wbv optimize SPEC.toml [--json] [--out DIR] [--quiet] [--threads N]`: choose seat and
//! suspension parameters by a GA or NSGA-II (see `wbv::optimize::spec` for the spec format).
//!
//! Exit codes: 0 when the search ended and the optimum meets every constraint; 1 for bad input
//! and also when no design met the constraints (the outputs are written first, with the
//! least-violating design marked infeasible, so the run is not mistaken for a success); 130
//! when interrupted by Ctrl-C (the best so far is written first); 2 for usage errors (clap).

use crate::output::{out_help, print_json, print_written, with_output, write_json, OutputArgs};
use crate::plot::{svg, Chart, Scale, Series};
use crate::report::{esc, inline_svg, table, Report};
use crate::table::Table;
use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use wbv::optimize::{self, Algorithm, Evaluation, Method, Metric, Outcome, Spec};
use wbv_iso2631::exposure::{format_hours, ACTION_A8};
use wbv_iso2631::Assessment;

/// Optimise seat and suspension parameters of a model for the occupant's exposure.
#[derive(Args)]
#[command(
    after_help = "The spec (TOML) names the base model, scenarios (roads), design variables with bounds, objectives, constraints and the algorithm; see examples/optimize-paper-seat.toml.\n\nExamples:\n  wbv optimize examples/optimize-paper-seat.toml --out results/seat\n  wbv optimize examples/optimize-paper-pareto.toml --json --threads 2\n\nExit codes: 0 success; 1 bad input, or no design met the constraints (outputs still written); 130 interrupted (best so far written); 2 usage."
)]
#[command(mut_arg("out", out_help("Write the optimised model, tables, convergence, Pareto front and report.html here")))]
pub struct OptimizeArgs {
    /// The optimisation spec (TOML).
    pub spec: PathBuf,
    #[command(flatten)]
    pub output: OutputArgs,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Worker threads (overrides the spec's; 0: one per core). The result does not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Parts swapped into the spec's base model, before its `set` and the design variables.
    #[command(flatten)]
    pub parts: super::PartArgs,
}

/// A design variable, baseline against optimum (SI units).
#[derive(Serialize)]
pub struct VariableRow {
    pub path: String,
    pub min: f64,
    pub max: f64,
    pub log: bool,
    pub baseline: f64,
    pub optimum: f64,
}

/// An objective or constraint, baseline against optimum, in its metric's unit.
#[derive(Serialize)]
pub struct FigureRow {
    pub label: String,
    pub metric: &'static str,
    pub unit: &'static str,
    /// The scenario it is measured in; `null`: over all (objectives: weighted mean;
    /// constraints: worst).
    pub scenario: Option<String>,
    pub baseline: f64,
    pub optimum: f64,
    /// (optimum − baseline)/baseline, %.
    pub change_percent: f64,
    /// Constraints only: the upper limit (`max = …`), `null` for a lower limit.
    pub max: Option<f64>,
    /// Constraints only: the lower limit (`min = …`), `null` for an upper limit.
    pub min: Option<f64>,
    /// Constraints only: whether baseline and optimum meet it.
    pub baseline_ok: Option<bool>,
    pub optimum_ok: Option<bool>,
}

/// One scenario, baseline against optimum.
#[derive(Serialize)]
pub struct ScenarioRow {
    pub name: String,
    pub road: String,
    pub speed_mps: f64,
    pub weight: f64,
    pub duration_s: f64,
    /// How the optimiser evaluated it: steady (sine), random (frequency integral) or time.
    pub method: &'static str,
    /// Every metric by the optimiser's method, SI units (`null`: not given by that method).
    pub metrics_baseline: Vec<(&'static str, Option<f64>)>,
    pub metrics_optimum: Vec<(&'static str, Option<f64>)>,
    /// Whether the baseline (the optimum) left its linear range in this scenario and was
    /// evaluated by the nonlinear simulation instead of `method`.
    pub nonlinear_baseline: bool,
    pub nonlinear_optimum: bool,
    /// ISO 2631 assessment by time simulation (docs/assessment.md; `null` when it cannot be
    /// assessed).
    pub iso_baseline: Option<Assessment>,
    pub iso_optimum: Option<Assessment>,
}

/// A generation of the convergence history.
#[derive(Serialize)]
pub struct HistoryJson {
    pub generation: usize,
    pub evaluations: usize,
    pub best: f64,
    pub best_feasible: bool,
    pub best_objectives: Vec<Option<f64>>,
    pub feasible_fraction: f64,
    pub front_size: usize,
}

/// A member of the Pareto front.
#[derive(Serialize)]
pub struct ParetoJson {
    pub values: Vec<f64>,
    pub objectives: Vec<f64>,
    pub feasible: bool,
}

/// Everything `wbv optimize` reports.
#[derive(Serialize)]
pub struct Summary {
    pub spec: String,
    pub model: String,
    pub algorithm: &'static str,
    pub population: usize,
    pub generations: usize,
    pub generations_run: usize,
    pub seed: u64,
    pub evaluations: usize,
    /// Of `evaluations`, the candidates that left their linear range in some scenario and were
    /// simulated with end-stops and tyre lift-off.
    pub nonlinear_evaluations: usize,
    pub elapsed_s: f64,
    pub hours_per_day: f64,
    pub interrupted: bool,
    /// Whether the reported optimum meets every constraint.
    pub feasible: bool,
    pub variables: Vec<VariableRow>,
    pub objectives: Vec<FigureRow>,
    pub constraints: Vec<FigureRow>,
    pub scenarios: Vec<ScenarioRow>,
    pub history: Vec<HistoryJson>,
    pub pareto: Vec<ParetoJson>,
    /// The optimised model as TOML, ready for `wbv simulate`.
    pub optimised_model: String,
    pub notes: Vec<String>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn change(b: f64, o: f64) -> f64 {
    if b != 0.0 {
        100.0 * (o - b) / b
    } else {
        f64::NAN
    }
}

fn method_name(m: &Method) -> &'static str {
    match m {
        Method::Steady(_) => "steady (exact sine response)",
        Method::Random { .. } => "random (frequency integral of the ISO 8608 PSD)",
        Method::Time => "time simulation",
    }
}

fn iso(model: &wbv::Model, spec: &Spec, s: &optimize::Scenario, nonlinear: bool, notes: &mut Vec<String>) -> Option<Assessment> {
    match optimize::evaluate::seat_assessment(model, &spec.seat, s, Some(spec.hours), nonlinear) {
        Ok(a) => Some(a),
        Err(e) => {
            notes.push(format!("ISO 2631 in scenario '{}' not assessed: {e}", s.name));
            None
        }
    }
}

/// Builds the summary of a finished run.
pub fn summarise(spec: &Spec, out: &Outcome) -> Summary {
    let names = spec.scenario_names();
    let mut notes = super::replaced_notes(&spec.base);
    let variables = spec
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| VariableRow { path: v.path.clone(), min: v.min, max: v.max, log: v.log, baseline: out.baseline.values[i], optimum: out.optimum.values[i] })
        .collect();
    let objectives = spec
        .objectives
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let (b, x) = (out.baseline.objectives[i], out.optimum.objectives[i]);
            FigureRow {
                label: o.label(&names),
                metric: o.metric.name(),
                unit: o.metric.unit(),
                scenario: o.scenario.map(|s| names[s].clone()),
                baseline: b,
                optimum: x,
                change_percent: change(b, x),
                max: None,
                min: None,
                baseline_ok: None,
                optimum_ok: None,
            }
        })
        .collect();
    let constraints = spec
        .constraints
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (b, x) = (out.baseline.constraints[i], out.optimum.constraints[i]);
            FigureRow {
                label: c.label(&names),
                metric: c.metric.name(),
                unit: c.metric.unit(),
                scenario: c.scenario.map(|s| names[s].clone()),
                baseline: b,
                optimum: x,
                change_percent: change(b, x),
                max: c.bound.max(),
                min: c.bound.min(),
                baseline_ok: Some(c.violation(b) == 0.0),
                optimum_ok: Some(c.violation(x) == 0.0),
            }
        })
        .collect();
    let base_model = optimize::Evaluator::new(spec).map(|e| e.model_at(&out.baseline.values)).unwrap_or_else(|_| spec.base.clone());
    let methods = optimize::evaluate::methods(spec);
    let metrics = |e: &Evaluation, s: usize| Metric::ALL.iter().map(|m| (m.name(), finite(e.metrics[s].get(*m)))).collect();
    let scenarios = spec
        .scenarios
        .iter()
        .enumerate()
        .map(|(i, s)| ScenarioRow {
            name: s.name.clone(),
            road: s.road.canonical(),
            speed_mps: s.speed_mps,
            weight: s.weight,
            duration_s: s.duration_s,
            method: method_name(&methods[i]),
            metrics_baseline: metrics(&out.baseline, i),
            metrics_optimum: metrics(&out.optimum, i),
            nonlinear_baseline: out.baseline.nonlinear[i],
            nonlinear_optimum: out.optimum.nonlinear[i],
            iso_baseline: iso(&base_model, spec, s, out.baseline.nonlinear[i], &mut notes),
            iso_optimum: iso(&out.optimum_model, spec, s, out.optimum.nonlinear[i], &mut notes),
        })
        .collect();
    notes.push("Objectives and constraints come from the optimiser's evaluators (exact steady response for a sine road, frequency integral for an ISO 8608 road, time simulation otherwise; for a candidate whose linear answer leaves the linear range, the piecewise-linear simulation of the scenario with its end-stops and tyre lift-off); the ISO 2631 figures of each scenario come from a time simulation from rest over its duration, as `wbv simulate` does (`--nonlinear` where the design was so evaluated).".into());
    if spec.base.is_nonlinear() {
        notes.push(format!(
            "{} of {} candidates left the linear range (a unilateral tyre lifting off or a link beyond its end-stops, by the linear answer's own checks) and were simulated with end-stops and lift-off.",
            out.nonlinear_evaluations, out.evaluations
        ));
    }
    for (design, e) in [("baseline", &out.baseline), ("optimum", &out.optimum)] {
        let left: Vec<String> = names.iter().zip(&e.nonlinear).filter(|(_, &n)| n).map(|(s, _)| format!("'{s}'")).collect();
        if !left.is_empty() {
            notes.push(format!("The {design} leaves the linear range in scenario {}: its figures there are the nonlinear simulation's.", left.join(", ")));
        }
    }
    for (v, &x) in spec.variables.iter().zip(&out.optimum.values) {
        let g = v.gene(x);
        if g <= 1e-3 || g >= 1.0 - 1e-3 {
            notes.push(format!(
                "{} = {} is at its {} bound: the optimum may lie beyond it; widen the bound if such a value can be built.",
                v.path,
                num(x),
                if g <= 1e-3 { "lower" } else { "upper" }
            ));
        }
    }
    if out.interrupted {
        notes.push("Interrupted: the best design found so far is reported.".into());
    }
    if !out.optimum.feasible() {
        notes.push("No design met every constraint: the least-violating design is reported, and it is NOT feasible.".into());
    }
    Summary {
        spec: spec.source.clone(),
        model: spec.model_name.clone(),
        algorithm: match out.algorithm {
            Algorithm::Ga => "ga",
            Algorithm::Nsga2 => "nsga2",
        },
        population: spec.settings.population,
        generations: spec.settings.generations,
        generations_run: out.history.last().map_or(0, |h| h.generation),
        seed: spec.settings.seed,
        evaluations: out.evaluations,
        nonlinear_evaluations: out.nonlinear_evaluations,
        elapsed_s: out.elapsed_s,
        hours_per_day: spec.hours,
        interrupted: out.interrupted,
        feasible: out.optimum.feasible(),
        variables,
        objectives,
        constraints,
        scenarios,
        history: out
            .history
            .iter()
            .map(|h| HistoryJson {
                generation: h.generation,
                evaluations: h.evaluations,
                best: h.best,
                best_feasible: h.best_feasible,
                best_objectives: h.best_objectives.iter().map(|&x| finite(x)).collect(),
                feasible_fraction: h.feasible_fraction,
                front_size: h.front_size,
            })
            .collect(),
        pareto: out.front.iter().map(|e| ParetoJson { values: e.values.clone(), objectives: e.objectives.clone(), feasible: e.feasible() }).collect(),
        optimised_model: out.optimum_model.to_toml(),
        notes,
    }
}

fn num(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.4e}")
    } else {
        format!("{:.5}", optimize::round_sig(x, 5)).trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// One design's ISO row: scenario, design, seat a_w, A(8), VDV, B.1 zone, hours to the action value.
fn iso_cells(scenario: &str, design: &str, a: &Assessment) -> [String; 7] {
    let z = a.axis(wbv_iso2631::Axis::Z);
    let e = a.exposure.as_ref();
    [
        scenario.to_string(),
        design.to_string(),
        z.map(|z| format!("{:.4}", z.aw)).unwrap_or_else(|| "–".into()),
        e.and_then(|e| e.a8).map(|v| format!("{v:.4}")).unwrap_or_else(|| "–".into()),
        z.map(|z| format!("{:.3}", z.vdv)).unwrap_or_else(|| "–".into()),
        a.zones.as_ref().and_then(|z| z.sqrt.zone).map(|z| z.word().to_string()).unwrap_or_else(|| "–".into()),
        hours(e.and_then(|e| e.hours_to_action_a8)),
    ]
}

fn hours(h: Option<f64>) -> String {
    format_hours(h.unwrap_or(f64::INFINITY))
}

/// The tables for people.
pub fn human(s: &Summary) -> String {
    let mut out = format!(
        "Optimised '{}' ({}) with {}: population {}, {} generations, seed {}, {} evaluations in {:.1} s{}{}\n\n",
        s.model,
        s.spec,
        s.algorithm,
        s.population,
        s.generations_run,
        s.seed,
        s.evaluations,
        s.elapsed_s,
        if s.nonlinear_evaluations > 0 { format!(" ({} simulated with end-stops and lift-off)", s.nonlinear_evaluations) } else { String::new() },
        if s.interrupted { " (interrupted)" } else { "" }
    );
    let mut t = Table::new(["variable", "min", "max", "baseline", "optimum"]);
    for v in &s.variables {
        t.row([format!("{}{}", v.path, if v.log { " (log)" } else { "" }), num(v.min), num(v.max), num(v.baseline), num(v.optimum)]);
    }
    out += &t.render();
    out.push('\n');
    let mut t = Table::new(["objective / constraint", "baseline", "optimum", "change"]);
    for o in &s.objectives {
        t.row([o.label.clone(), num(o.baseline), num(o.optimum), format!("{:+.1} %", o.change_percent)]);
    }
    for c in &s.constraints {
        let ok = |b: Option<bool>| if b == Some(true) { "" } else { " (violated)" };
        t.row([
            c.label.clone(),
            format!("{}{}", num(c.baseline), ok(c.baseline_ok)),
            format!("{}{}", num(c.optimum), ok(c.optimum_ok)),
            format!("{:+.1} %", c.change_percent),
        ]);
    }
    out += &t.render();
    out += &format!("\nISO 2631-1 at the seat by time simulation ({} h a day):\n", s.hours_per_day);
    let mut t = Table::new(["scenario", "design", "a_w (m/s²)", "A(8) (m/s²)", "VDV (m/s^1.75)", "caution zone", "hours to action value"]);
    for sc in &s.scenarios {
        for (label, iso) in [("baseline", &sc.iso_baseline), ("optimum", &sc.iso_optimum)] {
            match iso {
                Some(i) => t.row(iso_cells(&sc.name, label, i)),
                None => t.row([sc.name.clone(), label.into(), "–".into(), "–".into(), "–".into(), "–".into(), "–".into()]),
            }
        }
    }
    out += &t.render();
    if !s.pareto.is_empty() {
        out += &format!("\nPareto front: {} designs (pareto.csv with --out); the optimum above is the compromise closest to the ideal point.\n", s.pareto.len());
    }
    if !s.notes.is_empty() {
        out += "\nNotes:\n";
        for n in &s.notes {
            out += &format!("  - {n}\n");
        }
    }
    out
}

fn convergence_csv(spec: &Spec, s: &Summary) -> String {
    let names = spec.scenario_names();
    let mut c = String::from("generation,evaluations,best,best_feasible,feasible_fraction,front_size");
    for o in &spec.objectives {
        c += &format!(",best {}", o.label(&names));
    }
    c.push('\n');
    for h in &s.history {
        c += &format!("{},{},{},{},{},{}", h.generation, h.evaluations, h.best, h.best_feasible, h.feasible_fraction, h.front_size);
        for b in &h.best_objectives {
            c += &format!(",{}", b.map_or(String::new(), |x| x.to_string()));
        }
        c.push('\n');
    }
    c
}

fn pareto_csv(spec: &Spec, s: &Summary) -> String {
    let names = spec.scenario_names();
    let mut c: Vec<String> = spec.variables.iter().map(|v| v.path.clone()).collect();
    c.extend(spec.objectives.iter().map(|o| o.label(&names)));
    c.push("feasible".into());
    let mut out = c.join(",") + "\n";
    let row = |values: &[f64], objectives: &[f64], feasible: bool, tag: &str| {
        let mut r: Vec<String> = values.iter().chain(objectives).map(|x| x.to_string()).collect();
        r.push(format!("{feasible}{tag}"));
        r.join(",") + "\n"
    };
    for p in &s.pareto {
        out += &row(&p.values, &p.objectives, p.feasible, "");
    }
    out
}

fn charts(spec: &Spec, s: &Summary, out: &Outcome) -> Result<Vec<(String, String)>> {
    let names = spec.scenario_names();
    let mut figs = Vec::new();
    let g: Vec<f64> = s.history.iter().map(|h| h.generation as f64).collect();
    let series_y: Vec<(String, Vec<f64>)> = if s.algorithm == "ga" {
        vec![("best".to_string(), s.history.iter().map(|h| h.best).collect())]
    } else {
        spec.objectives
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let b = out.baseline.objectives[k];
                (format!("{} / baseline", o.metric.name()), s.history.iter().map(|h| h.best_objectives[k].map_or(f64::NAN, |x| x / b)).collect())
            })
            .collect()
    };
    let y_label = if s.algorithm == "ga" && spec.objectives.len() == 1 {
        spec.objectives[0].label(&names)
    } else if s.algorithm == "ga" {
        "weighted sum of objectives / baselines".to_string()
    } else {
        "best feasible value / baseline".to_string()
    };
    let chart = Chart {
        title: "Convergence",
        x_label: "generation",
        y_label: &y_label,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series: series_y.iter().map(|(l, y)| Series { label: l, x: &g, y }).collect(),
        x_range: None,
        y_range: None,
    };
    figs.push(("convergence".to_string(), svg(&chart, 800, 450)?));
    if out.algorithm == Algorithm::Nsga2 && spec.objectives.len() >= 2 && !out.front.is_empty() {
        let fx: Vec<f64> = out.front.iter().map(|e| e.objectives[0]).collect();
        let fy: Vec<f64> = out.front.iter().map(|e| e.objectives[1]).collect();
        let (bx, by) = ([out.baseline.objectives[0]], [out.baseline.objectives[1]]);
        let (ox, oy) = ([out.optimum.objectives[0]], [out.optimum.objectives[1]]);
        let (xl, yl) = (spec.objectives[0].label(&names), spec.objectives[1].label(&names));
        let chart = Chart {
            title: "Pareto front (baseline and chosen optimum marked)",
            x_label: &xl,
            y_label: &yl,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: vec![
                Series { label: "Pareto front", x: &fx, y: &fy },
                Series { label: "baseline", x: &bx, y: &by },
                Series { label: "chosen optimum", x: &ox, y: &oy },
            ],
            x_range: None,
            y_range: None,
        };
        figs.push(("pareto".to_string(), svg(&chart, 800, 500)?));
    }
    Ok(figs)
}

fn report(s: &Summary, figs: &[(String, String)]) -> String {
    let mut rep = Report::new(&format!("wbv optimize: {} ({})", s.model, s.algorithm));
    let mut verdict = String::new();
    for sc in &s.scenarios {
        if let (Some(bi), Some(oi)) = (&sc.iso_baseline, &sc.iso_optimum) {
            let aw = |a: &Assessment| a.axis(wbv_iso2631::Axis::Z).map_or(0.0, |z| z.aw);
            let a8 = |a: &Assessment| a.exposure.as_ref().and_then(|e| e.a8).unwrap_or(0.0);
            let (b, o) = ((aw(bi), a8(bi)), (aw(oi), a8(oi)));
            verdict += &format!(
                "<p class=\"verdict\">Scenario '{}': seat a_w {:.3} → {:.3} m/s² ({:+.1} %), A({}) {:.3} → {:.3} m/s²; the exposure action value ({ACTION_A8} m/s²) is reached after {} → {} of driving a day.</p>\n",
                esc(&sc.name),
                b.0,
                o.0,
                change(b.0, o.0),
                s.hours_per_day,
                b.1,
                o.1,
                esc(&hours(bi.exposure.as_ref().and_then(|e| e.hours_to_action_a8))),
                esc(&hours(oi.exposure.as_ref().and_then(|e| e.hours_to_action_a8)))
            );
        }
    }
    if !s.feasible {
        verdict += "<p class=\"note\">No design met every constraint: the design shown is the least-violating one and is NOT feasible.</p>\n";
    }
    if s.interrupted {
        verdict += "<p class=\"note\">The run was interrupted: the best design found so far is shown.</p>\n";
    }
    rep.section("verdict", "Verdict", verdict);
    let vars: Vec<Vec<String>> = s.variables.iter().map(|v| vec![v.path.clone(), num(v.min), num(v.max), v.log.to_string(), num(v.baseline), num(v.optimum)]).collect();
    rep.section("variables", "Design variables (SI units)", table(&["variable", "min", "max", "log scale", "baseline", "optimum"], &vars));
    let mut rows: Vec<Vec<String>> =
        s.objectives.iter().map(|o| vec![format!("objective: {}", o.label), num(o.baseline), num(o.optimum), format!("{:+.1} %", o.change_percent)]).collect();
    rows.extend(s.constraints.iter().map(|c| vec![format!("constraint: {}", c.label), num(c.baseline), num(c.optimum), format!("{:+.1} %", c.change_percent)]));
    let mut body = table(&["figure", "baseline", "optimum", "change"], &rows);
    let iso_rows: Vec<Vec<String>> = s
        .scenarios
        .iter()
        .flat_map(|sc| {
            [("baseline", &sc.iso_baseline), ("optimum", &sc.iso_optimum)].into_iter().map(move |(l, i)| match i {
                Some(i) => iso_cells(&sc.name, l, i).to_vec(),
                None => vec![sc.name.clone(), l.to_string(), "–".into(), "–".into(), "–".into(), "–".into(), "–".into()],
            })
        })
        .collect();
    body += &format!("<p>ISO 2631-1 at the seat by time simulation, {} h a day:</p>\n", s.hours_per_day);
    body += &table(&["scenario", "design", "a_w (m/s²)", "A(8) (m/s²)", "VDV (m/s^1.75)", "caution zone", "hours to action value"], &iso_rows);
    rep.section("before-after", "Before and after", body);
    let yes_no = |b: bool| if b { "nonlinear simulation" } else { "as the scenario" };
    let scen: Vec<Vec<String>> = s
        .scenarios
        .iter()
        .map(|sc| {
            vec![
                sc.name.clone(),
                sc.road.clone(),
                num(sc.speed_mps),
                num(sc.weight),
                sc.method.to_string(),
                yes_no(sc.nonlinear_baseline).into(),
                yes_no(sc.nonlinear_optimum).into(),
            ]
        })
        .collect();
    rep.section("scenarios", "Scenarios", table(&["scenario", "road", "speed (m/s)", "weight", "evaluated by", "baseline", "optimum"], &scen));
    for (stem, svg) in figs {
        let title = if stem == "pareto" { "Pareto front" } else { "Convergence" };
        rep.section(stem, title, format!("<figure>{}</figure>", inline_svg(svg)));
    }
    rep.section("model", "Optimised model (TOML)", format!("<pre>{}</pre>", esc(&s.optimised_model)));
    let notes: String = s.notes.iter().map(|n| format!("<li>{}</li>", esc(n))).collect();
    rep.section("notes", "Notes", format!("<ul>{notes}</ul>"));
    rep.render()
}

fn write_outputs(dir: &Path, spec: &Spec, s: &Summary, out: &Outcome) -> Result<()> {
    let w = |name: &str, text: &str| std::fs::write(dir.join(name), text).with_context(|| format!("cannot write {name}"));
    w("optimised-model.toml", &s.optimised_model)?;
    write_json(dir, "summary.json", s)?;
    w("convergence.csv", &convergence_csv(spec, s))?;
    if !s.pareto.is_empty() {
        w("pareto.csv", &pareto_csv(spec, s))?;
    }
    let figs = charts(spec, s, out)?;
    for (stem, svg) in &figs {
        w(&format!("{stem}.svg"), svg)?;
    }
    w("report.html", &report(s, &figs))?;
    Ok(())
}

/// Runs `wbv optimize`.
pub fn run(args: &OptimizeArgs) -> Result<()> {
    let mut spec = optimize::load_spec_with(&args.spec, &args.parts.swaps()?)?;
    // Refuse, before the output directory and the search, a scenario the evaluator cannot run.
    optimize::evaluate::planned(&spec)?;
    if let Some(t) = args.threads {
        spec.settings.threads = t;
    }
    let compute = || {
        // Ctrl-C asks the search to stop after the current generation (the best so far is
        // written); a second one ends the process at once.
        let stop = crate::output::stop_gracefully();
        let show = !args.quiet && std::io::stderr().is_terminal();
        let bar = if show {
            let b = indicatif::ProgressBar::new(spec.settings.generations as u64 + 1);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} generation {pos}/{len}  best {msg}  elapsed {elapsed}  left {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        } else {
            indicatif::ProgressBar::hidden()
        };
        let outcome = optimize::optimize(&spec, stop, &mut |g| {
            bar.set_position(g.generation as u64 + 1);
            let f = &g.best.fitness;
            bar.set_message(format!("{}{}", num(f.objectives[0]), if f.feasible() { "" } else { " (infeasible)" }));
        })?;
        bar.finish_and_clear();
        let summary = summarise(&spec, &outcome);
        Ok((outcome, summary))
    };
    let ((outcome, summary), written) = with_output(&args.output, compute, |dir, (outcome, summary)| write_outputs(dir, &spec, summary, outcome))?;
    if args.output.json {
        print_json(&summary)?;
    } else {
        print!("{}", human(&summary));
        match &written {
            Some(p) => print_written(
                p,
                &format!("optimised-model.toml, report.html, summary.json, convergence.csv/.svg{}", if summary.pareto.is_empty() { "" } else { ", pareto.csv/.svg" }),
            ),
            None => println!("\nAdd --out DIR for the optimised model (TOML for `wbv simulate`), the report and the plots."),
        }
    }
    // The outputs are written; the exit code still tells a script that this is no success.
    let _ = std::io::Write::flush(&mut std::io::stdout());
    if outcome.interrupted {
        eprintln!("interrupted: the best design found so far is reported");
        std::process::exit(130);
    }
    if !summary.feasible {
        eprintln!("error: no design met every constraint; the least-violating one is reported (see the constraint rows), and it is not feasible");
        std::process::exit(1);
    }
    Ok(())
}
