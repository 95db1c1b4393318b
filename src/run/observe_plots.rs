//! The plots a run draws from its tables at the end: Lacey's index, the walls' power
//! beside the contacts' dissipation, and the kinetic energy, against time (`png/`).
//! Read back from the CSV files, so a resumed run plots its whole history.

use std::path::Path;

use crate::model::Model;
use crate::output::plot::{Figure, Panel, PlotError, Series, write_png};

/// Columns `cols` of the CSV file `path` as (t, value) series (rows with an empty or
/// bad value are skipped); empty when the file is missing.
fn columns(path: &Path, cols: &[&str], filter: Option<(&str, &str)>) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new(); cols.len()];
    let Ok(mut r) = csv::Reader::from_path(path) else {
        return out;
    };
    let Ok(h) = r.headers().cloned() else {
        return out;
    };
    let at = |name: &str| h.iter().position(|c| c == name);
    let (Some(t), idx) = (at("t_s"), cols.iter().map(|c| at(c)).collect::<Vec<_>>()) else {
        return out;
    };
    let key = filter.and_then(|(c, v)| at(c).map(|k| (k, v)));
    for rec in r.records().flatten() {
        if key.is_some_and(|(k, v)| rec.get(k) != Some(v)) {
            continue;
        }
        let Some(tv) = rec.get(t).and_then(|s| s.parse::<f64>().ok()) else {
            continue;
        };
        for (o, k) in out.iter_mut().zip(&idx) {
            if let Some(v) = k
                .and_then(|k| rec.get(k))
                .and_then(|s| s.parse::<f64>().ok())
            {
                o.push((tv, v));
            }
        }
    }
    out
}

fn panel(title: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y.into(),
        series,
        ..Default::default()
    }
}

fn figure(title: &str, p: Panel) -> Figure {
    Figure {
        title: title.into(),
        panels: vec![p],
        columns: 1,
        panel_size_px: (720, 420),
    }
}

/// Draw the plots of the run in `dir`.
pub fn write(dir: &Path, model: &Model) -> Result<(), PlotError> {
    let png = dir.join("png");
    let name = &model.name;
    let lacey = columns(&dir.join("mixing.csv"), &["lacey"], None).remove(0);
    let p = panel(
        "Lacey's mixing index",
        "M",
        vec![Series {
            label: "M".into(),
            points: lacey,
        }],
    );
    write_png(
        &figure(&format!("{name}: mixing"), p),
        &png.join("lacey.png"),
    )?;
    let e = columns(
        &dir.join("energy.csv"),
        &["wall_power_W", "dissipation_W", "ke_J"],
        None,
    );
    let mut series = vec![
        Series {
            label: "all walls".into(),
            points: e[0].clone(),
        },
        Series {
            label: "dissipation in contacts".into(),
            points: e[1].clone(),
        },
    ];
    for w in &model.walls {
        if w.motion.is_some() {
            let pw = columns(
                &dir.join("walls.csv"),
                &["power_W"],
                Some(("wall", &w.name)),
            )
            .remove(0);
            series.push(Series {
                label: w.name.clone(),
                points: pw,
            });
        }
    }
    let p = panel(
        "power the walls give the grains, and dissipation",
        "P (W)",
        series,
    );
    write_png(
        &figure(&format!("{name}: power"), p),
        &png.join("power.png"),
    )?;
    let p = panel(
        "kinetic energy",
        "E_k (J)",
        vec![Series {
            label: "E_k".into(),
            points: e[2].clone(),
        }],
    );
    write_png(
        &figure(&format!("{name}: kinetic energy"), p),
        &png.join("kinetic_energy.png"),
    )
}
