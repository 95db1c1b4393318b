//! Run time against error: every reference case swept over the accuracy knobs on each
//! backend (`mixdem bench accuracy`).
//!
//! Knobs: dt as a fraction `safety` of the smallest stability limit (the automatic dt is
//! [`crate::dynamics::timestep::DEFAULT_SAFETY`] of it), and for the kernel the neighbour
//! skin. Errors are relative, against a closed form where one exists, otherwise against a
//! converged run of the same case (the kernel at a quarter of the smallest swept dt).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use super::build::*;
use super::cases::*;
use crate::dynamics::timestep::DEFAULT_SAFETY;
use crate::model::{NormalLawKind, TangentialLawKind};
use crate::output::{OutputError, write_atomic};
use crate::run::BackendKind;

/// One measured point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AccuracyRow {
    /// Case name.
    pub case: String,
    /// Backend.
    pub backend: String,
    /// dt over the smallest stability limit.
    pub safety: f64,
    /// Kernel skin over the largest diameter (NaN for Rapier).
    pub skin_over_d: f64,
    /// Relative error.
    pub error: f64,
    /// Wall-clock seconds of the run.
    pub wall_s: f64,
    /// These are the default settings.
    pub default: bool,
}

/// Sweep settings.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// dt fractions.
    pub safeties: Vec<f64>,
    /// Kernel skins over d (at the default dt).
    pub skins: Vec<f64>,
    /// Include the bed and drum cases (the slow ones).
    pub bulk_cases: bool,
}

impl Sweep {
    /// The full sweep.
    pub fn full() -> Self {
        Sweep {
            safeties: vec![0.05, 0.1, 0.2, 0.4],
            skins: vec![0.1, 0.2, 0.4],
            bulk_cases: true,
        }
    }

    /// A quick subset (about a minute here).
    pub fn quick() -> Self {
        Sweep {
            safeties: vec![0.1, 0.2, 0.4],
            skins: vec![0.2],
            bulk_cases: false,
        }
    }
}

/// Run `f` and time it; runs shorter than 50 ms are repeated (they are deterministic) and
/// the mean taken, so that sub-millisecond cases get a usable wall time.
fn timed<T>(mut f: impl FnMut() -> T) -> (T, f64) {
    let t = Instant::now();
    let mut v = f();
    let mut reps = 1u32;
    while t.elapsed().as_secs_f64() < 0.05 {
        v = f();
        reps += 1;
    }
    (v, t.elapsed().as_secs_f64() / reps as f64)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Run the sweep; `progress` is told each finished row.
pub fn run_sweep(sweep: &Sweep, mut progress: impl FnMut(&AccuracyRow)) -> Vec<AccuracyRow> {
    let backends = [BackendKind::Rapier, BackendKind::Kernel];
    let mut rows = Vec::new();
    let mut push = |rows: &mut Vec<AccuracyRow>,
                    case: &str,
                    b: BackendKind,
                    safety: f64,
                    skin: f64,
                    error: f64,
                    wall_s: f64| {
        let row = AccuracyRow {
            case: case.into(),
            backend: format!("{b:?}").to_lowercase(),
            safety,
            skin_over_d: skin,
            error,
            wall_s,
            default: safety == DEFAULT_SAFETY && (skin.is_nan() || skin == 0.2),
        };
        progress(&row);
        rows.push(row);
    };
    let skin_of = |b: BackendKind| {
        if b == BackendKind::Kernel {
            0.2
        } else {
            f64::NAN
        }
    };
    // normal impacts, one per law, against the requested e or the Hertz closed form
    type ImpactCase = (
        &'static str,
        f64,
        Box<
            dyn Fn() -> (
                Vec<crate::model::Material>,
                crate::model::ContactLaws,
                f64,
                f64,
                bool,
            ),
        >,
    );
    let impacts: Vec<ImpactCase> = vec![
        (
            "impact_linear_e0.5",
            0.5,
            Box::new(|| {
                (
                    vec![material("m", 1e7, 0.3, 2500.0, 0.5, 0.0, 0.0)],
                    laws(
                        NormalLawKind::Linear { stiffness_n_m: 1e4 },
                        TangentialLawKind::None,
                        true,
                    ),
                    0.005,
                    0.5,
                    false,
                )
            }),
        ),
        (
            "impact_hertz_mindlin_e0.5",
            0.5,
            Box::new(|| {
                (
                    vec![material("m", 380e9, 0.23, 4000.0, 0.5, 0.0, 0.0), rigid()],
                    laws(NormalLawKind::HertzMindlin, TangentialLawKind::None, true),
                    0.0025,
                    3.9,
                    true,
                )
            }),
        ),
        (
            "impact_walton_braun_e0.5",
            0.5,
            Box::new(|| {
                (
                    vec![material("m", 1e7, 0.3, 2500.0, 0.5, 0.0, 0.0)],
                    laws(
                        NormalLawKind::WaltonBraun { k_load_n_m: 1e4 },
                        TangentialLawKind::None,
                        true,
                    ),
                    0.005,
                    0.5,
                    false,
                )
            }),
        ),
    ];
    for (name, e, setup) in &impacts {
        for &b in &backends {
            for &s in &sweep.safeties {
                let (mats, l, r, v, wall) = setup();
                let dt = auto_dt(&impact_model(mats.clone(), l.clone(), r, v, wall), s);
                let (got, w) = timed(|| impact(mats.clone(), l.clone(), r, v, wall, dt, b));
                push(&mut rows, name, b, s, skin_of(b), rel(got.e, *e), w);
            }
        }
    }
    // elastic Hertz: F_max against the closed form (Chung–Ooi test 1, glass)
    for &b in &backends {
        for &s in &sweep.safeties {
            let mats = vec![material("glass", 48e9, 0.2, 2800.0, 1.0, 0.0, 0.0)];
            let l = laws(NormalLawKind::Hertz, TangentialLawKind::None, true);
            let (r, v) = (0.01, 10.0);
            let dt = auto_dt(&impact_model(mats.clone(), l.clone(), r, v, false), s);
            let (got, w) = timed(|| impact(mats.clone(), l.clone(), r, v, false, dt, b));
            let e_star = crate::contact::pair::effective_young(&mats[0], &mats[0]);
            let g = crate::contact::PairGeometry {
                r_eff: 0.5 * r,
                m_eff: 0.5 * sphere_mass(r, 2800.0),
                i_roll: 0.0,
                radii: (r, r),
            };
            let d = crate::contact::normal::hertz::max_overlap(e_star, &g, 2.0 * v);
            let f_ref = 4.0 / 3.0 * e_star * g.r_eff.sqrt() * d.powf(1.5);
            push(
                &mut rows,
                "impact_hertz_fmax",
                b,
                s,
                skin_of(b),
                rel(got.f_max, f_ref),
                w,
            );
        }
    }
    // Chung–Ooi test 4, sliding branch (θ = 45° > 32.5°): rebound spin
    for &b in &backends {
        for &s in &sweep.safeties {
            let ((w_y, _), w) = timed(|| oblique_impact(45.0, s, b));
            push(
                &mut rows,
                "chung_ooi_4_theta45_spin",
                b,
                s,
                skin_of(b),
                rel(w_y, oblique_reference(45.0).0),
                w,
            );
        }
    }
    // incline, rolling at 20°
    for &b in &backends {
        for &s in &sweep.safeties {
            let (a, w) = timed(|| incline_roll(20.0, s, b));
            let a_ref = 5.0 / 7.0 * 9.81 * 20f64.to_radians().sin();
            push(
                &mut rows,
                "incline_roll_20deg",
                b,
                s,
                skin_of(b),
                rel(a, a_ref),
                w,
            );
        }
    }
    if sweep.bulk_cases {
        let s_ref = 0.25 * sweep.safeties.iter().copied().fold(f64::INFINITY, f64::min);
        let p_ref = bed_base_pressure(0.3, s_ref, BackendKind::Kernel, None);
        let ke_ref = drum_kinetic_energy(0.6, s_ref, BackendKind::Kernel, None);
        for &b in &backends {
            for &s in &sweep.safeties {
                let (p, w) = timed(|| bed_base_pressure(0.3, s, b, None));
                push(
                    &mut rows,
                    "bed_base_pressure",
                    b,
                    s,
                    skin_of(b),
                    rel(p, p_ref),
                    w,
                );
                let (ke, w) = timed(|| drum_kinetic_energy(0.6, s, b, None));
                push(
                    &mut rows,
                    "drum_kinetic_energy",
                    b,
                    s,
                    skin_of(b),
                    rel(ke, ke_ref),
                    w,
                );
            }
        }
        for &k in &sweep.skins {
            let skin_bed = Some(k * 0.01);
            let (p, w) =
                timed(|| bed_base_pressure(0.3, DEFAULT_SAFETY, BackendKind::Kernel, skin_bed));
            push(
                &mut rows,
                "bed_base_pressure_skin",
                BackendKind::Kernel,
                DEFAULT_SAFETY,
                k,
                rel(p, p_ref),
                w,
            );
            let (ke, w) = timed(|| {
                drum_kinetic_energy(0.6, DEFAULT_SAFETY, BackendKind::Kernel, Some(k * 0.006))
            });
            push(
                &mut rows,
                "drum_kinetic_energy_skin",
                BackendKind::Kernel,
                DEFAULT_SAFETY,
                k,
                rel(ke, ke_ref),
                w,
            );
        }
    }
    rows
}

/// Write `accuracy.csv` into `dir`.
pub fn write_csv(rows: &[AccuracyRow], dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
    let mut out = String::from("case,backend,safety,skin_over_d,error,wall_s,default\n");
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{:e},{:e},{}",
            r.case, r.backend, r.safety, r.skin_over_d, r.error, r.wall_s, r.default
        );
    }
    write_atomic(&dir.join("accuracy.csv"), out.as_bytes())
}

/// Write `accuracy.png` into `dir`: error against wall time, log–log, one panel per case,
/// one series per backend (and knob), the default settings marked.
pub fn write_png(rows: &[AccuracyRow], dir: &Path) -> Result<(), crate::output::plot::PlotError> {
    use crate::output::plot::{Figure, Panel, Series, write_png};
    let mut cases: Vec<&str> = Vec::new();
    for r in rows {
        if !cases.contains(&r.case.as_str()) {
            cases.push(&r.case);
        }
    }
    let panels = cases
        .iter()
        .map(|case| {
            let mine: Vec<&AccuracyRow> = rows.iter().filter(|r| r.case == *case).collect();
            let mut names: Vec<&str> = mine.iter().map(|r| r.backend.as_str()).collect();
            names.sort_unstable();
            names.dedup();
            Panel {
                title: case.to_string(),
                x_label: "wall time (s)".into(),
                y_label: "relative error".into(),
                log_x: true,
                log_y: true,
                series: names
                    .iter()
                    .map(|b| Series {
                        label: b.to_string(),
                        points: {
                            let mut p: Vec<(f64, f64)> = mine
                                .iter()
                                .filter(|r| r.backend == *b)
                                .map(|r| (r.wall_s, r.error))
                                .collect();
                            p.sort_by(|a, b| a.0.total_cmp(&b.0));
                            p
                        },
                    })
                    .collect(),
                markers: mine
                    .iter()
                    .filter(|r| r.default)
                    .map(|r| (r.wall_s, r.error, format!("default ({})", r.backend)))
                    .collect(),
            }
        })
        .collect();
    let fig = Figure {
        title: "mixdem: error against run time".into(),
        panels,
        columns: 3,
        panel_size_px: (480, 360),
    };
    write_png(&fig, &dir.join("accuracy.png"))
}

/// Read back an `accuracy.csv` written by [`write_csv`] (to redraw its figure).
pub fn read_csv(path: &Path) -> Result<Vec<AccuracyRow>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| {
            let f: Vec<&str> = l.split(',').collect();
            let bad = || {
                format!(
                    "{}:{}: expected case,backend,safety,skin_over_d,error,wall_s,default",
                    path.display(),
                    n + 1
                )
            };
            if f.len() != 7 {
                return Err(bad());
            }
            let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
            Ok(AccuracyRow {
                case: f[0].into(),
                backend: f[1].into(),
                safety: num(f[2])?,
                skin_over_d: num(f[3])?,
                error: num(f[4])?,
                wall_s: num(f[5])?,
                default: f[6].trim() == "true",
            })
        })
        .collect()
}
