//! A `--nonlinear` run of a model: the piecewise-linear simulation of the library
//! (`wbv::sim::piecewise`) with the seat's spikes annotated. Its summary is data
//! (`crate::outcome::simulation::NonlinearSummary`); its tables are rendered in
//! `crate::render::nonlinear`.

use crate::outcome::simulation::{NonlinearSummary, METHOD};
use anyhow::Result;
use wbv::model::Statics;
use wbv::road::RoadInput;
use wbv::sim::piecewise::PiecewiseSimulator;
use wbv::sim::TimeResponse;
use wbv::{LinearSystem, Model};

/// Runs `model` with its unilateral tyres and end-stops over `road`, every output recorded;
/// the seat's acceleration spikes on the stops annotated.
pub fn run(model: &Model, sys: &LinearSystem, statics: &Statics, road: &mut dyn RoadInput, samples: usize, rate_hz: f64) -> Result<(TimeResponse, NonlinearSummary)> {
    let sim = PiecewiseSimulator::new(model, sys, statics, rate_hz)?;
    let rows: Vec<usize> = (0..sim.output_map().names.len()).collect();
    let mut run = sim.run(road, samples, &rows)?;
    if let Some(seat) = model.seat_body() {
        run.outcome.annotate_seat(&run.response, seat, sim.elements());
    }
    Ok((run.response, NonlinearSummary { method: METHOD, outcome: run.outcome, sag_warnings: statics.sag_warnings() }))
}
