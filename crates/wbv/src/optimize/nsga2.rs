//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002) for several objectives with constraints:
//! fast non-dominated sorting under constrained domination (a feasible individual dominates an
//! infeasible one, the smaller violation dominates among infeasible ones, Pareto dominance
//! among feasible ones), crowding distance, binary tournament on (rank, crowding), SBX and
//! polynomial mutation, and (μ+λ) survival front by front.

use super::search::{evolve, key, population_stats, Fitness, GenerationInfo, Individual, Settings, Strategy};
use crate::error::Result;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::cmp::Ordering;
use std::sync::atomic::AtomicBool;

/// The outcome of an NSGA-II run.
#[derive(Debug, Clone)]
pub struct Nsga2Result {
    /// The first non-dominated front of the last population, sorted by the first objective.
    /// Only feasible individuals when any is feasible; otherwise the least-violating ones.
    pub front: Vec<Individual>,
    /// The last population.
    pub population: Vec<Individual>,
    /// One entry per generation, the initial population first.
    pub history: Vec<GenerationInfo>,
    /// Whether the run was stopped early.
    pub interrupted: bool,
    /// Evaluations made.
    pub evaluations: usize,
}

/// Constrained domination: whether `a` dominates `b`.
pub fn dominates(a: &Fitness, b: &Fitness) -> bool {
    match (a.feasible(), b.feasible()) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => key(a.violation) < key(b.violation),
        (true, true) => {
            let mut strictly = false;
            for (x, y) in a.objectives.iter().zip(&b.objectives) {
                let (x, y) = (key(*x), key(*y));
                if x > y {
                    return false;
                }
                strictly |= x < y;
            }
            strictly
        }
    }
}

/// Fast non-dominated sort: the fronts, as indices into `pop`, best first.
pub fn non_dominated_fronts(pop: &[Fitness]) -> Vec<Vec<usize>> {
    let n = pop.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if dominates(&pop[i], &pop[j]) {
                dominates_list[i].push(j);
                dominated_by[j] += 1;
            } else if dominates(&pop[j], &pop[i]) {
                dominates_list[j].push(i);
                dominated_by[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominates_list[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(std::mem::replace(&mut current, next));
    }
    fronts
}

/// Crowding distance of each member of one front (same order as `front`): the perimeter of
/// the cuboid its neighbours span, each objective scaled by the front's range; ∞ at the ends.
pub fn crowding_distance(pop: &[Fitness], front: &[usize]) -> Vec<f64> {
    let m = front.len();
    let mut d = vec![0.0; m];
    if m <= 2 {
        return vec![f64::INFINITY; m];
    }
    let objectives = pop[front[0]].objectives.len();
    for k in 0..objectives {
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| key(pop[front[a]].objectives[k]).total_cmp(&key(pop[front[b]].objectives[k])).then(a.cmp(&b)));
        let lo = key(pop[front[order[0]]].objectives[k]);
        let hi = key(pop[front[order[m - 1]]].objectives[k]);
        d[order[0]] = f64::INFINITY;
        d[order[m - 1]] = f64::INFINITY;
        let range = hi - lo;
        if !(range.is_finite() && range > 0.0) {
            continue;
        }
        for w in 1..m - 1 {
            let (prev, next) = (key(pop[front[order[w - 1]]].objectives[k]), key(pop[front[order[w + 1]]].objectives[k]));
            d[order[w]] += (next - prev) / range;
        }
    }
    d
}

/// Rank (front index) and crowding distance of every member.
fn rank_and_crowd(pop: &[Individual]) -> (Vec<Vec<usize>>, Vec<usize>, Vec<f64>) {
    let fit: Vec<Fitness> = pop.iter().map(|i| i.fitness.clone()).collect();
    let fronts = non_dominated_fronts(&fit);
    let (mut rank, mut crowd) = (vec![0; pop.len()], vec![0.0; pop.len()]);
    for (r, f) in fronts.iter().enumerate() {
        for (&i, c) in f.iter().zip(crowding_distance(&fit, f)) {
            rank[i] = r;
            crowd[i] = c;
        }
    }
    (fronts, rank, crowd)
}

/// Survival: whole fronts while they fit, then the most spread members of the next one.
fn survive(pop: Vec<Individual>, n: usize) -> Vec<Individual> {
    let fit: Vec<Fitness> = pop.iter().map(|i| i.fitness.clone()).collect();
    let mut keep = Vec::with_capacity(n);
    for f in non_dominated_fronts(&fit) {
        if keep.len() + f.len() <= n {
            keep.extend(f);
        } else {
            let d = crowding_distance(&fit, &f);
            let mut order: Vec<usize> = (0..f.len()).collect();
            order.sort_by(|&a, &b| d[b].total_cmp(&d[a]).then(a.cmp(&b)));
            keep.extend(order.into_iter().take(n - keep.len()).map(|k| f[k]));
        }
        if keep.len() == n {
            break;
        }
    }
    let mut slots: Vec<Option<Individual>> = pop.into_iter().map(Some).collect();
    keep.into_iter().map(|i| slots[i].take().expect("each index once")).collect()
}

/// NSGA-II's selection and survival for `objectives` objectives.
struct Nsga2 {
    objectives: usize,
}

impl Strategy for Nsga2 {
    fn order(&self, pop: Vec<Individual>) -> Vec<Individual> {
        pop
    }

    /// Binary tournament on (rank, crowding): the lower front, then the less crowded.
    fn chooser<'p>(&self, pop: &'p [Individual]) -> Box<dyn FnMut(&mut ChaCha8Rng) -> usize + 'p> {
        let (_, rank, crowd) = rank_and_crowd(pop);
        let n = pop.len();
        Box::new(move |rng| {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            match rank[a].cmp(&rank[b]) {
                Ordering::Less => a,
                Ordering::Greater => b,
                Ordering::Equal if crowd[b] > crowd[a] => b,
                Ordering::Equal => a,
            }
        })
    }

    fn survive(&self, pop: Vec<Individual>, n: usize) -> Vec<Individual> {
        survive(pop, n)
    }

    fn report(&self, pop: &[Individual], g: usize, generations: usize, evaluations: usize) -> GenerationInfo {
        let (best_objectives, feasible_fraction) = population_stats(pop, self.objectives);
        let (fronts, _, _) = rank_and_crowd(pop);
        let best = fronts[0]
            .iter()
            .min_by(|&&a, &&b| key(pop[a].fitness.objectives[0]).total_cmp(&key(pop[b].fitness.objectives[0])))
            .map(|&i| pop[i].clone())
            .expect("a front is never empty");
        GenerationInfo { generation: g, generations, evaluations, best, best_objectives, feasible_fraction, front_size: fronts[0].len() }
    }
}

/// Minimises every objective of `eval` (genes in [0, 1]^dim) from `seeds` plus random
/// individuals; `on_generation` is called after each generation; `stop` ends the run after the
/// current generation.
pub fn minimize(
    dim: usize,
    objectives: usize,
    eval: &(dyn Fn(&[f64]) -> Fitness + Sync),
    settings: &Settings,
    seeds: &[Vec<f64>],
    stop: &AtomicBool,
    on_generation: &mut dyn FnMut(&GenerationInfo),
) -> Result<Nsga2Result> {
    let e = evolve(dim, eval, settings, seeds, stop, on_generation, &Nsga2 { objectives })?;
    let (pop, history, interrupted) = (e.population, e.history, e.interrupted);
    let (fronts, _, _) = rank_and_crowd(&pop);
    let mut front: Vec<Individual> = fronts[0].iter().map(|&i| pop[i].clone()).collect();
    front.sort_by(|a, b| key(a.fitness.objectives[0]).total_cmp(&key(b.fitness.objectives[0])));
    // Duplicates (the same genes twice) say nothing more about the trade-off.
    front.dedup_by(|a, b| a.genes == b.genes);
    Ok(Nsga2Result { front, population: pop, history, interrupted, evaluations: e.evaluations })
}

/// Hypervolume of a set of two-objective points with respect to `reference` (both minimised):
/// the area dominated by the set and bounded by the reference point. Points beyond the
/// reference in either objective add nothing.
pub fn hypervolume_2d(points: &[[f64; 2]], reference: [f64; 2]) -> f64 {
    let mut p: Vec<[f64; 2]> = points.iter().copied().filter(|q| q[0] < reference[0] && q[1] < reference[1]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut area = 0.0;
    let mut y = reference[1];
    for q in p {
        if q[1] < y {
            area += (reference[0] - q[0]) * (y - q[1]);
            y = q[1];
        }
    }
    area
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(a: f64, b: f64, v: f64) -> Fitness {
        Fitness { objectives: vec![a, b], violation: v }
    }

    #[test]
    fn constrained_domination_orders_feasibility_first() {
        assert!(dominates(&fit(9.0, 9.0, 0.0), &fit(0.0, 0.0, 0.1)));
        assert!(dominates(&fit(9.0, 9.0, 0.1), &fit(0.0, 0.0, 0.2)));
        assert!(dominates(&fit(1.0, 1.0, 0.0), &fit(1.0, 2.0, 0.0)));
        assert!(!dominates(&fit(1.0, 2.0, 0.0), &fit(2.0, 1.0, 0.0)));
        assert!(!dominates(&fit(1.0, 1.0, 0.0), &fit(1.0, 1.0, 0.0)));
    }

    #[test]
    fn sorting_and_crowding_on_a_known_set() {
        let pop = vec![fit(0.0, 1.0, 0.0), fit(1.0, 0.0, 0.0), fit(0.5, 0.5, 0.0), fit(1.0, 1.0, 0.0), fit(0.0, 0.0, 1.0)];
        let fronts = non_dominated_fronts(&pop);
        assert_eq!(fronts, vec![vec![0, 1, 2], vec![3], vec![4]]);
        let d = crowding_distance(&pop, &fronts[0]);
        assert!(d[0].is_infinite() && d[1].is_infinite());
        assert!((d[2] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn hypervolume_of_a_square_and_a_staircase() {
        assert!((hypervolume_2d(&[[0.0, 0.0]], [1.0, 1.0]) - 1.0).abs() < 1e-12);
        assert!((hypervolume_2d(&[[0.0, 0.5], [0.5, 0.0]], [1.0, 1.0]) - 0.75).abs() < 1e-12);
        assert_eq!(hypervolume_2d(&[[2.0, 0.0]], [1.0, 1.0]), 0.0);
    }
}
