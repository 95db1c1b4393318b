//! PNG line plots of run results (parameter sweeps, convergence studies, time series).
//!
//! A [`Figure`] is a grid of [`Panel`]s; each panel has axes with tick labels and axis
//! labels, optional logarithmic axes, one line (with small point markers) per
//! [`Series`] in its own colour, a legend, and optional labelled highlight markers
//! (e.g. the default parameter value). [`write_png`] renders it in pure Rust (plotters
//! with its bitmap backend, an embedded DejaVu Sans font and the `png` encoder: no
//! system libraries) and writes the file atomically.
//!
//! Bad data never fails a plot: points with a NaN or infinite coordinate, points with a
//! coordinate ≤ 0 on a logarithmic axis and points with a coordinate of magnitude above
//! 1e300 on a linear axis are skipped (a line is broken where a point is skipped); a
//! panel with nothing left to draw shows "no data". Ranges are autoscaled with a small
//! margin, and a constant series gets a non-zero range around its value.
//!
//! Layout: tick positions and labels are computed here (1-2-5 steps on linear axes,
//! decades or 1-2-5 mantissas on log axes, fewer ticks when their labels would
//! collide); the legend goes in the plot corner that hides the fewest data points;
//! series with more than 300 points are drawn without point markers; text too wide
//! for its panel is shortened with "…".

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{OutputError, write_atomic};

/// The embedded font (DejaVu Sans, Bitstream Vera licence: see `assets/fonts/`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Smallest accepted panel, in pixels (below it axes and labels no longer fit).
pub const MIN_PANEL_PX: (u32, u32) = (160, 120);

/// Largest accepted figure, in pixels (width × height), to bound memory use.
pub const MAX_FIGURE_PIXELS: u64 = 64_000_000;

/// Height of the figure title band, in pixels, when the figure has a title.
const TITLE_BAND_PX: u32 = 36;

/// On a linear axis, coordinates of larger magnitude are skipped (their spans overflow).
const MAX_LINEAR_ABS: f64 = 1e300;

/// A series with more plottable points than this is drawn as a line without markers.
const MAX_POINT_MARKERS: usize = 300;

/// Series colours (the Tableau 10 palette), cycled; later cycles change marker shape.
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

/// One line of a panel: `(x, y)` points joined in the given order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: String,
    /// The points, in data units. Unplottable points are skipped (see the module doc).
    pub points: Vec<(f64, f64)>,
}

/// One plot of a [`Figure`]: axes, series and highlighted points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Label of the horizontal axis, with units (may be empty).
    pub x_label: String,
    /// Label of the vertical axis, with units (may be empty).
    pub y_label: String,
    /// Logarithmic (base 10) horizontal axis; points with x ≤ 0 are skipped.
    pub log_x: bool,
    /// Logarithmic (base 10) vertical axis; points with y ≤ 0 are skipped.
    pub log_y: bool,
    /// The lines, each in its own colour.
    pub series: Vec<Series>,
    /// Highlighted points `(x, y, label)`, drawn as rings with their label beside them
    /// (e.g. the default parameter value). They count in the autoscaled ranges.
    pub markers: Vec<(f64, f64, String)>,
}

/// A titled grid of panels, filled row by row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figure {
    /// Title across the top of the figure (may be empty: then no title band).
    pub title: String,
    /// The panels; a figure with none is drawn as one "no panels" cell.
    pub panels: Vec<Panel>,
    /// Panels per row; 0 counts as 1, and more than there are panels counts as their number.
    pub columns: usize,
    /// Size of one panel `(width, height)` in pixels, at least [`MIN_PANEL_PX`]. The image
    /// is `columns × width` wide and `rows × height` high, plus a title band when titled.
    pub panel_size_px: (u32, u32),
}

/// A figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The requested panel or figure size is out of bounds.
    #[error(
        "cannot plot {path}: a figure of {width}×{height} px with panels of {panel_width}×{panel_height} px is out of bounds (each panel at least {}×{} px, the figure at most {} pixels in all)",
        MIN_PANEL_PX.0,
        MIN_PANEL_PX.1,
        MAX_FIGURE_PIXELS
    )]
    Size {
        /// The file that was to be written.
        path: PathBuf,
        /// Requested figure width, in pixels.
        width: u64,
        /// Requested figure height, in pixels.
        height: u64,
        /// Requested panel width, in pixels.
        panel_width: u32,
        /// Requested panel height, in pixels.
        panel_height: u32,
    },
    /// The embedded font could not be loaded (a build problem, not a data problem).
    #[error("cannot plot {path}: the embedded font could not be loaded")]
    Font {
        /// The file that was to be written.
        path: PathBuf,
    },
    /// The plotting library reported an error while drawing.
    #[error("cannot plot {path}: drawing failed: {message}")]
    Draw {
        /// The file that was to be written.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
    /// The image could not be encoded as PNG.
    #[error("cannot plot {path}: PNG encoding failed: {source}")]
    Encode {
        /// The file that was to be written.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: png::EncodingError,
    },
    /// The PNG file could not be written (the message names the file).
    #[error(transparent)]
    Write(#[from] OutputError),
}

/// Render `fig` and write it to `path` as an 8-bit RGB PNG, atomically (through
/// `path` + ".part", then a rename): a file at `path` is always complete.
///
/// Never panics on any data; see the module doc for which points are skipped.
pub fn write_png(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    let (pw, ph) = fig.panel_size_px;
    let n_panels = fig.panels.len().max(1);
    let cols = fig.columns.clamp(1, n_panels);
    let rows = n_panels.div_ceil(cols);
    let title_h = if fig.title.trim().is_empty() {
        0
    } else {
        TITLE_BAND_PX
    };
    let width = cols as u64 * u64::from(pw);
    let height = rows as u64 * u64::from(ph) + u64::from(title_h);
    let size_err = || PlotError::Size {
        path: path.to_path_buf(),
        width,
        height,
        panel_width: pw,
        panel_height: ph,
    };
    if pw < MIN_PANEL_PX.0
        || ph < MIN_PANEL_PX.1
        || width.saturating_mul(height) > MAX_FIGURE_PIXELS
    {
        return Err(size_err());
    }
    let (w, h) = match (u32::try_from(width), u32::try_from(height)) {
        (Ok(w), Ok(h)) => (w, h),
        _ => return Err(size_err()),
    };
    if !font_registered() {
        return Err(PlotError::Font {
            path: path.to_path_buf(),
        });
    }

    let mut rgb = vec![255u8; (width * height * 3) as usize];
    render(fig, &mut rgb, (w, h), (rows, cols), title_h).map_err(|message| PlotError::Draw {
        path: path.to_path_buf(),
        message,
    })?;

    let png_bytes = encode_png(&rgb, w, h).map_err(|source| PlotError::Encode {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(path, &png_bytes)?;
    Ok(())
}

/// Register the embedded font as plotters' "sans-serif" family (once per process);
/// whether that worked.
fn font_registered() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES).is_ok()
    })
}

/// Encode an RGB8 buffer as PNG bytes.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Turn a plotters error into its message.
fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draw the whole figure into `rgb` (RGB8, `size` pixels).
fn render(
    fig: &Figure,
    rgb: &mut [u8],
    size: (u32, u32),
    grid: (usize, usize),
    title_h: u32,
) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
    root.fill(&WHITE).map_err(msg)?;
    let cells_area = if title_h > 0 {
        let (title_area, rest) = root.split_vertically(title_h);
        let style = ("sans-serif", 22)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let title = fit_text(&title_area, &fig.title, &style, size.0.saturating_sub(20));
        title_area
            .draw_text(&title, &style, (size.0 as i32 / 2, title_h as i32 / 2))
            .map_err(msg)?;
        rest
    } else {
        root.clone()
    };
    let cells = cells_area.split_evenly(grid);
    if let (true, Some(cell)) = (fig.panels.is_empty(), cells.first()) {
        draw_centered_note(cell, "no panels")?;
    }
    for (panel, cell) in fig.panels.iter().zip(cells.iter()) {
        draw_panel(panel, cell)?;
    }
    root.present().map_err(msg)?;
    Ok(())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// `text` trimmed, shortened with "…" if needed so that it is at most `max_w` pixels wide
/// in `style` (text drawn past its panel would spill over its neighbours).
fn fit_text(area: &Area<'_>, text: &str, style: &TextStyle<'_>, max_w: u32) -> String {
    let text = text.trim();
    let width = |t: &str| {
        area.estimate_text_size(t, style)
            .map(|(w, _)| w)
            .unwrap_or((t.chars().count() as u32).saturating_mul(8))
    };
    if width(text) <= max_w {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    let (mut lo, mut hi) = (0usize, chars.len());
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        let candidate: String = chars[..mid].iter().collect::<String>() + "…";
        if width(&candidate) <= max_w {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    let kept: String = chars[..lo].iter().collect();
    format!("{}…", kept.trim_end())
}

/// Write `text` in the middle of `area`, in grey.
fn draw_centered_note(area: &Area<'_>, text: &str) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let style = ("sans-serif", 16)
        .into_font()
        .color(&RGBColor(120, 120, 120))
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(text, &style, (w as i32 / 2, h as i32 / 2))
        .map_err(msg)
}

/// A panel's data mapped to plotting coordinates (log10 of the value on a log axis).
struct Mapped {
    /// Per series: runs of consecutive plottable points.
    runs: Vec<Vec<Vec<(f64, f64)>>>,
    /// Plottable highlight markers.
    markers: Vec<(f64, f64, String)>,
}

/// Map one coordinate to plotting space; `None` when it cannot be plotted.
fn to_plot(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        (v.abs() <= MAX_LINEAR_ABS).then_some(v)
    }
}

/// Map a panel's series (split into runs at unplottable points) and markers.
fn map_panel(panel: &Panel) -> Mapped {
    let pt = |(x, y): (f64, f64)| Some((to_plot(x, panel.log_x)?, to_plot(y, panel.log_y)?));
    let runs = panel
        .series
        .iter()
        .map(|s| {
            let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
            let mut current = Vec::new();
            for &p in &s.points {
                match pt(p) {
                    Some(q) => current.push(q),
                    None => {
                        if !current.is_empty() {
                            runs.push(std::mem::take(&mut current));
                        }
                    }
                }
            }
            if !current.is_empty() {
                runs.push(current);
            }
            runs
        })
        .collect();
    let markers = panel
        .markers
        .iter()
        .filter_map(|(x, y, l)| pt((*x, *y)).map(|(x, y)| (x, y, l.clone())))
        .collect();
    Mapped { runs, markers }
}

/// Autoscaled plotting range of the given plotting-space values, with a 5 % margin and
/// a non-zero width even for a single value (±10 % of it, ±1 for zero, a factor of
/// about 2.2 either way on a log axis; a log range spans at least 0.2 decade).
fn padded_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        min = min.min(v);
        max = max.max(v);
    }
    if min > max {
        return (0.0, 1.0); // nothing to plot: 0..1 (1..10 on a log axis)
    }
    let c = 0.5 * (min + max);
    let span = max - min;
    if log {
        if span < 1e-9 {
            (c - 0.35, c + 0.35)
        } else if span < 0.2 {
            (c - 0.1, c + 0.1)
        } else {
            (min - 0.05 * span, max + 0.05 * span)
        }
    } else if span < (c.abs() * 1e-9).max(1e-300) {
        let half = if c == 0.0 {
            1.0
        } else {
            (0.1 * c.abs()).max(1e-300)
        };
        (c - half, c + half)
    } else {
        let m = 0.05 * span;
        (min - m, max + m)
    }
}

/// Tick marks of one axis, in plotting space, with their labels.
struct Ticks {
    bold: Vec<f64>,
    light: Vec<f64>,
    labels: Vec<String>,
}

impl Ticks {
    /// Label of the bold tick at (or nearest to) `v`.
    fn label(&self, v: f64) -> String {
        self.bold
            .iter()
            .zip(&self.labels)
            .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
            .map(|(_, l)| l.clone())
            .unwrap_or_default()
    }
}

/// A "nice" step (1, 2 or 5 × 10^k) for about `target` intervals over `span`, with the
/// number of minor intervals per step.
fn nice_step(span: f64, target: usize) -> (f64, u32) {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let (nice, minor) = if norm < 1.5 {
        (1.0, 5)
    } else if norm < 3.5 {
        (2.0, 4)
    } else if norm < 7.5 {
        (5.0, 5)
    } else {
        (10.0, 5)
    };
    (nice * mag, minor)
}

/// Multiples of `step` within `[lo, hi]` (empty if there would be absurdly many).
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let (k0, k1) = ((lo / step).ceil(), (hi / step).floor());
    if !(step > 0.0 && k0.is_finite() && k1.is_finite()) || k1 < k0 || k1 - k0 > 1000.0 {
        return Vec::new();
    }
    (0..=(k1 - k0) as i64)
        .map(|i| {
            let v = (k0 + i as f64) * step;
            if v.abs() < step * 1e-6 { 0.0 } else { v }
        })
        .collect()
}

/// Trim trailing zeros of the fractional part ("2.50" → "2.5", "3.0" → "3").
fn trim_fraction(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Format `v` so that ticks `step` apart differ, in plain or scientific notation.
fn format_tick(v: f64, step: f64, scale: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let step_exp = (step.log10() + 1e-9).floor();
    if !(1e-3..1e5).contains(&scale) {
        let digits = ((scale.log10() + 1e-9).floor() - step_exp).clamp(0.0, 15.0) as usize;
        let s = format!("{v:.digits$e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_fraction(m)),
            None => s,
        }
    } else {
        let decimals = (-step_exp).clamp(0.0, 15.0) as usize;
        format!("{v:.decimals$}")
    }
}

/// Ticks of a linear axis over `[lo, hi]`, about `target` of them.
fn linear_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let (step, minor) = nice_step(hi - lo, target);
    let bold = multiples(lo, hi, step);
    let light = multiples(lo, hi, step / f64::from(minor));
    let scale = lo.abs().max(hi.abs());
    let labels = bold.iter().map(|&v| format_tick(v, step, scale)).collect();
    Ticks {
        bold,
        light,
        labels,
    }
}

/// Format a value with up to `sig` significant digits, plain or scientific.
fn format_sig(v: f64, sig: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_string();
    }
    let ex = (v.abs().log10() + 1e-9).floor();
    let sig = sig.max(1);
    if !(-3.0..5.0).contains(&ex) {
        let s = format!("{:.*e}", sig - 1, v);
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_fraction(m)),
            None => s,
        }
    } else {
        let decimals = (sig as f64 - 1.0 - ex).max(0.0) as usize;
        trim_fraction(&format!("{v:.decimals$}"))
    }
}

/// Whether `ticks` (sorted) leave no gap, ends included, wider than 45 % of `[lo, hi]`.
fn covers(ticks: &[f64], lo: f64, hi: f64) -> bool {
    let (Some(first), Some(last)) = (ticks.first(), ticks.last()) else {
        return false;
    };
    let max_gap = ticks
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold((first - lo).max(hi - last), f64::max);
    ticks.len() >= 2 && max_gap <= 0.45 * (hi - lo)
}

/// Ticks of a log axis whose plotting range is `[lo, hi]` in decades (log10 of the value).
fn log_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let target = target.max(2);
    let (e0, e1) = (lo.ceil(), hi.floor());
    let decades = e1 - e0 + 1.0;
    let decade_ticks = || {
        let mut stride = 1.0;
        for s in [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0] {
            stride = s;
            if decades / s <= target as f64 {
                break;
            }
        }
        let bold = multiples(e0, e1, stride);
        let light = if stride == 1.0 {
            let mut light = Vec::new();
            let mut e = lo.floor();
            while e <= e1 {
                for k in 2..=9 {
                    let t = e + f64::from(k).log10();
                    if t >= lo && t <= hi {
                        light.push(t);
                    }
                }
                e += 1.0;
            }
            light
        } else {
            multiples(e0, e1, 1.0)
        };
        let labels = bold.iter().map(|&e| format_sig(10f64.powf(e), 1)).collect();
        Ticks {
            bold,
            light,
            labels,
        }
    };
    if decades >= 3.0 {
        return decade_ticks();
    }
    // Less than three decades: mantissa ticks (1, 2, 5, then 1..9 × 10^k) if they cover
    // the range, else plain ticks in value space.
    let mantissa_ticks = |mantissas: &[u32]| {
        let mut bold = Vec::new();
        let mut labels = Vec::new();
        let mut e = lo.floor();
        while e <= hi.ceil() {
            for &m in mantissas {
                let t = e + f64::from(m).log10();
                if t >= lo && t <= hi {
                    bold.push(t);
                    labels.push(format_sig(f64::from(m) * 10f64.powf(e), 1));
                }
            }
            e += 1.0;
        }
        Ticks {
            bold,
            light: Vec::new(),
            labels,
        }
    };
    let coarse = mantissa_ticks(&[1, 2, 5]);
    if coarse.bold.len() >= 3 && coarse.bold.len() <= 2 * target && covers(&coarse.bold, lo, hi) {
        return coarse;
    }
    if decades >= 2.0 {
        return decade_ticks();
    }
    let fine = mantissa_ticks(&[1, 2, 3, 4, 5, 6, 7, 8, 9]);
    if fine.bold.len() >= 3 && fine.bold.len() <= target + 1 && covers(&fine.bold, lo, hi) {
        return fine;
    }
    let (vlo, vhi) = (10f64.powf(lo), 10f64.powf(hi));
    let (step, _) = nice_step(vhi - vlo, target);
    let values: Vec<f64> = multiples(vlo, vhi, step)
        .into_iter()
        .filter(|&v| v > 0.0)
        .collect();
    Ticks {
        bold: values.iter().map(|v| v.log10()).collect(),
        light: Vec::new(),
        labels: values
            .iter()
            .map(|&v| format_tick(v, step, vhi.abs()))
            .collect(),
    }
}

/// A linear plotting-space axis with precomputed tick marks.
struct TickAxis {
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl TickAxis {
    fn new((lo, hi): (f64, f64), ticks: &Ticks) -> Self {
        TickAxis {
            lo,
            hi,
            bold: ticks.bold.clone(),
            light: ticks.light.clone(),
        }
    }
}

impl Ranged for TickAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        // Far-off or undefined positions are pinned (no overflow in the pixel maths).
        let t = if t.is_finite() {
            t.clamp(-4.0, 5.0)
        } else {
            0.5
        };
        let len = f64::from(limit.1) - f64::from(limit.0);
        (f64::from(limit.0) + len * t).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Ticks of an axis over the plotting range `[lo, hi]`, about `target` of them, with
/// labels using the typographic minus sign (wider, hence more legible, than a hyphen).
fn axis_ticks(lo: f64, hi: f64, log: bool, target: usize) -> Ticks {
    let mut ticks = if log {
        log_ticks(lo, hi, target)
    } else {
        linear_ticks(lo, hi, target)
    };
    for l in &mut ticks.labels {
        *l = l.replace('-', "\u{2212}");
    }
    ticks
}

/// Where to put the legend, `(right, upper)`: the plot corner covering the fewest data
/// points, given the legend's size as fractions of the plot's width and height.
fn legend_corner(
    mapped: &Mapped,
    x: (f64, f64),
    y: (f64, f64),
    legend_frac: (f64, f64),
) -> (bool, bool) {
    // (right, upper), in order of preference on ties.
    let corners = [(true, true), (false, true), (true, false), (false, false)];
    let (fw, fh) = legend_frac;
    let covered = |right: bool, upper: bool, u: f64, v: f64| {
        let in_x = if right { u >= 1.0 - fw } else { u <= fw };
        let in_y = if upper { v >= 1.0 - fh } else { v <= fh };
        in_x && in_y
    };
    let norm = |p: (f64, f64)| ((p.0 - x.0) / (x.1 - x.0), (p.1 - y.0) / (y.1 - y.0));
    let mut counts = [0usize; 4];
    for runs in &mapped.runs {
        for run in runs {
            // The points and a few samples along each segment.
            let mut samples = run.iter().map(|&p| norm(p)).collect::<Vec<_>>();
            for w in run.windows(2) {
                let (a, b) = (norm(w[0]), norm(w[1]));
                for k in 1..4 {
                    let t = f64::from(k) / 4.0;
                    samples.push((a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
                }
                if samples.len() > 20_000 {
                    break;
                }
            }
            for (u, v) in samples {
                for (i, &(right, upper)) in corners.iter().enumerate() {
                    if covered(right, upper, u, v) {
                        counts[i] += 1;
                    }
                }
            }
        }
    }
    for (mx, my, _) in &mapped.markers {
        let (u, v) = norm((*mx, *my));
        for (i, &(right, upper)) in corners.iter().enumerate() {
            if covered(right, upper, u, v) {
                counts[i] += 10;
            }
        }
    }
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    corners[best]
}

/// Shape of the point markers of the `i`-th series.
#[derive(Clone, Copy)]
enum Shape {
    Circle,
    Triangle,
    Square,
}

fn series_style(i: usize) -> (RGBColor, Shape) {
    let shape = match (i / PALETTE.len()) % 3 {
        0 => Shape::Circle,
        1 => Shape::Triangle,
        _ => Shape::Square,
    };
    (PALETTE[i % PALETTE.len()], shape)
}

/// Draw one panel into its cell.
fn draw_panel(panel: &Panel, cell: &Area<'_>) -> Result<(), String> {
    let mapped = map_panel(panel);
    let xs = mapped
        .runs
        .iter()
        .flatten()
        .flatten()
        .map(|p| p.0)
        .chain(mapped.markers.iter().map(|m| m.0));
    let x_range = padded_range(xs, panel.log_x);
    let ys = mapped
        .runs
        .iter()
        .flatten()
        .flatten()
        .map(|p| p.1)
        .chain(mapped.markers.iter().map(|m| m.1));
    let y_range = padded_range(ys, panel.log_y);
    let has_data = mapped.runs.iter().any(|r| !r.is_empty()) || !mapped.markers.is_empty();

    let (cw, ch) = cell.dim_in_pixel();
    let tick_font: TextStyle = ("sans-serif", 13).into_font().into();
    let desc_font: TextStyle = ("sans-serif", 14).into_font().into();
    let title_font: TextStyle = ("sans-serif", 17).into_font().into();
    let legend_font: TextStyle = ("sans-serif", 12).into_font().into();

    // Label areas sized from the actual tick labels.
    let title_h = if panel.title.trim().is_empty() { 8 } else { 28 };
    let x_area = if panel.x_label.trim().is_empty() {
        28
    } else {
        48
    };
    let approx_plot_h = ch.saturating_sub(title_h + x_area + 10).max(40);
    let y_ticks = axis_ticks(
        y_range.0,
        y_range.1,
        panel.log_y,
        (approx_plot_h / 45).clamp(2, 10) as usize,
    );
    let text_w = |l: &String| {
        cell.estimate_text_size(l, &tick_font)
            .map(|(w, _)| w)
            .unwrap_or((l.chars().count() as u32).saturating_mul(8))
    };
    let widest_y = y_ticks.labels.iter().map(text_w).max().unwrap_or(10);
    let y_desc_w = if panel.y_label.trim().is_empty() {
        0
    } else {
        22
    };
    let y_area = widest_y.saturating_add(12 + y_desc_w).min(cw / 3).max(30);
    let approx_plot_w = cw.saturating_sub(y_area + 30).max(40);
    // Fewer x ticks until their labels fit side by side.
    let mut target = (approx_plot_w / 80).clamp(2, 10);
    let (x_ticks, widest_x) = loop {
        let ticks = axis_ticks(x_range.0, x_range.1, panel.log_x, target as usize);
        let widest = ticks.labels.iter().map(text_w).max().unwrap_or(10);
        let needed = widest
            .saturating_add(14)
            .saturating_mul(ticks.bold.len() as u32);
        if target <= 2 || needed <= approx_plot_w {
            break (ticks, widest);
        }
        target -= 1;
    };
    let margin_right = (widest_x / 2 + 4).min(cw / 6).max(18);

    let mut builder = ChartBuilder::on(cell);
    builder
        .margin_top(6)
        .margin_right(margin_right)
        .margin_left(6)
        .margin_bottom(6)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    let title = fit_text(cell, &panel.title, &title_font, cw.saturating_sub(16));
    if !title.is_empty() {
        builder.caption(title, title_font);
    }
    let x_spec = TickAxis::new(x_range, &x_ticks);
    let y_spec = TickAxis::new(y_range, &y_ticks);
    let mut chart = builder.build_cartesian_2d(x_spec, y_spec).map_err(msg)?;

    let (plot_w_px, plot_h_px) = chart.plotting_area().dim_in_pixel();
    let x_fmt = |v: &f64| x_ticks.label(*v);
    let y_fmt = |v: &f64| y_ticks.label(*v);
    chart
        .configure_mesh()
        .x_desc(fit_text(
            cell,
            &panel.x_label,
            &desc_font,
            plot_w_px.saturating_sub(8),
        ))
        .y_desc(fit_text(
            cell,
            &panel.y_label,
            &desc_font,
            plot_h_px.saturating_sub(8),
        ))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .bold_line_style(RGBColor(200, 200, 200))
        .light_line_style(RGBColor(236, 236, 236))
        .axis_style(BLACK)
        .draw()
        .map_err(msg)?;

    let mut legend: Vec<(String, RGBColor, Shape)> = Vec::new();
    for (i, (series, runs)) in panel.series.iter().zip(&mapped.runs).enumerate() {
        let (color, shape) = series_style(i);
        let n_points: usize = runs.iter().map(Vec::len).sum();
        if !series.label.trim().is_empty() {
            let label = if n_points == 0 {
                format!("{} (no data)", series.label.trim())
            } else {
                series.label.trim().to_string()
            };
            legend.push((label, color, shape));
        }
        // One path per run of plottable points.
        chart
            .draw_series(
                runs.iter()
                    .map(|run| PathElement::new(run.clone(), color.stroke_width(2))),
            )
            .map_err(msg)?;
        if n_points <= MAX_POINT_MARKERS {
            let points = runs.iter().flatten().copied();
            match shape {
                Shape::Circle => {
                    chart.draw_series(points.map(|p| Circle::new(p, 3, color.filled())))
                }
                Shape::Triangle => {
                    chart.draw_series(points.map(|p| TriangleMarker::new(p, 4, color.filled())))
                }
                Shape::Square => chart.draw_series(points.map(|p| {
                    EmptyElement::at(p) + Rectangle::new([(-3, -3), (3, 3)], color.filled())
                })),
            }
            .map_err(msg)?;
        }
    }

    let plot_area = chart.plotting_area().strip_coord_spec();
    draw_markers(&plot_area, &mapped.markers, |p| {
        let (bx, by) = chart.backend_coord(&p);
        let (ox, oy) = plot_area.get_base_pixel();
        (bx - ox, by - oy)
    })?;
    if !has_data {
        draw_centered_note(&plot_area, "no data")?;
    }
    if !legend.is_empty() {
        draw_legend(&plot_area, &legend, &mapped, x_range, y_range, &legend_font)?;
    }
    Ok(())
}

/// Draw the highlight markers as rings, then their labels beside them, each label in the
/// first of four places around its ring (right or left first, by the side of the plot)
/// that stays inside the plot and clear of the other rings and labels.
fn draw_markers(
    area: &Area<'_>,
    markers: &[(f64, f64, String)],
    to_pixel: impl Fn((f64, f64)) -> (i32, i32),
) -> Result<(), String> {
    const RING: i32 = 7;
    const GAP: i32 = 11;
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    let style: TextStyle = ("sans-serif", 13).into_font().color(&BLACK);
    let style = style.pos(Pos::new(HPos::Left, VPos::Top));
    let at: Vec<(i32, i32)> = markers.iter().map(|m| to_pixel((m.0, m.1))).collect();
    // Boxes to keep clear: [x0, y0, x1, y1] in plot pixels.
    let mut taken: Vec<[i32; 4]> = at
        .iter()
        .map(|&(x, y)| [x - RING - 1, y - RING - 1, x + RING + 1, y + RING + 1])
        .collect();
    for &p in &at {
        area.draw(&Circle::new(p, RING as u32, BLACK.stroke_width(2)))
            .map_err(msg)?;
        area.draw(&Circle::new(p, 2, BLACK.filled())).map_err(msg)?;
    }
    for ((_, _, label), &(x, y)) in markers.iter().zip(&at) {
        let label = fit_text(area, label, &style, (aw / 2).max(1) as u32);
        if label.is_empty() {
            continue;
        }
        let (tw, th) = area
            .estimate_text_size(&label, &style)
            .map(|(w, h)| (w as i32, h as i32))
            .unwrap_or(((label.chars().count() as i32).saturating_mul(8), 13));
        let (right, left) = (x + GAP, x - GAP - tw);
        let (above, below) = (y - 4 - th, y + 4);
        let mut spots = [(right, above), (right, below), (left, above), (left, below)];
        if x > aw * 6 / 10 {
            spots.rotate_left(2);
        }
        let fits = |&(sx, sy): &(i32, i32)| {
            let b = [sx - 2, sy - 1, sx + tw + 2, sy + th + 1];
            let inside = b[0] >= 0 && b[1] >= 0 && b[2] <= aw && b[3] <= ah;
            let clear = taken
                .iter()
                .all(|t| b[2] <= t[0] || t[2] <= b[0] || b[3] <= t[1] || t[3] <= b[1]);
            inside && clear
        };
        let (sx, sy) = spots.iter().copied().find(fits).unwrap_or(spots[0]);
        let b = [sx - 2, sy - 1, sx + tw + 2, sy + th + 1];
        taken.push(b);
        area.draw(&Rectangle::new(
            [(b[0], b[1]), (b[2], b[3])],
            WHITE.mix(0.75).filled(),
        ))
        .map_err(msg)?;
        area.draw_text(&label, &style, (sx, sy)).map_err(msg)?;
    }
    Ok(())
}

/// Draw a point marker of `shape` centred at pixel `at` of `area`.
fn draw_glyph(
    area: &Area<'_>,
    at: (i32, i32),
    shape: Shape,
    color: RGBColor,
) -> Result<(), String> {
    let (x, y) = at;
    match shape {
        Shape::Circle => area.draw(&Circle::new(at, 3, color.filled())),
        Shape::Triangle => area.draw(&TriangleMarker::new(at, 4, color.filled())),
        Shape::Square => area.draw(&Rectangle::new(
            [(x - 3, y - 3), (x + 3, y + 3)],
            color.filled(),
        )),
    }
    .map_err(msg)
}

/// Draw the legend box in the plot corner that hides the least data.
fn draw_legend(
    area: &Area<'_>,
    entries: &[(String, RGBColor, Shape)],
    mapped: &Mapped,
    x_range: (f64, f64),
    y_range: (f64, f64),
    font: &TextStyle<'_>,
) -> Result<(), String> {
    const PAD: i32 = 6;
    const SWATCH: i32 = 22;
    const INSET: i32 = 6;
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    let size = |t: &str| {
        area.estimate_text_size(t, font)
            .map(|(w, h)| (w as i32, h as i32))
            .unwrap_or(((t.chars().count() as i32).saturating_mul(7), 12))
    };
    let row_h = entries
        .iter()
        .map(|e| size(&e.0).1)
        .max()
        .unwrap_or(12)
        .max(10)
        + 5;
    // As many rows as fit; the rest are summarised in a last row.
    let max_rows = ((ah - 2 * INSET - 2 * PAD) / row_h).max(1) as usize;
    let max_text_w = (aw - 2 * INSET - 3 * PAD - SWATCH).max(1) as u32;
    let mut rows: Vec<(String, Option<(RGBColor, Shape)>)> = entries
        .iter()
        .map(|(l, c, s)| (fit_text(area, l, font, max_text_w), Some((*c, *s))))
        .collect();
    if rows.len() > max_rows {
        let hidden = rows.len() - (max_rows - 1);
        rows.truncate(max_rows - 1);
        rows.push((format!("… and {hidden} more"), None));
    }
    let text_w = rows.iter().map(|r| size(&r.0).0).max().unwrap_or(0);
    let box_w = (PAD + SWATCH + PAD + text_w + PAD)
        .min(aw - 2 * INSET)
        .max(1);
    let box_h = (PAD + rows.len() as i32 * row_h + PAD)
        .min(ah - 2 * INSET)
        .max(1);
    let frac = (
        f64::from(box_w + INSET) / f64::from(aw.max(1)),
        f64::from(box_h + INSET) / f64::from(ah.max(1)),
    );
    let (right, upper) = legend_corner(mapped, x_range, y_range, frac);
    let x0 = if right { aw - INSET - box_w } else { INSET };
    let y0 = if upper { INSET } else { ah - INSET - box_h };
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        WHITE.mix(0.88).filled(),
    ))
    .map_err(msg)?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        RGBColor(160, 160, 160),
    ))
    .map_err(msg)?;
    let text_style = font
        .clone()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (label, glyph)) in rows.iter().enumerate() {
        let cy = y0 + PAD + k as i32 * row_h + row_h / 2;
        let sx = x0 + PAD;
        if let Some((color, shape)) = glyph {
            area.draw(&PathElement::new(
                vec![(sx, cy), (sx + SWATCH, cy)],
                color.stroke_width(2),
            ))
            .map_err(msg)?;
            draw_glyph(area, (sx + SWATCH / 2, cy), *shape, *color)?;
        }
        area.draw_text(label, &text_style, (sx + SWATCH + PAD, cy))
            .map_err(msg)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty folder for one test.
    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("mixdem-plot-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Check the PNG signature and IHDR chunk; return (width, height).
    fn png_size(path: &Path) -> (u32, u32) {
        let bytes = std::fs::read(path).unwrap();
        assert!(bytes.len() > 33, "file too short");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
        assert_eq!((bytes[24], bytes[25]), (8, 2), "8-bit RGB");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        (w, h)
    }

    fn two_panel_figure() -> Figure {
        let lin = Panel {
            title: "Mixing index vs time".into(),
            x_label: "time t [s]".into(),
            y_label: "Lacey index M [-]".into(),
            series: vec![
                Series {
                    label: "dt = 1e-5 s".into(),
                    points: (0..=40)
                        .map(|i| {
                            let t = f64::from(i) * 0.05;
                            (t, 1.0 - (-3.0 * t).exp())
                        })
                        .collect(),
                },
                Series {
                    label: "dt = 2e-5 s".into(),
                    points: (0..=40)
                        .map(|i| {
                            let t = f64::from(i) * 0.05;
                            (t, 1.0 - (-2.5 * t).exp() + 0.02 * (7.0 * t).sin())
                        })
                        .collect(),
                },
                Series {
                    label: "constant".into(),
                    points: vec![(0.0, 0.5), (2.0, 0.5)],
                },
            ],
            ..Panel::default()
        };
        let log = Panel {
            title: "Convergence".into(),
            x_label: "time step dt [s]".into(),
            y_label: "relative error [-]".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series {
                    label: "overlap error".into(),
                    points: (0..8)
                        .map(|i| {
                            let dt = 1e-6 * 2f64.powi(i);
                            (dt, 3e2 * dt * dt.sqrt())
                        })
                        .collect(),
                },
                Series {
                    label: "energy error (with a NaN and a 0)".into(),
                    points: vec![
                        (1e-6, 1e-7),
                        (2e-6, f64::NAN),
                        (4e-6, 2e-6),
                        (8e-6, 0.0),
                        (1.6e-5, 3e-5),
                        (3.2e-5, 1e-4),
                        (6.4e-5, 5e-4),
                    ],
                },
            ],
            markers: vec![(1e-5, 3e2 * 1e-5 * 1e-5f64.sqrt(), "default".into())],
        };
        Figure {
            title: "mixdem plot test".into(),
            panels: vec![lin, log],
            columns: 2,
            panel_size_px: (520, 380),
        }
    }

    #[test]
    fn writes_two_panel_png_of_expected_size() {
        let dir = temp_dir("two");
        let path = dir.join("fig.png");
        write_png(&two_panel_figure(), &path).unwrap();
        assert_eq!(png_size(&path), (2 * 520, 380 + TITLE_BAND_PX));
        let mut part = path.as_os_str().to_owned();
        part.push(".part");
        assert!(!PathBuf::from(part).exists(), "temporary file left behind");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn grid_size_follows_columns_and_title() {
        let dir = temp_dir("grid");
        let path = dir.join("grid.png");
        let mut fig = two_panel_figure();
        fig.title.clear();
        fig.columns = 1;
        fig.panels.push(Panel::default());
        write_png(&fig, &path).unwrap();
        assert_eq!(png_size(&path), (520, 3 * 380));
        fig.columns = 0; // counts as 1
        write_png(&fig, &path).unwrap();
        assert_eq!(png_size(&path), (520, 3 * 380));
        fig.columns = 99; // counts as the number of panels
        write_png(&fig, &path).unwrap();
        assert_eq!(png_size(&path), (3 * 520, 380));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_data_does_not_panic() {
        let dir = temp_dir("bad");
        let nasty = vec![
            Vec::new(),
            vec![(f64::NAN, f64::NAN)],
            vec![(f64::INFINITY, 1.0), (1.0, f64::NEG_INFINITY)],
            vec![(1.0, 1.0)],
            vec![(0.0, 0.0), (0.0, 0.0)],
            vec![(-5.0, -5.0), (-1.0, 0.0)],
            vec![(1.0, 1.0), (1.0 + 1e-15, 1.0 - 1e-15)],
            vec![(1e-310, 1e-310), (2e-310, 3e-310)],
            vec![(f64::MAX, f64::MIN), (1e300, -1e300), (-1e300, 1e300)],
            vec![(f64::MIN_POSITIVE, 1e308), (1e308, f64::MIN_POSITIVE)],
            vec![(1e20, 7.0), (1e20, 7.0)],
            vec![(3.0, 100.0), (3.5, 110.0)],
            (0..20_000)
                .map(|i| (f64::from(i), (f64::from(i) * 0.01).sin()))
                .collect(),
        ];
        let mut panels = Vec::new();
        for (i, pts) in nasty.iter().enumerate() {
            for (log_x, log_y) in [(false, false), (true, true), (false, true), (true, false)] {
                panels.push(Panel {
                    title: format!("case {i}"),
                    x_label: "x".into(),
                    y_label: "y".into(),
                    log_x,
                    log_y,
                    series: vec![
                        Series {
                            label: "nasty".into(),
                            points: pts.clone(),
                        },
                        Series {
                            label: String::new(),
                            points: Vec::new(),
                        },
                    ],
                    markers: vec![
                        (f64::NAN, 1.0, "nan".into()),
                        (pts.first().map_or(0.0, |p| p.0), 1.0, "m".into()),
                    ],
                });
            }
        }
        let long = "a very long label ".repeat(40);
        panels.push(Panel {
            title: long.clone(),
            x_label: long.clone(),
            y_label: "ünïcødé ✓ 日本 🙂".into(),
            series: (0..40)
                .map(|k| Series {
                    label: long.clone(),
                    points: vec![(0.0, f64::from(k)), (1.0, -f64::from(k))],
                })
                .collect(),
            markers: vec![(0.5, 0.0, long.clone()), (1.0, 39.0, String::new())],
            log_x: false,
            log_y: false,
        });
        let n = panels.len();
        let fig = Figure {
            title: String::new(),
            panels,
            columns: 4,
            panel_size_px: (MIN_PANEL_PX.0, MIN_PANEL_PX.1),
        };
        let path = dir.join("bad.png");
        write_png(&fig, &path).unwrap();
        assert_eq!(
            png_size(&path),
            (4 * MIN_PANEL_PX.0, n.div_ceil(4) as u32 * MIN_PANEL_PX.1)
        );

        let empty = Figure {
            title: "nothing".into(),
            panels: Vec::new(),
            columns: 3,
            panel_size_px: (300, 200),
        };
        write_png(&empty, &path).unwrap();
        assert_eq!(png_size(&path), (300, 200 + TITLE_BAND_PX));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_sizes_and_paths_are_errors() {
        let dir = temp_dir("err");
        let mut fig = two_panel_figure();
        fig.panel_size_px = (10, 10);
        let path = dir.join("small.png");
        let err = write_png(&fig, &path).unwrap_err();
        assert!(matches!(err, PlotError::Size { .. }), "{err}");
        assert!(err.to_string().contains("small.png"));
        fig.panel_size_px = (u32::MAX, u32::MAX);
        assert!(matches!(
            write_png(&fig, &path),
            Err(PlotError::Size { .. })
        ));
        fig.panel_size_px = (400, 300);
        let missing = dir.join("no-such-dir").join("fig.png");
        let err = write_png(&fig, &missing).unwrap_err();
        assert!(matches!(err, PlotError::Write(_)), "{err}");
        assert!(err.to_string().contains("fig.png"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn tick_labels_are_readable() {
        let t = linear_ticks(-0.05, 1.05, 5);
        assert_eq!(t.labels, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = axis_ticks(-6.2, -3.1, true, 6);
        assert_eq!(t.labels, ["1e\u{2212}6", "1e\u{2212}5", "1e\u{2212}4"]);
        let t = axis_ticks(-1.1, 1.1, false, 4);
        assert_eq!(t.labels, ["\u{2212}1.0", "\u{2212}0.5", "0", "0.5", "1.0"]);
        let t = log_ticks(2.0, 2.05, 5);
        assert!(t.bold.len() >= 2, "{:?}", t.labels);
        assert_eq!(format_sig(2.5e-7, 3), "2.5e-7");
        assert_eq!(format_tick(200000.0, 100000.0, 1e6), "2e5");
    }
}
