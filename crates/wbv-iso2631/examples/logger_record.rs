//! Writes the README's example record: what a DC-coupled three-axis MEMS logger on a tractor seat
//! writes in a European locale.
//!
//! ```text
//! cargo run -p wbv-iso2631 --example logger_record -- logger.csv
//! wbv assess logger.csv --units g
//! ```
//!
//! Five minutes at 250 Hz; `;`-separated with decimal commas; the time in whole milliseconds
//! (column `t_ms`); accelerations in g to five decimals; z carries +1 g of gravity. The motion is
//! three sines whose weighted values have closed forms (a test checks `wbv assess` against them):
//! fore-aft 0.06 g at 1.6 Hz, lateral 0.04 g at 1.1 Hz, vertical 0.05 g at 4 Hz, so the Directive's
//! 1.4·a_wx governs, as it often does on tractors. It is a worked example, not a measured record.

use std::io::{BufWriter, Write};
use std::path::Path;

/// Sampling rate of the example, Hz.
pub const RATE_HZ: f64 = 250.0;
/// Its length, s.
pub const DURATION_S: f64 = 300.0;
/// (amplitude in g, frequency in Hz) of the x, y and z sines.
pub const SINES: [(f64, f64); 3] = [(0.06, 1.6), (0.04, 1.1), (0.05, 4.0)];
/// The gravity on z, g.
pub const GRAVITY_Z_G: f64 = 1.0;

/// Writes the record to `path`.
pub fn write_logger_record(path: &Path) -> std::io::Result<()> {
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "t_ms;ax;ay;az")?;
    let n = (DURATION_S * RATE_HZ).round() as u64;
    let comma = |v: f64| format!("{v:.5}").replace('.', ",");
    for i in 0..n {
        let t = i as f64 / RATE_HZ;
        let v: Vec<f64> = SINES.iter().map(|&(a, f)| a * (std::f64::consts::TAU * f * t).sin()).collect();
        writeln!(w, "{};{};{};{}", i * 4, comma(v[0]), comma(v[1]), comma(GRAVITY_Z_G + v[2]))?;
    }
    w.flush()
}

#[allow(dead_code)]
fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| "logger.csv".into());
    if let Err(e) = write_logger_record(Path::new(&path)) {
        eprintln!("{path}: {e}");
        std::process::exit(1);
    }
    println!("wrote {path}: {DURATION_S} s at {RATE_HZ} Hz, ';'-separated, decimal commas, time in ms, values in g");
}
