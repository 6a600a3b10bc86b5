//! The test rig: the seat part on a platform (its one base contact), loaded by a test person.
//!
//! **Persons.** ISO 10326-1 and the machine standards that apply it (ISO 7096, ISO 5007,
//! EN 13490) test with a light and a heavy person: [`TestPerson::light`] (55 kg) and
//! [`TestPerson::heavy`] (98 kg), a mass in [`LIGHT_RANGE_KG`] or [`HEAVY_RANGE_KG`]
//! otherwise. The ranges (52–55 kg and 98–103 kg) are wbv's reading of ISO 7096's test
//! persons, an assumption: no public source for them was read, and the standard's own text
//! was not available to check them.
//!
//! **The person as a model** (an assumption, said in every result's notes):
//! - [`Occupant::Rigid`] (the default): the person's whole mass added to the seat body, as
//!   the damping test's inert mass is. A rigid load has no resonance of its own, so it is the
//!   conservative reading of a seat on its own; a real person's apparent mass falls above
//!   about 5 Hz.
//! - [`Occupant::Biodynamic`]: an occupant preset scaled to the person's mass: every mass and
//!   inertia, stiffness and damping (bumpers too) multiplied by the same factor m/m₀, which
//!   keeps its natural frequencies, damping ratios and seat-to-head transmissibility and scales
//!   its apparent mass to the person. The whole person stands on the seat (no share on the
//!   feet), as the preset's own mass does.

use super::SeatTestError;
use crate::assembly::LinearSystem;
use crate::model::parts::mount_part;
use crate::model::{Model, Point};

/// Mass of the light test person, kg (ISO 10326-1 / ISO 7096: about 55 kg).
pub const LIGHT_PERSON_KG: f64 = 55.0;
/// Mass of the heavy test person, kg (ISO 10326-1 / ISO 7096: about 98 kg).
pub const HEAVY_PERSON_KG: f64 = 98.0;
/// Masses a light person may have, kg (52–55 kg; wbv's reading of ISO 7096, unchecked).
pub const LIGHT_RANGE_KG: (f64, f64) = (52.0, 55.0);
/// Masses a heavy person may have, kg (98–103 kg; wbv's reading of ISO 7096, unchecked).
pub const HEAVY_RANGE_KG: (f64, f64) = (98.0, 103.0);
/// The inert mass of the damping test, kg (ISO 7096: 75 kg).
pub const DAMPING_TEST_MASS_KG: f64 = 75.0;

/// A test person: a label and a mass.
#[derive(Debug, Clone, PartialEq)]
pub struct TestPerson {
    /// `light`, `heavy` or `N kg`.
    pub label: String,
    /// Total body mass, kg.
    pub mass_kg: f64,
}

impl TestPerson {
    /// The light person, 55 kg.
    pub fn light() -> TestPerson {
        TestPerson { label: "light".into(), mass_kg: LIGHT_PERSON_KG }
    }

    /// The heavy person, 98 kg.
    pub fn heavy() -> TestPerson {
        TestPerson { label: "heavy".into(), mass_kg: HEAVY_PERSON_KG }
    }

    /// A person of `mass_kg` (kg), which must lie in [`LIGHT_RANGE_KG`] or [`HEAVY_RANGE_KG`].
    pub fn with_mass(mass_kg: f64) -> Result<TestPerson, SeatTestError> {
        let within = |(lo, hi): (f64, f64)| mass_kg >= lo && mass_kg <= hi;
        if !(mass_kg.is_finite() && (within(LIGHT_RANGE_KG) || within(HEAVY_RANGE_KG))) {
            return Err(SeatTestError::PersonMass {
                got_kg: mass_kg,
                light_lo: LIGHT_RANGE_KG.0,
                light_hi: LIGHT_RANGE_KG.1,
                heavy_lo: HEAVY_RANGE_KG.0,
                heavy_hi: HEAVY_RANGE_KG.1,
            });
        }
        let label = if within(LIGHT_RANGE_KG) { "light" } else { "heavy" };
        Ok(TestPerson { label: format!("{label} ({mass_kg} kg)"), mass_kg })
    }

    /// Parses `light`, `heavy` or a mass in kg (`70`, `70kg`).
    pub fn parse(s: &str) -> Result<TestPerson, SeatTestError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "light" => Ok(TestPerson::light()),
            "heavy" => Ok(TestPerson::heavy()),
            other => {
                let n = other.trim_end_matches("kg").trim();
                let m: f64 = n.parse().map_err(|_| SeatTestError::TestPerson { text: s.to_string() })?;
                TestPerson::with_mass(m)
            }
        }
    }
}

/// How the person is modelled.
#[derive(Debug, Clone)]
pub enum Occupant {
    /// The person's mass added to the seat body.
    Rigid,
    /// An occupant part (one contact, its seat) scaled to the person's mass.
    Biodynamic {
        /// Its name (a preset or a file).
        name: String,
        /// The part as loaded.
        model: Box<Model>,
    },
}

impl Occupant {
    /// In words, for the output.
    pub fn describe(&self) -> String {
        match self {
            Occupant::Rigid => "a rigid mass added to the seat body (wbv's default; ISO 10326-1 uses real persons)".into(),
            Occupant::Biodynamic { name, .. } => {
                format!("the biodynamic occupant '{name}' scaled to the person's mass (masses, stiffnesses and dampings times the same factor: its frequencies and damping ratios kept)")
            }
        }
    }
}

/// A seat part on its platform, loaded, ready to analyse.
#[derive(Debug, Clone)]
pub struct TestRig {
    /// The loaded seat: one contact (the platform) and the seat body.
    pub model: Model,
    /// Its matrices.
    pub sys: LinearSystem,
    /// Name of the seat body (the seat surface the accelerometer is on).
    pub seat_body: String,
    /// Name of the base contact (the platform).
    pub platform: String,
    /// Mass on the seat, kg.
    pub load_kg: f64,
    /// What the load is, in words.
    pub load: String,
}

impl TestRig {
    /// `seat` (a seat part named `seat_name`) loaded by `mass_kg` (kg) modelled as `occupant`.
    /// No range check on the mass here: the persons are checked by [`TestPerson`], the damping
    /// test's inert mass is fixed.
    pub fn new(seat: &Model, seat_name: &str, mass_kg: f64, occupant: &Occupant) -> Result<TestRig, SeatTestError> {
        check_seat(seat, seat_name)?;
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(SeatTestError::LoadMass { kg: mass_kg });
        }
        let seat_body = seat.seat_body().map(str::to_string).ok_or_else(|| SeatTestError::NoSeatBody { seat: seat_name.to_string() })?;
        let platform = seat.contacts[0].name.clone();
        let mut model = seat.clone();
        let load = match occupant {
            Occupant::Rigid => {
                let i = model.body_index(&seat_body).ok_or_else(|| SeatTestError::NoSeatBody { seat: seat_name.to_string() })?;
                model.bodies[i].mass += mass_kg;
                model.model.notes.push(format!("Assumption (wbv): the test person ({mass_kg} kg) is a rigid mass added to the seat body '{seat_body}'."));
                format!("{mass_kg} kg rigid mass")
            }
            Occupant::Biodynamic { name, model: occ } => {
                let scaled = scale_occupant(occ, name, mass_kg)?;
                mount_part(&mut model, scaled, &seat_body, Point::default(), "occupant", name)
                    .map_err(|e| SeatTestError::Occupant { name: name.clone(), reason: e.to_string() })?;
                model
                    .model
                    .notes
                    .push(format!("Assumption (wbv): the test person is occupant '{name}' scaled to {mass_kg} kg (masses, stiffnesses and dampings times one factor)."));
                format!("{mass_kg} kg occupant '{name}' (scaled)")
            }
        };
        model.model.seat = Some(seat_body.clone());
        let sys = LinearSystem::assemble(&model)?;
        Ok(TestRig { model, sys, seat_body, platform, load_kg: mass_kg, load })
    }
}

/// Checks that `seat` is a seat part: one base contact and a seat body.
pub fn check_seat(seat: &Model, seat_name: &str) -> Result<(), SeatTestError> {
    if seat.contacts.len() != 1 {
        return Err(SeatTestError::BaseContact {
            seat: seat_name.to_string(),
            count: seat.contacts.len(),
            names: seat.contacts.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", "),
        });
    }
    match seat.seat_body() {
        Some(b) if seat.body_index(b).is_some() => Ok(()),
        _ => Err(SeatTestError::NoSeatBody { seat: seat_name.to_string() }),
    }
}

/// The occupant part `occ` with every mass, inertia, stiffness and damping times m/m₀.
fn scale_occupant(occ: &Model, name: &str, mass_kg: f64) -> Result<Model, SeatTestError> {
    let total: f64 = occ.bodies.iter().map(|b| b.mass).sum();
    if occ.contacts.len() != 1 || !(total > 0.0) {
        return Err(SeatTestError::Occupant {
            name: name.to_string(),
            reason: format!("an occupant part has one contact (its seat) and bodies of positive mass; it has {} contacts and {total} kg", occ.contacts.len()),
        });
    }
    let f = mass_kg / total;
    let mut m = occ.clone();
    for b in &mut m.bodies {
        b.mass *= f;
        for i in [&mut b.pitch_inertia, &mut b.roll_inertia].into_iter().flatten() {
            *i *= f;
        }
    }
    for l in &mut m.links {
        l.k *= f;
        l.c *= f;
        if let Some(s) = &mut l.stops {
            s.k *= f;
            s.c *= f;
        }
    }
    Ok(m)
}

/// The seat part of `model` for the seat test: `model` itself when it is one (one base
/// contact and a seat body), else the seat split from the vehicle and occupant by
/// [`crate::model::parts::split`] (its seat body and the links it stands on, over a base).
pub fn seat_part(model: &Model) -> Result<Model, SeatTestError> {
    let name = model.model.name.clone();
    let part = if model.contacts.len() == 1 && model.seat_body().is_some() { model.clone() } else { crate::model::parts::split(model).map_err(SeatTestError::from)?.1 };
    check_seat(&part, &name)?;
    Ok(part)
}
