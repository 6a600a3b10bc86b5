//! `wbv run`: the main job, the paper's half car over wbv's default road, beside Table 2.

use super::simulate::{print_human, simulate, write_outputs, RoadArgs, RunOptions};
use crate::output::{out_default, print_json, print_written, with_output, OutputArgs};
use crate::report::simulation::PaperTable;
use anyhow::{Context, Result};
use clap::Args;
use std::path::Path;

/// The paper's Table 2: r.m.s. accelerations (m/s²) of each mass over 120 s, as printed.
/// It cannot be reproduced by any single sinusoid (docs/errata.md, Table 2); shown for comparison only.
const PAPER_TABLE_2: [(&str, f64); 8] =
    [("head", 0.24), ("upper_torso", 0.30), ("viscera", 0.31), ("lower_torso", 0.53), ("seat", 0.86), ("body", 1.77), ("front_wheel", 2.37), ("rear_wheel", 1.58)];

const WHY_DIFFERENT: &str = "Why the columns differ: the paper gives no excitation (amplitude, frequency, phase) and its \
Table 2 cannot be reproduced by any single sinusoid of its own model: for a sinusoid the ratios seat/body, \
lower torso/seat, viscera/lower torso and head/upper torso depend on frequency alone, and Table 2's ratios call \
for five different frequencies (about 1.8, 9, 20, 24 and 43 Hz); below about 30 Hz this occupant's head always \
moves more than its upper torso, the opposite of Table 2 (docs/errata.md, Table 2). wbv is not tuned to Table 2.";

/// The fraction of its start to which the slowest free motion has decayed when `wbv run`
/// starts judging ISO 2631.
const SETTLE_FRACTION: f64 = 0.01;

/// The main job: the paper's 8-DOF half car, 120 s over wbv's default road, judged by ISO 2631.
#[derive(Args)]
#[command(after_help = "Examples:\n  wbv run\n  wbv run --out results/ --hours 6 --timeseries\n  wbv run --json\n  wbv run --road iso8608:C --speed 3 --seed 7")]
#[command(mut_arg("out", out_default("Folder for the results", "wbv-out")))]
pub struct RunArgs {
    #[command(flatten)]
    pub output: OutputArgs,
    /// Also write PNG copies of the plots.
    #[arg(long)]
    pub png: bool,
    /// Also write timeseries.csv: every output at every sample (about 65 MB for the 120 s run;
    /// not written by default, the report and summary.json hold the results).
    #[arg(long)]
    pub timeseries: bool,
    #[command(flatten)]
    pub options: RunOptions,
    #[command(flatten)]
    pub road: RoadArgs,
}

/// Runs `wbv run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let model = wbv::presets::load("saravanan-half-car", &[])?;
    // Table 2 is the whole run's r.m.s., as the paper computes it; ISO 2631 judges the driver's
    // day, of which the start-up from rest is no part: it is left out, for as long as the
    // slowest mode takes to decay to 1 %.
    let mut options = args.options.clone();
    let mut settle_note = None;
    if options.settle.is_none() {
        let sys = wbv::LinearSystem::assemble(&model)?;
        let t = wbv::freq::modes::modal_analysis(&sys)?.settling_time_s(SETTLE_FRACTION);
        let t = if t.is_finite() { (t * 100.0).ceil() / 100.0 } else { 0.0 };
        let t = t.min((options.duration - 1.0).max(0.0));
        options.settle = Some(t);
        settle_note = Some(format!(
            "The r.m.s. table (beside Table 2) covers the whole run from rest, as the paper computes it; ISO 2631 judges the run after its first {t:.2} s, the time the slowest mode takes to decay to 1 % (give --settle to choose)."
        ));
    }
    let compute = || {
        let mut outcome = simulate(model, &args.road, &options, false, true)?;
        outcome.summary.notes.push(WHY_DIFFERENT.into());
        outcome.summary.notes.extend(settle_note.clone());
        Ok(outcome)
    };
    let write = |dir: &Path, outcome: &_| write_outputs(dir, outcome, Some(PaperTable { rows: &PAPER_TABLE_2, why: WHY_DIFFERENT }), args.png, args.timeseries);
    let (outcome, written) = with_output(&args.output, compute, write)?;
    let written = written.context("wbv run always writes its folder")?;
    if args.output.json {
        let mut v = serde_json::to_value(&outcome.summary)?;
        v["paper_table_2_rms_acceleration"] = serde_json::json!(PAPER_TABLE_2.iter().map(|(n, a)| (n.to_string(), *a)).collect::<std::collections::BTreeMap<_, _>>());
        v["output_folder"] = serde_json::json!(written.display().to_string());
        print_json(&v)?;
    } else {
        let paper = |name: &str| PAPER_TABLE_2.iter().find(|(n, _)| *n == name).map(|(_, a)| format!("{a:.2}"));
        print_human(&outcome.summary, Some(("paper Table 2 r.m.s. (m/s²)", &paper)));
        if args.timeseries {
            print_written(&written, "report.html, timeseries.csv, summary.json, *.svg");
        } else {
            print_written(&written, "report.html, summary.json, *.svg; the time series with --timeseries");
        }
        println!("Report: {}", written.join("report.html").display());
    }
    Ok(())
}
