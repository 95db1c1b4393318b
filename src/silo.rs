//! `mixdem beverloo RUN_DIR...`: each silo run's steady discharge rate, and the Beverloo
//! fits per friction setting (k at C = 0.58, and C and k both free).
//!
//! A run folder holds `summary.csv` (columns `t_s` and `removed_kg`) and `run.json` naming
//! its scenario (`"scenario"`) and backend (`"backend"`); another code's run is read the
//! same way once written in that form (see `compare/silo/`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use mixdem::measure::beverloo::{self, C_PAPER, Rate};
use mixdem::model::{Model, WallShape};

/// A run folder that cannot be read as a silo run (bad input: exit 2, not an output error).
#[derive(Debug)]
pub struct BadRun(pub anyhow::Error);

impl std::fmt::Display for BadRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.0)
    }
}

impl std::error::Error for BadRun {}

/// One run's case and rate.
struct Run {
    dir: PathBuf,
    /// The backend, with `+grain_speed` when friction is selected by grain speed, and
    /// `+e…`, `+E…` for a restitution or Young's modulus other than the paper's.
    backend: String,
    mu_s: f64,
    mu_d: f64,
    d0_m: f64,
    d_m: f64,
    rho: f64,
    rate: Rate,
}

/// The orifice diameter (m) and opening time (s) of the model's silo.
fn orifice(model: &Model) -> Option<(f64, f64)> {
    model.walls.iter().find_map(|w| match w.shape {
        WallShape::Cylinder {
            orifice_radius_m,
            orifice_opens_at_s,
            ..
        } if orifice_radius_m > 0.0 => Some((2.0 * orifice_radius_m, orifice_opens_at_s)),
        _ => None,
    })
}

/// The (t_s, removed_kg) columns of a summary.csv.
fn discharge_curve(path: &Path) -> anyhow::Result<Vec<(f64, f64)>> {
    let mut rd =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let h = rd.headers()?.clone();
    let col = |name: &str| {
        h.iter()
            .position(|c| c == name)
            .with_context(|| format!("{}: no column {name}", path.display()))
    };
    let (t, m) = (col("t_s")?, col("removed_kg")?);
    let mut out = Vec::new();
    for (line, rec) in rd.records().enumerate() {
        let rec = rec.with_context(|| format!("{} line {}", path.display(), line + 2))?;
        let num = |k: usize| -> anyhow::Result<f64> {
            rec.get(k)
                .unwrap_or("")
                .parse()
                .with_context(|| format!("{} line {}: not a number", path.display(), line + 2))
        };
        out.push((num(t)?, num(m)?));
    }
    Ok(out)
}

fn read_run(dir: &Path, after_open_s: f64, until_s: f64) -> anyhow::Result<Run> {
    let meta_path = dir.join("run.json");
    let meta: serde_json::Value = serde_json::from_slice(
        &std::fs::read(&meta_path).with_context(|| format!("reading {}", meta_path.display()))?,
    )
    .with_context(|| format!("{} is not JSON", meta_path.display()))?;
    let scenario = meta["scenario"]
        .as_str()
        .with_context(|| format!("{}: no \"scenario\"", meta_path.display()))?;
    // stored absolute by `mixdem run`; a relative one (an older run, another code's) is
    // taken from the working folder, else from the run folder
    let scenario_path = match Path::new(scenario) {
        p if p.is_absolute() || p.exists() => p.to_path_buf(),
        p => dir.join(p),
    };
    let model = mixdem::scenario::load_path(&scenario_path)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("loading {scenario} (named in {})", meta_path.display()))?;
    let Some((d0_m, opens_s)) = orifice(&model) else {
        bail!("{scenario}: no cylinder with an orifice: not a silo");
    };
    let g = &model.grains;
    if g.is_empty() {
        bail!("{scenario}: no grains");
    }
    let d_m = 2.0 * g.radius.iter().sum::<f64>() / g.len() as f64;
    let mat = &model.materials[g.material[0] as usize];
    let curve = discharge_curve(&dir.join("summary.csv"))?;
    let from = opens_s + after_open_s;
    let rate = beverloo::steady_rate(&curve, from, until_s).with_context(|| {
        format!(
            "{}: too few outputs between t = {from} s (the orifice opens at {opens_s} s) and {until_s} s for a steady rate",
            dir.display()
        )
    })?;
    let mut select = match model.laws.friction {
        mixdem::model::FrictionMode::GrainSpeed { .. } => "+grain_speed",
        mixdem::model::FrictionMode::SlipSpeed { .. } => "",
    }
    .to_string();
    // a sensitivity run: the grain settings that differ from the paper's silo
    if mat.restitution != PAPER_RESTITUTION {
        let _ = write!(select, "+e{}", mat.restitution);
    }
    if mat.young_pa != PAPER_YOUNG_PA {
        let _ = write!(select, "+E{:e}", mat.young_pa);
    }
    Ok(Run {
        dir: dir.to_path_buf(),
        backend: meta["backend"].as_str().unwrap_or("?").to_lowercase() + &select,
        mu_s: mat.mu_static,
        mu_d: mat.mu_dynamic,
        d0_m,
        d_m,
        rho: mat.density_kg_m3,
        rate,
    })
}

/// The paper's silo grains' restitution and Young's modulus (seed-scenes.md): runs with
/// others are told apart in the table.
const PAPER_RESTITUTION: f64 = 0.5;
const PAPER_YOUNG_PA: f64 = 2.16e6;

/// The paper's reported k range at C = 0.58 (seed-scenes.md, validation.md §7).
const PAPER_K: (f64, f64) = (1.40, 1.54);

/// The plot: W against D0 per backend and friction; k at C = 0.58 against μ_d per backend,
/// with the paper's range.
fn write_png(
    runs: &[Run],
    groups: &BTreeMap<(String, String, String), Vec<usize>>,
    k_fit: &[f64],
    path: &Path,
) -> anyhow::Result<()> {
    use mixdem::output::plot::{Figure, Panel, Series};
    let rates = groups
        .iter()
        .map(|((b, _, _), idx)| {
            let mut points: Vec<(f64, f64)> = idx
                .iter()
                .map(|&i| (runs[i].d0_m, runs[i].rate.w_kg_s))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                label: format!("{b} {}/{}", runs[idx[0]].mu_d, runs[idx[0]].mu_s),
                points,
            }
        })
        .collect();
    let mut backends: Vec<&String> = groups.keys().map(|k| &k.0).collect();
    backends.dedup();
    let mut ks: Vec<Series> = backends
        .iter()
        .map(|b| {
            let mut points: Vec<(f64, f64)> = groups
                .iter()
                .filter(|(k, _)| &k.0 == *b)
                .map(|(_, idx)| (runs[idx[0]].mu_d, k_fit[idx[0]]))
                .collect();
            // the groups come sorted by (μ_d, μ_s): at one μ_d the line rises with μ_s
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                label: format!("{b}: k at C = {C_PAPER}"),
                points,
            }
        })
        .collect();
    let mu: Vec<f64> = runs.iter().map(|r| r.mu_d).collect();
    let (lo, hi) = mu
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m), b.max(m))
        });
    for (k, name) in [(PAPER_K.0, "paper k 1.40"), (PAPER_K.1, "paper k 1.54")] {
        ks.push(Series {
            label: name.into(),
            points: vec![(lo, k), (hi, k)],
        });
    }
    let fig = Figure {
        title: "Silo discharge (Beverloo)".into(),
        panels: vec![
            Panel {
                title: "steady discharge rate (label: backend mu_d/mu_s)".into(),
                x_label: "orifice D0 (m)".into(),
                y_label: "W (kg/s)".into(),
                series: rates,
                ..Default::default()
            },
            Panel {
                title: "Beverloo k over the orifices (vertical runs: mu_s at one mu_d)".into(),
                x_label: "mu_d".into(),
                y_label: "k".into(),
                series: ks,
                ..Default::default()
            },
        ],
        columns: 2,
        panel_size_px: (720, 520),
    };
    mixdem::output::plot::write_png(&fig, path)
        .with_context(|| format!("writing {}", path.display()))
}

/// Print the table (and write `csv` and `png` if given); the steady window runs from
/// `after_open_s` after the orifice opens to `until_s` (or the run's end).
pub fn beverloo(
    dirs: &[PathBuf],
    (after_open_s, until_s): (f64, f64),
    csv_out: Option<&Path>,
    png_out: Option<&Path>,
) -> anyhow::Result<()> {
    let runs: Vec<Run> = dirs
        .iter()
        .map(|d| read_run(d, after_open_s, until_s).map_err(BadRun))
        .collect::<Result<_, BadRun>>()?;
    // one fit per backend and friction setting, over its orifices
    let mut groups: BTreeMap<(String, String, String), Vec<usize>> = BTreeMap::new();
    for (i, r) in runs.iter().enumerate() {
        let key = (
            r.backend.clone(),
            format!("{:.4}", r.mu_d),
            format!("{:.4}", r.mu_s),
        );
        groups.entry(key).or_default().push(i);
    }
    let mut k_fit = vec![f64::NAN; runs.len()];
    let mut free = vec![(f64::NAN, f64::NAN); runs.len()];
    let mut fits = String::new();
    for ((backend, mu_d, mu_s), idx) in &groups {
        let pts: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (runs[i].d0_m, runs[i].rate.w_kg_s))
            .collect();
        let (rho, d) = (runs[idx[0]].rho, runs[idx[0]].d_m);
        let k = beverloo::fit_k(C_PAPER, &pts, rho, d).unwrap_or(f64::NAN);
        let ck = beverloo::fit_c_k(&pts, rho, d).unwrap_or((f64::NAN, f64::NAN));
        for &i in idx {
            k_fit[i] = k;
            free[i] = ck;
        }
        let both_free = if idx.len() < 2 {
            "C and k both free need two orifices".to_string()
        } else {
            format!("C = {:.3}, k = {:.3} both free", ck.0, ck.1)
        };
        let _ = writeln!(
            fits,
            "{backend:8} mu_d={mu_d} mu_s={mu_s}: {} orifices, k = {k:.3} at C = {C_PAPER}; {both_free}",
            idx.len(),
        );
    }
    println!(
        "{:40} {:8} {:>6} {:>6} {:>6} {:>8} {:>7} {:>6}",
        "run", "backend", "mu_d", "mu_s", "D0_m", "W_kg_s", "+-", "k_run"
    );
    let mut csv = String::from(
        "backend,mu_d,mu_s,D0_m,W_kg_s,W_err_kg_s,k,k_run,C_free,k_free,window_from_s,window_to_s,run\n",
    );
    for (i, r) in runs.iter().enumerate() {
        let k_run = beverloo::k_at(C_PAPER, r.rate.w_kg_s, r.rho, r.d0_m, r.d_m);
        println!(
            "{:40} {:8} {:>6} {:>6} {:>6.3} {:>8.3} {:>7.3} {:>6.3}",
            r.dir.display(),
            r.backend,
            r.mu_d,
            r.mu_s,
            r.d0_m,
            r.rate.w_kg_s,
            r.rate.err_kg_s,
            k_run
        );
        let _ = writeln!(
            csv,
            "{},{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{},{},{}",
            r.backend,
            r.mu_d,
            r.mu_s,
            r.d0_m,
            r.rate.w_kg_s,
            r.rate.err_kg_s,
            k_fit[i],
            k_run,
            free[i].0,
            free[i].1,
            r.rate.from_s,
            r.rate.to_s,
            r.dir.display()
        );
    }
    print!("{fits}");
    if let Some(path) = csv_out {
        mixdem::output::write_atomic(path, csv.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = png_out {
        write_png(&runs, &groups, &k_fit, path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
