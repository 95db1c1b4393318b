//! Prediction: species volumes per cell carried by the chain, s(t + τ) = s(t) P, and
//! Lacey's index of the predicted state, comparable with the DEM's.
//!
//! Lacey's index on the chain's cells, each weighted by its occupancy o_i = s_A,i + s_B,i
//! (the volume in it): p = Σ s_A / Σ o, x_i = s_A,i / o_i, σ² = Σ o_i (x_i − p)² / Σ o_i,
//! σ₀² = p(1 − p), σ_r² = p(1 − p)/n̄ with n̄ the mean number of particles in an occupied
//! cell — the same σ₀², σ_r² as `measure::mixing` (the occupancy-weighted mean of the
//! binomial variance p(1 − p)/n_i is exactly p(1 − p)/n̄). M = (σ₀² − σ²)/(σ₀² − σ_r²).
//! A chain predicts *expected* concentrations, without the scatter of a finite sample of
//! particles, so σ² of a prediction alone tends to 0 and M to above 1: the prediction
//! adds σ_r² back to σ² (a random state then gives M = 1, as a sampled one does on
//! average). The DEM's own index on the same cells ([`lacey_sampled`]) is computed
//! without it.

use super::cells::NONE;
use super::chain::Chain;

/// Tracer and other volumes per cell (m³).
#[derive(Clone, Debug, PartialEq)]
pub struct Species {
    /// Tracer volume per cell.
    pub a: Vec<f64>,
    /// Other volume per cell.
    pub b: Vec<f64>,
}

impl Species {
    /// The volumes of the particles of one sample (`cells[p]`, [`NONE`] outside the
    /// chain) over `n_cells` cells.
    pub fn of_sample(n_cells: usize, cells: &[u32], volume: &[f64], tracer: &[bool]) -> Self {
        let mut s = Species {
            a: vec![0.0; n_cells],
            b: vec![0.0; n_cells],
        };
        for ((&c, &v), &t) in cells.iter().zip(volume).zip(tracer) {
            if c != NONE {
                let side = if t { &mut s.a } else { &mut s.b };
                side[c as usize] += v;
            }
        }
        s
    }

    /// One step of the chain.
    pub fn step(&self, chain: &Chain) -> Species {
        Species {
            a: chain.step(&self.a),
            b: chain.step(&self.b),
        }
    }
}

/// Mean particles per occupied cell of one sample.
pub fn mean_count(cells: &[u32], n_cells: usize) -> f64 {
    let mut seen = vec![false; n_cells];
    let mut particles = 0usize;
    for &c in cells {
        if c != NONE {
            seen[c as usize] = true;
            particles += 1;
        }
    }
    let occupied = seen.iter().filter(|&&s| s).count();
    if occupied == 0 {
        0.0
    } else {
        particles as f64 / occupied as f64
    }
}

/// (σ², σ₀², σ_r²) of the occupancy-weighted concentrations, None without both kinds or
/// with at most one particle per cell.
fn variances(s: &Species, n_bar: f64) -> Option<(f64, f64, f64)> {
    let (ta, tb): (f64, f64) = (s.a.iter().sum(), s.b.iter().sum());
    if ta <= 0.0 || tb <= 0.0 || n_bar <= 1.0 {
        return None;
    }
    let p = ta / (ta + tb);
    let var =
        s.a.iter()
            .zip(&s.b)
            .filter(|(a, b)| **a + **b > 0.0)
            .map(|(a, b)| {
                let o = a + b;
                o * (a / o - p).powi(2)
            })
            .sum::<f64>()
            / (ta + tb);
    let s0 = p * (1.0 - p);
    Some((var, s0, s0 / n_bar))
}

/// Lacey's index of a predicted state (σ_r² added back: see the module doc).
pub fn lacey_expected(s: &Species, n_bar: f64) -> Option<f64> {
    let (var, s0, sr) = variances(s, n_bar)?;
    Some((s0 - (var + sr)) / (s0 - sr))
}

/// Lacey's index of a sampled (DEM) state on the chain's cells.
pub fn lacey_sampled(s: &Species, n_bar: f64) -> Option<f64> {
    let (var, s0, sr) = variances(s, n_bar)?;
    Some((s0 - var) / (s0 - sr))
}

/// The predicted index after 0, 1, …, `steps` steps of the chain from `s0`.
pub fn curve(chain: &Chain, s0: &Species, n_bar: f64, steps: usize) -> Vec<Option<f64>> {
    let mut out = Vec::with_capacity(steps + 1);
    let mut s = s0.clone();
    let (mut a2, mut b2) = (vec![0.0; chain.len()], vec![0.0; chain.len()]);
    out.push(lacey_expected(&s, n_bar));
    for _ in 0..steps {
        chain.step_into(&s.a, &mut a2);
        chain.step_into(&s.b, &mut b2);
        std::mem::swap(&mut s.a, &mut a2);
        std::mem::swap(&mut s.b, &mut b2);
        out.push(lacey_expected(&s, n_bar));
    }
    out
}

/// The first time a curve sampled every `dt` from `t0` reaches `threshold`, interpolated
/// linearly between the samples around the crossing; None if it does not.
pub fn crossing(curve: &[Option<f64>], t0: f64, dt: f64, threshold: f64) -> Option<f64> {
    let mut before: Option<(usize, f64)> = None;
    for (k, m) in curve.iter().enumerate() {
        let Some(m) = *m else { continue };
        if m >= threshold {
            return Some(match before {
                Some((kb, mb)) if m > mb => {
                    let f = (threshold - mb) / (m - mb);
                    t0 + dt * (kb as f64 + f * (k - kb) as f64)
                }
                _ => t0 + dt * k as f64,
            });
        }
        before = Some((k, m));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_random_state_predicts_one_and_a_segregated_one_zero() {
        // 4 cells of 10 particles: all tracer in two, none in the other two
        let seg = Species {
            a: vec![10.0, 10.0, 0.0, 0.0],
            b: vec![0.0, 0.0, 10.0, 10.0],
        };
        let n_bar = 10.0;
        let m = lacey_sampled(&seg, n_bar).unwrap();
        assert_eq!(m, 0.0);
        // expected concentrations all at p: the prediction is 1 (σ_r² added back)
        let even = Species {
            a: vec![5.0; 4],
            b: vec![5.0; 4],
        };
        assert!((lacey_expected(&even, n_bar).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(
            crossing(&[Some(0.0), Some(0.5), Some(1.0)], 1.0, 2.0, 0.8),
            Some(4.2)
        );
    }
}
