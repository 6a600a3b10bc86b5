//! `wbv random MODEL --class D --speed 3`: the r.m.s. response to an ISO 8608 random road,
//! from the frequency domain (no time run), by the frequency integral or a Lyapunov equation.

use super::{check_hours, check_speed};
use crate::output::print_json;
use crate::table::Table;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use wbv::assembly::OutputKind;
use wbv::freq::random::{
    random_response_integral, random_response_lyapunov, DelayModel, FrequencyGrid, RandomResponse, RandomRoad, RoadGeometry, RoadSpectrum, TrackCorrelation, WeightedRow,
};
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::sim::validity::LinearValidity;
use wbv::LinearSystem;
use wbv_iso2631::assessment::{Finding, FindingKind};

/// How the variances are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// ∫|H|²·S_road df over the ISO 8608 band, front/rear delays exact.
    Integral,
    /// Lyapunov equation on the model with a road shaping filter, the Wk filter and the
    /// wheelbase delay as a Padé approximant (spectrum Gd(n0)·n0²/(n² + n_min²)).
    Lyapunov,
    /// Both, on the same rational road spectrum, and their difference.
    Both,
}

/// Relation of the left and right tracks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Tracks {
    /// Left and right tracks identical (no roll input).
    Identical,
    /// Left and right tracks independent.
    Independent,
}

/// The r.m.s. response to an ISO 8608 random road, without a time run.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("random_road").required(true).args(["class", "gd"])))]
#[command(
    after_help = "Examples:\n  wbv random saravanan-half-car --class C --speed 2\n  wbv random saravanan-full-car --class D --speed 3 --tracks independent --method both\n  wbv random my-tractor.toml --gd 2e-4 --speed 4 --json"
)]
pub struct RandomArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    /// ISO 8608 class A–H (geometric mean Gd(n0) of the class).
    #[arg(long, value_name = "A-H")]
    pub class: Option<String>,
    /// Explicit Gd(n0) at n0 = 0.1 cycles/m, m³.
    #[arg(long, value_name = "M3")]
    pub gd: Option<f64>,
    /// Forward speed, m/s.
    #[arg(long, value_name = "M/S", default_value_t = 2.0, allow_hyphen_values = true)]
    pub speed: f64,
    /// Left and right tracks.
    #[arg(long, value_enum, default_value_t = Tracks::Identical)]
    pub tracks: Tracks,
    /// Method of the variances.
    #[arg(long, value_enum, default_value_t = Method::Integral)]
    pub method: Method,
    /// Order of the Padé approximant of the wheelbase delay (Lyapunov).
    #[arg(long, value_name = "N", default_value_t = 6)]
    pub pade: usize,
    /// Hours of such driving per working day, for A(8). Without it no day is assumed: the
    /// verdict gives the hours a day to the action and limit values.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub hours: Option<f64>,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// One output's r.m.s. (its SI unit), by each method computed.
#[derive(Serialize)]
struct Row {
    name: String,
    quantity: &'static str,
    unit: &'static str,
    rms: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_lyapunov: Option<f64>,
}

/// One seat axis's weighted r.m.s., m/s².
#[derive(Serialize)]
struct SeatAxisRms {
    axis: wbv_iso2631::Axis,
    weighting: wbv_iso2631::Weighting,
    aw: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    aw_lyapunov: Option<f64>,
}

#[derive(Serialize)]
struct Report {
    model: String,
    road: String,
    speed_mps: f64,
    method: String,
    outputs: Vec<Row>,
    /// The seat's weighted r.m.s. per axis (x, y with Wd; z with Wk), by each method computed.
    seat_axes: Vec<SeatAxisRms>,
    /// The ISO 2631 assessment of the seat (docs/assessment.md), from seat_axes; its findings of
    /// kind `model` say where the linear answer stops holding.
    iso2631: Option<wbv_iso2631::Assessment>,
    /// What a part swap replaced (`--vehicle/--seat/--occupant/--mount`), which seat axes are
    /// judged and why, the method's remarks; absent when there is none of these.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<String>,
    /// Whether the linear answer holds, from the Gaussian r.m.s. of every tyre force and
    /// stop-link deflection: P(total tyre load < 0), P(beyond a stop) (docs/nonlinear.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    linear_validity: Option<LinearValidity>,
}

/// Runs `wbv random`.
pub fn run(args: &RandomArgs) -> Result<()> {
    let model = args.model.resolve()?;
    let sys = LinearSystem::assemble(&model)?;
    let profile = match (&args.class, args.gd) {
        (Some(c), None) => Iso8608::class(c.parse::<RoadClass>()?),
        (None, Some(gd)) => Iso8608 { gd_n0_m3: gd, ..Iso8608::class(RoadClass::A) },
        // The argument parser's group lets exactly one through; this arm only completes the match.
        _ => bail!("give the road as --class A–H or --gd Gd(n0) in m³"),
    };
    profile.check()?;
    check_speed(args.speed)?;
    check_hours(args.hours)?;
    let map = sys.outputs();
    let rows: Vec<usize> = map
        .rows_of(OutputKind::Acceleration)
        .chain(map.rows_of(OutputKind::SeatAxis))
        .chain(map.rows_of(OutputKind::Displacement))
        .chain(map.rows_of(OutputKind::Deflection))
        .collect();
    let seat_axes = wbv::seat_axes::seat_axes(&sys, &map);
    let weighted: Vec<WeightedRow> = seat_axes.iter().map(|a| a.weighted()).collect();
    let tracks = match args.tracks {
        Tracks::Identical => TrackCorrelation::Identical,
        Tracks::Independent => TrackCorrelation::Independent,
    };
    let geometry = RoadGeometry::new(&model, args.speed)?;
    let road = |spectrum| RandomRoad { profile, speed_mps: args.speed, tracks, spectrum };
    let integral = |spectrum| -> Result<RandomResponse> {
        let r = road(spectrum);
        let grid = FrequencyGrid::default_for(&r, &sys);
        Ok(random_response_integral(&sys, &map, &rows, &weighted, r, geometry.clone(), DelayModel::Exact, grid)?)
    };
    let lyap = || -> Result<RandomResponse> { Ok(random_response_lyapunov(&sys, &map, &rows, &weighted, road(RoadSpectrum::FirstOrder), &geometry, args.pade)?) };
    let (main, second) = match args.method {
        Method::Integral => (integral(RoadSpectrum::IsoBand)?, None),
        Method::Lyapunov => (lyap()?, None),
        Method::Both => (integral(RoadSpectrum::FirstOrder)?, Some(lyap()?)),
    };
    let mut method = main.method.clone();
    if let Some(s) = &second {
        method = format!("{method}; and {}", s.method);
    }
    let outputs: Vec<Row> = (0..rows.len())
        .map(|i| Row {
            name: main.names[i].clone(),
            quantity: main.kinds[i].name(),
            unit: main.units[i],
            rms: main.rms[i],
            rms_lyapunov: second.as_ref().map(|s| s.rms[i]),
        })
        .collect();
    let seat_rms: Vec<SeatAxisRms> = seat_axes
        .iter()
        .zip(&weighted)
        .enumerate()
        .map(|(i, (a, w))| SeatAxisRms { axis: a.axis, weighting: w.weighting, aw: main.weighted_rms[i], aw_lyapunov: second.as_ref().map(|s| s.weighted_rms[i]) })
        .collect();
    // The Gaussian response is linear about the static equilibrium: how often would a tyre pull
    // or a stop be passed? Always by the integral over the ISO band.
    let (linear_validity, findings) = match Statics::new(&model, &sys, STANDARD_GRAVITY) {
        Ok(st) => {
            let v = LinearValidity::from_random(&model, &sys, &st, road(RoadSpectrum::IsoBand))?;
            let f = v.warnings.iter().map(|w| Finding::new(FindingKind::Model, w.message())).collect();
            (Some(v), f)
        }
        Err(e) => (None, vec![Finding::new(FindingKind::Model, format!("the linear answer cannot be judged against the model's nonlinear links: {e}"))]),
    };
    let iso2631 = if seat_axes.is_empty() {
        None
    } else {
        use wbv_iso2631::assessment::{assess_levels, AxisLevels, Setup, VdvBasis};
        let levels: Vec<_> = seat_axes.iter().zip(&seat_rms).map(|(a, r)| (a.spec(), AxisLevels { aw: r.aw, basis: VdvBasis::Gaussian })).collect();
        // A random road is stationary: its VDV over 8 h of it, for a Gaussian response.
        Some(assess_levels(Setup::seat_health(args.hours), wbv_iso2631::exposure::EIGHT_HOURS_S, &levels, findings.clone(), Vec::new())?)
    };
    let mut notes = super::replaced_notes(&model);
    notes.extend(wbv::seat_axes::seat_axes_note(&sys));
    let report = Report {
        model: model.model.name.clone(),
        road: format!("ISO 8608, Gd(n0) = {:.4e} m³, w = {}, {}–{} cycles/m, tracks {:?}", profile.gd_n0_m3, profile.waviness, profile.n_min, profile.n_max, args.tracks)
            .to_lowercase()
            .replace("iso 8608", "ISO 8608")
            .replace("gd(n0)", "Gd(n0)"),
        speed_mps: args.speed,
        method,
        seat_axes: seat_rms,
        iso2631,
        linear_validity,
        outputs,
        notes,
    };
    if args.json {
        return print_json(&report);
    }
    println!("Random response of '{}' to {} at {} m/s", report.model, report.road, report.speed_mps);
    println!("Method: {}", report.method);
    for n in &report.notes {
        println!("Note: {n}");
    }
    println!();
    let mut header = vec!["output", "quantity", "r.m.s.", "unit"];
    if second.is_some() {
        header.push("r.m.s. (Lyapunov)");
    }
    let mut t = Table::new(header);
    for r in &report.outputs {
        let mut row = vec![r.name.clone(), r.quantity.to_string(), format!("{:.4e}", r.rms), r.unit.to_string()];
        if let Some(l) = r.rms_lyapunov {
            row.push(format!("{l:.4e}"));
        }
        t.row(row);
    }
    print!("{}", t.render());
    if second.is_some() {
        let tau = geometry.delays_s.iter().cloned().fold(0.0, f64::max);
        if tau > 0.0 {
            let wt = 2.0 * std::f64::consts::PI * wbv::sim::highest_mode_hz(&sys) * tau;
            println!(
                "\nThe Lyapunov route replaces the wheelbase delay ({tau:.3} s) by a Padé [{n}/{n}] approximant, close for ωτ up to about {n}; \
                 at the highest mode ωτ = {wt:.0}, so outputs driven at high frequency (wheels) differ most. The integral's delays are exact.",
                n = args.pade
            );
        }
    }
    for r in &report.seat_axes {
        if let Some(l) = r.aw_lyapunov {
            println!("\nSeat {} ({}): a_w = {:.4} m/s² by the integral, {l:.4} m/s² by Lyapunov.", r.axis, r.weighting, r.aw);
        }
    }
    if let Some(iso) = &report.iso2631 {
        println!();
        print!("{}", crate::render::assessment::assessment_text(iso, "Seat surface (frequency domain)"));
    } else if !findings.is_empty() {
        println!();
        for f in &findings {
            println!("warning: {}", f.message);
        }
    }
    Ok(())
}
