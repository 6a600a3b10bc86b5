//! `wbv road SPEC [--length M] [--step M] [--out DIR] [--json]`: a road profile for inspection.

use crate::output::{create_file, out_default, print_json, print_written, with_output, write_json, OutputArgs};
use crate::plot::{write_svg, Chart, Scale, Series};
use crate::table::Table;
use anyhow::{bail, Result};
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::Path;
use wbv::model::Track;
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::road::spectrum::{welch, Psd};
use wbv::road::{RoadDefaults, RoadSpec, Term};

/// Most samples `wbv road` writes (the CSV would pass 1 GB beyond).
const MAX_SAMPLES: usize = 20_000_000;

/// Generate a road profile for inspection: its heights (CSV), its PSD against the ISO 8608
/// class lines (SVG, log–log) and its r.m.s. height.
#[derive(Args)]
#[command(after_help = "SPEC: terms joined by '+', each KIND[:key=value,…] (SI units, phases in degrees), or a road TOML file:
  sine[:amplitude=0.025,wavelength=1,phase=0,right_phase=0]
  chirp:amplitude=A,from=λ1,to=λ2,length=D[,right_phase=0]    wavelength λ1 → λ2 (m) over D m
  iso8608:CLASS (A–H) or iso8608:gd=Gd(n0) m³ [,w=2,n_min=0.011,n_max=2.83,seed=1,
      tracks=identical|independent|exponential,rho=ρ,width=B (m),components=1024,fade=5]
      (a sum of sinusoids; the road starts flat at the front contact and fades in over fade m)
  bump:height=H,length=L,at=S[,track=both|left|right]          half sine
  pothole:depth=D,length=L,at=S[,track=…]                      haversine dip
  step:height=H,length=L,at=S[,track=…]                        raised-cosine ramp of length L
  csv:FILE                                                     distance, left, right (m)
Distances: obstacles start S m ahead of the front contact at t = 0; a CSV profile starts under the rearmost contact.
Road file (.toml): [[profile]] tables with kind = \"…\" and the same keys, e.g.
  [[profile]]
  kind = \"iso8608\"
  class = \"D\"
  tracks = \"independent\"

Examples:
  wbv road iso8608:D --out road-d/
  wbv road iso8608:D --tracks independent --seed 7 --length 5000 --json
  wbv road bump:height=0.05,length=0.5,at=10
  wbv road 'iso8608:C,seed=3+pothole:depth=0.04,length=0.6,at=50,track=left'
  wbv road sine:amplitude=0.025,wavelength=1")]
#[command(mut_arg("out", out_default("Folder for profile.csv, psd.csv, psd.svg, profile.svg and summary.json", "wbv-road")))]
#[command(mut_arg("json", |a| a.help("Print one JSON object on stdout instead of a table")))]
pub struct RoadArgs {
    /// The road (see below).
    pub spec: String,
    /// Length of profile to generate, m (default: 2000 for random roads, the file's for a CSV,
    /// past the last obstacle, or 200).
    #[arg(long, value_name = "M")]
    pub length: Option<f64>,
    /// Distance between samples, m.
    #[arg(long, default_value_t = 0.05, value_name = "M")]
    pub step: f64,
    /// Default seed of random terms (same seed, same road, on every machine).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Default relation of the tracks of random terms: identical, independent or
    /// exponential:rho=R,width=B.
    #[arg(long, value_name = "RELATION")]
    pub tracks: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// One track's figures.
#[derive(Serialize)]
struct TrackSummary {
    track: &'static str,
    /// r.m.s. height about zero, m.
    rms_height_m: f64,
    /// Highest and lowest height, m.
    max_height_m: f64,
    min_height_m: f64,
}

/// What `wbv road` reports.
#[derive(Serialize)]
struct Summary {
    kind: &'static str,
    description: String,
    /// The road with every parameter written out.
    spec: String,
    length_m: f64,
    step_m: f64,
    samples: usize,
    tracks: Vec<TrackSummary>,
    /// r.m.s. height the ISO 8608 terms should have over their band, m (closed form).
    iso8608_expected_rms_m: Option<f64>,
    /// Welch PSD: segment length (m), resolution (cycles/m) and number of averages.
    psd_segment_m: f64,
    psd_resolution_cycles_per_m: f64,
    psd_averages: usize,
    /// The folder written, on stdout's JSON only; null in summary.json inside the folder (the
    /// folder may be moved) and when nothing was written.
    output_folder: Option<String>,
}

/// Mean density in fractional-octave bands (1/`per_octave` octave) from the first non-zero
/// frequency up: (band centres, means); bands without a bin are skipped.
fn octave_average(f: &[f64], d: &[f64], per_octave: i32) -> (Vec<f64>, Vec<f64>) {
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let Some(&first) = f.iter().find(|&&x| x > 0.0) else { return (xs, ys) };
    let last = f[f.len() - 1];
    let half = 2f64.powf(0.5 / per_octave as f64);
    let mut centre = first * half;
    while centre / half <= last {
        let (lo, hi) = (centre / half, centre * half);
        let (sum, n) = f.iter().zip(d).filter(|(x, _)| **x >= lo && **x < hi).fold((0.0, 0), |(s, n), (_, y)| (s + y, n + 1));
        if n > 0 {
            xs.push(centre);
            ys.push(sum / n as f64);
        }
        centre *= half * half;
    }
    (xs, ys)
}

/// A default length that shows the whole road: a measured file's own length, else past the
/// last obstacle or sweep, 2000 m for random roads, 200 m at least.
fn default_length(spec: &RoadSpec) -> Result<f64> {
    let measured = spec.terms.iter().filter_map(|t| if let Term::Measured(p) = t { Some(p) } else { None });
    let mut shortest: Option<f64> = None;
    for p in measured {
        let l = wbv::road::measured::MeasuredProfile::load(p)?.length_m();
        shortest = Some(shortest.map_or(l, |s: f64| s.min(l)));
    }
    if let Some(l) = shortest {
        return Ok(l);
    }
    let mut len: f64 = 200.0;
    for t in &spec.terms {
        len = len.max(match t {
            Term::Iso8608 { .. } => 2000.0,
            Term::Chirp(c) => c.length_m * 1.05,
            Term::Obstacle(o) => o.at_m + o.length_m + 10.0,
            Term::Measured(p) => wbv::road::measured::MeasuredProfile::load(p)?.length_m(),
            Term::Sine(_) => 0.0,
        });
    }
    Ok(len)
}

/// `--seed` and `--tracks` as the defaults of a spec's random terms (`wbv road` and every verb
/// that takes `--road`).
pub fn road_defaults(seed: Option<u64>, tracks: Option<&str>) -> Result<RoadDefaults> {
    let mut d = RoadDefaults::default();
    if let Some(s) = seed {
        d.seed = s;
    }
    if let Some(t) = tracks {
        d.tracks = wbv::road::spec::parse_tracks(t, None, None).map_err(|e| anyhow::anyhow!("--tracks: {e}"))?;
    }
    Ok(d)
}

/// A generated profile with its spectra, ready to write.
struct Generated {
    distance: Vec<f64>,
    heights: [Vec<f64>; 2],
    psd: [Psd; 2],
    summary: Summary,
}

/// Runs `wbv road`.
pub fn run(args: &RoadArgs) -> Result<()> {
    let spec = RoadSpec::parse(&args.spec, &road_defaults(args.seed, args.tracks.as_deref())?)?;
    if !(args.step.is_finite() && args.step > 0.0) {
        bail!("--step must be positive and finite, got {} m", args.step);
    }
    let length = match args.length {
        Some(l) if !(l.is_finite() && l > 0.0) => bail!("--length must be positive and finite, got {l} m"),
        Some(l) => l,
        None => default_length(&spec)?,
    };
    let samples = (length / args.step).floor() as usize + 1;
    if samples > MAX_SAMPLES {
        bail!("{length} m every {} m is {samples} samples, more than wbv road writes ({MAX_SAMPLES}): raise --step or shorten --length", args.step);
    }
    if samples < 16 {
        bail!("{length} m every {} m is only {samples} samples; wbv road needs at least 16", args.step);
    }
    let mut profile = spec.profile()?;
    profile.check_span(0.0, length, length)?;
    let isos = spec.iso_psds();
    // The class lines over the (first) ISO band, or ISO 8608's own.
    let band = isos.first().copied().unwrap_or(Iso8608::class(RoadClass::A));

    let generate = || -> Result<Generated> {
        let mut heights = [vec![0.0; samples], vec![0.0; samples]];
        let mut slope = vec![0.0; samples];
        for (t, track) in [Track::Left, Track::Right].into_iter().enumerate() {
            // In blocks, as a simulation draws it.
            for start in (0..samples).step_by(4096) {
                let end = (start + 4096).min(samples);
                profile.fill(track, start as f64 * args.step, args.step, &mut heights[t][start..end], &mut slope[start..end]);
            }
        }
        let distance: Vec<f64> = (0..samples).map(|i| i as f64 * args.step).collect();
        // Welch: the longest power-of-two segment giving at least 8 averages.
        let mut segment = 16usize;
        while samples >= 9 * segment {
            segment *= 2;
        }
        let psd = [welch(&heights[0], args.step, segment)?, welch(&heights[1], args.step, segment)?];
        let stats = |name: &'static str, h: &[f64]| TrackSummary {
            track: name,
            rms_height_m: (h.iter().map(|v| v * v).sum::<f64>() / h.len() as f64).sqrt(),
            max_height_m: h.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            min_height_m: h.iter().cloned().fold(f64::INFINITY, f64::min),
        };
        let summary = Summary {
            kind: spec.kind(),
            description: profile.describe(),
            spec: spec.canonical(),
            length_m: distance[samples - 1],
            step_m: args.step,
            samples,
            tracks: vec![stats("left", &heights[0]), stats("right", &heights[1])],
            iso8608_expected_rms_m: (!isos.is_empty()).then(|| isos.iter().map(|p| p.rms_height_m().powi(2)).sum::<f64>().sqrt()),
            psd_segment_m: segment as f64 * args.step,
            psd_resolution_cycles_per_m: psd[0].frequency[1],
            psd_averages: psd[0].segments,
            output_folder: None,
        };
        Ok(Generated { distance, heights, psd, summary })
    };
    let (generated, written) = with_output(&args.output, generate, |dir, g| write_outputs(dir, g, &band))?;
    let mut summary = generated.summary;
    // summary.json inside the folder keeps it empty: the folder may be moved.
    summary.output_folder = written.as_deref().map(|p| p.display().to_string());
    if args.output.json {
        return print_json(&summary);
    }
    println!("Road: {}", summary.description);
    println!("Spec: {}", summary.spec);
    println!("{} m every {} m ({} samples)\n", summary.length_m, summary.step_m, summary.samples);
    let mut t = Table::new(["track", "r.m.s. height (mm)", "max (mm)", "min (mm)"]);
    for s in &summary.tracks {
        t.row([s.track.to_string(), format!("{:.3}", s.rms_height_m * 1e3), format!("{:.3}", s.max_height_m * 1e3), format!("{:.3}", s.min_height_m * 1e3)]);
    }
    print!("{}", t.render());
    if let Some(e) = summary.iso8608_expected_rms_m {
        println!("\nISO 8608 r.m.s. height over the band (closed form): {:.3} mm", e * 1e3);
    }
    println!(
        "PSD: Welch, Hann, {} m segments ({:.4} cycles/m resolution, {} averages)",
        summary.psd_segment_m, summary.psd_resolution_cycles_per_m, summary.psd_averages
    );
    if let Some(p) = written {
        print_written(&p, "profile.csv, psd.csv, psd.svg, profile.svg, summary.json");
    }
    Ok(())
}

/// Writes profile.csv, psd.csv, psd.svg (against the class lines over `band`), profile.svg and
/// summary.json into `dir`.
fn write_outputs(dir: &Path, g: &Generated, band: &Iso8608) -> Result<()> {
    let Generated { distance, heights, psd, summary } = g;
    let samples = distance.len();
    let mut w = create_file(dir, "profile.csv")?;
    writeln!(w, "distance [m],left height [m],right height [m]")?;
    for i in 0..samples {
        writeln!(w, "{},{:.6e},{:.6e}", distance[i], heights[0][i], heights[1][i])?;
    }
    w.flush()?;

    let mut w = create_file(dir, "psd.csv")?;
    writeln!(w, "spatial frequency [cycles/m],left PSD [m^3],right PSD [m^3]")?;
    for k in 1..psd[0].frequency.len() {
        writeln!(w, "{:.6e},{:.6e},{:.6e}", psd[0].frequency[k], psd[0].density[k], psd[1].density[k])?;
    }
    w.flush()?;

    let band = *band;
    let grid: Vec<f64> = (0..=100).map(|i| band.n_min * (band.n_max / band.n_min).powf(i as f64 / 100.0)).collect();
    let lines: Vec<(String, Vec<f64>)> = RoadClass::ALL
        .iter()
        .map(|c| (format!("class {c}"), grid.iter().map(|&n| Iso8608 { gd_n0_m3: c.gd_n0(), waviness: 2.0, ..band }.displacement_psd_spatial(n)).collect()))
        .collect();
    let same = heights[0] == heights[1];
    // Sixth-octave averages for the eye (psd.csv keeps every bin): a sum of sinusoids shows
    // as lines at fine resolution, and the class lines are about band levels.
    let smooth = [octave_average(&psd[0].frequency, &psd[0].density, 6), octave_average(&psd[1].frequency, &psd[1].density, 6)];
    let mut series =
        vec![Series { label: if same { "profile, 1/6-octave mean (both tracks)" } else { "left track, 1/6-octave mean" }, x: &smooth[0].0, y: &smooth[0].1 }];
    if !same {
        series.push(Series { label: "right track, 1/6-octave mean", x: &smooth[1].0, y: &smooth[1].1 });
    }
    for (label, y) in &lines {
        series.push(Series { label, x: &grid, y });
    }
    let fmax = psd[0].frequency.last().copied().unwrap_or(1.0);
    let chart = Chart {
        title: "Road displacement PSD (Welch) against the ISO 8608 classes (geometric means)",
        x_label: "spatial frequency n (cycles/m)",
        y_label: "displacement PSD Gd(n) (m³)",
        x_scale: Scale::Log10,
        y_scale: Scale::Log10,
        series,
        x_range: Some((psd[0].frequency[1].min(band.n_min / 2.0), fmax.min(band.n_max * 4.0).max(band.n_max * 1.01))),
        // From a thousandth of class A's lowest level to ten times class H's highest: the
        // leakage floor outside the band is not the road.
        y_range: Some((RoadClass::A.gd_n0() * (band.n_max / 0.1f64).powi(-2) * 1e-3, RoadClass::H.gd_n0() * (band.n_min / 0.1f64).powi(-2) * 10.0)),
    };
    write_svg(&chart, &dir.join("psd.svg"), 900, 560)?;
    let stride = (samples / 20_000).max(1);
    let xs: Vec<f64> = distance.iter().step_by(stride).copied().collect();
    let yl: Vec<f64> = heights[0].iter().step_by(stride).copied().collect();
    let yr: Vec<f64> = heights[1].iter().step_by(stride).copied().collect();
    let mut series = vec![Series { label: if same { "both tracks" } else { "left track" }, x: &xs, y: &yl }];
    if !same {
        series.push(Series { label: "right track", x: &xs, y: &yr });
    }
    let chart = Chart {
        title: "Road profile",
        x_label: "distance (m)",
        y_label: "height (m)",
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        x_range: None,
        y_range: None,
    };
    write_svg(&chart, &dir.join("profile.svg"), 900, 420)?;
    write_json(dir, "summary.json", summary)?;
    Ok(())
}
