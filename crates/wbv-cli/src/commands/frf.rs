//! `wbv frf MODEL --from CONTACT|all --to DOF[,DOF…] …`: frequency response functions
//! (transmissibility from the road, link deflection and force, and the occupant's seat-to-head
//! transmissibility, apparent mass and impedance), as tables, JSON, CSV and SVG plots.

use crate::output::{create_file, out_help, print_json, print_written, with_output, OutputArgs};
use crate::plot::{write_svg, Chart, Scale, Series};
use crate::table::Table;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::f64::consts::PI;
use std::io::Write;
use std::path::Path;
use wbv::assembly::OutputKind;
use wbv::freq::frf::{log_grid, FrfEvaluator};
use wbv::freq::occupant::{compare_with_iso5982, iso5982_seat_to_head, occupant_head, occupant_response};
use wbv::freq::C64;
use wbv::road::contact_delays;
use wbv::LinearSystem;

/// What the road input is measured in: the denominator of each ratio.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Per m/s² of road acceleration (DOF ratios: acceleration over acceleration).
    Acceleration,
    /// Per metre of road displacement (DOF ratios: displacement over displacement).
    Displacement,
}

/// Frequency response from the road (or the seat) to DOFs and links.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("responses").required(true).multiple(true).args(["to", "seat_to_head"])))]
#[command(
    after_help = "Examples:\n  wbv frf saravanan-half-car --to seat,head\n  wbv frf saravanan-half-car --from front --to body,seat-body --fmax 30 --out frf/\n  wbv frf saravanan-half-car --seat-to-head --json"
)]
#[command(mut_arg("out", out_help("Write frf.csv and magnitude/phase plots to this folder")))]
pub struct FrfArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    /// Road contact that moves, or `all` (every contact, each delayed by its distance behind
    /// the front one over --speed).
    #[arg(long, default_value = "all", value_name = "CONTACT|all")]
    pub from: String,
    /// DOFs (transmissibility) and links (deflection and force), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "DOF|LINK")]
    pub to: Vec<String>,
    /// The occupant alone on a rigid seat: seat-to-head transmissibility (beside ISO 5982's
    /// fitted mean), apparent mass and driving-point impedance.
    #[arg(long)]
    pub seat_to_head: bool,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 0.1, value_name = "HZ", allow_hyphen_values = true)]
    pub fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 100.0, value_name = "HZ", allow_hyphen_values = true)]
    pub fmax: f64,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 400, value_name = "N")]
    pub points: usize,
    /// Forward speed for `--from all`, m/s: sets the delay of each contact.
    #[arg(long, default_value_t = 2.0, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: f64,
    /// Road input quantity that each ratio is per.
    #[arg(long, value_enum, default_value_t = Quantity::Acceleration)]
    pub quantity: Quantity,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// One response function on the grid.
#[derive(Serialize)]
pub struct Curve {
    /// Output name (`seat`, `seat-body`, `seat-to-head`).
    pub name: String,
    /// What it is, in words.
    pub quantity: String,
    /// Unit of the magnitude.
    pub unit: String,
    pub magnitude: Vec<f64>,
    /// Phase, degrees in (−180, 180].
    pub phase_deg: Vec<f64>,
    pub peak_magnitude: f64,
    pub peak_frequency_hz: f64,
}

impl Curve {
    fn new(name: String, quantity: String, unit: String, values: Vec<C64>, f: &[f64]) -> Curve {
        let magnitude: Vec<f64> = values.iter().map(|v| v.norm()).collect();
        let (i, &pk) = magnitude.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap_or((0, &0.0));
        Curve { name, quantity, unit, phase_deg: values.iter().map(|v| v.arg().to_degrees()).collect(), peak_magnitude: pk, peak_frequency_hz: f[i], magnitude }
    }
}

/// Everything `wbv frf` reports.
#[derive(Serialize)]
pub struct FrfSummary {
    pub model: String,
    /// `all` or a contact name (`seat` for the occupant figures).
    pub from: String,
    pub quantity: String,
    pub speed_mps: Option<f64>,
    /// Delay of each contact, s (with `--from all`).
    pub contact_delays_s: Vec<(String, f64)>,
    pub frequencies_hz: Vec<f64>,
    pub outputs: Vec<Curve>,
    pub method: String,
    pub notes: Vec<String>,
}

fn names(list: impl IntoIterator<Item = String>) -> String {
    list.into_iter().collect::<Vec<_>>().join(", ")
}

/// Builds the curves of `wbv frf`.
pub fn compute(args: &FrfArgs) -> Result<FrfSummary> {
    if !(args.fmin.is_finite() && args.fmin > 0.0) {
        bail!("--fmin must be positive and finite, got {} Hz", args.fmin);
    }
    if !(args.fmax.is_finite() && args.fmax > args.fmin) {
        bail!("--fmax must be finite and above --fmin ({} Hz), got {} Hz", args.fmin, args.fmax);
    }
    if args.points < 2 {
        bail!("--points must be at least 2, got {}", args.points);
    }
    let model = args.model.resolve()?;
    let f = log_grid(args.fmin, args.fmax, args.points)?;
    let sys = LinearSystem::assemble(&model)?;
    let map = sys.outputs();
    let mut notes = super::replaced_notes(&model);
    let mut outputs = Vec::new();
    let per = |kind_unit: &str| match args.quantity {
        Quantity::Displacement => format!("{kind_unit}/m"),
        Quantity::Acceleration => format!("{kind_unit}/(m/s²)"),
    };
    // Road input vector and delays.
    let (from, u, delays, speed) = if args.to.is_empty() {
        (format!("the seat '{}' (occupant alone)", model.seat_body().unwrap_or("seat")), vec![], vec![], None)
    } else if args.from == "all" {
        let d = contact_delays(&model, args.speed).map_err(|_| anyhow::anyhow!("--speed must be positive and finite, got {} m/s", args.speed))?;
        ("all".to_string(), d.clone(), d, Some(args.speed))
    } else {
        let j = sys
            .contacts
            .iter()
            .position(|c| c == &args.from)
            .with_context(|| format!("unknown contact '{}' for --from; the model's contacts are: {} (or 'all')", args.from, names(sys.contacts.iter().cloned())))?;
        let mut sel = vec![f64::NAN; sys.contacts.len()];
        sel[j] = 0.0;
        (args.from.clone(), sel, vec![], None)
    };
    if !args.to.is_empty() {
        // Rows: a DOF gives its displacement (the ratio to the road's displacement equals the
        // acceleration ratio), a link its deflection and force.
        let mut rows = Vec::new();
        let mut labels = Vec::new();
        for name in &args.to {
            if let Some(r) = map.row(name, OutputKind::Displacement) {
                let unit = map.units[r];
                rows.push(r);
                let (q, un) = if unit == "rad" {
                    ("rotation per road input (rad/m, equal for acceleration ratios in rad/s² per m/s²)".to_string(), "rad/m".to_string())
                } else {
                    ("transmissibility: acceleration ratio = displacement ratio".to_string(), "1".to_string())
                };
                labels.push((name.clone(), q, un, true));
            } else if map.row(name, OutputKind::Deflection).is_some() {
                rows.push(map.row(name, OutputKind::Deflection).unwrap());
                labels.push((format!("{name} deflection"), "link deflection per road input".into(), per("m"), false));
                rows.push(map.row(name, OutputKind::Force).unwrap());
                labels.push((format!("{name} force"), "link force (tension positive) per road input".into(), per("N"), false));
            } else {
                bail!(
                    "unknown DOF or link '{name}' for --to; the model's DOFs are: {}; its links are: {}",
                    names(sys.dofs.iter().map(|d| d.name.clone())),
                    names(sys.links.iter().map(|l| l.name.clone()))
                );
            }
        }
        let nc = sys.contacts.len();
        let mut ev = FrfEvaluator::new(&sys, &map, &rows);
        let mut h = vec![C64::new(0.0, 0.0); rows.len() * nc];
        let mut vals = vec![Vec::with_capacity(f.len()); rows.len()];
        // Every frequency at once: the evaluator fills its SIMD lanes with several frequencies.
        let omegas: Vec<f64> = f.iter().map(|fk| 2.0 * PI * fk).collect();
        let mut all = vec![C64::new(0.0, 0.0); omegas.len() * h.len()];
        ev.eval_many(&omegas, &mut all)?;
        for (&w, hk) in omegas.iter().zip(all.chunks(h.len().max(1))) {
            h.copy_from_slice(hk);
            for (r, v) in vals.iter_mut().enumerate() {
                // u_j = e^{−iωτ_j}; a NaN delay marks a contact held still.
                let mut y = C64::new(0.0, 0.0);
                for j in 0..nc {
                    if !u[j].is_nan() {
                        y += h[r * nc + j] * C64::from_polar(1.0, -w * u[j]);
                    }
                }
                v.push(y);
            }
        }
        for ((name, q, unit, is_dof), mut v) in labels.into_iter().zip(vals) {
            if !is_dof && args.quantity == Quantity::Acceleration {
                // Per unit road acceleration: divide by −ω².
                for (x, &fk) in v.iter_mut().zip(&f) {
                    *x /= -(2.0 * PI * fk).powi(2);
                }
            }
            outputs.push(Curve::new(name, q, unit, v, &f));
        }
        if from == "all" && nc > 1 {
            notes.push(format!("All contacts move together, each delayed by its distance behind the front one over {} m/s: u_j = e^(−iωτ_j).", args.speed));
        } else if nc > 1 {
            notes.push(format!("Only contact '{from}' moves; the others are held still."));
        }
    }
    if args.seat_to_head {
        let head = occupant_head(&model)?;
        let occ = occupant_response(&model, &head, &f)?;
        outputs.push(Curve::new("seat-to-head".into(), format!("'{head}' acceleration over seat acceleration"), "1".into(), occ.seat_to_head, &f));
        let iso = f.iter().map(|&fk| iso5982_seat_to_head(fk)).collect();
        outputs.push(Curve::new(
            "ISO 5982 mean".into(),
            "ISO 5982:2001 Annex C fitted mean seat-to-head transmissibility (adults 49–93 kg, no backrest; defined 0.5–20 Hz)".into(),
            "1".into(),
            iso,
            &f,
        ));
        let cmp = compare_with_iso5982(&model, Some(&head), 200)?;
        notes.push(format!(
            "ISO 5982:2001 Annex C fitted mean seat-to-head transmissibility (peak {:.2} at {:.2} Hz; drawn over the whole grid, defined over 0.5–20 Hz). This occupant against it over 0.5–20 Hz: r.m.s. difference {:.3}, largest {:+.3} at {:.2} Hz; its peak {:.2} at {:.2} Hz. ISO 5982 gives a range, not a tolerance: no pass or fail.",
            cmp.iso_peak.1, cmp.iso_peak.0, cmp.rms_difference, cmp.max_difference.0, cmp.max_difference.1, cmp.model_peak.1, cmp.model_peak.0
        ));
        outputs.push(Curve::new("apparent mass".into(), "force from the seat into the occupant over seat acceleration".into(), "kg".into(), occ.apparent_mass, &f));
        outputs.push(Curve::new("impedance".into(), "driving-point impedance: apparent mass × iω".into(), "N·s/m".into(), occ.impedance, &f));
        notes.push(format!(
            "Occupant figures: the bodies above the seat '{}' ({:.2} kg in all) alone on a rigid seat driven vertically (wbv's definition: the seat links attached to an imposed motion).",
            model.seat_body().unwrap_or("seat"),
            occ.occupant_mass_kg
        ));
    }
    Ok(FrfSummary {
        model: model.model.name.clone(),
        from,
        quantity: match args.quantity {
            _ if args.to.is_empty() => "per seat acceleration (occupant figures)".into(),
            Quantity::Acceleration => "per road acceleration (DOFs: acceleration ratio)".into(),
            Quantity::Displacement => "per road displacement (DOFs: displacement ratio)".into(),
        },
        speed_mps: speed,
        contact_delays_s: if delays.is_empty() { vec![] } else { sys.contacts.iter().cloned().zip(delays).collect() },
        frequencies_hz: f,
        outputs,
        method: "exact steady-state frequency response (K − ω²M + iωC) Q = B_k + iωB_c, complex LU per frequency".into(),
        notes,
    })
}

/// Writes frf.csv, frf_magnitude.svg and frf_phase.svg.
pub fn write_outputs(dir: &Path, s: &FrfSummary) -> Result<()> {
    let mut w = create_file(dir, "frf.csv")?;
    write!(w, "frequency [Hz]")?;
    for c in &s.outputs {
        write!(w, ",{} magnitude [{}],{} phase [deg]", c.name, c.unit, c.name)?;
    }
    writeln!(w)?;
    for (k, f) in s.frequencies_hz.iter().enumerate() {
        write!(w, "{f:.6e}")?;
        for c in &s.outputs {
            write!(w, ",{:.6e},{:.3}", c.magnitude[k], c.phase_deg[k])?;
        }
        writeln!(w)?;
    }
    w.flush()?;
    let units: Vec<&str> = s.outputs.iter().map(|c| c.unit.as_str()).collect();
    let mut groups: Vec<&str> = units.clone();
    groups.dedup();
    groups.sort();
    groups.dedup();
    for unit in groups.iter() {
        let members: Vec<&Curve> = s.outputs.iter().filter(|c| c.unit == *unit).collect();
        // One chart per unit (ratios, m, N, kg…), named after it: frf_magnitude_ratio.svg.
        let slug: String = if *unit == "1" { "ratio".into() } else { unit.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect() };
        let suffix = if groups.len() == 1 { String::new() } else { format!("_{}", slug.trim_matches('_')) };
        // Named by what the curves are (apparent mass, impedance, transmissibility …), not by a
        // bare "magnitude" beside a unit that is not one of a ratio.
        let mut names: Vec<&str> = members.iter().map(|c| c.name.as_str()).collect();
        names.dedup();
        let what = if *unit == "1" {
            "transmissibility (ratio)".to_string()
        } else if names.len() == 1 {
            format!("{} ({unit})", names[0])
        } else {
            format!("{} ({unit})", names.join(", "))
        };
        let mag = Chart {
            title: &format!("{}: {what}", s.model),
            x_label: "frequency (Hz)",
            y_label: &what,
            x_scale: Scale::Log10,
            y_scale: Scale::Log10,
            series: members.iter().map(|c| Series { label: &c.name, x: &s.frequencies_hz, y: &c.magnitude }).collect(),
            x_range: None,
            y_range: None,
        };
        write_svg(&mag, &dir.join(format!("frf_magnitude{suffix}.svg")), 900, 480)?;
        let ph = Chart {
            title: &format!("{}: phase", s.model),
            x_label: "frequency (Hz)",
            y_label: "phase (degrees)",
            x_scale: Scale::Log10,
            y_scale: Scale::Linear,
            series: members.iter().map(|c| Series { label: &c.name, x: &s.frequencies_hz, y: &c.phase_deg }).collect(),
            x_range: None,
            y_range: Some((-180.0, 180.0)),
        };
        write_svg(&ph, &dir.join(format!("frf_phase{suffix}.svg")), 900, 480)?;
    }
    Ok(())
}

/// Runs `wbv frf`.
pub fn run(args: &FrfArgs) -> Result<()> {
    let (s, written) = with_output(&args.output, || compute(args), write_outputs)?;
    if args.output.json {
        return print_json(&s);
    }
    println!("Frequency response of '{}' from {} ({}), {} points {}–{} Hz", s.model, s.from, s.quantity, s.frequencies_hz.len(), args.fmin, args.fmax);
    println!();
    let mut t = Table::new(["output", "peak magnitude", "unit", "at (Hz)", "what"]);
    for c in &s.outputs {
        t.row([c.name.clone(), wbv::numbers::sig(c.peak_magnitude, 5), c.unit.clone(), format!("{:.3}", c.peak_frequency_hz), c.quantity.clone()]);
    }
    print!("{}", t.render());
    // A coarse view: about 3 points per octave.
    println!();
    let nf = s.frequencies_hz.len();
    let step = ((nf as f64) / ((args.fmax / args.fmin).log2() * 3.0).max(1.0)).round().max(1.0) as usize;
    let mut header = vec!["frequency (Hz)".to_string()];
    header.extend(s.outputs.iter().map(|c| format!("{} ({})", c.name, c.unit)));
    let mut t = Table::new(header);
    let mut k = 0;
    while k < nf {
        let mut row = vec![format!("{:.3}", s.frequencies_hz[k])];
        row.extend(s.outputs.iter().map(|c| format!("{} ∠{:.0}°", wbv::numbers::sig(c.magnitude[k], 5), c.phase_deg[k])));
        t.row(row);
        k += step;
    }
    print!("{}", t.render());
    println!("\nMethod: {}.", s.method);
    for n in &s.notes {
        println!("Note: {n}");
    }
    if let Some(p) = written {
        print_written(&p, "frf.csv, frf_magnitude*.svg, frf_phase*.svg");
    }
    Ok(())
}
