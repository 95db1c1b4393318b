//! Fit, predict and check in one call: what a run does at its end and what
//! `mixdem markov RUN_DIR` does again from a recorded track.

use super::band::{Start, bootstrap, percentile_pair};
use super::cells::{Frame, Grid, label};
use super::chain::Chain;
use super::checks::{self, Checks, CkTest, Timescale};
use super::fit::{self, MIN_TRANSITIONS};
use super::lag::{choose_lag, span, whole_turns};
use super::predict::{Species, crossing, lacey_sampled, mean_count, sampling_variance};
use super::samples::{Data, Fitted, chain_at, window};
use super::track::Track;

/// What to fit and predict (kept as JSON in a track's info block, so that a refit starts
/// from the run's settings).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Options {
    /// The frame of the cells.
    pub frame: Frame,
    /// Cell side (m).
    pub cell_m: f64,
    /// Lag (s); None: one vessel period in the vessel frame; in the lab frame the most
    /// whole turns of the turning wall that two lags fit in the window ([`whole_turns`]),
    /// else from the implied timescales.
    pub tau_s: Option<f64>,
    /// The turning wall's period (s), for the default lag.
    pub period_s: Option<f64>,
    /// Fit window (s); None: the whole track from the reference time.
    pub fit_s: Option<(f64, f64)>,
    /// Predict until this time (s); None: twice the predicted mixing time, at least the
    /// track's end, at most one hour after the reference time.
    pub until_s: Option<f64>,
    /// Mixing threshold of Lacey's index.
    pub threshold: f64,
    /// The reference time (s): the prediction starts from the DEM's state there.
    pub t_ref: f64,
    /// Bootstrap resamples of the particles for the band.
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    pub seed: u64,
}

/// Bootstrap resamples by default: the band's 5th and 95th percentiles from 40 curves.
pub const BOOTSTRAP: usize = 40;
/// The longest default prediction (s after the reference time).
pub const MAX_UNTIL_S: f64 = 3600.0;

/// Why a model could not be fitted.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MarkovError {
    /// Too few samples.
    #[error("the track has {0} samples; a fit needs at least 3, regularly spaced")]
    TooFewSamples(usize),
    /// A bad option.
    #[error("{field} = {value}: {why}; {fix}")]
    Option {
        /// The option.
        field: &'static str,
        /// Its value, as given.
        value: String,
        /// What is wrong.
        why: String,
        /// What to do.
        fix: String,
    },
    /// No cell is left often enough.
    #[error(
        "no cell is left at least {MIN_TRANSITIONS} times in the fit window ({moves} moves over {from_s} to {to_s} s); use a longer window or larger cells"
    )]
    NoCells {
        /// Moves counted.
        moves: usize,
        /// Window start (s).
        from_s: f64,
        /// Window end (s).
        to_s: f64,
    },
}

/// One row of the predicted curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Time (s).
    pub t_s: f64,
    /// Predicted index.
    pub predicted: Option<f64>,
    /// Band: the bootstrap's 5th and 95th percentiles.
    pub low: Option<f64>,
    /// See `low`.
    pub high: Option<f64>,
    /// The DEM's index on the same cells, where the track has a sample.
    pub dem: Option<f64>,
}

/// A fitted chain and what it predicts.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The options, defaults filled in.
    pub frame: Frame,
    /// Cell side (m).
    pub cell_m: f64,
    /// The lag (s) and in samples.
    pub tau_s: f64,
    /// Lag in samples.
    pub lag: usize,
    /// How the lag was chosen.
    pub tau_from: &'static str,
    /// Whether transitions start only at the reference's phase of the vessel's turn.
    pub same_phase: bool,
    /// The fit window (s).
    pub fit_s: (f64, f64),
    /// The grid and the kept cubes (cell i is cube `kept[i]`).
    pub grid: Grid,
    /// See `grid`.
    pub kept: Vec<u64>,
    /// Each kept cell's occupancy: the mean volume in it over the window's samples (m³).
    pub occupancy: Vec<f64>,
    /// The chain.
    pub chain: Chain,
    /// Weighted counts of the chain (rows as in `Chain::from_counts`).
    pub counts: Vec<Vec<(u32, f64)>>,
    /// The weight share of the window's moves from a kept cell that left the kept set.
    pub lost_share: f64,
    /// The share of the particles' volume at the reference time inside kept cells.
    pub coverage: f64,
    /// |λ₂| and −τ/ln|λ₂| (s).
    pub lambda2: f64,
    /// See `lambda2`.
    pub timescale_s: f64,
    /// The predicted curve from the reference time.
    pub rows: Vec<Row>,
    /// Predicted mixing time (s, absolute) and its band.
    pub mixing_time_s: Option<f64>,
    /// See `mixing_time_s`.
    pub mixing_time_band_s: (Option<f64>, Option<f64>),
    /// The DEM's mixing time on the same cells (first sample from which it stays at or
    /// above the threshold).
    pub mixing_time_dem_s: Option<f64>,
    /// RMS of predicted − DEM over the rows where both exist.
    pub rms_vs_dem: Option<f64>,
    /// Self-checks.
    pub checks: Checks,
    /// Warnings (failed checks, a band that is too wide, …).
    pub warnings: Vec<String>,
    /// Where the time went.
    pub timing: Timing,
}

fn bad(field: &'static str, value: f64, why: &str, fix: &str) -> MarkovError {
    MarkovError::Option {
        field,
        value: format!("{value}"),
        why: why.into(),
        fix: fix.into(),
    }
}

/// Whether `x` is a number above `min`.
fn above(x: f64, min: f64) -> bool {
    x.partial_cmp(&min) == Some(std::cmp::Ordering::Greater)
}

/// Fit the chain to `track` and predict from its reference state.
pub fn analyse(track: &Track, o: &Options) -> Result<Analysis, MarkovError> {
    let (n, m) = (track.len(), track.samples());
    let dt = match track.interval() {
        Some(dt) if m >= 3 && dt > 0.0 => dt,
        _ => return Err(MarkovError::TooFewSamples(m)),
    };
    if !(o.cell_m > 0.0 && o.cell_m.is_finite()) {
        return Err(bad(
            "cell_m",
            o.cell_m,
            "not a positive length",
            "give the cell side in m",
        ));
    }
    let t_end = track.times[m - 1];
    let (from, to) = o.fit_s.unwrap_or((o.t_ref, t_end));
    if !above(to, from) || to < track.times[0] {
        return Err(bad(
            "fit_window_s",
            to,
            "the window is empty or before the track",
            "give [from, to] with from < to inside the run",
        ));
    }
    let w = window(track, from, to, dt);
    let clock = std::time::Instant::now();
    let (grid, keys) = label(track, o.frame, o.cell_m);
    // the lag
    let turns = o.period_s.map_or(0, |p| whole_turns(p, span(&w, dt)));
    let (lag, tau_from) = match (o.tau_s, o.frame, o.period_s) {
        (Some(t), _, _) => {
            if !above(t, 0.0) {
                return Err(bad("tau_s", t, "not a positive time", "give the lag in s"));
            }
            ((t / dt).round().max(1.0) as usize, "given")
        }
        (None, Frame::Vessel, Some(p)) => ((p / dt).round().max(1.0) as usize, "one vessel period"),
        (None, Frame::Lab, Some(p)) if turns > 0 => (
            ((turns as f64 * p) / dt).round().max(1.0) as usize,
            "whole turns",
        ),
        (None, _, _) => {
            let d = Data {
                keys: &keys,
                n,
                times: &track.times,
                phase: None,
            };
            (choose_lag(track, &d, &w), "implied timescales")
        }
    };
    let tau_s = lag as f64 * dt;
    // in the vessel frame a lag of whole periods keeps to the reference's phase
    let phase = match (o.frame, o.period_s) {
        (Frame::Vessel, Some(p))
            if {
                let turns = tau_s / p;
                turns >= 0.5 && (turns - turns.round()).abs() * p <= 0.5 * dt
            } =>
        {
            Some((track.times[0].max(o.t_ref), p))
        }
        _ => None,
    };
    let d = Data {
        keys: &keys,
        n,
        times: &track.times,
        phase,
    };
    let volume = &track.volume;
    // the kept cells, from the window's moves at the lag
    let mv = d.moves(&w, lag);
    let kept = fit::select(&mv, MIN_TRANSITIONS);
    if kept.is_empty() {
        return Err(MarkovError::NoCells {
            moves: mv.len(),
            from_s: from,
            to_s: to,
        });
    }
    let index = fit::index_of(&kept);
    let cells = fit::cells_of(&keys, &index);
    let nc = kept.len();
    let Some(Fitted {
        chain,
        counts,
        steps,
        lost: lost_share,
    }) = chain_at(&d, &w, lag, &index, volume)
    else {
        return Err(MarkovError::NoCells {
            moves: 0,
            from_s: from,
            to_s: to,
        });
    };
    // occupancy and the mean count over the samples that start transitions (those of
    // the reference's phase, if kept to it: the bed's place in the vessel there)
    let mut occupancy = vec![0.0; nc];
    let mut n_bar = 0.0;
    let sampled = d.starts(&w, lag);
    for &k in &sampled {
        let c = &cells[k * n..(k + 1) * n];
        for (p, &ci) in c.iter().enumerate() {
            if ci != super::cells::NONE {
                occupancy[ci as usize] += volume[p];
            }
        }
        n_bar += mean_count(c, nc);
    }
    occupancy
        .iter_mut()
        .for_each(|x| *x /= sampled.len() as f64);
    n_bar /= sampled.len() as f64;
    // the reference state
    let k_ref = track
        .times
        .partition_point(|&t| t < o.t_ref - 0.01 * dt)
        .min(m - 1);
    let t0 = track.times[k_ref];
    let at = |k: usize| &cells[k * n..(k + 1) * n];
    let s0 = Species::of_sample(nc, at(k_ref), volume, &track.tracer);
    let sq = Species::of_sample_pow(nc, at(k_ref), volume, &track.tracer, 2);
    let pi = chain.stationary();
    let v_mean = volume.iter().sum::<f64>() / n.max(1) as f64;
    let total_v: f64 = (0..n)
        .filter(|&p| !track.sample(k_ref)[p][0].is_nan())
        .map(|p| volume[p])
        .sum();
    let coverage =
        (s0.a.iter().sum::<f64>() + s0.b.iter().sum::<f64>()) / total_v.max(f64::MIN_POSITIVE);
    // the central curve, first to the default horizon
    let max_steps = ((MAX_UNTIL_S / tau_s).ceil() as usize).max(1);
    let horizon = |until: f64| (((until - t0) / tau_s).ceil().max(1.0) as usize).min(max_steps);
    let track_steps = horizon(t_end);
    let fit_done = clock.elapsed().as_secs_f64();
    let (central, until, sampling) = match o.until_s {
        Some(u) => {
            if !above(u, t0) {
                return Err(bad(
                    "predict_until_s",
                    u,
                    "not after the reference time",
                    "give a later time",
                ));
            }
            let u = u.min(t0 + MAX_UNTIL_S * 10.0);
            let (sampling, c) =
                sampling_variance(&chain, (&s0, &sq), (&pi, v_mean, n_bar), horizon(u));
            (c, u, sampling)
        }
        None => {
            let (sampling, c) =
                sampling_variance(&chain, (&s0, &sq), (&pi, v_mean, n_bar), max_steps);
            let mt = crossing(&c, t0, tau_s, o.threshold);
            let until = mt.map_or(t0 + MAX_UNTIL_S, |t| (t0 + 2.0 * (t - t0)).max(t_end));
            let keep = horizon(until).max(track_steps).min(c.len() - 1);
            (c[..=keep].to_vec(), until, sampling[..=keep].to_vec())
        }
    };
    let steps_n = central.len() - 1;
    let predict_done = clock.elapsed().as_secs_f64();
    let mixing_time_s = crossing(&central, t0, tau_s, o.threshold);
    // the band: bootstrap over particles
    let start = Start {
        s0: &s0,
        n_bar,
        sampling: &sampling,
    };
    // to twice the mixing time (at least the track's end): a band an hour long would cost
    // the bootstrap's chains as many steps, for curves that have long settled
    let band_until = mixing_time_s.map_or(t_end, |t| (t0 + 2.0 * (t - t0)).max(t_end));
    let band_n = steps_n.min(horizon(band_until));
    let band = bootstrap(o, nc, &steps, volume, &start, band_n);
    let pct = |k: usize, q: f64| -> Option<f64> {
        let mut v: Vec<f64> = band
            .iter()
            .filter_map(|c| c.get(k).copied().flatten())
            .collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        Some(v[((v.len() - 1) as f64 * q).round() as usize])
    };
    let times_band: Vec<Option<f64>> = band
        .iter()
        .map(|c| crossing(c, t0, tau_s, o.threshold))
        .collect();
    let mixing_time_band_s = percentile_pair(&times_band);
    let band_done = clock.elapsed().as_secs_f64();
    // the DEM on the same cells
    let dem_at = |k: usize| {
        let c = at(k);
        lacey_sampled(
            &Species::of_sample(nc, c, volume, &track.tracer),
            mean_count(c, nc),
        )
    };
    let rows: Vec<Row> = (0..=steps_n)
        .map(|s| {
            let k = k_ref + s * lag;
            Row {
                t_s: t0 + s as f64 * tau_s,
                predicted: central[s],
                low: pct(s, 0.05),
                high: pct(s, 0.95),
                dem: (k < m).then(|| dem_at(k)).flatten(),
            }
        })
        .collect();
    // every sample, or those of the reference's phase (the chain's cells are where the
    // bed is at that phase)
    let dem_all: Vec<(f64, Option<f64>)> = (k_ref..m)
        .filter(|&k| phase.is_none() || (k - k_ref) % lag == 0)
        .map(|k| (track.times[k], dem_at(k)))
        .collect();
    let mixing_time_dem_s = stays_above(&dem_all, o.threshold);
    let diffs: Vec<f64> = rows
        .iter()
        .filter_map(|r| Some(r.predicted? - r.dem?))
        .collect();
    let rms_vs_dem = (!diffs.is_empty())
        .then(|| (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt());
    let lambda2 = chain.lambda2();
    let timescale_s = checks::implied_timescale(&chain, tau_s);
    // the checks, over the horizon of the track or of the mixing time, whichever is longer
    let check_steps = track_steps
        .max(horizon(mixing_time_s.unwrap_or(t_end)))
        .min(steps_n.max(1));
    let mut ck = Vec::new();
    let mut ts = vec![Timescale {
        lag_s: tau_s,
        timescale_s,
    }];
    for k in 2..=4 {
        let Some(Fitted { chain: pk, .. }) = chain_at(&d, &w, k * lag, &index, volume) else {
            break;
        };
        let delta = checks::delta_m(&pk, &chain, k, &s0, n_bar, check_steps.div_ceil(k));
        ck.push(CkTest {
            k,
            tv_distance: checks::tv_distance(&pk, &chain, k, &pi),
            delta_m: delta,
            pass: delta <= checks::MAX_DELTA_M,
        });
        ts.push(Timescale {
            lag_s: k as f64 * tau_s,
            timescale_s: checks::implied_timescale(&pk, k as f64 * tau_s),
        });
    }
    let mid = w.start + w.len() / 2;
    let halves = (
        chain_at(&d, &(w.start..mid), lag, &index, volume),
        chain_at(&d, &(mid..w.end), lag, &index, volume),
    );
    let stationarity_delta_m = match halves {
        (Some(a), Some(b)) => Some(checks::delta_m(
            &a.chain,
            &b.chain,
            1,
            &s0,
            n_bar,
            check_steps,
        )),
        _ => None,
    };
    let checks = Checks {
        timescales_level_off: checks::level_off(&ts),
        chapman_kolmogorov: ck,
        implied_timescales: ts,
        stationarity_pass: stationarity_delta_m.map(|d| d <= checks::MAX_DELTA_M),
        stationarity_delta_m,
    };
    let timing = Timing {
        fit_s: fit_done,
        predict_s: predict_done - fit_done,
        bootstrap_s: band_done - predict_done,
        checks_s: clock.elapsed().as_secs_f64() - band_done,
    };
    let mut warnings = checks.warnings();
    if coverage < 0.9 {
        warnings.push(format!(
            "only {:.0}% of the volume at the reference time is in the chain's cells",
            100.0 * coverage
        ));
    }
    if let Some(r) = rms_vs_dem.filter(|&r| r > checks::MAX_DELTA_M) {
        warnings.push(format!(
            "the prediction departs from the DEM's own index on the same cells by an RMS of {r:.3} over the run (more than {})",
            checks::MAX_DELTA_M
        ));
    }
    if mixing_time_s.is_none() {
        warnings.push(format!(
            "the predicted index does not reach {} by {until:.4} s",
            o.threshold
        ));
    }
    Ok(Analysis {
        frame: o.frame,
        cell_m: o.cell_m,
        tau_s,
        lag,
        tau_from,
        same_phase: phase.is_some(),
        fit_s: (from, to),
        grid,
        kept,
        occupancy,
        chain,
        counts,
        lost_share,
        coverage,
        lambda2,
        timescale_s,
        rows,
        mixing_time_s,
        mixing_time_band_s,
        mixing_time_dem_s,
        rms_vs_dem,
        checks,
        warnings,
        timing,
    })
}

/// Where a fit's time went (s of wall clock).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Cells, moves, counts and the chain.
    pub fit_s: f64,
    /// The central prediction to the horizon, its scatter included.
    pub predict_s: f64,
    /// The bootstrap's chains and curves.
    pub bootstrap_s: f64,
    /// |λ₂|, the Chapman–Kolmogorov, timescale and stationarity checks.
    pub checks_s: f64,
}

/// The first time from which every later value is at or above `threshold`.
fn stays_above(series: &[(f64, Option<f64>)], threshold: f64) -> Option<f64> {
    let mut since = None;
    for &(t, m) in series {
        match m {
            Some(m) if m >= threshold => {
                since.get_or_insert(t);
            }
            _ => since = None,
        }
    }
    since
}
