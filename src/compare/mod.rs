//! Comparing two runs of the same scenario: the Rapier backend against the reference
//! kernel (or against another kernel's output, `external.rs`).
//!
//! Two kinds of agreement are measured, because they mean different things:
//! - **short horizon**: both backends step in lockstep from the same state; the RMS
//!   difference of positions (in grain diameters) over the first steps shows that they find
//!   the same contacts and compute the same forces. A granular flow is chaotic, so round-off
//!   differences (the order in which forces are summed) grow exponentially later: beyond
//!   the short horizon trajectories are *expected* to diverge and only statistics compare.
//!   (mixdem's two backends share the force loop and list the same pairs, so between them
//!   the difference stays exactly 0, which the verdict says; another kernel diverges.);
//! - **bulk statistics** at every output: kinetic energy, contacts, coordination number and
//!   packing fraction (both measured geometrically from positions, `measure`).

pub mod external;

use std::fmt::Write as _;
use std::path::Path;

use crate::measure::{coordination, coordination_apart, packing_fraction};
use crate::model::Model;
use crate::output::{OutputError, write_atomic};
use crate::run::driver::make_backend;
use crate::run::{BackendKind, Simulation, timestep};

/// Tolerances of the verdict.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// Steps of the short horizon.
    pub horizon_steps: u64,
    /// Largest RMS position difference over the horizon, in diameters.
    pub rms_over_d: f64,
    /// Relative difference of the final packing fraction.
    pub packing_rel: f64,
    /// Relative difference of the final mean coordination.
    pub coordination_rel: f64,
}

impl Tolerances {
    /// Against another code (`--against`, `--liggghts`): packing within 3%, coordination
    /// within 2%. The packing tolerance is wider than between mixdem's own backends because
    /// the codes differ in more than contact detection: LIGGGHTS's damping from e, its
    /// wall primitives and its neighbour handling; a single μ where mixdem has μ_s and μ_d.
    pub fn against_external() -> Self {
        Tolerances {
            packing_rel: 0.03,
            ..Tolerances::default()
        }
    }
}

impl Default for Tolerances {
    /// 100 steps within 1e-6 d (round-off only); packing and coordination within 2%
    /// (the statistical spread between two chaotic realisations of a settled bed of a few
    /// thousand grains is of that order).
    fn default() -> Self {
        Tolerances {
            horizon_steps: 100,
            rms_over_d: 1e-6,
            packing_rel: 0.02,
            coordination_rel: 0.02,
        }
    }
}

/// One output row of a comparison.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CompareRow {
    /// Time (s).
    pub t_s: f64,
    /// Step.
    pub step: u64,
    /// RMS position difference over the mean diameter.
    pub rms_dev_over_d: f64,
    /// Kinetic energy (translation + rotation) of each run (J).
    pub ke_j: [f64; 2],
    /// Grain–grain contacts of each run.
    pub contacts: [usize; 2],
    /// Geometric coordination number of each run.
    pub coordination: [f64; 2],
    /// Bulk packing fraction of each run (NaN if the bed is too thin to sample).
    pub packing: [f64; 2],
}

/// The result of a comparison.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CompareReport {
    /// Names of the two runs.
    pub names: [String; 2],
    /// Tolerances used.
    pub tolerances: Tolerances,
    /// Largest RMS difference over the horizon (diameters).
    pub horizon_rms_over_d: f64,
    /// Relative difference of the final packing fractions.
    pub packing_rel: f64,
    /// Relative difference of the final coordination numbers.
    pub coordination_rel: f64,
    /// Every check passed.
    pub pass: bool,
    /// The rows written to compare.csv.
    pub rows: Vec<CompareRow>,
}

impl CompareReport {
    /// A human-readable verdict, one check per line.
    pub fn verdict(&self) -> String {
        let t = &self.tolerances;
        let ok = |b: bool| if b { "ok  " } else { "FAIL" };
        let mut s = String::new();
        let _ = writeln!(s, "compare {} vs {}", self.names[0], self.names[1]);
        let _ = writeln!(
            s,
            "  {} trajectories, first {} steps: max RMS deviation {:.3e} d (tolerance {:.0e} d)",
            ok(self.horizon_rms_over_d <= t.rms_over_d),
            t.horizon_steps,
            self.horizon_rms_over_d,
            t.rms_over_d
        );
        let at_horizon = self.rows.iter().find(|r| r.step == t.horizon_steps);
        if at_horizon.is_some_and(|r| r.contacts[0] == 0) {
            let _ = writeln!(
                s,
                "       (no grain–grain contact by step {}: this only checks free flight; start from a packed state to test contacts)",
                t.horizon_steps
            );
        }
        let _ = writeln!(
            s,
            "  {} final packing fraction: relative difference {:.3}% (tolerance {:.1}%)",
            ok(self.packing_rel <= t.packing_rel),
            100.0 * self.packing_rel,
            100.0 * t.packing_rel
        );
        let _ = writeln!(
            s,
            "  {} final mean coordination: relative difference {:.3}% (tolerance {:.1}%)",
            ok(self.coordination_rel <= t.coordination_rel),
            100.0 * self.coordination_rel,
            100.0 * t.coordination_rel
        );
        if !self.rows.is_empty() && self.rows.iter().all(|r| r.rms_dev_over_d == 0.0) {
            let _ = writeln!(
                s,
                "  note: the positions are identical at every output of the whole run (the two \
                 backends share the force loop and list the same pairs, so they agree to the bit)"
            );
        } else {
            let _ = writeln!(
                s,
                "  note: granular flow is chaotic — beyond the short horizon the trajectories diverge by design; compare statistics there"
            );
        }
        let _ = write!(
            s,
            "  verdict: {}",
            if self.pass { "AGREE" } else { "DISAGREE" }
        );
        s
    }
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Finish a report from its rows.
pub fn finish(
    names: [String; 2],
    tolerances: Tolerances,
    horizon_rms: f64,
    rows: Vec<CompareRow>,
) -> CompareReport {
    let last = rows.last().copied().unwrap_or_default();
    let packing_rel = rel(last.packing[0], last.packing[1]);
    let coordination_rel = rel(last.coordination[0], last.coordination[1]);
    let pass = horizon_rms <= tolerances.rms_over_d
        && packing_rel <= tolerances.packing_rel
        && coordination_rel <= tolerances.coordination_rel;
    CompareReport {
        names,
        tolerances,
        horizon_rms_over_d: horizon_rms,
        packing_rel,
        coordination_rel,
        pass,
        rows,
    }
}

/// Run the Rapier backend and the kernel in lockstep on `model` for `duration_s`.
pub fn compare_backends(
    model: &Model,
    duration_s: Option<f64>,
    tol: Tolerances,
    threads: Option<usize>,
) -> Result<CompareReport, timestep::TimeStepError> {
    let laws = crate::contact::PairTable::new(model);
    let dt = timestep::choose(model, &laws, false)?.dt_s;
    let kinds = [BackendKind::Rapier, BackendKind::Kernel];
    let mut sims = kinds.map(|k| Simulation::new(model, make_backend(k, model, threads), dt));
    let total = model.control.settle_s + duration_s.unwrap_or(model.control.duration_s);
    let steps = (total / dt).ceil() as u64;
    let every = ((model.control.output_interval_s / dt).round() as u64).max(1);
    let d_mean = 2.0 * model.grains.radius.iter().sum::<f64>() / model.grains.len().max(1) as f64;
    let mut horizon_rms: f64 = 0.0;
    let mut rows = vec![row(&sims, d_mean)];
    for n in 1..=steps {
        for s in sims.iter_mut() {
            s.step();
        }
        let horizon = n <= tol.horizon_steps;
        if horizon {
            horizon_rms = horizon_rms.max(rms_over_d(&sims, d_mean));
        }
        if n % every == 0 || n == steps || n == tol.horizon_steps {
            rows.push(row(&sims, d_mean));
        }
    }
    Ok(finish(kinds.map(backend_name), tol, horizon_rms, rows))
}

fn rms_over_d(sims: &[Simulation; 2], d: f64) -> f64 {
    let (a, b) = (&sims[0].state, &sims[1].state);
    let ms =
        a.x.iter()
            .zip(&b.x)
            .map(|(p, q)| (*p - *q).length_squared())
            .sum::<f64>()
            / a.len().max(1) as f64;
    ms.sqrt() / d
}

fn row(sims: &[Simulation; 2], d: f64) -> CompareRow {
    let st = |k: usize| &sims[k].state;
    let pack = |k: usize| packing_fraction(&st(k).x, &st(k).radius).unwrap_or(f64::NAN);
    CompareRow {
        t_s: st(0).time,
        step: st(0).step,
        rms_dev_over_d: rms_over_d(sims, d),
        ke_j: [0, 1].map(|k| st(k).ke_trans() + st(k).ke_rot()),
        contacts: [0, 1].map(|k| sims[k].stats().grain_contacts),
        coordination: [0, 1].map(|k| coordination_apart(&st(k).x, &st(k).radius, &st(k).clump)),
        packing: [0, 1].map(pack),
    }
}

/// Write compare.csv (and compare.json with the verdict) into `dir`.
pub fn write_report(report: &CompareReport, dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
    let [a, b] = &report.names;
    let mut csv = format!(
        "t_s,step,rms_dev_over_d,ke_J_{a},ke_J_{b},contacts_{a},contacts_{b},coordination_{a},coordination_{b},packing_{a},packing_{b}\n"
    );
    for r in &report.rows {
        let _ = writeln!(
            csv,
            "{:e},{},{:e},{:e},{:e},{},{},{:e},{:e},{:e},{:e}",
            r.t_s,
            r.step,
            r.rms_dev_over_d,
            r.ke_j[0],
            r.ke_j[1],
            r.contacts[0],
            r.contacts[1],
            r.coordination[0],
            r.coordination[1],
            r.packing[0],
            r.packing[1]
        );
    }
    write_atomic(&dir.join("compare.csv"), csv.as_bytes())?;
    let json = serde_json::json!({
        "verdict": report.verdict(),
        "pass": report.pass,
        "tolerances": report.tolerances,
        "horizon_rms_over_d": report.horizon_rms_over_d,
        "packing_rel": report.packing_rel,
        "coordination_rel": report.coordination_rel,
        "note": "trajectories of a granular flow are chaotic: beyond the short horizon they diverge by design and only the statistics are compared",
    });
    write_atomic(
        &dir.join("compare.json"),
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )
}

/// Run one backend on `model` and compare it with another kernel's frames: the first
/// frame must be the same initial state (its RMS difference is the "horizon" figure), and
/// the final frames' packing fraction and coordination are compared.
pub fn compare_external(
    model: &Model,
    duration_s: Option<f64>,
    tol: Tolerances,
    backend: BackendKind,
    threads: Option<usize>,
    frames: &[external::Frame],
) -> Result<CompareReport, timestep::TimeStepError> {
    let laws = crate::contact::PairTable::new(model);
    let dt = timestep::choose(model, &laws, false)?.dt_s;
    let mut sim = Simulation::new(model, make_backend(backend, model, threads), dt);
    let d_mean = 2.0 * model.grains.radius.iter().sum::<f64>() / model.grains.len().max(1) as f64;
    let rms = |x: &[crate::math::Vec3], f: &external::Frame| {
        if f.x.len() != x.len() {
            return f64::INFINITY;
        }
        (x.iter()
            .zip(&f.x)
            .map(|(p, q)| (*p - *q).length_squared())
            .sum::<f64>()
            / x.len().max(1) as f64)
            .sqrt()
            / d_mean
    };
    let (first, last) = match (frames.first(), frames.last()) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            return Ok(finish(
                [backend_name(backend), "external".into()],
                tol,
                f64::INFINITY,
                Vec::new(),
            ));
        }
    };
    let row_of = |sim: &Simulation, f: &external::Frame| CompareRow {
        t_s: sim.state.time,
        step: sim.state.step,
        rms_dev_over_d: rms(&sim.state.x, f),
        ke_j: [sim.state.ke_trans() + sim.state.ke_rot(), f64::NAN],
        contacts: [sim.stats().grain_contacts, 0],
        coordination: [
            coordination_apart(&sim.state.x, &sim.state.radius, &sim.state.clump),
            coordination(&f.x, &f.radius),
        ],
        packing: [
            packing_fraction(&sim.state.x, &sim.state.radius).unwrap_or(f64::NAN),
            packing_fraction(&f.x, &f.radius).unwrap_or(f64::NAN),
        ],
    };
    let r0 = row_of(&sim, first);
    let total = model.control.settle_s + duration_s.unwrap_or(model.control.duration_s);
    for _ in 0..(total / dt).ceil() as u64 {
        sim.step();
    }
    let r1 = row_of(&sim, last);
    Ok(finish(
        [backend_name(backend), "external".into()],
        tol,
        r0.rms_dev_over_d,
        vec![r0, r1],
    ))
}

fn backend_name(k: BackendKind) -> String {
    format!("{k:?}").to_lowercase()
}

/// Write compare.png into `dir`: the RMS deviation (log) and each statistic against time,
/// both runs overlaid.
pub fn write_png(report: &CompareReport, dir: &Path) -> Result<(), crate::output::plot::PlotError> {
    use crate::output::plot::{Figure, Panel, Series, write_png};
    let [a, b] = &report.names;
    let pts = |f: &dyn Fn(&CompareRow) -> f64| {
        report
            .rows
            .iter()
            .map(|r| (r.t_s, f(r)))
            .collect::<Vec<_>>()
    };
    let pair = |title: &str, y: &str, f: &dyn Fn(&CompareRow, usize) -> f64, log_y: bool| Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y.into(),
        log_x: false,
        log_y,
        series: vec![
            Series {
                label: a.clone(),
                points: pts(&|r| f(r, 0)),
            },
            Series {
                label: b.clone(),
                points: pts(&|r| f(r, 1)),
            },
        ],
        markers: Vec::new(),
    };
    let horizon_t = report
        .rows
        .iter()
        .find(|r| r.step == report.tolerances.horizon_steps)
        .map(|r| r.t_s);
    let dev = Panel {
        title: "RMS position difference (chaotic: diverges later)".into(),
        x_label: "t (s)".into(),
        y_label: "RMS / d".into(),
        log_x: false,
        log_y: true,
        series: vec![Series {
            label: format!("{a} − {b}"),
            points: pts(&|r| r.rms_dev_over_d),
        }],
        markers: horizon_t
            .map(|t| {
                vec![(
                    t,
                    report.horizon_rms_over_d.max(1e-16),
                    format!("{} steps", report.tolerances.horizon_steps),
                )]
            })
            .unwrap_or_default(),
    };
    let fig = Figure {
        title: format!(
            "compare {a} vs {b}: {}",
            if report.pass { "agree" } else { "disagree" }
        ),
        panels: vec![
            dev,
            pair("kinetic energy", "KE (J)", &|r, k| r.ke_j[k], true),
            pair("coordination number", "Z", &|r, k| r.coordination[k], false),
            pair("bulk packing fraction", "φ", &|r, k| r.packing[k], false),
        ],
        columns: 2,
        panel_size_px: (560, 380),
    };
    write_png(&fig, &dir.join("compare.png"))
}
