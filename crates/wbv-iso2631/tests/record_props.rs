//! The CSV and WAV readers never panic or hang (issue 15 point 9): arbitrary bytes, and valid
//! files mutated byte by byte, each end in `Ok` (with consistent blocks) or a clear error.
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;
use wbv_iso2631::record::{CsvOptions, CsvRecord, RecordSource, TimeUnit, Units, WavOptions, WavRecord};
use wbv_iso2631::Axis;

/// Longest a single case may take before it counts as a hang.
const HANG: Duration = Duration::from_secs(20);

/// Streams the whole record; checks that each block has one equal-length Vec per axis of
/// finite samples and that the stream ends. Returns whether it ended in `Ok` (false: a clear
/// error), or a description of a failure.
fn drain(r: &mut dyn RecordSource, max_calls: usize) -> Result<bool, String> {
    let n = r.axes().len();
    if n == 0 || r.sources().len() != n {
        return Err(format!("{n} axes, {} sources", r.sources().len()));
    }
    if !(r.rate_hz().is_finite() && r.rate_hz() > 0.0) {
        return Err(format!("rate {}", r.rate_hz()));
    }
    let mut bufs = vec![Vec::new(); n];
    for _ in 0..max_calls {
        match r.next_block(&mut bufs, 5) {
            Ok(0) => {
                for f in r.findings() {
                    if f.message().is_empty() {
                        return Err(format!("empty message for {f:?}"));
                    }
                }
                return Ok(true);
            }
            Ok(k) => {
                if k > 5 || bufs.iter().any(|b| b.len() != k || b.iter().any(|v| !v.is_finite())) {
                    return Err(format!("block of {k}: {bufs:?}"));
                }
            }
            Err(e) => {
                return if e.to_string().is_empty() { Err(format!("empty message for {e:?}")) } else { Ok(false) };
            }
        }
    }
    Err(format!("no end after {max_calls} blocks"))
}

/// Runs `f` on another thread, failing on a panic or on a hang.
fn guarded(f: impl FnOnce() -> Result<bool, String> + Send + 'static) -> Result<bool, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|p| {
            let what = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
            Err(format!("panic: {}", what.unwrap_or_default()))
        });
        let _ = tx.send(r);
    });
    rx.recv_timeout(HANG).unwrap_or_else(|_| Err("hang: no answer in time".into()))
}

fn csv_case(path: PathBuf, bytes: Vec<u8>, opts: CsvOptions, unit: Option<TimeUnit>) -> Result<bool, String> {
    std::fs::write(&path, &bytes).map_err(|e| e.to_string())?;
    guarded(move || match CsvRecord::open_with_time_unit(&path, &opts, unit) {
        Ok(mut r) => drain(&mut r, bytes.len() + 10),
        Err(e) if e.to_string().is_empty() => Err(format!("empty message for {e:?}")),
        Err(_) => Ok(false),
    })
}

fn wav_case(path: PathBuf, bytes: Vec<u8>, opts: WavOptions) -> Result<bool, String> {
    std::fs::write(&path, &bytes).map_err(|e| e.to_string())?;
    guarded(move || match WavRecord::open(&path, &opts) {
        Ok(mut r) => drain(&mut r, bytes.len() + 10),
        Err(e) if e.to_string().is_empty() => Err(format!("empty message for {e:?}")),
        Err(_) => Ok(false),
    })
}

/// Bytes that CSV parsing reacts to, to reach deep paths more often than uniform bytes do.
const CSV_ALPHABET: &[u8] = b"0123456789.,;\t\n\r\"-+eE# naNiIftxyzm_()|\xEF\xBB\xBF\x00";

fn csv_byte() -> impl Strategy<Value = u8> {
    prop_oneof![3 => prop::sample::select(CSV_ALPHABET), 1 => any::<u8>()]
}

/// Valid records to mutate: comma, semicolon with decimal commas, quoted, ms, rate only.
fn valid_csv() -> impl Strategy<Value = String> {
    (0usize..6, 2usize..60).prop_map(|(kind, rows)| {
        let mut s = String::new();
        s.push_str(["t,x,y,z\n", "t;x;y;z\n", "\"t\",\"ax\",\"az\"\n", "t_ms,z\n", "z\n", "time\tx\tz\n"][kind]);
        for k in 0..rows {
            let t = k as f64 / 100.0;
            let v = (k as f64 * 0.7).sin();
            let row = match kind {
                0 => format!("{t:.2},{v:.4},{:.4},{:.4}\n", -v, v * 2.0),
                1 => format!("{t:.2};{v:.4};{:.4};{:.4}\n", -v, 1.0 + v).replace('.', ","),
                2 => format!("\"{t:.2}\",\"{v:.4}\",\"{:.4}\"\n", -v),
                3 => format!("{},{v:.4}\n", k * 10),
                4 => format!("{v:.4}\n"),
                _ => format!("{t:.2}\t{v:.4}\t{:.4}\n", v * 3.0),
            };
            s.push_str(&row);
        }
        s
    })
}

/// Options a base of [`valid_csv`] reads with.
fn fitting_options(base: &str) -> CsvOptions {
    if base.starts_with("z\n") {
        CsvOptions { rate_hz: Some(100.0), ..Default::default() }
    } else {
        CsvOptions::default()
    }
}

#[derive(Clone, Debug)]
enum Mutation {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Truncate(usize),
    InsertText(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = 0usize..4096;
    prop_oneof![
        (at.clone(), csv_byte()).prop_map(|(i, b)| Mutation::Set(i, b)),
        (at.clone(), csv_byte()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        at.clone().prop_map(Mutation::Delete),
        at.clone().prop_map(Mutation::Truncate),
        (at, prop::sample::select(vec!["NaN", "inf", ",,", ";;", "\"", "\n\n", "#", "1e999", "-0", ",x", "\r", "9999999999999999999999"]))
            .prop_map(|(i, s)| Mutation::InsertText(i, s)),
    ]
}

fn mutate(mut b: Vec<u8>, ms: &[Mutation]) -> Vec<u8> {
    for m in ms {
        let n = b.len().max(1);
        match *m {
            Mutation::Set(i, v) if !b.is_empty() => b[i % n] = v,
            Mutation::Insert(i, v) => b.insert(i % (b.len() + 1), v),
            Mutation::Delete(i) if !b.is_empty() => {
                b.remove(i % n);
            }
            Mutation::Truncate(i) => b.truncate(i % (b.len() + 1)),
            Mutation::InsertText(i, s) => {
                let at = i % (b.len() + 1);
                b.splice(at..at, s.bytes());
            }
            _ => {}
        }
    }
    b
}

fn csv_options() -> impl Strategy<Value = (CsvOptions, Option<TimeUnit>)> {
    let rate = prop_oneof![Just(None), Just(Some(100.0)), Just(Some(-1.0)), Just(Some(f64::NAN))];
    let time = prop_oneof![3 => Just(None), 1 => Just(Some("t".to_string())), 1 => Just(Some("zz".to_string()))];
    let mapping = prop_oneof![
        4 => Just(Vec::new()),
        1 => Just(vec![(Axis::X, "x".to_string()), (Axis::Z, "z".to_string())]),
        1 => Just(vec![(Axis::Z, "t".to_string())]),
        1 => Just(vec![(Axis::Rx, "x".to_string())])
    ];
    let only = prop_oneof![3 => Just(Vec::new()), 1 => Just(vec![Axis::Z])];
    let units = prop_oneof![Just(None), Just(Some(Units::G))];
    let unit = prop_oneof![Just(None), Just(Some(TimeUnit::Milliseconds)), Just(Some(TimeUnit::Seconds))];
    (rate, time, mapping, only, units, unit)
        .prop_map(|(rate_hz, time_column, mapping, only_axes, units, unit)| (CsvOptions { rate_hz, time_column, mapping, only_axes, units }, unit))
}

/// A valid WAV file in memory.
fn valid_wav() -> impl Strategy<Value = Vec<u8>> {
    (0usize..5, 1u16..4, 0usize..40).prop_map(|(kind, channels, frames)| {
        let (bits, format) = [
            (8, hound::SampleFormat::Int),
            (16, hound::SampleFormat::Int),
            (24, hound::SampleFormat::Int),
            (32, hound::SampleFormat::Int),
            (32, hound::SampleFormat::Float),
        ][kind];
        let spec = hound::WavSpec { channels, sample_rate: 1000, bits_per_sample: bits, sample_format: format };
        let mut cur = Cursor::new(Vec::new());
        let mut w = hound::WavWriter::new(&mut cur, spec).expect("header");
        for i in 0..frames * channels as usize {
            let v = ((i as f64 * 0.9).sin() * 0.99).clamp(-1.0, 1.0);
            match format {
                hound::SampleFormat::Float => w.write_sample(v as f32).expect("sample"),
                hound::SampleFormat::Int => w.write_sample((v * (2f64.powi(bits as i32 - 1) - 1.0)) as i32).expect("sample"),
            }
        }
        w.finalize().expect("finalise");
        cur.into_inner()
    })
}

fn wav_options() -> impl Strategy<Value = WavOptions> {
    let scale = prop_oneof![Just(1.0), Just(49.05), Just(0.0), Just(f64::NAN), Just(-2.0)];
    let axes =
        prop_oneof![Just(Vec::new()), Just(vec![Axis::Z]), Just(vec![Axis::Z, Axis::Rx]), Just(vec![Axis::X, Axis::X]), Just(vec![Axis::X, Axis::Y, Axis::Z, Axis::Rx])];
    let units = prop_oneof![Just(Units::MetresPerSecondSquared), Just(Units::G)];
    (scale, axes, units).prop_map(|(scale, channel_axes, units)| WavOptions { scale, units, channel_axes })
}

/// Mutations aimed at a WAV header: its first 64 bytes (sizes, format tag, channels, rate,
/// bits), then anywhere.
fn wav_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (0usize..64, any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        1 => (0usize..4096, any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        1 => (0usize..4096).prop_map(Mutation::Truncate),
        1 => (0usize..4096, any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        1 => (0usize..4096).prop_map(Mutation::Delete),
    ]
}

fn case_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(name)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn csv_reader_survives_arbitrary_bytes(bytes in prop::collection::vec(csv_byte(), 0..1500), (opts, unit) in csv_options()) {
        let d = tempfile::tempdir().unwrap();
        let r = csv_case(case_path(d.path(), "a.csv"), bytes, opts, unit);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }

    #[test]
    fn wav_reader_survives_arbitrary_bytes(tail in prop::collection::vec(any::<u8>(), 0..600), riff in any::<bool>(), opts in wav_options()) {
        let mut bytes = if riff { b"RIFF\x24\x00\x00\x00WAVEfmt ".to_vec() } else { Vec::new() };
        bytes.extend(tail);
        let d = tempfile::tempdir().unwrap();
        let r = wav_case(case_path(d.path(), "a.wav"), bytes, opts);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }
}

/// Runs `cases` mutated cases; returns how many read to the end.
fn run_mutated<S: Strategy>(cases: u32, strategy: S, case: impl Fn(&Path, S::Value) -> Result<bool, String>) -> u32 {
    let d = tempfile::tempdir().unwrap();
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() });
    let oks = std::cell::Cell::new(0u32);
    runner
        .run(&strategy, |v| {
            let r = case(d.path(), v);
            prop_assert!(r.is_ok(), "{}", r.clone().unwrap_err());
            oks.set(oks.get() + r.unwrap() as u32);
            Ok(())
        })
        .unwrap();
    oks.get()
}

#[test]
fn csv_reader_survives_mutated_valid_files() {
    let cases = 2500;
    // Mostly the options that fit the base (so mutations reach the rows), sometimes any.
    let opts = prop_oneof![4 => Just(None), 1 => csv_options().prop_map(Some)];
    let oks = run_mutated(cases, (valid_csv(), prop::collection::vec(mutation(), 1..5), opts), |dir, (base, ms, opts)| {
        let (opts, unit) = opts.unwrap_or_else(|| (fitting_options(&base), None));
        csv_case(case_path(dir, "m.csv"), mutate(base.into_bytes(), &ms), opts, unit)
    });
    // Mutations must not all be caught at the header: a good share streams to the end.
    assert!(oks > cases / 20, "only {oks} of {cases} mutated files read to the end");
}

#[test]
fn wav_reader_survives_mutated_valid_files() {
    let cases = 2500;
    let oks = run_mutated(cases, (valid_wav(), prop::collection::vec(wav_mutation(), 0..6), wav_options()), |dir, (base, ms, opts)| {
        wav_case(case_path(dir, "m.wav"), mutate(base, &ms), opts)
    });
    assert!(oks > cases / 20, "only {oks} of {cases} mutated files read to the end");
}

/// The unmutated bases are valid: the mutation tests start from files that read.
#[test]
fn the_valid_bases_read() {
    let d = tempfile::tempdir().unwrap();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..50 {
        let csv = valid_csv().new_tree(&mut runner).unwrap().current();
        let p = d.path().join("v.csv");
        std::fs::write(&p, &csv).unwrap();
        let mut r = CsvRecord::open(&p, &fitting_options(&csv)).unwrap_or_else(|e| panic!("{e}\n{csv}"));
        let mut bufs = vec![Vec::new(); r.axes().len()];
        let mut n = 0;
        while let Some(k) = Some(r.next_block(&mut bufs, 7).unwrap_or_else(|e| panic!("{e}\n{csv}"))).filter(|&k| k > 0) {
            n += k;
        }
        assert_eq!(n, csv.lines().count() - 1, "{csv}");
        let wav = valid_wav().new_tree(&mut runner).unwrap().current();
        let p = d.path().join("v.wav");
        std::fs::write(&p, &wav).unwrap();
        let mut r = WavRecord::open(&p, &WavOptions::default());
        if let Ok(r) = &mut r {
            assert_eq!(drain(r, 1000), Ok(true));
        } else {
            // Only a file without frames is refused.
            assert!(matches!(r, Err(wbv_iso2631::Iso2631Error::EmptyRecord { .. })));
        }
    }
}
