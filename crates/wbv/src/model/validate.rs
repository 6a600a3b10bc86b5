//! Checks that a parsed model is physical and consistent, with messages in the user's terms.

use super::{Direction, LinkContact, LowerEnd, Model};
use std::collections::HashSet;

/// Returns the first problem found, worded for the user.
pub(super) fn validate(m: &Model) -> Result<(), String> {
    if m.bodies.is_empty() {
        return Err("the model has no [[body]]".into());
    }
    let mut names = HashSet::new();
    let mut unique = |kind: &str, name: &str| -> Result<(), String> {
        if name.is_empty() {
            return Err(format!("a {kind} has an empty name"));
        }
        if !names.insert(name.to_string()) {
            return Err(format!("{kind} '{name}': the name is used twice (bodies, links and contacts need distinct names)"));
        }
        Ok(())
    };
    for b in &m.bodies {
        unique("body", &b.name)?;
    }
    for c in &m.contacts {
        unique("contact", &c.name)?;
    }
    for l in &m.links {
        unique("link", &l.name())?;
    }
    for b in &m.bodies {
        positive(&format!("body '{}'", b.name), "mass", b.mass, "kg")?;
        if let Some(i) = b.pitch_inertia {
            positive(&format!("body '{}'", b.name), "pitch_inertia", i, "kg·m²")?;
        }
        if let Some(i) = b.roll_inertia {
            positive(&format!("body '{}'", b.name), "roll_inertia", i, "kg·m²")?;
        }
        if let Some(i) = b.yaw_inertia {
            positive(&format!("body '{}'", b.name), "yaw_inertia", i, "kg·m²")?;
        }
    }
    for c in &m.contacts {
        let what = format!("contact '{}'", c.name);
        match (c.x, c.delay) {
            (Some(_), Some(_)) => return Err(format!("{what}: give x or delay, not both")),
            (Some(x), None) if !x.is_finite() => return Err(format!("{what}: x must be finite, got {x} m")),
            (None, Some(d)) if !(d.is_finite() && d >= 0.0) => return Err(format!("{what}: delay must be finite and not negative, got {d} s")),
            _ => {}
        }
    }
    for l in &m.links {
        let what = format!("link '{}'", l.name());
        if m.body_index(&l.upper).is_none() {
            return Err(format!(
                "{what}: upper '{}' is not a body{}",
                l.upper,
                if m.contact_index(&l.upper).is_some() { " (a road contact can only be a link's lower end)" } else { "" }
            ));
        }
        if m.lower_end(l).is_none() {
            let known: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).chain(m.contacts.iter().map(|c| c.name.as_str())).collect();
            return Err(format!("{what}: lower '{}' is neither a body nor a contact; known: {}", l.lower, known.join(", ")));
        }
        if l.upper == l.lower {
            return Err(format!("{what}: connects body '{}' to itself", l.upper));
        }
        non_negative(&what, "k", l.k, "N/m")?;
        non_negative(&what, "c", l.c, "N·s/m")?;
        for (field, p) in [("upper_at", l.upper_at), ("lower_at", l.lower_at)] {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(format!("{what}: {field} must be finite, got ({}, {}, {}) m", p.x, p.y, p.z));
            }
        }
        // A height only acts through pitch (along x) or roll (along y); on a body without that
        // rotation it would silently do nothing.
        let ends =
            [(Some(l.upper.as_str()), "upper_at", l.upper_at), (matches!(m.lower_end(l), Some(LowerEnd::Body(_))).then_some(l.lower.as_str()), "lower_at", l.lower_at)];
        for (body, field, p) in ends {
            let Some(b) = body.and_then(|n| m.bodies.iter().find(|b| b.name == n)) else { continue };
            let needs = match l.axis {
                Direction::X if p.z != 0.0 && b.pitch_inertia.is_none() => Some(("pitch", "pitch_inertia")),
                Direction::Y if p.z != 0.0 && b.roll_inertia.is_none() => Some(("roll", "roll_inertia")),
                _ => None,
            };
            if let Some((rotation, field_name)) = needs {
                return Err(format!(
                    "{what}: acts along {} at height {field}.z = {} m on body '{}', which has no {rotation} ({field_name}): the height would do nothing; give '{}' a {field_name} or put the point at z = 0",
                    l.axis.letter(),
                    p.z,
                    b.name,
                    b.name
                ));
            }
        }
        if l.contact == LinkContact::Unilateral && l.axis != Direction::Z {
            return Err(format!(
                "{what}: contact = \"unilateral\" is for a vertical tyre link (it can only push on the road), but this link acts along {}; a tyre's fore-aft or lateral link stays bilateral (wbv does not let it slide or lift)",
                l.axis.letter()
            ));
        }
        if l.contact == LinkContact::Unilateral {
            if let Some(LowerEnd::Body(_)) = m.lower_end(l) {
                return Err(format!(
                    "{what}: contact = \"unilateral\" is for a link standing on a road contact (a tyre: it can only push on the road), \
                     but its lower end '{}' is a body; wbv does not model two bodies that separate: remove the flag, or give '{}' its own [[contact]]",
                    l.lower, l.upper
                ));
            }
        }
        if let Some(s) = &l.stops {
            for (field, v) in [("extension", s.extension), ("compression", s.compression)] {
                if let Some(v) = v {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(format!("{what}: stops.{field} must be a positive free travel, got {v} m (a travel of zero or less would put the link on its stop)"));
                    }
                }
            }
            if s.extension.is_none() && s.compression.is_none() {
                return Err(format!("{what}: stops gives neither extension nor compression travel (m); give at least one, e.g. stops = {{ extension = 0.05, compression = 0.05, k = 2.0e5, c = 500.0 }}"));
            }
            positive(&what, "stops.k", s.k, "N/m")?;
            non_negative(&what, "stops.c", s.c, "N·s/m")?;
        }
    }
    ground_path(m)?;
    if let Some(seat) = &m.model.seat {
        if m.body_index(seat).is_none() {
            return Err(format!("model.seat '{seat}' is not a body"));
        }
    }
    if let Some(p) = &m.model.seat_point {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(format!("model.seat_point ({}, {}, {}) m must be finite", p.x, p.y, p.z));
        }
        let Some(seat) = m.seat_body() else {
            return Err("model.seat_point is given but the model has no seat body (model.seat, or a body named 'seat')".into());
        };
        let below = m.bodies_below(seat);
        if !below.contains(&p.body) {
            return Err(format!(
                "model.seat_point body '{}' is not on the vehicle under the seat '{seat}'{}",
                p.body,
                if below.is_empty() { " (the seat stands on no body)".to_string() } else { format!(" (the seat stands on: {})", below.join(", ")) }
            ));
        }
    }
    Ok(())
}

fn positive(what: &str, field: &str, v: f64, unit: &str) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{what}: {field} must be positive and finite, got {v} {unit}"))
    }
}

fn non_negative(what: &str, field: &str, v: f64, unit: &str) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{what}: {field} must be finite and not negative, got {v} {unit}"))
    }
}

/// Every body must reach a road contact through springs; otherwise the stiffness matrix is
/// singular and the body drifts away under any load.
fn ground_path(m: &Model) -> Result<(), String> {
    let n = m.bodies.len();
    let mut grounded = vec![false; n];
    for l in m.links.iter().filter(|l| l.k > 0.0) {
        if let (Some(u), Some(LowerEnd::Contact(_))) = (m.body_index(&l.upper), m.lower_end(l)) {
            grounded[u] = true;
        }
    }
    loop {
        let mut changed = false;
        for l in m.links.iter().filter(|l| l.k > 0.0) {
            if let (Some(u), Some(LowerEnd::Body(b))) = (m.body_index(&l.upper), m.lower_end(l)) {
                if grounded[u] != grounded[b] {
                    grounded[u] = true;
                    grounded[b] = true;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let floating: Vec<&str> = (0..n).filter(|&i| !grounded[i]).map(|i| m.bodies[i].name.as_str()).collect();
    if floating.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "body '{}' has no path through springs to a road contact, so under gravity it has no static equilibrium (the stiffness matrix is singular; end-stops do not count, they are not engaged at rest){}",
            floating[0],
            if floating.len() > 1 { format!("; so do: {}", floating[1..].join(", ")) } else { String::new() }
        ))
    }
}
