//! Prints the lowest sampling rate at which each digital weighting meets ISO 8041-1 tolerance,
//! and the worst deviation from the analog up to 80 Hz at 500 Hz and 1 kHz.
use wbv_iso2631::weighting::tolerance;
use wbv_iso2631::{DigitalWeighting, Weighting};
fn main() {
    for w in Weighting::ALL {
        let fmin = tolerance::scan_min_rate(w);
        print!("{w}: min rate {fmin:.2} Hz; ");
        for fs in [500.0, 1000.0, 2000.0, 5120.0] {
            let Ok(d) = DigitalWeighting::new(w, fs) else {
                print!("fs {fs}: refused; ");
                continue;
            };
            let mut worst: f64 = 0.0;
            let mut at = 0.0;
            for f in tolerance::third_octave_grid(0.01, 80.0f64.min(fs / 2.0 * 0.99)) {
                let r = d.response(f).0 / w.analog_response(f).0 - 1.0;
                if r.abs() > worst {
                    worst = r.abs();
                    at = f;
                }
            }
            print!("fs {fs}: {:.3} % at {at:.2} Hz; ", worst * 100.0);
        }
        println!();
    }
}
