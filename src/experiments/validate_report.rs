//! The validation suite's report: the table as printed, `validation.csv` and
//! `validation.png`.

use std::fmt::Write as _;
use std::path::Path;

use crate::output::{OutputError, write_atomic};

use super::validate::{Check, Tolerance};

/// Write `validation.csv` into `dir`.
pub fn write_csv(rows: &[Check], dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
    let mut out = String::from("case,backend,quantity,measured,expected,tolerance,pass\n");
    for c in rows {
        let _ = writeln!(
            out,
            "{},{},{},{:e},{:e},{},{}",
            c.case,
            c.backend.name(),
            c.quantity,
            c.measured,
            c.expected,
            c.tolerance_text(),
            c.pass()
        );
    }
    write_atomic(&dir.join("validation.csv"), out.as_bytes())
}

/// The check's error in units of its tolerance (≤ 1 passes); None for a sign check.
pub fn error_over_tolerance(c: &Check) -> Option<f64> {
    match c.tolerance {
        Tolerance::Relative(t) => Some((c.measured - c.expected).abs() / (t * c.expected.abs())),
        Tolerance::AtMost(m) => Some(c.measured / m),
        Tolerance::AtLeast(m) if c.measured > 0.0 && m > 0.0 => Some(m / c.measured),
        Tolerance::Negative | Tolerance::Positive | Tolerance::AtLeast(_) => None,
    }
}

/// Write `validation.png` into `dir`: per case family (Chung-Ooi T1…T8, incline, elastic
/// gas) one panel of each check's error over its tolerance (log scale; a point above the
/// line at 1 fails), one series per backend. Sign checks are in the table only.
pub fn write_png(rows: &[Check], dir: &Path) -> Result<(), crate::output::plot::PlotError> {
    use crate::output::plot::{Figure, Panel, Series, write_png};
    let family = |case: &str| {
        let words: Vec<&str> = case.split(' ').collect();
        let n = if words[0] == "Chung-Ooi" { 2 } else { 1 };
        words[..n.min(words.len())].join(" ")
    };
    let mut families: Vec<String> = Vec::new();
    for c in rows {
        let f = family(&c.case);
        if !families.contains(&f) {
            families.push(f);
        }
    }
    let panels = families
        .iter()
        .map(|f| {
            let mine: Vec<&Check> = rows.iter().filter(|c| family(&c.case) == *f).collect();
            let mut names: Vec<&str> = mine.iter().map(|c| c.backend.name()).collect();
            names.dedup();
            let series_of = |b: &str| {
                let points = mine
                    .iter()
                    .filter(|c| c.backend.name() == b)
                    .enumerate()
                    .filter_map(|(k, c)| error_over_tolerance(c).map(|e| (k as f64, e.max(1e-6))))
                    .collect();
                Series {
                    label: b.to_string(),
                    points,
                }
            };
            let mut series: Vec<Series> = names.iter().map(|b| series_of(b)).collect();
            let n = mine.len() / names.len().max(1);
            series.push(Series {
                label: "tolerance".into(),
                points: vec![(0.0, 1.0), (n.saturating_sub(1) as f64, 1.0)],
            });
            Panel {
                title: f.clone(),
                x_label: "check".into(),
                y_label: "|error| / tolerance".into(),
                log_x: false,
                log_y: true,
                series,
                markers: Vec::new(),
            }
        })
        .collect();
    let fig = Figure {
        title: "mixdem validate: error over tolerance (above 1 fails; identical backends draw one line)".into(),
        panels,
        columns: 4,
        panel_size_px: (420, 320),
    };
    write_png(&fig, &dir.join("validation.png"))
}

/// The table as printed.
pub fn table(rows: &[Check]) -> String {
    let mut out = format!(
        "{:<34} {:<7} {:<28} {:>12} {:>12} {:>6}  result\n",
        "case", "backend", "quantity", "measured", "expected", "tol"
    );
    for c in rows {
        let _ = writeln!(
            out,
            "{:<34} {:<7} {:<28} {:>12.5} {:>12.5} {:>6}  {}",
            c.case,
            c.backend.name(),
            c.quantity,
            c.measured,
            c.expected,
            c.tolerance_text(),
            if c.pass() { "pass" } else { "FAIL" }
        );
    }
    out
}
