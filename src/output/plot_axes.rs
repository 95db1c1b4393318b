//! Axis ranges and tick positions of the plots (linear and logarithmic).

use super::*;

/// A panel's data mapped to plotting coordinates (log10 of the value on a log axis).
pub(super) struct Mapped {
    /// Per series: runs of consecutive plottable points.
    pub(super) runs: Vec<Vec<Vec<(f64, f64)>>>,
    /// Plottable highlight markers.
    pub(super) markers: Vec<(f64, f64, String)>,
}

/// Map one coordinate to plotting space; `None` when it cannot be plotted.
pub(super) fn to_plot(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        (v.abs() <= MAX_LINEAR_ABS).then_some(v)
    }
}

/// Map a panel's series (split into runs at unplottable points) and markers.
pub(super) fn map_panel(panel: &Panel) -> Mapped {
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
pub(super) fn padded_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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
pub(super) struct Ticks {
    pub(super) bold: Vec<f64>,
    pub(super) light: Vec<f64>,
    pub(super) labels: Vec<String>,
}

impl Ticks {
    /// Label of the bold tick at (or nearest to) `v`.
    pub(super) fn label(&self, v: f64) -> String {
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
pub(super) fn nice_step(span: f64, target: usize) -> (f64, u32) {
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
pub(super) fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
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
pub(super) fn trim_fraction(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Format `v` so that ticks `step` apart differ, in plain or scientific notation.
pub(super) fn format_tick(v: f64, step: f64, scale: f64) -> String {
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
pub(super) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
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
pub(super) fn format_sig(v: f64, sig: usize) -> String {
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
pub(super) fn covers(ticks: &[f64], lo: f64, hi: f64) -> bool {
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
pub(super) fn log_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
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
pub(super) struct TickAxis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) bold: Vec<f64>,
    pub(super) light: Vec<f64>,
}

impl TickAxis {
    pub(super) fn new((lo, hi): (f64, f64), ticks: &Ticks) -> Self {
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
pub(super) fn axis_ticks(lo: f64, hi: f64, log: bool, target: usize) -> Ticks {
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
