//! CSV and WAV readers, good and bad inputs.
use std::io::Write;
use wbv_iso2631::record::{parse_mapping, CsvOptions, CsvRecord, RecordSource, Units, WavOptions, WavRecord};
use wbv_iso2631::{Axis, Iso2631Error};

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.path().join(name);
    std::fs::File::create(&p).unwrap().write_all(text.as_bytes()).unwrap();
    p
}

fn read_all(r: &mut dyn RecordSource) -> Result<Vec<Vec<f64>>, Iso2631Error> {
    let n = r.axes().len();
    let mut all = vec![Vec::new(); n];
    let mut buf = vec![Vec::new(); n];
    loop {
        let k = r.next_block(&mut buf, 3)?;
        if k == 0 {
            return Ok(all);
        }
        for (a, b) in all.iter_mut().zip(&buf) {
            a.extend_from_slice(b);
        }
    }
}

#[test]
fn csv_with_time_column_and_g_units() {
    let d = tempfile::tempdir().unwrap();
    let p = write(&d, "a.csv", "time,ax,ay,az\n0,0,0,1\n0.002,0.1,0,1\n0.004,0.2,0,1\n0.006,0.3,0,1\n0.008,0.4,0,1\n");
    let mut r = CsvRecord::open(&p, &CsvOptions { units: Some(Units::G), ..Default::default() }).unwrap();
    assert!((r.rate_hz() - 500.0).abs() < 1e-6);
    assert_eq!(r.axes(), &[Axis::X, Axis::Y, Axis::Z]);
    let all = read_all(&mut r).unwrap();
    assert_eq!(all[0].len(), 5);
    assert!((all[0][4] - 0.4 * 9.80665).abs() < 1e-12);
}

#[test]
fn csv_with_rate_and_mapping() {
    let d = tempfile::tempdir().unwrap();
    let p = write(&d, "b.csv", "s1,s2\n1,2\n3,4\n");
    let m = parse_mapping("z=s2,x=s1").unwrap();
    let mut r = CsvRecord::open(&p, &CsvOptions { rate_hz: Some(100.0), mapping: m, ..Default::default() }).unwrap();
    let all = read_all(&mut r).unwrap();
    assert_eq!(all, vec![vec![2.0, 4.0], vec![1.0, 3.0]]);
    assert!(parse_mapping("x:ax").is_err());
    assert!(parse_mapping("w=ax").unwrap_err().to_string().contains("x, y, z"));
}

fn open_err(text: &str, opts: CsvOptions) -> Iso2631Error {
    let d = tempfile::tempdir().unwrap();
    let p = write(&d, "bad.csv", text);
    match CsvRecord::open(&p, &opts) {
        Err(e) => e,
        Ok(mut r) => read_all(&mut r).expect_err("should fail"),
    }
}

#[test]
fn csv_bad_inputs() {
    let rate = || CsvOptions { rate_hz: Some(100.0), ..Default::default() };
    assert!(matches!(open_err("", rate()), Iso2631Error::EmptyRecord { .. }));
    assert!(matches!(open_err("z\n", rate()), Iso2631Error::EmptyRecord { .. }));
    match open_err("z\n1\nabc\n", rate()) {
        Iso2631Error::NotANumber { line, column, .. } => {
            assert_eq!(line, 3);
            assert_eq!(column, "z");
        }
        e => panic!("{e:?}"),
    }
    match open_err("z\n1\nNaN\n", rate()) {
        Iso2631Error::NonFinite { line, .. } => assert_eq!(line, 3),
        e => panic!("{e:?}"),
    }
    assert!(matches!(open_err("t,z\n0,1\n0.01,1\n0.01,2\n", CsvOptions::default()), Iso2631Error::TimeNotIncreasing { line: 4, .. }));
    match open_err("t,z\n0,1\n0.01,1\n0.02,1\n0.0305,1\n0.04,1\n", CsvOptions::default()) {
        Iso2631Error::TimeNotUniform { line, jitter_percent, .. } => {
            assert_eq!(line, 5);
            assert!((jitter_percent - 5.0).abs() < 0.01);
        }
        e => panic!("{e:?}"),
    }
    match open_err("a,b\n1,2\n", CsvOptions { rate_hz: Some(100.0), mapping: parse_mapping("z=c").unwrap(), ..Default::default() }) {
        Iso2631Error::UnknownColumn { name, known, .. } => {
            assert_eq!(name, "c");
            assert_eq!(known, "a, b");
        }
        e => panic!("{e:?}"),
    }
    assert!(matches!(open_err("z\n1\n", CsvOptions::default()), Iso2631Error::UnknownColumn { .. }));
    // No column named after an axis and no mapping: the message lists the file's columns.
    match open_err("t,a,b\n0,1,2\n0.01,1,2\n", CsvOptions::default()) {
        e @ Iso2631Error::NoAxisColumn { .. } => assert!(e.to_string().ends_with("the file has: t, a, b; give a mapping such as --columns x=NAME,y=NAME,z=NAME"), "{e}"),
        e => panic!("{e:?}"),
    }
    assert!(matches!(open_err("z,x\n1\n", rate()), Iso2631Error::FieldCount { line: 2, found: 1, expected: 2, .. }));
}

#[test]
fn wav_int_and_float() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("a.wav");
    let spec = hound::WavSpec { channels: 2, sample_rate: 1000, bits_per_sample: 16, sample_format: hound::SampleFormat::Int };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    for i in 0..10 {
        w.write_sample((i * 1000) as i16).unwrap();
        w.write_sample(-16384i16).unwrap();
    }
    w.finalize().unwrap();
    let mut r = WavRecord::open(&p, &WavOptions { scale: 20.0, channel_axes: vec![Axis::Z, Axis::X], ..Default::default() }).unwrap();
    assert_eq!(r.rate_hz(), 1000.0);
    let all = read_all(&mut r).unwrap();
    assert!((all[0][3] - 3000.0 / 32768.0 * 20.0).abs() < 1e-12);
    assert!((all[1][0] + 10.0).abs() < 1e-12);

    let pf = d.path().join("f.wav");
    let spec = hound::WavSpec { channels: 1, sample_rate: 500, bits_per_sample: 32, sample_format: hound::SampleFormat::Float };
    let mut w = hound::WavWriter::create(&pf, spec).unwrap();
    w.write_sample(0.5f32).unwrap();
    w.write_sample(f32::NAN).unwrap();
    w.finalize().unwrap();
    let mut r = WavRecord::open(&pf, &WavOptions { scale: 2.0, units: Units::G, ..Default::default() }).unwrap();
    assert!(matches!(read_all(&mut r), Err(Iso2631Error::NonFinite { line: 1, .. })));

    let bad = write(&d, "x.wav", "not a wav");
    assert!(matches!(WavRecord::open(&bad, &WavOptions::default()), Err(Iso2631Error::Format { .. })));
    assert!(matches!(WavRecord::open(&d.path().join("missing.wav"), &WavOptions::default()), Err(Iso2631Error::Io { .. })));
}
