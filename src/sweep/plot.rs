//! `sweep.png`: each measured outcome against each varied parameter, one line for each
//! combination of the other parameters' values.

use std::path::Path;

use super::collect::Collected;
use crate::output::plot::{Figure, Panel, Series, write_png};

/// Outcomes worth a panel (when some run has a number for them); the wall powers follow
/// `mixing_time_s`.
const PLOTTED: [&str; 8] = [
    "lacey_end",
    "mixing_time_s",
    "dissipation_W",
    "angle_deg",
    "packing_fraction",
    "discharge_kg_s",
    "mixing_time_predicted_s",
    "wall_s",
];

/// The figure of a collected study.
pub fn figure(c: &Collected, title: &str) -> Figure {
    let params: Vec<usize> = (1..c.parameter_columns)
        .filter(|&k| (0..c.rows.len()).any(|r| c.number(r, k).is_some()))
        .collect();
    let col = |name: &str| c.headers.iter().position(|h| h == name);
    let mut outcomes: Vec<usize> = Vec::new();
    for name in PLOTTED {
        if let Some(k) = col(name) {
            outcomes.push(k);
        }
        if name == "mixing_time_s" {
            outcomes.extend((0..c.headers.len()).filter(|&k| c.headers[k].starts_with("power_")));
        }
    }
    outcomes.retain(|&k| (0..c.rows.len()).any(|r| c.number(r, k).is_some()));
    let mut panels = Vec::new();
    for &o in &outcomes {
        for &p in &params {
            // one line per combination of the other parameters
            let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
            for r in 0..c.rows.len() {
                let (Some(x), Some(y)) = (c.number(r, p), c.number(r, o)) else {
                    continue;
                };
                let key = (1..c.parameter_columns)
                    .filter(|&k| k != p)
                    .map(|k| format!("{} {}", c.headers[k], c.rows[r][k]))
                    .collect::<Vec<_>>()
                    .join(", ");
                match lines.iter_mut().find(|l| l.0 == key) {
                    Some(l) => l.1.push((x, y)),
                    None => lines.push((key, vec![(x, y)])),
                }
            }
            let series = lines
                .into_iter()
                .map(|(label, mut points)| {
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    Series { label, points }
                })
                .collect();
            panels.push(Panel {
                title: format!("{} against {}", c.headers[o], c.headers[p]),
                x_label: c.headers[p].clone(),
                y_label: c.headers[o].clone(),
                series,
                ..Default::default()
            });
        }
    }
    Figure {
        title: title.to_string(),
        columns: params
            .len()
            .clamp(1, 4)
            .max(if params.len() == 1 { 3 } else { 1 }),
        panels,
        panel_size_px: (420, 300),
    }
}

/// Write `sweep.png` of `c` to `path`.
pub fn write(c: &Collected, title: &str, path: &Path) -> Result<(), super::SweepError> {
    write_png(&figure(c, title), path).map_err(|e| super::SweepError::Collect {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
