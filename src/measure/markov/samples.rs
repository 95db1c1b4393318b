//! Which samples start a transition, and a chain fitted from their moves: a fit window,
//! and in the vessel frame with a lag of whole periods only the samples at the
//! reference's phase of the turn.

use std::collections::HashMap;
use std::ops::Range;

use super::chain::Chain;
use super::fit::{self, Step};
use super::track::Track;

/// Samples whose times lie in [from, to] (within a hundredth of an interval).
pub(super) fn window(track: &Track, from: f64, to: f64, dt: f64) -> Range<usize> {
    let tol = 0.01 * dt;
    let lo = track.times.partition_point(|&t| t < from - tol);
    let hi = track.times.partition_point(|&t| t <= to + tol);
    lo..hi.max(lo)
}

/// A start sample of a vessel-frame transition must lie within this fraction of a period
/// of the reference's phase when the lag is a whole number of periods: the bed then sits
/// in the same place in the vessel at both ends (±18° of turn changes its shape little,
/// and gives 11 start samples a period at 50 outputs a period).
pub const PHASE_BAND: f64 = 0.05;

/// The labelled samples and which of them may start a transition.
pub(super) struct Data<'a> {
    /// Cube of every particle at every sample.
    pub keys: &'a [u64],
    /// Particles.
    pub n: usize,
    /// Sample times (s).
    pub times: &'a [f64],
    /// (reference time, period) (s) when starts keep to the reference's phase.
    pub phase: Option<(f64, f64)>,
}

impl Data<'_> {
    /// The lag's start samples inside `w` (at the reference's phase, if kept to it).
    pub(super) fn starts(&self, w: &Range<usize>, lag: usize) -> Vec<usize> {
        let all = w.start..w.end.saturating_sub(lag).max(w.start);
        all.filter(|&k| {
            self.phase.is_none_or(|(t0, period)| {
                let turns = (self.times[k] - t0) / period;
                (turns - turns.round()).abs() <= PHASE_BAND
            })
        })
        .collect()
    }

    /// The moves over `lag` from the starts in `w`.
    pub(super) fn moves(&self, w: &Range<usize>, lag: usize) -> Vec<fit::Move> {
        fit::moves(self.keys, self.n, self.starts(w, lag), lag)
    }
}

/// A chain fitted over one lag and window.
pub(super) struct Fitted {
    pub chain: Chain,
    /// Its weighted counts.
    pub counts: Vec<Vec<(u32, f64)>>,
    /// The moves between kept cells it counts.
    pub steps: Vec<Step>,
    /// The weight share of moves from kept cells that left them.
    pub lost: f64,
}

/// A chain at `lag` over window `w` on the kept cells, with particle weights `weight`.
pub(super) fn chain_at(
    d: &Data<'_>,
    w: &Range<usize>,
    lag: usize,
    index: &HashMap<u64, u32>,
    weight: &[f64],
) -> Option<Fitted> {
    let starts = d.starts(w, lag);
    if starts.is_empty() {
        return None;
    }
    let mv = fit::moves(d.keys, d.n, starts, lag);
    let (steps, lost) = fit::kept_steps(&mv, index, weight);
    let counts = fit::counts(index.len(), &steps, weight);
    Some(Fitted {
        chain: Chain::from_counts(&counts),
        counts,
        steps,
        lost,
    })
}
