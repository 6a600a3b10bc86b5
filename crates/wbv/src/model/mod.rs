//! A model described as data: bodies, road contacts and the links (spring ∥ damper) between them.
//!
//! The [`Model`] is the one type every analysis starts from; [`crate::assembly`] turns it into
//! matrices. Models are read from TOML ([`file`]), may be presets ([`crate::presets`]), and any
//! number in them can be overridden by path ([`overrides`]). A model can also be put together
//! from parts, a vehicle, a seat and an occupant, each an ordinary model ([`parts`]); the
//! result is one ordinary [`Model`]. [`statics`] gives the deflections under gravity.

pub mod file;
pub mod number;
pub mod overrides;
pub mod parts;
pub mod statics;
mod validate;

pub use file::{load_model, parse_model, parse_model_with, ModelSource};
pub use parts::{Mount, Parts, Swaps};
pub use statics::{static_deflection, static_link_deflections, Statics, StaticsError, STANDARD_GRAVITY};

use serde::{Deserialize, Serialize};

/// A point on a body, measured from its centre of gravity in ISO 8855 axes (x forward, y left,
/// z up), m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// Longitudinal offset from the body's centre of gravity, m (forward positive).
    #[serde(default)]
    pub x: f64,
    /// Lateral offset from the body's centre of gravity, m (left positive).
    #[serde(default)]
    pub y: f64,
    /// Height above the body's centre of gravity, m (up positive). It matters to links along x
    /// (with pitch) and y (with roll), and to the seat surface's fore-aft and lateral motion.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub z: f64,
}

pub(crate) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A direction along the vehicle's axes (ISO 8855: x forward, y left, z up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Fore-aft, forward positive.
    X,
    /// Lateral, left positive.
    Y,
    /// Vertical, up positive (the default of a link).
    #[default]
    Z,
}

impl Direction {
    /// The letter: `x`, `y` or `z`.
    pub fn letter(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Z => "z",
        }
    }

    fn is_z(&self) -> bool {
        *self == Direction::Z
    }
}

/// A rigid body: heave always; pitch, roll and yaw when their inertias are given; surge and sway
/// when asked for. Its small motion moves a point r of it by t + ω × r (t = surge, sway, heave;
/// ω = roll, pitch, yaw about x, y, z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Unique name; also the name of its heave degree of freedom.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Pitch inertia about the y axis through the centre of gravity, kg·m²; adds a pitch DOF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_inertia: Option<f64>,
    /// Roll inertia about the x axis through the centre of gravity, kg·m²; adds a roll DOF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_inertia: Option<f64>,
    /// Yaw inertia about the z axis through the centre of gravity, kg·m²; adds a yaw DOF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_inertia: Option<f64>,
    /// Whether the body moves fore-aft (a surge DOF along x, its mass as inertia).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub surge: bool,
    /// Whether the body moves sideways (a sway DOF along y, its mass as inertia).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub sway: bool,
    /// Symbol of the mass in printed equations (e.g. `m_h`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symbol: Option<String>,
    /// Symbol of the heave coordinate in printed equations (e.g. `y1`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coordinate: Option<String>,
    /// Free text: where the numbers come from, which are assumptions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// Which wheel track a road contact runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Track {
    /// Left track (y > 0).
    Left,
    /// Right track (y < 0).
    Right,
}

impl std::fmt::Display for Track {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Track::Left => "left",
            Track::Right => "right",
        })
    }
}

/// A point where the road displaces the lower end of a link (a tyre's footprint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Unique name (e.g. `front`, `rear_left`).
    pub name: String,
    /// Longitudinal position on the vehicle, m (forward positive). The contact furthest forward
    /// meets the road first; the others are delayed by their distance behind it over the speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Explicit delay behind the first contact, s (instead of `x`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay: Option<f64>,
    /// Track the contact runs on; a half car's contacts run on the left track by convention.
    #[serde(default = "default_track")]
    pub track: Track,
    /// Symbol of the road input in printed equations (e.g. `u_f`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symbol: Option<String>,
}

fn default_track() -> Track {
    Track::Left
}

/// A spring and a damper in parallel between a point of an upper body and a point of a lower
/// body or a road contact, acting along `axis`. Deflection is the upper point's displacement
/// minus the lower's along that axis, m: δ = e·(t + ω × r) at the upper end minus the same at the
/// lower end (the road moves a contact vertically only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Unique name; defaults to `upper-lower`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Name of the body at the upper end.
    pub upper: String,
    /// Name of the body or road contact at the lower end.
    pub lower: String,
    /// Attachment on the upper body, from its centre of gravity, m.
    #[serde(default, skip_serializing_if = "is_origin")]
    pub upper_at: Point,
    /// Attachment on the lower body, from its centre of gravity, m (ignored for a contact).
    #[serde(default, skip_serializing_if = "is_origin")]
    pub lower_at: Point,
    /// Direction the link acts along: `z` (the default), `x` or `y`. A lateral tyre link at the
    /// contact patch, below the centre of gravity, gives a body its roll centre.
    #[serde(default, skip_serializing_if = "Direction::is_z")]
    pub axis: Direction,
    /// Stiffness, N/m.
    pub k: f64,
    /// Viscous damping, N·s/m.
    #[serde(default)]
    pub c: f64,
    /// Symbol of the stiffness in printed equations (e.g. `k_h`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_symbol: Option<String>,
    /// Symbol of the damping in printed equations (e.g. `C_h`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_symbol: Option<String>,
    /// Free text: where the numbers come from, which are assumptions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// How the link bears load: `bilateral` (the default: it pushes and pulls) or
    /// `unilateral` (a tyre on the road: its total force, static preload plus dynamic, can
    /// only push; when it would pull it carries nothing and the wheel flies). Only for a link
    /// whose lower end is a road contact. Linear analyses ignore it (they linearise about the
    /// static equilibrium, where every tyre pushes); `--nonlinear` runs honour it.
    #[serde(default, skip_serializing_if = "LinkContact::is_bilateral")]
    pub contact: LinkContact,
    /// End-stops: free travel in each direction, then a stiff bumper (a seat suspension's
    /// stroke). Linear analyses ignore them except to say when their answer leaves the stroke.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stops: Option<Stops>,
}

/// How a link bears load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LinkContact {
    /// Pushes and pulls (a linear spring and damper).
    #[default]
    Bilateral,
    /// Can only push: its total force (static preload + k·δ + c·δ̇) is never tensile.
    Unilateral,
}

impl LinkContact {
    /// Whether this is the default, [`LinkContact::Bilateral`].
    pub fn is_bilateral(&self) -> bool {
        *self == LinkContact::Bilateral
    }
}

/// Where a link's end-stop travels are measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StopsFrom {
    /// From the static equilibrium under gravity (the default): the equilibrium is mid-stroke
    /// by construction.
    #[default]
    Equilibrium,
    /// From the link's unloaded length (deflection zero): the static equilibrium must then lie
    /// strictly inside the stroke, which wbv checks.
    Unloaded,
}

impl StopsFrom {
    fn is_default(&self) -> bool {
        *self == StopsFrom::Equilibrium
    }
}

/// End-stops of a link: `stops = { extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0 }`.
/// Beyond the free travel the bumper, a spring `k` and damper `c` in parallel with the link,
/// pushes back (it never pulls: it leaves the link when its force would turn round).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stops {
    /// Free travel in extension (upper end moving away from the lower), m, positive; none: no
    /// extension stop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extension: Option<f64>,
    /// Free travel in compression, m, positive; none: no compression stop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compression: Option<f64>,
    /// Bumper stiffness, N/m (positive).
    pub k: f64,
    /// Bumper damping, N·s/m (default 0).
    #[serde(default)]
    pub c: f64,
    /// Where the travels are measured from: `equilibrium` (default) or `unloaded`.
    #[serde(default, skip_serializing_if = "StopsFrom::is_default")]
    pub from: StopsFrom,
}

impl Stops {
    /// The whole stroke (extension + compression travel), m; infinite when a side has no stop.
    pub fn stroke(&self) -> f64 {
        match (self.extension, self.compression) {
            (Some(e), Some(c)) => e + c,
            _ => f64::INFINITY,
        }
    }

    /// The stops as dynamic deflections from the static equilibrium, m: (extension stop at
    /// +e, compression stop at −c), given the link's static deflection `static_deflection` (m,
    /// negative when compressed). Travels measured from the unloaded length move by it.
    pub fn from_equilibrium(&self, static_deflection: f64) -> (Option<f64>, Option<f64>) {
        let shift = match self.from {
            StopsFrom::Equilibrium => 0.0,
            StopsFrom::Unloaded => static_deflection,
        };
        (self.extension.map(|e| e - shift), self.compression.map(|c| c + shift))
    }
}

fn is_origin(p: &Point) -> bool {
    p.x == 0.0 && p.y == 0.0 && p.z == 0.0
}

impl Link {
    /// The link's name: the explicit one, or `upper-lower`.
    pub fn name(&self) -> String {
        self.name.clone().unwrap_or_else(|| format!("{}-{}", self.upper, self.lower))
    }
}

/// Descriptive header of a model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelInfo {
    /// Short name (a preset's name).
    #[serde(default)]
    pub name: String,
    /// One-paragraph description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Statements a user must know: sources, corrections, assumptions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// Name of the body the occupant sits on, whose acceleration is judged by ISO 2631 (Wk).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat: Option<String>,
    /// For a vehicle part: where a seat is mounted by default (a body and a point on it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mount: Option<Mount>,
    /// For a part: when mounted, fix its one body rigidly to the body below it (its mass and
    /// inertias are added to that body and its links to its base contact are dropped), instead
    /// of attaching it through those links. Standalone, the links are used as written.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub rigid_mount: bool,
    /// Where the occupant sits, on the body the seat is mounted on (from its centre of gravity,
    /// with its height), when it is not the seat link's lower attachment point: the seat
    /// surface's fore-aft and lateral motion is that point's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat_point: Option<SeatPoint>,
    /// What the seat's x, y and z accelerations are: `accelerometer` (the default: what a
    /// seat-pad accelerometer reads, its axes tilting with the seat so that it also senses the
    /// tilt of gravity, −g·θ in x and +g·φ in y) or `inertial` (the acceleration alone).
    #[serde(default, skip_serializing_if = "SeatAxes::is_accelerometer")]
    pub seat_axes: SeatAxes,
}

/// An explicit seat point: a body and a point on it, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatPoint {
    /// The vehicle body the seat stands on.
    pub body: String,
    /// Longitudinal position from its centre of gravity, m.
    #[serde(default)]
    pub x: f64,
    /// Lateral position, m.
    #[serde(default)]
    pub y: f64,
    /// Height above its centre of gravity, m.
    #[serde(default)]
    pub z: f64,
}

/// What the seat's three accelerations measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SeatAxes {
    /// A seat-pad accelerometer: the inertial acceleration plus the tilt of gravity in its
    /// tilting axes (−g·θ in x, +g·φ in y for small angles; docs/models.md §9).
    #[default]
    Accelerometer,
    /// The inertial acceleration alone, in the vehicle's axes.
    Inertial,
}

impl SeatAxes {
    fn is_accelerometer(&self) -> bool {
        *self == SeatAxes::Accelerometer
    }
}

/// A validated lumped-parameter model: every name unique, every reference resolved, every
/// number physical. Build one with [`parse_model`] or [`load_model`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Name, description and notes.
    #[serde(default)]
    pub model: ModelInfo,
    /// Rigid bodies.
    #[serde(default, rename = "body")]
    pub bodies: Vec<Body>,
    /// Road contacts.
    #[serde(default, rename = "contact")]
    pub contacts: Vec<Contact>,
    /// Spring–damper links.
    #[serde(default, rename = "link")]
    pub links: Vec<Link>,
}

/// What a link's lower end is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LowerEnd {
    /// A body, by index into [`Model::bodies`].
    Body(usize),
    /// A road contact, by index into [`Model::contacts`].
    Contact(usize),
}

impl Model {
    /// Index of the body with this name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the contact with this name.
    pub fn contact_index(&self, name: &str) -> Option<usize> {
        self.contacts.iter().position(|c| c.name == name)
    }

    /// What the lower end of `link` is attached to (valid models always resolve).
    pub fn lower_end(&self, link: &Link) -> Option<LowerEnd> {
        self.body_index(&link.lower).map(LowerEnd::Body).or_else(|| self.contact_index(&link.lower).map(LowerEnd::Contact))
    }

    /// The body judged by ISO 2631 as the seat surface: `model.seat`, else a body named `seat`.
    pub fn seat_body(&self) -> Option<&str> {
        match &self.model.seat {
            Some(s) => Some(s.as_str()),
            None => self.bodies.iter().find(|b| b.name == "seat").map(|b| b.name.as_str()),
        }
    }

    /// The bodies resting on `body`, directly or through others (each link's upper body,
    /// followed upward from `body`), in the order reached: for the seat, its occupant.
    pub fn bodies_above(&self, body: &str) -> Vec<String> {
        self.linked_from(body, |l| (l.lower.as_str(), Some(l.upper.as_str())))
    }

    /// The bodies `body` rests on, directly or through others (each link's lower end where it
    /// is a body, followed downward), its own supports first: for the seat, the vehicle under it.
    pub fn bodies_below(&self, body: &str) -> Vec<String> {
        self.linked_from(body, |l| (l.upper.as_str(), self.body_index(&l.lower).map(|_| l.lower.as_str())))
    }

    /// The bodies reached from `from` along the links, each link read by `step` as (the end it
    /// is entered from, the body it leads to, if any).
    fn linked_from<'a>(&'a self, from: &str, step: impl Fn(&'a Link) -> (&'a str, Option<&'a str>)) -> Vec<String> {
        let mut found: Vec<String> = Vec::new();
        let mut frontier = vec![from.to_string()];
        while let Some(b) = frontier.pop() {
            for l in &self.links {
                if let (at, Some(next)) = step(l) {
                    if at == b && next != from && !found.iter().any(|f| f == next) {
                        found.push(next.to_string());
                        frontier.push(next.to_string());
                    }
                }
            }
        }
        found
    }

    /// Whether any link is unilateral or has end-stops: the model has a nonlinear behaviour
    /// that `--nonlinear` simulates (linear analyses use its linearisation about the static
    /// equilibrium).
    pub fn is_nonlinear(&self) -> bool {
        self.links.iter().any(|l| l.contact == LinkContact::Unilateral || l.stops.is_some())
    }

    /// The model as TOML, ready to edit and load again.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    /// What rests on the seat of the composed presets is their occupant part, body for body;
    /// on the vehicle's body, the seat too; on the head, nothing; under the seat, the vehicle.
    #[test]
    fn the_bodies_above_the_seat_are_the_occupant() {
        let occupant = crate::presets::load("wan-schimmels-4dof", &[]).unwrap();
        let mut want: Vec<String> = occupant.bodies.iter().map(|b| b.name.clone()).collect();
        want.sort();
        for preset in ["saravanan-half-car", "saravanan-full-car", "saravanan-tractor"] {
            let m = crate::presets::load(preset, &[]).unwrap();
            let mut above = m.bodies_above(m.seat_body().unwrap());
            above.sort();
            assert_eq!(above, want, "{preset}");
            let mut on_body = m.bodies_above("body");
            on_body.sort();
            let mut with_seat = [want.clone(), vec!["seat".to_string()]].concat();
            with_seat.sort();
            assert_eq!(on_body, with_seat, "{preset}: on the vehicle body");
            assert!(m.bodies_above("head").is_empty(), "{preset}: on the head");
            // Going down from the seat: the vehicle's bodies, never a road contact or the occupant.
            let below = m.bodies_below(m.seat_body().unwrap());
            assert!(below.first().is_some_and(|b| b == "body"), "{preset}: {below:?}");
            assert!(below.iter().all(|b| m.body_index(b).is_some() && !want.contains(b) && b != "seat"), "{preset}: {below:?}");
            assert_eq!(below.len(), m.bodies.len() - want.len() - 1, "{preset}: every vehicle body");
        }
        // The occupant part alone rests on its contact named seat.
        let mut alone = occupant.bodies_above("seat");
        alone.sort();
        assert_eq!(alone, want);
    }
}
