//! The ISO 8041-1 burst test of the running r.m.s. (its Annex C method, issue 12 point 10):
//! bursts of 1, 2, 4, … cycles of a saw-tooth, and the ratio of the running-r.m.s. maximum
//! (MTVV) to the r.m.s. of the steady signal, for the linear 1 s window and the exponential
//! τ = 1 s integration. The expected ratios come from the exact expressions derived below, not
//! from the implementation.
//!
//! # The signal
//!
//! The saw-tooth of period T and amplitude A rises linearly from −A to +A and jumps back; a
//! burst is n whole cycles gated at zero crossings, as tone bursts are: it starts at x = 0,
//! rises to +A, jumps to −A and rises back to 0, n times, and is zero outside [0, nT]. In one
//! cycle, with u = s/T, x = 2Au for u < ½ and x = 2A(u − 1) for u ≥ ½. Write g = x²/A²: a tent
//! of two parabolas, 4u² then 4(1 − u)², continuous everywhere (x² is continuous at the jump,
//! +A → −A, and at the gates, 0 → 0), so the sampled signal carries it to second order. The
//! steady signal's mean square is A²/3, so every ratio below is √(3·max MS/A²).
//!
//! # Linear integration (window τ)
//!
//! MS_lin(t) = (1/τ)∫_{t−τ}^{t} x² = (A²/τ)[G(t) − G(t − τ)], with the cumulative energy
//! G(t) = kT/3 + T·h(u) for t = (k + u)T inside the burst (k whole cycles, 0 ≤ u < 1), 0 before
//! it, nT/3 after it, and h(u) = ∫₀^u g = 4u³/3 for u ≤ ½, 1/3 − 4(1 − u)³/3 above.
//! Between the breakpoints (t or t − τ at a multiple of T/2, or at a burst edge) both ends of
//! the window move within one parabola, or in the silence, so
//! dMS/dt = (A²/τ)[g(t) − g(t − τ)] is a quadratic in t there: its roots are found exactly, and
//! the maximum is the largest MS_lin over the breakpoints and those roots.
//! Closed forms it must reproduce: a burst no longer than the window, nT ≤ τ, is wholly inside
//! some window, so max MS = (A²/τ)·nT/3 and the ratio is √(nT/τ); when τ is a whole number of
//! cycles, any window inside a longer burst holds exactly τ/T cycles: ratio 1.
//!
//! # Exponential integration (time constant τ)
//!
//! MS_exp(t) = (1/τ)∫_{−∞}^{t} x²(s) e^{−(t−s)/τ} ds. With J(s) = ∫₀^s g(v) e^{v/τ} dv over one
//! cycle, I = J(T), and the geometric sum over the k whole cycles before t = kT + s,
//! MS_exp(kT + s)/A² = (1/τ) e^{−s/τ} [ I (1 − e^{−kT/τ})/(e^{T/τ} − 1) + J(s) ],
//! where on each parabola p, J gains [e^{v/τ}(τp − τ²p′ + τ³p″)] between its ends.
//! dMS/dt = (x² − MS)/τ, so MS rises while x² > MS: in each cycle it peaks where x² falls through
//! MS, in the second half-cycle (x² falls from A² to 0 there; the root is unique and found by
//! bisection to machine precision); at the burst end x² is already 0 and MS falling. The
//! maximum is the largest of those peaks. The standard's simple form for bursts of a fast
//! carrier, √(1 − e^{−nT/τ}), is this envelope without the carrier's ripple.
//!
//! # Tolerance
//!
//! The implementation samples at 1 kHz (the exponential averager is the exact discretisation
//! for x² held over each sample interval) and moves its linear window in 10 ms blocks; with 125
//! samples or more a cycle and x² continuous both effects are below 2·10⁻⁴ in the ratio. The
//! tests allow 0.02 %: a window 10 ms too long or short changes a short burst's ratio by 0.5 %,
//! an exponential time constant 1 % off by 0.2–0.5 %.

use wbv_iso2631::MetricsAccumulator;

const TAU: f64 = 1.0;
const FS: f64 = 1000.0;

/// h(u) = ∫₀^u g over one cycle (u in [0, 1]).
fn h(u: f64) -> f64 {
    if u <= 0.5 {
        4.0 * u.powi(3) / 3.0
    } else {
        1.0 / 3.0 - 4.0 * (1.0 - u).powi(3) / 3.0
    }
}

/// Cumulative normalised energy G(t) of an n-cycle burst of period T.
fn energy(t: f64, n: u32, period: f64) -> f64 {
    let d = n as f64 * period;
    if t <= 0.0 {
        0.0
    } else if t >= d {
        d / 3.0
    } else {
        let k = (t / period).floor();
        k * period / 3.0 + period * h(t / period - k)
    }
}

/// g(t) = x²/A² of the burst, as a quadratic c0 + c1 t + c2 t² valid on the half-cycle
/// containing `t_mid` (zero outside the burst).
fn g_quadratic(t_mid: f64, n: u32, period: f64) -> [f64; 3] {
    let d = n as f64 * period;
    if t_mid <= 0.0 || t_mid >= d {
        return [0.0; 3];
    }
    let t0 = (t_mid / period).floor() * period;
    let second_half = t_mid - t0 >= 0.5 * period;
    // (2(t − t0)/T)² or (2(t − t0)/T − 2)² = (a t + b)² with a = 2/T
    let a = 2.0 / period;
    let b = -2.0 * t0 / period - if second_half { 2.0 } else { 0.0 };
    [b * b, 2.0 * a * b, a * a]
}

/// Exact maximum of the linear running mean square (window τ) of an n-cycle burst, / A².
fn max_linear_ms(n: u32, period: f64, tau: f64) -> f64 {
    let d = n as f64 * period;
    let ms = |t: f64| (energy(t, n, period) - energy(t - tau, n, period)) / tau;
    // Breakpoints of t in [0, d + τ]: t at a multiple of T (up to d) and t − τ at one.
    let mut bp: Vec<f64> = Vec::new();
    for k in 0..=2 * n {
        let c = k as f64 * 0.5 * period;
        bp.push(c);
        bp.push(c + tau);
    }
    bp.retain(|&t| (0.0..=d + tau).contains(&t));
    bp.sort_by(f64::total_cmp);
    bp.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut best = bp.iter().map(|&t| ms(t)).fold(0.0f64, f64::max);
    for w in bp.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let mid = 0.5 * (lo + hi);
        let p = g_quadratic(mid, n, period);
        let q = g_quadratic(mid - tau, n, period);
        // q(t − τ) as a polynomial in t: c0 + c1 (t − τ) + c2 (t − τ)²
        let q_t = [q[0] - q[1] * tau + q[2] * tau * tau, q[1] - 2.0 * q[2] * tau, q[2]];
        let (c0, c1, c2) = (p[0] - q_t[0], p[1] - q_t[1], p[2] - q_t[2]);
        let mut roots = Vec::new();
        if c2.abs() > 1e-12 * (c1.abs() + c0.abs()).max(1.0) {
            let disc = c1 * c1 - 4.0 * c2 * c0;
            if disc >= 0.0 {
                roots.push((-c1 + disc.sqrt()) / (2.0 * c2));
                roots.push((-c1 - disc.sqrt()) / (2.0 * c2));
            }
        } else if c1 != 0.0 {
            roots.push(-c0 / c1);
        }
        for r in roots.into_iter().filter(|r| *r > lo && *r < hi) {
            best = best.max(ms(r));
        }
    }
    best
}

/// g over one cycle, u = s/T.
fn g_cycle(s: f64, period: f64) -> f64 {
    let u = s / period;
    if u < 0.5 {
        4.0 * u * u
    } else {
        4.0 * (1.0 - u) * (1.0 - u)
    }
}

/// J(s) = ∫₀^s g(v) e^{v/τ} dv over one cycle, piece by piece with the primitive
/// e^{v/τ}(τp − τ²p′ + τ³p″) of each parabola p.
fn j_cycle(s: f64, period: f64, tau: f64) -> f64 {
    // The parabola (2v/T − c)², c = 0 on the first half, 2 on the second.
    let prim = |v: f64, c: f64| {
        let y = 2.0 * v / period - c;
        (v / tau).exp() * (tau * y * y - tau * tau * 4.0 / period * y + tau.powi(3) * 8.0 / (period * period))
    };
    let half = 0.5 * period;
    if s <= half {
        prim(s, 0.0) - prim(0.0, 0.0)
    } else {
        prim(half, 0.0) - prim(0.0, 0.0) + prim(s, 2.0) - prim(half, 2.0)
    }
}

/// MS_exp(kT + s)/A² inside the burst, from the closed form.
fn exp_ms_in_burst(k: u32, s: f64, period: f64, tau: f64) -> f64 {
    let i_cycle = j_cycle(period, period, tau);
    let kt = k as f64 * period;
    (-s / tau).exp() / tau * (i_cycle * (-(-kt / tau).exp_m1()) / (period / tau).exp_m1() + j_cycle(s, period, tau))
}

/// Exact maximum of the exponential running mean square of an n-cycle burst, / A².
fn max_exponential_ms(n: u32, period: f64, tau: f64) -> f64 {
    let mut best = 0.0f64;
    for k in 0..n {
        // The downward crossing of x² through MS in the second half of cycle k.
        let (mut lo, mut hi) = (0.5 * period, period);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g_cycle(mid, period) - exp_ms_in_burst(k, mid, period, tau) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        best = best.max(exp_ms_in_burst(k, 0.5 * (lo + hi), period, tau));
    }
    best
}

/// The expected MTVV / steady r.m.s. ratios (linear, exponential) of an n-cycle burst.
fn expected_ratios(n: u32, period: f64) -> (f64, f64) {
    ((3.0 * max_linear_ms(n, period, TAU)).sqrt(), (3.0 * max_exponential_ms(n, period, TAU)).sqrt())
}

/// The sampled saw-tooth (amplitude 1, frequency `f` Hz, from a zero crossing) for `n` cycles starting at `start_s`,
/// in a record of `total_s` seconds; `n = None` for the steady signal over the whole record.
fn sawtooth_record(f: f64, n: Option<u32>, start_s: f64, total_s: f64) -> Vec<f64> {
    let len = (total_s * FS).round() as usize;
    let i0 = (start_s * FS).round() as usize;
    let i1 = n.map_or(len, |n| i0 + (n as f64 / f * FS).round() as usize);
    (0..len)
        .map(|i| {
            if n.is_some() && (i < i0 || i >= i1) {
                return 0.0;
            }
            let u = ((i.saturating_sub(i0)) as f64 * f / FS).fract();
            if u < 0.5 {
                2.0 * u
            } else {
                2.0 * u - 2.0
            }
        })
        .collect()
}

fn measured(x: &[f64]) -> wbv_iso2631::AxisMetrics {
    let mut acc = MetricsAccumulator::new(FS);
    acc.push_block(x);
    acc.finish().unwrap()
}

#[test]
fn the_exact_expressions_reproduce_their_closed_forms() {
    // Linear: √(nT/τ) up to a full window, 1 beyond when τ holds whole cycles.
    for n in [1, 2, 4, 8, 16, 64] {
        let (lin, _) = expected_ratios(n, 0.125);
        let want = (n as f64 * 0.125 / TAU).min(1.0).sqrt();
        assert!((lin - want).abs() < 1e-12, "{n} cycles: {lin} vs {want}");
    }
    // Exponential: a long burst of a fast carrier tends to the steady ripple maximum, and its
    // envelope follows √(1 − e^{−nT/τ}) within the carrier's ripple (a few per cent at 8 Hz).
    for n in [4, 8, 16, 32] {
        let (_, ex) = expected_ratios(n, 0.125);
        let envelope = (-(-(n as f64) * 0.125 / TAU).exp_m1()).sqrt();
        assert!((ex / envelope - 1.0).abs() < 0.05, "{n} cycles: {ex} vs envelope {envelope}");
        assert!(ex > envelope, "the ripple maximum lies above the envelope");
    }
    let (_, long) = expected_ratios(200, 0.125);
    let (_, longer) = expected_ratios(400, 0.125);
    assert!((long - longer).abs() < 1e-9, "the exponential steady state is reached: {long} {longer}");
}

#[test]
fn mtvv_of_sawtooth_bursts_matches_the_exact_ratios_for_both_integrations() {
    // An 8 Hz carrier (τ holds 8 whole cycles) and a 2.7 Hz one (it does not: the linear
    // maximum is then a window centred on a jump); both whole numbers of samples a cycle, so
    // the sampled bursts are exactly n cycles long.
    for f in [8.0, FS / 370.0] {
        // whole cycles, so that the steady r.m.s. is that of the cycle
        let steady = measured(&sawtooth_record(f, None, 0.0, (60.0 * f).floor() / f)).aw;
        for n in [1u32, 2, 4, 8, 16, 32] {
            if n as f64 / f > 16.0 {
                continue;
            }
            let x = sawtooth_record(f, Some(n), 2.0, 2.0 + n as f64 / f + 4.0);
            let m = measured(&x);
            let (lin, ex) = expected_ratios(n, 1.0 / f);
            let (got_lin, got_ex) = (m.mtvv / steady, m.mtvv_exponential / steady);
            assert!((got_lin / lin - 1.0).abs() < 2e-4, "{f} Hz, {n} cycles, linear: {got_lin:.5} vs exact {lin:.5}");
            assert!((got_ex / ex - 1.0).abs() < 2e-4, "{f} Hz, {n} cycles, exponential: {got_ex:.5} vs exact {ex:.5}");
        }
    }
}
