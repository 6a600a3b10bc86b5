//! Matched poles: the starting point of the fit in `fit.rs`.
//!
//! The matched z-transform z = e^{pT} puts every digital pole exactly where the analog pole
//! maps, so resonances and corners are where the analog ones are at any rate; the fit then
//! moves poles and zeros together to match magnitude and phase (a magnitude-only section
//! design led the analog's phase by about one sample, and the bilinear transform warps the
//! 100 Hz band limit by 3 % at 500 Hz sampling).

/// Denominator 1 + a1 z⁻¹ + a2 z⁻² with the roots e^{pT} of the analog poles p.
pub(crate) fn match_poles(d: [f64; 3], t: f64) -> [f64; 2] {
    let [d0, d1, d2] = d;
    if d2 == 0.0 {
        if d1 == 0.0 {
            return [0.0, 0.0];
        }
        // One real pole p = −d0/d1.
        return [-(-d0 / d1 * t).exp(), 0.0];
    }
    let disc = d1 * d1 - 4.0 * d2 * d0;
    if disc < 0.0 {
        let re = -d1 / (2.0 * d2);
        let im = (-disc).sqrt() / (2.0 * d2);
        let r = (re * t).exp();
        [-2.0 * r * (im * t).cos(), r * r]
    } else {
        let sq = disc.sqrt();
        let p1 = (-d1 + sq) / (2.0 * d2);
        let p2 = (-d1 - sq) / (2.0 * d2);
        [-((p1 * t).exp() + (p2 * t).exp()), ((p1 + p2) * t).exp()]
    }
}
