//! Roads as profiles along the distance travelled, one per track, traversed at constant speed.
//!
//! A [`Profile`] gives the height h(s) (m) and slope dh/ds of a track at distance s (m). A
//! [`ProfileRoad`] turns it into contact inputs: contact j stands at s_j(t) = v·t − (x_front −
//! x_j) (or v·(t − delay_j)), so u_j(t) = h(s_j(t)) and u̇_j = v·h'(s_j). Because a track is a
//! function of distance only, a rear contact sees exactly what the front contact of its track
//! saw, (x_front − x_j)/v later.
//!
//! Distance origin: at t = 0 the foremost contact stands at s = 0 and the others behind it at
//! negative s. Obstacles are placed by their distance ahead of the front contact at t = 0.

use super::RoadError;
use super::{contact_delays, RoadInput};
use crate::error::Result;
use crate::model::{Model, Track};

/// A road profile along distance, per track.
pub trait Profile: Send {
    /// Fills `h[i]` (m) and `slope[i]` (dh/ds, m/m) of `track` at s = s0 + i·ds (m).
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]);

    /// One line for people, with units.
    fn describe(&self) -> String;

    /// Checks that the profile can serve contacts on `[s_min, s_max]` m of distance, where
    /// `front_travel` (m) is the distance the front contact covers in the run. The message
    /// names what is too short or out of reach.
    fn check_span(&self, _s_min: f64, _s_max: f64, _front_travel: f64) -> Result<()> {
        Ok(())
    }

    /// Tells the profile where the rearmost contact stands at t = 0 (m, ≤ 0), for profiles
    /// that begin there (a measured file). Others ignore it.
    fn place(&mut self, _s_min: f64) {}
}

/// Several profiles superposed (heights and slopes add): a sum of sines, or a random field
/// with a bump on it.
pub struct SumProfile {
    parts: Vec<Box<dyn Profile>>,
    scratch: (Vec<f64>, Vec<f64>),
}

impl SumProfile {
    /// The sum of `parts` (at least one).
    pub fn new(parts: Vec<Box<dyn Profile>>) -> SumProfile {
        SumProfile { parts, scratch: (Vec::new(), Vec::new()) }
    }
}

impl Profile for SumProfile {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        h.fill(0.0);
        slope.fill(0.0);
        let (th, ts) = &mut self.scratch;
        th.resize(h.len(), 0.0);
        ts.resize(h.len(), 0.0);
        for p in &mut self.parts {
            p.fill(track, s0, ds, th, ts);
            for i in 0..h.len() {
                h[i] += th[i];
                slope[i] += ts[i];
            }
        }
    }

    fn describe(&self) -> String {
        self.parts.iter().map(|p| p.describe()).collect::<Vec<_>>().join(" + ")
    }

    fn check_span(&self, s_min: f64, s_max: f64, front_travel: f64) -> Result<()> {
        self.parts.iter().try_for_each(|p| p.check_span(s_min, s_max, front_travel))
    }

    fn place(&mut self, s_min: f64) {
        self.parts.iter_mut().for_each(|p| p.place(s_min));
    }
}

/// A profile driven over at constant speed by a model's contacts: the [`RoadInput`] of every
/// road but wbv's default sine.
pub struct ProfileRoad {
    profile: Box<dyn Profile>,
    speed_mps: f64,
    /// Distance of each contact at t = 0, m (0 for the foremost, negative behind it).
    start_m: Vec<f64>,
    tracks: Vec<Track>,
    description: String,
}

impl ProfileRoad {
    /// Places `model`'s contacts on `profile` at `speed_mps` for a run of `duration_s`, after
    /// checking that the profile covers every distance the contacts will reach.
    pub fn new(model: &Model, mut profile: Box<dyn Profile>, speed_mps: f64, duration_s: f64) -> Result<ProfileRoad> {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(RoadError::range("speed", "be positive and finite", format!("{speed_mps} m/s")).into());
        }
        if model.contacts.is_empty() {
            return Err(RoadError::NoContact.into());
        }
        let delays = contact_delays(model, speed_mps)?;
        let start_m: Vec<f64> = delays.iter().map(|d| -speed_mps * d).collect();
        let travel = speed_mps * duration_s.max(0.0);
        let s_min = start_m.iter().cloned().fold(0.0, f64::min);
        profile.place(s_min);
        profile.check_span(s_min, travel, travel)?;
        let description = format!("{} at {speed_mps} m/s", profile.describe());
        Ok(ProfileRoad { profile, speed_mps, start_m, tracks: model.contacts.iter().map(|c| c.track).collect(), description })
    }

    /// Forward speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Distance of each contact at t = 0, m.
    pub fn start_m(&self) -> &[f64] {
        &self.start_m
    }
}

impl RoadInput for ProfileRoad {
    fn contacts(&self) -> usize {
        self.start_m.len()
    }

    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]) {
        let v = self.speed_mps;
        for j in 0..self.start_m.len() {
            // s from the sample index, not by accumulation, so that blocks join exactly.
            let s0 = self.start_m[j] + v * (k0 as f64 * dt);
            let (uj, vj) = (&mut u[j * len..(j + 1) * len], &mut udot[j * len..(j + 1) * len]);
            self.profile.fill(self.tracks[j], s0, v * dt, uj, vj);
            for x in vj.iter_mut() {
                *x *= v;
            }
        }
    }

    fn describe(&self) -> String {
        self.description.clone()
    }
}

/// Which tracks an obstacle lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tracks {
    /// Left track only.
    Left,
    /// Right track only.
    Right,
    /// Both tracks.
    Both,
}

impl Tracks {
    /// Whether `track` is among these.
    pub fn has(self, track: Track) -> bool {
        matches!((self, track), (Tracks::Both, _) | (Tracks::Left, Track::Left) | (Tracks::Right, Track::Right))
    }
}

impl std::str::FromStr for Tracks {
    type Err = RoadError;
    fn from_str(s: &str) -> std::result::Result<Tracks, RoadError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "left" => Ok(Tracks::Left),
            "right" => Ok(Tracks::Right),
            "both" => Ok(Tracks::Both),
            _ => Err(RoadError::Unknown { what: "track", given: s.to_string(), suggestion: String::new(), known: "known: left, right, both".into() }),
        }
    }
}

impl std::fmt::Display for Tracks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Tracks::Left => "left",
            Tracks::Right => "right",
            Tracks::Both => "both",
        })
    }
}
