//! A static uniform grid of triangles, the reference kernel's candidate search on meshes.

use super::cells::GridIndex;
use crate::geometry::mesh::TriMeshData;
use crate::math::Vec3;

/// A static uniform grid of triangles (by their bounding boxes) for candidate searches.
#[derive(Clone, Debug)]
pub struct TriangleGrid {
    grid: GridIndex,
    /// Bounding box of all triangles: the clamped grid would offer the boundary cells'
    /// triangles to any point outside it.
    lo: Vec3,
    hi: Vec3,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    /// Bin the triangles of `mesh` into cells of side about `cell`.
    pub fn new(mesh: &TriMeshData, cell: f64) -> Self {
        let tri_box = |t: &[u32; 3]| {
            let p = t.map(|v| mesh.vertices[v as usize]);
            (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
        };
        let (mut lo, mut hi) = (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY));
        for t in &mesh.triangles {
            let (a, b) = tri_box(t);
            lo = lo.min(a);
            hi = hi.max(b);
        }
        let grid = GridIndex::fit(lo, hi, cell, 64 * mesh.triangles.len() + 64);
        let mut g = TriangleGrid {
            grid,
            lo,
            hi,
            start: Vec::new(),
            items: Vec::new(),
        };
        let mut cells: Vec<Vec<u32>> = vec![Vec::new(); grid.cells()];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let (a, b) = tri_box(tri);
            let (ca, cb) = (grid.cell_of(a), grid.cell_of(b));
            for z in ca[2]..=cb[2] {
                for y in ca[1]..=cb[1] {
                    for x in ca[0]..=cb[0] {
                        cells[grid.index([x, y, z])].push(t as u32);
                    }
                }
            }
        }
        g.start.push(0);
        for c in cells {
            g.items.extend(c);
            g.start.push(g.items.len() as u32);
        }
        g
    }

    /// Triangles whose cells overlap the box around a sphere, sorted, no duplicates.
    pub fn candidates(&self, c: Vec3, r: f64, out: &mut Vec<u32>) {
        out.clear();
        if (c + Vec3::splat(r)).cmplt(self.lo).any() || (c - Vec3::splat(r)).cmpgt(self.hi).any() {
            return;
        }
        let (ca, cb) = (
            self.grid.cell_of(c - Vec3::splat(r)),
            self.grid.cell_of(c + Vec3::splat(r)),
        );
        for z in ca[2]..=cb[2] {
            for y in ca[1]..=cb[1] {
                for x in ca[0]..=cb[0] {
                    let i = self.grid.index([x, y, z]);
                    out.extend_from_slice(
                        &self.items[self.start[i] as usize..self.start[i + 1] as usize],
                    );
                }
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}
