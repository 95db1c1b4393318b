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
    )?;
    bodies(dir, model)
}

/// Each body's height against time, and a hinged body's turn and speed about its axis
/// (`png/bodies.png`).
fn bodies(dir: &Path, model: &Model) -> Result<(), PlotError> {
    let file = dir.join("bodies.csv");
    let mut heights = Vec::new();
    let (mut angles, mut speeds) = (Vec::new(), Vec::new());
    for w in &model.walls {
        let Some(d) = &w.dynamics else { continue };
        let only = Some(("body", w.name.as_str()));
        let c = columns(
            &file,
            &[
                "z_m", "qw", "qx", "qy", "qz", "wx_rad_s", "wy_rad_s", "wz_rad_s",
            ],
            only,
        );
        heights.push(Series {
            label: w.name.clone(),
            points: c[0].clone(),
        });
        if let crate::model::JointSpec::Revolute { axis, .. } = d.joint {
            let a = axis.normalize();
            // every column of a row parses, so the columns line up
            let n = c.iter().map(Vec::len).min().unwrap_or(0);
            let rows: Vec<(f64, [f64; 7])> = (0..n)
                .map(|k| (c[1][k].0, std::array::from_fn(|j| c[j + 1][k].1)))
                .collect();
            angles.push(Series {
                label: w.name.clone(),
                points: rows
                    .iter()
                    .map(|(t, r)| {
                        let v = crate::math::Vec3::new(r[1], r[2], r[3]);
                        (*t, 2.0 * v.dot(a).atan2(r[0]).to_degrees())
                    })
                    .map(|(t, x)| {
                        (
                            t,
                            if x > 180.0 {
                                x - 360.0
                            } else if x < -180.0 {
                                x + 360.0
                            } else {
                                x
                            },
                        )
                    })
                    .collect(),
            });
            speeds.push(Series {
                label: w.name.clone(),
                points: rows
                    .iter()
                    .map(|(t, r)| (*t, crate::math::Vec3::new(r[4], r[5], r[6]).dot(a)))
                    .collect(),
            });
        }
    }
    if heights.is_empty() {
        return Ok(());
    }
    let mut panels = vec![panel("height of the centre of mass", "z (m)", heights)];
    if !angles.is_empty() {
        panels.push(panel("turn about the hinge", "angle (deg)", angles));
        panels.push(panel("speed about the hinge", "ω (rad/s)", speeds));
    }
    let fig = Figure {
        title: format!("{}: bodies", model.name),
        columns: 1,
        panel_size_px: (720, 300),
        panels,
    };
    write_png(&fig, &dir.join("png").join("bodies.png"))
}
