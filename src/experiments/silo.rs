//! Silo discharge in the validation suite (`mixdem validate --silo`): the peer sweep's
//! μ = 0.1 case (`compare/silo/silo_template.json`: the paper's flat-bottomed silo, H =
//! 0.5 m of fill poured into D = 0.3 m, d = 16 mm, E = 2.16 MPa, e = 0.5, μ_s = μ_d = 0.1,
//! the orifice opening at 1 s) at D0 = 0.10, 0.12 and 0.14 m, each measured as
//! `mixdem beverloo` does (the steady rate from 0.3 s after the opening to the end), against
//! LIGGGHTS 3.8 on the same case (`compare/silo/run.sh peer`): every W within 5% and the
//! fitted k (C = 0.58) within 0.1. A run takes minutes (about 3 on one core for the kernel),
//! so the case is asked for with `--silo`.

use std::path::Path;

use crate::measure::beverloo::{self, C_PAPER};
use crate::model::Model;
use crate::run::BackendKind;

use super::build::{auto_dt, sim};

/// The sweep's scenario template (`MU_S`, `MU_D`, `R0` to fill in).
const TEMPLATE: &str = include_str!("../../compare/silo/silo_template.json");

/// LIGGGHTS 3.8 on the μ = 0.1 case (`compare/silo.csv`): (D0 m, W kg/s).
pub const LIGGGHTS_W: [(f64, f64); 3] = [(0.10, 5.819), (0.12, 10.303), (0.14, 16.109)];

/// LIGGGHTS 3.8's fitted k at C = 0.58 on the same runs.
pub const LIGGGHTS_K: f64 = 2.043;

/// The μ = 0.1 silo with an orifice of diameter `d0_m`.
pub fn silo_model(d0_m: f64) -> Model {
    let text = TEMPLATE
        .replace("MU_S", "0.1")
        .replace("MU_D", "0.1")
        .replace("R0", &format!("{}", 0.5 * d0_m));
    crate::scenario::load_str(&text, Path::new("compare/silo/silo_template.json"))
        .expect("the sweep's template is a valid scenario")
}

/// The steady discharge rate of [`silo_model`] on `backend` (kg/s), and the grains'
/// density and mean diameter.
pub fn discharge(d0_m: f64, backend: BackendKind) -> (beverloo::Rate, f64, f64) {
    let m = silo_model(d0_m);
    let ctl = &m.control;
    let safety = match ctl.dt {
        crate::model::TimeStepChoice::Auto { safety } => safety,
        crate::model::TimeStepChoice::Fixed { .. } => unreachable!("the template's dt is auto"),
    };
    let dt = auto_dt(&m, safety);
    let sink = ctl.sink_below_z_m.expect("the template has a sink");
    let mut s = sim(&m, backend, dt, None, None);
    let every = (ctl.output_interval_s / dt).round().max(1.0) as u64;
    let mut curve = vec![(0.0, 0.0)];
    let mut removed_kg = 0.0;
    while s.state.time < ctl.duration_s {
        for _ in 0..every.div_ceil(10) {
            s.advance(10, None);
            removed_kg += s.state.remove_below(sink);
        }
        curve.push((s.state.time, removed_kg));
    }
    let opens = m
        .walls
        .iter()
        .find_map(|w| match w.shape {
            crate::model::WallShape::Cylinder {
                orifice_opens_at_s, ..
            } => Some(orifice_opens_at_s),
            _ => None,
        })
        .expect("the template's silo is a cylinder");
    let rate = beverloo::steady_rate(&curve, opens + 0.3, ctl.duration_s)
        .expect("outputs every 0.02 s over 0.9 s");
    let g = &m.grains;
    let d = 2.0 * g.radius.iter().sum::<f64>() / g.len() as f64;
    (rate, m.materials[0].density_kg_m3, d)
}

/// k at C = 0.58 of `runs` ((D0, W)), as `mixdem beverloo` fits it.
pub fn k_of(runs: &[(f64, f64)], rho: f64, d: f64) -> f64 {
    beverloo::fit_k(C_PAPER, runs, rho, d).unwrap_or(f64::NAN)
}
