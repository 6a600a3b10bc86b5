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
use crate::error::{Result, WbvError};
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
            return Err(WbvError::Option(format!("empty road spec; known kinds: {KINDS}")));
        }
        if t.ends_with(".toml") {
            return RoadSpec::from_file(Path::new(t), defaults);
        }
        let terms = split_terms(t).into_iter().map(|term| parse_term(term, defaults, None)).collect::<Result<Vec<_>>>()?;
        Ok(RoadSpec { text: t.to_string(), terms })
    }

    /// Reads a road TOML file (`[[profile]]` tables).
    pub fn from_file(path: &Path, defaults: &RoadDefaults) -> Result<RoadSpec> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| WbvError::Option(format!("cannot read road file '{name}': {e}")))?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| WbvError::Option(format!("road file '{name}': {}", e.message().trim())))?;
        if let Some(k) = table.keys().find(|k| *k != "profile") {
            return Err(WbvError::Option(format!("road file '{name}': unknown table '{k}'; a road file holds [[profile]] tables")));
        }
        let Some(toml::Value::Array(items)) = table.get("profile") else {
            return Err(WbvError::Option(format!("road file '{name}': no [[profile]] table")));
        };
        let dir = path.parent().map(Path::to_path_buf);
        let mut terms = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let what = format!("road file '{name}', profile {}", i + 1);
            let t = item.as_table().ok_or_else(|| WbvError::Option(format!("{what}: not a table")))?;
            let kind = t.get("kind").and_then(|v| v.as_str()).ok_or_else(|| WbvError::Option(format!("{what}: needs kind = \"…\" (one of {KINDS})")))?;
            let mut args = Vec::new();
            for (k, v) in t.iter().filter(|(k, _)| *k != "kind") {
                let v = match v {
                    toml::Value::String(s) => s.clone(),
                    toml::Value::Integer(i) => i.to_string(),
                    toml::Value::Float(f) => f.to_string(),
                    other => return Err(WbvError::Option(format!("{what}: {k} must be a number or text, got {other}"))),
                };
                args.push(format!("{k}={v}"));
            }
            let inline = if args.is_empty() { kind.to_string() } else { format!("{kind}:{}", args.join(",")) };
            terms.push(parse_term(&inline, defaults, dir.as_deref()).map_err(|e| WbvError::Option(format!("{what}: {e}")))?);
        }
        if terms.is_empty() {
            return Err(WbvError::Option(format!("road file '{name}': no [[profile]] table")));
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
    let (name, args) = text.trim().split_once(':').unwrap_or((text.trim(), ""));
    let (mut rho, mut width) = (rho, width);
    for kv in args.split(',').filter(|s| !s.trim().is_empty()) {
        let (k, v) = kv.split_once('=').ok_or_else(|| WbvError::Option(format!("tracks: expected key=value, got '{kv}'")))?;
        let x = number(&format!("tracks {}", k.trim()), v)?;
        match k.trim() {
            "rho" => rho = Some(x),
            "width" => width = Some(x),
            other => return Err(WbvError::Option(format!("tracks: unknown parameter '{other}'; exponential coherence takes rho and width"))),
        }
    }
    let r = match name.to_ascii_lowercase().as_str() {
        "identical" | "same" => TrackRelation::Identical,
        "independent" => TrackRelation::Independent,
        "exponential" | "coherent" => match (rho, width) {
            (Some(rho), Some(width_m)) => TrackRelation::Exponential { rho, width_m },
            _ => {
                return Err(WbvError::Option(format!(
                    "tracks=exponential needs both parameters of its coherence γ(n) = exp(−rho·n·width): missing {}",
                    [("rho", rho.is_none()), ("width (m)", width.is_none())].iter().filter(|x| x.1).map(|x| x.0).collect::<Vec<_>>().join(" and ")
                )))
            }
        },
        _ => return Err(WbvError::Option(format!("unknown track relation '{name}'; known: identical, independent, exponential (with rho and width)"))),
    };
    r.check()?;
    Ok(r)
}

fn number(what: &str, v: &str) -> Result<f64> {
    v.trim().parse::<f64>().map_err(|_| WbvError::Option(format!("{what}: '{}' is not a number", v.trim())))
}

/// Parses one inline term.
fn parse_term(term: &str, defaults: &RoadDefaults, dir: Option<&Path>) -> Result<Term> {
    let (kind, args) = term.split_once(':').unwrap_or((term, ""));
    let kind = kind.trim().to_ascii_lowercase();
    let ctx = |m: String| WbvError::Option(format!("road '{term}': {m}"));
    // csv takes the rest as a path (which may hold '=' or ',').
    if kind == "csv" || kind == "measured" {
        let p = args.trim().strip_prefix("file=").unwrap_or(args.trim());
        if p.is_empty() {
            return Err(ctx("give the profile file, e.g. csv:profile.csv".into()));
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
            return Err(ctx(format!("unknown road kind '{other}'{}; known kinds: {KINDS}", crate::names::did_you_mean(other, KINDS.split(", ")))));
        }
    };
    let mut kv: Vec<(String, String)> = Vec::new();
    for (i, a) in args.split(',').map(str::trim).filter(|a| !a.is_empty()).enumerate() {
        match a.split_once('=') {
            Some((k, v)) => {
                let k = k.trim().to_string();
                if !known.contains(&k.as_str()) {
                    return Err(ctx(format!("unknown parameter '{k}'{}; {kind} takes {}", crate::names::did_you_mean(&k, known.iter().copied()), known.join(", "))));
                }
                if kv.iter().any(|(x, _)| *x == k) {
                    return Err(ctx(format!("parameter '{k}' is given twice")));
                }
                kv.push((k, v.trim().to_string()));
            }
            // `iso8608:D`: the class may come first without its key.
            None if i == 0 && known.contains(&"class") => kv.push(("class".into(), a.to_string())),
            None => return Err(ctx(format!("expected key=value, got '{a}'; {kind} takes {}", known.join(", ")))),
        }
    }
    let get = |k: &str| kv.iter().find(|(x, _)| x == k).map(|(_, v)| v.as_str());
    let num = |k: &str, default: Option<f64>| -> Result<f64> {
        match get(k) {
            Some(v) => number(k, v).map_err(|e| ctx(e.to_string())),
            None => default.ok_or_else(|| ctx(format!("missing parameter '{k}'; {kind} takes {}", known.join(", ")))),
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
            s.check().map_err(|e| ctx(e.to_string()))?;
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
            c.check().map_err(|e| ctx(e.to_string()))?;
            Term::Chirp(c)
        }
        "iso8608" | "iso" => {
            let class = get("class").map(|c| c.parse::<RoadClass>()).transpose().map_err(|e| ctx(e.to_string()))?;
            let gd = match (class, get("gd")) {
                (Some(_), Some(_)) => return Err(ctx("give a class or gd (Gd(n0) in m³), not both".into())),
                (Some(c), None) => c.gd_n0(),
                (None, Some(_)) => num("gd", None)?,
                (None, None) => return Err(ctx("give a class (A–H, e.g. iso8608:D) or gd (Gd(n0) in m³, e.g. gd=1.024e-3)".into())),
            };
            let base = Iso8608::class(RoadClass::A);
            let psd = Iso8608 { gd_n0_m3: gd, waviness: num("w", Some(2.0))?, n_min: num("n_min", Some(base.n_min))?, n_max: num("n_max", Some(base.n_max))? };
            psd.check().map_err(|e| ctx(e.to_string()))?;
            let seed = match get("seed") {
                Some(s) => s.parse::<u64>().map_err(|_| ctx(format!("seed must be a whole number from 0 to {}, got '{s}'", u64::MAX)))?,
                None => defaults.seed,
            };
            let rho = get("rho").map(|v| number("rho", v)).transpose().map_err(|e| ctx(e.to_string()))?;
            let width = get("width").map(|v| number("width", v)).transpose().map_err(|e| ctx(e.to_string()))?;
            let tracks = match get("tracks") {
                Some(t) => parse_tracks(t, rho, width).map_err(|e| ctx(e.to_string()))?,
                None if rho.is_some() || width.is_some() => parse_tracks("exponential", rho, width).map_err(|e| ctx(e.to_string()))?,
                None => defaults.tracks,
            };
            let components = match get("components") {
                Some(s) => s.parse::<usize>().map_err(|_| ctx(format!("components must be a whole number, got '{s}'")))?,
                None => DEFAULT_COMPONENTS,
            };
            if components == 0 || components > 1_000_000 {
                return Err(ctx(format!("components must be between 1 and 1000000, got {components}")));
            }
            let fade_m = num("fade", Some(DEFAULT_FADE_M))?;
            if !(fade_m.is_finite() && fade_m >= 0.0) {
                return Err(ctx(format!("fade must be finite and not negative, got {fade_m} m")));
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
                    (Some(_), Some(_)) => return Err(ctx("give depth or height, not both".into())),
                    (_, Some(_)) => num("height", None)?.abs(),
                    _ => num("depth", None)?,
                }
            } else {
                num("height", None)?
            };
            let tracks = get("track").map(|t| t.parse::<Tracks>()).transpose().map_err(|e| ctx(e.to_string()))?.unwrap_or(Tracks::Both);
            let o = Obstacle { shape, height_m: height, length_m: num("length", None)?, at_m: num("at", None)?, tracks };
            o.check().map_err(|e| ctx(e.to_string()))?;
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
