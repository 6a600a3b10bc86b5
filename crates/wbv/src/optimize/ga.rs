//! A real-coded genetic algorithm for one objective with constraints: binary tournament
//! selection under Deb's constrained comparison, SBX crossover, polynomial mutation and
//! (μ+λ) elitism (parents and children compete, the best N survive), so the best individual
//! found is never lost.

use super::operators::{mutate, sbx};
use super::search::{compare_single, initial, population_stats, Fitness, GenerationInfo, Individual, Runner, Settings};
use crate::error::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::atomic::AtomicBool;

/// The outcome of a GA run.
#[derive(Debug, Clone)]
pub struct GaResult {
    /// The best individual found (feasible if any individual was).
    pub best: Individual,
    /// The last population, best first.
    pub population: Vec<Individual>,
    /// One entry per generation, the initial population first.
    pub history: Vec<GenerationInfo>,
    /// Whether the run was stopped early (the best so far is still returned).
    pub interrupted: bool,
    /// Evaluations made.
    pub evaluations: usize,
}

/// Binary tournament: the better of two individuals drawn at random.
fn tournament<'p, R: Rng>(rng: &mut R, pop: &'p [Individual]) -> &'p Individual {
    let (a, b) = (rng.random_range(0..pop.len()), rng.random_range(0..pop.len()));
    if compare_single(&pop[b].fitness, &pop[a].fitness).is_lt() {
        &pop[b]
    } else {
        &pop[a]
    }
}

/// Minimises `eval` (genes in [0, 1]^dim, `objectives[0]` is minimised) from `seeds` plus
/// random individuals. `on_generation` is called after each generation; setting `stop` ends
/// the run after the current generation.
pub fn minimize(
    dim: usize,
    eval: &(dyn Fn(&[f64]) -> Fitness + Sync),
    settings: &Settings,
    seeds: &[Vec<f64>],
    stop: &AtomicBool,
    on_generation: &mut dyn FnMut(&GenerationInfo),
) -> Result<GaResult> {
    settings.check()?;
    let n = settings.population;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut runner = Runner::new(settings.threads, eval, stop)?;
    let mut pop = runner.evaluate(initial(&mut rng, dim, n, seeds));
    pop.sort_by(|a, b| compare_single(&a.fitness, &b.fitness));
    let mut history = Vec::new();
    let report = |pop: &[Individual], g: usize, evaluations: usize| {
        let (best_objectives, feasible_fraction) = population_stats(pop, 1);
        GenerationInfo { generation: g, generations: settings.generations, evaluations, best: pop[0].clone(), best_objectives, feasible_fraction, front_size: 1 }
    };
    let info = report(&pop, 0, runner.evaluations);
    on_generation(&info);
    history.push(info);
    let mut interrupted = false;
    for g in 1..=settings.generations {
        if runner.stopped() {
            interrupted = true;
            break;
        }
        // Every random number of the generation is drawn here, before any evaluation.
        let mut children = Vec::with_capacity(n + 1);
        while children.len() < n {
            let (p1, p2) = (tournament(&mut rng, &pop), tournament(&mut rng, &pop));
            let (mut c1, mut c2) = sbx(&mut rng, &p1.genes, &p2.genes, &settings.variation);
            mutate(&mut rng, &mut c1, &settings.variation);
            mutate(&mut rng, &mut c2, &settings.variation);
            children.push(c1);
            children.push(c2);
        }
        children.truncate(n);
        pop.extend(runner.evaluate(children));
        // A stable sort keeps parents ahead of equal children: ties do not churn the elite.
        pop.sort_by(|a, b| compare_single(&a.fitness, &b.fitness));
        pop.truncate(n);
        let info = report(&pop, g, runner.evaluations);
        on_generation(&info);
        history.push(info);
    }
    Ok(GaResult { best: pop[0].clone(), population: pop, history, interrupted, evaluations: runner.evaluations })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(pop: usize, gens: usize) -> Settings {
        Settings { population: pop, generations: gens, seed: 7, threads: 1, variation: Default::default() }
    }

    #[test]
    fn finds_the_minimum_of_a_shifted_sphere() {
        let f = |x: &[f64]| Fitness { objectives: vec![x.iter().enumerate().map(|(i, v)| (v - 0.1 * (i + 2) as f64).powi(2)).sum()], violation: 0.0 };
        let stop = AtomicBool::new(false);
        let r = minimize(4, &f, &settings(40, 80), &[], &stop, &mut |_| {}).unwrap();
        assert!(r.best.fitness.objectives[0] < 1e-5, "{:?}", r.best);
        // Elitism: the best never gets worse.
        for w in r.history.windows(2) {
            assert!(w[1].best.fitness.objectives[0] <= w[0].best.fitness.objectives[0]);
        }
    }

    #[test]
    fn respects_a_constraint_that_cuts_off_the_unconstrained_minimum() {
        // min (x−0.8)² subject to x ≤ 0.5: the optimum is x = 0.5 on the boundary.
        let f = |x: &[f64]| Fitness { objectives: vec![(x[0] - 0.8).powi(2)], violation: (x[0] - 0.5).max(0.0) };
        let stop = AtomicBool::new(false);
        let r = minimize(1, &f, &settings(20, 40), &[], &stop, &mut |_| {}).unwrap();
        assert!(r.best.fitness.feasible());
        assert!((r.best.genes[0] - 0.5).abs() < 1e-3, "{:?}", r.best.genes);
    }

    #[test]
    fn refuses_tiny_runs() {
        let f = |_: &[f64]| Fitness { objectives: vec![0.0], violation: 0.0 };
        let stop = AtomicBool::new(false);
        let e = minimize(1, &f, &settings(4, 10), &[], &stop, &mut |_| {}).unwrap_err().to_string();
        assert!(e.contains("at least 8"), "{e}");
        let e = minimize(1, &f, &settings(10, 1), &[], &stop, &mut |_| {}).unwrap_err().to_string();
        assert!(e.contains("at least 2"), "{e}");
    }
}
