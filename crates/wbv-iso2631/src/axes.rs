//! Axes, positions and the weighting and k factor of each (ISO 2631-1 Tables 1, 2 and §7–8),
//! and the vibration total value a_v.

use crate::error::Iso2631Error;
use crate::weighting::Weighting;
use std::fmt;
use std::str::FromStr;

/// A measurement axis: translations x, y, z (m/s²) and rotations rx, ry, rz (rad/s²).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Fore-and-aft (back to chest), m/s².
    X,
    /// Lateral (right to left), m/s².
    Y,
    /// Vertical (buttocks to head), m/s².
    Z,
    /// Roll, rad/s².
    Rx,
    /// Pitch, rad/s².
    Ry,
    /// Yaw, rad/s².
    Rz,
}

impl Axis {
    /// All axes.
    pub const ALL: [Axis; 6] = [Axis::X, Axis::Y, Axis::Z, Axis::Rx, Axis::Ry, Axis::Rz];
    /// Lower-case name ("x", "rz").
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
            Axis::Rx => "rx",
            Axis::Ry => "ry",
            Axis::Rz => "rz",
        }
    }
    /// True for rx, ry, rz, whose signals are in rad/s².
    pub fn is_rotational(self) -> bool {
        matches!(self, Axis::Rx | Axis::Ry | Axis::Rz)
    }
    /// The unit of the axis's acceleration.
    pub fn unit(self) -> &'static str {
        if self.is_rotational() {
            "rad/s²"
        } else {
            "m/s²"
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Axis {
    type Err = Iso2631Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Axis::ALL
            .iter()
            .copied()
            .find(|a| a.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| Iso2631Error::UnknownAxis { name: s.to_string(), known: Axis::ALL.iter().map(|a| a.name()).collect::<Vec<_>>().join(", ") })
    }
}

/// Where the vibration enters the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Position {
    /// Seated, on the seat surface (translations and rotations).
    Seat,
    /// Seated, at the backrest.
    SeatBack,
    /// Seated, at the feet.
    Feet,
    /// Standing, at the floor.
    Standing,
    /// Recumbent, under the pelvis (z is vertical in the vehicle frame).
    Recumbent,
    /// Recumbent, under the head (vertical only).
    RecumbentHead,
}

impl Position {
    /// All positions.
    pub const ALL: [Position; 6] = [Position::Seat, Position::SeatBack, Position::Feet, Position::Standing, Position::Recumbent, Position::RecumbentHead];
    /// Name as accepted by [`FromStr`] ("seat", "seat-back").
    pub fn name(self) -> &'static str {
        match self {
            Position::Seat => "seat",
            Position::SeatBack => "seat-back",
            Position::Feet => "feet",
            Position::Standing => "standing",
            Position::Recumbent => "recumbent",
            Position::RecumbentHead => "recumbent-head",
        }
    }
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Position {
    type Err = Iso2631Error;
    /// Case-insensitive; '_' and ' ' are accepted for '-'.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase().replace(['_', ' '], "-");
        let t = if t == "seatback" { "seat-back".to_string() } else { t };
        Position::ALL
            .iter()
            .copied()
            .find(|p| p.name() == t)
            .ok_or_else(|| Iso2631Error::UnknownPosition { name: s.to_string(), known: Position::ALL.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ") })
    }
}

/// What the evaluation is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Purpose {
    /// Health (ISO 2631-1 §7, Annex B): seated persons only.
    Health,
    /// Comfort (ISO 2631-1 §8, Annex C).
    Comfort,
}

impl fmt::Display for Purpose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Purpose::Health => "health",
            Purpose::Comfort => "comfort",
        })
    }
}

impl FromStr for Purpose {
    type Err = Iso2631Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "health" => Ok(Purpose::Health),
            "comfort" => Ok(Purpose::Comfort),
            _ => Err(Iso2631Error::invalid("purpose", format!("'{s}'; valid: health, comfort"))),
        }
    }
}

/// The weighting and multiplying factor k of `axis` at `position` for `purpose`
/// (ISO 2631-1 §7.2.3 and §8.2.2, Table 1):
///
/// | position | purpose | x | y | z | rx | ry | rz |
/// |---|---|---|---|---|---|---|---|
/// | seat | health | Wd 1.4 | Wd 1.4 | Wk 1 | – | – | – |
/// | seat | comfort | Wd 1 | Wd 1 | Wk 1 | We 0.63 m/rad | We 0.4 m/rad | We 0.2 m/rad |
/// | seat-back | comfort | Wc 0.8 | Wd 0.5 | Wd 0.4 | – | – | – |
/// | feet | comfort | Wk 0.25 | Wk 0.25 | Wk 0.4 | – | – | – |
/// | standing | comfort | Wd 1 | Wd 1 | Wk 1 | – | – | – |
/// | recumbent (pelvis) | comfort | Wd 1 | Wd 1 | Wk 1 | – | – | – |
/// | recumbent-head | comfort | – | – | Wj 1 | – | – | – |
///
/// The rotational k factors have the unit m/rad: k·a_w turns rad/s² into m/s² for the total
/// value. Health guidance (Annex B) is for seated persons, so health is defined on the seat
/// only; the standard gives no health guidance for standing or recumbent persons.
pub fn axis_weighting(position: Position, axis: Axis, purpose: Purpose) -> Result<(Weighting, f64), Iso2631Error> {
    use Axis::*;
    use Weighting::*;
    let r = match (position, purpose, axis) {
        (Position::Seat, Purpose::Health, X | Y) => Some((Wd, 1.4)),
        (Position::Seat, Purpose::Health, Z) => Some((Wk, 1.0)),
        (Position::Seat, Purpose::Comfort, X | Y) => Some((Wd, 1.0)),
        (Position::Seat, Purpose::Comfort, Z) => Some((Wk, 1.0)),
        (Position::Seat, Purpose::Comfort, Rx) => Some((We, 0.63)),
        (Position::Seat, Purpose::Comfort, Ry) => Some((We, 0.4)),
        (Position::Seat, Purpose::Comfort, Rz) => Some((We, 0.2)),
        (Position::SeatBack, Purpose::Comfort, X) => Some((Wc, 0.8)),
        (Position::SeatBack, Purpose::Comfort, Y) => Some((Wd, 0.5)),
        (Position::SeatBack, Purpose::Comfort, Z) => Some((Wd, 0.4)),
        (Position::Feet, Purpose::Comfort, X | Y) => Some((Wk, 0.25)),
        (Position::Feet, Purpose::Comfort, Z) => Some((Wk, 0.4)),
        (Position::Standing | Position::Recumbent, Purpose::Comfort, X | Y) => Some((Wd, 1.0)),
        (Position::Standing | Position::Recumbent, Purpose::Comfort, Z) => Some((Wk, 1.0)),
        (Position::RecumbentHead, Purpose::Comfort, Z) => Some((Wj, 1.0)),
        _ => None,
    };
    r.ok_or_else(|| {
        let reason = match (position, purpose) {
            (Position::Seat, Purpose::Health) => "health guidance uses the translational axes x, y, z of the seat surface".to_string(),
            (_, Purpose::Health) => "health guidance (Annex B) is given for seated persons on the seat surface only".to_string(),
            (Position::RecumbentHead, _) => "only the vertical (z) axis is weighted under the head".to_string(),
            _ => "rotational axes are weighted on the seat surface only".to_string(),
        };
        Iso2631Error::UndefinedAxis { position: position.to_string(), axis: axis.to_string(), purpose: purpose.to_string(), reason }
    })
}

/// Vibration total value a_v = √(Σ (k_i a_wi)²), m/s², from (k, a_w) pairs.
pub fn vibration_total_value(components: &[(f64, f64)]) -> f64 {
    components.iter().map(|(k, a)| (k * a) * (k * a)).sum::<f64>().sqrt()
}
