//! The target PSD of a class and its tolerance band, for the frequency domain; and one-sided
//! PSD estimates of a record (Welch's method, the periodogram), to check a signal against them.

use super::classes::{ClassSpec, InputClass};
use super::SeatInputError;
use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;
use std::f64::consts::PI;

/// Panels of the composite Simpson rule that integrates a target PSD over its band: the
/// steepest shape (8 poles at 3 Hz) changes over about 0.1 Hz, the panel is about 1 mHz.
const SIMPSON_PANELS: usize = 16384;

/// The target acceleration PSD of a class, G(f) = G₀·|H_hp(f)|²·|H_lp(f)|², (m/s²)²/Hz
/// (= m²/s³), with G₀ chosen so that ∫ G df over the class's band equals the target r.m.s.
/// squared. The shape is the analogue Butterworth magnitude |H|² = 1/(1 + (f/fc)^(2n)).
#[derive(Debug, Clone)]
pub struct TargetPsd {
    class: InputClass,
    scale: f64,
    peak_hz: f64,
    peak: f64,
}

impl TargetPsd {
    /// The target PSD of `class`.
    pub fn new(class: InputClass) -> TargetPsd {
        let spec = class.spec();
        let (f1, f2) = spec.band_hz;
        let unit = simpson(|f| shape(spec, f), f1, f2, SIMPSON_PANELS);
        let scale = spec.target_rms * spec.target_rms / unit;
        let peak_hz = peak_frequency(spec);
        TargetPsd { class, scale, peak_hz, peak: scale * shape(spec, peak_hz) }
    }

    /// The class.
    pub fn class(&self) -> InputClass {
        self.class
    }

    /// The class's data.
    pub fn spec(&self) -> &'static ClassSpec {
        self.class.spec()
    }

    /// G₀, (m/s²)²/Hz: the PSD is G₀ times the shape (compare [`ClassSpec::hvlab_psd_scale`]).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The shape |H_hp·H_lp|² at `f_hz` (dimensionless, below 1).
    pub fn shape(&self, f_hz: f64) -> f64 {
        shape(self.spec(), f_hz)
    }

    /// Acceleration PSD at `f_hz` (Hz), (m/s²)²/Hz; 0 at and below 0 Hz.
    pub fn at(&self, f_hz: f64) -> f64 {
        if f_hz > 0.0 {
            self.scale * shape(self.spec(), f_hz)
        } else {
            0.0
        }
    }

    /// Velocity PSD of the platform at `f_hz`, (m/s)²/Hz: G/ω².
    pub fn velocity_at(&self, f_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz;
        if f_hz > 0.0 {
            self.at(f_hz) / (w * w)
        } else {
            0.0
        }
    }

    /// Displacement PSD of the platform at `f_hz`, m²/Hz: G/ω⁴.
    pub fn displacement_at(&self, f_hz: f64) -> f64 {
        let w2 = (2.0 * PI * f_hz).powi(2);
        if f_hz > 0.0 {
            self.at(f_hz) / (w2 * w2)
        } else {
            0.0
        }
    }

    /// Frequency (Hz) and value ((m/s²)²/Hz) of the PSD's peak.
    pub fn peak(&self) -> (f64, f64) {
        (self.peak_hz, self.peak)
    }

    /// Tolerance band at `f_hz`, (m/s²)²/Hz: G ∓ 10 % of the peak, the lower limit not below
    /// 0 (the rule of `hvtestspectrum.m`).
    pub fn tolerance(&self, f_hz: f64) -> (f64, f64) {
        let g = self.at(f_hz);
        let d = self.spec().tolerance_of_peak * self.peak;
        ((g - d).max(0.0), g + d)
    }

    /// (value − G(f))/G_peak: how far `value` ((m/s²)²/Hz) at `f_hz` lies from the target, as
    /// a signed fraction of the peak (the tolerance allows ±0.10).
    pub fn deviation_of_peak(&self, f_hz: f64, value: f64) -> f64 {
        (value - self.at(f_hz)) / self.peak
    }

    /// Whether `value` ((m/s²)²/Hz) at `f_hz` lies in the tolerance band.
    pub fn within_tolerance(&self, f_hz: f64, value: f64) -> bool {
        let (lo, hi) = self.tolerance(f_hz);
        value >= lo && value <= hi
    }

    /// ∫ G df from `f1_hz` to `f2_hz`, (m/s²)²: the mean square in that band.
    pub fn mean_square(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        let lo = f1_hz.max(0.0);
        if f2_hz <= lo {
            return 0.0;
        }
        self.scale * simpson(|f| shape(self.spec(), f), lo, f2_hz, SIMPSON_PANELS)
    }
}

fn shape(spec: &ClassSpec, f_hz: f64) -> f64 {
    spec.high_pass.high_pass_gain2(f_hz) * spec.low_pass.low_pass_gain2(f_hz)
}

/// Peak of a high-pass times a low-pass: unimodal (d ln/d ln f falls from 2n to −2m), so a
/// golden-section search on ln f finds it.
fn peak_frequency(spec: &ClassSpec) -> f64 {
    let g = |lnf: f64| shape(spec, lnf.exp());
    let (mut a, mut b) = ((spec.high_pass.corner_hz / 10.0).ln(), (spec.low_pass.corner_hz * 10.0).ln());
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..200 {
        if gc > gd {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            gd = g(d);
        }
        if (b - a).abs() < 1e-12 {
            break;
        }
    }
    (0.5 * (a + b)).exp()
}

fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let n = panels + panels % 2;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for k in 1..n {
        s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(a + k as f64 * h);
    }
    s * h / 3.0
}

/// Window of a PSD estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// No window (a segment as it is).
    Rectangular,
    /// Periodic Hann, w[n] = ½ − ½·cos(2πn/N).
    Hann,
}

/// A one-sided PSD estimate on the bins k·fs/N, k = 0…N/2, in (unit of the record)²/Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// One-sided PSD, (unit)²/Hz.
    pub psd: Vec<f64>,
    /// Number of segments averaged.
    pub segments: usize,
}

impl Spectrum {
    /// Bin spacing, Hz.
    pub fn df(&self) -> f64 {
        if self.freq_hz.len() > 1 {
            self.freq_hz[1] - self.freq_hz[0]
        } else {
            0.0
        }
    }

    /// Mean square in [f1, f2] Hz, (unit)²: Σ PSD·Δf over the bins inside the band (with a
    /// window, each bin's value already holds its share of the neighbouring lines).
    pub fn mean_square(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        let df = self.df();
        self.freq_hz.iter().zip(&self.psd).filter(|(f, _)| **f >= f1_hz && **f <= f2_hz).map(|(_, p)| p * df).sum()
    }

    /// R.m.s. in [f1, f2] Hz, unit of the record: √[`Spectrum::mean_square`].
    pub fn rms(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        self.mean_square(f1_hz, f2_hz).sqrt()
    }
}

/// Welch's estimate of the one-sided PSD of `x` sampled at `fs_hz`: segments of `segment`
/// samples, each `segment − overlap` after the last, windowed, P_k = c·|X_k|²/(fs·Σw²) with
/// c = 2 except at 0 Hz and the Nyquist bin, averaged over the segments. No detrending.
pub fn welch(x: &[f64], fs_hz: f64, segment: usize, overlap: usize, window: Window) -> Result<Spectrum, SeatInputError> {
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(SeatInputError::Estimate(format!("sample rate must be positive and finite, got {fs_hz} Hz")));
    }
    if segment < 2 || segment > x.len() {
        return Err(SeatInputError::Estimate(format!("segment length must be between 2 and the record's {} samples, got {segment}", x.len())));
    }
    if overlap >= segment {
        return Err(SeatInputError::Estimate(format!("overlap must be below the segment length {segment}, got {overlap}")));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(SeatInputError::Estimate(format!("sample {i} is not finite ({})", x[i])));
    }
    let w: Vec<f64> = match window {
        Window::Rectangular => vec![1.0; segment],
        Window::Hann => (0..segment).map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / segment as f64).cos()).collect(),
    };
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let fft = FftPlannerScalar::<f64>::new().plan_fft_forward(segment);
    let nb = segment / 2 + 1;
    let mut acc = vec![0.0; nb];
    let mut buf = vec![Complex::new(0.0, 0.0); segment];
    let step = segment - overlap;
    let mut count = 0;
    let mut start = 0;
    while start + segment <= x.len() {
        for ((b, &xv), &wv) in buf.iter_mut().zip(&x[start..start + segment]).zip(&w) {
            *b = Complex::new(xv * wv, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let norm = 1.0 / (fs_hz * wss * count as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (segment.is_multiple_of(2) && k == segment / 2) { 1.0 } else { 2.0 };
            one_sided * a * norm
        })
        .collect();
    Ok(Spectrum { freq_hz: (0..nb).map(|k| k as f64 * fs_hz / segment as f64).collect(), psd, segments: count })
}

/// The periodogram of the whole record (one rectangular segment): for a record holding whole
/// periods of a multisine, each bin holds exactly one line's power.
pub fn periodogram(x: &[f64], fs_hz: f64) -> Result<Spectrum, SeatInputError> {
    welch(x, fs_hz, x.len(), 0, Window::Rectangular)
}
