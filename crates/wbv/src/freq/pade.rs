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
/// (a unit gain when τ = 0 or N = 0). Realised in the normalised variable σ = sτ so that the
/// coefficients stay O(1), then scaled: H(s) = G(sτ) ⇒ A = A_σ/τ, B = B_σ/τ.
pub fn pade_delay(order: usize, tau_s: f64) -> Siso {
    if tau_s == 0.0 || order == 0 {
        return Siso::gain(1.0);
    }
    let c = pade_coefficients(order);
    let num: Vec<f64> = c.iter().enumerate().map(|(k, &ck)| if k % 2 == 0 { ck } else { -ck }).collect();
    let mut g = Siso::from_rational(&num, &c);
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
