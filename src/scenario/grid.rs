//! A uniform hash grid of cubic cells for sphere overlap queries (random insertion and the
//! start-up overlap check), so that 10^5 grains are checked in linear time.

use rustc_hash::FxHashMap;

use crate::math::Vec3;

use super::fill::TOUCH_TOL;

/// Uniform hash grid of cubic cells for sphere overlap queries. Correct for spheres whose
/// diameters are all at most the cell size.
pub(crate) struct CellGrid {
    cell: f64,
    cells: FxHashMap<[i64; 3], Vec<u32>>,
}

impl CellGrid {
    /// An empty grid with cells of edge `cell` (m), the largest diameter to be stored.
    pub(crate) fn new(cell: f64) -> Self {
        let cell = if cell > 0.0 && cell.is_finite() {
            cell
        } else {
            1.0
        };
        CellGrid {
            cell,
            cells: FxHashMap::default(),
        }
    }

    fn key(&self, p: Vec3) -> [i64; 3] {
        (p / self.cell).floor().to_array().map(|c| c as i64)
    }

    /// Store sphere `id` centred at `p`.
    pub(crate) fn insert(&mut self, id: u32, p: Vec3) {
        let key = self.key(p);
        self.cells.entry(key).or_default().push(id);
    }

    /// The smallest stored id whose sphere overlaps the sphere (p, r), if any. Spheres are
    /// looked up in `positions`/`radii` by id.
    pub(crate) fn overlapping(
        &self,
        p: Vec3,
        r: f64,
        positions: &[Vec3],
        radii: &[f64],
    ) -> Option<u32> {
        let [x, y, z] = self.key(p);
        let mut best: Option<u32> = None;
        for dz in -1..=1i64 {
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let key = [
                        x.saturating_add(dx),
                        y.saturating_add(dy),
                        z.saturating_add(dz),
                    ];
                    let Some(ids) = self.cells.get(&key) else {
                        continue;
                    };
                    for &id in ids {
                        let (q, s) = (positions[id as usize], radii[id as usize]);
                        let reach = (r + s) * (1.0 - TOUCH_TOL);
                        if p.distance_squared(q) < reach * reach && best.is_none_or(|b| id < b) {
                            best = Some(id);
                        }
                    }
                }
            }
        }
        best
    }
}

/// The first overlapping pair `(i, j)`, `i < j`: the smallest `j` that overlaps an earlier
/// grain, with the smallest such `i`.
pub(crate) fn first_overlap(positions: &[Vec3], radii: &[f64]) -> Option<(usize, usize)> {
    let d_max = radii.iter().copied().fold(0.0, f64::max) * 2.0;
    let mut grid = CellGrid::new(d_max);
    for (j, (&p, &r)) in positions.iter().zip(radii).enumerate() {
        if let Some(i) = grid.overlapping(p, r, positions, radii) {
            return Some((i as usize, j));
        }
        grid.insert(j as u32, p);
    }
    None
}
