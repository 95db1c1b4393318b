//! The model's self-checks, reported with it (the honesty of a Markov model, as the
//! stability guard is the DEM's):
//! - **Chapman–Kolmogorov**: P estimated at lag kτ against P(τ)^k, k = 2…4, as the
//!   stationary-weighted total-variation distance of their rows and as the largest
//!   difference of the Lacey curves they predict from the same start;
//! - **implied timescales** −mτ/ln|λ₂(P(mτ))| against the lag: for a Markov process they
//!   do not depend on it; rising with the lag is the mark of a lag or cells too small
//!   for the flow's memory (numerical diffusion);
//! - **stationarity**: P of the first and of the second half of the fit window predict
//!   the same curve.
//!
//! A curve difference above [`MAX_DELTA_M`] or timescales more than [`MAX_TIMESCALE_DRIFT`]
//! apart fails a check: the first is the accuracy asked of a prediction (the RMS
//! difference from a DEM curve it is meant to replace), the second a drift far beyond
//! what a Markovian chain shows from its counts (the conveyor of `tests/markov.rs`
//! sampled at its own lag: 0.2% over four lags; at a quarter of it, a factor of 4).

use super::chain::Chain;
use super::predict::{Species, lacey_expected};

/// Largest Lacey difference between two predictions a check passes with.
pub const MAX_DELTA_M: f64 = 0.05;
/// Largest relative change of the implied timescale over the lags tested.
pub const MAX_TIMESCALE_DRIFT: f64 = 0.1;

/// One Chapman–Kolmogorov comparison.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CkTest {
    /// The lag multiple k.
    pub k: usize,
    /// Σ_i π_i ½ Σ_j |P(kτ)_ij − (P(τ)^k)_ij|.
    pub tv_distance: f64,
    /// max_t |M from P(kτ) − M from P(τ)^k| over the horizon.
    pub delta_m: f64,
    /// delta_m ≤ [`MAX_DELTA_M`].
    pub pass: bool,
}

/// The implied timescale at one lag.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Timescale {
    /// Lag (s).
    pub lag_s: f64,
    /// −lag / ln|λ₂| (s).
    pub timescale_s: f64,
}

/// Every check's outcome.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Checks {
    /// Chapman–Kolmogorov, for the lag multiples the window allows.
    pub chapman_kolmogorov: Vec<CkTest>,
    /// Implied timescales at τ, 2τ, … .
    pub implied_timescales: Vec<Timescale>,
    /// Whether they level off (within [`MAX_TIMESCALE_DRIFT`] of the one at τ); None with
    /// fewer than two lags.
    pub timescales_level_off: Option<bool>,
    /// max_t |M| difference between the halves' predictions; None when a half is too
    /// short for one lag.
    pub stationarity_delta_m: Option<f64>,
    /// stationarity_delta_m ≤ [`MAX_DELTA_M`].
    pub stationarity_pass: Option<bool>,
}

impl Checks {
    /// A sentence for every failed or untestable check.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let failed: Vec<String> = self
            .chapman_kolmogorov
            .iter()
            .filter(|c| !c.pass)
            .map(|c| format!("k = {} (ΔM = {:.3})", c.k, c.delta_m))
            .collect();
        if !failed.is_empty() {
            w.push(format!(
                "Chapman–Kolmogorov test failed at {}: the chain is not Markovian at this lag and cell size (try a longer tau_s or smaller cells)",
                failed.join(", ")
            ));
        }
        if self.chapman_kolmogorov.is_empty() {
            w.push("Chapman–Kolmogorov test not done: the fit window is shorter than 2 tau".into());
        }
        if self.timescales_level_off == Some(false) {
            w.push("implied timescales do not level off with the lag: tau_s is too short for the flow's memory (numerical diffusion)".into());
        }
        if self.stationarity_pass == Some(false) {
            w.push(format!(
                "the two halves of the fit window give different chains (ΔM = {:.3}): the flow is not yet steady (periodic) there; fit later or longer",
                self.stationarity_delta_m.unwrap_or(f64::NAN)
            ));
        }
        w
    }
}

/// max over m of |M(s0 A^m) − M(s0 B^{k m})| for m·(one step of A) within `steps_a`.
pub fn delta_m(a: &Chain, b: &Chain, k: usize, s0: &Species, n_bar: f64, steps_a: usize) -> f64 {
    let (mut sa, mut sb) = (s0.clone(), s0.clone());
    let mut worst: f64 = 0.0;
    for _ in 0..steps_a {
        sa = sa.step(a);
        for _ in 0..k {
            sb = sb.step(b);
        }
        if let (Some(x), Some(y)) = (lacey_expected(&sa, n_bar), lacey_expected(&sb, n_bar)) {
            worst = worst.max((x - y).abs());
        }
    }
    worst
}

/// Σ_i π_i ½ Σ_j |A_ij − (B^k)_ij|.
pub fn tv_distance(a: &Chain, b: &Chain, k: usize, pi: &[f64]) -> f64 {
    let n = a.len();
    let mut sum = 0.0;
    for (i, &w) in pi.iter().enumerate() {
        if w == 0.0 {
            continue;
        }
        let mut row = b.row_power(i, k);
        for e in a.start[i]..a.start[i + 1] {
            row[a.col[e] as usize] -= a.p[e];
        }
        debug_assert_eq!(row.len(), n);
        sum += w * 0.5 * row.iter().map(|x| x.abs()).sum::<f64>();
    }
    sum
}

/// −lag / ln|λ₂| (s); infinite for |λ₂| = 1 and 0 for |λ₂| = 0.
pub fn implied_timescale(chain: &Chain, lag_s: f64) -> f64 {
    let l = chain.lambda2();
    if l >= 1.0 {
        f64::INFINITY
    } else if l <= 0.0 {
        0.0
    } else {
        -lag_s / l.ln()
    }
}

/// Whether timescales level off: each within [`MAX_TIMESCALE_DRIFT`] of the first.
pub fn level_off(ts: &[Timescale]) -> Option<bool> {
    let first = ts.first()?.timescale_s;
    (ts.len() >= 2).then(|| {
        ts.iter()
            .all(|t| (t.timescale_s / first - 1.0).abs() <= MAX_TIMESCALE_DRIFT)
    })
}
