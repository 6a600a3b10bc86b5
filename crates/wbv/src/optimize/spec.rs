//! The optimisation spec: a TOML file naming the base model, the scenarios, the design
//! variables, the objectives, the constraints and the algorithm.
//!
//! ```toml
//! model = "saravanan-half-car"        # a preset, or a model file (relative to the spec)
//! set = ["seat.mass=5"]                # optional --set overrides of the base model
//! hours = 8                            # hours of such driving a day, for A(8) (default 8)
//! seat_class = "AG2"                   # seat-test input class of seat_factor (EM1–EM9,
//!                                      # AG1–AG3, IT1–IT4); needed by seat_factor only
//!
//! [[scenario]]
//! name = "field"
//! road = "sine"                        # any --road spec: sine, iso8608:C, bump:…, csv:…
//! speed = 2.0                          # m/s (default 2.0)
//! weight = 1.0                         # in the weighted mean of the objectives (default 1)
//! duration = 120                       # s: VDV, time simulation and the final table (default 120)
//!
//! [[variable]]
//! path = "seat-body.k"                 # a number of the model, as for --set: a body's mass or
//!                                      # inertias, a link's k, c, attachment points or stops
//!                                      # (stops.extension, .compression, .k, .c), a contact's x or delay
//! min = 1000.0
//! max = 20000.0
//! log = true                           # search in log scale (needs min > 0)
//!
//! [[objective]]
//! metric = "seat_aw"                   # seat_aw, head_rms, seat_vdv, seat_travel_rms,
//!                                      # seat_travel_peak, tyre_load_rms, seat_static_sag,
//!                                      # seat_natural_frequency, tyre_lift_off_fraction,
//!                                      # endstop_impacts_per_hour, seat_factor,
//!                                      # damping_transmissibility
//!
//! [[constraint]]
//! metric = "seat_travel_rms"
//! max = 0.025                          # in the metric's SI unit (or min = … for a floor)
//!
//! [algorithm]
//! kind = "ga"                          # ga (one objective, or several with weights) or nsga2
//! population = 40
//! generations = 40
//! seed = 1
//! ```

use super::objective::{Bound, Constraint, Metric, Objective};
use super::operators::Variation;
use super::search::{Settings, MIN_GENERATIONS, MIN_POPULATION};
use crate::error::{Result, WbvError};
use crate::model::{file::parse_model_unassembled, parse_model_with, Model, ModelSource, Swaps};
use crate::road::{RoadDefaults, RoadSpec, SineSpec};
use crate::seat_test::InputClass;
use serde::Deserialize;
use std::path::Path;

/// Points per decade of the frequency integral inside a search: coarser than the 400 used
/// elsewhere, for speed; the test suite checks it stays within 0.2 % of 400 on the paper's cars.
pub const DEFAULT_POINTS_PER_DECADE: usize = 100;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    model: String,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    hours: Option<f64>,
    #[serde(default)]
    seat_link: Option<String>,
    #[serde(default)]
    head: Option<String>,
    #[serde(default)]
    seat_class: Option<String>,
    #[serde(default, rename = "scenario")]
    scenarios: Vec<ScenarioFile>,
    #[serde(default, rename = "variable")]
    variables: Vec<VariableFile>,
    #[serde(default, rename = "objective")]
    objectives: Vec<ObjectiveFile>,
    #[serde(default, rename = "constraint")]
    constraints: Vec<ConstraintFile>,
    algorithm: AlgorithmFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    road: Option<String>,
    #[serde(default)]
    speed: Option<f64>,
    #[serde(default)]
    weight: Option<f64>,
    #[serde(default)]
    duration: Option<f64>,
    #[serde(default)]
    rate: Option<f64>,
    #[serde(default)]
    method: Option<String>,
    #[serde(default)]
    points_per_decade: Option<usize>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableFile {
    path: String,
    min: f64,
    max: f64,
    #[serde(default)]
    log: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectiveFile {
    metric: String,
    #[serde(default)]
    scenario: Option<String>,
    #[serde(default)]
    weight: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintFile {
    metric: String,
    #[serde(default)]
    scenario: Option<String>,
    #[serde(default)]
    max: Option<f64>,
    #[serde(default)]
    min: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AlgorithmFile {
    kind: String,
    #[serde(default)]
    population: Option<usize>,
    #[serde(default)]
    generations: Option<usize>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    threads: Option<usize>,
}

/// What a scenario asks of its evaluation (`method = "auto"` or `"time"`). The method itself is
/// the evaluator's choice ([`super::evaluate::plan`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodRequest {
    /// The fastest exact method the road and the metrics allow (the default).
    Auto,
    /// Time simulation from rest, whatever the road.
    Time,
}

/// One road condition the design must cope with.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name, for tables and `scenario = "…"` references.
    pub name: String,
    /// The road as parsed.
    pub road: RoadSpec,
    /// Forward speed, m/s.
    pub speed_mps: f64,
    /// Weight in the mean over scenarios (positive, dimensionless).
    pub weight: f64,
    /// Duration of the exposure measured: VDV, time simulation, final table, s.
    pub duration_s: f64,
    /// Sample rate of time simulation, Hz.
    pub rate_hz: f64,
    /// Points per decade of the frequency integral of a random road.
    pub points_per_decade: usize,
    /// What the spec asks of its evaluation inside the optimiser.
    pub method: MethodRequest,
    /// Where its road is written (`spec.toml, line 12`, or the file alone), for the messages of
    /// the evaluator's planning.
    pub road_at: String,
}

/// A design variable: a number of the model, its bounds and scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its path, as for `--set` (e.g. `seat-body.k`).
    pub path: String,
    /// Lower bound, SI unit of the field.
    pub min: f64,
    /// Upper bound, SI unit of the field.
    pub max: f64,
    /// Whether the search is uniform in ln(value) (for stiffnesses and dampings spanning
    /// decades).
    pub log: bool,
}

impl Variable {
    /// Gene in [0, 1] → value.
    pub fn value(&self, gene: f64) -> f64 {
        let t = gene.clamp(0.0, 1.0);
        if self.log {
            (self.min.ln() + t * (self.max.ln() - self.min.ln())).exp()
        } else {
            self.min + t * (self.max - self.min)
        }
    }

    /// Value → gene in [0, 1] (clamped).
    pub fn gene(&self, value: f64) -> f64 {
        let t = if self.log { (value.ln() - self.min.ln()) / (self.max.ln() - self.min.ln()) } else { (value - self.min) / (self.max - self.min) };
        if t.is_nan() {
            0.5
        } else {
            t.clamp(0.0, 1.0)
        }
    }
}

/// Which algorithm runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// Real-coded GA, one objective (or a weighted sum).
    Ga,
    /// NSGA-II, a Pareto front of several objectives.
    Nsga2,
}

/// A validated spec.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The file it came from (for messages).
    pub source: String,
    /// The base model as written in the spec.
    pub model_name: String,
    /// Overrides of the base model.
    pub sets: Vec<String>,
    /// The base model, overrides applied, validated.
    pub base: Model,
    /// Hours of such driving a day, h.
    pub hours: f64,
    /// Name of the seat body.
    pub seat: String,
    /// Name of the seat suspension link (seat travel).
    pub seat_link: String,
    /// Name of the head body, when there is one.
    pub head: Option<String>,
    /// Seat-test input class of the `seat_factor` metric (`seat_class = "AG2"`), when given.
    pub seat_class: Option<InputClass>,
    /// Road conditions.
    pub scenarios: Vec<Scenario>,
    /// Design variables.
    pub variables: Vec<Variable>,
    /// Objectives.
    pub objectives: Vec<Objective>,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// Algorithm.
    pub algorithm: Algorithm,
    /// Population, generations, seed, threads.
    pub settings: Settings,
}

/// Reads and validates a spec file.
pub fn load_spec(path: &Path) -> Result<Spec> {
    load_spec_with(path, &Swaps::default())
}

/// Reads and validates a spec file whose base model has `swaps` applied (parts from the
/// command line: `wbv optimize --occupant …`).
pub fn load_spec_with(path: &Path, swaps: &Swaps) -> Result<Spec> {
    let text = std::fs::read_to_string(path).map_err(|e| WbvError::Unreadable { path: path.display().to_string(), reason: e.to_string() })?;
    parse_spec_with(&path.display().to_string(), &text, path.parent(), swaps)
}

/// Parses and validates spec text from `source` (a file name, for messages); relative model
/// files are looked up in `dir` first.
pub fn parse_spec(source: &str, text: &str, dir: Option<&Path>) -> Result<Spec> {
    parse_spec_with(source, text, dir, &Swaps::default())
}

/// [`parse_spec`] with parts of the base model swapped (`swaps`), before its `set` overrides
/// and the design variables apply.
pub fn parse_spec_with(source: &str, text: &str, dir: Option<&Path>, swaps: &Swaps) -> Result<Spec> {
    let file = parse_file(source, text)?;
    validate(file, &At { source, text }, dir, swaps)
}

/// The spec file as written (TOML), its syntax errors naming the file and line.
fn parse_file(source: &str, text: &str) -> Result<SpecFile> {
    toml::from_str(text).map_err(|e| {
        let at = e.span().map(|s| format!(", line {}", text[..s.start.min(text.len())].matches('\n').count() + 1)).unwrap_or_default();
        WbvError::Parse { source_name: format!("{source}{at}"), message: e.message().trim().to_string() }
    })
}

/// The spec's text, for messages: errors name the file and, when the offending text can be
/// found, its line.
struct At<'a> {
    source: &'a str,
    text: &'a str,
}

impl At<'_> {
    /// The file, and the 1-based line of the first occurrence of `needle` when there is one.
    fn place(&self, needle: &str) -> String {
        let line = if needle.is_empty() { None } else { self.text.find(needle).map(|o| self.text[..o].matches('\n').count() + 1) };
        line.map(|l| format!("{}, line {l}", self.source)).unwrap_or_else(|| self.source.to_string())
    }

    /// An invalid spec at `needle` (see [`At::place`]).
    fn err(&self, needle: &str, message: String) -> WbvError {
        WbvError::Invalid { source_name: self.place(needle), message }
    }
}

/// The spec file, checked section by section in the order of its messages.
fn validate(file: SpecFile, at: &At, dir: Option<&Path>, swaps: &Swaps) -> Result<Spec> {
    let base = base_model(&file, at, dir, swaps)?;
    let hours = hours(&file, at)?;
    // Objectives and constraints before the scenarios: a reference names a scenario.
    let names = scenario_names(&file);
    let objectives = objectives(&file, &names, at)?;
    let constraints = constraints(&file, &names, at)?;
    let metrics: Vec<Metric> = objectives.iter().map(|o| o.metric).chain(constraints.iter().map(|c| c.metric)).collect();
    check_head(&metrics, &base, at)?;
    let seat_class = seat_class(&file, at)?;
    check_seat_test(&metrics, &base, seat_class, at)?;
    let scenarios = scenarios(&file, &names, at)?;
    let variables = variables(&file, &base, at, swaps)?;
    let (algorithm, settings) = algorithm(&file.algorithm, &objectives, at)?;
    Ok(Spec {
        source: at.source.to_string(),
        model_name: file.model,
        sets: file.set,
        base: base.model,
        hours,
        seat: base.seat,
        seat_link: base.seat_link,
        head: base.head,
        seat_class,
        scenarios,
        variables,
        objectives,
        constraints,
        algorithm,
        settings,
    })
}

/// The base model and the bodies and link the metrics read.
struct Base {
    /// The model file (the variables re-read it with their bounds set).
    source: ModelSource,
    /// The model, the spec's overrides applied.
    model: Model,
    /// The seat body.
    seat: String,
    /// The seat suspension link.
    seat_link: String,
    /// The head body, when there is one.
    head: Option<String>,
}

/// The base model (`model`, `set`), its seat, seat link and head.
fn base_model(file: &SpecFile, at: &At, dir: Option<&Path>, swaps: &Swaps) -> Result<Base> {
    let source = crate::model_source(&file.model, dir).map_err(|e| at.err(&format!("\"{}\"", file.model), format!("model = \"{}\": {e}", file.model)))?;
    let model = parse_model_with(&source, &file.set, swaps).map_err(|e| at.err("set", format!("base model: {e}")))?;
    let seat = model
        .seat_body()
        .map(str::to_string)
        .ok_or_else(|| at.err("model", "the base model names no seat (model.seat): there is no occupant exposure to optimise".into()))?;
    let seat_link = seat_link(file, &model, &seat, at)?;
    let head = head(file, &model, at)?;
    Ok(Base { source, model, seat, seat_link, head })
}

/// The seat suspension link: `seat_link`, or the one link the seat body hangs on.
fn seat_link(file: &SpecFile, base: &Model, seat: &str, at: &At) -> Result<String> {
    match &file.seat_link {
        Some(l) => {
            if !base.links.iter().any(|x| x.name() == *l) {
                return Err(at.err(
                    "seat_link",
                    format!("seat_link = \"{l}\" is not a link of the model; its links are: {}", base.links.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")),
                ));
            }
            Ok(l.clone())
        }
        None => {
            // The seat suspension: the link the seat body hangs on (the seat is its upper end).
            let under: Vec<String> = base.links.iter().filter(|l| l.upper == seat).map(|l| l.name()).collect();
            match under.as_slice() {
                [one] => Ok(one.clone()),
                _ => Err(at.err("", format!("cannot tell the seat suspension link: {} links hang the seat '{seat}'; name one with seat_link = \"…\"", under.len()))),
            }
        }
    }
}

/// The head body: `head`, or the body named `head` when there is one.
fn head(file: &SpecFile, base: &Model, at: &At) -> Result<Option<String>> {
    match &file.head {
        Some(h) if base.body_index(h).is_some() => Ok(Some(h.clone())),
        Some(h) => Err(at.err(
            "head",
            format!("head = \"{h}\" is not a body of the model; its bodies are: {}", base.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ")),
        )),
        None => Ok(base.body_index("head").map(|_| "head".to_string())),
    }
}

/// Hours of such driving a day (default 8).
fn hours(file: &SpecFile, at: &At) -> Result<f64> {
    let hours = file.hours.unwrap_or(8.0);
    if !(hours.is_finite() && hours > 0.0 && hours <= 24.0) {
        return Err(at.err("hours", format!("hours must be more than 0 and at most 24, got {hours} h")));
    }
    Ok(hours)
}

/// The scenarios' names, in order (`scenario1`, … where none is given).
fn scenario_names(file: &SpecFile) -> Vec<String> {
    file.scenarios.iter().enumerate().map(|(i, s)| s.name.clone().unwrap_or_else(|| format!("scenario{}", i + 1))).collect()
}

/// The scenario an objective or constraint (`what`) refers to, by its index in `names`.
fn scenario_ref(r: &Option<String>, what: &str, names: &[String], at: &At) -> Result<Option<usize>> {
    match r {
        None => Ok(None),
        Some(n) => names
            .iter()
            .position(|x| x == n)
            .map(Some)
            .ok_or_else(|| at.err(&format!("\"{n}\""), format!("{what}: scenario = \"{n}\" is not a scenario; scenarios: {}", names.join(", ")))),
    }
}

/// The objectives (at least one): a metric, a scenario and an optional positive weight each.
fn objectives(file: &SpecFile, names: &[String], at: &At) -> Result<Vec<Objective>> {
    if file.objectives.is_empty() {
        return Err(
            at.err("", format!("no objective: add an [[objective]] with metric = one of {}", Metric::ALL.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")))
        );
    }
    let mut objectives = Vec::new();
    for (i, o) in file.objectives.iter().enumerate() {
        let what = format!("objective {}", i + 1);
        let metric = Metric::parse(&o.metric).map_err(|e| at.err(&format!("\"{}\"", o.metric), format!("{what}: {e}")))?;
        if let Some(w) = o.weight {
            if !(w.is_finite() && w > 0.0) {
                return Err(at.err("weight", format!("{what}: weight must be positive and finite, got {w}")));
            }
        }
        objectives.push(Objective { metric, scenario: scenario_ref(&o.scenario, &what, names, at)?, weight: o.weight });
    }
    Ok(objectives)
}

/// The constraints: a metric, a scenario and one positive bound each.
fn constraints(file: &SpecFile, names: &[String], at: &At) -> Result<Vec<Constraint>> {
    let mut constraints = Vec::new();
    for (i, c) in file.constraints.iter().enumerate() {
        let what = format!("constraint {}", i + 1);
        let metric = Metric::parse(&c.metric).map_err(|e| at.err(&format!("\"{}\"", c.metric), format!("{what}: {e}")))?;
        let (field, bound) = match (c.max, c.min) {
            (Some(x), None) => ("max", Bound::AtMost(x)),
            (None, Some(x)) => ("min", Bound::AtLeast(x)),
            (Some(_), Some(_)) => return Err(at.err("min", format!("{what}: give max or min, not both (write two [[constraint]]s for a range)"))),
            (None, None) => {
                return Err(at.err(
                    &format!("\"{}\"", c.metric),
                    format!("{what}: give max = … (an upper limit) or min = … (a lower limit), in {}", if metric.unit() == "1" { "1 (a ratio)" } else { metric.unit() }),
                ))
            }
        };
        let limit = bound.limit();
        if !(limit.is_finite() && limit > 0.0) {
            return Err(at.err(field, format!("{what}: {field} must be positive and finite, got {}", metric.with_unit(limit))));
        }
        constraints.push(Constraint { metric, scenario: scenario_ref(&c.scenario, &what, names, at)?, bound });
    }
    Ok(constraints)
}

/// `head_rms` among the `metrics` needs a head body.
fn check_head(metrics: &[Metric], base: &Base, at: &At) -> Result<()> {
    if metrics.contains(&Metric::HeadRms) && base.head.is_none() {
        return Err(at.err(
            "head_rms",
            format!(
                "head_rms: the model has no body named 'head'; name the head with head = \"…\" (bodies: {})",
                base.model.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    Ok(())
}

/// The seat-test input class of `seat_factor` (`seat_class`), when given.
fn seat_class(file: &SpecFile, at: &At) -> Result<Option<InputClass>> {
    match &file.seat_class {
        None => Ok(None),
        Some(c) => Ok(Some(c.parse::<InputClass>().map_err(|e| at.err("seat_class", format!("seat_class = \"{c}\": {e}")))?)),
    }
}

/// The seat test's metrics among the `metrics` need the class (`seat_factor`) and a seat part
/// of the base model to test.
fn check_seat_test(metrics: &[Metric], base: &Base, seat_class: Option<InputClass>, at: &At) -> Result<()> {
    for &m in metrics {
        if m == Metric::SeatFactor && seat_class.is_none() {
            return Err(at.err(
                "\"seat_factor\"",
                format!("seat_factor needs the seat-test input class: add seat_class = \"…\" at the top of the spec (one of {})", InputClass::names()),
            ));
        }
        if m.is_seat_test() {
            crate::seat_test::rig::seat_part(&base.model).map_err(|e| at.err(&format!("\"{}\"", m.name()), format!("{}: {e}", m.name())))?;
        }
    }
    Ok(())
}

/// The scenarios (at least one), named `names`.
fn scenarios(file: &SpecFile, names: &[String], at: &At) -> Result<Vec<Scenario>> {
    if file.scenarios.is_empty() {
        return Err(at.err("", "no scenario: add a [[scenario]] with road = \"sine\" (the paper's default) or e.g. \"iso8608:C\"".into()));
    }
    file.scenarios.iter().enumerate().map(|(i, s)| scenario(s, i, names, at)).collect()
}

/// Scenario `i` of the file, `s`: a name used once, a road, positive finite numbers, a
/// frequency grid of 20–2000 points per decade and a known method.
fn scenario(s: &ScenarioFile, i: usize, names: &[String], at: &At) -> Result<Scenario> {
    let name = names[i].clone();
    let what = format!("scenario '{name}'");
    if names[..i].contains(&name) {
        return Err(at.err(&format!("\"{name}\""), format!("{what}: the name is used twice")));
    }
    let road_text = s.road.clone().unwrap_or_else(|| "sine".into());
    let road = RoadSpec::parse(&road_text, &RoadDefaults::default()).map_err(|e| at.err(&road_text, format!("{what}: {e}")))?;
    let speed_mps = s.speed.unwrap_or(SineSpec::PAPER_DEFAULT.speed_mps);
    let weight = s.weight.unwrap_or(1.0);
    let duration_s = s.duration.unwrap_or(120.0);
    let rate_hz = s.rate.unwrap_or(1000.0);
    for (field, v, unit) in [("speed", speed_mps, "m/s"), ("weight", weight, ""), ("duration", duration_s, "s"), ("rate", rate_hz, "Hz")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(at.err(field, format!("{what}: {field} must be positive and finite, got {v} {unit}")));
        }
    }
    let points_per_decade = s.points_per_decade.unwrap_or(DEFAULT_POINTS_PER_DECADE);
    if !(20..=2000).contains(&points_per_decade) {
        return Err(at.err("points_per_decade", format!("{what}: points_per_decade must be between 20 and 2000, got {points_per_decade}")));
    }
    let method = match s.method.as_deref() {
        None | Some("auto") => MethodRequest::Auto,
        Some("time") => MethodRequest::Time,
        Some(other) => return Err(at.err(other, format!("{what}: method = \"{other}\" is unknown; use \"auto\" (frequency domain where the road allows) or \"time\""))),
    };
    Ok(Scenario { name, road, speed_mps, weight, duration_s, rate_hz, points_per_decade, method, road_at: at.place(&road_text) })
}

/// The design variables (at least one): each path must exist, bounds must be ordered and
/// finite, and the model must be valid at both corners of the box (every field's validity is
/// an interval, so the whole box is then valid). Valid, not assembled: a candidate whose
/// links leave a freedom unrestrained (attachment points that meet) is penalised by the
/// search, so the box may hold some.
fn variables(file: &SpecFile, base: &Base, at: &At, swaps: &Swaps) -> Result<Vec<Variable>> {
    if file.variables.is_empty() {
        return Err(at.err("", "no design variable: add a [[variable]] with path (e.g. \"seat-body.k\"), min and max".into()));
    }
    let mut variables = Vec::new();
    for v in &file.variables {
        variables.push(variable(v, &variables, file, base, at, swaps)?);
    }
    for corner in ["min", "max"] {
        let sets: Vec<String> = file.set.iter().cloned().chain(variables.iter().map(|v| format!("{}={}", v.path, if corner == "min" { v.min } else { v.max }))).collect();
        parse_model_unassembled(&base.source, &sets, swaps)
            .map_err(|e| at.err("", format!("the design variables at their {corner} bounds make an invalid model: {e}")))?;
    }
    Ok(variables)
}

/// One design variable `v`, given after `earlier`.
fn variable(v: &VariableFile, earlier: &[Variable], file: &SpecFile, base: &Base, at: &At, swaps: &Swaps) -> Result<Variable> {
    let what = format!("variable '{}'", v.path);
    let here = format!("\"{}\"", v.path);
    if !(v.min.is_finite() && v.max.is_finite()) {
        return Err(at.err(&here, format!("{what}: bounds must be finite, got min = {} and max = {}", v.min, v.max)));
    }
    if v.min >= v.max {
        return Err(at.err(&here, format!("{what}: min = {} must be below max = {} (bounds reversed or equal)", v.min, v.max)));
    }
    if v.log && v.min <= 0.0 {
        return Err(at.err(&here, format!("{what}: a log-scale variable needs min > 0, got {}", v.min)));
    }
    if earlier.iter().any(|x| x.path == v.path) {
        return Err(at.err(&here, format!("{what}: given twice")));
    }
    let probe: Vec<String> = file.set.iter().cloned().chain([format!("{}={}", v.path, v.min)]).collect();
    parse_model_unassembled(&base.source, &probe, swaps).map_err(|e| at.err(&here, format!("{what}: {e}")))?;
    if crate::model::number::Target::resolve(&base.model, &v.path).is_none() {
        return Err(at.err(
            &here,
            format!("{what}: not a number of the model that can be optimised (a body's mass or inertia, a link's k, c or attachment, a contact's x or delay)"),
        ));
    }
    Ok(Variable { path: v.path.clone(), min: v.min, max: v.max, log: v.log })
}

/// The algorithm (`kind`, fitting the number of objectives) and its settings.
fn algorithm(a: &AlgorithmFile, objectives: &[Objective], at: &At) -> Result<(Algorithm, Settings)> {
    let algorithm = match a.kind.trim() {
        "ga" => Algorithm::Ga,
        "nsga2" | "nsga-ii" => Algorithm::Nsga2,
        other => return Err(at.err(&format!("\"{other}\""), format!("algorithm kind = \"{other}\" is unknown; use \"ga\" (one objective) or \"nsga2\" (several)"))),
    };
    if algorithm == Algorithm::Ga && objectives.len() > 1 {
        if let Some(o) = objectives.iter().find(|o| o.weight.is_none()) {
            return Err(at.err(
                "kind",
                format!(
                    "ga minimises one number, but {} objectives are given and '{}' has no weight: give every objective a weight (a weighted sum of objectives each divided by its baseline value) or use kind = \"nsga2\"",
                    objectives.len(),
                    o.metric.name()
                ),
            ));
        }
    }
    if algorithm == Algorithm::Nsga2 && objectives.len() < 2 {
        return Err(at.err("kind", "nsga2 trades several objectives against each other, but one is given: add another [[objective]] or use kind = \"ga\"".into()));
    }
    let settings = Settings {
        population: a.population.unwrap_or(40),
        generations: a.generations.unwrap_or(40),
        seed: a.seed.unwrap_or(1),
        threads: a.threads.unwrap_or(0),
        variation: Variation::default(),
    };
    if settings.population < MIN_POPULATION {
        return Err(at.err("population", format!("population = {} is too small to mean anything: use at least {MIN_POPULATION}", settings.population)));
    }
    if settings.generations < MIN_GENERATIONS {
        return Err(at.err("generations", format!("generations = {} is too few to mean anything: use at least {MIN_GENERATIONS}", settings.generations)));
    }
    if settings.population > 100_000 || settings.generations > 100_000 {
        return Err(at.err("population", "population and generations are limited to 100000 each".into()));
    }
    Ok((algorithm, settings))
}

impl Spec {
    /// Scenario names, in order.
    pub fn scenario_names(&self) -> Vec<String> {
        self.scenarios.iter().map(|s| s.name.clone()).collect()
    }

    /// Whether an objective or constraint on scenario `s` (or on every scenario) uses a metric
    /// that needs a time series ([`Metric::needs_series`]).
    pub fn needs_series(&self, s: usize) -> bool {
        self.objectives
            .iter()
            .map(|o| (o.metric, o.scenario))
            .chain(self.constraints.iter().map(|c| (c.metric, c.scenario)))
            .any(|(m, at)| m.needs_series() && at.is_none_or(|x| x == s))
    }

    /// The `--set` strings that make the model with design `values` from the spec's base.
    pub fn sets_for(&self, values: &[f64]) -> Vec<String> {
        self.sets.iter().cloned().chain(self.variables.iter().zip(values).map(|(v, x)| format!("{}={x}", v.path))).collect()
    }
}
