//! The lab frame's default lag, from the implied timescales.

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
