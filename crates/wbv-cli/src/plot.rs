//! Line charts for `wbv` reports: acceleration time histories, spectra,
//! frequency weightings, running RMS, etc.
//!
//! Charts are rendered with `plotters` either as SVG (a string, for embedding
//! in HTML, or a file) or as PNG. The font (DejaVu Sans) is embedded in the
//! binary, so no system fonts are needed at run time.
//!
//! This module is unit-agnostic: all values and labels are the caller's. If
//! the caller passes accelerations in m/s² and times in s, the axis labels
//! should say so; nothing here converts or assumes units.
//!
//! Long series (e.g. 120 000 samples of an acceleration time history) are
//! decimated for drawing to at most four points per pixel column (first,
//! minimum, maximum, last), so the envelope and every peak stay visible while
//! the SVG stays small.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

/// DejaVu Sans, embedded so that rendering never depends on system fonts.
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Colours of successive series (the "tab10" palette), cycled if needed.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Smallest accepted image size in pixels.
const MIN_WIDTH: u32 = 120;
const MIN_HEIGHT: u32 = 90;
/// Largest accepted image size in pixels (per side).
const MAX_SIDE: u32 = 16_384;

/// One line on a chart.
///
/// `x` and `y` are paired sample by sample and must have the same length.
/// Values are in whatever units the caller uses (state them in the chart's
/// axis labels). Non-finite points (and, on a logarithmic axis, non-positive
/// values) are skipped.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Legend text (the legend is only drawn when a chart has more than one series).
    pub label: &'a str,
    /// Abscissae, in the caller's units.
    pub x: &'a [f64],
    /// Ordinates, in the caller's units.
    pub y: &'a [f64],
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis (e.g. frequency in Hz); only positive values
    /// can be shown.
    Log10,
}

/// A line chart: a title, two labelled axes and one or more series.
///
/// Units are the caller's: put them in `x_label` / `y_label`
/// (e.g. `"Frequency (Hz)"`, `"Acceleration (m/s²)"`).
#[derive(Debug, Clone)]
pub struct Chart<'a> {
    /// Title drawn above the plot.
    pub title: &'a str,
    /// Description of the horizontal axis, including its unit.
    pub x_label: &'a str,
    /// Description of the vertical axis, including its unit.
    pub y_label: &'a str,
    /// Scale of the horizontal axis.
    pub x_scale: Scale,
    /// Scale of the vertical axis.
    pub y_scale: Scale,
    /// The lines to draw, coloured in order.
    pub series: Vec<Series<'a>>,
    /// Fixed horizontal range `(min, max)` in the caller's units; `None`
    /// chooses it from the data with a small margin. Lines are clipped to it.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range `(min, max)` in the caller's units; `None`
    /// chooses it from the data (within the horizontal range) with a small
    /// margin. Lines are clipped to it.
    pub y_range: Option<(f64, f64)>,
}

/// Renders the chart as an SVG document string (width×height px), for
/// embedding in HTML or writing to a file.
///
/// Values and labels are in the caller's units.
///
/// # Errors
/// If the size is outside 120×90 to 16384×16384 px, a given range is
/// invalid (not finite, min ≥ max, or min ≤ 0 on a log axis), a series'
/// `x` and `y` lengths differ, or plotters fails.
pub fn svg(chart: &Chart, width: u32, height: u32) -> Result<String> {
    check_size(width, height)?;
    ensure_font()?;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        draw_chart(&root, chart, false)?;
        root.present().map_err(|e| anyhow!("finishing the SVG document: {e}"))?;
    }
    Ok(buf)
}

/// Writes the chart as an SVG file (width×height px) at `path`.
///
/// Values and labels are in the caller's units.
///
/// # Errors
/// As [`svg`], or if the file can't be written; the message names `path`.
pub fn write_svg(chart: &Chart, path: &Path, width: u32, height: u32) -> Result<()> {
    let doc = svg(chart, width, height).with_context(|| format!("rendering SVG chart for {}", path.display()))?;
    std::fs::write(path, doc).with_context(|| format!("writing SVG chart to {}", path.display()))
}

/// Writes the chart as a PNG file (width×height px) at `path`, with the
/// embedded font. The file is PNG whatever the extension of `path`.
///
/// Values and labels are in the caller's units.
///
/// # Errors
/// As [`svg`], or if the PNG can't be encoded or written (it is rendered to
/// a temporary file beside `path` and renamed into place); the message
/// names `path`.
pub fn write_png(chart: &Chart, path: &Path, width: u32, height: u32) -> Result<()> {
    let ctx = || format!("writing PNG chart to {}", path.display());
    check_size(width, height).with_context(ctx)?;
    ensure_font().with_context(ctx)?;
    let file_name = path.file_name().ok_or_else(|| anyhow!("not a file path")).with_context(ctx)?;
    // The bitmap encoder picks the format from the extension, so render to a
    // temporary `.png` next to the target and rename it into place (which
    // also means a failed render never leaves a truncated file behind).
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let tmp = path.with_file_name(format!(".{}.{}-{}.tmp.png", file_name.to_string_lossy(), std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
    let result = (|| -> Result<()> {
        {
            let root = BitMapBackend::new(&tmp, (width, height)).into_drawing_area();
            draw_chart(&root, chart, true)?;
            root.present().map_err(|e| anyhow!("encoding or saving the PNG: {e}"))?;
        }
        std::fs::rename(&tmp, path).with_context(|| format!("renaming {} into place", tmp.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(ctx)
}

// ---------------------------------------------------------------------------
// Internals
// ---------------------------------------------------------------------------

/// Registers the embedded font with plotters, once per process.
fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        // The generic families plotters may ask for all map to DejaVu Sans.
        ["sans-serif", "serif", "monospace"].iter().all(|name| register_font(name, FontStyle::Normal, FONT_BYTES).is_ok())
    });
    if ok {
        Ok(())
    } else {
        bail!("the embedded font (DejaVuSans.ttf) could not be loaded")
    }
}

fn check_size(width: u32, height: u32) -> Result<()> {
    if width < MIN_WIDTH || height < MIN_HEIGHT || width > MAX_SIDE || height > MAX_SIDE {
        bail!(
            "image size {width}×{height} px is out of bounds \
             ({MIN_WIDTH}×{MIN_HEIGHT} to {MAX_SIDE}×{MAX_SIDE})"
        );
    }
    Ok(())
}

fn to_anyhow<E: std::error::Error + Send + Sync + 'static>(what: &'static str) -> impl FnOnce(DrawingAreaErrorKind<E>) -> anyhow::Error {
    move |e| anyhow!("{what}: {e}")
}

/// Value on the axis' own (transformed) scale, or `None` if it can't be shown.
fn transform(v: f64, scale: Scale) -> Option<f64> {
    let t = match scale {
        Scale::Linear => v,
        Scale::Log10 if v > 0.0 => v.log10(),
        Scale::Log10 => return None,
    };
    t.is_finite().then_some(t)
}

/// Checks a caller-given range.
fn checked_range(r: (f64, f64), scale: Scale, axis: &str) -> Result<(f64, f64)> {
    let (lo, hi) = r;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        bail!("invalid {axis} range ({lo}, {hi}): need finite min < max");
    }
    if scale == Scale::Log10 && lo <= 0.0 {
        bail!("invalid {axis} range ({lo}, {hi}) for a logarithmic axis: min must be > 0");
    }
    Ok((lo, hi))
}

/// Range covering `lo..=hi` (already on the transformed scale, or `None` if
/// there is no data) with a `margin` fraction on each side, returned on the
/// data scale. A zero-width range is widened so it stays drawable.
fn padded_range(data: Option<(f64, f64)>, scale: Scale, margin: f64) -> (f64, f64) {
    match scale {
        Scale::Linear => {
            let Some((lo, hi)) = data else {
                return (0.0, 1.0);
            };
            let span = hi - lo;
            if span <= f64::EPSILON * lo.abs().max(hi.abs()) || span == 0.0 {
                let c = 0.5 * (lo + hi);
                let half = if c == 0.0 { 1.0 } else { 0.1 * c.abs() };
                (c - half, c + half)
            } else {
                (lo - margin * span, hi + margin * span)
            }
        }
        Scale::Log10 => {
            let Some((lo, hi)) = data else {
                return (1.0, 10.0);
            };
            let span = hi - lo;
            let (a, b) = if span <= 1e-12 { (lo - 0.5, hi + 0.5) } else { (lo - margin * span, hi + margin * span) };
            (10f64.powf(a), 10f64.powf(b))
        }
    }
}

/// Extends `acc` with `v`.
fn include(acc: &mut Option<(f64, f64)>, v: f64) {
    *acc = Some(match *acc {
        None => (v, v),
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
    });
}

/// Chooses the axis ranges: the caller's, or the data's extent with margins.
fn ranges(chart: &Chart) -> Result<((f64, f64), (f64, f64))> {
    for s in &chart.series {
        if s.x.len() != s.y.len() {
            bail!("series '{}' has {} x values but {} y values", s.label, s.x.len(), s.y.len());
        }
    }
    let visible = |x: f64, y: f64| transform(x, chart.x_scale).zip(transform(y, chart.y_scale));

    let x_range = match chart.x_range {
        Some(r) => checked_range(r, chart.x_scale, "x")?,
        None => {
            let mut acc = None;
            for s in &chart.series {
                for (&x, &y) in s.x.iter().zip(s.y) {
                    if let Some((tx, _)) = visible(x, y) {
                        include(&mut acc, tx);
                    }
                }
            }
            padded_range(acc, chart.x_scale, 0.02)
        }
    };
    let y_range = match chart.y_range {
        Some(r) => checked_range(r, chart.y_scale, "y")?,
        None => {
            // Only points inside the horizontal range count.
            let mut acc = None;
            for s in &chart.series {
                for (&x, &y) in s.x.iter().zip(s.y) {
                    if let Some((_, ty)) = visible(x, y) {
                        if x >= x_range.0 && x <= x_range.1 {
                            include(&mut acc, ty);
                        }
                    }
                }
            }
            padded_range(acc, chart.y_scale, 0.05)
        }
    };
    Ok((x_range, y_range))
}

/// Short tick label for `v`; values within `zero_eps` of zero print as "0".
fn tick_label(v: f64, zero_eps: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v.abs() <= zero_eps {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
                format!("{m}e{e}")
            }
            None => s,
        }
    } else {
        // Round to 6 significant digits, then print the shortest decimal
        // that round-trips (turns 0.30000000000000004 into "0.3").
        let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
        format!("{rounded}")
    }
}

/// Maps values on one axis to (fractional) backend pixels, calibrated on
/// the pixels plotters itself uses for the ends of the axis.
#[derive(Debug, Clone, Copy)]
struct AxisMap {
    scale: Scale,
    t_lo: f64,
    t_hi: f64,
    p_lo: f64,
    p_hi: f64,
}

impl AxisMap {
    fn new(range: (f64, f64), scale: Scale, p_lo: i32, p_hi: i32) -> Self {
        // Ranges were validated, so both ends transform.
        let t_lo = transform(range.0, scale).unwrap_or(0.0);
        let t_hi = transform(range.1, scale).unwrap_or(1.0);
        Self { scale, t_lo, t_hi, p_lo: f64::from(p_lo), p_hi: f64::from(p_hi) }
    }

    fn map(&self, v: f64) -> Option<f64> {
        let t = transform(v, self.scale)?;
        let p = self.p_lo + (t - self.t_lo) * (self.p_hi - self.p_lo) / (self.t_hi - self.t_lo);
        p.is_finite().then_some(p)
    }

    fn bounds(&self) -> (f64, f64) {
        (self.p_lo.min(self.p_hi), self.p_lo.max(self.p_hi))
    }
}

/// Reduces a polyline in pixel coordinates to at most four points per run
/// of consecutive points in the same pixel column (`floor(x)`): the first,
/// the lowest, the highest and the last, in their original order. The
/// drawn envelope, and so every peak, is unchanged at pixel resolution.
fn decimate(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < pts.len() {
        let col = pts[i].0.floor();
        let (mut imin, mut imax) = (i, i);
        let mut j = i + 1;
        while j < pts.len() && pts[j].0.floor() == col {
            if pts[j].1 < pts[imin].1 {
                imin = j;
            }
            if pts[j].1 > pts[imax].1 {
                imax = j;
            }
            j += 1;
        }
        let mut keep = [i, imin, imax, j - 1];
        keep.sort_unstable();
        let mut last = None;
        for k in keep {
            if last != Some(k) {
                out.push(pts[k]);
                last = Some(k);
            }
        }
        i = j;
    }
    out
}

/// Clips segment `a`–`b` to the rectangle (Liang–Barsky). Returns the
/// clipped ends and whether each end is the original point.
#[allow(clippy::type_complexity)]
fn clip_segment(a: (f64, f64), b: (f64, f64), (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Option<((f64, f64), (f64, f64), bool, bool)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    let ca = if t0 > 0.0 { at(t0) } else { a };
    let cb = if t1 < 1.0 { at(t1) } else { b };
    Some((ca, cb, t0 <= 0.0, t1 >= 1.0))
}

fn to_px(p: (f64, f64)) -> (i32, i32) {
    // `as` saturates; points are inside the image after clipping anyway.
    (p.0.round() as i32, p.1.round() as i32)
}

/// Splits a pixel polyline into the pieces inside the rectangle, with
/// integer coordinates and no consecutive duplicates.
fn clip_polyline(pts: &[(f64, f64)], xb: (f64, f64), yb: (f64, f64)) -> Vec<Vec<(i32, i32)>> {
    let mut pieces = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    let push = |cur: &mut Vec<(i32, i32)>, p: (i32, i32)| {
        if cur.last() != Some(&p) {
            cur.push(p);
        }
    };
    let flush = |cur: &mut Vec<(i32, i32)>, pieces: &mut Vec<Vec<(i32, i32)>>| {
        if !cur.is_empty() {
            pieces.push(std::mem::take(cur));
        }
    };
    if pts.len() == 1 {
        let (x, y) = pts[0];
        if x >= xb.0 && x <= xb.1 && y >= yb.0 && y <= yb.1 {
            pieces.push(vec![to_px(pts[0])]);
        }
        return pieces;
    }
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], xb, yb) {
            None => flush(&mut cur, &mut pieces),
            Some((ca, cb, a_orig, b_orig)) => {
                if !a_orig || cur.is_empty() {
                    flush(&mut cur, &mut pieces);
                    cur.push(to_px(ca));
                }
                push(&mut cur, to_px(cb));
                if !b_orig {
                    flush(&mut cur, &mut pieces);
                }
            }
        }
    }
    flush(&mut cur, &mut pieces);
    pieces
}

/// Draws the whole chart on `root`.
///
/// `segmentwise` draws wide lines segment by segment (for the bitmap
/// backend, see `draw_with`).
fn draw_chart<DB>(root: &DrawingArea<DB, Shift>, chart: &Chart, segmentwise: bool) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let (xr, yr) = ranges(chart)?;
    let xs = xr.0..xr.1;
    let ys = yr.0..yr.1;
    match (chart.x_scale, chart.y_scale) {
        (Scale::Linear, Scale::Linear) => draw_with(root, chart, segmentwise, xs, ys, xr, yr),
        (Scale::Linear, Scale::Log10) => draw_with(root, chart, segmentwise, xs, ys.log_scale(), xr, yr),
        (Scale::Log10, Scale::Linear) => draw_with(root, chart, segmentwise, xs.log_scale(), ys, xr, yr),
        (Scale::Log10, Scale::Log10) => draw_with(root, chart, segmentwise, xs.log_scale(), ys.log_scale(), xr, yr),
    }
}

fn draw_with<DB, XS, YS>(root: &DrawingArea<DB, Shift>, chart: &Chart, segmentwise: bool, x_spec: XS, y_spec: YS, xr: (f64, f64), yr: (f64, f64)) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
    YS::CoordDescType: ValueFormatter<f64>,
{
    let (w, h) = root.dim_in_pixel();
    // Sizes scale with the image; 1.0 at 800×500.
    let k = (f64::from(w) / 800.0).min(f64::from(h) / 500.0).clamp(0.6, 4.0);
    let px = |v: f64| (v * k).round().max(1.0);
    let font = |size: f64| ("sans-serif", px(size)).into_font();

    root.fill(&WHITE).map_err(to_anyhow("filling the background"))?;

    let mut ctx = ChartBuilder::on(root)
        .caption(chart.title, font(22.0))
        .margin(px(12.0) as u32)
        .x_label_area_size(px(52.0) as u32)
        .y_label_area_size(px(84.0) as u32)
        .build_cartesian_2d(x_spec, y_spec)
        .map_err(to_anyhow("laying out the chart"))?;

    let x_eps = match chart.x_scale {
        Scale::Linear => (xr.1 - xr.0).abs() * 1e-9,
        Scale::Log10 => 0.0,
    };
    let y_eps = match chart.y_scale {
        Scale::Linear => (yr.1 - yr.0).abs() * 1e-9,
        Scale::Log10 => 0.0,
    };
    let x_fmt = move |v: &f64| tick_label(*v, x_eps);
    let y_fmt = move |v: &f64| tick_label(*v, y_eps);

    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(16.0))
        .axis_desc_style(font(17.0))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .axis_style(BLACK.mix(0.8))
        .draw()
        .map_err(to_anyhow("drawing the axes and grid"))?;

    // Calibrate our fractional-pixel mapping on plotters' own mapping of the
    // axis ends, so lines and grid agree exactly.
    let p_lo = ctx.backend_coord(&(xr.0, yr.0));
    let p_hi = ctx.backend_coord(&(xr.1, yr.1));
    let xm = AxisMap::new(xr, chart.x_scale, p_lo.0, p_hi.0);
    let ym = AxisMap::new(yr, chart.y_scale, p_lo.1, p_hi.1);
    let (xb, yb) = (xm.bounds(), ym.bounds());

    let legend = chart.series.len() > 1;
    for (i, s) in chart.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s.x.iter().zip(s.y).filter_map(|(&x, &y)| xm.map(x).zip(ym.map(y))).collect();
        let pts = decimate(&pts);
        // Dense data (a time history) reads better with a thinner line.
        let dense = pts.len() as f64 > 1.5 * (xb.1 - xb.0);
        let stroke = px(if dense { 1.0 } else { 1.5 }) as u32;
        let style = color.stroke_width(stroke);
        for piece in clip_polyline(&pts, xb, yb) {
            if piece.len() == 1 {
                root.draw(&Circle::new(piece[0], px(2.5) as i32, color.filled())).map_err(to_anyhow("drawing a series"))?;
            } else if segmentwise && stroke > 1 {
                // plotters' bitmap rasteriser joins wide polylines with
                // unbounded miters, which throws spikes off dense, zig-zag
                // data; separate segments have no joins.
                for seg in piece.windows(2) {
                    root.draw(&PathElement::new(seg.to_vec(), style)).map_err(to_anyhow("drawing a series"))?;
                }
            } else {
                root.draw(&PathElement::new(piece, style)).map_err(to_anyhow("drawing a series"))?;
            }
        }

        if legend {
            // An empty series carries the legend entry; the line itself is
            // drawn above in pixel space (decimated and clipped).
            let seg = px(20.0) as i32;
            ctx.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(to_anyhow("drawing the legend"))?
                .label(s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + seg, y)], style));
        }
    }

    if legend {
        ctx.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .legend_area_size(px(28.0) as u32)
            .label_font(font(15.0))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()
            .map_err(to_anyhow("drawing the legend"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart<'a>(title: &'a str, series: Vec<Series<'a>>) -> Chart<'a> {
        Chart { title, x_label: "Time (s)", y_label: "Acceleration (m/s²)", x_scale: Scale::Linear, y_scale: Scale::Linear, series, x_range: None, y_range: None }
    }

    /// Deterministic pseudo-noise in [-1, 1).
    fn noise(n: usize) -> Vec<f64> {
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// Polylines drawn in `color` (e.g. "#1F77B4"), as lists of points.
    fn polylines(doc: &str, color: &str) -> Vec<Vec<(i32, i32)>> {
        let mut out = Vec::new();
        for tag in doc.split("<polyline").skip(1) {
            let tag = &tag[..tag.find("/>").unwrap()];
            if !tag.contains(&format!("stroke=\"{color}\"")) {
                continue;
            }
            let start = tag.find("points=\"").unwrap() + 8;
            let end = start + tag[start..].find('"').unwrap();
            let pts = tag[start..end]
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            out.push(pts);
        }
        out
    }

    /// Crude well-formedness check: every non-self-closing tag is closed in order.
    fn assert_balanced(doc: &str) {
        let mut stack: Vec<String> = Vec::new();
        let mut rest = doc;
        while let Some(i) = rest.find('<') {
            rest = &rest[i + 1..];
            let end = rest.find('>').expect("unterminated tag");
            let tag = &rest[..end];
            rest = &rest[end + 1..];
            if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
            } else {
                let name = tag.split_whitespace().next().unwrap().to_string();
                stack.push(name);
            }
        }
        assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    }

    #[test]
    fn svg_is_well_formed_and_has_title() {
        let x: Vec<f64> = (0..500).map(|i| i as f64 * 0.01).collect();
        let y1: Vec<f64> = x.iter().map(|t| (t * 7.0).sin()).collect();
        let y2: Vec<f64> = x.iter().map(|t| 0.5 * (t * 3.0).cos()).collect();
        let c = chart("Seat acceleration z", vec![Series { label: "unweighted", x: &x, y: &y1 }, Series { label: "Wk weighted", x: &x, y: &y2 }]);
        let doc = svg(&c, 800, 500).unwrap();
        assert!(doc.trim_start().starts_with("<svg"), "{}", &doc[..80]);
        assert!(doc.trim_end().ends_with("</svg>"));
        assert!(doc.contains("Seat acceleration z"));
        assert!(doc.contains("Wk weighted"), "legend missing");
        assert!(doc.contains("Acceleration (m/s²)"));
        assert_balanced(&doc);
        assert!(!polylines(&doc, "#1F77B4").is_empty());
        assert!(!polylines(&doc, "#FF7F0E").is_empty());
    }

    #[test]
    fn decimate_keeps_extremes_of_spiky_series() {
        // 120 000 points over 600 columns with a few isolated spikes.
        let n = 120_000;
        let mut pts: Vec<(f64, f64)> = noise(n).into_iter().enumerate().map(|(i, v)| (i as f64 * 600.0 / n as f64, 100.0 + v)).collect();
        pts[12_345].1 = 1000.0;
        pts[77_777].1 = -900.0;
        pts[77_778].1 = 950.0;
        let d = decimate(&pts);
        assert!(d.len() <= 4 * 600, "{} points kept", d.len());
        assert!(d.contains(&pts[12_345]));
        assert!(d.contains(&pts[77_777]));
        assert!(d.contains(&pts[77_778]));
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!((min, max), (-900.0, 1000.0));
        // Order is preserved.
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
    }

    #[test]
    fn long_series_svg_is_small_and_keeps_peaks() {
        let n = 120_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 / 1000.0).collect();
        let mut y: Vec<f64> = noise(n).into_iter().map(|v| 0.3 * v).collect();
        y[40_000] = 5.0;
        y[90_001] = -4.0;
        let mut c = chart("120k samples", vec![Series { label: "a", x: &x, y: &y }]);
        let doc = svg(&c, 1000, 500).unwrap();
        assert!(doc.len() < 300_000, "SVG is {} bytes", doc.len());
        let drawn = polylines(&doc, "#1F77B4");
        let ys = drawn.iter().flatten().map(|p| p.1);
        let (top, bottom) = (ys.clone().min().unwrap(), ys.max().unwrap());

        // The same extremes drawn as a 3-point line must reach the same pixels.
        let (rx, ry) = ranges(&c).unwrap();
        let (ex, ey) = ([0.0, 40.0, 90.001], [0.0, 5.0, -4.0]);
        c.series = vec![Series { label: "a", x: &ex, y: &ey }];
        c.x_range = Some(rx);
        c.y_range = Some(ry);
        let reference = svg(&c, 1000, 500).unwrap();
        let rys = polylines(&reference, "#1F77B4").into_iter().flatten().map(|p| p.1);
        assert_eq!((top, bottom), (rys.clone().min().unwrap(), rys.max().unwrap()));
    }

    #[test]
    fn constant_and_degenerate_series_do_not_panic() {
        let x: Vec<f64> = (0..100).map(f64::from).collect();
        let zeros = vec![0.0; 100];
        let fives = vec![5.0; 100];
        let one_x = [3.0];
        let one_y = [2.0];
        let nan_y: Vec<f64> = (0..100)
            .map(|i| {
                if i % 3 == 0 {
                    f64::NAN
                } else if i % 3 == 1 {
                    f64::INFINITY
                } else {
                    1.0
                }
            })
            .collect();
        let all_nan = vec![f64::NAN; 100];
        for (sx, sy) in
            [(&x[..], &zeros[..]), (&x[..], &fives[..]), (&fives[..], &x[..]), (&one_x[..], &one_y[..]), (&x[..], &nan_y[..]), (&x[..], &all_nan[..]), (&[][..], &[][..])]
        {
            let c = chart("constant", vec![Series { label: "c", x: sx, y: sy }]);
            let doc = svg(&c, 640, 400).unwrap();
            assert_balanced(&doc);
            let mut c = c;
            c.x_scale = Scale::Log10;
            c.y_scale = Scale::Log10;
            svg(&c, 640, 400).unwrap();
        }
        let c = chart("no series", vec![]);
        svg(&c, 640, 400).unwrap();
    }

    #[test]
    fn log_axes_and_fixed_ranges() {
        let f: Vec<f64> = (0..2000).map(|i| i as f64 * 0.05).collect(); // includes 0 Hz
        let g: Vec<f64> = f.iter().map(|f| 1.0 / (1.0 + (f / 8.0).powi(2))).collect();
        let mut c = chart("Weighting", vec![Series { label: "Wk", x: &f, y: &g }]);
        c.x_label = "Frequency (Hz)";
        c.y_label = "Gain (-)";
        c.x_scale = Scale::Log10;
        c.y_scale = Scale::Log10;
        let doc = svg(&c, 800, 500).unwrap();
        assert_balanced(&doc);
        assert!(!polylines(&doc, "#1F77B4").is_empty());

        // Clipped to a fixed window: every drawn point is inside the plot.
        c.x_range = Some((0.5, 20.0));
        c.y_range = Some((0.1, 0.9));
        let doc = svg(&c, 800, 500).unwrap();
        let lines = polylines(&doc, "#1F77B4");
        assert!(!lines.is_empty());
        let all: Vec<_> = lines.into_iter().flatten().collect();
        let (x0, x1) = (all.iter().map(|p| p.0).min().unwrap(), all.iter().map(|p| p.0).max().unwrap());
        assert!(x0 > 50 && x1 < 800, "{x0}..{x1}");

        c.x_range = Some((0.0, 20.0));
        assert!(svg(&c, 800, 500).is_err(), "log axis from 0 must be rejected");
        c.x_range = Some((5.0, 1.0));
        assert!(svg(&c, 800, 500).is_err());
        c.x_range = None;
        let short = [1.0];
        c.series = vec![Series { label: "bad", x: &f, y: &short }];
        assert!(svg(&c, 800, 500).is_err());
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.1 + 0.2, 0.0), "0.3");
        assert_eq!(tick_label(5.5e-17, 1e-9), "0");
        assert_eq!(tick_label(1000.0, 0.0), "1000");
        assert_eq!(tick_label(2.5e7, 0.0), "2.5e7");
        assert_eq!(tick_label(-1e-5, 0.0), "-1e-5");
    }

    #[test]
    fn writes_png_and_svg_files() {
        let dir = std::env::temp_dir().join(format!("wbv-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let x: Vec<f64> = (0..5000).map(|i| i as f64 * 0.002).collect();
        let y: Vec<f64> = x.iter().map(|t| (t * 40.0).sin() * (-t).exp()).collect();
        let c = chart("PNG test", vec![Series { label: "a", x: &x, y: &y }]);

        let png = dir.join("chart.png");
        write_png(&c, &png, 800, 500).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));

        // Extension does not matter.
        let other = dir.join("chart.img");
        write_png(&c, &other, 400, 300).unwrap();
        assert!(std::fs::read(&other).unwrap().starts_with(b"\x89PNG\r\n\x1a\n"));

        let svg_path = dir.join("chart.svg");
        write_svg(&c, &svg_path, 800, 500).unwrap();
        assert!(std::fs::read_to_string(&svg_path).unwrap().starts_with("<svg"));

        // Errors name the path.
        let bad = dir.join("missing-dir").join("x.png");
        let err = format!("{:#}", write_png(&c, &bad, 800, 500).unwrap_err());
        assert!(err.contains("missing-dir"), "{err}");
        let err = format!("{:#}", write_svg(&c, &bad, 800, 500).unwrap_err());
        assert!(err.contains("missing-dir"), "{err}");
        assert!(write_png(&c, &png, 10, 10).is_err());

        // No temporary files left behind.
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).filter(|n| n.contains(".tmp")).collect();
        assert!(left.is_empty(), "{left:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
