//! Writes a long synthetic three-axis record for timing the readers and `wbv assess`:
//!
//! ```text
//! cargo run --release -p wbv-iso2631 --example big_record -- big.csv [MINUTES] [RATE_HZ]
//! ```
//!
//! Default: 30 minutes at 1 kHz, columns t,x,y,z (about 72 MB), t printed to the millisecond
//! and accelerations to the micro-m/s², as loggers write them; z carries −1 g, as a DC-coupled
//! logger with its z axis up records it. The signal is deterministic (a seeded xorshift noise
//! through a one-pole low-pass, plus a few sines) so every run writes the same bytes; it is a
//! load for the reader, not a model of a tractor.

use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `minutes` of `rate_hz` samples of t,x,y,z to `path`; returns the bytes written.
pub fn write_record(path: &Path, minutes: f64, rate_hz: f64) -> std::io::Result<u64> {
    let mut w = BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    w.write_all(b"t,x,y,z\n")?;
    let n = (minutes * 60.0 * rate_hz).round() as u64;
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut lp = [0.0f64; 3];
    let mut bytes = 8u64;
    let mut line = String::with_capacity(64);
    for i in 0..n {
        let t = i as f64 / rate_hz;
        let mut v = [0.0f64; 3];
        for (k, (l, v)) in lp.iter_mut().zip(v.iter_mut()).enumerate() {
            *l += 0.05 * (noise() * 40.0 - *l);
            let f = [1.3, 2.7, 4.1][k];
            *v = *l + [0.8, 0.6, 1.2][k] * (std::f64::consts::TAU * f * t).sin() - if k == 2 { 9.80665 } else { 0.0 };
        }
        line.clear();
        use std::fmt::Write as _;
        writeln!(line, "{t:.3},{:.6},{:.6},{:.6}", v[0], v[1], v[2]).expect("writing to a String");
        w.write_all(line.as_bytes())?;
        bytes += line.len() as u64;
    }
    w.flush()?;
    Ok(bytes)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: big_record OUT.csv [MINUTES (30)] [RATE_HZ (1000)]");
        std::process::exit(2);
    };
    let num = |i: usize, default: f64| {
        args.get(i)
            .map(|s| {
                s.parse::<f64>().unwrap_or_else(|_| {
                    eprintln!("'{s}' is not a number");
                    std::process::exit(2)
                })
            })
            .unwrap_or(default)
    };
    let (minutes, rate) = (num(1, 30.0), num(2, 1000.0));
    match write_record(Path::new(path), minutes, rate) {
        Ok(b) => println!("wrote {path}: {b} bytes, {minutes} min at {rate} Hz"),
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    }
}
