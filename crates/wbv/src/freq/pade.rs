//! Padé approximants of a pure delay e^{−sτ}, for the wheelbase delay in the Lyapunov method
//! (a delay has no finite state; its [N/N] Padé approximant is an all-pass of order N).

use super::ss::Siso;

/// The coefficients c_k = (2N−k)!·N! / ((2N)!·k!·(N−k)!), k = 0..N, of the [N/N] approximant
/// e^{−σ} ≈ Σ c_k (−σ)^k / Σ c_k σ^k.
pub fn pade_coefficients(order: usize) -> Vec<f64> {
    let mut c = vec![1.0; order + 1];
    // c_{k+1}/c_k = (N−k) / ((2N−k)(k+1))
    for k in 0..order {
        c[k + 1] = c[k] * (order - k) as f64 / (((2 * order - k) * (k + 1)) as f64);
    }
    c
}

/// The [N/N] Padé approximant of e^{−sτ}, τ in s, as a state-space filter of order N
/// (a unit gain when τ = 0 or N = 0).
///
/// Its numerator is its denominator at −σ (σ = sτ), so with p_k the denominator's roots,
/// G(σ) = (−1)^N Π (σ + p_k)/(σ − p_k): realised as a cascade of first- and second-order
/// all-pass sections, whose coefficients are O(|p|²) ≈ 10–100. (The companion form of the whole
/// polynomial has entries up to (2N)!/N! and made the augmented Lyapunov system ill-conditioned
/// enough to come out unstable.) Then H(s) = G(sτ) ⇒ A = A_σ/τ, B = B_σ/τ.
pub fn pade_delay(order: usize, tau_s: f64) -> Siso {
    if tau_s == 0.0 || order == 0 {
        return Siso::gain(1.0);
    }
    let c = pade_coefficients(order);
    // Roots of Σ c_k σ^k from its monic companion matrix (small and fixed: well within reach).
    let lead = c[order];
    let comp = nalgebra::DMatrix::from_fn(order, order, |i, j| {
        if i + 1 == j {
            1.0
        } else if i == order - 1 {
            -c[j] / lead
        } else {
            0.0
        }
    });
    let mut roots: Vec<_> = comp.complex_eigenvalues().iter().copied().collect();
    roots.sort_by(|a, b| a.im.total_cmp(&b.im));
    let mut g = Siso::gain(if order.is_multiple_of(2) { 1.0 } else { -1.0 });
    for p in roots {
        let scale = p.norm().max(1.0);
        if p.im.abs() <= 1e-9 * scale {
            // (σ + p)/(σ − p), p real
            g = g.then(&Siso::from_rational(&[p.re, 1.0], &[-p.re, 1.0]));
        } else if p.im > 0.0 {
            let (re, m2) = (p.re, p.norm_sqr());
            g = g.then(&Siso::from_rational(&[m2, 2.0 * re, 1.0], &[m2, -2.0 * re, 1.0]));
        }
    }
    g.a /= tau_s;
    g.b /= tau_s;
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::C64;

    #[test]
    fn pade_is_all_pass_and_close_to_the_delay_at_low_frequency() {
        let tau = 0.955;
        for order in [1, 2, 4, 6] {
            let p = pade_delay(order, tau);
            assert_eq!(p.order(), order);
            for w in [0.1, 1.0, 3.0, 10.0, 100.0] {
                let h = p.eval(C64::new(0.0, w));
                assert!((h.norm() - 1.0).abs() < 1e-9, "order {order}, ω {w}: |H| = {}", h.norm());
            }
            assert!(p.a.complex_eigenvalues().iter().all(|l| l.re < 0.0));
        }
        let p = pade_delay(6, tau);
        for w in [0.1, 1.0, 3.0] {
            let err = (p.eval(C64::new(0.0, w)) - C64::new(0.0, -w * tau).exp()).norm();
            assert!(err < 1e-6, "ω {w}: error {err}");
        }
    }
}
