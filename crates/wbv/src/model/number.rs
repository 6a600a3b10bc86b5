//! A number of a built model addressed by its `--set` path (`seat-body.k`, `body.mass`,
//! `seat-body.lower_at.z`), resolved once to an index so that an optimiser can set it for every
//! candidate without text: the same `ITEM.FIELD` grammar as [`super::overrides`], which applies
//! paths to a model's TOML before it is built.

use super::Model;

/// Which coordinate of an attachment point a [`Target::At`] sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinate {
    /// Longitudinal, m.
    X,
    /// Lateral, m.
    Y,
    /// Height, m.
    Z,
}

/// A number of the model a design variable sets, resolved once to an index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Body mass, kg.
    Mass(usize),
    /// Body pitch inertia, kg·m².
    PitchInertia(usize),
    /// Body roll inertia, kg·m².
    RollInertia(usize),
    /// Body yaw inertia, kg·m².
    YawInertia(usize),
    /// Link stiffness, N/m.
    K(usize),
    /// Link damping, N·s/m.
    C(usize),
    /// Link attachment coordinate, m: (link, upper end?, which coordinate).
    At(usize, bool, Coordinate),
    /// Contact position x, m.
    ContactX(usize),
    /// Contact delay, s.
    ContactDelay(usize),
    /// A link's end-stops: (link, which) — the free travel in extension or compression from
    /// its origin, m, or the bumpers' stiffness (N/m) or damping (N·s/m). The stroke a seat
    /// designer chooses.
    Stop(usize, StopField),
}

/// Which number of a link's end-stops a [`Target::Stop`] sets.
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

impl Target {
    /// Resolves `ITEM.FIELD` (the `--set` path) on `model`; `None` for a path that is not a
    /// number.
    pub fn resolve(model: &Model, path: &str) -> Option<Target> {
        let (item, field) = super::overrides::split_path(path)?;
        if let Some(b) = model.body_index(item) {
            return match field {
                "mass" => Some(Target::Mass(b)),
                "pitch_inertia" => Some(Target::PitchInertia(b)),
                "roll_inertia" => Some(Target::RollInertia(b)),
                "yaw_inertia" => Some(Target::YawInertia(b)),
                _ => None,
            };
        }
        if let Some(l) = model.links.iter().position(|l| l.name() == item) {
            return match field {
                "k" => Some(Target::K(l)),
                "c" => Some(Target::C(l)),
                "upper_at.x" => Some(Target::At(l, true, Coordinate::X)),
                "upper_at.y" => Some(Target::At(l, true, Coordinate::Y)),
                "upper_at.z" => Some(Target::At(l, true, Coordinate::Z)),
                "lower_at.x" => Some(Target::At(l, false, Coordinate::X)),
                "lower_at.y" => Some(Target::At(l, false, Coordinate::Y)),
                "lower_at.z" => Some(Target::At(l, false, Coordinate::Z)),
                // Only a link that declares stops has their numbers to vary.
                "stops.extension" if model.links[l].stops.is_some() => Some(Target::Stop(l, StopField::Extension)),
                "stops.compression" if model.links[l].stops.is_some() => Some(Target::Stop(l, StopField::Compression)),
                "stops.k" if model.links[l].stops.is_some() => Some(Target::Stop(l, StopField::K)),
                "stops.c" if model.links[l].stops.is_some() => Some(Target::Stop(l, StopField::C)),
                _ => None,
            };
        }
        let c = model.contact_index(item)?;
        match field {
            "x" => Some(Target::ContactX(c)),
            "delay" => Some(Target::ContactDelay(c)),
            _ => None,
        }
    }

    /// Sets the number in `model`.
    pub fn set(self, model: &mut Model, v: f64) {
        match self {
            Target::Mass(b) => model.bodies[b].mass = v,
            Target::PitchInertia(b) => model.bodies[b].pitch_inertia = Some(v),
            Target::RollInertia(b) => model.bodies[b].roll_inertia = Some(v),
            Target::YawInertia(b) => model.bodies[b].yaw_inertia = Some(v),
            Target::K(l) => model.links[l].k = v,
            Target::C(l) => model.links[l].c = v,
            Target::At(l, upper, coordinate) => {
                let p = if upper { &mut model.links[l].upper_at } else { &mut model.links[l].lower_at };
                match coordinate {
                    Coordinate::X => p.x = v,
                    Coordinate::Y => p.y = v,
                    Coordinate::Z => p.z = v,
                }
            }
            Target::ContactX(c) => model.contacts[c].x = Some(v),
            Target::ContactDelay(c) => model.contacts[c].delay = Some(v),
            Target::Stop(l, f) => {
                if let Some(s) = model.links[l].stops.as_mut() {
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
        match self {
            Target::Mass(b) => Some(model.bodies[b].mass),
            Target::PitchInertia(b) => model.bodies[b].pitch_inertia,
            Target::RollInertia(b) => model.bodies[b].roll_inertia,
            Target::YawInertia(b) => model.bodies[b].yaw_inertia,
            Target::K(l) => Some(model.links[l].k),
            Target::C(l) => Some(model.links[l].c),
            Target::At(l, upper, coordinate) => {
                let p = if upper { model.links[l].upper_at } else { model.links[l].lower_at };
                Some(match coordinate {
                    Coordinate::X => p.x,
                    Coordinate::Y => p.y,
                    Coordinate::Z => p.z,
                })
            }
            Target::ContactX(c) => model.contacts[c].x,
            Target::ContactDelay(c) => model.contacts[c].delay,
            Target::Stop(l, f) => model.links[l].stops.and_then(|s| match f {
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
}
