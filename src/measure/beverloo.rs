//! Silo discharge: the steady mass flow rate from a run's discharged-mass curve, and the
//! Beverloo fits (validation.md §7).
//!
//! W = C ρ √g (D0 − k d)^{5/2} (kg/s; ρ the particle density in kg/m³ — the source
//! paper's convention —, D0 the orifice diameter and d the grain diameter in m).

/// g (m/s²) in the Beverloo law.
pub const G: f64 = 9.81;

/// The paper's fixed discharge coefficient.
pub const C_PAPER: f64 = 0.58;

/// Blocks of the steady window whose rates give the uncertainty.
pub const BLOCKS: usize = 5;

/// A steady discharge rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    /// Mean rate over the window (kg/s): discharged mass at its end minus at its start,
    /// over its length.
    pub w_kg_s: f64,
    /// Standard error of the mean of the rates of [`BLOCKS`] equal blocks of the window
    /// (kg/s).
    pub err_kg_s: f64,
    /// The window (s).
    pub from_s: f64,
    /// End of the window (s).
    pub to_s: f64,
}

/// The steady rate of the curve (t_s, discharged_kg), increasing in t, over [from_s, to_s]
/// (to_s capped at the curve's end); None with fewer than `BLOCKS` + 1 points in it.
pub fn steady_rate(curve: &[(f64, f64)], from_s: f64, to_s: f64) -> Option<Rate> {
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .copied()
        .filter(|&(t, _)| t >= from_s && t <= to_s)
        .collect();
    if pts.len() < BLOCKS + 1 {
        return None;
    }
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    let w = (last.1 - first.1) / (last.0 - first.0);
    let mass_at = |t: f64| {
        // the last point at or before t (the curve is piecewise constant between outputs)
        pts.iter().rev().find(|p| p.0 <= t).map_or(first.1, |p| p.1)
    };
    let span = (last.0 - first.0) / BLOCKS as f64;
    let rates: Vec<f64> = (0..BLOCKS)
        .map(|b| {
            let (a, e) = (first.0 + span * b as f64, first.0 + span * (b + 1) as f64);
            (mass_at(e + 1e-9 * span) - mass_at(a + 1e-9 * span)) / span
        })
        .collect();
    let mean = rates.iter().sum::<f64>() / BLOCKS as f64;
    let var = rates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (BLOCKS - 1) as f64;
    Some(Rate {
        w_kg_s: w,
        err_kg_s: (var / BLOCKS as f64).sqrt(),
        from_s: first.0,
        to_s: last.0,
    })
}

/// k of one run at discharge coefficient `c`: D0 − k d = (W / (C ρ √g))^{2/5}.
pub fn k_at(c: f64, w_kg_s: f64, rho: f64, d0_m: f64, d_m: f64) -> f64 {
    (d0_m - (w_kg_s / (c * rho * G.sqrt())).powf(0.4)) / d_m
}

/// k at a fixed C over several orifices (D0_m, W_kg_s): least squares of W^{2/5} against
/// A (D0 − k d) with A = (C ρ √g)^{2/5} fixed, which is the mean of the runs' own k.
pub fn fit_k(c: f64, runs: &[(f64, f64)], rho: f64, d_m: f64) -> Option<f64> {
    if runs.is_empty() {
        return None;
    }
    let ks = runs.iter().map(|&(d0, w)| k_at(c, w, rho, d0, d_m));
    Some(ks.sum::<f64>() / runs.len() as f64)
}

/// C and k both free: the straight line W^{2/5} = A D0 + B through the runs (at least two
/// orifices), C = A^{5/2} / (ρ √g) and k = −B / (A d).
pub fn fit_c_k(runs: &[(f64, f64)], rho: f64, d_m: f64) -> Option<(f64, f64)> {
    let n = runs.len() as f64;
    let xs: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let ys: Vec<f64> = runs.iter().map(|r| r.1.powf(0.4)).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    if runs.len() < 2 || sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let a = sxy / sxx;
    let b = my - a * mx;
    (a > 0.0).then(|| (a.powf(2.5) / (rho * G.sqrt()), -b / (a * d_m)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beverloo(c: f64, k: f64, rho: f64, d0: f64, d: f64) -> f64 {
        c * rho * G.sqrt() * (d0 - k * d).powf(2.5)
    }

    #[test]
    fn fits_recover_the_law_they_are_given() {
        let (rho, d) = (2500.0, 0.016);
        let runs: Vec<(f64, f64)> = [0.10, 0.12, 0.14]
            .iter()
            .map(|&d0| (d0, beverloo(0.58, 1.5, rho, d0, d)))
            .collect();
        let k = fit_k(0.58, &runs, rho, d).unwrap();
        assert!((k - 1.5).abs() < 1e-12, "{k}");
        let (c, k2) = fit_c_k(&runs, rho, d).unwrap();
        assert!(
            (c - 0.58).abs() < 1e-12 && (k2 - 1.5).abs() < 1e-12,
            "{c} {k2}"
        );
        // with C held at a wrong value the single-run k moves off
        assert!((k_at(0.65, runs[0].1, rho, 0.10, d) - 1.5).abs() > 0.05);
    }

    #[test]
    fn steady_rate_of_a_straight_discharge_and_its_noise() {
        let line: Vec<(f64, f64)> = (0..=100).map(|i| (0.02 * i as f64, 0.0)).collect();
        let line: Vec<(f64, f64)> = line.iter().map(|&(t, _)| (t, 7.0 * t)).collect();
        let r = steady_rate(&line, 0.5, 1.5).unwrap();
        assert!((r.w_kg_s - 7.0).abs() < 1e-9 && r.err_kg_s < 1e-9, "{r:?}");
        // a flow that halves half way: the blocks disagree and the error says so
        let kink: Vec<(f64, f64)> = line
            .iter()
            .map(|&(t, _)| {
                (
                    t,
                    if t < 1.0 {
                        7.0 * t
                    } else {
                        7.0 + 3.5 * (t - 1.0)
                    },
                )
            })
            .collect();
        let r = steady_rate(&kink, 0.5, 1.5).unwrap();
        assert!(r.err_kg_s > 0.5, "{r:?}");
        assert!(steady_rate(&line, 3.0, 4.0).is_none());
    }
}
