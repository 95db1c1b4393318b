//! Lacey's mixing index (Lacey 1954; validation.md §8) over cubic sample cells.
//!
//! M = (σ0² − σ²) / (σ0² − σr²), with p the fraction of the tracer (one species, or one side
//! of an initial split) among the grains counted, σ0² = p(1 − p) the variance of a fully
//! segregated state, σr² = p(1 − p)/n that of a random one with n grains per cell (n the
//! mean count of the cells used), and σ² = Σ (x_c − p)² / N_cells the variance of the
//! cells' tracer fractions x_c. Cells with fewer than `min_count` grains are left out (a
//! near-empty cell's fraction is noise). M depends on the cell size: report it with M.
//! The relative standard deviation RSD = σ / p is given beside it.
//!
//! With fewer than two cells used the index is undefined, not computed: one cell's fraction
//! is p itself, so σ² = 0 and M = n/(n − 1) (2 for two grains, 1.0101 for 100) says
//! nothing about mixing; nor with one grain per cell (σr² = σ0², M = 0/0). [`lacey`] then
//! gives None, and `mixing.csv` leaves the row's values empty (and `cells` 0).

use std::collections::BTreeMap;

use crate::math::Vec3;

/// Lacey's index of one configuration, with what it was computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lacey {
    /// The mixing index M (0 segregated, 1 random).
    pub lacey: f64,
    /// The cells' relative standard deviation σ / p.
    pub rsd: f64,
    /// Cells used (those with at least the minimum count).
    pub cells: usize,
    /// Mean grains per used cell.
    pub mean_count: f64,
    /// Tracer fraction p over the used cells.
    pub p: f64,
}

/// Lacey's index of grains at `points`, `tracer[i]` marking the tracer grains, in cubic
/// cells of side `cell_m` (m) from the origin, counting cells with at least `min_count`
/// grains. None when fewer than two cells are used (see the module docs) or the tracer is
/// absent or everything.
pub fn lacey(points: &[Vec3], tracer: &[bool], cell_m: f64, min_count: usize) -> Option<Lacey> {
    // ordered cells: the sums below then do not depend on a hash seed (reproducible bits)
    let mut cells: BTreeMap<[i64; 3], (usize, usize)> = BTreeMap::new();
    for (x, &t) in points.iter().zip(tracer) {
        let key = (*x / cell_m).floor().to_array().map(|c| c as i64);
        let e = cells.entry(key).or_default();
        e.0 += 1;
        e.1 += usize::from(t);
    }
    let used: Vec<(usize, usize)> = cells
        .into_values()
        .filter(|&(n, _)| n >= min_count.max(1))
        .collect();
    let (total, tracers) = used.iter().fold((0, 0), |(a, b), &(n, t)| (a + n, b + t));
    // one grain per cell on average: σr² = σ0² and M is 0/0
    if used.len() < 2 || total <= used.len() || tracers == 0 || tracers == total {
        return None;
    }
    let p = tracers as f64 / total as f64;
    let n_cells = used.len() as f64;
    let mean_count = total as f64 / n_cells;
    let var = used
        .iter()
        .map(|&(n, t)| (t as f64 / n as f64 - p).powi(2))
        .sum::<f64>()
        / n_cells;
    let s0 = p * (1.0 - p);
    let sr = s0 / mean_count;
    Some(Lacey {
        lacey: (s0 - var) / (s0 - sr),
        rsd: var.sqrt() / p,
        cells: used.len(),
        mean_count,
        p,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// 40 × 20 × 20 grains on a 5 mm lattice; cells of 15 mm hold 27 of them.
    fn lattice() -> Vec<Vec3> {
        let mut out = Vec::new();
        for k in 0..20 {
            for j in 0..20 {
                for i in 0..40 {
                    let c = |n: i32| 0.005 * (f64::from(n) + 0.5);
                    out.push(Vec3::new(c(i), c(j), c(k)));
                }
            }
        }
        out
    }

    #[test]
    fn a_segregated_state_is_zero_and_a_random_one_is_one() {
        let pts = lattice();
        // two halves along x, the boundary on a cell face (x = 0.06 m is 4 cells of 15 mm)
        let halves: Vec<bool> = pts.iter().map(|x| x.x < 0.06).collect();
        let seg = lacey(&pts, &halves, 0.015, 20).unwrap();
        eprintln!("segregated, boundary on a cell face: {seg:?}");
        assert!(seg.lacey.abs() < 0.02, "{seg:?}");
        assert!(seg.mean_count >= 20.0);
        // the same, the boundary through the middle of cells: still near 0
        let off: Vec<bool> = pts.iter().map(|x| x.x < 0.0675).collect();
        let seg = lacey(&pts, &off, 0.015, 20).unwrap();
        eprintln!("segregated, boundary through cells: {seg:?}");
        assert!(seg.lacey < 0.15, "{seg:?}");
        // a random assignment at p = 0.5 and at p = 0.2
        for (seed, frac) in [(3, 0.5), (4, 0.2)] {
            let mut rng = Rng::new(seed);
            let random: Vec<bool> = pts.iter().map(|_| rng.range(0.0, 1.0) < frac).collect();
            let mix = lacey(&pts, &random, 0.015, 20).unwrap();
            eprintln!("random at p = {frac}: {mix:?}");
            assert!((mix.lacey - 1.0).abs() < 0.05, "{mix:?}");
        }
        // nothing to measure without both kinds
        assert!(lacey(&pts, &vec![false; pts.len()], 0.015, 20).is_none());
    }

    #[test]
    fn one_cell_leaves_the_index_undefined() {
        let pts = lattice();
        let mut rng = Rng::new(5);
        let random: Vec<bool> = pts.iter().map(|_| rng.range(0.0, 1.0) < 0.5).collect();
        // one cell holds every grain: σ² = 0 would give M = n/(n − 1)
        assert_eq!(lacey(&pts, &random, 1.0, 20), None);
        // two grains, one cell: M would be 2
        let two = [
            Vec3::new(0.001, 0.001, 0.001),
            Vec3::new(0.002, 0.001, 0.001),
        ];
        assert_eq!(lacey(&two, &[true, false], 0.01, 1), None);
        // two cells of one grain each: σr² = σ0², undefined too
        let apart = [
            Vec3::new(0.001, 0.001, 0.001),
            Vec3::new(0.011, 0.001, 0.001),
        ];
        assert_eq!(lacey(&apart, &[true, false], 0.01, 1), None);
        // two cells of two grains, one of each kind: segregated, M = 0 exactly
        let four = [apart[0], apart[0], apart[1], apart[1]];
        let l = lacey(&four, &[true, true, false, false], 0.01, 1).expect("two cells");
        assert_eq!((l.cells, l.lacey), (2, 0.0));
    }
}
