//! The band of a prediction: chains fitted to resamples of the particles (the bootstrap)
//! and the percentiles of what they predict.

use super::analyse::Options;
use super::chain::Chain;
use super::fit::{self, Step};
use super::predict::{Species, curve};
use crate::math::Rng;

/// Where a prediction starts: the species volumes per cell, the mean count, and the
/// sampling variance of the central chain at each step (a resample's own would differ in
/// the second order only).
pub(super) struct Start<'a> {
    pub s0: &'a Species,
    pub n_bar: f64,
    pub sampling: &'a [f64],
}

/// Curves of `o.bootstrap` chains over `nc` cells, each fitted to a resample of the
/// particles (with replacement; a particle drawn twice counts twice).
pub(super) fn bootstrap(
    o: &Options,
    nc: usize,
    steps: &[Step],
    volume: &[f64],
    start: &Start<'_>,
    horizon: usize,
) -> Vec<Vec<Option<f64>>> {
    let (s0, n_bar) = (start.s0, start.n_bar);
    let n = volume.len();
    let pairs = fit::Pairs::new(nc, steps);
    let mut rng = Rng::new(o.seed);
    (0..o.bootstrap)
        .map(|_| {
            let mut w = vec![0.0; n];
            for _ in 0..n {
                let p = ((rng.uniform() * n as f64) as usize).min(n - 1);
                w[p] += volume[p];
            }
            let c = Chain::from_counts(&pairs.counts(&w));
            curve(&c, s0, n_bar, &start.sampling[..=horizon])
        })
        .collect()
}

/// The 5th and 95th percentiles of the values that exist (a missing one counts as later
/// than all: the band's top is None when over 5% of the resamples never mix).
pub(super) fn percentile_pair(v: &[Option<f64>]) -> (Option<f64>, Option<f64>) {
    if v.is_empty() {
        return (None, None);
    }
    let mut s: Vec<f64> = v.iter().map(|x| x.unwrap_or(f64::INFINITY)).collect();
    s.sort_by(f64::total_cmp);
    let q = |f: f64| Some(s[((s.len() - 1) as f64 * f).round() as usize]).filter(|x| x.is_finite());
    (q(0.05), q(0.95))
}
