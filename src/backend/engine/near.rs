//! The grains near some wall, with those walls, their candidate triangles and their
//! wall-contact histories and loads: the wall side of the Verlet list.

use rayon::prelude::*;

use super::Search;
use super::walls::{EngineWall, WallGeom, WallSlot, pose_of, walls_moved};
use crate::dynamics::GrainState;
use crate::dynamics::ledger::WallLoad;
use crate::geometry::mesh::TriMeshData;
use crate::geometry::triangle::closest_point;
use crate::math::Vec3;
use crate::model::Pose;

/// The grains within the skin of some wall, with those walls and their wall-contact
/// histories. Rebuilt with the neighbour list: until the next rebuild no grain moves more
/// than half the skin, so no other grain or wall can come into contact. Grains far from
/// every wall (the inside of a bed) cost nothing in the wall pass.
#[derive(Clone, Debug)]
pub struct NearWalls {
    /// The grains near a wall, increasing.
    pub grains: Vec<u32>,
    /// `start[k]..start[k+1]` indexes `walls` for `grains[k]`.
    start: Vec<u32>,
    /// Wall indices.
    walls: Vec<u16>,
    /// `tri_start[e]..tri_start[e+1]` indexes `tris` for the entry `walls[e]`: the
    /// triangles of a mesh wall within the grain's radius plus the skin at the rebuild
    /// (none for an analytic wall). Like the list, valid until a grain or a wall has
    /// moved half the skin: a step tests only these, with no search.
    tri_start: Vec<u32>,
    /// Triangle ids.
    tris: Vec<u32>,
    /// Wall-contact histories, by position in `grains`.
    slots: Vec<Vec<WallSlot>>,
    /// What each wall of `walls` gave its grain since the last rebuild.
    loads: Vec<WallLoad>,
    /// What each wall gave the grains before the last rebuild, by wall index.
    totals: Vec<WallLoad>,
    /// The time (s) of the positions and wall poses of the last rebuild.
    ref_time: f64,
}

impl Default for NearWalls {
    /// No grain near a wall: the prefix arrays hold their one 0.
    fn default() -> Self {
        Self {
            grains: Vec::new(),
            start: vec![0],
            walls: Vec::new(),
            tri_start: vec![0],
            tris: Vec::new(),
            slots: Vec::new(),
            loads: Vec::new(),
            totals: Vec::new(),
            ref_time: 0.0,
        }
    }
}

/// [`NearWalls`] split into its index (read-only) and its histories.
pub struct NearParts<'a> {
    /// The near grains, increasing.
    pub grains: &'a [u32],
    /// `start[k]..start[k+1]` indexes `walls` for `grains[k]`.
    pub start: &'a [u32],
    /// Wall indices.
    pub walls: &'a [u16],
    /// Each entry's candidate triangles (see [`NearWalls`]).
    pub tri_start: &'a [u32],
    /// Triangle ids.
    pub tris: &'a [u32],
    /// Wall-contact histories, by position in `grains`.
    pub slots: &'a mut [Vec<WallSlot>],
    /// The loads of `walls` (see [`NearWalls`]).
    pub loads: &'a mut [WallLoad],
}

impl NearWalls {
    /// Whether some wall has moved half the skin since the last rebuild, at `time`.
    pub fn walls_moved(&self, walls: &[EngineWall], time: f64, skin: f64) -> bool {
        walls_moved(walls, self.ref_time, time, skin)
    }

    /// The time of the last rebuild's positions (s).
    pub fn ref_time(&self) -> f64 {
        self.ref_time
    }

    /// Rebuild for the current positions (at `time`, the walls at `poses` from
    /// [`poses_at`]), carrying the histories of grains that stay near.
    pub fn rebuild<S: Search>(
        &mut self,
        walls: &[EngineWall],
        poses: &[Pose],
        search: &S,
        s: &GrainState,
        skin: f64,
        time: f64,
    ) {
        self.ref_time = time;
        self.fold_loads(walls.len());
        if walls.is_empty() {
            // no wall: no grain is near one, and the prefix arrays hold their one 0
            self.grains.clear();
            self.slots.clear();
            self.loads.clear();
            self.walls.clear();
            self.tris.clear();
            self.start.clear();
            self.start.push(0);
            self.tri_start.clear();
            self.tri_start.push(0);
            return;
        }
        let old_grains = std::mem::take(&mut self.grains);
        let mut old_slots = std::mem::take(&mut self.slots);
        self.start.clear();
        self.walls.clear();
        self.tri_start.clear();
        self.tris.clear();
        // which walls each grain is near, with the triangles of a mesh in reach, on the
        // current pool; then the lists assembled in grain order
        let near: Vec<Vec<(u16, Vec<u32>)>> = (0..s.len())
            .into_par_iter()
            .with_min_len(512)
            .map_init(
                || (Vec::new(), Vec::new()),
                |(tmp, cand), i| {
                    let mut out = Vec::new();
                    if !s.present(i) {
                        return out;
                    }
                    let (x, reach) = (s.x[i], s.radius[i] + skin);
                    for (w, wall) in walls.iter().enumerate() {
                        let c = pose_of(poses, w).to_own(x);
                        match &wall.geom {
                            WallGeom::Plane { point, normal } => {
                                if (c - *point).dot(*normal) < reach {
                                    out.push((w as u16, Vec::new()));
                                }
                            }
                            WallGeom::Cylinder(cyl) => {
                                // shut, the bottom reaches every grain the open one does
                                tmp.clear();
                                cyl.at(time).contacts(c, reach, tmp);
                                if !tmp.is_empty() {
                                    out.push((w as u16, Vec::new()));
                                }
                            }
                            WallGeom::Mesh { mesh, .. } => {
                                if search.may_touch_mesh(w, i) {
                                    search.triangles(w, c, reach, cand);
                                    let t = within(mesh, cand, c, reach);
                                    if !t.is_empty() {
                                        out.push((w as u16, t));
                                    }
                                }
                            }
                        }
                    }
                    out
                },
            )
            .collect();
        let mut k_old = 0;
        for (i, entries) in near.into_iter().enumerate() {
            if entries.is_empty() {
                continue;
            }
            while k_old < old_grains.len() && (old_grains[k_old] as usize) < i {
                k_old += 1;
            }
            self.start.push(self.walls.len() as u32);
            self.grains.push(i as u32);
            for (w, t) in entries {
                self.walls.push(w);
                self.tri_start.push(self.tris.len() as u32);
                self.tris.extend_from_slice(&t);
            }
            let carried = (k_old < old_grains.len() && old_grains[k_old] as usize == i)
                .then(|| std::mem::take(&mut old_slots[k_old]));
            self.slots.push(carried.unwrap_or_default());
        }
        self.tri_start.push(self.tris.len() as u32);
        self.start.push(self.walls.len() as u32);
        self.loads.clear();
        self.loads.resize(self.walls.len(), WallLoad::default());
    }

    /// Move the loads since the last rebuild into the totals (integer sums: when this
    /// happens changes nothing).
    fn fold_loads(&mut self, n_walls: usize) {
        self.totals.resize(n_walls, WallLoad::default());
        for (w, l) in self.walls.iter().zip(&self.loads) {
            self.totals[*w as usize].merge(l);
        }
        self.loads.iter_mut().for_each(|l| *l = WallLoad::default());
    }

    /// What each of the `n_walls` walls gave the grains since the start of the run.
    pub fn wall_loads(&self, n_walls: usize) -> Vec<WallLoad> {
        let mut t = self.totals.clone();
        t.resize(n_walls, WallLoad::default());
        for (w, l) in self.walls.iter().zip(&self.loads) {
            t[*w as usize].merge(l);
        }
        t
    }

    /// Start the totals from `loads` (a checkpoint's).
    pub fn set_wall_loads(&mut self, loads: Vec<WallLoad>) {
        self.totals = loads;
        self.loads.iter_mut().for_each(|l| *l = WallLoad::default());
    }

    /// Its parts, for a team evaluation.
    pub fn split(&mut self) -> NearParts<'_> {
        NearParts {
            grains: &self.grains,
            start: &self.start,
            walls: &self.walls,
            tri_start: &self.tri_start,
            tris: &self.tris,
            slots: &mut self.slots,
            loads: &mut self.loads,
        }
    }

    /// Each near grain with its wall-contact histories (a checkpoint's part).
    pub fn histories(&self) -> Vec<(u32, Vec<WallSlot>)> {
        let slots = self.grains.iter().zip(&self.slots);
        slots
            .filter(|(_, sl)| !sl.is_empty())
            .map(|(g, sl)| (*g, sl.clone()))
            .collect()
    }

    /// Take up `near` (from [`Self::histories`]) for the next [`Self::rebuild`] to carry.
    pub fn carry(&mut self, near: Vec<(u32, Vec<WallSlot>)>) {
        (self.grains, self.slots) = near.into_iter().unzip();
        self.ref_time = f64::NEG_INFINITY;
        self.start.clear();
        self.walls.clear();
        self.tri_start.clear();
        self.tris.clear();
        self.loads.clear();
    }

    /// The (wall, feature) keys of grain `i`'s wall contacts at the last evaluation.
    pub fn features(&self, i: usize) -> Vec<(u32, u32)> {
        match self.grains.binary_search(&(i as u32)) {
            Ok(k) => self.slots[k].iter().map(|sl| (sl.wall, sl.sub)).collect(),
            Err(_) => Vec::new(),
        }
    }
}

/// The triangles of `tris` (of `mesh`) that come within `reach` of `c` (a search offers
/// triangles by their boxes, which for a big triangle reach far past it), in order.
fn within(mesh: &TriMeshData, tris: &[u32], c: Vec3, reach: f64) -> Vec<u32> {
    tris.iter()
        .copied()
        .filter(|&t| {
            let [a, b, d] = mesh.triangles[t as usize].map(|v| mesh.vertices[v as usize]);
            (closest_point(c, a, b, d).0 - c).length_squared() < reach * reach
        })
        .collect()
}

/// One near grain's entries: its walls and their candidate triangles.
#[derive(Clone, Copy)]
pub struct Entries<'a> {
    /// Wall indices.
    pub walls: &'a [u16],
    /// `tri_start[e]..tri_start[e+1]` indexes `tris` for `walls[e]` (one more than walls).
    pub tri_start: &'a [u32],
    /// Triangle ids (of the whole list).
    pub tris: &'a [u32],
}

impl Entries<'_> {
    /// The candidate triangles of entry `e`.
    #[inline]
    pub fn triangles(&self, e: usize) -> &[u32] {
        &self.tris[self.tri_start[e] as usize..self.tri_start[e + 1] as usize]
    }
}
