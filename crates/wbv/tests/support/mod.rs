//! Helpers shared by the integration tests: a model from TOML text, a step road, and the
//! least-squares amplitude of a sinusoid in a sampled series.
#![allow(dead_code)]

use nalgebra::Complex;
use wbv::model::{parse_model, ModelSource};
use wbv::road::RoadInput;
use wbv::Model;

/// A validated model from TOML text (panics with the message on a bad test model).
pub fn model(text: &str) -> Model {
    parse_model(&ModelSource { name: "test".into(), text: text.into() }, &[]).unwrap()
}

/// Road held at a constant height from t = 0 (u̇ = 0) under `.1` contacts: the model starts at
/// rest away from its new equilibrium, i.e. a free decay.
pub struct Step(pub f64, pub usize);

impl RoadInput for Step {
    fn contacts(&self) -> usize {
        self.1
    }
    fn fill(&mut self, _k0: usize, _dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        u[..len * self.1].fill(self.0);
        udot[..len * self.1].fill(0.0);
    }
    fn describe(&self) -> String {
        "step".into()
    }
}

/// Complex amplitude X of the sinusoid at omega in the last `periods` periods of x, with
/// x(t) ≈ Im(X e^{iωt}) = X.re·sin ωt + X.im·cos ωt, by least squares (exact for a pure sine).
pub fn amplitude(x: &[f64], rate: f64, omega: f64, periods: f64) -> Complex<f64> {
    let n = (periods * 2.0 * std::f64::consts::PI / omega * rate).round() as usize;
    let start = x.len() - n;
    let (mut ss, mut sc, mut cc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, xi) in x[start..].iter().enumerate() {
        let (s, c) = (omega * (start + i) as f64 / rate).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        xs += xi * s;
        xc += xi * c;
    }
    let det = ss * cc - sc * sc;
    Complex::new((xs * cc - xc * sc) / det, (xc * ss - xs * sc) / det)
}
