//! Parsers that never panic (issue 15, point 9): arbitrary bytes, and valid files mutated a few
//! bytes or tokens at a time, fed to the model TOML reader (with `--set` overrides), the road
//! spec (inline and file form), the optimiser spec and the measured-profile reader. Every case
//! must end in `Ok` or an error with a message, on a thread of the default 2 MiB stack, within
//! a deadline: a panic, a stack overflow (which aborts the whole test binary) or a hang fails.
//!
//! Each test also counts its outcomes and asserts that the mutations reach past the syntax
//! check (some mutated inputs still parse, others are refused by validation), so that a
//! mutator that only ever produced garbage could not pass vacuously.

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;
use wbv::model::{parse_model, ModelSource};
use wbv::optimize::parse_spec;
use wbv::road::measured::MeasuredProfile;
use wbv::road::spec::{RoadDefaults, RoadSpec};

/// Longest a single case may take (a valid optimiser spec takes milliseconds; the slack is for
/// a busy two-core host in the dev profile).
const DEADLINE: Duration = Duration::from_secs(20);

/// Runs `f(input)` on its own thread and returns its outcome: `Ok(Ok(()))` when it parsed,
/// `Ok(Err(message))` when it refused, a test failure when it panicked or missed the deadline.
fn guarded(input: &str, f: fn(&str) -> Result<(), String>) -> Result<Result<(), String>, TestCaseError> {
    let (tx, rx) = mpsc::channel();
    let owned = input.to_string();
    // The default stack of a spawned thread (2 MiB): deep nesting must not overflow it.
    let worker = std::thread::Builder::new().stack_size(2 << 20).spawn(move || {
        let _ = tx.send(f(&owned));
    });
    worker.map_err(|e| TestCaseError::fail(format!("cannot start a worker thread: {e}")))?;
    match rx.recv_timeout(DEADLINE) {
        Ok(outcome) => {
            if let Err(message) = &outcome {
                prop_assert!(!message.trim().is_empty(), "an error without a message for {input:?}");
            }
            Ok(outcome)
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => Err(TestCaseError::fail(format!("panicked on {input:?}"))),
        Err(mpsc::RecvTimeoutError::Timeout) => Err(TestCaseError::fail(format!("no answer within {DEADLINE:?} (a hang?) on {input:?}"))),
    }
}

/// What a mutation may insert: structure of TOML and of the road grammar, numbers at and past
/// the edges of f64, u64 and i64, and text that is not ASCII.
const TOKENS: &[&str] = &[
    "=",
    "\"",
    "'",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    ",",
    ".",
    "+",
    ":",
    "#",
    "\n",
    "\r\n",
    "\t",
    " ",
    "\\",
    "\"\"\"",
    "0",
    "-0",
    "1",
    "-1",
    "0.0",
    "1e308",
    "-1e308",
    "1e-308",
    "1e400",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "NaN",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551616",
    "1e+3",
    "e+",
    "true",
    "é",
    "→",
    "\u{0}",
    "[[body]]",
    "[[link]]",
    "[[contact]]",
    "[parts]",
    "[model]",
    "mass",
    "k",
    "c",
    "x",
    "delay",
    "track",
    "upper",
    "lower",
    "name",
    "seat",
    "class=",
    "tracks=exponential",
    "rho=",
    "width=",
    "components=1000000",
    "components=0",
    "fade=",
    "seed=",
    "sine",
    "chirp",
    "iso8608:",
    "bump:",
    "pothole:",
    "step:",
    "csv:",
    "+sine",
    "[[scenario]]",
    "[[variable]]",
    "[[objective]]",
    "[[constraint]]",
    "[algorithm]",
    "metric = \"seat_aw\"",
    "log = true",
    "kind = \"nsga2\"",
    "method = \"time\"",
    "duration = ",
    "rate = ",
    "points_per_decade = ",
];

/// Numbers a mutation may put in place of a number of the file.
const NUMBERS: &[&str] = &["0", "-0.0", "-1", "1e-300", "1e300", "1e308", "nan", "inf", "-inf", "3", "0.5", "1e6", "100001", "4294967296", "-9223372036854775808"];

/// One edit of a valid input. Positions are indices into whatever the text is by then. The
/// edits of whole lines, numbers and strings mostly keep the syntax and so reach validation;
/// the byte edits mostly break it and so test the syntax errors.
#[derive(Debug, Clone)]
enum Edit {
    /// One byte replaced by any byte (may break UTF-8: the text is read back lossily).
    Byte(Index, u8),
    /// A token inserted.
    Insert(Index, Index),
    /// A run of up to 64 bytes deleted.
    Delete(Index, usize),
    /// A run of up to 256 bytes copied elsewhere.
    Duplicate(Index, usize, Index),
    /// The n-th number of the text replaced by an edge value.
    Number(Index, Index),
    /// A whole line deleted (a key, a table header).
    DeleteLine(Index),
    /// A whole line copied before another (a key twice, a key in another table).
    CopyLine(Index, Index),
    /// The n-th quoted string replaced by another quoted string of the text, or by a token.
    Text(Index, Index),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        1 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Edit::Byte(i, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(i, t)| Edit::Insert(i, t)),
        1 => (any::<Index>(), 1..64usize).prop_map(|(i, n)| Edit::Delete(i, n)),
        1 => (any::<Index>(), 1..256usize, any::<Index>()).prop_map(|(i, n, j)| Edit::Duplicate(i, n, j)),
        4 => (any::<Index>(), any::<Index>()).prop_map(|(i, v)| Edit::Number(i, v)),
        2 => any::<Index>().prop_map(Edit::DeleteLine),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Edit::CopyLine(i, j)),
        3 => (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Edit::Text(i, j)),
    ]
}

/// Byte ranges of the lines of `b`, each with its newline.
fn lines(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push((start, b.len()));
    }
    out
}

/// Byte ranges of the double-quoted strings of `b` on one line, quotes included.
fn strings(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open = None;
    for (i, &c) in b.iter().enumerate() {
        match (c, open) {
            (b'"', None) => open = Some(i),
            (b'"', Some(s)) => {
                out.push((s, i + 1));
                open = None;
            }
            (b'\n', Some(_)) => open = None,
            _ => {}
        }
    }
    out
}

/// Byte ranges of the numbers (runs of digits, `.`, `e`, `-`, `+` that start with a digit or sign) in `b`.
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || ((b[i] == b'-' || b[i] == b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_') {
            let j = i + 1 + b[i + 1..].iter().take_while(|c| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'-' | b'+' | b'_')).count();
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(seed: &str, edits: &[Edit]) -> String {
    let mut b = seed.as_bytes().to_vec();
    for e in edits {
        let at = |i: &Index, len: usize| i.index(len + 1);
        match e {
            Edit::Byte(i, x) if !b.is_empty() => {
                let k = i.index(b.len());
                b[k] = *x;
            }
            Edit::Byte(..) => b.push(b'x'),
            Edit::Insert(i, t) => {
                let k = at(i, b.len());
                b.splice(k..k, TOKENS[t.index(TOKENS.len())].bytes());
            }
            Edit::Delete(i, n) => {
                let k = at(i, b.len());
                b.drain(k..(k + n).min(b.len()));
            }
            Edit::Duplicate(i, n, j) => {
                let k = at(i, b.len());
                let run = b[k..(k + n).min(b.len())].to_vec();
                let to = at(j, b.len());
                b.splice(to..to, run);
            }
            Edit::Number(i, v) => {
                let found = numbers(&b);
                if !found.is_empty() {
                    let (s, t) = found[i.index(found.len())];
                    b.splice(s..t, NUMBERS[v.index(NUMBERS.len())].bytes());
                }
            }
            Edit::DeleteLine(i) => {
                let found = lines(&b);
                if !found.is_empty() {
                    let (s, t) = found[i.index(found.len())];
                    b.drain(s..t);
                }
            }
            Edit::CopyLine(i, j) => {
                let found = lines(&b);
                if !found.is_empty() {
                    let (s, t) = found[i.index(found.len())];
                    let line = b[s..t].to_vec();
                    let to = found[j.index(found.len())].0;
                    b.splice(to..to, line);
                }
            }
            Edit::Text(i, j) => {
                let found = strings(&b);
                if !found.is_empty() {
                    let (s, t) = found[i.index(found.len())];
                    // Another string of the text, or (one time in four) a token in quotes.
                    let k = j.index(found.len() * 4 / 3 + 1);
                    let with = match found.get(k) {
                        Some(&(u, v)) => b[u..v].to_vec(),
                        None => format!("\"{}\"", TOKENS[k % TOKENS.len()].replace('"', "")).into_bytes(),
                    };
                    b.splice(s..t, with);
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Valid seeds, mutations of one of them (1 to 4 edits), or arbitrary bytes (read back
/// lossily as the parsers take text) and arbitrary text.
fn inputs(seeds: Vec<String>) -> impl Strategy<Value = String> {
    let seeds = std::sync::Arc::new(seeds);
    let mutated = {
        let seeds = seeds.clone();
        (any::<Index>(), prop::collection::vec(edit(), 1..5)).prop_map(move |(s, edits)| apply(&seeds[s.index(seeds.len())], &edits))
    };
    let valid = any::<Index>().prop_map(move |s| seeds[s.index(seeds.len())].clone());
    prop_oneof![
        1 => valid,
        12 => mutated,
        2 => prop::collection::vec(any::<u8>(), 0..512).prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        1 => ".{0,256}",
    ]
}

/// Outcomes of a run: how many inputs parsed and how many were refused.
#[derive(Default)]
struct Tally {
    ok: AtomicUsize,
    refused: AtomicUsize,
}

/// Runs `cases` inputs through `f` under the guard, and returns (parsed, refused).
fn run(cases: u32, seeds: Vec<String>, f: fn(&str) -> Result<(), String>) -> (usize, usize) {
    let tally = Tally::default();
    let mut runner = TestRunner::new(Config { cases, max_shrink_iters: 2000, ..Config::default() });
    let result = runner.run(&inputs(seeds), |text| {
        match guarded(&text, f)? {
            Ok(()) => tally.ok.fetch_add(1, Ordering::Relaxed),
            Err(m) => {
                if std::env::var_os("FUZZ_DEBUG").is_some() {
                    eprintln!("ERR {}", m.chars().take(110).collect::<String>());
                }
                tally.refused.fetch_add(1, Ordering::Relaxed)
            }
        };
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    if std::env::var_os("FUZZ_DEBUG").is_some() {
        eprintln!("TALLY {} {}", tally.ok.load(Ordering::Relaxed), tally.refused.load(Ordering::Relaxed));
    }
    (tally.ok.into_inner(), tally.refused.into_inner())
}

/// The reach of a run: the valid seeds are ~6 % of the cases, so more than 4 % must parse, and
/// most mutations must be refused.
fn assert_reach(what: &str, cases: u32, (ok, refused): (usize, usize)) {
    let n = (ok + refused) as f64;
    assert!(n >= f64::from(cases), "{what}: {n} cases run, {cases} asked");
    assert!(ok as f64 > 0.04 * n, "{what}: only {ok} of {n} inputs parsed: the mutations do not keep close to valid input");
    assert!(refused as f64 > 0.5 * n, "{what}: only {refused} of {n} inputs refused");
}

fn model_seeds() -> Vec<String> {
    let mut s: Vec<String> = wbv::presets::PRESETS.iter().map(|p| p.toml.to_string()).collect();
    s.push(include_str!("data/networks/edge-undamped-pitch.toml").to_string());
    s
}

/// A model text, with `--set` overrides after a line `#--set ` (so that mutations reach them too).
fn model_case(text: &str) -> Result<(), String> {
    let (model, sets) = match text.split_once("\n#--set ") {
        Some((m, s)) => (m, s.lines().map(str::to_string).collect::<Vec<_>>()),
        None => (text, Vec::new()),
    };
    parse_model(&ModelSource { name: "fuzz.toml".into(), text: model.into() }, &sets).map(drop).map_err(|e| e.to_string())
}

#[test]
fn model_reader_ends_in_ok_or_an_error_for_mutated_and_arbitrary_text() {
    let mut seeds = model_seeds();
    seeds.push(format!("{}\n#--set seat-body.k=3000\nhead.mass=4.5\nbody-front_wheel.c=900", wbv::presets::find("saravanan-half-car").unwrap().toml));
    let cases = 3000;
    assert_reach("model", cases, run(cases, seeds, model_case));
}

const ROAD_SEEDS: &[&str] = &[
    "sine",
    "sine:amplitude=0.025,wavelength=1,right_phase=90,phase=0",
    "chirp:amplitude=0.01,from=10,to=0.5,length=300,right_phase=0",
    "iso8608:D",
    "iso8608:gd=1.024e-3,w=2,n_min=0.011,n_max=2.83,seed=1,tracks=exponential,rho=0.5,width=1.8,components=256,fade=5",
    "iso8608:D,tracks=independent,seed=7+bump:height=0.05,length=0.5,at=20",
    "pothole:depth=0.04,length=0.3,at=20,track=right+step:height=0.03,length=0.1,at=50,track=left",
    "iso8608:gd=1e+3,components=64",
];

/// An inline road spec, parsed and built into a profile (which checks every term's numbers).
fn road_case(text: &str) -> Result<(), String> {
    // A spec ending in `.toml` names a file: the file form has its own test.
    if text.trim().ends_with(".toml") {
        return Err("a file name".into());
    }
    let spec = RoadSpec::parse(text, &RoadDefaults::default()).map_err(|e| e.to_string())?;
    spec.profile().map(drop).map_err(|e| e.to_string())
}

#[test]
fn road_spec_parser_ends_in_ok_or_an_error_for_mutated_and_arbitrary_text() {
    let cases = 4000;
    assert_reach("road spec", cases, run(cases, ROAD_SEEDS.iter().map(|s| s.to_string()).collect(), road_case));
}

/// A road TOML file: written to a file of its own (the file form reads a path) and parsed.
fn road_file_case(text: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().map_err(|e| format!("no temporary folder: {e}"))?;
    let path = dir.path().join("road.toml");
    std::fs::write(&path, text).map_err(|e| format!("cannot write: {e}"))?;
    let spec = RoadSpec::from_file(&path, &RoadDefaults::default()).map_err(|e| e.to_string())?;
    spec.profile().map(drop).map_err(|e| e.to_string())
}

#[test]
fn road_file_parser_ends_in_ok_or_an_error_for_mutated_and_arbitrary_text() {
    let seeds = vec![
        "[[profile]]\nkind = \"iso8608\"\nclass = \"C\"\nseed = 3\n\n[[profile]]\nkind = \"bump\"\nheight = 0.05\nlength = 0.5\nat = 4\n".to_string(),
        "[[profile]]\nkind = \"sine\"\namplitude = 0.02\nwavelength = 2.5\nright_phase = 180\n".to_string(),
        "[[profile]]\nkind = \"chirp\"\namplitude = 0.01\nfrom = 10\nto = 0.5\nlength = 300\n[[profile]]\nkind = \"pothole\"\ndepth = 0.04\nlength = 0.3\nat = 20\ntrack = \"right\"\n".to_string(),
    ];
    let cases = 2000;
    assert_reach("road file", cases, run(cases, seeds, road_file_case));
}

const SPEC_SEED_TIME: &str = r#"
model = "saravanan-full-car"
hours = 6
head = "head"

[[scenario]]
name = "bumps"
road = "bump:height=0.05,length=0.5,at=3+iso8608:C,tracks=independent,seed=2"
speed = 3.0
duration = 4
rate = 500

[[scenario]]
name = "sine"
road = "sine:amplitude=0.02,wavelength=2"
speed = 2.0
weight = 2.0

[[variable]]
path = "seat-body.k"
min = 1000.0
max = 30000.0
log = true

[[variable]]
path = "head.mass"
min = 3.0
max = 6.0

[[objective]]
metric = "seat_aw"
weight = 1.0

[[objective]]
metric = "head_rms"
scenario = "sine"
weight = 0.5

[[constraint]]
metric = "seat_travel_rms"
max = 0.03

[algorithm]
kind = "ga"
population = 20
generations = 5
seed = 4
"#;

fn spec_case(text: &str) -> Result<(), String> {
    parse_spec("fuzz.toml", text, None).map(drop).map_err(|e| e.to_string())
}

#[test]
fn optimiser_spec_parser_ends_in_ok_or_an_error_for_mutated_and_arbitrary_text() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let mut seeds: Vec<String> =
        ["optimize-paper-seat.toml", "optimize-paper-pareto.toml"].iter().map(|f| std::fs::read_to_string(format!("{root}{f}")).expect("the example specs")).collect();
    seeds.push(SPEC_SEED_TIME.to_string());
    let cases = 2000;
    assert_reach("optimiser spec", cases, run(cases, seeds, spec_case));
}

fn profile_case(text: &str) -> Result<(), String> {
    MeasuredProfile::parse("fuzz.csv", text).map(drop).map_err(|e| e.to_string())
}

#[test]
fn measured_profile_reader_ends_in_ok_or_an_error_for_mutated_and_arbitrary_text() {
    let three: String = (0..40).map(|i| format!("{},{},{}\n", i as f64 * 0.25, 0.001 * i as f64, -0.002 * (i % 7) as f64)).collect();
    let two: String = (0..40).map(|i| format!("{:.3}, {:e}\r\n", 1.0 + i as f64 * 0.1, 0.01 * (i as f64).sin())).collect();
    let seeds = vec![format!("distance,left,right\n{three}"), format!("# measured 2024\n# two columns\n\n{two}"), format!("\"d (m)\",\"h, m\"\n{two}")];
    let cases = 4000;
    let tally = run(cases, seeds, profile_case);
    assert_reach("measured profile", cases, tally);
}

/// Every error message of the measured-profile reader names the file (a check that `guarded`
/// does not make for every parser, as not every model error carries the source's name).
#[test]
fn measured_profile_errors_always_name_the_file() {
    let mut runner = TestRunner::new(Config { cases: 1000, ..Config::default() });
    let seeds = vec!["d,l,r\n0,0,0\n1,0.01,0\n2,0,0.01\n".to_string()];
    runner
        .run(&inputs(seeds), |text| {
            if let Err(m) = guarded(&text, profile_case)? {
                prop_assert!(m.contains("profile file 'fuzz.csv'"), "{m}");
            }
            Ok(())
        })
        .unwrap();
}
