//! Prediction: species volumes per cell carried by the chain, s(t + τ) = s(t) P, and
//! Lacey's index of the predicted state, comparable with the DEM's.
//!
//! Lacey's index on the chain's cells, each weighted by its occupancy o_i = s_A,i + s_B,i
//! (the volume in it): p = Σ s_A / Σ o, x_i = s_A,i / o_i, σ² = Σ o_i (x_i − p)² / Σ o_i,
//! σ₀² = p(1 − p), σ_r² = p(1 − p)/n̄ with n̄ the mean number of particles in an occupied
//! cell — the same σ₀², σ_r² as `measure::mixing` (the occupancy-weighted mean of the
//! binomial variance p(1 − p)/n_i is exactly p(1 − p)/n̄). M = (σ₀² − σ²)/(σ₀² − σ_r²).
//!
//! A chain predicts *expected* concentrations, without the scatter of a finite sample of
//! particles, so σ² of the expectations alone tends to 0 and M to above 1. The scatter is
//! added back ([`sampling_variance`]): each particle moves on its own, from its start
//! cell c to cell i after k steps with probability q_ci = (P^k)_ci, so the tracer volume
//! in cell i has the variance Var A_i = Σ_c a2_c q_ci (1 − q_ci) (a2_c: the start cell's
//! sum of squared tracer volumes; the same for the rest), and the concentration x_i the
//! variance ((1 − x_i)² Var A_i + x_i² Var B_i)/o_i². A cell enters the DEM's index only
//! when a particle is in it, so its share of the scatter is weighted by the chance that it
//! is occupied, 1 − e^{−λ_i} for an expected count λ_i = o_i / v̄ (Poisson; v̄ the mean
//! particle volume): without it, the many cells of a turning vessel that hold a particle
//! only now and then would each add a full binomial variance, and the predicted index
//! would level off far below the DEM's. At the start (q = identity) the scatter is 0: the
//! prediction starts from the DEM's own index; once the rows of P^k have reached the
//! stationary distribution in well-filled cells it is σ_r² — the simpler rule of adding
//! σ_r² back holds there, and only there. [`lacey_expected`] keeps that simpler rule for
//! the self-checks, which compare two predictions.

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
    /// chain) over `n_cells` cells, each raised to the power `pow` (1: volumes; 2: the
    /// squares the sampling variance needs).
    pub fn of_sample_pow(
        n_cells: usize,
        cells: &[u32],
        volume: &[f64],
        tracer: &[bool],
        pow: i32,
    ) -> Self {
        let mut s = Species {
            a: vec![0.0; n_cells],
            b: vec![0.0; n_cells],
        };
        for ((&c, &v), &t) in cells.iter().zip(volume).zip(tracer) {
            if c != NONE {
                let side = if t { &mut s.a } else { &mut s.b };
                side[c as usize] += v.powi(pow);
            }
        }
        s
    }

    /// [`Self::of_sample_pow`] of the volumes.
    pub fn of_sample(n_cells: usize, cells: &[u32], volume: &[f64], tracer: &[bool]) -> Self {
        Self::of_sample_pow(n_cells, cells, volume, tracer, 1)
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

/// Lacey's index of a predicted state with σ_r² added back (the self-checks' rule: see
/// the module doc).
pub fn lacey_expected(s: &Species, n_bar: f64) -> Option<f64> {
    let (var, s0, sr) = variances(s, n_bar)?;
    Some((s0 - (var + sr)) / (s0 - sr))
}

/// Lacey's index of a predicted state with its sampling variance `sampling` added.
pub fn lacey_predicted(s: &Species, n_bar: f64, sampling: f64) -> Option<f64> {
    let (var, s0, sr) = variances(s, n_bar)?;
    Some((s0 - (var + sampling)) / (s0 - sr))
}

/// Work (multiply-adds) the exact scatter may take before the rows of P^k are taken as
/// converged to π: a few tenths of a second (for the flat-blade mixer's 1,300 cells, about
/// two steps of its lag; past them each row is taken at π, which slightly understates the
/// scatter of cells that particles reach unevenly).
const SAMPLING_WORK: f64 = 1e8;

/// The occupancy-weighted sampling variance Σ_i (o_i/O) var(x_i) (1 − e^{−o_i/v̄}) after
/// 0, 1, …, `steps` steps from `s0` (volumes) and `sq` (squared volumes) per start cell,
/// and the predicted index with it ([`curve`]'s, in the same pass); `pi` the stationary
/// distribution, `v_mean` the mean particle volume, `n_bar` the mean count (see the
/// module doc).
pub fn sampling_variance(
    chain: &Chain,
    (s0, sq): (&Species, &Species),
    (pi, v_mean, n_bar): (&[f64], f64, f64),
    steps: usize,
) -> (Vec<f64>, Vec<Option<f64>>) {
    let nc = chain.len();
    let starts: Vec<usize> = (0..nc).filter(|&c| s0.a[c] + s0.b[c] > 0.0).collect();
    // rows of P^k for the occupied start cells, until they reach π
    let mut q: Vec<Vec<f64>> = starts
        .iter()
        .map(|&c| {
            let mut r = vec![0.0; nc];
            r[c] = 1.0;
            r
        })
        .collect();
    let per_step = (starts.len() * chain.p.len()).max(1) as f64;
    let mut converged = false;
    let (mut mean, mut sqr) = (s0.clone(), sq.clone());
    let total_a2: f64 = sq.a.iter().sum();
    let total_b2: f64 = sq.b.iter().sum();
    let mut out = Vec::with_capacity(steps + 1);
    let mut index = Vec::with_capacity(steps + 1);
    let mut tmp = vec![0.0; nc];
    let (mut buf, mut buf_sq) = (s0.clone(), sq.clone());
    // the four volumes per cell side by side for one pass over P a step
    let (mut packed, mut stepped) = (vec![[0.0; 4]; nc], vec![[0.0; 4]; nc]);
    let transposed = chain.transposed();
    // once the rows are at π and the volumes at rest, every later step is the same
    let mut settled = false;
    for k in 0..=steps {
        if settled {
            let (v, m) = (*out.last().unwrap_or(&0.0), *index.last().unwrap_or(&None));
            out.push(v);
            index.push(m);
            continue;
        }
        if k > 0 {
            for (i, x) in packed.iter_mut().enumerate() {
                *x = [mean.a[i], mean.b[i], sqr.a[i], sqr.b[i]];
            }
            transposed.gather4_into(&packed, &mut stepped);
            for (i, x) in stepped.iter().enumerate() {
                [buf.a[i], buf.b[i], buf_sq.a[i], buf_sq.b[i]] = *x;
            }
            settled =
                converged && at_rest(&mean, &buf.a, &buf.b) && at_rest(&sqr, &buf_sq.a, &buf_sq.b);
            std::mem::swap(&mut mean, &mut buf);
            std::mem::swap(&mut sqr, &mut buf_sq);
            if !converged {
                let mut far: f64 = 0.0;
                for r in q.iter_mut() {
                    chain.step_into(r, &mut tmp);
                    std::mem::swap(r, &mut tmp);
                    far = far.max(r.iter().zip(pi).map(|(x, y)| (x - y).abs()).sum());
                }
                converged = far < 1e-4 || per_step * k as f64 > SAMPLING_WORK;
            }
        }
        let occupied: f64 = mean.a.iter().sum::<f64>() + mean.b.iter().sum::<f64>();
        let mut v = 0.0;
        for i in 0..nc {
            let o = mean.a[i] + mean.b[i];
            if o <= 0.0 {
                continue;
            }
            let (qa2, qb2) = if converged {
                (pi[i] * pi[i] * total_a2, pi[i] * pi[i] * total_b2)
            } else {
                starts.iter().zip(&q).fold((0.0, 0.0), |(x, y), (&c, r)| {
                    let q2 = r[i] * r[i];
                    (x + sq.a[c] * q2, y + sq.b[c] * q2)
                })
            };
            let (va, vb) = ((sqr.a[i] - qa2).max(0.0), (sqr.b[i] - qb2).max(0.0));
            let x = mean.a[i] / o;
            let p_occupied = -(-o / v_mean).exp_m1();
            v += ((1.0 - x).powi(2) * va + x * x * vb) / o * p_occupied;
        }
        let v = if occupied > 0.0 { v / occupied } else { 0.0 };
        out.push(v);
        index.push(lacey_predicted(&mean, n_bar, v));
    }
    (out, index)
}

/// Lacey's index of a sampled (DEM) state on the chain's cells.
pub fn lacey_sampled(s: &Species, n_bar: f64) -> Option<f64> {
    let (var, s0, sr) = variances(s, n_bar)?;
    Some((s0 - var) / (s0 - sr))
}

/// The predicted index after 0, 1, …, `sampling.len() − 1` steps of the chain from
/// `s0`, with the sampling variance of each step (see [`sampling_variance`]).
pub fn curve(chain: &Chain, s0: &Species, n_bar: f64, sampling: &[f64]) -> Vec<Option<f64>> {
    let mut out = Vec::with_capacity(sampling.len());
    let mut s = s0.clone();
    let (mut a2, mut b2) = (vec![0.0; chain.len()], vec![0.0; chain.len()]);
    let mut settled = false;
    for (k, &v) in sampling.iter().enumerate() {
        if k > 0 && !settled {
            chain.step_into(&s.a, &mut a2);
            chain.step_into(&s.b, &mut b2);
            settled = at_rest(&s, &a2, &b2);
            std::mem::swap(&mut s.a, &mut a2);
            std::mem::swap(&mut s.b, &mut b2);
        }
        out.push(lacey_predicted(&s, n_bar, v));
    }
    out
}

/// Whether a step from `s` to (`a`, `b`) moved less than 1e-10 of the total volume: the
/// chain is at its stationary state for any index (M changes by less than 1e-7 over the
/// thousands of steps an hour can be), and every later step is taken as the same (so a
/// prediction an hour ahead costs no more than the mixing).
fn at_rest(s: &Species, a: &[f64], b: &[f64]) -> bool {
    let total: f64 = s.a.iter().sum::<f64>() + s.b.iter().sum::<f64>();
    let change: f64 = s.a.iter().zip(a).map(|(x, y)| (x - y).abs()).sum::<f64>()
        + s.b.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>();
    change <= 1e-10 * total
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
