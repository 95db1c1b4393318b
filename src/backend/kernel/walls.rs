//! Walls in the kernel: planes, cylinders and triangle meshes, each grain's wall contacts
//! with their histories kept beside the grain.

use std::sync::Arc;

use super::cells::GridIndex;
use crate::contact::{ContactState, PairTable};
use crate::dynamics::{
    GrainForces, GrainState, StepStats, WallContact, evaluate_wall, wall_contact,
};
use crate::geometry::mesh::TriMeshData;
use crate::geometry::mesh_contact::{MeshContact, MeshTopology, sphere_mesh_contacts};
use crate::geometry::walls::{AnalyticContact, Cylinder, plane_contact};
use crate::math::Vec3;
use crate::model::{Model, WallShape};

/// A static uniform grid of triangles (by their bounding boxes) for candidate searches.
#[derive(Clone, Debug)]
pub struct TriangleGrid {
    grid: GridIndex,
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

/// A wall as the kernel evaluates it.
pub enum KernelWall {
    /// Plane through `point` with unit `normal` to the grains' side.
    Plane {
        /// A point of the plane.
        point: Vec3,
        /// Unit normal.
        normal: Vec3,
    },
    /// Analytic cylinder.
    Cylinder(Cylinder),
    /// Triangle mesh with its topology and candidate grid.
    Mesh {
        /// Triangles.
        mesh: Arc<TriMeshData>,
        /// Adjacency.
        topo: MeshTopology,
        /// Candidate grid.
        grid: TriangleGrid,
    },
}

/// Build the kernel walls of a model.
pub fn build_walls(model: &Model) -> Vec<KernelWall> {
    let r_max = model.grains.radius.iter().copied().fold(0.0, f64::max);
    model
        .walls
        .iter()
        .map(|w| match &w.shape {
            WallShape::Plane { point, normal } => KernelWall::Plane {
                point: *point,
                normal: *normal,
            },
            WallShape::Cylinder { .. } => {
                KernelWall::Cylinder(Cylinder::from_shape(&w.shape).expect("a cylinder"))
            }
            WallShape::Mesh { mesh, .. } => KernelWall::Mesh {
                mesh: mesh.clone(),
                topo: MeshTopology::new(mesh),
                grid: TriangleGrid::new(mesh, 4.0 * r_max.max(1e-6)),
            },
        })
        .collect()
}

/// For every grain, the walls within its radius plus `skin` (CSR: `start[i]..start[i+1]`
/// indexes `walls`). Rebuilt with the neighbour list: until the next rebuild no grain
/// moves more than half the skin, so no other wall can come into contact.
#[derive(Clone, Debug, Default)]
pub struct NearWalls {
    /// Offsets per grain.
    pub start: Vec<u32>,
    /// Wall indices.
    pub walls: Vec<u16>,
}

impl NearWalls {
    /// Build for the current positions.
    pub fn build(walls: &[KernelWall], s: &GrainState, skin: f64) -> Self {
        let mut near = NearWalls {
            start: Vec::with_capacity(s.len() + 1),
            walls: Vec::new(),
        };
        let mut tmp = Vec::new();
        let mut tris = Vec::new();
        for i in 0..s.len() {
            near.start.push(near.walls.len() as u32);
            let (c, reach) = (s.x[i], s.radius[i] + skin);
            for (w, wall) in walls.iter().enumerate() {
                let close = match wall {
                    KernelWall::Plane { point, normal } => (c - *point).dot(*normal) < reach,
                    KernelWall::Cylinder(cyl) => {
                        tmp.clear();
                        cyl.contacts(c, reach, &mut tmp);
                        !tmp.is_empty()
                    }
                    KernelWall::Mesh { grid, .. } => {
                        grid.candidates(c, reach, &mut tris);
                        !tris.is_empty()
                    }
                };
                if close {
                    near.walls.push(w as u16);
                }
            }
        }
        near.start.push(near.walls.len() as u32);
        near
    }

    /// The walls near grain i.
    #[inline]
    pub fn of(&self, i: usize) -> &[u16] {
        &self.walls[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// A wall contact history of one grain.
#[derive(Clone, Copy, Debug)]
pub struct WallSlot {
    wall: u32,
    sub: u32,
    step: u64,
    state: ContactState,
}

/// Scratch buffers of one worker.
#[derive(Default)]
pub struct Scratch {
    tris: Vec<u32>,
    mesh: Vec<MeshContact>,
    analytic: Vec<AnalyticContact>,
    nbrs: Vec<u32>,
}

/// Settings of a wall evaluation.
pub struct WallPass<'a> {
    /// Walls.
    pub walls: &'a [KernelWall],
    /// Wall materials.
    pub wall_material: &'a [u16],
    /// Laws.
    pub laws: &'a PairTable,
    /// Time step (s).
    pub dt: f64,
    /// Edge-impulse correction on.
    pub correct: bool,
    /// Evaluation counter (for the slots' liveness).
    pub step: u64,
}

impl WallPass<'_> {
    /// All wall contacts of grain `i`; updates its slots and drops the ended ones.
    pub fn grain(
        &self,
        s: &GrainState,
        i: usize,
        near: &[u16],
        slots: &mut Vec<WallSlot>,
        scr: &mut Scratch,
    ) -> (GrainForces, StepStats) {
        let (c, r) = (s.x[i], s.radius[i]);
        let mut acc = GrainForces::default();
        let mut stats = StepStats::default();
        if near.is_empty() {
            slots.clear();
            return (acc, stats);
        }
        for &w in near {
            let (w, wall) = (w as usize, &self.walls[w as usize]);
            match wall {
                KernelWall::Plane { point, normal } => {
                    if let Some(pc) = plane_contact(c, r, *point, *normal) {
                        self.one(s, i, w, &pc, Vec3::ZERO, &[], slots, &mut acc, &mut stats);
                    }
                }
                KernelWall::Cylinder(cyl) => {
                    scr.analytic.clear();
                    cyl.contacts(c, r, &mut scr.analytic);
                    for pc in &scr.analytic {
                        let v = cyl.velocity_at(c + (r - pc.overlap) * pc.normal);
                        self.one(s, i, w, pc, v, &[], slots, &mut acc, &mut stats);
                    }
                }
                KernelWall::Mesh { mesh, topo, grid } => {
                    grid.candidates(c, r, &mut scr.tris);
                    scr.mesh.clear();
                    sphere_mesh_contacts(c, r, mesh, topo, &scr.tris, &mut scr.mesh);
                    for mc in &scr.mesh {
                        scr.nbrs.clear();
                        for v in mesh.triangles[mc.triangle as usize] {
                            scr.nbrs.extend_from_slice(topo.vertex_triangles(v));
                        }
                        let pc = AnalyticContact {
                            feature: mc.triangle,
                            normal: -mc.normal,
                            overlap: mc.overlap,
                        };
                        self.one(
                            s,
                            i,
                            w,
                            &pc,
                            Vec3::ZERO,
                            &scr.nbrs,
                            slots,
                            &mut acc,
                            &mut stats,
                        );
                    }
                }
            }
        }
        slots.retain(|sl| sl.step == self.step);
        (acc, stats)
    }

    #[allow(clippy::too_many_arguments)]
    fn one(
        &self,
        s: &GrainState,
        i: usize,
        w: usize,
        pc: &AnalyticContact,
        wall_velocity: Vec3,
        neighbours: &[u32],
        slots: &mut Vec<WallSlot>,
        acc: &mut GrainForces,
        stats: &mut StepStats,
    ) {
        let (wall, sub) = (w as u32, pc.feature);
        let mut idx = slots.iter().position(|sl| sl.wall == wall && sl.sub == sub);
        let mut new = idx.is_none();
        if idx.is_none() && !neighbours.is_empty() {
            // a mesh contact moving onto an adjacent triangle keeps its history
            idx = slots.iter().position(|sl| {
                sl.wall == wall
                    && sl.step + 1 == self.step
                    && sl.sub != sub
                    && neighbours.contains(&sl.sub)
            });
            if let Some(k) = idx {
                slots[k].sub = sub;
                new = false;
            }
        }
        let k = idx.unwrap_or_else(|| {
            slots.push(WallSlot {
                wall,
                sub,
                step: self.step,
                state: ContactState::default(),
            });
            slots.len() - 1
        });
        slots[k].step = self.step;
        let wc = WallContact {
            wall: w,
            sub,
            normal: pc.normal,
            overlap: pc.overlap,
            wall_velocity,
        };
        let pair = wall_contact(s, i, &wc, self.dt);
        let law = self.laws.get(s.material[i], self.wall_material[w]);
        let g = evaluate_wall(&pair, law, &mut slots[k].state, new, self.dt, self.correct);
        acc.force += g.force;
        acc.torque += g.torque;
        acc.impulse += g.impulse;
        stats.wall_contacts += 1;
        stats.max_overlap_over_d = stats
            .max_overlap_over_d
            .max(pc.overlap / (2.0 * r_of(s, i)));
    }
}

#[inline]
fn r_of(s: &GrainState, i: usize) -> f64 {
    s.radius[i]
}
