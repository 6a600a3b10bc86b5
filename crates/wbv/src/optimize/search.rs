//! What the two algorithms share: individuals, constrained comparison, settings, parallel
//! evaluation into an index-ordered Vec, the per-generation report, and the generation loop
//! itself ([`evolve`]); an algorithm is its [`Strategy`] of selection and survival.

use super::operators::{mutate, sbx, Variation};
use super::OptimizeError;
use crate::error::Result;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// What an evaluation returns: objective values to minimise (any unit) and the total
/// constraint violation (0 when feasible, dimensionless, larger is worse).
#[derive(Debug, Clone, PartialEq)]
pub struct Fitness {
    /// Objective values; NaN is treated as +∞.
    pub objectives: Vec<f64>,
    /// Sum of the relative constraint excesses; 0 means every constraint holds.
    pub violation: f64,
}

impl Fitness {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation <= 0.0
    }

    /// An evaluation that failed (e.g. a singular model): worse than any other.
    pub fn failed(objectives: usize) -> Fitness {
        Fitness { objectives: vec![f64::INFINITY; objectives], violation: f64::INFINITY }
    }
}

/// One member of a population: genes in [0, 1] and their fitness.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// Genes, each in [0, 1] (the design variables scaled to their bounds).
    pub genes: Vec<f64>,
    /// Its evaluation.
    pub fitness: Fitness,
}

/// NaN → +∞, so that a failed number never looks good.
pub(crate) fn key(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x
    }
}

/// Deb's constrained comparison for one objective: a feasible individual beats an infeasible
/// one, of two infeasible ones the smaller violation wins, of two feasible ones the smaller
/// objective. `Less` means `a` is better.
pub fn compare_single(a: &Fitness, b: &Fitness) -> std::cmp::Ordering {
    match (a.feasible(), b.feasible()) {
        (true, false) => std::cmp::Ordering::Less,
        (false, true) => std::cmp::Ordering::Greater,
        (false, false) => key(a.violation).total_cmp(&key(b.violation)),
        (true, true) => key(a.objectives[0]).total_cmp(&key(b.objectives[0])),
    }
}

/// Settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Individuals per generation (≥ [`MIN_POPULATION`]).
    pub population: usize,
    /// Generations after the initial one (≥ [`MIN_GENERATIONS`]).
    pub generations: usize,
    /// Seed of the ChaCha8 generator that draws every random number.
    pub seed: u64,
    /// Worker threads for evaluations; 0 means one per core.
    pub threads: usize,
    /// Crossover and mutation.
    pub variation: Variation,
}

/// Fewer individuals than this cannot hold a tournament worth the name.
pub const MIN_POPULATION: usize = 8;
/// With fewer generations there is no evolution, only a random sample.
pub const MIN_GENERATIONS: usize = 2;

impl Settings {
    /// Checks the sizes against the minima, in the user's words.
    pub fn check(&self) -> Result<()> {
        if self.population < MIN_POPULATION {
            return Err(OptimizeError::PopulationTooSmall { population: self.population, min: MIN_POPULATION }.into());
        }
        if self.generations < MIN_GENERATIONS {
            return Err(OptimizeError::TooFewGenerations { generations: self.generations, min: MIN_GENERATIONS }.into());
        }
        Ok(())
    }
}

/// Told to the caller after each generation.
#[derive(Debug, Clone)]
pub struct GenerationInfo {
    /// 0 for the initial population, then 1, 2, …
    pub generation: usize,
    /// Of how many after the initial one.
    pub generations: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// The best individual (GA), or for NSGA-II the one best in the first objective.
    pub best: Individual,
    /// For each objective, its smallest value among the feasible individuals of the population
    /// (+∞ when none is feasible).
    pub best_objectives: Vec<f64>,
    /// Fraction of the population that meets every constraint, 0–1.
    pub feasible_fraction: f64,
    /// NSGA-II: size of the first non-dominated front; GA: 1.
    pub front_size: usize,
}

/// Evaluates in parallel and stops between generations when asked.
pub struct Runner<'a> {
    pool: rayon::ThreadPool,
    eval: &'a (dyn Fn(&[f64]) -> Fitness + Sync),
    stop: &'a AtomicBool,
    /// Number of evaluations made.
    pub evaluations: usize,
}

impl<'a> Runner<'a> {
    /// A runner with its own pool of `threads` workers (0: one per core).
    pub fn new(threads: usize, eval: &'a (dyn Fn(&[f64]) -> Fitness + Sync), stop: &'a AtomicBool) -> Result<Runner<'a>> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| OptimizeError::Threads { threads, reason: e.to_string() })?;
        Ok(Runner { pool, eval, stop, evaluations: 0 })
    }

    /// Evaluates every genome; the result is in the genomes' order whatever the thread count.
    pub fn evaluate(&mut self, genomes: Vec<Vec<f64>>) -> Vec<Individual> {
        self.evaluations += genomes.len();
        let eval = self.eval;
        self.pool.install(|| genomes.into_par_iter().map(|genes| Individual { fitness: eval(&genes), genes }).collect())
    }

    /// Whether the user asked to stop (Ctrl-C).
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Per-objective minima among feasible individuals, and the feasible fraction.
pub(crate) fn population_stats(pop: &[Individual], objectives: usize) -> (Vec<f64>, f64) {
    let mut best = vec![f64::INFINITY; objectives];
    let mut feasible = 0;
    for ind in pop.iter().filter(|i| i.fitness.feasible()) {
        feasible += 1;
        for (b, &v) in best.iter_mut().zip(&ind.fitness.objectives) {
            *b = b.min(key(v));
        }
    }
    (best, feasible as f64 / pop.len().max(1) as f64)
}

/// The initial population: the given seeds (clamped to [0, 1]) first, the rest uniform.
pub(crate) fn initial<R: rand::Rng>(rng: &mut R, dim: usize, n: usize, seeds: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = seeds.iter().take(n).map(|s| s.iter().map(|g| g.clamp(0.0, 1.0)).collect()).collect();
    while out.len() < n {
        out.push((0..dim).map(|_| rng.random::<f64>()).collect());
    }
    out
}

/// What sets one evolutionary algorithm apart; the loop around it is [`evolve`].
pub(crate) trait Strategy {
    /// Puts a freshly evaluated initial population in the order survival leaves one in.
    fn order(&self, pop: Vec<Individual>) -> Vec<Individual>;
    /// The parent choice of one generation of `pop`: a tournament drawn from `rng`, returning
    /// the winner's index.
    fn chooser<'p>(&self, pop: &'p [Individual]) -> Box<dyn FnMut(&mut ChaCha8Rng) -> usize + 'p>;
    /// The `n` survivors of parents and children together.
    fn survive(&self, pop: Vec<Individual>, n: usize) -> Vec<Individual>;
    /// The report on a population after generation `g`.
    fn report(&self, pop: &[Individual], g: usize, generations: usize, evaluations: usize) -> GenerationInfo;
}

/// The outcome of [`evolve`].
pub(crate) struct Evolution {
    /// The last population, in the strategy's order.
    pub population: Vec<Individual>,
    /// One entry per generation, the initial population first.
    pub history: Vec<GenerationInfo>,
    /// Whether the run was stopped early.
    pub interrupted: bool,
    /// Evaluations made.
    pub evaluations: usize,
}

/// The generation loop both algorithms share: `seeds` plus random individuals, then per
/// generation N children by tournament, SBX and polynomial mutation, evaluated in parallel,
/// and (μ+λ) survival. Every random number of a generation is drawn before any evaluation, in
/// one ChaCha8 stream, so the result does not depend on the thread count.
pub(crate) fn evolve(
    dim: usize,
    eval: &(dyn Fn(&[f64]) -> Fitness + Sync),
    settings: &Settings,
    seeds: &[Vec<f64>],
    stop: &AtomicBool,
    on_generation: &mut dyn FnMut(&GenerationInfo),
    strategy: &dyn Strategy,
) -> Result<Evolution> {
    settings.check()?;
    let n = settings.population;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut runner = Runner::new(settings.threads, eval, stop)?;
    let mut pop = strategy.order(runner.evaluate(initial(&mut rng, dim, n, seeds)));
    let mut history = Vec::new();
    let mut record = |pop: &[Individual], g: usize, evaluations: usize| {
        let info = strategy.report(pop, g, settings.generations, evaluations);
        on_generation(&info);
        history.push(info);
    };
    record(&pop, 0, runner.evaluations);
    let mut interrupted = false;
    for g in 1..=settings.generations {
        if runner.stopped() {
            interrupted = true;
            break;
        }
        let mut children = Vec::with_capacity(n + 1);
        {
            let mut choose = strategy.chooser(&pop);
            while children.len() < n {
                let (p1, p2) = (choose(&mut rng), choose(&mut rng));
                let (mut c1, mut c2) = sbx(&mut rng, &pop[p1].genes, &pop[p2].genes, &settings.variation);
                mutate(&mut rng, &mut c1, &settings.variation);
                mutate(&mut rng, &mut c2, &settings.variation);
                children.push(c1);
                children.push(c2);
            }
        }
        children.truncate(n);
        pop.extend(runner.evaluate(children));
        pop = strategy.survive(pop, n);
        record(&pop, g, runner.evaluations);
    }
    Ok(Evolution { population: pop, history, interrupted, evaluations: runner.evaluations })
}
