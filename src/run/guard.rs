//! The stability guard: stops a run whose state has stopped being physical.

use crate::dynamics::{GrainState, StepStats};

/// Largest overlap, as a fraction of the smaller diameter of the pair, accepted before the
/// run is declared unstable. Physical DEM overlaps are ≲ 1% of a diameter; 10% means the
/// contacts are far too soft or dt far too large, and results are no longer meaningful.
pub const MAX_OVERLAP_OVER_D: f64 = 0.1;

/// Why a run was stopped.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Instability {
    /// What went wrong, for the user.
    pub cause: String,
    /// Step at which it was detected.
    pub step: u64,
    /// Time (s).
    pub time_s: f64,
    /// Grains involved (first few).
    pub grains: Vec<usize>,
}

/// Check the state after a step.
pub fn check(s: &GrainState, stats: &StepStats, dt: f64, stability_s: f64) -> Option<Instability> {
    let bad: Vec<usize> = (0..s.len())
        .filter(|&i| !(s.x[i].is_finite() && s.v[i].is_finite() && s.w[i].is_finite()))
        .take(5)
        .collect();
    let hint = format!(
        "dt = {dt:e} s is {:.2}× the stability limit {stability_s:e} s; use a smaller dt_s or \"auto\"",
        dt / stability_s
    );
    if !bad.is_empty() {
        return Some(Instability {
            cause: format!("non-finite position or velocity of grain(s) {bad:?}; {hint}"),
            step: s.step,
            time_s: s.time,
            grains: bad,
        });
    }
    if stats.max_overlap_over_d > MAX_OVERLAP_OVER_D {
        return Some(Instability {
            cause: format!(
                "overlap reached {:.1}% of a grain diameter (limit {:.0}%); {hint}",
                100.0 * stats.max_overlap_over_d,
                100.0 * MAX_OVERLAP_OVER_D
            ),
            step: s.step,
            time_s: s.time,
            grains: Vec::new(),
        });
    }
    None
}
