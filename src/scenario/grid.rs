//! A uniform grid of cubic cells for sphere overlap queries (random insertion and the
//! start-up overlap check), so that 10^5 grains are checked in linear time.
//!
//! Cells hold linked lists of entries. The list heads live in a dense array over the bounding
//! box when that takes at most [`DENSE_MAX_CELLS`] cells, else in a hash map (sparse scenes).

use rustc_hash::FxHashMap;

use crate::math::Vec3;
use crate::model::NO_CLUMP;

use super::fill::TOUCH_TOL;

/// Largest dense head array (4 bytes per cell).
const DENSE_MAX_CELLS: usize = 1 << 24;

/// End of a cell's list.
const NONE: u32 = u32::MAX;

enum Heads {
    Dense {
        origin: Vec3,
        dims: [i64; 3],
        heads: Vec<u32>,
    },
    Sparse(FxHashMap<[i64; 3], u32>),
}

/// Grid of cubic cells for sphere overlap queries. Correct for spheres whose diameters are
/// all at most the cell size and whose centres lie in the box given to [`CellGrid::new`].
pub(crate) struct CellGrid {
    cell: f64,
    heads: Heads,
    /// `(sphere id, next entry)` per stored sphere.
    entries: Vec<(u32, u32)>,
}

impl CellGrid {
    /// An empty grid with cells of edge `cell` (m, the largest diameter to be stored) for
    /// centres in the box `[lo, hi]`.
    pub(crate) fn new(cell: f64, lo: Vec3, hi: Vec3) -> Self {
        let cell = if cell > 0.0 && cell.is_finite() {
            cell
        } else {
            1.0
        };
        let cells_along = |l: f64| (l / cell).floor() + 3.0;
        let extent = (hi - lo).max(Vec3::ZERO);
        let count = extent
            .to_array()
            .iter()
            .map(|&l| cells_along(l))
            .product::<f64>();
        let heads = if lo.is_finite() && hi.is_finite() && count <= DENSE_MAX_CELLS as f64 {
            let dims = extent.to_array().map(|l| cells_along(l) as i64);
            Heads::Dense {
                origin: lo - Vec3::splat(cell),
                dims,
                heads: vec![NONE; count as usize],
            }
        } else {
            Heads::Sparse(FxHashMap::default())
        };
        CellGrid {
            cell,
            heads,
            entries: Vec::new(),
        }
    }

    fn key(&self, p: Vec3) -> [i64; 3] {
        match &self.heads {
            Heads::Dense { origin, dims, .. } => {
                let k = ((p - *origin) / self.cell).floor().to_array();
                [0, 1, 2].map(|i| (k[i] as i64).clamp(0, dims[i] - 1))
            }
            Heads::Sparse(_) => (p / self.cell).floor().to_array().map(|c| c as i64),
        }
    }

    fn head(&self, key: [i64; 3]) -> u32 {
        match &self.heads {
            Heads::Dense { dims, heads, .. } => {
                if (0..3).any(|i| key[i] < 0 || key[i] >= dims[i]) {
                    return NONE;
                }
                heads[((key[2] * dims[1] + key[1]) * dims[0] + key[0]) as usize]
            }
            Heads::Sparse(map) => map.get(&key).copied().unwrap_or(NONE),
        }
    }

    /// Store sphere `id` centred at `p`.
    pub(crate) fn insert(&mut self, id: u32, p: Vec3) {
        let key = self.key(p);
        let entry = self.entries.len() as u32;
        let slot = match &mut self.heads {
            Heads::Dense { dims, heads, .. } => {
                &mut heads[((key[2] * dims[1] + key[1]) * dims[0] + key[0]) as usize]
            }
            Heads::Sparse(map) => map.entry(key).or_insert(NONE),
        };
        let next = std::mem::replace(slot, entry);
        self.entries.push((id, next));
    }

    /// The smallest stored id whose sphere overlaps the sphere (p, r), if any (touching is
    /// not overlapping). Spheres are looked up in `positions`/`radii` by id.
    pub(crate) fn overlapping(
        &self,
        p: Vec3,
        r: f64,
        positions: &[Vec3],
        radii: &[f64],
        skip: impl Fn(u32) -> bool,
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
                    let mut at = self.head(key);
                    while let Some(&(id, next)) = self.entries.get(at as usize) {
                        let (q, s) = (positions[id as usize], radii[id as usize]);
                        let reach = (r + s) * (1.0 - TOUCH_TOL);
                        if p.distance_squared(q) < reach * reach
                            && best.is_none_or(|b| id < b)
                            && !skip(id)
                        {
                            best = Some(id);
                        }
                        at = next;
                    }
                }
            }
        }
        best
    }

    /// Whether any stored sphere overlaps the sphere (p, r) (touching is not overlapping).
    pub(crate) fn any_overlap(&self, p: Vec3, r: f64, positions: &[Vec3], radii: &[f64]) -> bool {
        let [x, y, z] = self.key(p);
        // the centre cell first: that is where a collision is most likely
        for (dx, dy, dz) in std::iter::once((0, 0, 0)).chain(NEIGHBOURS) {
            let key = [
                x.saturating_add(dx),
                y.saturating_add(dy),
                z.saturating_add(dz),
            ];
            let mut at = self.head(key);
            while let Some(&(id, next)) = self.entries.get(at as usize) {
                let (q, s) = (positions[id as usize], radii[id as usize]);
                let reach = (r + s) * (1.0 - TOUCH_TOL);
                if p.distance_squared(q) < reach * reach {
                    return true;
                }
                at = next;
            }
        }
        false
    }
}

/// The 26 neighbours of a cell.
const NEIGHBOURS: [(i64, i64, i64); 26] = {
    let mut out = [(0, 0, 0); 26];
    let mut n = 0;
    let mut i = 0;
    while i < 27 {
        let d = (
            (i % 3) as i64 - 1,
            ((i / 3) % 3) as i64 - 1,
            (i / 9) as i64 - 1,
        );
        if !(d.0 == 0 && d.1 == 0 && d.2 == 0) {
            out[n] = d;
            n += 1;
        }
        i += 1;
    }
    out
};

/// The first overlapping pair `(i, j)`, `i < j`: the smallest `j` that overlaps an earlier
/// grain, with the smallest such `i`.
#[cfg(test)]
pub(crate) fn first_overlap(positions: &[Vec3], radii: &[f64]) -> Option<(usize, usize)> {
    first_overlap_apart(positions, radii, &[])
}

/// [`first_overlap`] among grains of different `groups` (the spheres of one clump overlap
/// by design): two grains of one group other than [`NO_CLUMP`] are never a pair. An empty
/// `groups` puts every grain in its own.
pub(crate) fn first_overlap_apart(
    positions: &[Vec3],
    radii: &[f64],
    groups: &[u32],
) -> Option<(usize, usize)> {
    let d_max = radii.iter().copied().fold(0.0, f64::max) * 2.0;
    let lo = positions.iter().copied().fold(Vec3::INFINITY, Vec3::min);
    let hi = positions
        .iter()
        .copied()
        .fold(Vec3::NEG_INFINITY, Vec3::max);
    let mut grid = CellGrid::new(d_max, lo, hi);
    for (j, (&p, &r)) in positions.iter().zip(radii).enumerate() {
        let group = groups.get(j).copied().unwrap_or(NO_CLUMP);
        let same = |i: u32| group != NO_CLUMP && groups[i as usize] == group;
        if let Some(i) = grid.overlapping(p, r, positions, radii, same) {
            return Some((i as usize, j));
        }
        grid.insert(j as u32, p);
    }
    None
}
