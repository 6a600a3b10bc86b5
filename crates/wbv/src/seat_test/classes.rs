//! The input spectral classes of the seat-test standards, as data.
//!
//! Each class is a Butterworth band-pass shape (high-pass order and corner, low-pass order and
//! corner), a target unweighted r.m.s. acceleration over a stated band, and a PSD tolerance of
//! ±10 % of the target's peak. The standards themselves (EN ISO 7096:2000, ISO 5007:2003,
//! EN 13490:2001) are not public; the numbers here are those of the public HVLab HRV Toolbox
//! (`hvtestsignal.m` issue 2.1, 2010, which filters noise and scales it to the target r.m.s.,
//! and `hvtestspectrum.m` issue 1.1, 2009, which gives the target PSD and its tolerance band),
//! checked against each other class by class (docs/seat-test-inputs.md). The two files agree on
//! every filter; their PSD scale agrees with the target r.m.s. within 0.5 % for every class but
//! EM7 (see [`ClassSpec::note`]).

use super::SeatInputError;
use std::fmt;
use std::str::FromStr;

/// The standard a class comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Standard {
    /// EN ISO 7096:2000, earth-moving machinery.
    Iso7096,
    /// ISO 5007:2003, agricultural wheeled tractors.
    Iso5007,
    /// EN 13490:2001, industrial trucks.
    En13490,
}

impl Standard {
    /// Full reference of the standard.
    pub fn reference(self) -> &'static str {
        match self {
            Standard::Iso7096 => "EN ISO 7096:2000 Earth-moving machinery — Laboratory evaluation of operator seat vibration",
            Standard::Iso5007 => "ISO 5007:2003 Agricultural wheeled tractors — Operator's seat — Laboratory measurement of transmitted vibration",
            Standard::En13490 => "EN 13490:2001 Mechanical vibration — Industrial trucks — Laboratory evaluation and specification of operator seat vibration",
        }
    }

    /// Short name (`ISO 7096`).
    pub fn short(self) -> &'static str {
        match self {
            Standard::Iso7096 => "ISO 7096",
            Standard::Iso5007 => "ISO 5007",
            Standard::En13490 => "EN 13490",
        }
    }

    /// The machines the standard covers, from its public scope (clause 1); which class serves
    /// which machine is in the standard's own tables, not public for ISO 7096 and EN 13490.
    pub fn scope(self) -> &'static str {
        match self {
            Standard::Iso7096 => "rigid-frame dumpers > 4500 kg, articulated-frame dumpers, scrapers without axle or frame suspension, wheel loaders > 4500 kg, graders, wheel dozers, soil compactors, backhoe loaders, crawler loaders, crawler dozers ≤ 50 000 kg, compact dumpers, compact loaders and skid-steer loaders ≤ 4500 kg (operating mass)",
            Standard::Iso5007 => "agricultural wheeled tractors, in three classes by mass: up to 3600 kg, 3600–6500 kg, above 6500 kg",
            Standard::En13490 => "industrial trucks of categories 1 to 6 of EN 13059 (by mean wheel diameter and tyre type: below 200 mm, below 450 mm, below 645 mm, 645–900 mm, 900–1200 mm, 1200–2000 mm, all-terrain)",
        }
    }
}

/// How a statement of [`ClassSpec::machines`] is known.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// Read in a public source.
    Source,
    /// Inferred by wbv from public facts (the reasoning is in the text).
    Inference,
    /// Not found in any public source: the class's machines are not stated.
    Unsourced,
}

impl fmt::Display for Basis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Basis::Source => "source",
            Basis::Inference => "inference (wbv)",
            Basis::Unsourced => "not sourced",
        })
    }
}

/// A Butterworth filter stage of a class's shape: `order` poles at corner `corner_hz`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth {
    /// Number of poles (1, 2, 4 or 8 in the standards).
    pub order: u32,
    /// Corner (−3 dB) frequency, Hz.
    pub corner_hz: f64,
}

impl Butterworth {
    /// |H|² of the low-pass at `f_hz`: 1 / (1 + (f/fc)^(2n)) (dimensionless).
    pub fn low_pass_gain2(&self, f_hz: f64) -> f64 {
        1.0 / (1.0 + (f_hz / self.corner_hz).powi(2 * self.order as i32))
    }

    /// |H|² of the high-pass at `f_hz`: (f/fc)^(2n) / (1 + (f/fc)^(2n)) (dimensionless).
    pub fn high_pass_gain2(&self, f_hz: f64) -> f64 {
        let x = (f_hz / self.corner_hz).powi(2 * self.order as i32);
        if x.is_infinite() {
            1.0
        } else {
            x / (1.0 + x)
        }
    }
}

/// One input spectral class.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassSpec {
    /// Name as the standard writes it (`AG1`).
    pub name: &'static str,
    /// Standard it comes from.
    pub standard: Standard,
    /// The machines it represents, in words.
    pub machines: &'static str,
    /// How [`ClassSpec::machines`] is known.
    pub machines_basis: Basis,
    /// Tractor mass range of an ISO 5007 class, kg (lower exclusive except 0, upper inclusive;
    /// `f64::INFINITY` for "above"). None for the other standards.
    pub tractor_mass_kg: Option<(f64, f64)>,
    /// High-pass stage of the shape.
    pub high_pass: Butterworth,
    /// Low-pass stage of the shape.
    pub low_pass: Butterworth,
    /// Target unweighted r.m.s. acceleration over [`ClassSpec::band_hz`], m/s².
    pub target_rms: f64,
    /// Band over which the target r.m.s. is stated (and the tolerance checked), Hz.
    pub band_hz: (f64, f64),
    /// PSD tolerance as a fraction of the target PSD's peak (0.10: ±10 %).
    pub tolerance_of_peak: f64,
    /// The scale factor of `hvtestspectrum.m`, (m/s²)²/Hz: its target PSD is this times the
    /// shape |H_hp·H_lp|². Kept to check the target r.m.s. against; wbv scales the PSD from
    /// the target r.m.s. itself ([`super::TargetPsd`]).
    pub hvlab_psd_scale: f64,
    /// A disagreement of the sources, and which value wbv follows.
    pub note: Option<&'static str>,
}

const EM_MACHINES: &str =
    "not stated: ISO 7096:2000 assigns its machines to EM1–EM9 in a table that is not public (the machines it covers: InputClass::standard().scope())";
const IT_MACHINES: &str =
    "not stated: EN 13490:2001 assigns the EN 13059 truck categories to IT1–IT4 in a table that is not public (the categories it covers: InputClass::standard().scope())";
const EM7_NOTE: &str = "hvtestsignal.m scales EM7 to 2.36 m/s² over 0.89–11.22 Hz; hvtestspectrum.m gives EM7 exactly AG1's PSD (the same shape and scale 9.25), whose r.m.s. over that band is 2.26 m/s², 4.5 % lower. wbv follows the target r.m.s. 2.36 m/s² (the quantity the test is run to; the spectrum entry looks copied from AG1) and scales the PSD to it (scale 10.1 instead of 9.25).";

const fn bw(order: u32, corner_hz: f64) -> Butterworth {
    Butterworth { order, corner_hz }
}

#[allow(clippy::too_many_arguments)]
const fn em(name: &'static str, hp: Butterworth, lp: Butterworth, rms: f64, f_hi: f64, hvlab: f64, note: Option<&'static str>) -> ClassSpec {
    ClassSpec {
        name,
        standard: Standard::Iso7096,
        machines: EM_MACHINES,
        machines_basis: Basis::Unsourced,
        tractor_mass_kg: None,
        high_pass: hp,
        low_pass: lp,
        target_rms: rms,
        band_hz: (0.89, f_hi),
        tolerance_of_peak: 0.10,
        hvlab_psd_scale: hvlab,
        note,
    }
}

const fn it(name: &'static str, hp: Butterworth, lp: Butterworth, rms: f64, f_hi: f64, hvlab: f64) -> ClassSpec {
    ClassSpec { standard: Standard::En13490, machines: IT_MACHINES, ..em(name, hp, lp, rms, f_hi, hvlab, None) }
}

const fn ag(name: &'static str, machines: &'static str, mass: (f64, f64), hp: Butterworth, lp: Butterworth, rms: f64, hvlab: f64) -> ClassSpec {
    ClassSpec { standard: Standard::Iso5007, machines, machines_basis: Basis::Inference, tractor_mass_kg: Some(mass), ..em(name, hp, lp, rms, 11.22, hvlab, None) }
}

/// The table: EM1–EM9 (ISO 7096), AG1–AG3 (ISO 5007), IT1–IT4 (EN 13490), in that order.
pub static CLASSES: [ClassSpec; 16] = [
    em("EM1", bw(4, 1.5), bw(4, 2.5), 1.71, 11.22, 2.82, None),
    em("EM2", bw(4, 1.5), bw(4, 3.0), 2.05, 11.22, 2.72, None),
    em("EM3", bw(4, 1.5), bw(4, 3.0), 1.73, 11.22, 1.93, None),
    em("EM4", bw(4, 1.5), bw(4, 3.0), 0.96, 11.22, 0.60, None),
    em("EM5", bw(4, 1.5), bw(1, 3.5), 1.94, 17.78, 1.11, None),
    em("EM6", bw(2, 6.5), bw(2, 9.0), 1.65, 17.78, 0.79, None),
    em("EM7", bw(8, 3.0), bw(8, 3.5), 2.36, 11.22, 9.25, Some(EM7_NOTE)),
    em("EM8", bw(4, 3.0), bw(2, 3.0), 1.05, 17.78, 1.45, None),
    em("EM9", bw(4, 3.5), bw(2, 4.0), 1.63, 17.78, 2.10, None),
    ag("AG1", "ISO 5007 tractor class I, up to 3600 kg (inference: the AG numbers follow ISO 5007's class numbers, and the spectrum's band falls as the tractor gets heavier, as tyre-bounce frequencies do)", (0.0, 3600.0), bw(8, 3.0), bw(8, 3.5), 2.26, 9.25),
    ag("AG2", "ISO 5007 tractor class II, 3600–6500 kg (inference: the AG numbers follow ISO 5007's class numbers, and the spectrum's band falls as the tractor gets heavier, as tyre-bounce frequencies do)", (3600.0, 6500.0), bw(8, 2.1), bw(8, 2.6), 1.94, 7.22),
    ag("AG3", "ISO 5007 tractor class III, above 6500 kg (inference: the AG numbers follow ISO 5007's class numbers, and the spectrum's band falls as the tractor gets heavier, as tyre-bounce frequencies do)", (6500.0, f64::INFINITY), bw(8, 1.95), bw(8, 2.45), 1.74, 5.85),
    it("IT1", bw(4, 4.5), bw(2, 5.0), 1.58, 17.78, 1.66),
    it("IT2", bw(4, 3.0), bw(2, 3.0), 1.05, 17.78, 1.45),
    it("IT3", bw(4, 1.5), bw(4, 3.0), 0.96, 11.22, 0.60),
    it("IT4", bw(4, 1.5), bw(4, 3.0), 1.59, 17.78, 1.64),
];

/// An input spectral class, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputClass {
    /// Earth-moving machinery input class EM1 (ISO 7096).
    Em1,
    /// Earth-moving machinery input class EM2 (ISO 7096).
    Em2,
    /// Earth-moving machinery input class EM3 (ISO 7096).
    Em3,
    /// Earth-moving machinery input class EM4 (ISO 7096).
    Em4,
    /// Earth-moving machinery input class EM5 (ISO 7096).
    Em5,
    /// Earth-moving machinery input class EM6 (ISO 7096).
    Em6,
    /// Earth-moving machinery input class EM7 (ISO 7096).
    Em7,
    /// Earth-moving machinery input class EM8 (ISO 7096).
    Em8,
    /// Earth-moving machinery input class EM9 (ISO 7096).
    Em9,
    /// Agricultural tractor input class AG1.
    Ag1,
    /// Agricultural tractor input class AG2.
    Ag2,
    /// Agricultural tractor input class AG3.
    Ag3,
    /// Industrial truck input class IT1 (EN 13490).
    It1,
    /// Industrial truck input class IT2 (EN 13490).
    It2,
    /// Industrial truck input class IT3 (EN 13490).
    It3,
    /// Industrial truck input class IT4 (EN 13490).
    It4,
}

impl InputClass {
    /// Every class, in the order of [`CLASSES`].
    pub const ALL: [InputClass; 16] = [
        InputClass::Em1,
        InputClass::Em2,
        InputClass::Em3,
        InputClass::Em4,
        InputClass::Em5,
        InputClass::Em6,
        InputClass::Em7,
        InputClass::Em8,
        InputClass::Em9,
        InputClass::Ag1,
        InputClass::Ag2,
        InputClass::Ag3,
        InputClass::It1,
        InputClass::It2,
        InputClass::It3,
        InputClass::It4,
    ];

    /// The class's data.
    pub fn spec(self) -> &'static ClassSpec {
        &CLASSES[self as usize]
    }

    /// Name (`AG1`).
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// Standard the class comes from.
    pub fn standard(self) -> Standard {
        self.spec().standard
    }

    /// Every class name, comma-separated (for messages).
    pub fn names() -> String {
        InputClass::ALL.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ")
    }

    /// The ISO 5007 class for a tractor of `mass_kg` (kg): AG1 up to 3600 kg, AG2 up to
    /// 6500 kg, AG3 above. Which AG class serves which mass group is wbv's inference
    /// ([`ClassSpec::machines`]).
    pub fn for_tractor_mass(mass_kg: f64) -> Result<InputClass, SeatInputError> {
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(SeatInputError::TractorMass { mass_kg });
        }
        Ok(if mass_kg <= 3600.0 {
            InputClass::Ag1
        } else if mass_kg <= 6500.0 {
            InputClass::Ag2
        } else {
            InputClass::Ag3
        })
    }
}

impl fmt::Display for InputClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for InputClass {
    type Err = SeatInputError;

    /// Case-insensitive; a space, `-` or `_` between letters and digit is allowed (`ag 2`, `EM-3`).
    fn from_str(s: &str) -> Result<InputClass, SeatInputError> {
        let key: String = s.trim().chars().filter(|c| !matches!(c, ' ' | '-' | '_')).collect::<String>().to_ascii_uppercase();
        if let Some(c) = InputClass::ALL.iter().find(|c| c.name() == key) {
            return Ok(*c);
        }
        let closest = InputClass::ALL
            .iter()
            .map(|c| (strsim::levenshtein(&key, c.name()), c.name()))
            .min_by_key(|(d, _)| *d)
            .filter(|(d, _)| *d <= 1 && !key.is_empty())
            .map(|(_, n)| n.to_string());
        Err(SeatInputError::UnknownClass { given: s.to_string(), closest, known: InputClass::names() })
    }
}
