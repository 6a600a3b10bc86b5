//! Road specs: what a user writes after `--road` (or in a road TOML file), parsed into
//! profiles.
//!
//! Inline form: terms joined by `+`, each `KIND[:ARGS]`, ARGS comma-separated `key=value`
//! (SI units; phases in degrees):
//!
//! - `sine[:amplitude=0.025,wavelength=1,right_phase=0,phase=0]`
//! - `chirp:amplitude=0.01,from=10,to=0.5,length=300[,right_phase=0]` (wavelengths in m)
//! - `iso8608:D` or `iso8608:gd=1.024e-3[,w=2,n_min=0.011,n_max=2.83,seed=1,
//!   tracks=identical|independent|exponential,rho=…,width=…,components=1024,fade=5]`
//!   (flat behind the front contact's start, fading in over `fade` m)
//! - `bump:height=0.05,length=0.5,at=10[,track=both|left|right]`, `pothole:depth=…`, `step:…`
//! - `csv:profile.csv` (distance, left, right in m)
//!
//! e.g. `iso8608:D,tracks=independent,seed=7+bump:height=0.05,length=0.5,at=20`.
//!
//! File form (a path ending in `.toml`): an array `[[profile]]` of tables with `kind` and the
//! same keys, e.g. `kind = "iso8608"`, `class = "D"`. Paths inside are relative to the file.

use super::chirp::ChirpProfile;
use super::iso8608::{Iso8608, RoadClass};
use super::measured::MeasuredProfile;
use super::obstacle::{Obstacle, Shape};
use super::profile::{Profile, ProfileRoad, SumProfile, Tracks};
use super::random::{RandomProfile, TrackRelation, DEFAULT_COMPONENTS, DEFAULT_FADE_M};
use super::sine::SineProfile;
use super::RoadError;
use crate::error::Result;
use crate::model::Model;
use std::path::{Path, PathBuf};

/// Defaults a command line gives to terms that do not set them.
#[derive(Debug, Clone)]
pub struct RoadDefaults {
    /// Seed of random terms.
    pub seed: u64,
    /// Relation of the tracks of random terms.
    pub tracks: TrackRelation,
}

impl Default for RoadDefaults {
    fn default() -> Self {
        RoadDefaults { seed: 1, tracks: TrackRelation::Identical }
    }
}

/// One term of a road, fully specified.
#[derive(Debug, Clone)]
pub enum Term {
    /// A sinusoid.
    Sine(SineProfile),
    /// A swept sine.
    Chirp(ChirpProfile),
    /// An ISO 8608 random profile.
    Iso8608 {
        /// PSD.
        psd: Iso8608,
        /// The class, when given by letter.
        class: Option<RoadClass>,
        /// Seed.
        seed: u64,
        /// Tracks.
        tracks: TrackRelation,
        /// Number of sinusoids.
        components: usize,
        /// Fade-in length from the front contact's start, m.
        fade_m: f64,
    },
    /// A bump, pothole or step.
    Obstacle(Obstacle),
    /// A measured CSV profile.
    Measured(PathBuf),
}

impl Term {
    /// Short kind name.
    pub fn kind(&self) -> &'static str {
        match self {
            Term::Sine(_) => "sine",
            Term::Chirp(_) => "chirp",
            Term::Iso8608 { .. } => "iso8608",
            Term::Obstacle(o) => o.shape.name(),
            Term::Measured(_) => "csv",
        }
    }

    /// The term in inline form with every parameter written out.
    pub fn canonical(&self) -> String {
        match self {
            Term::Sine(s) => s.canonical(),
            Term::Chirp(c) => format!(
                "chirp:amplitude={},from={},to={},length={},right_phase={}",
                c.amplitude_m,
                c.from_wavelength_m,
                c.to_wavelength_m,
                c.length_m,
                c.right_phase_rad.to_degrees()
            ),
            Term::Iso8608 { psd, class, seed, tracks, components, fade_m } => {
                let level = match class {
                    Some(c) => format!("{c}"),
                    None => format!("gd={:e}", psd.gd_n0_m3),
                };
                let tracks = match tracks {
                    TrackRelation::Exponential { rho, width_m } => format!("exponential,rho={rho},width={width_m}"),
                    t => t.to_string(),
                };
                format!("iso8608:{level},w={},n_min={},n_max={},seed={seed},tracks={tracks},components={components},fade={fade_m}", psd.waviness, psd.n_min, psd.n_max)
            }
            Term::Obstacle(o) => {
                let h = if o.shape == Shape::Pothole { "depth" } else { "height" };
                format!("{}:{h}={},length={},at={},track={}", o.shape.name(), o.height_m, o.length_m, o.at_m, o.tracks)
            }
            Term::Measured(p) => format!("csv:{}", p.display()),
        }
    }

    /// The profile this term describes.
    pub fn profile(&self) -> Result<Box<dyn Profile>> {
        Ok(match self {
            Term::Sine(s) => Box::new(*s),
            Term::Chirp(c) => Box::new(*c),
            Term::Iso8608 { psd, seed, tracks, components, fade_m, .. } => Box::new(RandomProfile::new(*psd, *seed, *tracks, *components)?.with_start(*fade_m)?),
            Term::Obstacle(o) => Box::new(*o),
            Term::Measured(p) => Box::new(MeasuredProfile::load(p)?),
        })
    }
}

/// A parsed road: its terms, and the text it came from.
#[derive(Debug, Clone)]
pub struct RoadSpec {
    /// What the user wrote.
    pub text: String,
    /// The terms, added together.
    pub terms: Vec<Term>,
}

impl RoadSpec {
    /// The road as one sinusoid at `speed_mps` when it is exactly one sine term (what the
    /// steady response and the paper's sine form take), else `None`.
    pub fn single_sine(&self, speed_mps: f64) -> Option<super::SineSpec> {
        match self.terms.as_slice() {
            [Term::Sine(p)] => Some(p.at_speed(speed_mps)),
            _ => None,
        }
    }
}

const KINDS: &str = "sine, chirp, iso8608, bump, pothole, step, csv";

impl RoadSpec {
    /// Parses an inline spec, or reads a road TOML file when `text` ends in `.toml`.
    pub fn parse(text: &str, defaults: &RoadDefaults) -> Result<RoadSpec> {
        let t = text.trim();
        if t.is_empty() {
            return Err(RoadError::EmptySpec { known: KINDS }.into());
        }
        if t.ends_with(".toml") {
            return RoadSpec::from_file(Path::new(t), defaults);
        }
        let terms = split_terms(t).into_iter().map(|term| parse_term(term, defaults, None)).collect::<std::result::Result<Vec<_>, RoadError>>()?;
        Ok(RoadSpec { text: t.to_string(), terms })
    }

    /// Reads a road TOML file (`[[profile]]` tables).
    pub fn from_file(path: &Path, defaults: &RoadDefaults) -> Result<RoadSpec> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| RoadError::Unreadable { kind: "road", path: name.clone(), reason: e.to_string() })?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| RoadError::RoadFileSyntax { path: name.clone(), message: e.message().trim().to_string() })?;
        if let Some(k) = table.keys().find(|k| *k != "profile") {
            return Err(RoadError::RoadFileTable { path: name, table: k.clone() }.into());
        }
        let Some(toml::Value::Array(items)) = table.get("profile") else {
            return Err(RoadError::NoProfile { path: name }.into());
        };
        let dir = path.parent().map(Path::to_path_buf);
        let mut terms = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let at = |problem: RoadError| RoadError::InProfile { path: name.clone(), index: i + 1, problem: Box::new(problem) };
            let t = item.as_table().ok_or_else(|| at(RoadError::NotATable))?;
            let kind = t.get("kind").and_then(|v| v.as_str()).ok_or_else(|| at(RoadError::NeedsKind { known: KINDS }))?;
            let mut args = Vec::new();
            for (k, v) in t.iter().filter(|(k, _)| *k != "kind") {
                let v = match v {
                    toml::Value::String(s) => s.clone(),
                    toml::Value::Integer(i) => i.to_string(),
                    toml::Value::Float(f) => f.to_string(),
                    other => return Err(at(RoadError::range(k.as_str(), "be a number or text", other)).into()),
                };
                args.push(format!("{k}={v}"));
            }
            let inline = if args.is_empty() { kind.to_string() } else { format!("{kind}:{}", args.join(",")) };
            terms.push(parse_term(&inline, defaults, dir.as_deref()).map_err(at)?);
        }
        if terms.is_empty() {
            return Err(RoadError::NoProfile { path: name }.into());
        }
        Ok(RoadSpec { text: name, terms })
    }

    /// `sine`, `iso8608`, … for one term; `sum` for several.
    pub fn kind(&self) -> &'static str {
        match self.terms.as_slice() {
            [t] => t.kind(),
            _ => "sum",
        }
    }

    /// Every parameter written out, in inline form.
    pub fn canonical(&self) -> String {
        self.terms.iter().map(Term::canonical).collect::<Vec<_>>().join("+")
    }

    /// The ISO 8608 PSDs among the terms (for plots and expected r.m.s.).
    pub fn iso_psds(&self) -> Vec<Iso8608> {
        self.terms.iter().filter_map(|t| if let Term::Iso8608 { psd, .. } = t { Some(*psd) } else { None }).collect()
    }

    /// The whole road as one profile.
    pub fn profile(&self) -> Result<Box<dyn Profile>> {
        let mut parts = self.terms.iter().map(Term::profile).collect::<Result<Vec<_>>>()?;
        Ok(if parts.len() == 1 { parts.remove(0) } else { Box::new(SumProfile::new(parts)) })
    }

    /// The road under `model`'s contacts at `speed_mps` for `duration_s`.
    pub fn road(&self, model: &Model, speed_mps: f64, duration_s: f64) -> Result<ProfileRoad> {
        ProfileRoad::new(model, self.profile()?, speed_mps, duration_s)
    }
}

/// Splits at `+` signs that start a new term (followed by a letter), not those of `1e+3`.
fn split_terms(t: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let b = t.as_bytes();
    for i in 0..b.len() {
        if b[i] == b'+' && b.get(i + 1).is_some_and(|c| c.is_ascii_alphabetic()) && i > 0 && !b[i - 1].eq_ignore_ascii_case(&b'e') {
            out.push(t[start..i].trim());
            start = i + 1;
        }
    }
    out.push(t[start..].trim());
    out
}

/// Parses the value of `--tracks` (or `tracks=` with `rho=`/`width=` beside it).
pub fn parse_tracks(text: &str, rho: Option<f64>, width: Option<f64>) -> Result<TrackRelation> {
    Ok(tracks_relation(text, rho, width)?)
}

/// "tracks: …": a problem with the value of `tracks`.
fn tracks_err(problem: RoadError) -> RoadError {
    RoadError::InParameter { parameter: "tracks", problem: Box::new(problem) }
}

fn tracks_relation(text: &str, rho: Option<f64>, width: Option<f64>) -> std::result::Result<TrackRelation, RoadError> {
    let (name, args) = text.trim().split_once(':').unwrap_or((text.trim(), ""));
    let (mut rho, mut width) = (rho, width);
    for kv in args.split(',').filter(|s| !s.trim().is_empty()) {
        let (k, v) = kv.split_once('=').ok_or_else(|| tracks_err(RoadError::NotKeyValue { given: kv.to_string(), takes: String::new() }))?;
        let x = number(&format!("tracks {}", k.trim()), v)?;
        match k.trim() {
            "rho" => rho = Some(x),
            "width" => width = Some(x),
            other => {
                return Err(tracks_err(RoadError::Unknown {
                    what: "parameter",
                    given: other.to_string(),
                    suggestion: String::new(),
                    known: "exponential coherence takes rho and width".into(),
                }))
            }
        }
    }
    let r = match name.to_ascii_lowercase().as_str() {
        "identical" | "same" => TrackRelation::Identical,
        "independent" => TrackRelation::Independent,
        "exponential" | "coherent" => match (rho, width) {
            (Some(rho), Some(width_m)) => TrackRelation::Exponential { rho, width_m },
            _ => {
                return Err(RoadError::CoherenceIncomplete {
                    missing: [("rho", rho.is_none()), ("width (m)", width.is_none())].iter().filter(|x| x.1).map(|x| x.0).collect::<Vec<_>>().join(" and "),
                })
            }
        },
        _ => {
            return Err(RoadError::Unknown {
                what: "track relation",
                given: name.to_string(),
                suggestion: String::new(),
                known: "known: identical, independent, exponential (with rho and width)".into(),
            })
        }
    };
    r.check()?;
    Ok(r)
}

fn number(what: &str, v: &str) -> std::result::Result<f64, RoadError> {
    v.trim().parse::<f64>().map_err(|_| RoadError::NotANumber { what: what.to_string(), given: v.trim().to_string() })
}

/// Parses one inline term.
fn parse_term(term: &str, defaults: &RoadDefaults, dir: Option<&Path>) -> std::result::Result<Term, RoadError> {
    let (kind, args) = term.split_once(':').unwrap_or((term, ""));
    let kind = kind.trim().to_ascii_lowercase();
    let ctx = |problem: RoadError| RoadError::InTerm { term: term.to_string(), problem: Box::new(problem) };
    // csv takes the rest as a path (which may hold '=' or ',').
    if kind == "csv" || kind == "measured" {
        let p = args.trim().strip_prefix("file=").unwrap_or(args.trim());
        if p.is_empty() {
            return Err(ctx(RoadError::Needs { what: "the profile file, e.g. csv:profile.csv" }));
        }
        let path = match dir {
            Some(d) if Path::new(p).is_relative() => d.join(p),
            _ => PathBuf::from(p),
        };
        return Ok(Term::Measured(path));
    }
    let known: &[&str] = match kind.as_str() {
        "sine" => &["amplitude", "wavelength", "phase", "right_phase"],
        "chirp" => &["amplitude", "from", "to", "length", "right_phase"],
        "iso8608" | "iso" => &["class", "gd", "w", "n_min", "n_max", "seed", "tracks", "rho", "width", "components", "fade"],
        "bump" | "step" => &["height", "length", "at", "track"],
        "pothole" => &["depth", "height", "length", "at", "track"],
        other => {
            return Err(ctx(RoadError::Unknown {
                what: "road kind",
                given: other.to_string(),
                suggestion: crate::names::did_you_mean(other, KINDS.split(", ")),
                known: format!("known kinds: {KINDS}"),
            }));
        }
    };
    let mut kv: Vec<(String, String)> = Vec::new();
    for (i, a) in args.split(',').map(str::trim).filter(|a| !a.is_empty()).enumerate() {
        match a.split_once('=') {
            Some((k, v)) => {
                let k = k.trim().to_string();
                if !known.contains(&k.as_str()) {
                    return Err(ctx(RoadError::Unknown {
                        what: "parameter",
                        suggestion: crate::names::did_you_mean(&k, known.iter().copied()),
                        given: k,
                        known: format!("{kind} takes {}", known.join(", ")),
                    }));
                }
                if kv.iter().any(|(x, _)| *x == k) {
                    return Err(ctx(RoadError::GivenTwice { parameter: k }));
                }
                kv.push((k, v.trim().to_string()));
            }
            // `iso8608:D`: the class may come first without its key.
            None if i == 0 && known.contains(&"class") => kv.push(("class".into(), a.to_string())),
            None => return Err(ctx(RoadError::NotKeyValue { given: a.to_string(), takes: format!("; {kind} takes {}", known.join(", ")) })),
        }
    }
    let get = |k: &str| kv.iter().find(|(x, _)| x == k).map(|(_, v)| v.as_str());
    let num = |k: &str, default: Option<f64>| -> std::result::Result<f64, RoadError> {
        match get(k) {
            Some(v) => number(k, v).map_err(ctx),
            None => default.ok_or_else(|| ctx(RoadError::MissingParameter { parameter: k.to_string(), kind: kind.clone(), takes: known.join(", ") })),
        }
    };
    let t = match kind.as_str() {
        "sine" => {
            let s = SineProfile {
                amplitude_m: num("amplitude", Some(0.025))?,
                wavelength_m: num("wavelength", Some(1.0))?,
                left_phase_rad: num("phase", Some(0.0))?.to_radians(),
                right_phase_rad: (num("phase", Some(0.0))? + num("right_phase", Some(0.0))?).to_radians(),
            };
            s.check().map_err(ctx)?;
            Term::Sine(s)
        }
        "chirp" => {
            let c = ChirpProfile {
                amplitude_m: num("amplitude", None)?,
                from_wavelength_m: num("from", None)?,
                to_wavelength_m: num("to", None)?,
                length_m: num("length", None)?,
                right_phase_rad: num("right_phase", Some(0.0))?.to_radians(),
            };
            c.check().map_err(ctx)?;
            Term::Chirp(c)
        }
        "iso8608" | "iso" => {
            let class = get("class").map(|c| c.parse::<RoadClass>()).transpose().map_err(ctx)?;
            let gd = match (class, get("gd")) {
                (Some(_), Some(_)) => return Err(ctx(RoadError::BothGiven { one: "a class", other: "gd (Gd(n0) in m³)" })),
                (Some(c), None) => c.gd_n0(),
                (None, Some(_)) => num("gd", None)?,
                (None, None) => return Err(ctx(RoadError::Needs { what: "a class (A–H, e.g. iso8608:D) or gd (Gd(n0) in m³, e.g. gd=1.024e-3)" })),
            };
            let base = Iso8608::class(RoadClass::A);
            let psd = Iso8608 { gd_n0_m3: gd, waviness: num("w", Some(2.0))?, n_min: num("n_min", Some(base.n_min))?, n_max: num("n_max", Some(base.n_max))? };
            psd.check().map_err(ctx)?;
            let seed = match get("seed") {
                Some(s) => {
                    s.parse::<u64>().map_err(|_| ctx(RoadError::NotWholeNumber { what: "seed", range: format!(" from 0 to {}", u64::MAX), given: s.to_string() }))?
                }
                None => defaults.seed,
            };
            let rho = get("rho").map(|v| number("rho", v)).transpose().map_err(ctx)?;
            let width = get("width").map(|v| number("width", v)).transpose().map_err(ctx)?;
            let tracks = match get("tracks") {
                Some(t) => tracks_relation(t, rho, width).map_err(ctx)?,
                None if rho.is_some() || width.is_some() => tracks_relation("exponential", rho, width).map_err(ctx)?,
                None => defaults.tracks,
            };
            let components = match get("components") {
                Some(s) => s.parse::<usize>().map_err(|_| ctx(RoadError::NotWholeNumber { what: "components", range: String::new(), given: s.to_string() }))?,
                None => DEFAULT_COMPONENTS,
            };
            if components == 0 || components > 1_000_000 {
                return Err(ctx(RoadError::range("components", "be between 1 and 1000000", components)));
            }
            let fade_m = num("fade", Some(DEFAULT_FADE_M))?;
            if !(fade_m.is_finite() && fade_m >= 0.0) {
                return Err(ctx(RoadError::range("fade", "be finite and not negative", format!("{fade_m} m"))));
            }
            Term::Iso8608 { psd, class, seed, tracks, components, fade_m }
        }
        shape => {
            let shape = match shape {
                "bump" => Shape::Bump,
                "pothole" => Shape::Pothole,
                _ => Shape::Step,
            };
            let height = if shape == Shape::Pothole {
                match (get("depth"), get("height")) {
                    (Some(_), Some(_)) => return Err(ctx(RoadError::BothGiven { one: "depth", other: "height" })),
                    (_, Some(_)) => num("height", None)?.abs(),
                    _ => num("depth", None)?,
                }
            } else {
                num("height", None)?
            };
            let tracks = get("track").map(|t| t.parse::<Tracks>()).transpose().map_err(ctx)?.unwrap_or(Tracks::Both);
            let o = Obstacle { shape, height_m: height, length_m: num("length", None)?, at_m: num("at", None)?, tracks };
            o.check().map_err(ctx)?;
            Term::Obstacle(o)
        }
    };
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_forms_parse_and_round_trip() {
        let d = RoadDefaults::default();
        let s = RoadSpec::parse("iso8608:D,tracks=independent,seed=7+bump:height=0.05,length=0.5,at=10", &d).unwrap();
        assert_eq!(s.terms.len(), 2);
        assert_eq!(s.kind(), "sum");
        let again = RoadSpec::parse(&s.canonical(), &d).unwrap();
        assert_eq!(again.canonical(), s.canonical());
        assert!(RoadSpec::parse("iso8608:gd=1e+3", &d).is_ok(), "1e+3 is a number, not two terms");
        let e = RoadSpec::parse("bump:heigth=0.05,length=1,at=2", &d).unwrap_err().to_string();
        assert!(e.contains("did you mean 'height'"), "{e}");
        let e = RoadSpec::parse("iso8608:D,tracks=exponential,rho=0.5", &d).unwrap_err().to_string();
        assert!(e.contains("missing width"), "{e}");
    }
}
