//! `wbv simulate MODEL [road] [--duration S] [--rate HZ] [--set P=V]… [--nonlinear] [--out DIR] [--json]`.

pub use crate::outcome::simulation::{DofSummary, LinkSummary, Outcome, RoadSummary, Summary};
use crate::output::{out_help, print_json, print_written, with_output, write_json, OutputArgs};
pub use crate::render::simulation::{dof_table, iso_text, ExtraColumn};
use crate::report::simulation::{simulation_report, PaperTable};
use anyhow::{Context, Result};
use clap::Args;
use std::io::Write;
use std::path::Path;
use wbv::assembly::OutputKind;
use wbv::model::{Statics, STANDARD_GRAVITY};
use wbv::road::{contact_delays, RoadDefaults, RoadInput, RoadSpec, SineRoad, SineSpec};
use wbv::sim::validity::{LinearValidity, TimeRunChecks};
use wbv::sim::{SimOptions, TimeResponse};
use wbv::{LinearSystem, Model};
use wbv_iso2631::assessment::{assess_levels, assess_series, Assessment, AxisLevels, AxisSpec, Finding, FindingKind, Setup, ShockRequest, VdvBasis};

/// The road: wbv's default sinusoid (docs/models.md §6, wbv's choice), or any road by `--road`.
#[derive(Args, Clone, Debug)]
pub struct RoadArgs {
    /// Any road, instead of the default sine: an inline spec or a road TOML file (see
    /// `wbv road --help`), e.g. `iso8608:D`, `bump:height=0.05,length=0.5,at=10`,
    /// `sine:amplitude=0.01,wavelength=2+sine:amplitude=0.005,wavelength=0.5`, `csv:profile.csv`.
    #[arg(long, value_name = "SPEC", conflicts_with_all = ["amplitude", "wavelength", "frequency", "right_phase"])]
    pub road: Option<String>,
    /// Profile amplitude A, m.
    #[arg(long, default_value_t = SineSpec::PAPER_DEFAULT.amplitude_m, value_name = "M")]
    pub amplitude: f64,
    /// Profile wavelength λ, m.
    #[arg(long, default_value_t = SineSpec::PAPER_DEFAULT.wavelength_m, value_name = "M", conflicts_with = "frequency")]
    pub wavelength: f64,
    /// Excitation frequency, Hz (sets the wavelength to speed/frequency).
    #[arg(long, value_name = "HZ")]
    pub frequency: Option<f64>,
    /// Forward speed, m/s: sets the delay of each contact behind the front one (wheelbase/speed).
    #[arg(long, default_value_t = SineSpec::PAPER_DEFAULT.speed_mps, value_name = "M/S", allow_hyphen_values = true)]
    pub speed: f64,
    /// Phase of the right track relative to the left, degrees (excites roll in a full car).
    #[arg(long, default_value_t = 0.0, value_name = "DEG", allow_hyphen_values = true)]
    pub right_phase: f64,
    /// Left and right tracks of random (iso8608) roads: identical, independent, or
    /// exponential:rho=R,width=B (coherence exp(−R·n·B), B in m). Default identical.
    #[arg(long, value_name = "RELATION")]
    pub tracks: Option<String>,
    /// Seed of random (iso8608) roads: the same seed gives the same road on every machine.
    /// Default 1.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

impl RoadArgs {
    /// The sinusoid these options describe.
    pub fn spec(&self) -> SineSpec {
        let wavelength_m = match self.frequency {
            Some(f) => self.speed / f,
            None => self.wavelength,
        };
        SineSpec { amplitude_m: self.amplitude, wavelength_m, speed_mps: self.speed, right_phase_rad: self.right_phase.to_radians() }
    }

    fn is_default(&self) -> bool {
        self.road.is_none() && self.spec() == SineSpec::PAPER_DEFAULT
    }

    /// The road under `model`'s contacts for a run of `duration_s`, and its summary.
    pub fn build(&self, model: &Model, duration_s: f64) -> Result<(Box<dyn RoadInput>, RoadSummary)> {
        super::check_speed(self.speed)?;
        let delays = contact_delays(model, self.speed)?;
        let contact_delays_s = model.contacts.iter().map(|c| c.name.clone()).zip(delays).collect();
        let Some(text) = &self.road else {
            if self.tracks.is_some() || self.seed.is_some() {
                anyhow::bail!("--tracks and --seed apply to random roads (--road iso8608:…); the default road is a sine");
            }
            let spec = self.spec();
            let road = SineRoad::new(model, spec)?;
            let summary = RoadSummary {
                kind: "sine",
                description: road.describe(),
                spec: wbv::road::SineProfile {
                    amplitude_m: spec.amplitude_m,
                    wavelength_m: spec.wavelength_m,
                    left_phase_rad: 0.0,
                    right_phase_rad: spec.right_phase_rad,
                }
                .canonical(),
                amplitude_m: Some(spec.amplitude_m),
                wavelength_m: Some(spec.wavelength_m),
                speed_mps: spec.speed_mps,
                frequency_hz: Some(spec.frequency_hz()),
                right_phase_deg: Some(self.right_phase),
                contact_delays_s,
                contact_tracks: model.contacts.iter().map(|c| (c.name.clone(), c.track.to_string())).collect(),
                start_note: "Initial state: at rest (zero), all contacts driven from t = 0 (the paper's form); peaks include the start-up transient.".into(),
                is_wbv_default: self.is_default(),
            };
            return Ok((Box::new(road), summary));
        };
        let spec = RoadSpec::parse(text, &self.defaults()?)?;
        if (self.tracks.is_some() || self.seed.is_some()) && spec.iso_psds().is_empty() {
            anyhow::bail!("--tracks and --seed apply to random roads (iso8608); road '{text}' has none");
        }
        let road = spec.road(model, self.speed, duration_s)?;
        let summary = RoadSummary {
            kind: spec.kind(),
            description: road.describe(),
            spec: spec.canonical(),
            amplitude_m: None,
            wavelength_m: None,
            speed_mps: self.speed,
            frequency_hz: None,
            right_phase_deg: None,
            contact_delays_s,
            contact_tracks: model.contacts.iter().map(|c| (c.name.clone(), c.track.to_string())).collect(),
            start_note: "Initial state: at rest (zero); at t = 0 the foremost contact stands at distance 0 of the road and the others behind it (wheelbase/speed later on the same profile); random roads are flat behind distance 0 and fade in; peaks include any start-up transient.".into(),
            is_wbv_default: false,
        };
        Ok((Box::new(road), summary))
    }

    /// `--seed` and `--tracks` as defaults of the spec's random terms.
    pub fn defaults(&self) -> Result<RoadDefaults> {
        super::road::road_defaults(self.seed, self.tracks.as_deref())
    }
}

/// Run length, sampling and the working day.
#[derive(Args, Clone, Debug)]
pub struct RunOptions {
    /// Simulated time, s.
    #[arg(long, default_value_t = 120.0, value_name = "S", allow_hyphen_values = true)]
    pub duration: f64,
    /// Sample rate, Hz.
    #[arg(long, default_value_t = 1000.0, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: f64,
    /// Hours of such driving per working day, for A(8). Without it no day is assumed: the
    /// verdict gives the hours a day to the action and limit values.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub hours: Option<f64>,
    /// Leave the first S seconds (the start-up from rest) out of every ISO 2631 metric, s
    /// (simulate: default 0, the paper's form; run: default from the slowest mode's decay).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub settle: Option<f64>,
}

/// Simulate a model over a road; tabulate r.m.s. and peak absolute acceleration per DOF and the
/// ISO 2631-1 assessment of the seat.
#[derive(Args)]
#[command(
    after_help = "Examples:\n  wbv simulate saravanan-half-car\n  wbv simulate my-tractor.toml --speed 3 --wavelength 2 --duration 60 --json\n  wbv simulate saravanan-half-car --set seat-body.k=3000 --out results/\n  wbv simulate saravanan-full-car --road iso8608:D --speed 3 --tracks independent --seed 7\n  wbv simulate saravanan-full-car --occupant boileau-rakheja-4dof --road bump:height=0.05,length=0.5,at=10 --duration 20\n  wbv simulate saravanan-full-car --road iso8608:D --tracks exponential:rho=2,width=1.8\n  wbv simulate saravanan-half-car --road iso8608:E --speed 5 --seed 5 --nonlinear   # a seat that hits its stops; on this draw the rear tyre flies once\n  wbv simulate saravanan-tractor --road iso8608:D --speed 3 --tracks independent   # the seat judged on x, y and z\n  wbv simulate saravanan-tractor --mount body:-0.5,0,0.9 --seat-inertial   # a higher seat, without gravity's tilt"
)]
#[command(mut_arg("out", out_help("Write timeseries.csv, summary.json and plots to this folder")))]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub options: RunOptions,
    /// The exact steady sinusoidal response from the frequency domain instead of a time run:
    /// no transient; ISO figures of the seat by the sine identities. Sine roads only: the
    /// default sine, or `--road sine:…` of one term.
    #[arg(long, conflicts_with = "out")]
    pub steady: bool,
    /// Run the full nonlinear behaviour instead of the linearisation about static equilibrium:
    /// unilateral tyres leave the road, seats hit their end-stops (exact piecewise-linear
    /// simulation, docs/nonlinear.md). Flights, impacts and the ISO 2631-5 dose are reported.
    #[arg(long, conflicts_with = "steady")]
    pub nonlinear: bool,
    #[command(flatten)]
    pub output: OutputArgs,
    /// With --out, also write PNG copies of the plots.
    #[arg(long, requires = "out")]
    pub png: bool,
}

/// Validates, simulates and summarises: the part shared by `wbv simulate` and `wbv run`. With
/// `nonlinear` the model's unilateral tyres and end-stops act (the piecewise-linear run);
/// without, the linear run says where its answer stops holding, as findings of the assessment.
///
/// With `keep_all` every output's series is kept (for the time series, the plots and the report);
/// without, only the series the assessment and the validity check read, every other output
/// streamed through its r.m.s. and peak.
pub fn simulate(model: Model, road_args: &RoadArgs, opts: &RunOptions, nonlinear: bool, keep_all: bool) -> Result<Outcome> {
    let sys = LinearSystem::assemble(&model)?;
    let sim_opts = SimOptions { duration_s: opts.duration, rate_hz: opts.rate };
    wbv::sim::check_options(&sys, &sim_opts)?;
    super::check_hours(opts.hours)?;
    check_settle(opts)?;
    // The preloads of the tyres and the origin of the stops' travel; a nonlinear run cannot go
    // without them, a linear one says why it cannot judge its own validity.
    let statics = Statics::new(&model, &sys, STANDARD_GRAVITY);
    // The seat's axes: the rows the run keeps and the assessment judges (the simulators' output
    // maps share this row order).
    let seat_axes = wbv::seat_axes::seat_axes(&sys, &sys.outputs());
    let (mut road, road_summary) = road_args.build(&model, opts.duration)?;
    let samples = (opts.duration * opts.rate).round() as usize;
    let mut model_findings = Vec::new();
    let mut streamed = None;
    let (response, stepper, nonlinear, linear_validity) = if nonlinear {
        let statics = statics.with_context(|| format!("model '{}': no static equilibrium to start the nonlinear run from", model.model.name))?;
        let (response, s) = super::nonlinear::run(&model, &sys, &statics, road.as_mut(), samples, opts.rate)?;
        model_findings.extend(s.sag_warnings.iter().map(|w| Finding::new(FindingKind::Model, w.message())));
        (response, "piecewise-linear", Some(s), None)
    } else {
        let sim = wbv::sim::Simulator::new(&sys, opts.rate);
        let map = sim.output_map();
        let rows: Vec<usize> = (0..map.names.len()).collect();
        // The checks of the linear range stream by with the run: the series they read are not
        // kept.
        let mut checks = statics.as_ref().ok().map(|st| TimeRunChecks::new(&model, st));
        // Which check reads each output row.
        let mut reader = vec![None; map.names.len()];
        for (i, (n, k)) in checks.iter().flat_map(|c| c.outputs.iter()).enumerate() {
            if let Some(r) = map.row(n, *k) {
                reader[r] = Some(i);
            }
        }
        let (response, all) = if keep_all {
            (sim.run(road.as_mut(), samples, &rows)?, None)
        } else {
            // What the assessment reads: the seat's axes.
            let keep: Vec<usize> = seat_axes.iter().filter_map(|a| map.row(&a.name, OutputKind::SeatAxis)).collect();
            let mut observe = |r: usize, block: &[f64]| {
                if let (Some(c), Some(i)) = (checks.as_mut(), reader[r]) {
                    c.push(i, block);
                }
            };
            let watch: Vec<usize> = (0..reader.len()).filter(|&r| reader[r].is_some()).collect();
            let (response, stats) = sim.run_keeping(road.as_mut(), samples, &rows, &keep, &watch, &mut observe)?;
            (response, Some(stats))
        };
        streamed = all.map(|s| (map.clone(), s));
        let validity = match &statics {
            Ok(st) => {
                let v = match checks {
                    Some(c) if !keep_all => c.finish(st, samples),
                    _ => LinearValidity::from_time_run(&model, st, &response),
                };
                model_findings.extend(v.warnings.iter().map(|w| Finding::new(FindingKind::Model, w.message())));
                Some(v)
            }
            Err(e) => {
                model_findings.push(Finding::new(FindingKind::Model, format!("the linear answer cannot be judged against the model's nonlinear links: {e}")));
                None
            }
        };
        (response, if sim.is_modal() { "modal" } else { "dense" }, None, validity)
    };
    // Gathered by the run as it wrote each block: no pass over the series here.
    let stats = |name: &str, kind| match &streamed {
        Some((map, all)) => map.row(name, kind).map_or((0.0, 0.0), |i| (all[i].rms(), all[i].peak())),
        None => response.index(name, kind).map_or((0.0, 0.0), |i| (response.stats(i).rms(), response.stats(i).peak())),
    };
    let (dofs, links) = summaries(&sys, stats);
    let mut notes = model_notes(&model, road_args, &road.describe());
    notes.push(road_summary.start_note.clone());
    if nonlinear.is_some() && !model.is_nonlinear() {
        notes.push(
            "--nonlinear: the model declares no unilateral link (contact = \"unilateral\") and no stops, so the nonlinear run is the linear one (docs/nonlinear.md §1)."
                .into(),
        );
    }
    notes.extend(wbv::seat_axes::seat_axes_note(&sys));
    let iso2631 = match model.seat_body() {
        None => {
            notes.push("ISO 2631: not assessed, the model names no seat (model.seat).".into());
            None
        }
        Some(_) => {
            let axes = seat_axes.iter().map(|a| Ok((a.spec(), response.get(&a.name, OutputKind::SeatAxis).context("seat output")?))).collect::<Result<Vec<_>>>()?;
            // End-stop impacts make the seat's record shocky: ISO 2631-5 is always computed for a
            // nonlinear run, not only above a crest factor of 9.
            let shock = if nonlinear.is_some() { ShockRequest::Always } else { ShockRequest::Auto };
            match seat_assessment(&axes, opts, shock, model_findings.clone()) {
                Ok(a) => Some(a),
                Err(e) => {
                    notes.push(format!("ISO 2631: not assessed: {e}"));
                    None
                }
            }
        }
    };
    let summary = Summary {
        model: model.model.name.clone(),
        duration_s: opts.duration,
        rate_hz: opts.rate,
        stepper,
        road: road_summary,
        dofs,
        links,
        seat: model.seat_body().map(str::to_string),
        iso2631,
        nonlinear,
        linear_validity,
        notes,
    };
    Ok(Outcome { model, response, summary })
}

/// The seat's ISO 2631 assessment from its axes' accelerations (m/s² at `opts.rate`), leaving
/// out the first `opts.settle` seconds; `shock` says when ISO 2631-5 is computed, and
/// `model_findings` (the model's, e.g. a tyre that would lift off) are said before the verdict.
pub fn seat_assessment(axes: &[(AxisSpec, &[f64])], opts: &RunOptions, shock: ShockRequest, model_findings: Vec<Finding>) -> Result<Assessment> {
    let settle = opts.settle.unwrap_or(0.0);
    let len = axes.iter().map(|(_, a)| a.len()).min().unwrap_or(0);
    let skip = ((settle * opts.rate).round() as usize).min(len);
    let mut findings = model_findings;
    if settle > 0.0 {
        findings.push(Finding::new(FindingKind::Settle, format!("the first {settle:.2} s of the run (its start-up from rest) are left out of the ISO 2631 metrics")));
    }
    let setup = Setup { shock, ..Setup::seat_health(opts.hours) };
    let series: Vec<(AxisSpec, &[f64])> = axes.iter().map(|(spec, a)| (spec.clone(), &a[skip..])).collect();
    Ok(assess_series(setup, opts.rate, &series, findings, Vec::new(), skip as f64 / opts.rate)?)
}

/// The per-DOF and per-link figures from `stats(name, kind)` = (r.m.s., peak): shared by the
/// time run and the steady response, so both report the same fields.
fn summaries(sys: &LinearSystem, stats: impl Fn(&str, OutputKind) -> (f64, f64)) -> (Vec<DofSummary>, Vec<LinkSummary>) {
    let dofs = sys
        .dofs
        .iter()
        .map(|d| {
            let (ra, pa) = stats(&d.name, OutputKind::Acceleration);
            let (rv, _) = stats(&d.name, OutputKind::Velocity);
            let (rd, pd) = stats(&d.name, OutputKind::Displacement);
            DofSummary {
                name: d.name.clone(),
                acceleration_unit: if d.unit() == "rad" { "rad/s²" } else { "m/s²" },
                rms_acceleration: ra,
                peak_acceleration: pa,
                rms_velocity: rv,
                rms_displacement: rd,
                peak_displacement: pd,
            }
        })
        .collect();
    let links = sys
        .links
        .iter()
        .map(|l| {
            let (rd, pd) = stats(&l.name, OutputKind::Deflection);
            let (rf, pf) = stats(&l.name, OutputKind::Force);
            LinkSummary { name: l.name.clone(), rms_deflection: rd, peak_deflection: pd, rms_force: rf, peak_force: pf }
        })
        .collect();
    (dofs, links)
}

/// Checks `--settle`: at least 0 and leaving at least 1 s of the run (MTVV needs it).
pub fn check_settle(opts: &RunOptions) -> Result<()> {
    let Some(settle) = opts.settle else { return Ok(()) };
    if !(settle.is_finite() && settle >= 0.0) {
        anyhow::bail!("--settle must be a duration of at least 0 s, got {settle} s");
    }
    if settle + 1.0 > opts.duration {
        anyhow::bail!("--settle {settle} s leaves less than 1 s of the {} s run to assess (MTVV needs 1 s)", opts.duration);
    }
    Ok(())
}

/// The model's own notes, and the assumption behind wbv's default road when it is the one used
/// (`road` is its description).
fn model_notes(model: &Model, road_args: &RoadArgs, road: &str) -> Vec<String> {
    let mut notes = model.model.notes.clone();
    if road_args.is_default() {
        // Only the paper's models come with the paper's silence about the road.
        let why = if model.model.name.starts_with("saravanan") { "the paper gives no excitation" } else { "no road was given" };
        notes.push(format!("Assumption (wbv): {why}; wbv's default road (docs/models.md §6) is used: {road}."));
    }
    notes
}

/// Writes summary.json, the SVG plots and report.html into `dir`, timeseries.csv with `series`
/// (every output at every sample), and PNG copies of the plots with `png`.
pub fn write_outputs(dir: &Path, outcome: &Outcome, paper: Option<PaperTable>, png: bool, series: bool) -> Result<()> {
    if series {
        write_timeseries(dir, &outcome.response)?;
    }
    write_json(dir, "summary.json", &outcome.summary)?;
    // What the report shows of the model itself, found here: the report derives nothing.
    let sys = LinearSystem::assemble(&outcome.model)?;
    let facts = crate::report::simulation::ModelFacts::of(&outcome.model, &sys, outcome.summary.road.speed_mps)?;
    let (report, figures) = simulation_report(outcome, &facts, paper, png.then_some(dir))?;
    for f in &figures {
        std::fs::write(dir.join(format!("{}.svg", f.file_stem)), &f.svg)?;
    }
    std::fs::write(dir.join("report.html"), report.render())?;
    Ok(())
}

/// timeseries.csv: the time and every output, a row per sample.
fn write_timeseries(dir: &Path, r: &TimeResponse) -> Result<()> {
    let path = dir.join("timeseries.csv");
    let file = std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    write!(w, "time [s]")?;
    for i in 0..r.names.len() {
        write!(w, ",{} {} [{}]", r.names[i], r.kinds[i].name(), r.units[i])?;
    }
    writeln!(w)?;
    let mut line = Vec::with_capacity(32 * (r.names.len() + 1));
    for k in 0..r.samples {
        line.clear();
        // Time keeps every digit (shortest round-trip text): 7 digits would lose the
        // millisecond after 10 000 s.
        let _ = write!(line, "{}", r.time(k));
        for i in 0..r.names.len() {
            line.push(b',');
            csv_number::push(&mut line, r.series(i)[k]);
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    w.flush()?;
    Ok(())
}

/// Number formatting for the CSV: 7 significant digits in scientific notation (`-1.234567e-3`),
/// far below any model's uncertainty. Written by hand because the standard formatter's exact
/// decimal expansion took three quarters of `wbv run` (5 million numbers).
mod csv_number {
    /// Appends `v` to `out`.
    pub fn push(out: &mut Vec<u8>, v: f64) {
        if v == 0.0 {
            out.push(b'0');
            return;
        }
        if !v.is_finite() {
            out.extend_from_slice(if v.is_nan() {
                b"NaN"
            } else if v > 0.0 {
                b"inf"
            } else {
                b"-inf"
            });
            return;
        }
        if v < 0.0 {
            out.push(b'-');
        }
        let a = v.abs();
        let mut e = a.log10().floor() as i32;
        let mut m = (a / 10f64.powi(e) * 1e6).round() as u64;
        // log10 and the scaling can be off by one ulp at a power of ten: renormalise.
        if m >= 10_000_000 {
            m = (m + 5) / 10;
            e += 1;
        } else if m < 1_000_000 {
            m = (a / 10f64.powi(e - 1) * 1e6).round() as u64;
            e -= 1;
        }
        let mut digits = [0u8; 7];
        for d in digits.iter_mut().rev() {
            *d = b'0' + (m % 10) as u8;
            m /= 10;
        }
        out.push(digits[0]);
        out.push(b'.');
        out.extend_from_slice(&digits[1..]);
        out.push(b'e');
        if e < 0 {
            out.push(b'-');
        }
        let e = e.unsigned_abs();
        if e >= 100 {
            out.push(b'0' + (e / 100) as u8);
        }
        if e >= 10 {
            out.push(b'0' + (e / 10 % 10) as u8);
        }
        out.push(b'0' + (e % 10) as u8);
    }

    #[cfg(test)]
    mod tests {
        #[test]
        fn seven_significant_digits_round_trip() {
            for &v in &[1.0, -1.0, 0.1, 123456789.0, 1.2345675e-7, 9.9999996, 9.99999949, -3.3e-300, 2.5e300, 0.001234567, std::f64::consts::PI] {
                let mut b = Vec::new();
                super::push(&mut b, v);
                let s = String::from_utf8(b).unwrap();
                let back: f64 = s.parse().unwrap();
                assert!((back - v).abs() <= 5e-7 * v.abs(), "{v} → {s}");
                let mantissa = s.trim_start_matches('-').split('e').next().unwrap();
                assert_eq!(mantissa.len(), 8, "{v} → {s}");
                assert!(mantissa.as_bytes()[0] != b'0', "{v} → {s}");
            }
            let mut b = Vec::new();
            super::push(&mut b, 0.001234567);
            assert_eq!(String::from_utf8(b).unwrap(), format!("{:.6e}", 0.001234567));
        }
    }
}

/// The exact steady response to the sine road, from the frequency domain: every r.m.s. is
/// |Y|/√2, every peak |Y|; the seat's ISO 2631 figures follow from the sine identities
/// (a_w = |Y||Wk(f)|/√2, VDV = |Y||Wk|(3T/8)^¼, MTVV = a_w, crest factor √2) over a day of it.
pub fn steady_summary(model: &Model, road_args: &RoadArgs, opts: &RunOptions) -> Result<Summary> {
    let sys = LinearSystem::assemble(model)?;
    super::check_hours(opts.hours)?;
    let (_, mut road_summary) = road_args.build(model, opts.duration)?;
    let sine = match &road_args.road {
        None => road_args.spec(),
        Some(text) => RoadSpec::parse(text, &road_args.defaults()?)?
            .single_sine(road_args.speed)
            .with_context(|| format!("--steady takes a sine road of one term (e.g. --road sine:amplitude=0.01,wavelength=2); '{text}' is not one"))?,
    };
    let road = SineRoad::new(model, sine)?;
    let map = sys.outputs();
    let rms_all = wbv::freq::steady::steady_rms(&sys, &road)?;
    let rms_of = |name: &str, kind| map.row(name, kind).map_or(0.0, |r| rms_all[r]);
    let root2 = 2f64.sqrt();
    // A sinusoid's peak is √2 times its r.m.s.
    let (dofs, links) = summaries(&sys, |name, kind| {
        let r = rms_of(name, kind);
        (r, root2 * r)
    });
    let mut notes = model_notes(model, road_args, &road.describe());
    road_summary.start_note = "Steady state: the exact response of the frequency domain, without any start-up transient.".into();
    notes.push(road_summary.start_note.clone());
    // Validity from the amplitudes (√2 × r.m.s. of a sinusoid).
    let (linear_validity, model_findings) = match Statics::new(model, &sys, STANDARD_GRAVITY) {
        Ok(st) => {
            let v = LinearValidity::from_steady(model, &st, |name, kind| map.row(name, kind).map(|r| root2 * rms_all[r]));
            let f = v.warnings.iter().map(|w| Finding::new(FindingKind::Model, w.message())).collect();
            (Some(v), f)
        }
        Err(e) => (None, vec![Finding::new(FindingKind::Model, format!("the linear answer cannot be judged against the model's nonlinear links: {e}"))]),
    };
    notes.extend(wbv::seat_axes::seat_axes_note(&sys));
    let iso2631 = match model.seat_body() {
        None => None,
        Some(_) => {
            // A sinusoid of r.m.s. Y/√2 weighted at its frequency: a_w = |W(f)|·Y/√2, exact.
            let f = road.omega() / (2.0 * std::f64::consts::PI);
            let levels: Vec<(AxisSpec, AxisLevels)> = wbv::seat_axes::seat_axes(&sys, &map)
                .iter()
                .map(|a| (a.spec(), AxisLevels { aw: rms_all[a.row] * a.weighted().weighting.analog_response(f).0, basis: VdvBasis::Sine }))
                .collect();
            Some(assess_levels(Setup::seat_health(opts.hours), opts.duration, &levels, model_findings, Vec::new())?)
        }
    };
    Ok(Summary {
        model: model.model.name.clone(),
        duration_s: opts.duration,
        rate_hz: opts.rate,
        stepper: "steady (exact frequency response, no time run)",
        road: road_summary,
        dofs,
        links,
        seat: model.seat_body().map(str::to_string),
        iso2631,
        nonlinear: None,
        linear_validity,
        notes,
    })
}

/// Runs `wbv simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let model = args.model.resolve()?;
    if args.steady {
        let summary = steady_summary(&model, &args.road, &args.options)?;
        if args.output.json {
            print_json(&summary)?;
        } else {
            print_human(&summary, None);
        }
        return Ok(());
    }
    let (outcome, written) = with_output(
        &args.output,
        || simulate(model, &args.road, &args.options, args.nonlinear, args.output.out.is_some()),
        |dir, o| write_outputs(dir, o, None, args.png, true),
    )?;
    if args.output.json {
        print_json(&outcome.summary)?;
    } else {
        print_human(&outcome.summary, None);
        if let Some(p) = written {
            print_written(&p, "report.html, timeseries.csv, summary.json, *.svg");
        }
    }
    Ok(())
}

/// Prints the tables and notes of a summary for people.
pub fn print_human(summary: &Summary, extra: Option<ExtraColumn>) {
    let method = if summary.stepper.starts_with("steady") { summary.stepper.to_string() } else { format!("{} exact discretisation", summary.stepper) };
    println!("Model '{}': {} s at {} Hz ({method})", summary.model, summary.duration_s, summary.rate_hz);
    println!("Road: {}", summary.road.description);
    println!();
    print!("{}", dof_table(summary, extra));
    println!();
    if let Some(n) = &summary.nonlinear {
        print!("{}", crate::render::nonlinear::outcome_text(n));
        println!();
    }
    // With an assessment the model's findings come with it, before the verdict.
    if summary.iso2631.is_none() {
        if let Some(v) = &summary.linear_validity {
            print!("{}", crate::render::nonlinear::validity_text(v));
        }
        for w in summary.nonlinear.iter().flat_map(|n| &n.sag_warnings) {
            println!("warning: {}", w.message());
        }
    }
    print!("{}", iso_text(summary));
    if !summary.notes.is_empty() {
        println!("\nNotes:");
        for n in &summary.notes {
            println!("  - {n}");
        }
    }
}
