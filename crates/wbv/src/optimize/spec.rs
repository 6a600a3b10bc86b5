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
use crate::model::{parse_model_with, Model, Swaps};
use crate::road::{RoadDefaults, RoadSpec, SineSpec, Term};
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

/// How a scenario is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// A sine road on a linear model: the exact steady response from the frequency response.
    Steady(SineSpec),
    /// An ISO 8608 road: the random response by the frequency integral of the PSDs.
    Random {
        /// The road PSD.
        psd: crate::road::iso8608::Iso8608,
        /// Whether the two tracks are independent (else identical).
        independent: bool,
        /// Points per decade of the frequency grid.
        points_per_decade: usize,
    },
    /// Anything else (obstacles, measured profiles, sums, or metrics that need a time
    /// series on a random road): time simulation from rest.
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
    /// How it is evaluated inside the optimiser.
    pub method: Method,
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

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle).map(|o| text[..o].matches('\n').count() + 1)
}

/// Parses and validates spec text from `source` (a file name, for messages); relative model
/// files are looked up in `dir` first.
pub fn parse_spec(source: &str, text: &str, dir: Option<&Path>) -> Result<Spec> {
    parse_spec_with(source, text, dir, &Swaps::default())
}

/// [`parse_spec`] with parts of the base model swapped (`swaps`), before its `set` overrides
/// and the design variables apply.
pub fn parse_spec_with(source: &str, text: &str, dir: Option<&Path>, swaps: &Swaps) -> Result<Spec> {
    let file: SpecFile = toml::from_str(text).map_err(|e| {
        let at = e.span().map(|s| format!(", line {}", text[..s.start.min(text.len())].matches('\n').count() + 1)).unwrap_or_default();
        WbvError::Parse { source_name: format!("{source}{at}"), message: e.message().trim().to_string() }
    })?;
    // Errors name the file and, when the offending text can be found, its line.
    let err = |needle: &str, message: String| {
        let at = if needle.is_empty() { None } else { line_of(text, needle) };
        WbvError::Invalid { source_name: at.map(|l| format!("{source}, line {l}")).unwrap_or_else(|| source.to_string()), message }
    };

    // Base model.
    let base_text = crate::model_source(&file.model, dir).map_err(|e| err(&format!("\"{}\"", file.model), format!("model = \"{}\": {e}", file.model)))?;
    let base = parse_model_with(&base_text, &file.set, swaps).map_err(|e| err("set", format!("base model: {e}")))?;
    let seat = base
        .seat_body()
        .map(str::to_string)
        .ok_or_else(|| err("model", "the base model names no seat (model.seat): there is no occupant exposure to optimise".into()))?;
    let seat_link = match &file.seat_link {
        Some(l) => {
            if !base.links.iter().any(|x| x.name() == *l) {
                return Err(err(
                    "seat_link",
                    format!("seat_link = \"{l}\" is not a link of the model; its links are: {}", base.links.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")),
                ));
            }
            l.clone()
        }
        None => {
            // The seat suspension: the link the seat body hangs on (the seat is its upper end).
            let under: Vec<String> = base.links.iter().filter(|l| l.upper == seat).map(|l| l.name()).collect();
            match under.as_slice() {
                [one] => one.clone(),
                _ => return Err(err("", format!("cannot tell the seat suspension link: {} links hang the seat '{seat}'; name one with seat_link = \"…\"", under.len()))),
            }
        }
    };
    let head = match &file.head {
        Some(h) if base.body_index(h).is_some() => Some(h.clone()),
        Some(h) => {
            return Err(err(
                "head",
                format!("head = \"{h}\" is not a body of the model; its bodies are: {}", base.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ")),
            ))
        }
        None => base.body_index("head").map(|_| "head".to_string()),
    };
    let hours = file.hours.unwrap_or(8.0);
    if !(hours.is_finite() && hours > 0.0 && hours <= 24.0) {
        return Err(err("hours", format!("hours must be more than 0 and at most 24, got {hours} h")));
    }

    // Objectives and constraints first: their metrics decide how scenarios are evaluated.
    if file.objectives.is_empty() {
        return Err(err("", format!("no objective: add an [[objective]] with metric = one of {}", Metric::ALL.iter().map(|m| m.name()).collect::<Vec<_>>().join(", "))));
    }
    let names: Vec<String> = file.scenarios.iter().enumerate().map(|(i, s)| s.name.clone().unwrap_or_else(|| format!("scenario{}", i + 1))).collect();
    let scenario_ref = |r: &Option<String>, what: &str| -> Result<Option<usize>> {
        match r {
            None => Ok(None),
            Some(n) => names
                .iter()
                .position(|x| x == n)
                .map(Some)
                .ok_or_else(|| err(&format!("\"{n}\""), format!("{what}: scenario = \"{n}\" is not a scenario; scenarios: {}", names.join(", ")))),
        }
    };
    let mut objectives = Vec::new();
    for (i, o) in file.objectives.iter().enumerate() {
        let what = format!("objective {}", i + 1);
        let metric = Metric::parse(&o.metric).map_err(|e| err(&format!("\"{}\"", o.metric), format!("{what}: {e}")))?;
        if let Some(w) = o.weight {
            if !(w.is_finite() && w > 0.0) {
                return Err(err("weight", format!("{what}: weight must be positive and finite, got {w}")));
            }
        }
        objectives.push(Objective { metric, scenario: scenario_ref(&o.scenario, &what)?, weight: o.weight });
    }
    let mut constraints = Vec::new();
    for (i, c) in file.constraints.iter().enumerate() {
        let what = format!("constraint {}", i + 1);
        let metric = Metric::parse(&c.metric).map_err(|e| err(&format!("\"{}\"", c.metric), format!("{what}: {e}")))?;
        let (field, bound) = match (c.max, c.min) {
            (Some(x), None) => ("max", Bound::AtMost(x)),
            (None, Some(x)) => ("min", Bound::AtLeast(x)),
            (Some(_), Some(_)) => return Err(err("min", format!("{what}: give max or min, not both (write two [[constraint]]s for a range)"))),
            (None, None) => {
                return Err(err(&format!("\"{}\"", c.metric), format!("{what}: give max = … (an upper limit) or min = … (a lower limit), in {}", metric.unit())))
            }
        };
        let limit = bound.limit();
        if !(limit.is_finite() && limit > 0.0) {
            return Err(err(field, format!("{what}: {field} must be positive and finite, got {limit} {}", metric.unit())));
        }
        constraints.push(Constraint { metric, scenario: scenario_ref(&c.scenario, &what)?, bound });
    }
    let needs_series = |s: usize| {
        objectives
            .iter()
            .map(|o| (o.metric, o.scenario))
            .chain(constraints.iter().map(|c| (c.metric, c.scenario)))
            .any(|(m, at)| m.needs_series() && at.is_none_or(|x| x == s))
    };
    for m in objectives.iter().map(|o| o.metric).chain(constraints.iter().map(|c| c.metric)) {
        if m == Metric::HeadRms && head.is_none() {
            return Err(err(
                "head_rms",
                format!(
                    "head_rms: the model has no body named 'head'; name the head with head = \"…\" (bodies: {})",
                    base.bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
    }

    // The seat test's metrics: the class, and a seat part to test.
    let seat_class = match &file.seat_class {
        None => None,
        Some(c) => Some(c.parse::<InputClass>().map_err(|e| err("seat_class", format!("seat_class = \"{c}\": {e}")))?),
    };
    for m in objectives.iter().map(|o| o.metric).chain(constraints.iter().map(|c| c.metric)) {
        if m == Metric::SeatFactor && seat_class.is_none() {
            return Err(err(
                "\"seat_factor\"",
                format!("seat_factor needs the seat-test input class: add seat_class = \"…\" at the top of the spec (one of {})", InputClass::names()),
            ));
        }
        if m.is_seat_test() {
            crate::seat_test::rig::seat_part(&base).map_err(|e| err(&format!("\"{}\"", m.name()), format!("{}: {e}", m.name())))?;
        }
    }

    // Scenarios.
    if file.scenarios.is_empty() {
        return Err(err("", "no scenario: add a [[scenario]] with road = \"sine\" (the paper's default) or e.g. \"iso8608:C\"".into()));
    }
    let mut scenarios = Vec::new();
    for (i, s) in file.scenarios.iter().enumerate() {
        let name = names[i].clone();
        let what = format!("scenario '{name}'");
        if names[..i].contains(&name) {
            return Err(err(&format!("\"{name}\""), format!("{what}: the name is used twice")));
        }
        let road_text = s.road.clone().unwrap_or_else(|| "sine".into());
        let road = RoadSpec::parse(&road_text, &RoadDefaults::default()).map_err(|e| err(&road_text, format!("{what}: {e}")))?;
        let speed_mps = s.speed.unwrap_or(SineSpec::PAPER_DEFAULT.speed_mps);
        let weight = s.weight.unwrap_or(1.0);
        let duration_s = s.duration.unwrap_or(120.0);
        let rate_hz = s.rate.unwrap_or(1000.0);
        for (field, v, unit) in [("speed", speed_mps, "m/s"), ("weight", weight, ""), ("duration", duration_s, "s"), ("rate", rate_hz, "Hz")] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(field, format!("{what}: {field} must be positive and finite, got {v} {unit}")));
            }
        }
        let ppd = s.points_per_decade.unwrap_or(DEFAULT_POINTS_PER_DECADE);
        if !(20..=2000).contains(&ppd) {
            return Err(err("points_per_decade", format!("{what}: points_per_decade must be between 20 and 2000, got {ppd}")));
        }
        let forced_time = match s.method.as_deref() {
            None | Some("auto") => false,
            Some("time") => true,
            Some(other) => return Err(err(other, format!("{what}: method = \"{other}\" is unknown; use \"auto\" (frequency domain where the road allows) or \"time\""))),
        };
        let method = match road.terms.as_slice() {
            _ if forced_time => Method::Time,
            [Term::Sine(p)] => Method::Steady(p.at_speed(speed_mps)),
            [Term::Iso8608 { psd, tracks, .. }] if !needs_series(i) => match tracks {
                crate::road::TrackRelation::Identical => Method::Random { psd: *psd, independent: false, points_per_decade: ppd },
                crate::road::TrackRelation::Independent => Method::Random { psd: *psd, independent: true, points_per_decade: ppd },
                _ => Method::Time,
            },
            _ => Method::Time,
        };
        if method == Method::Time {
            // Refuse now what would fail inside the optimiser.
            road.road(&base, speed_mps, duration_s).map_err(|e| err(&road_text, format!("{what}: {e}")))?;
            let sys = crate::LinearSystem::assemble(&base)?;
            crate::sim::check_options(&sys, &crate::sim::SimOptions { duration_s, rate_hz }).map_err(|e| err("", format!("{what}: {e}")))?;
        }
        scenarios.push(Scenario { name, road, speed_mps, weight, duration_s, rate_hz, method });
    }

    // Design variables: each path must exist, bounds must be ordered and finite, and the
    // model must be valid at both corners of the box (every field's validity is an interval,
    // so the whole box is then valid).
    if file.variables.is_empty() {
        return Err(err("", "no design variable: add a [[variable]] with path (e.g. \"seat-body.k\"), min and max".into()));
    }
    let mut variables = Vec::new();
    for v in &file.variables {
        let what = format!("variable '{}'", v.path);
        let here = format!("\"{}\"", v.path);
        if !(v.min.is_finite() && v.max.is_finite()) {
            return Err(err(&here, format!("{what}: bounds must be finite, got min = {} and max = {}", v.min, v.max)));
        }
        if v.min >= v.max {
            return Err(err(&here, format!("{what}: min = {} must be below max = {} (bounds reversed or equal)", v.min, v.max)));
        }
        if v.log && v.min <= 0.0 {
            return Err(err(&here, format!("{what}: a log-scale variable needs min > 0, got {}", v.min)));
        }
        if variables.iter().any(|x: &Variable| x.path == v.path) {
            return Err(err(&here, format!("{what}: given twice")));
        }
        let probe: Vec<String> = file.set.iter().cloned().chain([format!("{}={}", v.path, v.min)]).collect();
        parse_model_with(&base_text, &probe, swaps).map_err(|e| err(&here, format!("{what}: {e}")))?;
        if crate::model::number::Target::resolve(&base, &v.path).is_none() {
            return Err(err(
                &here,
                format!("{what}: not a number of the model that can be optimised (a body's mass or inertia, a link's k, c or attachment, a contact's x or delay)"),
            ));
        }
        variables.push(Variable { path: v.path.clone(), min: v.min, max: v.max, log: v.log });
    }
    for corner in ["min", "max"] {
        let sets: Vec<String> = file.set.iter().cloned().chain(variables.iter().map(|v| format!("{}={}", v.path, if corner == "min" { v.min } else { v.max }))).collect();
        parse_model_with(&base_text, &sets, swaps).map_err(|e| err("", format!("the design variables at their {corner} bounds make an invalid model: {e}")))?;
    }

    // Algorithm.
    let a = &file.algorithm;
    let algorithm = match a.kind.trim() {
        "ga" => Algorithm::Ga,
        "nsga2" | "nsga-ii" => Algorithm::Nsga2,
        other => return Err(err(&format!("\"{other}\""), format!("algorithm kind = \"{other}\" is unknown; use \"ga\" (one objective) or \"nsga2\" (several)"))),
    };
    if algorithm == Algorithm::Ga && objectives.len() > 1 {
        if let Some(o) = objectives.iter().find(|o| o.weight.is_none()) {
            return Err(err(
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
        return Err(err("kind", "nsga2 trades several objectives against each other, but one is given: add another [[objective]] or use kind = \"ga\"".into()));
    }
    let settings = Settings {
        population: a.population.unwrap_or(40),
        generations: a.generations.unwrap_or(40),
        seed: a.seed.unwrap_or(1),
        threads: a.threads.unwrap_or(0),
        variation: Variation::default(),
    };
    if settings.population < MIN_POPULATION {
        return Err(err("population", format!("population = {} is too small to mean anything: use at least {MIN_POPULATION}", settings.population)));
    }
    if settings.generations < MIN_GENERATIONS {
        return Err(err("generations", format!("generations = {} is too few to mean anything: use at least {MIN_GENERATIONS}", settings.generations)));
    }
    if settings.population > 100_000 || settings.generations > 100_000 {
        return Err(err("population", "population and generations are limited to 100000 each".into()));
    }
    Ok(Spec {
        source: source.to_string(),
        model_name: file.model,
        sets: file.set,
        base,
        hours,
        seat,
        seat_link,
        head,
        seat_class,
        scenarios,
        variables,
        objectives,
        constraints,
        algorithm,
        settings,
    })
}

impl Spec {
    /// Scenario names, in order.
    pub fn scenario_names(&self) -> Vec<String> {
        self.scenarios.iter().map(|s| s.name.clone()).collect()
    }

    /// The `--set` strings that make the model with design `values` from the spec's base.
    pub fn sets_for(&self, values: &[f64]) -> Vec<String> {
        self.sets.iter().cloned().chain(self.variables.iter().zip(values).map(|(v, x)| format!("{}={x}", v.path))).collect()
    }
}
