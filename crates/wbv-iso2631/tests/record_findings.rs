//! What the readers find in the data (issue 12 point 3): clipping, flat and all-NaN axes,
//! units that look wrong, axes named twice, ms time columns, gaps, the rate from the mean
//! interval, European delimiters and decimal commas, and g on translational axes only.
use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::PathBuf;
use wbv_iso2631::record::{
    parse_mapping, CsvOptions, CsvRecord, Extreme, FindingKind, RecordFinding, RecordSource, TimeUnit, Units, WavOptions, WavRecord, CLIP_MIN_RUN, G,
};
use wbv_iso2631::{Axis, Iso2631Error};

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Every sample of every axis, read in blocks of `block`.
fn read_all(r: &mut dyn RecordSource, block: usize) -> Result<Vec<Vec<f64>>, Iso2631Error> {
    let n = r.axes().len();
    let mut all = vec![Vec::new(); n];
    let mut buf = vec![Vec::new(); n];
    loop {
        let k = r.next_block(&mut buf, block)?;
        if k == 0 {
            return Ok(all);
        }
        for (a, b) in all.iter_mut().zip(&buf) {
            a.extend_from_slice(b);
        }
    }
}

/// A CSV of `n` rows at `fs`: t (printed to `tdec` decimals) and the columns of `row(t)`.
fn csv(header: &str, n: usize, fs: f64, tdec: usize, row: impl Fn(f64) -> String) -> String {
    let mut s = format!("{header}\n");
    for k in 0..n {
        let t = k as f64 / fs;
        writeln!(s, "{t:.tdec$},{}", row(t)).unwrap();
    }
    s
}

/// The samples of every axis, the findings, and the reader.
type Read = (Vec<Vec<f64>>, Vec<RecordFinding>, CsvRecord);

fn open_read(text: &str, opts: &CsvOptions) -> Result<Read, Iso2631Error> {
    let d = tempfile::tempdir().unwrap();
    let p = write(&d, "r.csv", text);
    let mut r = CsvRecord::open(&p, opts)?;
    let all = read_all(&mut r, 1000)?;
    let f = r.findings().to_vec();
    Ok((all, f, r))
}

fn kinds(f: &[RecordFinding]) -> Vec<&FindingKind> {
    f.iter().map(|f| &f.kind).collect()
}

#[test]
fn clipping_runs_at_the_extremes_are_counted_with_their_times() {
    // A 5 Hz sine of amplitude 2 clipped at ±1.5, 10 s at 1 kHz: one clipped top and one
    // clipped bottom per period, so 50 runs at each extreme.
    let clip = |t: f64| (2.0 * (TAU * 5.0 * t).sin()).clamp(-1.5, 1.5);
    let text = csv("t,z", 10_000, 1000.0, 3, |t| format!("{:.6}", clip(t)));
    let (all, f, _) = open_read(&text, &CsvOptions::default()).unwrap();
    // The count of samples at each extreme, straight from the data.
    let at = |v: f64| all[0].iter().filter(|&&x| x == v).count() as u64;
    let (top, bottom) = (at(1.5), at(-1.5));
    assert!(top > 40 * 50, "premise: long flat tops ({top})");
    let mut seen = 0;
    for k in kinds(&f) {
        if let FindingKind::Clipping { extreme, value, runs, samples, first_s } = k {
            seen += 1;
            assert_eq!(*runs, 50, "{k:?}");
            match extreme {
                Extreme::Maximum => {
                    assert_eq!(*value, 1.5);
                    assert_eq!(*samples, top);
                    // The first top starts where 2 sin(2π·5t) reaches 1.5: asin(0.75)/(2π·5).
                    let t0 = 0.75f64.asin() / (TAU * 5.0);
                    assert!((first_s[0] - t0).abs() <= 1e-3, "{first_s:?} vs {t0}");
                    assert!((first_s[1] - first_s[0] - 0.2).abs() <= 1e-3, "one period apart: {first_s:?}");
                }
                Extreme::Minimum => {
                    assert_eq!(*value, -1.5);
                    assert_eq!(*samples, bottom);
                }
            }
            assert_eq!(first_s.len(), 5);
        }
    }
    assert_eq!(seen, 2, "{f:?}");
    let m = f.iter().find(|f| matches!(f.kind, FindingKind::Clipping { .. })).unwrap().message();
    assert!(m.contains("axis z (z) looks clipped: 50 run(s)") && m.contains("1.5000 m/s²"), "{m}");
}

#[test]
fn smooth_peaks_written_with_few_decimals_are_not_clipping() {
    // A 1 Hz sine at 1 kHz with 2 decimals repeats its top value for ~30 samples, but the
    // value below it is nearly as frequent: no clipping.
    let text = csv("t,z", 5_000, 1000.0, 3, |t| format!("{:.2}", (TAU * t).sin()));
    let (all, f, _) = open_read(&text, &CsvOptions::default()).unwrap();
    let longest = all[0].chunk_by(|a, b| a == b).filter(|r| r[0] == 1.0).map(<[f64]>::len).max().unwrap();
    assert!(longest as u64 >= 10 * CLIP_MIN_RUN, "premise: the top repeats ({longest})");
    assert!(f.is_empty(), "{f:?}");
}

#[test]
fn a_new_extreme_restarts_the_clipping_count() {
    // Clipped at +1.5 for 5 s, then one spike to 1.8: the runs at 1.5 are not at the maximum.
    let text = csv("t,z", 6_000, 1000.0, 3, |t| {
        let v = if (5.5..5.501).contains(&t) { 1.8 } else { (2.0 * (TAU * 5.0 * t).sin()).min(1.5) };
        format!("{v:.6}")
    });
    let (_, f, _) = open_read(&text, &CsvOptions::default()).unwrap();
    assert!(!f.iter().any(|f| matches!(f.kind, FindingKind::Clipping { extreme: Extreme::Maximum, .. })), "{f:?}");
}

#[test]
fn wav_samples_at_integer_full_scale_are_named() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("clip.wav");
    let spec = hound::WavSpec { channels: 1, sample_rate: 1000, bits_per_sample: 16, sample_format: hound::SampleFormat::Int };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    let mut at_full = 0;
    for i in 0..4000 {
        let v = (40000.0 * (TAU * 4.0 * i as f64 / 1000.0).sin()).clamp(-32768.0, 32767.0) as i16;
        at_full += (v == i16::MAX || v == i16::MIN) as u64;
        w.write_sample(v).unwrap();
    }
    w.finalize().unwrap();
    let mut r = WavRecord::open(&p, &WavOptions { scale: 50.0, channel_axes: vec![Axis::Z], ..Default::default() }).unwrap();
    read_all(&mut r, 333).unwrap();
    let full = r.findings().iter().find_map(|f| match &f.kind {
        FindingKind::FullScale { samples, runs, value, .. } => Some((*samples, *runs, *value)),
        _ => None,
    });
    let (samples, runs, value) = full.unwrap_or_else(|| panic!("{:?}", r.findings()));
    assert_eq!(samples, at_full);
    assert_eq!(runs, 32, "16 tops and 16 bottoms in 4 s at 4 Hz");
    assert!((value.abs() - 50.0).abs() < 0.01, "{value}");
    assert_eq!(r.findings()[0].source.as_deref(), Some("channel 1"));
}

#[test]
fn a_flat_axis_is_a_finding_and_the_record_goes_on() {
    let text = csv("t,x,y,z", 2_000, 1000.0, 3, |t| format!("{:.5},0,{:.5}", (TAU * 3.0 * t).sin(), (TAU * 7.0 * t).cos()));
    let (all, f, _) = open_read(&text, &CsvOptions::default()).unwrap();
    assert_eq!(all[1].len(), 2000);
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(f[0].axis, Some(Axis::Y));
    assert_eq!(f[0].kind, FindingKind::Flat { value: 0.0 });
    assert!(f[0].message().contains("one value throughout"), "{}", f[0].message());
}

#[test]
fn a_column_of_nan_is_left_out_or_refused_when_asked_for() {
    let rows = |n: usize, y: &'static str| csv("t,x,y,z", n, 1000.0, 3, move |t| format!("{:.5},{y},{:.5}", (TAU * 3.0 * t).sin(), (TAU * 7.0 * t).cos()));
    for (n, y) in [(2_000, "NaN"), (2_000, ""), (25_000, "nan")] {
        let (all, f, r) = open_read(&rows(n, y), &CsvOptions::default()).unwrap();
        assert_eq!(r.axes(), &[Axis::X, Axis::Z], "{n} rows of '{y}'");
        assert_eq!(r.sources(), &["x".to_string(), "z".to_string()]);
        assert_eq!(all[1].len(), n);
        assert_eq!(f[0], RecordFinding { axis: Some(Axis::Y), source: Some("y".into()), kind: FindingKind::AllMissing });
    }
    // Asked for by name: an error.
    let opts = CsvOptions { mapping: parse_mapping("x=x,y=y").unwrap(), ..Default::default() };
    assert!(matches!(open_read(&rows(2_000, "NaN"), &opts).map(|_| ()), Err(Iso2631Error::AllMissing { column, .. }) if column == "y"));
    // NaN up to row 15 000 and then numbers: not all missing; the first NaN (line 2) is named.
    let text = csv("t,x,y", 20_000, 1000.0, 3, |t| format!("{:.5},{}", t.sin(), if t < 15.0 { "NaN".into() } else { t.to_string() }));
    match open_read(&text, &CsvOptions::default()).map(|_| ()) {
        Err(Iso2631Error::NonFinite { line: 2, column, .. }) => assert_eq!(column, "y"),
        e => panic!("{e:?}"),
    }
    // One NaN in a column of numbers: an error at its line.
    let text = csv("t,z", 2_000, 1000.0, 3, |t| if t == 0.5 { "NaN".into() } else { "0.1".into() });
    assert!(matches!(open_read(&text, &CsvOptions::default()).map(|_| ()), Err(Iso2631Error::NonFinite { line: 502, .. })));
    let text = csv("t,z", 2_000, 1000.0, 3, |t| if t == 0.5 { "".into() } else { "0.1".into() });
    assert!(matches!(open_read(&text, &CsvOptions::default()).map(|_| ()), Err(Iso2631Error::EmptyCell { line: 502, .. })));
}

#[test]
fn an_axis_named_twice_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let open = |text: &str, opts: CsvOptions| CsvRecord::open(&write(&d, "a.csv", text), &opts).map(|_| ());
    match open("t,x,ax,z\n0,1,2,3\n0.001,1,2,3\n", CsvOptions::default()) {
        Err(Iso2631Error::AxisNamedTwice { axis, sources, .. }) => {
            assert_eq!(axis, "x");
            assert_eq!(sources, "'x' and 'ax'");
        }
        e => panic!("{e:?}"),
    }
    let e = parse_mapping("x=a,z=c,x=b").unwrap_err();
    assert!(matches!(&e, Iso2631Error::MappingAxisTwice { axis, first, second } if axis == "x" && first == "a" && second == "b"), "{e:?}");
    let m = |v: &[(Axis, &str)]| CsvOptions { rate_hz: Some(100.0), mapping: v.iter().map(|(a, c)| (*a, c.to_string())).collect(), ..Default::default() };
    assert!(matches!(open("a,b\n1,2\n", m(&[(Axis::X, "a"), (Axis::X, "b")])), Err(Iso2631Error::AxisNamedTwice { .. })));
    assert!(matches!(open("a,b\n1,2\n", m(&[(Axis::X, "a"), (Axis::Y, "a")])), Err(Iso2631Error::ColumnMappedTwice { .. })));
    assert!(matches!(open("z,z\n1,2\n", m(&[(Axis::Z, "z")])), Err(Iso2631Error::DuplicateColumn { .. })));
    let e = open("t,z\n0,1\n", CsvOptions { mapping: parse_mapping("z=t").unwrap(), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("'t' is used for both time and z"), "{e}");
    let wav = d.path().join("two.wav");
    let spec = hound::WavSpec { channels: 2, sample_rate: 1000, bits_per_sample: 16, sample_format: hound::SampleFormat::Int };
    let mut w = hound::WavWriter::create(&wav, spec).unwrap();
    w.write_sample(1i16).unwrap();
    w.write_sample(2i16).unwrap();
    w.finalize().unwrap();
    let e = WavRecord::open(&wav, &WavOptions { channel_axes: vec![Axis::Z, Axis::Z], ..Default::default() }).err().unwrap();
    assert!(e.to_string().contains("channel 1 and channel 2"), "{e}");
}

#[test]
fn a_time_column_in_milliseconds_is_recognised() {
    let d = tempfile::tempdir().unwrap();
    let ms = csv("t,z", 3_000, 1.0, 0, |t| format!("{:.4}", (TAU * t / 100.0).sin()));
    let p = write(&d, "ms.csv", &ms);
    match CsvRecord::open(&p, &CsvOptions::default()).map(|_| ()) {
        Err(e @ Iso2631Error::TimeLooksLikeMs { .. }) => {
            let m = e.to_string();
            assert!(m.contains("looks like ms") && m.contains("--time-unit ms") && m.contains("1.000 Hz") && m.contains("1000.0 Hz"), "{m}");
        }
        e => panic!("{e:?}"),
    }
    let mut r = CsvRecord::open_with_time_unit(&p, &CsvOptions::default(), Some(TimeUnit::Milliseconds)).unwrap();
    assert!((r.rate_hz() - 1000.0).abs() < 1e-6, "{}", r.rate_hz());
    read_all(&mut r, 512).unwrap();
    assert!(r.findings().is_empty(), "{:?}", r.findings());
    // A slow record in seconds (10 Hz, as for motion sickness) is not taken for ms.
    let slow = csv("t,z", 600, 10.0, 1, |t| format!("{:.4}", (TAU * 0.2 * t).sin()));
    let r = CsvRecord::open(&write(&d, "slow.csv", &slow), &CsvOptions::default()).unwrap();
    assert!((r.rate_hz() - 10.0).abs() < 1e-9);
    // Said to be seconds: read as such (1 Hz), no refusal.
    let r = CsvRecord::open_with_time_unit(&p, &CsvOptions::default(), Some(TimeUnit::Seconds)).unwrap();
    assert_eq!(r.rate_hz(), 1.0);
    // The unit from the column name.
    let p = write(&d, "named.csv", &ms.replacen("t,z", "time_ms,z", 1));
    let mut r = CsvRecord::open(&p, &CsvOptions::default()).unwrap();
    assert!((r.rate_hz() - 1000.0).abs() < 1e-6, "{}", r.rate_hz());
    read_all(&mut r, 512).unwrap();
    assert_eq!(r.findings()[0].kind, FindingKind::TimeUnitFromName { unit: TimeUnit::Milliseconds });
    assert!(!r.findings()[0].is_warning());
    assert_eq!("ms".parse::<TimeUnit>().unwrap(), TimeUnit::Milliseconds);
    assert!("min".parse::<TimeUnit>().is_err());
}

#[test]
fn a_gap_is_named_as_a_gap_with_its_time_and_length() {
    // 20 s at 1 kHz with samples 10 001 to 10 049 missing: a gap from 10.000 s to 10.050 s.
    let mut s = String::from("t,z\n");
    let mut line_after = 0;
    let mut lines = 1;
    for k in 0..20_000u32 {
        if (10_001..10_050).contains(&k) {
            continue;
        }
        lines += 1;
        if k == 10_050 {
            line_after = lines;
        }
        writeln!(s, "{:.3},{:.5}", k as f64 / 1000.0, (k as f64 * 0.01).sin()).unwrap();
    }
    let (all, f, r) = open_read(&s, &CsvOptions::default()).unwrap();
    assert_eq!(all[0].len(), 20_000 - 49);
    // The rate is the mean interval of the steps that are not gaps: exactly 1 ms here.
    assert!((r.rate_hz() - 1000.0).abs() < 1e-6, "{}", r.rate_hz());
    assert_eq!(f.len(), 1, "{f:?}");
    match &f[0].kind {
        FindingKind::TimeGaps { count: 1, missing_s, first } => {
            assert!((missing_s - 0.049).abs() < 1e-9, "{missing_s}");
            assert_eq!(first[0].line, line_after);
            assert_eq!((first[0].from_s, first[0].to_s, first[0].missing_samples), (10.0, 10.05, 49));
        }
        k => panic!("{k:?}"),
    }
    let m = f[0].message();
    assert!(m.contains("1 gap(s)") && m.contains("10.000 s to 10.050 s") && m.contains("49 samples missing") && !m.contains("jitter"), "{m}");
}

#[test]
fn the_rate_is_the_mean_interval_and_printed_rounding_is_not_jitter() {
    // 3 kHz with t printed to the microsecond: steps of 333 and 334 µs. The first interval
    // would give 3003.0 Hz; the mean interval gives 3 kHz to the printed precision.
    let text = csv("t,z", 30_000, 3000.0, 6, |t| format!("{:.5}", (TAU * 4.0 * t).sin()));
    assert!(text.lines().nth(2).unwrap().starts_with("0.000333,"), "premise");
    let (_, f, r) = open_read(&text, &CsvOptions::default()).unwrap();
    assert!((r.rate_hz() / 3000.0 - 1.0).abs() < 1e-6, "{}", r.rate_hz());
    assert!(f.is_empty(), "{f:?}");
    // Real jitter beyond the printed precision is still refused, with its worst line.
    // From row 1500 on, every time is 0.2 ms late: one step of 1.2 ms (20 % jitter).
    let mut text = String::from("t,z\n");
    for k in 0..3_000 {
        let t = k as f64 / 1000.0 + if k >= 1500 { 2e-4 } else { 0.0 };
        writeln!(text, "{t:.6},{:.5}", (k as f64 / 1000.0).sin()).unwrap();
    }
    match open_read(&text, &CsvOptions::default()).map(|_| ()) {
        Err(Iso2631Error::TimeNotUniform { line, jitter_percent, step_s, .. }) => {
            assert_eq!(line, 1502);
            assert!((jitter_percent - 20.0).abs() < 1e-6, "{jitter_percent}");
            assert!((step_s - 1e-3).abs() < 1e-12);
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn a_rate_that_drifts_after_the_first_rows_is_revised_in_the_findings() {
    // 1 ms steps for 12 000 rows, then 1.0002 ms (0.02 %, within the jitter tolerance).
    let mut s = String::from("t,z\n");
    let mut t = 0.0;
    for k in 0..40_000 {
        writeln!(s, "{t:.7},{:.5}", (k as f64 * 0.01).sin()).unwrap();
        t += if k < 12_000 { 1e-3 } else { 1.0002e-3 };
    }
    let (_, f, r) = open_read(&s, &CsvOptions::default()).unwrap();
    assert!((r.rate_hz() - 1000.0).abs() < 1e-3);
    let whole = 39_999.0 / (12_000.0 * 1e-3 + 27_999.0 * 1.0002e-3);
    match f.iter().find(|f| matches!(f.kind, FindingKind::RateRevised { .. })).map(|f| &f.kind) {
        Some(FindingKind::RateRevised { used_hz, whole_record_hz }) => {
            assert!((used_hz - 1000.0).abs() < 1e-3);
            assert!((whole_record_hz / whole - 1.0).abs() < 1e-6, "{whole_record_hz} vs {whole}");
        }
        _ => panic!("{f:?}"),
    }
    // A given rate that disagrees with the time column is said so.
    let text = csv("t,z", 2_000, 1000.0, 3, |t| format!("{:.5}", t.sin()));
    let opts = CsvOptions { rate_hz: Some(500.0), time_column: Some("t".into()), ..Default::default() };
    let (_, f, r) = open_read(&text, &opts).unwrap();
    assert_eq!(r.rate_hz(), 500.0);
    assert!(matches!(f[0].kind, FindingKind::RateDiffersFromTimeColumn { given_hz: 500.0, time_column_hz } if (time_column_hz - 1000.0).abs() < 1e-6), "{f:?}");
}

#[test]
fn semicolon_and_tab_files_are_read_with_decimal_commas() {
    let text = "t;x;y;z\n0;0,125;-1,5;9,81\n0,001;0,25;-1,25;9,5\n0,002;1e-3;2;3\n";
    let (all, f, r) = open_read(text, &CsvOptions::default()).unwrap();
    assert_eq!(r.delimiter(), ';');
    assert!((r.rate_hz() - 1000.0).abs() < 1e-9);
    assert_eq!(all, vec![vec![0.125, 0.25, 1e-3], vec![-1.5, -1.25, 2.0], vec![9.81, 9.5, 3.0]]);
    assert_eq!(f.last().unwrap().kind, FindingKind::Delimiter { delimiter: ';', decimal_comma: true });
    // Quoted, as spreadsheets write them.
    let (all, _, _) = open_read("\"t\";\"z\"\n\"0\";\"1,5\"\n\"0,01\";\"-2,25\"\n", &CsvOptions::default()).unwrap();
    assert_eq!(all, vec![vec![1.5, -2.25]]);
    let (all, f, r) = open_read("time\tz\n0.0\t1.5\n0.01\t2,5\n", &CsvOptions::default()).unwrap();
    assert_eq!(r.delimiter(), '\t');
    assert!((r.rate_hz() - 100.0).abs() < 1e-9);
    assert_eq!(all, vec![vec![1.5, 2.5]]);
    assert_eq!(f[0].message(), "read as tab-delimited, with decimal commas");
    // Decimal commas in a comma-delimited file: refused, naming the delimiter.
    let e = open_read("t,z\n0,0,5\n0,01,0,25\n", &CsvOptions::default()).map(|_| ()).unwrap_err();
    assert!(matches!(e, Iso2631Error::FieldCount { line: 2, found: 3, expected: 2, delimiter: ',', .. }), "{e:?}");
    assert!(e.to_string().contains("fields separated by ','; a decimal comma is read only in ';'- or tab-delimited files"), "{e}");
    for (text, d) in [("t|x|z\n0|1|2\n", '|'), ("t x y z\n0 1 2 3\n", ' ')] {
        match open_read(text, &CsvOptions::default()).map(|_| ()) {
            Err(Iso2631Error::UnsupportedDelimiter { delimiter, line: 1, .. }) => assert_eq!(delimiter, d),
            e => panic!("{e:?}"),
        }
    }
}

#[test]
fn the_g_unit_applies_to_translational_axes_only() {
    let text = "t,x,rx\n0,1,2\n0.01,0.5,-4\n";
    let (all, f, _) = open_read(text, &CsvOptions { units: Some(Units::G), ..Default::default() }).unwrap();
    assert_eq!(all, vec![vec![G, 0.5 * G], vec![2.0, -4.0]]);
    assert_eq!(f[0], RecordFinding { axis: Some(Axis::Rx), source: Some("rx".into()), kind: FindingKind::RotationalNotInG });
    assert_eq!(Units::G.factor(Axis::Ry), 1.0);
    assert_eq!(Units::G.factor(Axis::Y), G);
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("g.wav");
    let spec = hound::WavSpec { channels: 2, sample_rate: 1000, bits_per_sample: 32, sample_format: hound::SampleFormat::Float };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    w.write_sample(0.5f32).unwrap();
    w.write_sample(0.25f32).unwrap();
    w.finalize().unwrap();
    let mut r = WavRecord::open(&p, &WavOptions { scale: 2.0, units: Units::G, channel_axes: vec![Axis::Z, Axis::Rx] }).unwrap();
    assert_eq!(read_all(&mut r, 10).unwrap(), vec![vec![G], vec![0.5]]);
    assert_eq!(r.findings()[0].kind, FindingKind::RotationalNotInG);
}

#[test]
fn a_mean_that_looks_like_the_other_unit_is_named() {
    // z around 1 (a DC-coupled logger's gravity in g) read as m/s².
    let text = csv("t,x,z", 3_000, 1000.0, 3, |t| format!("{:.5},{:.5}", 0.1 * (TAU * 3.0 * t).sin(), 1.0 + 0.05 * (TAU * 5.0 * t).sin()));
    let (_, f, _) = open_read(&text, &CsvOptions::default()).unwrap();
    assert_eq!(f.len(), 1, "{f:?}");
    assert!(matches!(f[0].kind, FindingKind::MeanLooksLikeG { mean } if (mean - 1.0).abs() < 1e-3), "{f:?}");
    assert!(f[0].message().contains("is this file in g? use --units g"), "{}", f[0].message());
    let (_, f, _) = open_read(&text, &CsvOptions { units: Some(Units::G), ..Default::default() }).unwrap();
    assert!(f.is_empty(), "{f:?}");
    let text = csv("t,z", 3_000, 1000.0, 3, |t| format!("{:.5}", -9.81 + 0.5 * (TAU * 5.0 * t).sin()));
    let (_, f, _) = open_read(&text, &CsvOptions { units: Some(Units::G), ..Default::default() }).unwrap();
    assert!(matches!(f[0].kind, FindingKind::MeanLooksLikeMetresPerSecondSquared { mean_g } if (mean_g + 9.81).abs() < 1e-3), "{f:?}");
    assert!(f[0].message().contains("use --units m/s2"));
}

#[test]
fn lines_are_numbered_exactly_through_comments_blanks_crlf_and_bom() {
    let text = "\u{feff}# logger v2\r\n\r\nt,z\r\n0,1\r\n# pause\r\n\r\n0.01,2\r\n0.02,x\r\n";
    match open_read(text, &CsvOptions::default()).map(|_| ()) {
        Err(Iso2631Error::NotANumber { line: 8, column, cell, .. }) => assert_eq!((column.as_str(), cell.as_str()), ("z", "x")),
        e => panic!("{e:?}"),
    }
    let e = open_read("1,2\n3,4\n", &CsvOptions::default()).map(|_| ()).unwrap_err();
    assert!(matches!(e, Iso2631Error::NoHeader { line: 1, .. }), "{e:?}");
    let e = open_read("t,z\n0,1\n", &CsvOptions::default()).map(|_| ()).unwrap_err();
    assert!(matches!(e, Iso2631Error::OneRow { .. }) && e.to_string().contains("only one data row"), "{e:?}");
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("long.csv");
    std::fs::write(&p, vec![b'7'; 3 << 20]).unwrap();
    assert!(matches!(CsvRecord::open(&p, &CsvOptions::default()).map(|_| ()), Err(Iso2631Error::LineTooLong { line: 1, .. })));
}

#[test]
fn blocks_of_any_size_give_the_numbers_the_standard_library_parses() {
    // Numbers in several printed forms; the reader's values must be those of str::parse, and
    // the same whatever the block size.
    let mut s = String::from("t,a_x,unused,z\n");
    let mut state = 12345u64;
    let mut want = (Vec::new(), Vec::new());
    for k in 0..25_000 {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        let x = match k % 5 {
            0 => format!("{:.6}", u * 20.0),
            1 => format!("{:e}", u * 1e-3),
            2 => format!("{}", u * 3.0),
            3 => format!("{:.0}", u * 1000.0),
            _ => format!(" {:+.3} ", u),
        };
        let z = format!("{}", u * u * 1e5);
        want.0.push(x.trim().parse::<f64>().unwrap());
        want.1.push(z.parse::<f64>().unwrap());
        writeln!(s, "{:.4},{x},junk,{z}", k as f64 * 1e-4).unwrap();
    }
    let d = tempfile::tempdir().unwrap();
    let p = write(&d, "forms.csv", &s);
    for block in [1, 7, 4096, 100_000] {
        let mut r = CsvRecord::open(&p, &CsvOptions::default()).unwrap();
        assert!((r.rate_hz() - 10_000.0).abs() < 1e-6, "{}", r.rate_hz());
        let all = read_all(&mut r, block).unwrap();
        assert_eq!(all[0], want.0, "block {block}");
        assert_eq!(all[1], want.1, "block {block}");
    }
}
