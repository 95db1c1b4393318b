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

#[path = "plot_axes.rs"]
mod axes;
use axes::*;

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

#[path = "plot_legend.rs"]
mod legend;
use legend::*;

#[cfg(test)]
#[path = "plot_tests.rs"]
mod tests;
