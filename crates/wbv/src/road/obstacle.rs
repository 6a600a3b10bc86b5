//! Discrete obstacles on a flat road: a half-sine bump, a pothole, a step.
//!
//! Each lies on one or both tracks, starts `at` metres ahead of the front contact's position at
//! t = 0 and spans `length` metres. Shapes are smooth (no jump in height), so the road velocity
//! v·h'(s) the tyre dampers see stays finite:
//! - bump: h = H·sin(πξ), ξ = (s − at)/L ∈ [0, 1] (half sine);
//! - pothole: h = −D·(1 − cos 2πξ)/2 (a haversine dip, depth D at its middle);
//! - step: h = H·(1 − cos πξ)/2 over the ramp length L, then H for good.

use super::profile::{Profile, Tracks};
use super::RoadError;
use crate::error::Result;
use crate::model::Track;
use std::f64::consts::PI;

/// The shape of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Half-sine bump of height H.
    Bump,
    /// Haversine dip of depth D.
    Pothole,
    /// Raised-cosine rise of height H (negative: a step down).
    Step,
}

impl Shape {
    /// The name used in road specs.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Bump => "bump",
            Shape::Pothole => "pothole",
            Shape::Step => "step",
        }
    }
}

/// One obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Shape.
    pub shape: Shape,
    /// Height of a bump or step, depth of a pothole, m.
    pub height_m: f64,
    /// Length along the road, m (for a step, the length of its ramp).
    pub length_m: f64,
    /// Distance of its start ahead of the front contact at t = 0, m.
    pub at_m: f64,
    /// Tracks it lies on.
    pub tracks: Tracks,
}

impl Obstacle {
    /// Checks the numbers, naming the one at fault.
    pub fn check(&self) -> std::result::Result<(), RoadError> {
        let name = self.shape.name();
        let ok_height = match self.shape {
            Shape::Step => self.height_m.is_finite(),
            _ => self.height_m.is_finite() && self.height_m >= 0.0,
        };
        if !ok_height {
            let what = if self.shape == Shape::Pothole { "depth" } else { "height" };
            return Err(RoadError::range(
                format!("{name}: {what}"),
                if self.shape == Shape::Step { "be  finite" } else { "be non-negative and finite" },
                format!("{} m", self.height_m),
            ));
        }
        if !(self.length_m.is_finite() && self.length_m > 0.0) {
            return Err(RoadError::range(format!("{name}: length"), "be positive and finite", format!("{} m", self.length_m)));
        }
        if !(self.at_m.is_finite() && self.at_m >= 0.0) {
            return Err(RoadError::range(format!("{name}: at"), "be finite and not negative (metres ahead of the front contact)", format!("{} m", self.at_m)));
        }
        Ok(())
    }

    /// Height (m) and slope at distance s.
    pub fn at(&self, s: f64) -> (f64, f64) {
        let (h, l) = (self.height_m, self.length_m);
        let xi = (s - self.at_m) / l;
        if xi < 0.0 {
            return (0.0, 0.0);
        }
        if xi > 1.0 {
            return (if self.shape == Shape::Step { h } else { 0.0 }, 0.0);
        }
        match self.shape {
            Shape::Bump => (h * (PI * xi).sin(), h * PI / l * (PI * xi).cos()),
            Shape::Pothole => (-h * (1.0 - (2.0 * PI * xi).cos()) / 2.0, -h * PI / l * (2.0 * PI * xi).sin()),
            Shape::Step => (h * (1.0 - (PI * xi).cos()) / 2.0, h * PI / (2.0 * l) * (PI * xi).sin()),
        }
    }
}

impl Profile for Obstacle {
    fn fill(&mut self, track: Track, s0: f64, ds: f64, h: &mut [f64], slope: &mut [f64]) {
        let on = self.tracks.has(track);
        for (i, (hi, si)) in h.iter_mut().zip(slope.iter_mut()).enumerate() {
            (*hi, *si) = if on { self.at(s0 + i as f64 * ds) } else { (0.0, 0.0) };
        }
    }

    fn describe(&self) -> String {
        let what = if self.shape == Shape::Pothole { "depth" } else { "height" };
        format!(
            "{}: {what} {} m, length {} m, at {} m, on {} track{}",
            self.shape.name(),
            self.height_m,
            self.length_m,
            self.at_m,
            self.tracks,
            if self.tracks == Tracks::Both { "s" } else { "" }
        )
    }

    fn check_span(&self, _s_min: f64, _s_max: f64, front_travel: f64) -> Result<()> {
        let end = self.at_m + self.length_m;
        if end > front_travel {
            return Err(RoadError::ObstacleBeyondRun {
                shape: self.shape.name(),
                at_m: self.at_m,
                length_m: self.length_m,
                end: super::measured::metres(end),
                travel: super::measured::metres(front_travel),
            }
            .into());
        }
        Ok(())
    }
}
