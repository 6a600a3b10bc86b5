//! Design optimisation: choose seat and suspension parameters that minimise the occupant's
//! exposure (or any of the [`objective::Metric`]s) over road scenarios, within bounds and
//! constraints, by a real-coded GA ([`ga`]) or NSGA-II ([`nsga2`]).
//!
//! Flow: a [`spec::Spec`] (TOML parsed, then validated) → an [`evaluate::Evaluator`] (each
//! scenario's [`Method`] planned, by the frequency domain where the road allows; then design
//! values → candidate model → metrics per scenario) → objectives and constraint violation →
//! the algorithm over genes in [0, 1] (each variable scaled to its bounds, linearly or in log
//! scale) → an [`Outcome`].
//!
//! Reproducibility: every random number is drawn on the calling thread from a ChaCha8
//! generator seeded by the spec; only evaluations run in parallel (rayon), into index-ordered
//! vectors. The same seed gives the same result whatever the number of threads.
//!
//! The base design is put into the initial population (clamped into the bounds), so the
//! optimum is never worse than the baseline when the baseline lies within the bounds.

mod error;
pub mod evaluate;
pub mod ga;
pub mod nsga2;
pub mod objective;
pub mod operators;
pub mod search;
pub mod spec;

pub use error::OptimizeError;
pub use evaluate::{Evaluator, Method};
pub use objective::{Bound, Constraint, Metric, Objective, ScenarioMetrics, METRIC_COUNT};
pub use search::{Fitness, GenerationInfo, Individual, Settings};
pub use spec::{load_spec, load_spec_with, parse_spec, parse_spec_with, Algorithm, MethodRequest, Scenario, Spec, Variable};

use crate::error::Result;
use crate::model::{parse_model, Model, ModelSource};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A design and everything measured of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Design variable values, SI units, in spec order.
    pub values: Vec<f64>,
    /// Every metric in every scenario.
    pub metrics: Vec<ScenarioMetrics>,
    /// Per scenario, whether the design left its linear range there (a unilateral tyre lifting
    /// off, a link beyond its end-stops) and was evaluated by the nonlinear simulation.
    pub nonlinear: Vec<bool>,
    /// Each objective's value, in its metric's unit.
    pub objectives: Vec<f64>,
    /// Each constraint's value, in its metric's unit.
    pub constraints: Vec<f64>,
    /// Total relative constraint violation (0: feasible).
    pub violation: f64,
}

impl Evaluation {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation <= 0.0
    }

    /// Whether any scenario was evaluated by the nonlinear simulation.
    pub fn any_nonlinear(&self) -> bool {
        self.nonlinear.iter().any(|&x| x)
    }
}

/// One generation of the convergence history.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryRow {
    /// Generation number (0: the initial population).
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// GA: the best value of the minimised number (the objective, or the weighted sum of
    /// objectives over their baselines); NSGA-II: the best first objective.
    pub best: f64,
    /// Whether that best individual is feasible.
    pub best_feasible: bool,
    /// Each objective's best value among feasible individuals (+∞ when none).
    pub best_objectives: Vec<f64>,
    /// Fraction of the population meeting every constraint, 0–1.
    pub feasible_fraction: f64,
    /// Size of the first non-dominated front (1 for the GA).
    pub front_size: usize,
}

/// The result of an optimisation.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The algorithm that ran.
    pub algorithm: Algorithm,
    /// The base design.
    pub baseline: Evaluation,
    /// The chosen design: the GA's best; for NSGA-II the feasible front member closest to the
    /// ideal point (each objective scaled by its range on the front).
    pub optimum: Evaluation,
    /// The optimised model, validated, ready for `wbv simulate`.
    pub optimum_model: Model,
    /// NSGA-II: the final non-dominated front, by the first objective. GA: empty.
    pub front: Vec<Evaluation>,
    /// Convergence history.
    pub history: Vec<HistoryRow>,
    /// Whether any evaluated design met every constraint.
    pub feasible: bool,
    /// Whether the run was interrupted (the best so far is reported).
    pub interrupted: bool,
    /// Number of model evaluations.
    pub evaluations: usize,
    /// Of the search's evaluations, those of candidates that left their linear range in some
    /// scenario and were simulated with their end-stops and tyre lift-off.
    pub nonlinear_evaluations: usize,
    /// Wall time of the search, s.
    pub elapsed_s: f64,
}

/// Evaluates design `values` (SI units) of `spec`.
pub fn evaluate(spec: &Spec, ev: &Evaluator, values: &[f64]) -> Result<Evaluation> {
    let (metrics, nonlinear): (Vec<ScenarioMetrics>, Vec<bool>) = ev.evaluate_model(&ev.model_at(values))?.into_iter().map(|e| (e.metrics, e.nonlinear)).unzip();
    let weights: Vec<f64> = spec.scenarios.iter().map(|s| s.weight).collect();
    let objectives = spec.objectives.iter().map(|o| o.value(&metrics, &weights)).collect();
    let constraints: Vec<f64> = spec.constraints.iter().map(|c| c.value(&metrics)).collect();
    let violation = spec.constraints.iter().zip(&constraints).map(|(c, &v)| c.violation(v)).sum();
    Ok(Evaluation { values: values.to_vec(), metrics, nonlinear, objectives, constraints, violation })
}

/// The number a GA minimises: the objective itself, or Σ wᵢ·fᵢ/fᵢ(baseline) for several
/// (dividing by the baseline makes metrics of different units commensurable: the baseline
/// scores Σ wᵢ).
fn scalar(spec: &Spec, objectives: &[f64], baseline: &[f64]) -> f64 {
    if objectives.len() == 1 {
        return objectives[0];
    }
    spec.objectives.iter().zip(objectives.iter().zip(baseline)).map(|(o, (&f, &b))| o.weight.unwrap_or(1.0) * f / if b.is_finite() && b > 0.0 { b } else { 1.0 }).sum()
}

/// Runs the optimisation of `spec`. `on_generation` sees each generation (for progress);
/// setting `stop` (Ctrl-C) ends the search after the current generation and the best so far
/// is returned with `interrupted` set.
pub fn optimize(spec: &Spec, stop: &AtomicBool, on_generation: &mut dyn FnMut(&GenerationInfo)) -> Result<Outcome> {
    let ev = Evaluator::new(spec)?;
    // The search computes only the metrics it uses; the reported designs get all of them.
    let full = Evaluator::full(spec)?;
    let base_values = ev.baseline_values();
    let baseline = evaluate(spec, &full, &base_values).map_err(|e| OptimizeError::Base(Box::new(e)))?;
    let dim = spec.variables.len();
    let nobj = spec.objectives.len();
    let to_values = |genes: &[f64]| -> Vec<f64> { spec.variables.iter().zip(genes).map(|(v, &g)| v.value(g)).collect() };
    let base_genes: Vec<f64> = spec.variables.iter().zip(&base_values).map(|(v, &x)| v.gene(x)).collect();
    let nonlinear_evaluations = AtomicUsize::new(0);
    let fitness = |genes: &[f64]| -> Fitness {
        match evaluate(spec, &ev, &to_values(genes)) {
            Ok(e) => {
                if e.any_nonlinear() {
                    nonlinear_evaluations.fetch_add(1, Ordering::Relaxed);
                }
                Fitness {
                    objectives: match spec.algorithm {
                        Algorithm::Ga => vec![scalar(spec, &e.objectives, &baseline.objectives)],
                        Algorithm::Nsga2 => e.objectives,
                    },
                    violation: e.violation,
                }
            }
            // A candidate the model cannot take (a singular matrix) is worse than any other.
            Err(_) => Fitness::failed(if spec.algorithm == Algorithm::Ga { 1 } else { nobj }),
        }
    };
    let mut history = Vec::new();
    let mut observe = |g: &GenerationInfo| {
        history.push(HistoryRow {
            generation: g.generation,
            evaluations: g.evaluations,
            best: g.best.fitness.objectives[0],
            best_feasible: g.best.fitness.feasible(),
            best_objectives: g.best_objectives.clone(),
            feasible_fraction: g.feasible_fraction,
            front_size: g.front_size,
        });
        on_generation(g);
    };
    let started = std::time::Instant::now();
    let seeds = [base_genes];
    let (best_genes, front_genes, interrupted, evaluations, any_feasible) = match spec.algorithm {
        Algorithm::Ga => {
            let r = ga::minimize(dim, &fitness, &spec.settings, &seeds, stop, &mut observe)?;
            let feasible = r.best.fitness.feasible();
            (r.best.genes, Vec::new(), r.interrupted, r.evaluations, feasible)
        }
        Algorithm::Nsga2 => {
            let r = nsga2::minimize(dim, nobj, &fitness, &spec.settings, &seeds, stop, &mut observe)?;
            let feasible = r.front.iter().any(|i| i.fitness.feasible());
            let chosen = compromise(&r.front);
            (r.front[chosen].genes.clone(), r.front.iter().map(|i| i.genes.clone()).collect::<Vec<_>>(), r.interrupted, r.evaluations, feasible)
        }
    };
    let elapsed_s = started.elapsed().as_secs_f64();
    // Six significant digits: what the model file will hold, far finer than the search.
    let rounded: Vec<f64> = to_values(&best_genes).iter().map(|&x| round_sig(x, 6)).collect();
    let optimum = evaluate(spec, &full, &rounded)?;
    let front = front_genes.iter().map(|g| evaluate(spec, &full, &to_values(g))).collect::<Result<Vec<_>>>()?;
    let optimum_model = optimised_model(spec, &ev, &optimum.values)?;
    let nonlinear_evaluations = nonlinear_evaluations.into_inner();
    Ok(Outcome {
        algorithm: spec.algorithm,
        baseline,
        optimum,
        optimum_model,
        front,
        history,
        feasible: any_feasible,
        interrupted,
        evaluations,
        nonlinear_evaluations,
        elapsed_s,
    })
}

/// Index of the front member closest (Euclidean) to the ideal point, each objective scaled to
/// [0, 1] by its range on the front: a balanced compromise, wbv's choice.
fn compromise(front: &[Individual]) -> usize {
    let m = front[0].fitness.objectives.len();
    let range: Vec<(f64, f64)> = (0..m)
        .map(|k| front.iter().map(|i| search::key(i.fitness.objectives[k])).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v))))
        .collect();
    let dist = |i: &Individual| -> f64 {
        (0..m)
            .map(|k| {
                let (lo, hi) = range[k];
                let t = if hi > lo { (search::key(i.fitness.objectives[k]) - lo) / (hi - lo) } else { 0.0 };
                t * t
            })
            .sum()
    };
    (0..front.len()).min_by(|&a, &b| dist(&front[a]).total_cmp(&dist(&front[b]))).unwrap_or(0)
}

/// The model with design `values`, re-read through the model parser so that it is validated
/// exactly as a model file is, with a note of where it came from.
pub fn optimised_model(spec: &Spec, ev: &Evaluator, values: &[f64]) -> Result<Model> {
    let mut m = ev.model_at(values);
    let base_name = m.model.name.clone();
    m.model.name = format!("{base_name}-optimised");
    m.model.notes.push(format!(
        "Optimised by wbv optimize ({}) from '{}': {}.",
        spec.source,
        spec.model_name,
        spec.variables.iter().zip(values).map(|(v, x)| format!("{} = {}", v.path, round_sig(*x, 6))).collect::<Vec<_>>().join(", ")
    ));
    parse_model(&ModelSource { name: format!("{base_name} optimised"), text: m.to_toml() }, &[])
}

/// `x` rounded to `digits` significant digits (the optimiser's precision is far coarser).
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32;
    let f = 10f64.powi(digits - 1 - e);
    (x * f).round() / f
}
