//! A real-coded genetic algorithm for one objective with constraints: binary tournament
//! selection under Deb's constrained comparison, SBX crossover, polynomial mutation and
//! (μ+λ) elitism (parents and children compete, the best N survive), so the best individual
//! found is never lost.

use super::search::{compare_single, evolve, population_stats, Fitness, GenerationInfo, Individual, Settings, Strategy};
use crate::error::Result;
use rand::Rng;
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

/// The GA's selection and survival: best first by Deb's constrained comparison.
struct Ga;

impl Strategy for Ga {
    fn order(&self, mut pop: Vec<Individual>) -> Vec<Individual> {
        // A stable sort keeps parents ahead of equal children: ties do not churn the elite.
        pop.sort_by(|a, b| compare_single(&a.fitness, &b.fitness));
        pop
    }

    /// Binary tournament: the better of two individuals drawn at random.
    fn chooser<'p>(&self, pop: &'p [Individual]) -> Box<dyn FnMut(&mut ChaCha8Rng) -> usize + 'p> {
        Box::new(move |rng| {
            let (a, b) = (rng.random_range(0..pop.len()), rng.random_range(0..pop.len()));
            if compare_single(&pop[b].fitness, &pop[a].fitness).is_lt() {
                b
            } else {
                a
            }
        })
    }

    fn survive(&self, pop: Vec<Individual>, n: usize) -> Vec<Individual> {
        let mut pop = self.order(pop);
        pop.truncate(n);
        pop
    }

    fn report(&self, pop: &[Individual], g: usize, generations: usize, evaluations: usize) -> GenerationInfo {
        let (best_objectives, feasible_fraction) = population_stats(pop, 1);
        GenerationInfo { generation: g, generations, evaluations, best: pop[0].clone(), best_objectives, feasible_fraction, front_size: 1 }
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
    let e = evolve(dim, eval, settings, seeds, stop, on_generation, &Ga)?;
    Ok(GaResult { best: e.population[0].clone(), population: e.population, history: e.history, interrupted: e.interrupted, evaluations: e.evaluations })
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
