//! The files of a fitted model: `markov.csv` (the predicted curve, its band and the
//! DEM's index on the same cells), `markov_cells.csv`, `markov_transitions.csv`,
//! `png/markov.png`, and the summary that goes into `run.json` as `report.markov`.

use std::fmt::Write as _;
use std::path::Path;

use super::Analysis;
use super::checks::Checks;
use crate::output::plot::{Figure, Panel, Series, write_png};
use crate::output::{OutputError, write_atomic};

/// What `run.json` says of a fitted model.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// "lab" or "vessel".
    pub frame: &'static str,
    /// Cell side (m).
    pub cell_m: f64,
    /// Cells kept.
    pub cells: usize,
    /// Lag (s) and how it was chosen.
    pub tau_s: f64,
    /// See `tau_s`.
    pub tau_from: &'static str,
    /// Transitions start only within ±5% of a period of the reference's phase (a lag of
    /// whole periods in the vessel frame).
    pub same_phase: bool,
    /// Fit window (s).
    pub fit_window_s: [f64; 2],
    /// Share of the volume at the reference time inside the kept cells.
    pub coverage: f64,
    /// Share of the window's moves from kept cells that left them (dropped).
    pub lost_share: f64,
    /// |λ₂| of P.
    pub lambda2: f64,
    /// −τ/ln|λ₂| (s): the e-folding time of concentration deviations (the variance
    /// decays twice as fast).
    pub timescale_s: f64,
    /// Predicted mixing time (s, simulated time), None if not reached.
    pub mixing_time_predicted_s: Option<f64>,
    /// Its bootstrap band (5th, 95th percentile).
    pub mixing_time_band_s: [Option<f64>; 2],
    /// The DEM's mixing time on the same cells, where the run reaches it.
    pub mixing_time_dem_s: Option<f64>,
    /// RMS of predicted − DEM index where both exist.
    pub rms_vs_dem: Option<f64>,
    /// The self-checks.
    pub checks: Checks,
    /// One sentence per failed check or doubt.
    pub warnings: Vec<String>,
    /// Where the fit's time went (s).
    pub timing: super::analyse::Timing,
}

/// The report of `a`.
pub fn report(a: &Analysis) -> Report {
    Report {
        frame: a.frame.name(),
        cell_m: a.cell_m,
        cells: a.kept.len(),
        tau_s: a.tau_s,
        tau_from: a.tau_from,
        same_phase: a.same_phase,
        fit_window_s: [a.fit_s.0, a.fit_s.1],
        coverage: a.coverage,
        lost_share: a.lost_share,
        lambda2: a.lambda2,
        timescale_s: a.timescale_s,
        mixing_time_predicted_s: a.mixing_time_s,
        mixing_time_band_s: [a.mixing_time_band_s.0, a.mixing_time_band_s.1],
        mixing_time_dem_s: a.mixing_time_dem_s,
        rms_vs_dem: a.rms_vs_dem,
        checks: a.checks.clone(),
        warnings: a.warnings.clone(),
        timing: a.timing,
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:e}"))
}

/// Write the tables and the plot of `a` into `dir` (and `dir/png`).
pub fn write_outputs(a: &Analysis, dir: &Path) -> Result<(), OutputError> {
    let mut s = String::from("t_s,lacey_predicted,lacey_low,lacey_high,lacey_dem\n");
    for r in &a.rows {
        let _ = writeln!(
            s,
            "{:e},{},{},{},{}",
            r.t_s,
            opt(r.predicted),
            opt(r.low),
            opt(r.high),
            opt(r.dem)
        );
    }
    write_atomic(&dir.join("markov.csv"), s.as_bytes())?;
    let mut s = String::from("cell,x_m,y_m,z_m,occupancy_m3\n");
    for (i, (&k, &o)) in a.kept.iter().zip(&a.occupancy).enumerate() {
        let c = a.grid.centre(k);
        let _ = writeln!(s, "{i},{:e},{:e},{:e},{o:e}", c.x, c.y, c.z);
    }
    write_atomic(&dir.join("markov_cells.csv"), s.as_bytes())?;
    let mut s = String::from("i,j,count_m3,p\n");
    for (i, row) in a.counts.iter().enumerate() {
        let sum: f64 = row.iter().map(|e| e.1).sum();
        for &(j, w) in row {
            let _ = writeln!(s, "{i},{j},{w:e},{:e}", w / sum);
        }
    }
    write_atomic(&dir.join("markov_transitions.csv"), s.as_bytes())?;
    let png = dir.join("png");
    std::fs::create_dir_all(&png).map_err(|e| OutputError::new(&png, e))?;
    let pts = |f: fn(&super::Row) -> Option<f64>| -> Vec<(f64, f64)> {
        a.rows.iter().filter_map(|r| Some((r.t_s, f(r)?))).collect()
    };
    let (f0, f1) = a.fit_s;
    let mut series = vec![
        Series {
            label: "predicted".into(),
            points: pts(|r| r.predicted),
        },
        Series {
            label: "band (5-95%)".into(),
            points: pts(|r| r.low),
        },
        Series {
            label: String::new(),
            points: pts(|r| r.high),
        },
        Series {
            label: "DEM, same cells".into(),
            points: pts(|r| r.dem),
        },
    ];
    // the fit window, as its outline at the foot of the plot
    series.push(Series {
        label: "fit window".into(),
        points: vec![(f0, 0.0), (f0, 0.05), (f1, 0.05), (f1, 0.0)],
    });
    let fig = Figure {
        title: format!(
            "Markov prediction ({} frame, {} cells, tau {:.3} s)",
            a.frame.name(),
            a.kept.len(),
            a.tau_s
        ),
        panels: vec![Panel {
            title: "Lacey's index".into(),
            x_label: "t (s)".into(),
            y_label: "M".into(),
            series,
            ..Default::default()
        }],
        columns: 1,
        panel_size_px: (720, 420),
    };
    let path = png.join("markov.png");
    write_png(&fig, &path)
        .map_err(|e| OutputError::new(&path, std::io::Error::other(e.to_string())))
}
