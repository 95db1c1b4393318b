//! The reference kernel: an independent soft-sphere engine with no Rapier in it.
//!
//! Its contact search is a linked-cell grid over the grains (`cells.rs`) and a uniform
//! grid of triangles per mesh (`triangles.rs`); the force loop is the shared
//! [`Engine`](crate::backend::engine::Engine).

mod cells;
mod triangles;

pub use cells::{CellGrid, GridIndex};
pub use triangles::TriangleGrid;

use crate::backend::engine::{Engine, EngineOptions, Search};
use crate::dynamics::GrainState;
use crate::math::Vec3;
use crate::model::{Model, WallShape};

/// The kernel backend.
pub type KernelBackend = Engine<CellSearch>;

/// Build the kernel backend for `model`.
pub fn kernel_backend(model: &Model, opts: EngineOptions) -> KernelBackend {
    Engine::new(model, CellSearch::new(model), opts)
}

/// The kernel's contact search.
pub struct CellSearch {
    /// A triangle grid per wall (None for walls that are not meshes).
    triangle_grids: Vec<Option<TriangleGrid>>,
}

impl CellSearch {
    /// The search for `model`'s walls.
    pub fn new(model: &Model) -> Self {
        let r_max = model.grains.radius.iter().copied().fold(0.0, f64::max);
        let triangle_grids = model
            .walls
            .iter()
            .map(|w| match &w.shape {
                WallShape::Mesh { mesh, .. } => {
                    Some(TriangleGrid::new(mesh, 4.0 * r_max.max(1e-6)))
                }
                _ => None,
            })
            .collect();
        CellSearch { triangle_grids }
    }
}

impl Search for CellSearch {
    fn name(&self) -> &'static str {
        "kernel"
    }

    fn grain_pairs(&mut self, s: &GrainState, skin: f64, out: &mut Vec<[u32; 2]>) {
        use rayon::prelude::*;
        let r_max = s.radius.iter().copied().fold(0.0, f64::max);
        // grains gone through a sink are left out of the grid (they fall on, far below)
        let grid = if s.removed_count > 0 {
            CellGrid::build_masked(&s.x, &s.removed, 2.0 * r_max + skin)
        } else {
            CellGrid::build(&s.x, 2.0 * r_max + skin)
        };
        // per grain on the current pool; the engine sorts the pairs, so the order in
        // which the pieces arrive does not matter
        let pieces: Vec<Vec<[u32; 2]>> = (0..s.len())
            .into_par_iter()
            .with_min_len(1024)
            .fold(Vec::new, |mut v, i| {
                if !s.present(i) {
                    return v;
                }
                let (xi, ri) = (s.x[i], s.radius[i]);
                grid.for_each_near(xi, |j| {
                    let j = j as usize;
                    if j > i {
                        let cut = ri + s.radius[j] + skin;
                        if (s.x[j] - xi).length_squared() < cut * cut {
                            v.push([i as u32, j as u32]);
                        }
                    }
                });
                v
            })
            .collect();
        out.reserve(pieces.iter().map(Vec::len).sum());
        for p in pieces {
            out.extend_from_slice(&p);
        }
    }

    fn triangles(&self, w: usize, c: Vec3, r: f64, out: &mut Vec<u32>) {
        match &self.triangle_grids[w] {
            Some(grid) => grid.candidates(c, r, out),
            None => out.clear(),
        }
    }
}
