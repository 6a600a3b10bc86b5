//! The seat's three axes as ISO 2631-1 judges a seated person's health: fore-aft x and lateral
//! y weighted by Wd with k = 1.4, vertical z by Wk with k = 1 (Table 1 of the standard), read
//! from the output rows `seat_x`, `seat_y` and `seat_z` that [`crate::assembly`] forms.
//!
//! Every analysis that judges the seat (time run, steady and random response, optimiser) takes
//! its axes from here, so they all judge the same axes with the same words.

use crate::assembly::{LinearSystem, OutputMap, SeatAxesMap};
use crate::freq::random::WeightedRow;
use wbv_iso2631::assessment::{weighting_for, AxisSpec, Setup};
use wbv_iso2631::Axis;

/// One axis of the seat: its ISO axis, its output row and where it comes from in words.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatAxis {
    /// x, y or z.
    pub axis: Axis,
    /// Row of the output map (m/s²).
    pub row: usize,
    /// Name of the row (`seat_x`, `seat_y`, `seat_z`, kind [`crate::assembly::OutputKind::SeatAxis`]).
    pub name: String,
    /// Where the values come from, for the assessment's `source` (`seat x (fore-aft)`).
    pub source: String,
}

impl SeatAxis {
    /// The axis to assess.
    pub fn spec(&self) -> AxisSpec {
        AxisSpec::new(self.axis, self.source.clone())
    }

    /// The row with the weighting ISO 2631-1 gives this axis on a seat, for the random response.
    pub fn weighted(&self) -> WeightedRow {
        let (weighting, _) = weighting_for(&Setup::seat_health(None), &self.spec(), &mut Vec::new()).expect("x, y and z on a seat always have a weighting");
        WeightedRow { row: self.row, weighting }
    }
}

/// The seat's axes that move in this model (a half car's seat has no lateral motion; a
/// quarter car's only vertical), x before y before z.
pub fn seat_axes(sys: &LinearSystem, map: &OutputMap) -> Vec<SeatAxis> {
    let Some(seat) = &sys.seat_axes else { return Vec::new() };
    map.seat_axes()
        .into_iter()
        .map(|(i, row)| {
            let (axis, word) = [(Axis::X, "x (fore-aft)"), (Axis::Y, "y (lateral)"), (Axis::Z, "z (vertical)")][i];
            SeatAxis { axis, row, name: map.names[row].clone(), source: format!("{} {word}", seat.seat) }
        })
        .collect()
}

/// What the seat's axes are, for the output's notes: the point they are taken at, whether the
/// accelerometer's gravity tilt is in, and which axes the model cannot move along.
pub fn seat_axes_note(sys: &LinearSystem) -> Option<String> {
    let s: &SeatAxesMap = sys.seat_axes.as_ref()?;
    let still: Vec<&str> = ["x", "y"].iter().enumerate().filter(|(i, _)| !s.moves(*i)).map(|(_, a)| *a).collect();
    Some(match still.len() {
        0 => format!("Seat axes: {}.", s.basis),
        1 => format!("Seat axes: {}; the seat cannot move along {} in this model, so it is not assessed.", s.basis, still[0]),
        _ => "Seat axes: z only: nothing under the seat pitches, rolls, surges or sways in this model, so its x and y are not assessed.".to_string(),
    })
}
