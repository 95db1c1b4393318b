//! The lab frame's default lag: whole turns of a turning wall where the window holds
//! two, else from the implied timescales.

use std::collections::HashMap;
use std::ops::Range;

use super::checks;
use super::fit::{self, MIN_TRANSITIONS};
use super::samples::{Data, chain_at};
use super::track::Track;

/// The lab frame's default lag: the smallest of 1, 2, 3, 4, 6, 8, 12, … samples whose
/// implied timescale is within 10% of the one at twice the lag (it has levelled off);
/// the largest tried if none is (the checks then say so).
pub(super) fn choose_lag(track: &Track, d: &Data<'_>, w: &Range<usize>) -> usize {
    let dt = track.interval().unwrap_or(1.0);
    let mut lags = vec![1usize, 2, 3, 4];
    while let Some(&l) = lags.last() {
        let next = if l % 3 == 0 { l / 3 * 4 } else { l / 2 * 3 };
        if 4 * next > w.len() {
            break;
        }
        lags.push(next);
    }
    let at = |lag: usize| -> Option<f64> {
        let kept = fit::select(&d.moves(w, lag), MIN_TRANSITIONS);
        if kept.len() < 2 {
            return None;
        }
        let index = fit::index_of(&kept);
        let f = chain_at(d, w, lag, &index, &track.volume)?;
        Some(checks::implied_timescale(&f.chain, lag as f64 * dt))
    };
    // each lag's timescale once (the one at 2l is needed again as l grows)
    let mut seen: HashMap<usize, Option<f64>> = HashMap::new();
    let mut ts = |l: usize| *seen.entry(l).or_insert_with(|| at(l));
    let mut best = 1;
    for &l in &lags {
        if 2 * l > w.len() {
            break;
        }
        best = l;
        if let (Some(a), Some(b)) = (ts(l), ts(2 * l))
            && (b / a - 1.0).abs() <= 0.1
        {
            return l;
        }
    }
    best
}

/// The lab frame's default lag where a wall turns, in turns of it: the most whole turns
/// m with two lags of m turns inside a window of `window_s` (so the Chapman–Kolmogorov
/// test at k = 2 can be made); 0 when not even one fits (the implied timescales then
/// choose). A lag of whole turns brings the part of the bed that turns with the wall back
/// to where it was, so the chain keeps only what the turn did not undo (the mixing); its
/// numerical diffusion along streamlines falls with the lag (docs/markov.md, measured on
/// the drum: 18% early at 1.28 s, within 1% at one turn, 2 s).
pub(super) fn whole_turns(period_s: f64, window_s: f64) -> usize {
    if !(period_s > 0.0 && window_s.is_finite()) {
        return 0;
    }
    // the samples' spacing rounds: a window short of two lags by under 0.1% still holds them
    (window_s / (2.0 * period_s) * (1.0 + 1e-3))
        .floor()
        .max(0.0) as usize
}

/// The time a window of samples spans (s).
pub(super) fn span(w: &Range<usize>, dt: f64) -> f64 {
    w.len().saturating_sub(1) as f64 * dt
}

#[cfg(test)]
mod tests {
    use super::whole_turns;

    #[test]
    fn whole_turns_are_the_most_that_two_lags_fit_in_the_window() {
        assert_eq!(whole_turns(2.0, 6.0), 1);
        assert_eq!(whole_turns(1.0, 4.0), 2);
        // a window a sample's rounding short of two lags still holds them
        assert_eq!(whole_turns(1.0, 3.999_96), 2);
        assert_eq!(whole_turns(2.0, 3.9), 0);
        assert_eq!(whole_turns(0.0, 3.9), 0);
        assert_eq!(whole_turns(1.0, f64::INFINITY), 0);
    }
}
