//! Packing fraction and coordination number of a grain configuration.

use crate::backend::kernel::CellGrid;
use crate::math::Vec3;

/// The sampling box of the packing fraction: the grains' extent shrunk by two largest
/// diameters on every side, and below the top surface by two diameters, where the top
/// surface is the 95th percentile of the grains' tops (z up, against gravity). Grains
/// touching the walls and the loose top layer are left out, so the value describes the
/// bulk of the bed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BulkRegion {
    /// Lower corner (m).
    pub min: Vec3,
    /// Upper corner (m).
    pub max: Vec3,
}

impl BulkRegion {
    /// The bulk region of a configuration, if it is at least one diameter thick each way.
    pub fn of(x: &[Vec3], r: &[f64]) -> Option<Self> {
        if x.is_empty() {
            return None;
        }
        let d = 2.0 * r.iter().copied().fold(0.0, f64::max);
        let (mut lo, mut hi) = (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY));
        for (p, ri) in x.iter().zip(r) {
            lo = lo.min(*p - Vec3::splat(*ri));
            hi = hi.max(*p + Vec3::splat(*ri));
        }
        let mut tops: Vec<f64> = x.iter().zip(r).map(|(p, ri)| p.z + ri).collect();
        tops.sort_by(f64::total_cmp);
        let top = tops[((tops.len() - 1) as f64 * 0.95) as usize];
        let min = lo + Vec3::splat(2.0 * d);
        let max = Vec3::new(hi.x - 2.0 * d, hi.y - 2.0 * d, top - 2.0 * d);
        ((max - min).min_element() >= d).then_some(BulkRegion { min, max })
    }
}

/// Solid volume fraction inside the bulk region, by stratified sampling: one point at a
/// random place (fixed seed) in each of 64³ sub-cells, which avoids the aliasing of a
/// regular grid against a regular packing (statistical resolution ≈ 0.1% for φ ≈ 0.6).
pub fn packing_fraction(x: &[Vec3], r: &[f64]) -> Option<f64> {
    let mut rng = crate::math::Rng::new(0x5eed);
    let region = BulkRegion::of(x, r)?;
    let r_max = r.iter().copied().fold(0.0, f64::max);
    let grid = CellGrid::build(x, 2.0 * r_max);
    let n = 64usize;
    let step = (region.max - region.min) / n as f64;
    let mut inside = 0usize;
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let jitter = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform());
                let p = region.min + step * (Vec3::new(i as f64, j as f64, k as f64) + jitter);
                let mut hit = false;
                grid.for_each_near(p, |g| {
                    let g = g as usize;
                    if !hit && (x[g] - p).length_squared() <= r[g] * r[g] {
                        hit = true;
                    }
                });
                inside += hit as usize;
            }
        }
    }
    Some(inside as f64 / (n * n * n) as f64)
}

/// Mean number of touching neighbours per grain, 2 C / N, with C the overlapping pairs.
pub fn coordination(x: &[Vec3], r: &[f64]) -> f64 {
    coordination_apart(x, r, &[])
}

/// [`coordination`] of grains in `groups` (a clump's spheres): two spheres of one group
/// other than `NO_CLUMP` are not a contact (they overlap by design). An empty `groups`
/// puts each grain in its own.
pub fn coordination_apart(x: &[Vec3], r: &[f64], groups: &[u32]) -> f64 {
    let apart = |i: usize, j: usize| {
        groups.is_empty() || groups[i] == crate::model::NO_CLUMP || groups[i] != groups[j]
    };
    if x.is_empty() {
        return 0.0;
    }
    let r_max = r.iter().copied().fold(0.0, f64::max);
    let grid = CellGrid::build(x, 2.0 * r_max);
    let mut pairs = 0usize;
    for i in 0..x.len() {
        grid.for_each_near(x[i], |j| {
            let j = j as usize;
            if j > i && apart(i, j) {
                let s = r[i] + r[j];
                if (x[j] - x[i]).length_squared() < s * s {
                    pairs += 1;
                }
            }
        });
    }
    2.0 * pairs as f64 / x.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A simple cubic packing of touching spheres has φ = π/6 and 6 neighbours inside.
    #[test]
    fn simple_cubic_packing() {
        let (d, n) = (0.01, 16);
        let r = 0.5 * d * (1.0 + 1e-9);
        let mut x = Vec::new();
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    x.push(Vec3::new(i as f64, j as f64, k as f64) * d);
                }
            }
        }
        let rr = vec![r; x.len()];
        let phi = packing_fraction(&x, &rr).unwrap();
        // 262,144 stratified samples: the standard error is below 0.1%
        assert!((phi - std::f64::consts::PI / 6.0).abs() < 5e-3, "φ = {phi}");
        let z = coordination(&x, &rr);
        let inner = 6.0 * (n as f64 - 1.0) / n as f64; // 3 n²(n−1) bonds
        assert!((z - inner).abs() < 1e-9, "Z = {z} vs {inner}");
    }
}
