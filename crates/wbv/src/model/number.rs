//! The fields a `--set` path may name, once: `ITEM.FIELD`, where ITEM is a body, link or
//! contact. [`super::overrides`] applies a path to a model's TOML before it is built;
//! [`Target`] resolves a numeric path on a built model to an index, so that an optimiser can
//! set it for every candidate without text.

use super::Model;

/// What kind of item of a model a path's ITEM names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ItemKind {
    /// A `[[body]]`.
    Body,
    /// A `[[link]]` (named `upper-lower` unless it has a name).
    Link,
    /// A `[[contact]]`.
    Contact,
}

impl ItemKind {
    /// The TOML array of such items (`body`, `link`, `contact`).
    pub fn array(self) -> &'static str {
        match self {
            ItemKind::Body => "body",
            ItemKind::Link => "link",
            ItemKind::Contact => "contact",
        }
    }

    /// The names of the fields a path may set on such an item, in the model file's order.
    pub fn fields(self) -> impl Iterator<Item = &'static str> {
        FIELDS.iter().filter(move |f| f.0 == self).map(|f| f.1)
    }
}

/// Which coordinate of an attachment point a [`Number::At`] sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinate {
    /// Longitudinal, m.
    X,
    /// Lateral, m.
    Y,
    /// Height, m.
    Z,
}

/// Which number of a link's end-stops a [`Number::Stop`] sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopField {
    /// Free travel in extension, m.
    Extension,
    /// Free travel in compression, m.
    Compression,
    /// Bumper stiffness, N/m.
    K,
    /// Bumper damping, N·s/m.
    C,
}

/// A number of an item that a design variable can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Number {
    /// Body mass, kg.
    Mass,
    /// Body pitch inertia, kg·m².
    PitchInertia,
    /// Body roll inertia, kg·m².
    RollInertia,
    /// Body yaw inertia, kg·m².
    YawInertia,
    /// Link stiffness, N/m.
    K,
    /// Link damping, N·s/m.
    C,
    /// A coordinate of a link's attachment point, m: upper end?, which coordinate.
    At(bool, Coordinate),
    /// Contact position x, m.
    ContactX,
    /// Contact delay, s.
    ContactDelay,
    /// A link's end-stops: the free travel in extension or compression from its origin, m, or
    /// the bumpers' stiffness (N/m) or damping (N·s/m). The stroke a seat designer chooses.
    Stop(StopField),
}

/// Every field a `--set` path may name: its item kind, its name in the model file, and the
/// number it is when an optimiser may vary it (`None` for text, freedoms and references).
pub const FIELDS: &[(ItemKind, &str, Option<Number>)] = {
    use ItemKind::{Body, Contact, Link};
    &[
        (Body, "mass", Some(Number::Mass)),
        (Body, "pitch_inertia", Some(Number::PitchInertia)),
        (Body, "roll_inertia", Some(Number::RollInertia)),
        (Body, "yaw_inertia", Some(Number::YawInertia)),
        (Body, "surge", None),
        (Body, "sway", None),
        (Body, "symbol", None),
        (Body, "coordinate", None),
        (Body, "note", None),
        (Link, "k", Some(Number::K)),
        (Link, "c", Some(Number::C)),
        (Link, "upper", None),
        (Link, "lower", None),
        (Link, "k_symbol", None),
        (Link, "c_symbol", None),
        (Link, "note", None),
        (Link, "axis", None),
        (Link, "upper_at.x", Some(Number::At(true, Coordinate::X))),
        (Link, "upper_at.y", Some(Number::At(true, Coordinate::Y))),
        (Link, "upper_at.z", Some(Number::At(true, Coordinate::Z))),
        (Link, "lower_at.x", Some(Number::At(false, Coordinate::X))),
        (Link, "lower_at.y", Some(Number::At(false, Coordinate::Y))),
        (Link, "lower_at.z", Some(Number::At(false, Coordinate::Z))),
        (Link, "contact", None),
        (Link, "stops.extension", Some(Number::Stop(StopField::Extension))),
        (Link, "stops.compression", Some(Number::Stop(StopField::Compression))),
        (Link, "stops.k", Some(Number::Stop(StopField::K))),
        (Link, "stops.c", Some(Number::Stop(StopField::C))),
        (Link, "stops.from", None),
        (Contact, "x", Some(Number::ContactX)),
        (Contact, "delay", Some(Number::ContactDelay)),
        (Contact, "track", None),
        (Contact, "symbol", None),
    ]
};

/// A path's item and field: `ITEM.FIELD` at the first dot (`seat-body.lower_at.z` →
/// `seat-body`, `lower_at.z`); item names never hold a dot.
pub fn split_path(path: &str) -> Option<(&str, &str)> {
    path.split_once('.')
}

/// A number of the model a design variable sets, resolved once to its item's index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    /// Index of the body, link or contact (by the number's kind).
    pub index: usize,
    /// Which number of it.
    pub number: Number,
}

impl Target {
    /// Resolves `ITEM.FIELD` (the `--set` path) on `model`; `None` for a path that is not a
    /// number, or names the stops of a link that has none.
    pub fn resolve(model: &Model, path: &str) -> Option<Target> {
        let (item, field) = split_path(path)?;
        let (kind, index) = if let Some(b) = model.body_index(item) {
            (ItemKind::Body, b)
        } else if let Some(l) = model.links.iter().position(|l| l.name() == item) {
            (ItemKind::Link, l)
        } else {
            (ItemKind::Contact, model.contact_index(item)?)
        };
        let number = FIELDS.iter().find(|f| f.0 == kind && f.1 == field)?.2?;
        // Only a link that declares stops has their numbers to vary.
        if matches!(number, Number::Stop(_)) && model.links[index].stops.is_none() {
            return None;
        }
        Some(Target { index, number })
    }

    /// Sets the number in `model`.
    pub fn set(self, model: &mut Model, v: f64) {
        let i = self.index;
        match self.number {
            Number::Mass => model.bodies[i].mass = v,
            Number::PitchInertia => model.bodies[i].pitch_inertia = Some(v),
            Number::RollInertia => model.bodies[i].roll_inertia = Some(v),
            Number::YawInertia => model.bodies[i].yaw_inertia = Some(v),
            Number::K => model.links[i].k = v,
            Number::C => model.links[i].c = v,
            Number::At(upper, coordinate) => {
                let p = if upper { &mut model.links[i].upper_at } else { &mut model.links[i].lower_at };
                match coordinate {
                    Coordinate::X => p.x = v,
                    Coordinate::Y => p.y = v,
                    Coordinate::Z => p.z = v,
                }
            }
            Number::ContactX => model.contacts[i].x = Some(v),
            Number::ContactDelay => model.contacts[i].delay = Some(v),
            Number::Stop(f) => {
                if let Some(s) = model.links[i].stops.as_mut() {
                    match f {
                        StopField::Extension => s.extension = Some(v),
                        StopField::Compression => s.compression = Some(v),
                        StopField::K => s.k = v,
                        StopField::C => s.c = v,
                    }
                }
            }
        }
    }

    /// The number in `model`, when set.
    pub fn get(self, model: &Model) -> Option<f64> {
        let i = self.index;
        match self.number {
            Number::Mass => Some(model.bodies[i].mass),
            Number::PitchInertia => model.bodies[i].pitch_inertia,
            Number::RollInertia => model.bodies[i].roll_inertia,
            Number::YawInertia => model.bodies[i].yaw_inertia,
            Number::K => Some(model.links[i].k),
            Number::C => Some(model.links[i].c),
            Number::At(upper, coordinate) => {
                let p = if upper { model.links[i].upper_at } else { model.links[i].lower_at };
                Some(match coordinate {
                    Coordinate::X => p.x,
                    Coordinate::Y => p.y,
                    Coordinate::Z => p.z,
                })
            }
            Number::ContactX => model.contacts[i].x,
            Number::ContactDelay => model.contacts[i].delay,
            Number::Stop(f) => model.links[i].stops.and_then(|s| match f {
                StopField::Extension => s.extension,
                StopField::Compression => s.compression,
                StopField::K => Some(s.k),
                StopField::C => Some(s.c),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_resolves_to_the_number_it_names_and_sets_it() {
        let mut m = crate::presets::load("saravanan-tractor", &[]).unwrap();
        let t = Target::resolve(&m, "seat-body.lower_at.z").unwrap();
        assert_eq!(t.get(&m), Some(0.6));
        t.set(&mut m, 0.9);
        assert_eq!(m.links.iter().find(|l| l.name() == "seat-body").unwrap().lower_at.z, 0.9);
        assert_eq!(Target::resolve(&m, "body.yaw_inertia").map(|t| t.get(&m)), Some(None));
        // Not numbers of the model: a text field, an unknown item, a path without a field.
        for path in ["seat-body.note", "nobody.mass", "seat-body"] {
            assert!(Target::resolve(&m, path).is_none(), "{path}");
        }
    }

    #[test]
    fn every_field_a_path_may_name_is_a_field_of_the_model_format() {
        // The list of fields is written by hand beside the model file's serde types: a name
        // that is not a field of the format would make `--set` accept a path the reader then
        // refuses as unknown.
        let text = crate::model_source("saravanan-half-car", None).unwrap();
        let m = crate::presets::load("saravanan-half-car", &[]).unwrap();
        for &(kind, field, number) in FIELDS {
            let item = match kind {
                ItemKind::Body => m.bodies[0].name.clone(),
                ItemKind::Link => m.links[0].name(),
                ItemKind::Contact => m.contacts[0].name.clone(),
            };
            let value = if number.is_some() { "1.5" } else { "true" };
            let set = format!("{item}.{field}={value}");
            if let Err(e) = crate::model::parse_model_with(&text, std::slice::from_ref(&set), &Default::default()) {
                assert!(!e.to_string().contains("unknown field"), "{set}: {e}");
            }
        }
    }
}
