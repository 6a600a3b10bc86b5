//! ISO 8608 road profiles: the displacement PSD of the eight classes A–H.
//!
//! Gd(n) = Gd(n0)·(n/n0)^−w, n0 = 0.1 cycles/m, with Gd(n0) the class's geometric mean (not its
//! upper bound). At speed v the temporal PSD is G(f) = Gd(f/v)/v.

use super::RoadError;
use std::str::FromStr;

/// Reference spatial frequency n0 of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// The ISO 8608 road classes, A (very good) to H (very poor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RoadClass {
    /// Gd(n0) = 16e-6 m³.
    A,
    /// Gd(n0) = 64e-6 m³.
    B,
    /// Gd(n0) = 256e-6 m³.
    C,
    /// Gd(n0) = 1024e-6 m³.
    D,
    /// Gd(n0) = 4096e-6 m³.
    E,
    /// Gd(n0) = 16384e-6 m³.
    F,
    /// Gd(n0) = 65536e-6 m³.
    G,
    /// Gd(n0) = 262144e-6 m³.
    H,
}

impl RoadClass {
    /// Every class, A first.
    pub const ALL: [RoadClass; 8] = [RoadClass::A, RoadClass::B, RoadClass::C, RoadClass::D, RoadClass::E, RoadClass::F, RoadClass::G, RoadClass::H];

    /// The class's geometric-mean displacement PSD at n0 = 0.1 cycles/m, m³ (m² per cycle/m).
    pub fn gd_n0(self) -> f64 {
        // Each class is 4× the previous one (twice the r.m.s. height).
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }
}

impl std::fmt::Display for RoadClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl FromStr for RoadClass {
    type Err = RoadError;

    /// One letter, A to H, either case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        RoadClass::ALL.iter().copied().find(|c| t.len() == 1 && t.eq_ignore_ascii_case(&c.letter().to_string())).ok_or_else(|| RoadError::Unknown {
            what: "ISO 8608 road class",
            given: s.to_string(),
            suggestion: String::new(),
            known: "known classes: A, B, C, D, E, F, G, H".into(),
        })
    }
}

/// An ISO 8608 profile: Gd(n) = Gd(n0)·(n/n0)^−w on n_min ≤ n ≤ n_max, zero outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso8608 {
    /// Gd(n0), m³.
    pub gd_n0_m3: f64,
    /// Waviness w (2 in ISO 8608's classification).
    pub waviness: f64,
    /// Lowest spatial frequency, cycles/m (ISO 8608: 0.011).
    pub n_min: f64,
    /// Highest spatial frequency, cycles/m (ISO 8608: 2.83).
    pub n_max: f64,
}

impl Iso8608 {
    /// The class's profile, w = 2, over ISO 8608's band 0.011–2.83 cycles/m.
    pub fn class(class: RoadClass) -> Iso8608 {
        Iso8608 { gd_n0_m3: class.gd_n0(), waviness: 2.0, n_min: 0.011, n_max: 2.83 }
    }

    /// Displacement PSD in space at `n` cycles/m, m³ (zero outside [n_min, n_max]).
    pub fn displacement_psd_spatial(&self, n: f64) -> f64 {
        if n < self.n_min || n > self.n_max || n <= 0.0 {
            return 0.0;
        }
        self.gd_n0_m3 * (n / N0).powf(-self.waviness)
    }

    /// Temporal (one-sided) displacement PSD at `f_hz` when driven over at `speed_mps`, m²/Hz:
    /// G(f) = Gd(f/v)/v.
    pub fn temporal_psd(&self, f_hz: f64, speed_mps: f64) -> f64 {
        self.displacement_psd_spatial(f_hz / speed_mps) / speed_mps
    }

    /// r.m.s. height over [n_min, n_max], m (closed form for any w).
    pub fn rms_height_m(&self) -> f64 {
        let w = self.waviness;
        let g = self.gd_n0_m3 * N0.powf(w);
        let var = if (w - 1.0).abs() < 1e-12 { g * (self.n_max / self.n_min).ln() } else { g * (self.n_min.powf(1.0 - w) - self.n_max.powf(1.0 - w)) / (w - 1.0) };
        var.sqrt()
    }

    /// Checks the numbers, naming the one at fault.
    pub fn check(&self) -> Result<(), RoadError> {
        if !(self.gd_n0_m3.is_finite() && self.gd_n0_m3 > 0.0) {
            return Err(RoadError::range("ISO 8608 Gd(n0)", "be positive and finite", format!("{} m³", self.gd_n0_m3)));
        }
        if !(self.n_min.is_finite() && self.n_min > 0.0 && self.n_max.is_finite() && self.n_max > self.n_min) {
            return Err(RoadError::range("ISO 8608 band", "satisfy 0 < n_min < n_max", format!("n_min = {} and n_max = {} cycles/m", self.n_min, self.n_max)));
        }
        if !self.waviness.is_finite() {
            return Err(RoadError::range("ISO 8608 waviness", "be finite", self.waviness));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_and_rms_heights() {
        assert_eq!("c".parse::<RoadClass>().unwrap(), RoadClass::C);
        assert!("Z".parse::<RoadClass>().is_err());
        assert_eq!(RoadClass::H.gd_n0(), 262144e-6);
        // docs/models.md §7: class A over 0.011–2.83 cycles/m has an r.m.s. height of about 3.8 mm.
        let a = Iso8608::class(RoadClass::A).rms_height_m();
        assert!((a - 3.8e-3).abs() < 0.1e-3, "{a}");
        let b = Iso8608::class(RoadClass::B).rms_height_m();
        assert!((b / a - 2.0).abs() < 1e-12);
        let p = Iso8608::class(RoadClass::A);
        assert!((p.temporal_psd(0.2, 2.0) - p.gd_n0_m3 / 2.0).abs() < 1e-18);
    }
}
