//! ISO 2631-1 / ISO 8041-1 analog frequency weightings as state-space filters, so that a
//! weighted r.m.s. can come out of a Lyapunov equation.

use super::ss::Siso;
use std::f64::consts::PI;
use wbv_iso2631::Weighting;

/// 1 + s/(Qω) + s²/ω² (ascending), or 1 when the corner is infinite.
fn quadratic(f_hz: f64, q: f64) -> [f64; 3] {
    if f_hz.is_infinite() {
        [1.0, 0.0, 0.0]
    } else {
        let w = 2.0 * PI * f_hz;
        [1.0, 1.0 / (q * w), 1.0 / (w * w)]
    }
}

/// The cascade Hh·Hl·Ht·Hs·K of `w` (input and output in the same unit, e.g. m/s²),
/// built from [`Weighting::params`] exactly as ISO 8041-1 defines it: 8 states for Wk.
pub fn weighting_filter(w: Weighting) -> Siso {
    let p = w.params();
    let w1 = 2.0 * PI * p.f1;
    let mut sections = vec![Siso::from_rational(&[0.0, 0.0, 1.0 / (w1 * w1)], &quadratic(p.f1, p.q1)), Siso::from_rational(&[1.0], &quadratic(p.f2, p.q2))];
    if p.f3.is_finite() || p.f4.is_finite() {
        let n: Vec<f64> = if p.f3.is_finite() { vec![1.0, 1.0 / (2.0 * PI * p.f3)] } else { vec![1.0] };
        sections.push(Siso::from_rational(&n, &quadratic(p.f4, p.q4)));
    }
    if p.f5.is_finite() && p.f6.is_finite() {
        let r = (p.f5 / p.f6) * (p.f5 / p.f6);
        let n = quadratic(p.f5, p.q5).map(|c| c * r);
        sections.push(Siso::from_rational(&n, &quadratic(p.f6, p.q6)));
    }
    sections.push(Siso::gain(p.k));
    let mut h = sections[0].clone();
    for s in &sections[1..] {
        h = h.then(s);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::C64;

    #[test]
    fn wk_state_space_equals_the_analog_definition() {
        let h = weighting_filter(Weighting::Wk);
        assert_eq!(h.order(), 8);
        for f in [0.1, 0.5, 1.0, 4.0, 8.0, 16.0, 50.0, 200.0] {
            let got = h.eval(C64::new(0.0, 2.0 * PI * f));
            let (mag, ph) = Weighting::Wk.analog_response(f);
            let want = C64::from_polar(mag, ph);
            assert!((got - want).norm() < 1e-9 * mag.max(1e-3), "{f} Hz: {got} vs {want}");
        }
    }
}
