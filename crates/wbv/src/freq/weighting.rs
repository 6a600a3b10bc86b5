//! ISO 2631-1 / ISO 8041-1 analog frequency weightings as state-space filters, so that a
//! weighted r.m.s. can come out of a Lyapunov equation. The sections themselves are defined
//! once, in `wbv-iso2631`.

use super::ss::Siso;
use wbv_iso2631::Weighting;

/// The cascade K·Hh·Hl·Ht·Hs of `w` (input and output in the same unit, e.g. m/s²) as a
/// state-space filter: one realisation per analog section of
/// [`Weighting::analog_sections`], the single definition of ISO 8041-1's sections, then the
/// gain K. 8 states for Wk.
pub fn weighting_filter(w: Weighting) -> Siso {
    let (sections, k) = w.analog_sections();
    let mut parts = sections.iter().map(|s| Siso::from_rational(&s.n, &s.d));
    let first = parts.next().expect("every weighting has its band-limiting sections");
    parts.fold(first, |h, s| h.then(&s)).then(&Siso::gain(k))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::C64;
    use std::f64::consts::PI;

    #[test]
    fn every_weighting_state_space_equals_the_analog_definition() {
        for w in Weighting::ALL {
            let h = weighting_filter(w);
            let (f1, f2) = w.band_limits_hz();
            for f in [f1 / 4.0, f1, 10.0 * f1, f2 / 10.0, f2, 2.0 * f2] {
                let got = h.eval(C64::new(0.0, 2.0 * PI * f));
                let (mag, ph) = w.analog_response(f);
                let want = C64::from_polar(mag, ph);
                assert!((got - want).norm() < 1e-9 * mag.max(1e-3), "{w} at {f} Hz: {got} vs {want}");
            }
        }
    }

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
