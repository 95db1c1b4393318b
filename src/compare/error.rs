//! Why a comparison could not be made, and the step limit of a run's duration.

use std::path::PathBuf;

use super::external::ExternalError;
use crate::run::timestep::TimeStepError;

/// Most steps a duration may ask for: 10⁹ steps are days of computing even for a bed of
/// a thousand grains at 0.1 µs per particle-step (`bench speed`'s figures); a duration
/// asking more is a unit slip (ms given as s) or a time step far too small for it.
pub const MAX_STEPS: f64 = 1e9;

/// Why a comparison (or an export's run length) was refused: all bad input.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// The time step is above the stability limit.
    #[error(transparent)]
    TimeStep(#[from] TimeStepError),
    /// A duration that is not a positive number of seconds.
    #[error("--duration {0}: give a positive, finite number of seconds")]
    Duration(f64),
    /// The run would take more steps than [`MAX_STEPS`].
    #[error(
        "{total_s} s of simulated time at dt = {dt_s:e} s is {steps:.3e} steps, above the limit of {MAX_STEPS:e}: \
         give a shorter --duration (or run.duration_s / run.settle_s)"
    )]
    TooManySteps {
        /// Simulated time asked for (s), settle phase included.
        total_s: f64,
        /// The time step (s).
        dt_s: f64,
        /// The steps it needs.
        steps: f64,
    },
    /// The other run's output could not be read.
    #[error(transparent)]
    External(#[from] ExternalError),
    /// The other run's frame holds another number of grains.
    #[error(
        "{path}: the other run has {theirs} grains, this scenario {ours}: compare against the output of the same scenario"
    )]
    GrainCount {
        /// The frame file.
        path: PathBuf,
        /// Grains in the frame.
        theirs: usize,
        /// Grains in the scenario.
        ours: usize,
    },
}

/// Check a `--duration` flag: None or a positive, finite number of seconds.
pub fn check_duration(duration_s: Option<f64>) -> Result<(), CompareError> {
    match duration_s {
        Some(d) if !(d.is_finite() && d > 0.0) => Err(CompareError::Duration(d)),
        _ => Ok(()),
    }
}

/// The steps of `total_s` simulated seconds at `dt_s` (rounded up), at most
/// [`MAX_STEPS`].
pub fn steps_for(total_s: f64, dt_s: f64) -> Result<u64, CompareError> {
    let steps = (total_s / dt_s).ceil();
    if !(steps.is_finite() && steps <= MAX_STEPS) {
        return Err(CompareError::TooManySteps {
            total_s,
            dt_s,
            steps,
        });
    }
    Ok(steps.max(0.0) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{CompareRow, Tolerances, finish};

    #[test]
    fn durations_and_step_counts_out_of_range_are_refused() {
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(check_duration(Some(d)).is_err(), "{d}");
        }
        assert!(check_duration(Some(0.1)).is_ok() && check_duration(None).is_ok());
        assert_eq!(steps_for(1e-3, 1e-5).unwrap(), 100);
        assert!(steps_for(1e6, 1e-5).is_err());
        assert!(steps_for(f64::INFINITY, 1e-5).is_err());
    }

    /// A statistic neither run can measure is not a failure and prints no NaN; one that
    /// only one run measures fails and says which.
    #[test]
    fn unmeasured_statistics_print_defined_figures() {
        let row = |p: [f64; 2]| CompareRow {
            packing: p,
            ..CompareRow::default()
        };
        let names = ["a".to_string(), "b".to_string()];
        let r = finish(
            names.clone(),
            Tolerances::default(),
            0.0,
            vec![row([f64::NAN; 2])],
        );
        let v = r.verdict();
        assert!(
            r.pass && !v.contains("NaN") && v.contains("packing fraction: n/a"),
            "{v}"
        );
        let r = finish(
            names,
            Tolerances::default(),
            0.0,
            vec![row([0.6, f64::NAN])],
        );
        let v = r.verdict();
        assert!(!r.pass && !v.contains("NaN") && !v.contains("inf"), "{v}");
        assert!(
            v.contains("measured in one run only (a: 0.6000, b: not measurable"),
            "{v}"
        );
    }
}
