//! Models from parts: a vehicle, a seat and an occupant, each an ordinary model, put together
//! into one ordinary [`Model`].
//!
//! A part is a model fragment that stands on its own: a seat or an occupant has exactly one
//! road contact, its *base*, on which it can be driven alone (an occupant on a shaker, a seat
//! on a floor). Mounting replaces the base by a body of the model below: every link that ended
//! on the base ends on that body instead, at the mounting point. So
//!
//! - the seat's base becomes the vehicle body at the mount point (`[parts.mount]`, else the
//!   vehicle's own `[model] mount`), e.g. `body` at x = −0.3 m, y = 0;
//! - the occupant's base becomes the seat part's seat body (`[model] seat`), at its centre.
//!
//! A parts file:
//!
//! ```toml
//! [model]
//! name = "my-tractor"
//!
//! [parts]
//! vehicle = "saravanan-full-car-vehicle"   # a preset name or a model file
//! seat = "saravanan-seat"
//! occupant = "boileau-rakheja-4dof"
//! mount = { body = "body", x = -0.3, y = 0.0 }   # optional: the vehicle's default otherwise
//! ```
//!
//! Bodies, contacts and links written in the parts file itself are added to the composed
//! model. Any part can be swapped from the command line ([`Swaps`]); a flat model (one with
//! all its bodies in one file, like `saravanan-full-car`) is first split into its parts (the
//! occupant is every body reached upward from the seat body, the seat is the seat body, the
//! vehicle is the rest) so that the same swaps apply to it.

use super::{load_model, Body, Contact, Link, Model, ModelInfo, Point, Track};
use crate::error::{Result, WbvError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a seat stands on a vehicle: a body and a point on it, from its centre of gravity, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    /// Name of the vehicle body.
    pub body: String,
    /// Longitudinal position, m (forward positive).
    #[serde(default)]
    pub x: f64,
    /// Lateral position, m (left positive).
    #[serde(default)]
    pub y: f64,
    /// Height of the seat surface above the body's centre of gravity, m: its fore-aft and
    /// lateral motion is this point's.
    #[serde(default, skip_serializing_if = "super::is_zero")]
    pub z: f64,
}

impl std::str::FromStr for Mount {
    type Err = WbvError;

    /// `BODY`, `BODY:X`, `BODY:X,Y` or `BODY:X,Y,Z` (m), e.g. `body:-0.3,0,1.1`.
    fn from_str(s: &str) -> Result<Mount> {
        let bad = || WbvError::Mount { given: s.to_string() };
        let (body, at) = s.split_once(':').unwrap_or((s, ""));
        if body.trim().is_empty() {
            return Err(bad());
        }
        let nums: Vec<&str> = at.split(',').map(str::trim).filter(|t| !t.is_empty()).collect();
        if nums.len() > 3 {
            return Err(bad());
        }
        let num = |i: usize| nums.get(i).map(|t| t.parse::<f64>().map_err(|_| bad())).transpose().map(|v| v.unwrap_or(0.0));
        Ok(Mount { body: body.trim().to_string(), x: num(0)?, y: num(1)?, z: num(2)? })
    }
}

/// The `[parts]` table of a parts file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parts {
    /// Vehicle: a preset name or a model file (relative to the parts file).
    pub vehicle: String,
    /// Seat: a preset or a file, with one contact (its base) and `model.seat` naming its top.
    pub seat: String,
    /// Occupant: a preset or a file, with one contact (its base, the seat surface).
    pub occupant: String,
    /// Mounting point of the seat on the vehicle; the vehicle's `model.mount` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mount: Option<Mount>,
}

/// Parts given on the command line to replace a model's own.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Swaps {
    /// Replacement vehicle (preset or file).
    pub vehicle: Option<String>,
    /// Replacement seat.
    pub seat: Option<String>,
    /// Replacement occupant.
    pub occupant: Option<String>,
    /// Replacement mounting point.
    pub mount: Option<Mount>,
}

impl Swaps {
    /// Whether nothing is swapped.
    pub fn is_empty(&self) -> bool {
        self.vehicle.is_none() && self.seat.is_none() && self.occupant.is_none() && self.mount.is_none()
    }
}

fn invalid(message: String) -> WbvError {
    WbvError::Invalid { source_name: "parts".into(), message }
}

/// Loads a part: a model file when `name` names one (relative to `dir` first), else a preset.
pub fn load_part(role: &str, name: &str, dir: Option<&Path>) -> Result<Model> {
    let p = Path::new(name);
    let candidate: Option<PathBuf> = match dir {
        Some(d) if p.is_relative() && d.join(p).exists() => Some(d.join(p)),
        _ if p.exists() || name.ends_with(".toml") => Some(p.to_path_buf()),
        _ => None,
    };
    let loaded = match candidate {
        Some(path) => load_model(&path, &[]),
        None => crate::presets::load(name, &[]),
    };
    loaded.map_err(|e| invalid(format!("{role} part '{name}': {e}")))
}

/// Every name a model uses (bodies, contacts, links).
fn names(m: &Model) -> Vec<String> {
    m.bodies.iter().map(|b| b.name.clone()).chain(m.contacts.iter().map(|c| c.name.clone())).chain(m.links.iter().map(Link::name)).collect()
}

/// Checks that the mount point lies on a body of the vehicle: the body must exist, and when
/// its links attach at distinct points, the mount must lie within their span (0.5 m margin).
pub fn check_mount(vehicle: &Model, vehicle_name: &str, mount: &Mount) -> Result<()> {
    if vehicle.body_index(&mount.body).is_none() {
        let bodies: Vec<&str> = vehicle.bodies.iter().map(|b| b.name.as_str()).collect();
        return Err(invalid(format!("mount body '{}' is not a body of vehicle '{vehicle_name}'; its bodies are: {}", mount.body, bodies.join(", "))));
    }
    if !(mount.x.is_finite() && mount.y.is_finite() && mount.z.is_finite()) {
        return Err(invalid(format!("mount point ({}, {}, {}) m must be finite", mount.x, mount.y, mount.z)));
    }
    let pts: Vec<Point> = vehicle
        .links
        .iter()
        .flat_map(|l| {
            let mut v = Vec::new();
            if l.upper == mount.body {
                v.push(l.upper_at);
            }
            if l.lower == mount.body {
                v.push(l.lower_at);
            }
            v
        })
        .collect();
    let span = |f: fn(&Point) -> f64| pts.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let margin = 0.5;
    for (axis, (lo, hi), v) in [("x", span(|p| p.x), mount.x), ("y", span(|p| p.y), mount.y)] {
        if hi > lo && !(v >= lo - margin && v <= hi + margin) {
            return Err(invalid(format!(
                "mount point {axis} = {v} m is not on vehicle body '{}' of '{vehicle_name}': its links attach between {axis} = {lo} and {hi} m (wbv allows {margin} m beyond them)",
                mount.body
            )));
        }
    }
    Ok(())
}

/// Mounts `part` on body `on` of `base` at `at`: the part's one contact (its base) becomes
/// `on`. A `rigid_mount` part instead adds its one body's mass to `on`.
pub fn mount_part(base: &mut Model, part: Model, on: &str, at: Point, role: &str, part_name: &str) -> Result<()> {
    let what = format!("{role} part '{part_name}'");
    let [contact] = part.contacts.as_slice() else {
        return Err(invalid(format!("{what} must have exactly one road contact (its base, which becomes '{on}' when mounted), it has {}", part.contacts.len())));
    };
    let contact = contact.name.clone();
    let target = base.body_index(on).ok_or_else(|| invalid(format!("{what}: '{on}' is not a body to mount it on")))?;
    if part.model.rigid_mount {
        let [b] = part.bodies.as_slice() else {
            return Err(invalid(format!("{what}: rigid_mount needs exactly one body, it has {}", part.bodies.len())));
        };
        if at != Point::default() {
            return Err(invalid(format!(
                "{what}: a rigid part can only be fixed at the centre of gravity of the body below ({on}); at ({}, {}) m its mass would couple heave and pitch, which a diagonal mass matrix does not hold",
                at.x, at.y
            )));
        }
        if let Some(l) = part.links.iter().find(|l| l.lower != contact) {
            return Err(invalid(format!("{what}: rigid_mount allows only links to its base '{contact}', found '{}'", l.name())));
        }
        let t = &mut base.bodies[target];
        t.mass += b.mass;
        for (mine, theirs) in [(&mut t.pitch_inertia, b.pitch_inertia), (&mut t.roll_inertia, b.roll_inertia)] {
            if let (Some(i), Some(j)) = (mine.as_mut(), theirs) {
                *i += j;
            }
        }
        let note = format!("Includes {role} '{part_name}' ({} kg) fixed rigidly to it (rigid_mount).", b.mass);
        t.note = Some(match t.note.take() {
            Some(n) => format!("{n} {note}"),
            None => note,
        });
    } else {
        let taken = names(base);
        let mut links = part.links;
        for l in &mut links {
            if l.lower == contact {
                l.lower = on.to_string();
                l.lower_at = at;
            }
        }
        let mine = part.bodies.iter().map(|b| b.name.clone()).chain(links.iter().map(Link::name));
        for n in mine {
            if taken.contains(&n) {
                return Err(invalid(format!("{what}: the name '{n}' is already used by the model it is mounted on; rename it in the part's file")));
            }
        }
        base.bodies.extend(part.bodies);
        base.links.extend(links);
    }
    base.model.notes.push(format!("Part ({role}) '{part_name}': {}", part.model.description.clone().unwrap_or_else(|| part.model.name.clone())));
    base.model.notes.extend(part.model.notes.iter().map(|n| format!("{role}: {n}")));
    Ok(())
}

/// Puts a vehicle, a seat and an occupant together; `info` names the result.
pub fn compose(info: ModelInfo, parts: [(&str, Model); 3], mount: Option<Mount>) -> Result<Model> {
    let [(vname, vehicle), (sname, seat), (oname, occupant)] = parts;
    let mount = mount.or_else(|| vehicle.model.mount.clone()).ok_or_else(|| {
        invalid(format!(
            "vehicle part '{vname}' has no default mount ([model] mount): give the seat's mounting point, e.g. mount = {{ body = \"body\", x = -0.3, y = 0.0 }}"
        ))
    })?;
    check_mount(&vehicle, vname, &mount)?;
    let seat_body = seat.seat_body().ok_or_else(|| invalid(format!("seat part '{sname}' names no seat body ([model] seat) for the occupant to sit on")))?.to_string();
    let mut m = vehicle;
    let mut notes = info.notes.clone();
    notes.push(format!("Part (vehicle) '{vname}': {}", m.model.description.clone().unwrap_or_else(|| m.model.name.clone())));
    notes.extend(m.model.notes.iter().map(|n| format!("vehicle: {n}")));
    m.model = ModelInfo { notes, seat: None, mount: None, rigid_mount: false, ..info };
    mount_part(&mut m, seat, &mount.body, Point { x: mount.x, y: mount.y, z: mount.z }, "seat", sname)?;
    mount_part(&mut m, occupant, &seat_body, Point::default(), "occupant", oname)?;
    m.model.notes.push(format!(
        "Seat mounted on '{}' at x = {} m, y = {} m{}; occupant on '{seat_body}'.",
        mount.body,
        mount.x,
        mount.y,
        if mount.z != 0.0 { format!(", seat surface z = {} m", mount.z) } else { String::new() }
    ));
    m.model.seat = Some(seat_body);
    Ok(m)
}

/// Composes the `[parts]` of a parts file; `own` holds the file's `[model]` and any bodies,
/// contacts and links it adds.
pub fn compose_parts(parts: &Parts, own: Model, dir: Option<&Path>) -> Result<Model> {
    let vehicle = load_part("vehicle", &parts.vehicle, dir)?;
    let seat = load_part("seat", &parts.seat, dir)?;
    let occupant = load_part("occupant", &parts.occupant, dir)?;
    let mut m = compose(own.model.clone(), [(&parts.vehicle, vehicle), (&parts.seat, seat), (&parts.occupant, occupant)], parts.mount.clone())?;
    if let Some(seat) = own.model.seat {
        m.model.seat = Some(seat);
    }
    m.bodies.extend(own.bodies);
    m.contacts.extend(own.contacts);
    m.links.extend(own.links);
    Ok(m)
}

/// Splits a flat model into (vehicle, seat, occupant, mount): the seat is the seat body, the
/// occupant every body reached upward from it (a link's upper end rests on its lower end), the
/// vehicle the rest.
pub fn split(model: &Model) -> Result<(Model, Model, Model, Mount)> {
    let name = &model.model.name;
    let seat = model
        .seat_body()
        .ok_or_else(|| invalid(format!("model '{name}' names no seat ([model] seat): it cannot be split into vehicle, seat and occupant to swap one of them")))?
        .to_string();
    let occ = model.bodies_above(&seat);
    let is_occ = |n: &str| occ.iter().any(|o| o == n);
    let (mut vlinks, mut slinks, mut olinks) = (Vec::new(), Vec::new(), Vec::new());
    let mut mount: Option<Mount> = None;
    for l in &model.links {
        if is_occ(&l.upper) {
            if !(is_occ(&l.lower) || l.lower == seat) {
                return Err(invalid(format!(
                    "model '{name}': occupant body '{}' also rests on '{}' (link '{}'), so its occupant cannot be swapped alone; use a parts file",
                    l.upper,
                    l.lower,
                    l.name()
                )));
            }
            olinks.push(Link { name: Some(l.name()), ..l.clone() });
        } else if l.upper == seat {
            if model.body_index(&l.lower).is_none() {
                return Err(invalid(format!("model '{name}': seat '{seat}' stands on road contact '{}', not on a vehicle body", l.lower)));
            }
            let m = Mount { body: l.lower.clone(), x: l.lower_at.x, y: l.lower_at.y, z: l.lower_at.z };
            if mount.as_ref().is_some_and(|old| *old != m) {
                return Err(invalid(format!("model '{name}': seat '{seat}' stands on the vehicle at more than one point; use a parts file to swap its parts")));
            }
            mount = Some(m);
            slinks.push(Link { name: Some(l.name()), lower_at: Point::default(), ..l.clone() });
        } else if l.lower == seat || is_occ(&l.lower) {
            return Err(invalid(format!("model '{name}': body '{}' hangs from the seat or occupant (link '{}'); use a parts file to swap its parts", l.upper, l.name())));
        } else {
            vlinks.push(l.clone());
        }
    }
    let mount = mount.ok_or_else(|| invalid(format!("model '{name}': seat '{seat}' rests on no vehicle body")))?;
    let body = |n: &str| -> Vec<Body> { model.bodies.iter().filter(|b| b.name == n).cloned().collect() };
    let base = |n: &str| Contact { name: n.to_string(), x: None, delay: None, track: Track::Left, symbol: None };
    let info = |what: &str| ModelInfo { name: format!("{name} {what}"), description: Some(format!("the {what} of '{name}'")), ..Default::default() };
    let seat_part = Model { model: ModelInfo { seat: Some(seat.clone()), ..info("seat") }, bodies: body(&seat), contacts: vec![base(&mount.body)], links: slinks };
    let occupant =
        Model { model: info("occupant"), bodies: model.bodies.iter().filter(|b| is_occ(&b.name)).cloned().collect(), contacts: vec![base(&seat)], links: olinks };
    let vehicle = Model {
        model: ModelInfo { mount: Some(mount.clone()), ..info("vehicle") },
        bodies: model.bodies.iter().filter(|b| b.name != seat && !is_occ(&b.name)).cloned().collect(),
        contacts: model.contacts.clone(),
        links: vlinks,
    };
    Ok((vehicle, seat_part, occupant, mount))
}

/// How every note saying which part a swap replaced begins (`Replaced from the command line: the
/// occupant of 'my-tractor' (head, upper_torso; 19.2 kg) by 'rigid-occupant'.`), so that a front
/// end can show these notes on their own.
pub const REPLACED_PREFIX: &str = "Replaced from the command line: ";

/// The notes of `model` that say which part a command-line swap replaced.
pub fn replaced_notes(model: &Model) -> Vec<&str> {
    model.model.notes.iter().filter(|n| n.starts_with(REPLACED_PREFIX)).map(String::as_str).collect()
}

/// A part in a few words: its bodies and their total mass, kg ("head, upper_torso; 19.2 kg").
pub fn part_summary(part: &Model) -> String {
    let bodies: Vec<&str> = part.bodies.iter().map(|b| b.name.as_str()).collect();
    let mass: f64 = part.bodies.iter().map(|b| b.mass).sum();
    format!("{}; {} kg", if bodies.is_empty() { "no bodies".to_string() } else { bodies.join(", ") }, (mass * 1000.0).round() / 1000.0)
}

/// Replaces parts of a flat model, keeping its own where none is given. The model's notes say
/// what each swap replaced (notes beginning with [`REPLACED_PREFIX`]).
pub fn swap(model: &Model, swaps: &Swaps, dir: Option<&Path>) -> Result<Model> {
    let (vehicle, seat, occupant, mount) = split(model)?;
    let own = model.model.name.clone();
    let pick = |role: &str, given: &Option<String>, mine: Model| -> Result<(String, Model)> {
        match given {
            Some(n) => Ok((n.clone(), load_part(role, n, dir)?)),
            None => Ok((format!("{own} ({role})"), mine)),
        }
    };
    let mut replaced = Vec::new();
    for (role, given, old) in [("vehicle", &swaps.vehicle, &vehicle), ("seat", &swaps.seat, &seat), ("occupant", &swaps.occupant, &occupant)] {
        if let Some(n) = given {
            replaced.push(format!("{REPLACED_PREFIX}the {role} of '{own}' ({}) by '{n}'.", part_summary(old)));
        }
    }
    if let Some(m) = &swaps.mount {
        replaced.push(format!(
            "{REPLACED_PREFIX}the seat's mount of '{own}' (on '{}' at x = {} m, y = {} m, z = {} m) by '{}' at x = {} m, y = {} m, z = {} m.",
            mount.body, mount.x, mount.y, mount.z, m.body, m.x, m.y, m.z
        ));
    }
    let (vn, v) = pick("vehicle", &swaps.vehicle, vehicle)?;
    let (sn, s) = pick("seat", &swaps.seat, seat)?;
    let (on, o) = pick("occupant", &swaps.occupant, occupant)?;
    // A new vehicle brings its own default mount; the old one stays with the old vehicle.
    let mount = swaps.mount.clone().or(if swaps.vehicle.is_some() { None } else { Some(mount) });
    let swapped: Vec<String> =
        [("vehicle", &swaps.vehicle), ("seat", &swaps.seat), ("occupant", &swaps.occupant)].iter().filter_map(|(r, n)| n.as_ref().map(|n| format!("{r} {n}"))).collect();
    let mut info = ModelInfo { notes: replaced, ..model.model.clone() };
    if !swapped.is_empty() {
        info.name = format!("{own} with {}", swapped.join(", "));
    }
    info.notes.push(format!(
        "Parts swapped from the command line ({}); the model's own notes below describe its parts before the swap.",
        if swapped.is_empty() { "mount only".to_string() } else { swapped.join(", ") }
    ));
    let mut m = compose(info, [(&vn, v), (&sn, s), (&on, o)], mount)?;
    m.model.notes.extend(model.model.notes.iter().map(|n| format!("before the swap: {n}")));
    Ok(m)
}

/// Resolves a MODEL argument (a preset or a file) with `--set` overrides and part swaps.
pub fn resolve(spec: &str, sets: &[String], swaps: &Swaps) -> Result<Model> {
    let path = Path::new(spec);
    let source = if path.exists() || spec.ends_with(".toml") {
        let text = std::fs::read_to_string(path).map_err(|e| WbvError::Unreadable { path: path.display().to_string(), reason: e.to_string() })?;
        super::ModelSource { name: path.display().to_string(), text }
    } else {
        let p = crate::presets::find(spec)?;
        super::ModelSource { name: format!("preset {}", p.name), text: p.toml.to_string() }
    };
    super::parse_model_with(&source, sets, swaps)
}
