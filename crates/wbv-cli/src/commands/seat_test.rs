//! `wbv seat-test SEAT --class AG2 …`: the laboratory seat test of ISO 10326-1 run on a seat
//! model (SEAT value of a light and a heavy person by the frequency domain and by time runs,
//! and the damping test); `wbv seat-test --measured platform.csv --seat seat.csv`: the SEAT
//! value of a measured pair. The method: docs/seat-test.md.

pub use crate::outcome::seat_test::{
    DampingSummary, FrequencySummary, InputSummary, MeasuredSummary, PersonCurves, PersonSummary, RunSummary, SeatTestOutcome, SeatTestSummary, TimeSummary,
};
use crate::output::{print_json, print_written, with_output, write_json, OutputArgs};
use crate::table::Table;
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use wbv::seat_test::run::SEAT_WEIGHTING;
use wbv::seat_test::{damping_test, measured_seat, seat_by_frequency, seat_by_time_runs, DampingOptions, InputClass, Occupant, RunOptions, TestPerson, TestRig};
use wbv_iso2631::record::{CsvOptions, CsvRecord, RecordSource};
use wbv_iso2631::Axis;

/// The laboratory seat test (ISO 10326-1) on a seat model, or the SEAT value of a measured pair.
#[derive(Args)]
#[command(
    after_help = "Examples:\n  wbv seat-test saravanan-seat --class AG2\n  wbv seat-test saravanan-seat --class EM3 --person heavy --occupant wan-schimmels-4dof --out seat-em3/\n  wbv seat-test my-seat.toml --class IT2 --person 54 --runs 3 --duration 120 --json\n  wbv seat-test --measured platform.csv --seat seat.csv\n\nExit status: 0 done, 1 a bad input or a failed computation (the message says which), 2 a usage error."
)]
#[command(mut_arg("out", |a| a.help("Write summary.json and report.html (input PSD, spectra, transmissibility, SEAT values, damping test) to this folder")))]
pub struct SeatTestArgs {
    /// The seat part: a preset (saravanan-seat) or a model file with one base contact and
    /// `[model] seat`.
    #[arg(required_unless_present = "measured", conflicts_with = "measured")]
    pub seat_model: Option<String>,
    /// Override a parameter of the seat, e.g. `seat-body.c=400` (SI units); repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub sets: Vec<String>,
    /// Input spectral class: EM1–EM9 (ISO 7096), AG1–AG3 (ISO 5007), IT1–IT4 (EN 13490).
    #[arg(long, value_name = "CLASS", required_unless_present = "measured")]
    pub class: Option<String>,
    /// Test persons: light (55 kg), heavy (98 kg) or a mass in kg within 52–55 or 98–103 kg;
    /// comma-separated or repeated. Default: light and heavy.
    #[arg(long, value_delimiter = ',', value_name = "light|heavy|KG")]
    pub person: Vec<String>,
    /// Model the person by this occupant preset (or file), scaled to the person's mass,
    /// instead of a rigid mass on the seat.
    #[arg(long, value_name = "PRESET")]
    pub occupant: Option<String>,
    /// Time runs per person (ISO 10326-1: three).
    #[arg(long, default_value_t = 3, value_name = "N")]
    pub runs: usize,
    /// Measured duration of each run, s.
    #[arg(long, default_value_t = 60.0, value_name = "S", allow_hyphen_values = true)]
    pub duration: f64,
    /// Seed of the first run's signal (run i uses seed + i).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub seed: u64,
    /// Sample rate of the time runs, Hz (default: 500 Hz or 100 samples per period of the
    /// model's highest mode).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// Damping-test sweep range F1,F2 in Hz (default: half to twice the loaded seat's lowest
    /// natural frequency).
    #[arg(long, value_delimiter = ',', value_name = "F1,F2", allow_hyphen_values = true)]
    pub sweep: Vec<f64>,
    /// A measured platform record (CSV with a z column): with --seat, gives their SEAT value.
    #[arg(long, value_name = "CSV", requires = "seat")]
    pub measured: Option<PathBuf>,
    /// The measured seat-surface record (CSV with a z column), simultaneous with --measured.
    #[arg(long, value_name = "CSV", requires = "measured")]
    pub seat: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArgs,
}

const LIMITS: &str = "No pass or fail: the SEAT and damping-test limits of ISO 7096, ISO 5007 and EN 13490 are in the standards' texts, which are not public, so wbv gives the values only.";

/// Runs `wbv seat-test`.
pub fn run(args: &SeatTestArgs) -> Result<()> {
    if let (Some(p), Some(s)) = (&args.measured, &args.seat) {
        return run_measured(args, p, s);
    }
    let (outcome, written) = with_output(&args.output, || compute(args), write)?;
    let sum = &outcome.summary;
    if args.output.json {
        print_json(sum)?;
    } else {
        print_text(sum);
    }
    if let Some(dir) = written {
        if !args.output.json {
            print_written(&dir, "summary.json, report.html");
        }
    }
    Ok(())
}

fn persons(args: &SeatTestArgs) -> Result<Vec<TestPerson>> {
    if args.person.is_empty() {
        return Ok(vec![TestPerson::light(), TestPerson::heavy()]);
    }
    args.person.iter().map(|p| TestPerson::parse(p)).collect::<Result<Vec<_>, _>>().context("--person")
}

/// Computes the test.
pub fn compute(args: &SeatTestArgs) -> Result<SeatTestOutcome> {
    let Some(seat_name) = &args.seat_model else { bail!("give the seat part (e.g. saravanan-seat), or --measured and --seat") };
    let Some(class_name) = &args.class else { bail!("give the input class with --class (e.g. --class AG2); the classes are: {}", InputClass::names()) };
    let class: InputClass = class_name.parse().context("--class")?;
    if !(args.duration.is_finite() && args.duration > 0.0) {
        bail!("--duration must be positive and finite, got {} s", args.duration);
    }
    let sweep = match args.sweep.as_slice() {
        [] => None,
        [a, b] => Some((*a, *b)),
        _ => bail!("--sweep takes two frequencies F1,F2 in Hz"),
    };
    let persons = persons(args)?;
    let seat = wbv::resolve_model(seat_name, &args.sets)?;
    wbv::seat_test::rig::check_seat(&seat, seat_name)?;
    let occupant = match &args.occupant {
        None => Occupant::Rigid,
        Some(name) => Occupant::Biodynamic { name: name.clone(), model: Box::new(wbv::model::parts::load_part("occupant", name, None)?) },
    };
    let opts = RunOptions { runs: args.runs, duration_s: args.duration, seed: args.seed, rate_hz: args.rate, spectra: true };
    let mut people = Vec::new();
    let mut curves = Vec::new();
    for p in &persons {
        let rig = TestRig::new(&seat, seat_name, p.mass_kg, &occupant)?;
        let fd = seat_by_frequency(&rig, class)?;
        let td = seat_by_time_runs(&rig, class, &opts)?;
        people.push(PersonSummary {
            label: p.label.clone(),
            mass_kg: p.mass_kg,
            load: rig.load.clone(),
            frequency_domain: FrequencySummary {
                seat: fd.seat,
                platform_aw_m_s2: fd.platform_aw,
                seat_aw_m_s2: fd.seat_aw,
                peak_transmissibility: fd.peak.1,
                peak_hz: fd.peak.0,
                method: format!(
                    "SEAT² = ∫|H|²·|Wk|²·G df / ∫|Wk|²·G df over {}–{} Hz (Simpson in ln f), H from the model's FRF{}",
                    wbv::seat_test::run::FREQ_MIN_HZ,
                    wbv::seat_test::run::FREQ_MAX_HZ,
                    if rig.model.is_nonlinear() { "; the linear seat (end-stops ignored)" } else { "" }
                ),
            },
            time_runs: TimeSummary {
                runs: td
                    .runs
                    .iter()
                    .map(|r| RunSummary { seed: r.seed, platform_aw_m_s2: r.platform_aw, seat_aw_m_s2: r.seat_aw, seat: r.seat, stop_impacts: r.stop_impacts })
                    .collect(),
                mean: td.mean,
                std_dev: td.std_dev,
                standard_error: td.standard_error,
                max_deviation: td.max_deviation,
                agree_within_5_percent: td.agree,
                duration_s: args.duration,
                rate_hz: td.rate_hz,
                warm_up_s: td.warm_up_s,
                simulator: if td.nonlinear { "piecewise-linear (end-stops)".into() } else { "linear, exact discretisation".into() },
            },
        });
        curves.push(PersonCurves { label: format!("{} ({} kg)", p.label, p.mass_kg), frequency: fd, time: td });
    }
    let damping = damping_test(&seat, seat_name, &DampingOptions { range_hz: sweep, rate_hz: args.rate, ..Default::default() })?;
    let spec = class.spec();
    let mut notes = vec![
        format!("Persons modelled as {}.", occupant.describe()),
        "Test persons: light 55 kg and heavy 98 kg by default (ISO 10326-1; masses 52–55 kg and 98–103 kg allowed: Assumption (wbv), its reading of ISO 7096's test persons, not checked against the standard's text; the whole mass on the seat).".into(),
        format!("SEAT = seat-surface over platform {SEAT_WEIGHTING}-weighted r.m.s. acceleration (ISO 10326-1; {SEAT_WEIGHTING}, the vertical weighting of ISO 2631-1)."),
        "Time runs: seeded random-phase multisines with the class's target line amplitudes; one period measured after a fade-in and warm-up. For a linear seat every seed gives the same SEAT to rounding (the phases do not change a whole period's mean square); with end-stops the runs differ.".into(),
    ];
    if seat.is_nonlinear() {
        notes.push(
            "The seat has end-stops: the time runs and the damping test use the piecewise-linear simulator; the frequency domain gives the linear seat, stops ignored."
                .into(),
        );
    }
    let summary = SeatTestSummary {
        seat: seat.model.name.clone(),
        input: InputSummary {
            class: class.name().into(),
            standard: class.standard().reference().into(),
            machines: spec.machines.into(),
            high_pass: (spec.high_pass.order, spec.high_pass.corner_hz),
            low_pass: (spec.low_pass.order, spec.low_pass.corner_hz),
            target_rms_m_s2: spec.target_rms,
            band_hz: spec.band_hz,
            tolerance_of_peak: spec.tolerance_of_peak,
            weighting: SEAT_WEIGHTING.to_string(),
            note: spec.note.map(str::to_string),
        },
        occupant: occupant.describe(),
        persons: people,
        damping: DampingSummary {
            mass_kg: damping.mass_kg,
            platform_peak_to_peak_m: damping.peak_to_peak_m,
            range_hz: damping.range_hz,
            resonance_hz: damping.resonance_hz,
            transmissibility: damping.transmissibility,
            frf_peak_hz: damping.frf_peak.0,
            frf_peak: damping.frf_peak.1,
            nonlinear: damping.nonlinear,
            stop_impacts: damping.stop_impacts,
            rate_hz: damping.rate_hz,
            sweep: damping.sweep.clone(),
            notes: damping.notes.clone(),
        },
        limits: LIMITS.into(),
        notes,
    };
    Ok(SeatTestOutcome { summary, class, persons: curves, damping })
}

fn write(dir: &Path, o: &SeatTestOutcome) -> Result<()> {
    write_json(dir, "summary.json", &o.summary)?;
    let page = crate::report::seat_test::seat_test_report(o)?;
    std::fs::write(dir.join("report.html"), page.render()).context("cannot write report.html")
}

impl InputSummary {
    /// The input in one sentence: its filters, target r.m.s. and band, PSD tolerance.
    pub fn shape_text(&self) -> String {
        format!(
            "{}-pole high-pass {} Hz, {}-pole low-pass {} Hz, {} m/s² r.m.s. over {}–{} Hz, PSD tolerance ±{:.0} % of its peak",
            self.high_pass.0,
            self.high_pass.1,
            self.low_pass.0,
            self.low_pass.1,
            self.target_rms_m_s2,
            self.band_hz.0,
            self.band_hz.1,
            100.0 * self.tolerance_of_peak
        )
    }
}

fn print_text(s: &SeatTestSummary) {
    let i = &s.input;
    println!("Seat test of '{}' — input class {} ({})", s.seat, i.class, i.standard);
    println!("Input: {}; both accelerations weighted {}", i.shape_text(), i.weighting);
    let who: Vec<String> = s.persons.iter().map(|p| format!("{} {} kg", p.label, p.mass_kg)).collect();
    println!("Persons: {}; each {}\n", who.join(", "), s.occupant);
    let mut t = Table::new(vec!["person", "SEAT (frequency domain)", "SEAT (time runs, mean)", "runs", "spread", "within ±5 %", "stop impacts"]);
    for p in &s.persons {
        let tr = &p.time_runs;
        let impacts: Option<usize> = tr.runs.iter().map(|r| r.stop_impacts).sum();
        t.row(vec![
            format!("{} ({} kg)", p.label, p.mass_kg),
            format!("{:.3}", p.frequency_domain.seat),
            format!("{:.3}", tr.mean),
            format!("{} × {} s", tr.runs.len(), tr.duration_s),
            format!("±{:.2} %", tr.max_deviation * 100.0),
            if tr.agree_within_5_percent { "yes".into() } else { "NO".into() },
            impacts.map(|n| n.to_string()).unwrap_or_else(|| "–".into()),
        ]);
    }
    print!("{}", t.render());
    let d = &s.damping;
    println!(
        "\nDamping test: {} kg inert mass, sinusoidal sweep {:.2}–{:.2} Hz, platform {:.1} mm peak to peak: transmissibility at resonance {:.3} at {:.3} Hz (linear FRF peak {:.3} at {:.3} Hz){}.",
        d.mass_kg,
        d.range_hz.0,
        d.range_hz.1,
        d.platform_peak_to_peak_m * 1e3,
        d.transmissibility,
        d.resonance_hz,
        d.frf_peak,
        d.frf_peak_hz,
        d.stop_impacts.map(|n| format!("; {n} stop impacts at resonance")).unwrap_or_default()
    );
    println!("\n{}", s.limits);
    println!("\nNotes:");
    for n in s.notes.iter().chain(&d.notes) {
        println!("- {n}");
    }
}

/// The vertical record of a CSV file, m/s², and its rate.
fn read_z(path: &Path) -> Result<(Vec<f64>, f64)> {
    let opts = CsvOptions { only_axes: vec![Axis::Z], ..Default::default() };
    let mut rec = CsvRecord::open(path, &opts).with_context(|| format!("reading {}", path.display()))?;
    let Some(iz) = rec.axes().iter().position(|a| *a == Axis::Z) else {
        bail!("{}: no vertical (z) column; name it z, az, acc_z or a_z", path.display());
    };
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); rec.axes().len()];
    let mut z = Vec::new();
    loop {
        let n = rec.next_block(&mut out, 1 << 16).with_context(|| format!("reading {}", path.display()))?;
        if n == 0 {
            break;
        }
        z.extend_from_slice(&out[iz]);
    }
    Ok((z, rec.rate_hz()))
}

fn run_measured(args: &SeatTestArgs, platform: &Path, seat: &Path) -> Result<()> {
    let (p, fp) = read_z(platform)?;
    let (s, fs) = read_z(seat)?;
    let m = measured_seat(&p, fp, &s, fs)?;
    let sum = MeasuredSummary {
        platform_file: platform.display().to_string(),
        seat_file: seat.display().to_string(),
        rate_hz: m.rate_hz,
        samples: m.samples,
        duration_s: m.samples as f64 / m.rate_hz,
        weighting: SEAT_WEIGHTING.to_string(),
        platform_aw_m_s2: m.platform_aw,
        seat_aw_m_s2: m.seat_aw,
        seat: m.seat,
        notes: vec![
            "SEAT = seat a_w / platform a_w, each the z axis's Wk-weighted r.m.s. of the one ISO 2631 assessment (wbv_iso2631::assessment) over the whole record.".into(),
            LIMITS.into(),
        ],
    };
    let (_, written) = with_output(&args.output, || Ok(()), |dir, _| write_json(dir, "summary.json", &sum))?;
    if args.output.json {
        return print_json(&sum);
    }
    println!(
        "SEAT of a measured pair: platform '{}', seat '{}' ({} samples at {} Hz, {:.1} s)",
        sum.platform_file, sum.seat_file, sum.samples, sum.rate_hz, sum.duration_s
    );
    println!("Platform a_w ({}) {:.4} m/s², seat a_w {:.4} m/s²: SEAT = {:.3}", sum.weighting, sum.platform_aw_m_s2, sum.seat_aw_m_s2, sum.seat);
    for n in &sum.notes {
        println!("- {n}");
    }
    if let Some(dir) = written {
        print_written(&dir, "summary.json");
    }
    Ok(())
}
