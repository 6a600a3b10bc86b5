//! Derives the figures behind `Weighting::min_sample_rate_hz` and docs/weighting.md: for each
//! weighting, the lowest rate from which every rate up to 20·f2 (in 1 % steps) meets the
//! ISO 8041-1 magnitude tolerance over the whole band below Nyquist and the phase tolerance over
//! the inner band; then, at a few rates, the worst magnitude and phase deviation from the analog
//! over the tolerance band and the a_w error for white noise up to Nyquist (from the responses:
//! √(∫|H_d|² df / ∫|H_a|² df) − 1).
//!
//! `cargo run -p wbv-iso2631 --example scan_rates` (a minute or two: it designs ~2000 filters).
use wbv_iso2631::weighting::tolerance;
use wbv_iso2631::{DigitalWeighting, Weighting};

fn white_noise_aw_error(d: &DigitalWeighting, w: Weighting) -> f64 {
    let fs = d.sample_rate_hz();
    let n = 20_000;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..n {
        let f = (i as f64 + 0.5) / n as f64 * fs / 2.0;
        num += d.response(f).0.powi(2);
        den += w.analog_response(f).0.powi(2);
    }
    (num / den).sqrt() - 1.0
}

fn main() {
    for w in Weighting::ALL {
        let fmin = tolerance::scan_min_rate(w);
        let at = tolerance::check(w, fmin);
        println!(
            "{w}: scanned lowest rate {fmin:.4} Hz (there: magnitude {:.2} % at {:.4} Hz, phase {:.2}° at {:.4} Hz); \
             supported from {} Hz; whole band below Nyquist from {:.1} Hz",
            at.worst_deviation * 100.0,
            at.worst_at_hz,
            at.worst_phase_rad.to_degrees(),
            at.worst_phase_at_hz,
            w.min_sample_rate_hz(),
            w.full_band_rate_hz()
        );
        let f2 = w.band_limits_hz().1;
        for r in [2.0, 5.0, 10.0, 48.0] {
            let fs = (r * f2).max(w.min_sample_rate_hz());
            let d = DigitalWeighting::new(w, fs).expect("supported rate");
            let rep = tolerance::check(w, fs);
            println!(
                "    fs {fs:>9.3} Hz: magnitude {:.3} % at {:.4} Hz, inner-band phase {:.3}° at {:.4} Hz, white-noise a_w {:+.3} %",
                rep.worst_deviation * 100.0,
                rep.worst_at_hz,
                rep.worst_phase_rad.to_degrees(),
                rep.worst_phase_at_hz,
                white_noise_aw_error(&d, w) * 100.0
            );
        }
    }
}
