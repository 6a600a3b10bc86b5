//! Roads: what each contact's lower end does in time, u(t) in m and u̇(t) in m/s.
//!
//! A road is a profile along the distance travelled, per track, traversed at constant speed.
//! A contact at longitudinal position x runs over the profile (x_front − x)/v later than the
//! foremost contact, so the wheelbase delay follows from the speed.
//!
//! The default road is [`SineRoad`] (the paper's form); every other road is a [`Profile`]
//! (sine, chirp, ISO 8608 random, obstacles, measured, or a sum) under a [`ProfileRoad`],
//! usually built from a [`RoadSpec`] string.

pub mod chirp;
mod error;
pub mod iso8608;
pub mod measured;
pub mod obstacle;
pub mod profile;
pub mod random;
mod sine;
pub mod spec;
pub mod spectrum;

pub use error::{RoadError, RowProblem};
pub use profile::{Profile, ProfileRoad, SumProfile, Tracks};
pub use random::{RandomProfile, TrackRelation};
pub use sine::{SineProfile, SineRoad, SineSpec};
pub use spec::{RoadDefaults, RoadSpec, Term};

use crate::error::Result;
use crate::model::Model;

/// Road displacement and velocity at every contact, generated block by block so that long
/// runs never hold the whole input.
pub trait RoadInput {
    /// Number of contacts this input drives (must equal the model's).
    fn contacts(&self) -> usize;

    /// Fills `u[j·len + i]` (m) and `udot[j·len + i]` (m/s) for contact j at t = (k0 + i)·dt.
    fn fill(&mut self, k0: usize, dt: f64, len: usize, u: &mut [f64], udot: &mut [f64]);

    /// One line for people: what the road is, with units.
    fn describe(&self) -> String;
}

/// Delay of each contact behind the foremost one, s: (x_max − x)/v, or the contact's explicit
/// `delay`.
pub fn contact_delays(model: &Model, speed_mps: f64) -> Result<Vec<f64>> {
    let placed: Vec<f64> = model.contacts.iter().filter_map(|c| c.x).collect();
    if !placed.is_empty() && (!speed_mps.is_finite() || speed_mps <= 0.0) {
        return Err(RoadError::range("speed", "be positive and finite", format!("{speed_mps} m/s")).into());
    }
    let front = placed.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    Ok(model
        .contacts
        .iter()
        .map(|c| match (c.x, c.delay) {
            (Some(x), _) => (front - x) / speed_mps,
            (None, Some(d)) => d,
            (None, None) => 0.0,
        })
        .collect())
}
