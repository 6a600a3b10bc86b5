//! Variation operators shared by the GA and NSGA-II, on genes scaled to [0, 1]: simulated
//! binary crossover (SBX, Deb & Agrawal 1995) and polynomial mutation (Deb & Goyal 1996),
//! both bounded so that a child never leaves the box.
//!
//! Every random number is drawn here, on the caller's (main) thread, in a fixed order, so that
//! a seed gives the same children whatever the number of threads evaluating them.

use rand::Rng;

/// Parameters of the variation operators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// Probability that a pair of parents is crossed (else copied), 0–1.
    pub crossover_probability: f64,
    /// SBX distribution index η_c: larger keeps children nearer their parents.
    pub crossover_eta: f64,
    /// Probability that one gene mutates; `None` means 1/(number of genes).
    pub mutation_probability: Option<f64>,
    /// Polynomial mutation distribution index η_m.
    pub mutation_eta: f64,
}

impl Default for Variation {
    /// The values of Deb's NSGA-II paper: p_c = 0.9, η_c = 15 (20 there; 15 explores a little
    /// more in the few generations an engineering run affords), p_m = 1/n, η_m = 20.
    fn default() -> Self {
        Variation { crossover_probability: 0.9, crossover_eta: 15.0, mutation_probability: None, mutation_eta: 20.0 }
    }
}

/// Bounded SBX of two parents in [0, 1]^n; returns two children.
pub fn sbx<R: Rng>(rng: &mut R, a: &[f64], b: &[f64], v: &Variation) -> (Vec<f64>, Vec<f64>) {
    let (mut c1, mut c2) = (a.to_vec(), b.to_vec());
    if rng.random::<f64>() > v.crossover_probability {
        return (c1, c2);
    }
    let eta = v.crossover_eta;
    for i in 0..a.len() {
        // Draw all numbers of a gene unconditionally: the sequence must not depend on values.
        let (swap, per_gene, u) = (rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>());
        if per_gene > 0.5 {
            continue;
        }
        let (x1, x2) = if a[i] <= b[i] { (a[i], b[i]) } else { (b[i], a[i]) };
        if x2 - x1 < 1e-14 {
            continue;
        }
        let child = |beta: f64| -> f64 {
            let alpha = 2.0 - beta.powf(-(eta + 1.0));
            if u <= 1.0 / alpha {
                (u * alpha).powf(1.0 / (eta + 1.0))
            } else {
                (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
            }
        };
        // Spread factors limited so that children stay within [0, 1] (Deb's bounded form).
        let bq1 = child(1.0 + 2.0 * x1 / (x2 - x1));
        let bq2 = child(1.0 + 2.0 * (1.0 - x2) / (x2 - x1));
        let y1 = (0.5 * ((x1 + x2) - bq1 * (x2 - x1))).clamp(0.0, 1.0);
        let y2 = (0.5 * ((x1 + x2) + bq2 * (x2 - x1))).clamp(0.0, 1.0);
        if swap < 0.5 {
            c1[i] = y1;
            c2[i] = y2;
        } else {
            c1[i] = y2;
            c2[i] = y1;
        }
    }
    (c1, c2)
}

/// Bounded polynomial mutation of genes in [0, 1], in place.
pub fn mutate<R: Rng>(rng: &mut R, x: &mut [f64], v: &Variation) {
    let pm = v.mutation_probability.unwrap_or(1.0 / x.len().max(1) as f64);
    let eta = v.mutation_eta;
    for g in x.iter_mut() {
        let (hit, u) = (rng.random::<f64>(), rng.random::<f64>());
        if hit >= pm {
            continue;
        }
        let (d1, d2) = (*g, 1.0 - *g);
        let p = 1.0 / (eta + 1.0);
        let dq = if u < 0.5 {
            (2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0)).powf(p) - 1.0
        } else {
            1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0)).powf(p)
        };
        *g = (*g + dq).clamp(0.0, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn children_stay_in_the_box() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let v = Variation { crossover_probability: 1.0, ..Default::default() };
        for _ in 0..2000 {
            let a: Vec<f64> = (0..5).map(|_| rng.random()).collect();
            let b: Vec<f64> = (0..5).map(|_| rng.random()).collect();
            let (mut c1, c2) = sbx(&mut rng, &a, &b, &v);
            for i in 0..5 {
                assert!((0.0..=1.0).contains(&c1[i]) && (0.0..=1.0).contains(&c2[i]));
            }
            mutate(&mut rng, &mut c1, &v);
            assert!(c1.iter().all(|g| (0.0..=1.0).contains(g)));
        }
    }
}
