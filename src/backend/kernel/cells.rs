//! A uniform cell grid over points, for neighbour searches.
//!
//! Cell indices are clamped into the grid, which keeps the search correct for points
//! outside the grid's box (two points closer than a cell size still land in the same or
//! adjacent cells) and bounds the memory when a few grains fly far away.

use crate::math::Vec3;

/// The geometry of a uniform grid of cubic cells over a box: which cell a point is in.
#[derive(Clone, Copy, Debug, Default)]
pub struct GridIndex {
    origin: Vec3,
    inv: f64,
    dims: [usize; 3],
}

impl GridIndex {
    /// Cells of side at least `cell` over the box `lo..hi`; the side grows by 1.5× until
    /// there are at most `max_cells` cells.
    pub fn fit(lo: Vec3, hi: Vec3, cell: f64, max_cells: usize) -> Self {
        let mut side = cell.max(1e-12);
        loop {
            let ext = hi - lo;
            let d = [0, 1, 2].map(|k| ((ext[k] / side).floor() as usize + 1).max(1));
            if d[0].saturating_mul(d[1]).saturating_mul(d[2]) <= max_cells {
                return GridIndex {
                    origin: lo,
                    inv: 1.0 / side,
                    dims: d,
                };
            }
            side *= 1.5;
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// The (clamped) cell of a point.
    #[inline]
    pub fn cell_of(&self, p: Vec3) -> [usize; 3] {
        let r = (p - self.origin) * self.inv;
        [0, 1, 2].map(|k| {
            let c = r[k].floor();
            if c.is_nan() || c < 0.0 {
                0
            } else {
                (c as usize).min(self.dims[k] - 1)
            }
        })
    }

    /// The linear index of a cell.
    #[inline]
    pub fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// The cells per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
}

/// Points sorted into cubic cells of side `cell` (counting sort, CSR layout).
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    grid: GridIndex,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl CellGrid {
    /// Sort `points` into cells of side at least `cell` (the side grows if the grid would
    /// have more than ~8 cells per point).
    pub fn build(points: &[Vec3], cell: f64) -> Self {
        Self::build_where(points, cell, |_| true)
    }

    /// [`Self::build`] over the points whose `skip` is false (the others are in no cell).
    pub fn build_masked(points: &[Vec3], skip: &[bool], cell: f64) -> Self {
        Self::build_where(points, cell, |i| !skip[i])
    }

    fn build_where(points: &[Vec3], cell: f64, keep: impl Fn(usize) -> bool) -> Self {
        let kept = || (0..points.len()).filter(|&i| keep(i));
        let (lo, hi) = bounds(kept().map(|i| &points[i]));
        let g = GridIndex::fit(lo, hi, cell, 8 * points.len().max(1) + 64);
        let mut grid = CellGrid {
            grid: g,
            start: Vec::new(),
            items: Vec::new(),
        };
        let ncell = g.cells();
        let mut count = vec![0u32; ncell + 1];
        let cells: Vec<(u32, usize)> = kept()
            .map(|i| (i as u32, g.index(g.cell_of(points[i]))))
            .collect();
        for &(_, c) in &cells {
            count[c + 1] += 1;
        }
        for c in 0..ncell {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; cells.len()];
        for &(i, c) in &cells {
            items[fill[c] as usize] = i;
            fill[c] += 1;
        }
        grid.start = count;
        grid.items = items;
        grid
    }

    /// Call `f` for every point in the 27 cells around the cell of `p`, in a fixed order.
    #[inline]
    pub fn for_each_near(&self, p: Vec3, mut f: impl FnMut(u32)) {
        let g = &self.grid;
        let (c, dims) = (g.cell_of(p), g.dims());
        let range = |k: usize| c[k].saturating_sub(1)..=(c[k] + 1).min(dims[k] - 1);
        for z in range(2) {
            for y in range(1) {
                for x in range(0) {
                    let idx = g.index([x, y, z]);
                    for &i in &self.items[self.start[idx] as usize..self.start[idx + 1] as usize] {
                        f(i);
                    }
                }
            }
        }
    }
}

fn bounds<'a>(points: impl Iterator<Item = &'a Vec3>) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f64::INFINITY);
    let mut hi = Vec3::splat(f64::NEG_INFINITY);
    for p in points.filter(|p| p.is_finite()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if lo.x > hi.x {
        (Vec3::ZERO, Vec3::ZERO)
    } else {
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    #[test]
    fn finds_every_pair_within_a_cell_side() {
        let mut rng = Rng::new(3);
        let mut pts: Vec<Vec3> = (0..500)
            .map(|_| Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()))
            .collect();
        pts.push(Vec3::new(50.0, -30.0, 7.0)); // a far outlier
        pts.push(Vec3::new(50.05, -30.0, 7.0));
        let cut = 0.1;
        let grid = CellGrid::build(&pts, cut);
        for (i, p) in pts.iter().enumerate() {
            let mut found = Vec::new();
            grid.for_each_near(*p, |j| found.push(j as usize));
            for (j, q) in pts.iter().enumerate() {
                if (*p - *q).length() < cut {
                    assert!(found.contains(&j), "{i} misses {j}");
                }
            }
        }
    }
}
