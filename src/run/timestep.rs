//! Choosing the run's time step from the model (see `dynamics::timestep` for the limits),
//! and refusing one that cannot make a run: not a positive finite number, or so small that
//! the run would never end.

use crate::contact::PairTable;
use crate::dynamics::timestep::{Limits, limits};
use crate::model::{Model, TimeStepChoice};

/// The most steps a run may take, settle phase included. At the fastest rates this code
/// reaches (about 1e7 grain-steps per second), 1e10 steps of even a single grain take
/// over 15 minutes, and of a 1000-grain bed several months: a larger count only comes from
/// a parameter off by orders of magnitude (a modulus or speed of 1e200, a dt of 1e-20 s),
/// and such a run would never end.
pub const MAX_STEPS: f64 = 1e10;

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

/// A time step that cannot make a run: not finite and positive, or needing more than
/// [`MAX_STEPS`] steps.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {problem}. Fix: {fix}")]
pub struct UnusableTimeStep {
    /// The scenario parameter that sets dt (`materials[0].young_pa`, `contact.normal.c`,
    /// `run.dt_s`, ...).
    pub field: String,
    /// What is wrong, with the numbers.
    pub problem: String,
    /// What to change.
    pub fix: String,
}

/// Why no time step could be chosen.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeStepError {
    /// A fixed dt above the stability bound.
    #[error(transparent)]
    Unstable(#[from] UnstableTimeStep),
    /// A dt that cannot make a run.
    #[error(transparent)]
    Unusable(#[from] UnusableTimeStep),
}

/// A number for messages: plain when moderate, else in e-notation with 4 digits.
fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{v}")
    }
}

/// Choose dt for `model`; refuse a fixed dt above the stability bound unless
/// `allow_unstable`, and any dt that cannot make the run of `model` (see [`check_steps`]).
pub fn choose(
    model: &Model,
    laws: &PairTable,
    allow_unstable: bool,
) -> Result<TimeStep, TimeStepError> {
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
                }
                .into());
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
    let ts = TimeStep {
        dt_over_stability: ts.dt_s / lim.stability_s,
        ..ts
    };
    check_steps(
        model,
        &ts,
        model.control.settle_s + model.control.duration_s,
        None,
    )?;
    Ok(ts)
}

/// Refuse `ts` for a run of `total_s` seconds of `model` if dt is not finite and positive
/// or the run would take more than [`MAX_STEPS`] steps; the error names the parameter
/// that sets dt, or `--duration` when `duration` (its value) replaced the scenario's.
pub fn check_steps(
    model: &Model,
    ts: &TimeStep,
    total_s: f64,
    duration: Option<f64>,
) -> Result<(), UnusableTimeStep> {
    let dt = ts.dt_s;
    let steps = total_s / dt;
    let usable = dt.is_finite() && dt > 0.0;
    if usable && steps <= MAX_STEPS {
        return Ok(());
    }
    if let Some(d) = duration
        && usable
    {
        return Err(UnusableTimeStep {
            field: format!("--duration {}", num(d)),
            problem: format!(
                "with dt = {} s the run takes {} steps, more than the {} a run can take",
                num(dt),
                num(steps),
                num(MAX_STEPS)
            ),
            fix: format!(
                "give a duration of at most {} s",
                num(MAX_STEPS * dt - model.control.settle_s)
            ),
        });
    }
    let (field, fix, what) = if ts.how == "fixed" {
        (
            "run.dt_s".to_string(),
            "use a larger dt_s, or \"auto\"".to_string(),
            "the fixed time step".to_string(),
        )
    } else {
        let by = ts.limits.min_by();
        let (field, fix) = by.field_and_fix(model);
        (
            field,
            fix,
            format!("the automatic time step (limited by {by})"),
        )
    };
    let fix = if usable {
        format!(
            "shorten the run (settle_s + duration_s) to at most {} s, or {fix}",
            num(MAX_STEPS * dt)
        )
    } else {
        fix
    };
    let problem = if usable {
        format!(
            "{what} is {} s, so the {} s of the run (settle_s + duration_s) take {} steps, \
             more than the {} a run can take",
            num(dt),
            num(total_s),
            num(steps),
            num(MAX_STEPS)
        )
    } else {
        format!("{what} comes out as {} s, not a positive number", num(dt))
    };
    Err(UnusableTimeStep {
        field,
        problem,
        fix,
    })
}
