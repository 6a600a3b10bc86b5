//! `wbv assess FILE [--rate HZ] [--columns x=ax,…] [--axis z] [--units m/s2|g] [--scale S]
//! [--position P] [--purpose health|comfort] [--weighting z=Wk]… [--hours H] [--json] [--out DIR]`:
//! ISO 2631-1 assessment of a measured record, streamed block by block (constant memory).

use crate::output::{create_file, out_help, print_json, print_written, with_output, write_json, OutputArgs};
use crate::table::Table;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use wbv_iso2631::exposure::{self, format_hours, VdvOperation};
use wbv_iso2631::record::{parse_mapping, CsvOptions, CsvRecord, RecordSource, Units, WavOptions, WavRecord};
use wbv_iso2631::zones::{self, CautionZone};
use wbv_iso2631::{axis_weighting, vibration_total_value, Axis, AxisProcessor, Position, Purpose, Weighting};

/// Samples per axis read and processed at a time.
const BLOCK: usize = 4096;

/// Assess a measured record (CSV or WAV) by ISO 2631-1: per-axis weighted r.m.s., MTVV, VDV,
/// MSDV, peak and crest factor, the total value, the day's exposure (Directive 2002/44/EC),
/// the Annex B caution zone and a verdict. The record is streamed, never held in memory.
///
/// CSV: a header row naming the columns; a time column (t, time, time_s or t_s, in s) or
/// --rate. Axes are found by column name (x, ax, acc_x, a_x; likewise y, z, rx, ry, rz) or
/// mapped with --columns. WAV (.wav): one channel per axis (x, y, z by default), integer
/// samples normalised to ±1 full scale and multiplied by --scale.
#[derive(Args)]
#[command(after_help = "Examples:\n  wbv assess ride.csv\n  wbv assess ride.csv --columns x=acc_fwd,y=acc_lat,z=acc_vert --units g --hours 6\n  wbv assess seat_z.csv --axis z --rate 1000 --json\n  wbv assess ride.wav --scale 49.05 --out ride-report/\n  wbv assess backrest.csv --position seat-back --purpose comfort --weighting x=Wc")]
#[command(mut_arg("out", out_help("Write summary.json and metrics.csv (one row per axis) to this folder")))]
pub struct AssessArgs {
    /// The record: a CSV file, or a WAV file (by its .wav extension).
    pub file: PathBuf,
    /// Sampling rate, Hz (CSV without a time column; given, it is used instead of one).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// Name of the CSV time column, s (default: t, time, time_s or t_s).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// Map axes to CSV columns, e.g. `x=ax,y=ay,z=az` (for WAV: channel numbers, `z=1`).
    #[arg(long, value_name = "AXIS=COLUMN,…")]
    pub columns: Option<String>,
    /// Assess this axis only; a record with a single data column is taken to be this axis.
    #[arg(long, value_name = "AXIS")]
    pub axis: Option<String>,
    /// Unit of the values (CSV) or of --scale (WAV): m/s2 or g.
    #[arg(long, value_name = "UNIT", default_value = "m/s2")]
    pub units: String,
    /// WAV only: physical value of one full-scale unit, m/s² (or g with --units g).
    #[arg(long, value_name = "FACTOR", allow_hyphen_values = true)]
    pub scale: Option<f64>,
    /// Where the vibration enters the body: seat, seat-back, feet, standing, recumbent, recumbent-head.
    #[arg(long, value_name = "POSITION", default_value = "seat")]
    pub position: String,
    /// health (ISO 2631-1 §7, Annex B; seat only) or comfort (§8, Annex C). Default: health on
    /// the seat, comfort elsewhere.
    #[arg(long, value_name = "PURPOSE")]
    pub purpose: Option<String>,
    /// Override the position's weighting of an axis, e.g. `z=Wk` (Wb Wc Wd We Wf Wh Wj Wk Wm);
    /// repeatable or comma-separated.
    #[arg(long = "weighting", value_name = "AXIS=W")]
    pub weightings: Vec<String>,
    /// Hours of such exposure per working day, for A(8), the daily VDV and the zones
    /// (default: the record's own length).
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub hours: Option<f64>,
    /// Also compute the ISO 2631-5 spinal dose of the vertical axis (it is computed anyway when
    /// the crest factor is above 9, where the standard calls for it).
    #[arg(long)]
    pub shock: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The metrics of one axis, SI units (rad/s² for rotational axes).
#[derive(Serialize)]
pub struct AxisSummary {
    pub axis: String,
    /// The CSV column or WAV channel it was read from.
    pub source: String,
    pub weighting: String,
    /// ISO 2631-1 multiplying factor for the position and purpose (m/rad for rotations).
    pub k: f64,
    /// Unit of aw, mtvv, peak: m/s² or rad/s².
    pub unit: &'static str,
    /// Weighted r.m.s. a_w.
    pub aw: f64,
    /// Maximum transient vibration value (1 s linear running r.m.s.).
    pub mtvv: f64,
    /// The same with exponential averaging (τ = 1 s).
    pub mtvv_exponential: f64,
    /// Vibration dose value over the record, m/s^1.75.
    pub vdv: f64,
    /// Motion sickness dose value (Wf), m/s^1.5: vertical axis only, null otherwise.
    pub msdv: Option<f64>,
    /// Motion sickness incidence K_m·MSDV (K_m = 1/3), %: with msdv.
    pub msi_percent: Option<f64>,
    /// Largest |a_w|.
    pub peak: f64,
    pub crest_factor: f64,
    pub mtvv_ratio: f64,
    pub vdv_ratio: f64,
    /// The standard's warnings that the basic method alone is not sufficient.
    pub warnings: Vec<String>,
}

/// The day's exposure on the Directive's basis.
#[derive(Serialize)]
pub struct ExposureSummary {
    pub basis: &'static str,
    /// Daily exposure duration used, h.
    pub hours_per_day: f64,
    /// The governing (highest) axis A(8), m/s².
    pub a8: f64,
    /// A(8) of 1.4·a_wx, 1.4·a_wy, a_wz, m/s² (null for an axis not in the record).
    pub a8_x: Option<f64>,
    pub a8_y: Option<f64>,
    pub a8_z: Option<f64>,
    pub governing_axis: String,
    /// Highest daily VDV (1.4·VDV for x, y), m/s^1.75.
    pub vdv_day: f64,
    pub vdv_governing_axis: String,
    pub action_value_a8: f64,
    pub limit_value_a8: f64,
    pub action_value_vdv: f64,
    pub limit_value_vdv: f64,
    pub exceeds_action_value: bool,
    pub exceeds_limit_value: bool,
    /// Hours a day at this level for A(8) to reach 0.5 m/s² (governing axis; null: never).
    pub hours_to_action_value: f64,
    /// Hours a day at this level for A(8) to reach 1.15 m/s² (null: never).
    pub hours_to_limit_value: f64,
    /// Hours a day for the daily VDV to reach 9.1 m/s^1.75.
    pub hours_to_action_vdv: f64,
    /// Hours a day for the daily VDV to reach 21 m/s^1.75.
    pub hours_to_limit_vdv: f64,
}

/// ISO 2631-1 Annex B health guidance caution zone for the day.
#[derive(Serialize)]
pub struct ZoneSummary {
    pub basis: &'static str,
    pub hours_per_day: f64,
    /// The highest k·a_w of the translational axes, m/s².
    pub aw: f64,
    pub axis: String,
    /// Zone boundaries at this daily duration by eq. (B.1), m/s².
    pub bounds_sqrt: (f64, f64),
    /// Zone by eq. (B.1), a_w·T^½.
    pub zone_sqrt: CautionZone,
    /// Zone by eq. (B.2), a_w·T^¼.
    pub zone_fourth: CautionZone,
    /// Zone of the daily VDV (8.5–17 m/s^1.75).
    pub zone_vdv: CautionZone,
    pub meaning: &'static str,
}

/// ISO 2631-5:2018 vertical multiple-shock assessment of the seat.
#[derive(Serialize)]
pub struct ShockSummary {
    /// Whether the crest factor (> 9) calls for it.
    pub recommended: bool,
    /// Acceleration dose D_z of the record, m/s².
    pub dz: f64,
    /// Daily dose D_zd for the working day, m/s².
    pub dzd: f64,
    /// Daily compressive stress S_ed, MPa.
    pub sed_mpa: f64,
    /// Number of spinal response peaks counted.
    pub peaks: u64,
    /// What the figures rest on.
    pub basis: &'static str,
}

/// Everything `wbv assess` reports.
#[derive(Serialize)]
pub struct Summary {
    pub file: String,
    /// "csv" or "wav".
    pub format: &'static str,
    pub rate_hz: f64,
    pub duration_s: f64,
    pub samples: u64,
    pub position: String,
    pub purpose: String,
    pub axes: Vec<AxisSummary>,
    /// Vibration total value a_v = √Σ(k·a_w)², m/s².
    pub total_value: f64,
    /// ISO 2631-1 Annex C comfort labels of a_v (comfort purpose only).
    pub comfort: Option<Vec<&'static str>>,
    /// Null when the record has no translational axis.
    pub exposure: Option<ExposureSummary>,
    /// Null for the comfort purpose or without a translational axis.
    pub zones: Option<ZoneSummary>,
    /// ISO 2631-5 spinal dose of the seat's vertical axis, when called for (crest factor > 9)
    /// or asked for (--shock); null otherwise.
    pub iso2631_5: Option<ShockSummary>,
    /// The judgement in plain language.
    pub verdict: String,
    /// Warnings of every axis and of the exposure.
    pub warnings: Vec<String>,
    pub notes: Vec<String>,
}

/// One axis being assessed: where its samples are in the reader's blocks, and its processor.
struct Slot {
    index: usize,
    axis: Axis,
    source: String,
    weighting: Weighting,
    k: f64,
    proc: AxisProcessor,
}

fn is_wav(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("wav"))
}

fn parse_axis(s: &str, what: &str) -> Result<Axis> {
    s.parse::<Axis>().with_context(|| format!("{what} '{s}'"))
}

/// `--weighting` values: "z=Wk", comma-separated and repeatable.
fn parse_weightings(items: &[String]) -> Result<Vec<(Axis, Weighting)>> {
    let mut out: Vec<(Axis, Weighting)> = Vec::new();
    for item in items {
        for part in item.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let Some((a, w)) = part.split_once('=') else {
                bail!("--weighting '{part}': expected AXIS=WEIGHTING, e.g. z=Wk");
            };
            let axis = parse_axis(a.trim(), "--weighting: axis")?;
            let w: Weighting = w.trim().parse().with_context(|| format!("--weighting '{part}'"))?;
            if out.iter().any(|(x, _)| *x == axis) {
                bail!("--weighting: axis {axis} is given twice");
            }
            out.push((axis, w));
        }
    }
    Ok(out)
}

/// The column names of a CSV file's header row, or None when it cannot be read (the record
/// reader then reports why).
fn peek_header(path: &Path) -> Option<Vec<String>> {
    let f = std::fs::File::open(path).ok()?;
    let mut r = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).comment(Some(b'#')).from_reader(std::io::BufReader::new(f));
    let h = r.headers().ok()?;
    Some(h.iter().map(str::to_string).collect())
}

const TIME_NAMES: [&str; 5] = ["t", "time", "time_s", "t_s", "time (s)"];

/// Opens the record; returns the reader, the (source index, axis, source name) to assess, and
/// whether the axes were named by the user (an undefined one is then an error, not skipped).
#[allow(clippy::type_complexity)]
fn open_record(args: &AssessArgs, units: Units, notes: &mut Vec<String>) -> Result<(Box<dyn RecordSource>, Vec<(usize, Axis, String)>, bool, &'static str)> {
    let file = args.file.display().to_string();
    let only = args.axis.as_deref().map(|a| parse_axis(a, "--axis")).transpose()?;
    let explicit = args.columns.is_some() || only.is_some();
    if is_wav(&args.file) {
        if args.rate.is_some() {
            bail!("--rate: a WAV file carries its own sampling rate ({file})");
        }
        if args.time_column.is_some() {
            bail!("--time-column applies to CSV records, not to the WAV file {file}");
        }
        let scale = match args.scale {
            Some(s) => s,
            None => {
                notes.push("No --scale given: one full-scale unit is taken as 1 m/s² (integer samples are normalised to ±1 first).".into());
                1.0
            }
        };
        let rec = WavRecord::open(&args.file, &WavOptions { scale, units, channel_axes: Vec::new() })?;
        let channels = rec.axes().len();
        let mut sel: Vec<(usize, Axis, String)> = Vec::new();
        if let Some(m) = &args.columns {
            let mapping = parse_mapping(m).context("--columns")?;
            for (axis, ch) in mapping {
                if only.is_some_and(|o| o != axis) {
                    continue;
                }
                let n: usize = ch.trim_start_matches(|c: char| c.is_ascii_alphabetic()).parse().ok().filter(|&n| n >= 1).with_context(|| {
                    format!("--columns {axis}={ch}: a WAV channel is a number from 1 to {channels} ({file})")
                })?;
                if n > channels {
                    bail!("--columns {axis}={ch}: {file} has {channels} channel(s)");
                }
                sel.push((n - 1, axis, format!("channel {n}")));
            }
            if sel.is_empty() {
                bail!("--axis {}: not in the --columns mapping", only.map(|a| a.to_string()).unwrap_or_default());
            }
        } else if let Some(a) = only {
            if channels != 1 {
                bail!("--axis {a}: {file} has {channels} channels; say which one with --columns {a}=N");
            }
            sel.push((0, a, "channel 1".into()));
        } else {
            sel = rec.axes().iter().enumerate().map(|(i, &a)| (i, a, format!("channel {}", i + 1))).collect();
            if channels > 1 {
                notes.push(format!(
                    "WAV channels taken as axes {} in order (map them with --columns).",
                    sel.iter().map(|s| s.1.name()).collect::<Vec<_>>().join(", ")
                ));
            }
        }
        return Ok((Box::new(rec), sel, explicit, "wav"));
    }
    if args.scale.is_some() {
        bail!("--scale applies to WAV records; for {file} give --units g if the values are in g");
    }
    let header = peek_header(&args.file);
    if let Some(h) = &header {
        if !h.is_empty() && h.iter().all(|c| !c.is_empty() && c.parse::<f64>().is_ok()) {
            bail!("{file}:1: the first line holds numbers, not column names: a CSV record needs a header row (e.g. t,x,y,z)");
        }
    }
    let mut opts = CsvOptions { rate_hz: args.rate, time_column: args.time_column.clone(), mapping: Vec::new(), only_axes: Vec::new(), units: Some(units) };
    if let Some(m) = &args.columns {
        opts.mapping = parse_mapping(m).context("--columns")?;
        opts.only_axes = only.into_iter().collect();
    } else if let Some(a) = only {
        // A single data column is this axis, whatever its name.
        let data: Vec<&String> = header
            .iter()
            .flatten()
            .filter(|c| !c.is_empty())
            .filter(|c| match &args.time_column {
                Some(t) => !c.eq_ignore_ascii_case(t),
                None => !TIME_NAMES.iter().any(|t| c.eq_ignore_ascii_case(t)),
            })
            .collect();
        if data.len() == 1 {
            opts.mapping = vec![(a, data[0].clone())];
        } else {
            opts.only_axes = vec![a];
        }
    }
    let rec = CsvRecord::open(&args.file, &opts)?;
    let names: Vec<String> = match &header {
        Some(h) => h.clone(),
        None => rec.header().to_vec(),
    };
    // Recover the column of each axis for the report.
    let sel = rec
        .axes()
        .iter()
        .enumerate()
        .map(|(i, &a)| {
            let col = opts
                .mapping
                .iter()
                .find(|(x, _)| *x == a)
                .map(|(_, c)| c.clone())
                .or_else(|| {
                    let n = a.name();
                    [n.to_string(), format!("a{n}"), format!("acc_{n}"), format!("a_{n}")]
                        .into_iter()
                        .find_map(|d| names.iter().find(|h| h.eq_ignore_ascii_case(&d)).cloned())
                })
                .unwrap_or_else(|| a.name().to_string());
            (i, a, col)
        })
        .collect();
    Ok((Box::new(rec), sel, explicit, "csv"))
}

/// Reads, weights and judges the record.
pub fn assess(args: &AssessArgs) -> Result<Summary> {
    let file = args.file.display().to_string();
    let mut notes = Vec::new();
    let position: Position = args.position.parse().context("--position")?;
    let purpose: Purpose = match &args.purpose {
        Some(p) => p.parse().context("--purpose")?,
        None if position == Position::Seat => Purpose::Health,
        None => {
            notes.push(format!(
                "ISO 2631-1 gives health guidance (Annex B) for the seat surface only; the {position} is assessed for comfort."
            ));
            Purpose::Comfort
        }
    };
    let units: Units = args.units.parse().context("--units")?;
    let overrides = parse_weightings(&args.weightings)?;
    if let Some(h) = args.hours {
        if !(h.is_finite() && h > 0.0 && h <= 24.0) {
            bail!("--hours must be more than 0 and at most 24 (a working day), got {h} h");
        }
    }
    if let Some(r) = args.rate {
        if !(r.is_finite() && r > 0.0) {
            bail!("--rate must be a positive number of Hz, got {r}");
        }
    }
    if !args.file.exists() {
        bail!("{file}: no such file");
    }

    let (mut src, sel, explicit, format) = open_record(args, units, &mut notes)?;
    let rate = src.rate_hz();
    if units == Units::G && sel.iter().any(|s| s.1.is_rotational()) {
        bail!("--units g: rotational axes (rx, ry, rz) are in rad/s², not g ({file})");
    }
    for (a, _) in &overrides {
        if !sel.iter().any(|s| s.1 == *a) {
            bail!(
                "--weighting {a}=…: {file} has no {a} axis being assessed (axes: {})",
                sel.iter().map(|s| s.1.name()).collect::<Vec<_>>().join(", ")
            );
        }
    }
    let mut slots = Vec::new();
    for (index, axis, source) in sel {
        let table = axis_weighting(position, axis, purpose);
        let (weighting, k) = match (overrides.iter().find(|(a, _)| *a == axis), table) {
            (Some(&(_, w)), Ok((_, k))) => (w, k),
            (Some(&(_, w)), Err(_)) => {
                notes.push(format!("Axis {axis}: ISO 2631-1 gives no {purpose} factor at the {position}; k = 1 with --weighting {w}."));
                (w, 1.0)
            }
            (None, Ok(wk)) => wk,
            (None, Err(e)) if !explicit => {
                notes.push(format!("Column '{source}' (axis {axis}) not assessed: {e}."));
                continue;
            }
            (None, Err(e)) => return Err(e).context(format!("axis {axis}")),
        };
        // Motion sickness (MSDV, Wf) concerns vertical motion only.
        let proc = AxisProcessor::new(weighting, rate, axis == Axis::Z, false).with_context(|| format!("{file}: axis {axis} ({weighting})"))?;
        slots.push(Slot { index, axis, source, weighting, k, proc });
    }
    if slots.is_empty() {
        bail!("{file}: no axis of the record can be assessed for {purpose} at the {position} (see --position, --purpose)");
    }

    // Stream the record through the filters, block by block.
    let mut bufs: Vec<Vec<f64>> = (0..src.axes().len()).map(|_| Vec::with_capacity(BLOCK)).collect();
    let mut samples: u64 = 0;
    let z_slot = slots.iter().position(|s| s.axis == Axis::Z);
    let mut z_sum = 0.0;
    loop {
        let n = src.next_block(&mut bufs, BLOCK)?;
        if n == 0 {
            break;
        }
        for s in slots.iter_mut() {
            s.proc.push_block(&bufs[s.index]);
        }
        if let Some(z) = z_slot {
            z_sum += bufs[slots[z].index].iter().sum::<f64>();
        }
        samples += n as u64;
    }
    drop(src);

    let mut axes = Vec::new();
    let mut warnings = Vec::new();
    for s in &slots {
        let m = s.proc.finish().with_context(|| format!("{file}: axis {}", s.axis))?;
        for w in &m.warnings {
            warnings.push(format!("axis {}: {w}", s.axis));
        }
        axes.push(AxisSummary {
            axis: s.axis.name().into(),
            source: s.source.clone(),
            weighting: s.weighting.name().into(),
            k: s.k,
            unit: s.axis.unit(),
            aw: m.aw,
            mtvv: m.mtvv,
            mtvv_exponential: m.mtvv_exponential,
            vdv: m.vdv,
            msdv: m.msdv,
            msi_percent: m.msi_percent,
            peak: m.peak,
            crest_factor: m.crest_factor,
            mtvv_ratio: m.mtvv_ratio,
            vdv_ratio: m.vdv_ratio,
            warnings: m.warnings,
        });
    }
    let duration_s = samples as f64 / rate;
    let total_value = vibration_total_value(&slots.iter().zip(&axes).map(|(s, a)| (s.k, a.aw)).collect::<Vec<_>>());
    if slots.iter().any(|s| s.axis.is_rotational()) {
        notes.push("Rotational axes are in rad/s²; their k factors (m/rad) bring them to m/s² in the total value.".into());
    }

    let hours = match args.hours {
        Some(h) => h,
        None => {
            notes.push(format!(
                "Daily exposure taken as the record's own length, {:.1} s; give --hours for the working day.",
                duration_s
            ));
            duration_s / 3600.0
        }
    };
    let day_s = hours * 3600.0;

    // Directive 2002/44/EC: per translational axis, k·a_w (1.4 for x, y), the highest governs.
    let directive: Vec<(Axis, f64, f64, f64)> = slots
        .iter()
        .zip(&axes)
        .filter(|(s, _)| !s.axis.is_rotational())
        .map(|(s, a)| {
            let kd = if s.axis == Axis::Z { 1.0 } else { exposure::K_HORIZONTAL };
            (s.axis, kd * a.aw, kd * a.vdv, kd)
        })
        .collect();
    let expected = |a: Axis| if a == Axis::Z { Weighting::Wk } else { Weighting::Wd };
    if slots.iter().any(|s| !s.axis.is_rotational() && s.weighting != expected(s.axis)) {
        notes.push("The Directive's A(8) assumes Wd on x and y and Wk on z; here it is computed from the weightings used.".into());
    }
    let exposure = if directive.is_empty() {
        notes.push("No translational axis: no daily exposure (A(8)) or caution zone.".into());
        None
    } else {
        let a8_of = |level: f64| level * (day_s / exposure::EIGHT_HOURS_S).sqrt();
        let gov = directive.iter().fold(directive[0], |b, c| if c.1 > b.1 { *c } else { b });
        let mut vdv_days = Vec::new();
        for &(axis, _, vdv, _) in &directive {
            let v = exposure::vdv_day(&[VdvOperation { vdv, measured_s: duration_s, exposure_s: day_s }])?;
            vdv_days.push((axis, v, vdv));
        }
        let vgov = vdv_days.iter().fold(vdv_days[0], |b, c| if c.1 > b.1 { *c } else { b });
        let pick = |a: Axis| directive.iter().find(|d| d.0 == a).map(|d| a8_of(d.1));
        let a8 = a8_of(gov.1);
        if a8 > exposure::LIMIT_A8 {
            warnings.push(format!("A(8) = {a8:.2} m/s² exceeds the Directive 2002/44/EC limit value {} m/s²", exposure::LIMIT_A8));
        } else if a8 > exposure::ACTION_A8 {
            warnings.push(format!("A(8) = {a8:.2} m/s² exceeds the Directive 2002/44/EC action value {} m/s²", exposure::ACTION_A8));
        }
        Some(ExposureSummary {
            basis: "Directive 2002/44/EC Annex B.1: A(8) of 1.4·a_wx, 1.4·a_wy and a_wz; the highest governs",
            hours_per_day: hours,
            a8,
            a8_x: pick(Axis::X),
            a8_y: pick(Axis::Y),
            a8_z: pick(Axis::Z),
            governing_axis: gov.0.name().into(),
            vdv_day: vgov.1,
            vdv_governing_axis: vgov.0.name().into(),
            action_value_a8: exposure::ACTION_A8,
            limit_value_a8: exposure::LIMIT_A8,
            action_value_vdv: exposure::ACTION_VDV,
            limit_value_vdv: exposure::LIMIT_VDV,
            exceeds_action_value: a8 > exposure::ACTION_A8,
            exceeds_limit_value: a8 > exposure::LIMIT_A8,
            hours_to_action_value: exposure::hours_to_reach_a8(gov.1, exposure::ACTION_A8),
            hours_to_limit_value: exposure::hours_to_reach_a8(gov.1, exposure::LIMIT_A8),
            hours_to_action_vdv: exposure::hours_to_reach_vdv(vgov.2, duration_s, exposure::ACTION_VDV),
            hours_to_limit_vdv: exposure::hours_to_reach_vdv(vgov.2, duration_s, exposure::LIMIT_VDV),
        })
    };

    // Annex B: the highest k·a_w of any translational axis (health k factors).
    let zones = match (purpose, exposure.as_ref()) {
        (Purpose::Health, Some(e)) => {
            let (axis, aw) = slots
                .iter()
                .zip(&axes)
                .filter(|(s, _)| !s.axis.is_rotational())
                .map(|(s, a)| (s.axis, s.k * a.aw))
                .fold((Axis::Z, f64::NEG_INFINITY), |b, c| if c.1 > b.1 { c } else { b });
            let zone_sqrt = zones::health_caution_zone_sqrt(aw, hours);
            if !(4.0..=8.0).contains(&hours) {
                notes.push(format!(
                    "The caution zone is given for 4 h to 8 h a day; at {} it is an extrapolation.",
                    format_hours(hours)
                ));
            }
            Some(ZoneSummary {
                basis: "ISO 2631-1 Annex B, 0.45–0.90 m/s² at 8 h, scaled by T^½ (B.1) and T^¼ (B.2)",
                hours_per_day: hours,
                aw,
                axis: axis.name().into(),
                bounds_sqrt: zones::caution_zone_bounds_sqrt(hours),
                zone_sqrt,
                zone_fourth: zones::health_caution_zone_fourth(aw, hours),
                zone_vdv: zones::health_caution_zone_vdv(e.vdv_day),
                meaning: zone_sqrt.meaning(),
            })
        }
        _ => None,
    };
    let comfort = (purpose == Purpose::Comfort).then(|| zones::comfort_labels(total_value));
    let verdict = verdict(exposure.as_ref(), zones.as_ref(), comfort.as_deref(), total_value);
    let iso2631_5 = match z_slot {
        Some(z) if position == Position::Seat => {
            let recommended = axes[z].crest_factor > 9.0;
            if (recommended || args.shock) && samples > 0 {
                spinal_dose(args, units, slots[z].index, z_sum / samples as f64, hours * 3600.0, recommended, &mut notes)?
            } else {
                None
            }
        }
        _ => None,
    };
    Ok(Summary {
        iso2631_5,
        file,
        format,
        rate_hz: rate,
        duration_s,
        samples,
        position: position.name().into(),
        purpose: purpose.to_string(),
        axes,
        total_value,
        comfort,
        exposure,
        zones,
        verdict,
        warnings,
        notes,
    })
}

/// ISO 2631-5 needs the record without its mean (gravity, sensor offset), which is known only
/// after the first pass: so the vertical axis is streamed a second time, still in constant memory.
fn spinal_dose(args: &AssessArgs, units: Units, index: usize, mean: f64, day_s: f64, recommended: bool, notes: &mut Vec<String>) -> Result<Option<ShockSummary>> {
    let file = args.file.display();
    let mut src = match open_record(args, units, &mut Vec::new()) {
        Ok((src, ..)) => src,
        Err(e) => return Err(e).context(format!("{file}: second pass for ISO 2631-5")),
    };
    let rate = src.rate_hz();
    if rate < wbv_iso2631::shock::MIN_RATE_HZ {
        notes.push(format!(
            "ISO 2631-5 not computed: its spinal model needs at least {} Hz, the record has {rate} Hz.",
            wbv_iso2631::shock::MIN_RATE_HZ
        ));
        return Ok(None);
    }
    let mut p = AxisProcessor::new(Weighting::Wk, rate, false, true).with_context(|| format!("{file}: ISO 2631-5"))?;
    let mut bufs: Vec<Vec<f64>> = (0..src.axes().len()).map(|_| Vec::with_capacity(BLOCK)).collect();
    let mut centred = Vec::with_capacity(BLOCK);
    loop {
        let n = src.next_block(&mut bufs, BLOCK)?;
        if n == 0 {
            break;
        }
        centred.clear();
        centred.extend(bufs[index].iter().map(|v| v - mean));
        p.push_block(&centred);
    }
    let dose = match p.shock_dose() {
        Some(Ok(d)) => d,
        Some(Err(e)) => return Err(e).with_context(|| format!("{file}: ISO 2631-5")),
        None => return Ok(None),
    };
    let dzd = dose.daily(day_s).with_context(|| format!("{file}: ISO 2631-5"))?;
    Ok(Some(ShockSummary {
        recommended,
        dz: dose.dz,
        dzd,
        sed_mpa: wbv_iso2631::shock::daily_stress(dzd),
        peaks: dose.peaks,
        basis: "ISO 2631-5:2018 structure; the spinal transfer function and dose coefficients come from a public implementation and are not yet checked against the standard's text (assumption)",
    }))
}

/// "after 3 h 10 min a day" / "never" / "not within a 24 h day".
fn after(h: f64) -> String {
    if !(h.is_finite() && h >= 0.0) {
        "never".into()
    } else if h > 24.0 {
        "not within a 24 h day".into()
    } else {
        format!("after {} a day", format_hours(h))
    }
}

fn zone_word(z: CautionZone) -> &'static str {
    match z {
        CautionZone::Below => "below",
        CautionZone::Inside => "inside",
        CautionZone::Above => "above",
    }
}

fn verdict(e: Option<&ExposureSummary>, z: Option<&ZoneSummary>, comfort: Option<&[&str]>, av: f64) -> String {
    let mut s = String::new();
    if let Some(e) = e {
        let reach = |h: f64| match after(h).as_str() {
            "never" => "is never reached".to_string(),
            a if a.starts_with("not") => format!("is {a}"),
            a => format!("is reached {a}"),
        };
        let lim = after(e.hours_to_limit_value);
        let lim = match lim.as_str() {
            "never" => "never".to_string(),
            a if a.starts_with("not") => a.to_string(),
            a => a.trim_end_matches(" a day").to_string(),
        };
        s += &format!("At this level the Directive's exposure action value {} and the limit value {lim}. ", reach(e.hours_to_action_value));
        let state = if e.exceeds_limit_value {
            "above the limit value: exposure must be reduced at once"
        } else if e.exceeds_action_value {
            "above the action value: a programme to reduce exposure is required"
        } else {
            "below the action value"
        };
        s += &format!("For {} a day, A(8) = {:.2} m/s² ({} axis), {state}.", format_hours(e.hours_per_day), e.a8, e.governing_axis);
    }
    if let Some(z) = z {
        s += &format!(" Health guidance: {}.", z.meaning);
    }
    if let Some(c) = comfort {
        if !s.is_empty() {
            s.push(' ');
        }
        s += &format!("Comfort: a_v = {av:.2} m/s² is {} (ISO 2631-1 Annex C).", if c.is_empty() { "not classified".to_string() } else { c.join(" to ") });
    }
    s.trim().to_string()
}

fn fmt_opt(v: Option<f64>, prec: usize) -> String {
    v.map(|x| format!("{x:.prec$}")).unwrap_or_else(|| "–".into())
}

/// Headings of the per-axis figures: the terminal table and the report share them. The units
/// are the axis's own (last column): rotational axes are in rad, not m.
pub const AXIS_COLUMNS: [&str; 11] = ["axis", "source", "weighting", "k", "a_w", "MTVV", "VDV", "MSDV", "peak", "crest factor", "unit"];

/// One axis's figures, as [`AXIS_COLUMNS`] heads them.
pub fn axis_cells(a: &AxisSummary) -> [String; 11] {
    let length = a.unit.trim_end_matches("/s²");
    [
        a.axis.clone(),
        a.source.clone(),
        a.weighting.clone(),
        format!("{}", a.k),
        format!("{:.4}", a.aw),
        format!("{:.4}", a.mtvv),
        format!("{:.3}", a.vdv),
        fmt_opt(a.msdv, 3),
        format!("{:.4}", a.peak),
        format!("{:.2}", a.crest_factor),
        format!("{} (VDV {length}/s^1.75, MSDV {length}/s^1.5)", a.unit),
    ]
}

/// The per-axis table for people.
pub fn axis_table(s: &Summary) -> String {
    let mut t = Table::new(AXIS_COLUMNS);
    for a in &s.axes {
        t.row(axis_cells(a));
    }
    t.render()
}

fn hours_text(h: f64) -> String {
    if h.is_finite() {
        format_hours(h)
    } else {
        "never".into()
    }
}

/// Prints the report for people.
pub fn print_human(s: &Summary) {
    println!(
        "Record '{}': {} {}, {:.1} s at {} Hz ({} samples per axis)",
        s.file,
        s.axes.len(),
        if s.axes.len() == 1 { "axis" } else { "axes" },
        s.duration_s,
        s.rate_hz,
        s.samples
    );
    println!("ISO 2631-1, {} at the {}", s.purpose, s.position);
    println!();
    print!("{}", axis_table(s));
    if let Some(sh) = &s.iso2631_5 {
        println!(
            "\nISO 2631-5 (vertical multiple shocks{}): D_z = {:.3} m/s², daily dose D_zd = {:.3} m/s², S_ed = {:.3} MPa ({} peaks).\n  Basis: {}.",
            if sh.recommended { ", called for by the crest factor above 9" } else { ", asked for" },
            sh.dz,
            sh.dzd,
            sh.sed_mpa,
            sh.peaks,
            sh.basis
        );
    }
    println!();
    println!("Vibration total value a_v = √Σ(k·a_w)² = {:.4} m/s²", s.total_value);
    if let Some(c) = &s.comfort {
        println!("Comfort (Annex C): {}", if c.is_empty() { "–".to_string() } else { c.join("; ") });
    }
    if let Some(e) = &s.exposure {
        println!();
        println!("Daily exposure, {} a day (Directive 2002/44/EC: 1.4·a_w on x and y, a_w on z; the highest governs):", format_hours(e.hours_per_day));
        let parts: Vec<String> = [("x", e.a8_x), ("y", e.a8_y), ("z", e.a8_z)]
            .iter()
            .filter_map(|(n, v)| v.map(|v| format!("{n} {v:.3}")))
            .collect();
        println!("  A(8) = {:.3} m/s² ({} axis; per axis: {})", e.a8, e.governing_axis, parts.join(", "));
        println!("  VDV(day) = {:.2} m/s^1.75 ({} axis)", e.vdv_day, e.vdv_governing_axis);
        println!(
            "  action value {} m/s²: {} (reached after {});  limit value {} m/s²: {} (after {})",
            e.action_value_a8,
            if e.exceeds_action_value { "exceeded" } else { "not exceeded" },
            hours_text(e.hours_to_action_value),
            e.limit_value_a8,
            if e.exceeds_limit_value { "exceeded" } else { "not exceeded" },
            hours_text(e.hours_to_limit_value)
        );
        println!(
            "  by VDV: action value {} m/s^1.75 after {}; limit value {} m/s^1.75 after {}",
            e.action_value_vdv,
            hours_text(e.hours_to_action_vdv),
            e.limit_value_vdv,
            hours_text(e.hours_to_limit_vdv)
        );
    }
    if let Some(z) = &s.zones {
        println!(
            "Health guidance caution zone (Annex B), {} a day, k·a_w = {:.3} m/s² ({} axis; zone {:.2}–{:.2} m/s²): {} (a_w·T^½), {} (a_w·T^¼), {} (VDV)",
            format_hours(z.hours_per_day),
            z.aw,
            z.axis,
            z.bounds_sqrt.0,
            z.bounds_sqrt.1,
            zone_word(z.zone_sqrt),
            zone_word(z.zone_fourth),
            zone_word(z.zone_vdv)
        );
    }
    println!();
    println!("Verdict: {}", s.verdict);
    if !s.warnings.is_empty() {
        println!();
        for w in &s.warnings {
            println!("warning: {w}");
        }
    }
    if !s.notes.is_empty() {
        println!("\nNotes:");
        for n in &s.notes {
            println!("  - {n}");
        }
    }
}

fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x}"),
        _ => String::new(),
    }
}

/// Writes summary.json and metrics.csv into `dir`.
pub fn write_outputs(dir: &Path, s: &Summary) -> Result<()> {
    let (report, figures) = crate::report::assessment::assessment_report(s, None)?;
    std::fs::write(dir.join("report.html"), report.render()).context("cannot write report.html")?;
    for f in &figures {
        std::fs::write(dir.join(format!("{}.svg", f.file_stem)), &f.svg)?;
    }
    write_json(dir, "summary.json", s)?;
    let mut w = create_file(dir, "metrics.csv")?;
    writeln!(
        w,
        "axis,source,weighting,k,unit,aw,mtvv,mtvv_exponential,vdv [m/s^1.75],msdv [m/s^1.5],peak,crest_factor,mtvv_ratio,vdv_ratio"
    )?;
    for a in &s.axes {
        let src = if a.source.contains([',', '"']) { format!("\"{}\"", a.source.replace('"', "\"\"")) } else { a.source.clone() };
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            a.axis,
            src,
            a.weighting,
            a.k,
            a.unit,
            a.aw,
            a.mtvv,
            a.mtvv_exponential,
            a.vdv,
            num(a.msdv),
            a.peak,
            a.crest_factor,
            a.mtvv_ratio,
            a.vdv_ratio
        )?;
    }
    w.flush()?;
    Ok(())
}

/// Runs `wbv assess`.
pub fn run(args: &AssessArgs) -> Result<()> {
    let (summary, written) = with_output(&args.output, || assess(args), write_outputs)?;
    if args.output.json {
        print_json(&summary)?;
    } else {
        print_human(&summary);
        if let Some(p) = written {
            print_written(&p, "report.html, summary.json, metrics.csv");
        }
    }
    Ok(())
}
