//! `wbv assess FILE [--rate HZ] [--columns x=ax,…] [--axis z] [--units m/s2|g] [--scale S]
//! [--position P] [--purpose health|comfort] [--weighting z=Wk]… [--hours H] [--json] [--out DIR]`:
//! ISO 2631-1 assessment of a measured record, streamed block by block (constant memory).

pub use crate::outcome::assess::Summary;
use crate::output::{create_file, out_help, print_json, print_written, with_output, write_json, OutputArgs};
use crate::render::assessment::assessment_text;
use anyhow::{bail, Context, Result};
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};
use wbv_iso2631::assessment::{Assessor, AxisSpec, DeclaredUnits, Setup, ShockRequest};
use wbv_iso2631::record::{parse_mapping, CsvOptions, CsvRecord, RecordSource, TimeUnit, Units, WavOptions, WavRecord, TIME_COLUMN_NAMES};
use wbv_iso2631::{Axis, Position, Purpose, Weighting};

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
#[command(
    after_help = "Examples:\n  wbv assess ride.csv\n  wbv assess ride.csv --columns x=acc_fwd,y=acc_lat,z=acc_vert --units g --hours 6\n  wbv assess seat_z.csv --axis z --rate 1000 --json\n  wbv assess ride.wav --scale 49.05 --out ride-report/\n  wbv assess backrest.csv --position seat-back --purpose comfort --weighting x=Wc"
)]
#[command(mut_arg("out", out_help("Write summary.json, metrics.csv (one row per axis), report.html and its plots (SVG) to this folder")))]
pub struct AssessArgs {
    /// The record: a CSV file, or a WAV file (by its .wav extension).
    pub file: PathBuf,
    /// Sampling rate, Hz (CSV without a time column; given, it is used instead of one).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// Name of the CSV time column, s (default: t, time, time_s or t_s).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// Unit of the CSV time column: s or ms (default: from the column's name, e.g. t_ms, else
    /// s; a column whose steps only make sense in ms is refused until this is given).
    #[arg(long, value_name = "UNIT")]
    pub time_unit: Option<String>,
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
    /// Hours of such exposure per working day, for A(8), the daily VDV and the zones. Without
    /// it no day is assumed: the verdict gives the hours a day to the action and limit values.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub hours: Option<f64>,
    /// Also compute the ISO 2631-5 spinal dose of the vertical axis (it is computed anyway when
    /// the crest factor is above 9, where the standard calls for it).
    #[arg(long)]
    pub shock: bool,
    /// ISO 2631-5 Annex C: male or female constants.
    #[arg(long, value_name = "SEX", default_value = "male")]
    pub sex: String,
    /// ISO 2631-5 Annex C: age at the start of the exposure, years (default: the Annex C
    /// example's 20; with --years and --days-per-year, the same example's 20 years of 120 days).
    #[arg(long, value_name = "YEARS", allow_hyphen_values = true)]
    pub age: Option<f64>,
    /// ISO 2631-5 Annex C: years of exposure (default 20, the Annex C example).
    #[arg(long, value_name = "N")]
    pub years: Option<u32>,
    /// ISO 2631-5 Annex C: days of exposure a year (default 120, the Annex C example).
    #[arg(long, value_name = "DAYS", allow_hyphen_values = true)]
    pub days_per_year: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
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
        if args.time_column.is_some() || args.time_unit.is_some() {
            bail!("--time-column and --time-unit apply to CSV records, not to the WAV file {file}");
        }
        // Without --scale: assessed in full-scale units, with no exposure verdict (a finding says so).
        let scale = args.scale.unwrap_or(1.0);
        let rec = WavRecord::open(&args.file, &WavOptions { scale, units, channel_axes: Vec::new() })?;
        let channels = rec.axes().len();
        let mut sel: Vec<(usize, Axis, String)> = Vec::new();
        if let Some(m) = &args.columns {
            let mapping = parse_mapping(m).context("--columns")?;
            for (axis, ch) in mapping {
                if only.is_some_and(|o| o != axis) {
                    continue;
                }
                let n: usize = ch
                    .trim_start_matches(|c: char| c.is_ascii_alphabetic())
                    .parse()
                    .ok()
                    .filter(|&n| n >= 1)
                    .with_context(|| format!("--columns {axis}={ch}: a WAV channel is a number from 1 to {channels} ({file})"))?;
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
                notes.push(format!("WAV channels taken as axes {} in order (map them with --columns).", sel.iter().map(|s| s.1.name()).collect::<Vec<_>>().join(", ")));
            }
        }
        return Ok((Box::new(rec), sel, explicit, "wav"));
    }
    if args.scale.is_some() {
        bail!("--scale applies to WAV records; for {file} give --units g if the values are in g");
    }
    let header = CsvRecord::read_header(&args.file)?.columns;
    let mut opts = CsvOptions { rate_hz: args.rate, time_column: args.time_column.clone(), mapping: Vec::new(), only_axes: Vec::new(), units: Some(units) };
    if let Some(m) = &args.columns {
        opts.mapping = parse_mapping(m).context("--columns")?;
        opts.only_axes = only.into_iter().collect();
    } else if let Some(a) = only {
        // A single data column is this axis, whatever its name.
        let data: Vec<&String> = header
            .iter()
            .filter(|c| !c.is_empty())
            .filter(|c| match &args.time_column {
                Some(t) => !c.eq_ignore_ascii_case(t),
                None => !TIME_COLUMN_NAMES.iter().any(|t| c.eq_ignore_ascii_case(t)),
            })
            .collect();
        if data.len() == 1 {
            opts.mapping = vec![(a, data[0].clone())];
        } else {
            opts.only_axes = vec![a];
        }
    }
    let time_unit: Option<TimeUnit> = args.time_unit.as_deref().map(str::parse).transpose().context("--time-unit")?;
    let rec = CsvRecord::open_with_time_unit(&args.file, &opts, time_unit)?;
    let sel = rec.axes().iter().zip(rec.sources()).enumerate().map(|(i, (&a, s))| (i, a, s.clone())).collect();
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
            notes.push(format!("ISO 2631-1 gives health guidance (Annex B) for the seat surface only; the {position} is assessed for comfort."));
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
            bail!("--weighting {a}=…: {file} has no {a} axis being assessed (axes: {})", sel.iter().map(|s| s.1.name()).collect::<Vec<_>>().join(", "));
        }
    }
    let declared = if format == "wav" && args.scale.is_none() {
        DeclaredUnits::FullScale
    } else if units == Units::G {
        DeclaredUnits::G
    } else {
        DeclaredUnits::MetresPerSecondSquared
    };
    let sex = match args.sex.trim().to_ascii_lowercase().as_str() {
        "male" | "m" => wbv_iso2631::shock::Sex::Male,
        "female" | "f" => wbv_iso2631::shock::Sex::Female,
        other => bail!("--sex '{other}': give male or female (the ISO 2631-5 Annex C constants)"),
    };
    let example = wbv_iso2631::shock::ExposureHistory::ANNEX_C_EXAMPLE;
    let history = wbv_iso2631::shock::ExposureHistory::new(
        args.age.unwrap_or(example.start_age_years),
        args.years.unwrap_or(example.years),
        args.days_per_year.unwrap_or(example.days_per_year),
    )
    .context("--age, --years, --days-per-year")?;
    let setup = Setup {
        position,
        purpose,
        hours_per_day: args.hours,
        units: declared,
        shock: if args.shock { ShockRequest::Always } else { ShockRequest::Auto },
        person: wbv_iso2631::assessment::Person { sex, history },
    };
    // Axes the standard does not weight here are skipped with a note, unless the user named them.
    let mut specs = Vec::new();
    let mut index = Vec::new();
    for (i, axis, source) in sel {
        let spec = AxisSpec { axis, source: source.clone(), weighting: overrides.iter().find(|(a, _)| *a == axis).map(|&(_, w)| w) };
        match wbv_iso2631::assessment::weighting_for(&setup, &spec, &mut Vec::new()) {
            Ok(_) => {
                specs.push(spec);
                index.push(i);
            }
            Err(e) if !explicit => notes.push(format!("Column '{source}' (axis {axis}) not assessed: {e}.")),
            Err(e) => return Err(e).context(format!("axis {axis}")),
        }
    }
    if specs.is_empty() {
        bail!("{file}: no axis of the record can be assessed for {purpose} at the {position} (see --position, --purpose)");
    }
    let mut assessor = Assessor::new(setup, rate, specs).with_context(|| file.clone())?;
    if args.output.out.is_some() {
        assessor = assessor.with_traces().with_context(|| file.clone())?;
    }

    // Stream the record through the filters, block by block.
    let mut bufs: Vec<Vec<f64>> = (0..src.axes().len()).map(|_| Vec::with_capacity(BLOCK)).collect();
    let mut samples: u64 = 0;
    loop {
        let n = src.next_block(&mut bufs, BLOCK)?;
        if n == 0 {
            break;
        }
        for (k, &i) in index.iter().enumerate() {
            assessor.push(k, &bufs[i]);
        }
        samples += n as u64;
    }
    let (findings, record_notes) = wbv_iso2631::assessment::findings::from_record(src.findings());
    notes.extend(record_notes);
    drop(src);
    if samples == 0 {
        bail!("{file}: the record has no data rows");
    }
    // ISO 2631-5 needs the vertical axis without its mean, known only now: a second pass,
    // still in constant memory.
    let mut shock = assessor.shock_pass().with_context(|| format!("{file}: ISO 2631-5"))?;
    if let Some(p) = &mut shock {
        let (mut src, ..) = open_record(args, units, &mut Vec::new()).with_context(|| format!("{file}: second pass for ISO 2631-5"))?;
        let col = index[p.axis_index];
        loop {
            let n = src.next_block(&mut bufs, BLOCK)?;
            if n == 0 {
                break;
            }
            p.push(&bufs[col]);
        }
    }
    let traces = assessor.traces();
    let assessment = assessor.finish(shock, findings, notes, 0.0).with_context(|| file.clone())?;
    Ok(Summary { file, format, samples, assessment, traces })
}

/// Prints the report for people.
pub fn print_human(s: &Summary) {
    println!("Record '{}' ({}): {} samples per axis", s.file, s.format, s.samples);
    print!("{}", assessment_text(&s.assessment, "Assessment"));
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
    writeln!(w, "axis,source,weighting,k,unit,aw,mtvv,mtvv_exponential,vdv [m/s^1.75],msdv [m/s^1.5],peak,crest_factor,mtvv_ratio,vdv_ratio")?;
    for a in &s.assessment.axes {
        let src = if a.source.contains([',', '"']) { format!("\"{}\"", a.source.replace('"', "\"\"")) } else { a.source.clone() };
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            a.axis,
            src,
            a.weighting.name(),
            a.k,
            a.unit,
            a.aw,
            num(a.mtvv),
            num(a.mtvv_exponential),
            a.vdv,
            num(a.msdv),
            num(a.peak),
            num(a.crest_factor),
            num(a.mtvv_ratio),
            num(a.vdv_ratio)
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
