//! The simulation's tables for people, one formatting for the terminal and the report.

use crate::outcome::simulation::{DofSummary, Summary};
use crate::table::Table;

/// An extra column of the per-DOF table: its heading and its cell for a DOF name (`None`: –);
/// `wbv run` puts the paper's Table 2 beside wbv's figures.
pub type ExtraColumn<'a> = (&'a str, &'a dyn Fn(&str) -> Option<String>);

/// The columns of a DOF's row, for the terminal and the report.
pub const DOF_COLUMNS: [&str; 5] = ["DOF", "r.m.s. acceleration", "peak acceleration", "unit", "r.m.s. displacement (m or rad)"];

/// A DOF's row under [`DOF_COLUMNS`]: one formatting for the terminal and the report.
pub fn dof_cells(d: &DofSummary) -> Vec<String> {
    vec![
        d.name.clone(),
        format!("{:.4}", d.rms_acceleration),
        format!("{:.4}", d.peak_acceleration),
        d.acceleration_unit.to_string(),
        format!("{:.3e}", d.rms_displacement),
    ]
}

/// The per-DOF table (the paper's Table 2 form), with an optional extra column.
pub fn dof_table(summary: &Summary, extra: Option<ExtraColumn>) -> String {
    let mut header: Vec<String> = DOF_COLUMNS.iter().map(|c| c.to_string()).collect();
    if let Some((h, _)) = extra {
        header.push(h.to_string());
    }
    let mut t = Table::new(header);
    for d in &summary.dofs {
        let mut row = dof_cells(d);
        if let Some((_, f)) = extra {
            row.push(f(&d.name).unwrap_or_else(|| "–".into()));
        }
        t.row(row);
    }
    t.render()
}

/// The ISO 2631-1 block for people.
pub fn iso_text(summary: &Summary) -> String {
    match &summary.iso2631 {
        None => "ISO 2631-1: not assessed (see notes).\n".into(),
        Some(a) => crate::render::assessment::assessment_text(a, &format!("Seat surface ('{}')", summary.seat.as_deref().unwrap_or("seat"))),
    }
}
