//! Choosing the run's time step from the model (see `dynamics::timestep` for the limits).

use crate::contact::PairTable;
use crate::dynamics::timestep::{Limits, limits};
use crate::model::{Model, TimeStepChoice};

/// The chosen time step and how.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TimeStep {
    /// Time step (s).
    pub dt_s: f64,
    /// "auto" or "fixed".
    pub how: &'static str,
    /// Safety factor applied (auto only).
    pub safety: Option<f64>,
    /// The limits of the model.
    pub limits: Limits,
    /// dt over the velocity Verlet stability bound.
    pub dt_over_stability: f64,
}

/// A fixed dt above the stability bound, refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "run.dt_s = {dt:e} s is above the stability limit {limit:e} s of the stiffest contact (velocity Verlet needs dt < 2/ω); \
     the run would blow up. Fix: use dt_s ≤ {suggest:e} (or \"auto\"), or pass --allow-unstable to run it anyway"
)]
pub struct UnstableTimeStep {
    /// The requested dt (s).
    pub dt: f64,
    /// The stability bound (s).
    pub limit: f64,
    /// A suggested dt: the automatic one.
    pub suggest: f64,
}

/// Choose dt for `model`; refuse a fixed dt above the stability bound unless `allow_unstable`.
pub fn choose(
    model: &Model,
    laws: &PairTable,
    allow_unstable: bool,
) -> Result<TimeStep, UnstableTimeStep> {
    let lim = limits(model, laws);
    let auto = |safety: f64| safety * lim.min();
    let ts = match model.control.dt {
        TimeStepChoice::Auto { safety } => TimeStep {
            dt_s: auto(safety),
            how: "auto",
            safety: Some(safety),
            limits: lim,
            dt_over_stability: 0.0,
        },
        TimeStepChoice::Fixed { dt_s } => {
            if dt_s > lim.stability_s && !allow_unstable {
                return Err(UnstableTimeStep {
                    dt: dt_s,
                    limit: lim.stability_s,
                    suggest: auto(crate::dynamics::timestep::DEFAULT_SAFETY),
                });
            }
            TimeStep {
                dt_s,
                how: "fixed",
                safety: None,
                limits: lim,
                dt_over_stability: 0.0,
            }
        }
    };
    Ok(TimeStep {
        dt_over_stability: ts.dt_s / lim.stability_s,
        ..ts
    })
}
