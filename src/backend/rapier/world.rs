//! The Rapier collider world and its broad phase as the engine's contact search.

use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::prelude::*;
use rustc_hash::FxHashSet;

use crate::backend::engine::{Engine, EngineOptions, Search, default_skin};
use crate::dynamics::GrainState;
use crate::dynamics::clumps::Clumps;
use crate::math::Vec3;
use crate::model::{Model, NO_CLUMP, WallShape};

/// The Rapier backend.
pub type RapierBackend = Engine<RapierSearch>;

/// Build the Rapier backend for `model`.
pub fn rapier_backend(model: &Model, opts: EngineOptions) -> RapierBackend {
    let skin = opts.skin_m.unwrap_or_else(|| default_skin(model));
    Engine::new(model, RapierSearch::new(model, skin), opts)
}

/// What a collider stands for: a grain's or a clump's broad-phase key (see
/// [`RapierSearch::key`]), or a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Owner {
    Grain(u32),
    Wall(u32),
}

/// Rapier's colliders and broad phase over the grains and mesh walls.
pub struct RapierSearch {
    params: IntegrationParameters,
    broad_phase: BroadPhaseBvh,
    colliders: ColliderSet,
    /// Parentless colliders need no bodies; the broad phase still asks for the set.
    bodies: RigidBodySet,
    /// The ball collider of each free sphere, then the compound collider of each clump
    /// (by broad-phase key: see [`Self::key`]).
    grain_colliders: Vec<ColliderHandle>,
    /// The kinematic body carrying each clump's compound collider.
    clump_bodies: Vec<RigidBodyHandle>,
    /// The broad-phase key of each grain: its own index for a free sphere, the grain
    /// count plus its clump's index for a clump's sphere (whose one collider is the
    /// clump's).
    key: Vec<u32>,
    /// The grains of each key.
    key_grains: Vec<std::ops::Range<u32>>,
    /// A trimesh collider per wall (None for walls that are not meshes).
    mesh_colliders: Vec<Option<ColliderHandle>>,
    /// The kinematic body carrying each moving mesh wall's collider.
    wall_bodies: Vec<Option<RigidBodyHandle>>,
    /// Owner of each collider, by the handle's index.
    owners: Vec<Owner>,
    /// Overlapping grain–grain boxes (`i << 32 | j`, i < j), kept from the events.
    grain_pairs: FxHashSet<u64>,
    /// Overlapping grain–mesh boxes (`wall << 32 | grain`).
    mesh_pairs: FxHashSet<u64>,
    events: Vec<BroadPhasePairEvent>,
    /// The `contact_skin` the ball colliders carry (half the list skin).
    half_skin: f64,
    /// Meshes are inserted into the broad phase with the first update.
    first_update: bool,
}

impl RapierSearch {
    /// Colliders for `model`'s grains (balls grown by `skin / 2`) and mesh walls.
    pub fn new(model: &Model, skin: f64) -> Self {
        let g = &model.grains;
        let mean_d = if g.is_empty() {
            1.0
        } else {
            2.0 * g.radius.iter().sum::<f64>() / g.len() as f64
        };
        // the broad phase's change-detection margin is 0.04 length_unit: a small
        // fraction of a grain (rapier-notes.md, "Scale")
        let params = IntegrationParameters {
            length_unit: mean_d,
            ..Default::default()
        };
        let mut colliders = ColliderSet::with_capacity(g.len() + model.walls.len());
        let mut owners = Vec::with_capacity(g.len() + model.walls.len());
        let mut grain_colliders = Vec::with_capacity(g.len());
        let half_skin = 0.5 * skin;
        let mut bodies = RigidBodySet::new();
        let n = g.len() as u32;
        let mut key: Vec<u32> = (0..n).collect();
        let mut key_grains: Vec<std::ops::Range<u32>> = (0..n).map(|i| i..i + 1).collect();
        for i in 0..g.len() {
            if g.clump.get(i).is_some_and(|&c| c != NO_CLUMP) {
                // a placeholder: a clump's sphere has no collider of its own
                grain_colliders.push(ColliderHandle::invalid());
                continue;
            }
            // parentless colliders count as fixed: pair them anyway
            let co = ColliderBuilder::ball(g.radius[i])
                .translation(g.position[i])
                .contact_skin(half_skin)
                .active_collision_types(ActiveCollisionTypes::all())
                .build();
            grain_colliders.push(colliders.insert(co));
            owners.push(Owner::Grain(i as u32));
        }
        // each clump: one kinematic body at its centre of mass in its principal frame,
        // carrying a compound collider of its balls; the engine integrates the clump and
        // the body is only placed (`update`)
        let state = Clumps::new(g, &model.materials);
        let mut clump_bodies = Vec::with_capacity(state.len());
        for c in 0..state.len() {
            let members = state.members(c);
            let balls: Vec<(Pose, SharedShape)> = members
                .clone()
                .map(|k| {
                    (
                        Pose::from_translation(state.offset[k]),
                        SharedShape::ball(g.radius[k]),
                    )
                })
                .collect();
            let body = RigidBodyBuilder::kinematic_position_based()
                .pose(Pose::from_parts(state.x[c], state.q[c]))
                .build();
            let h = bodies.insert(body);
            let co = ColliderBuilder::compound(balls)
                .contact_skin(half_skin)
                .active_collision_types(ActiveCollisionTypes::all())
                .build();
            let k = n + c as u32;
            grain_colliders.push(colliders.insert_with_parent(co, h, &mut bodies));
            owners.push(Owner::Grain(k));
            clump_bodies.push(h);
            members.clone().for_each(|m| key[m] = k);
            key_grains.push(members.start as u32..members.end as u32);
        }
        let mut mesh_colliders = Vec::with_capacity(model.walls.len());
        let mut wall_bodies = Vec::with_capacity(model.walls.len());
        for (w, wall) in model.walls.iter().enumerate() {
            let mut body = None;
            let handle = match &wall.shape {
                WallShape::Mesh { mesh, .. } => {
                    // a validated mesh is non-empty with indices in range, so parry takes
                    // it; no flags: parry keeps our triangle order (contact keys use it)
                    let co = ColliderBuilder::trimesh_with_flags(
                        mesh.vertices.clone(),
                        mesh.triangles.clone(),
                        TriMeshFlags::empty(),
                    )
                    .expect("validated mesh")
                    .contact_skin(half_skin)
                    .active_collision_types(ActiveCollisionTypes::all())
                    .build();
                    owners.push(Owner::Wall(w as u32));
                    if wall.moves() {
                        // a moving mesh (or a body's) rides a kinematic body, placed at its pose before
                        // each rebuild (`place_walls`); its triangles stay in its own frame
                        let h = bodies.insert(RigidBodyBuilder::kinematic_position_based());
                        body = Some(h);
                        Some(colliders.insert_with_parent(co, h, &mut bodies))
                    } else {
                        Some(colliders.insert(co))
                    }
                }
                _ => None,
            };
            mesh_colliders.push(handle);
            wall_bodies.push(body);
        }
        RapierSearch {
            params,
            broad_phase: BroadPhaseBvh::new(),
            colliders,
            bodies,
            grain_colliders,
            clump_bodies,
            key,
            key_grains,
            mesh_colliders,
            wall_bodies,
            owners,
            grain_pairs: FxHashSet::default(),
            mesh_pairs: FxHashSet::default(),
            events: Vec::new(),
            half_skin,
            first_update: true,
        }
    }

    fn owner(&self, h: ColliderHandle) -> Owner {
        self.owners[h.into_raw_parts().0 as usize]
    }

    /// Write the positions and run the broad phase; keep its pair events.
    fn update(&mut self, s: &GrainState, skin: f64) {
        let resize = 0.5 * skin != self.half_skin;
        self.half_skin = 0.5 * skin;
        let n = s.len();
        for (i, &h) in self.grain_colliders.iter().enumerate().take(n) {
            if !s.free(i) {
                continue;
            }
            let co = &mut self.colliders[h];
            // a grain gone through a sink stays where it left (its pairs are dropped)
            if s.present(i) {
                co.set_translation(s.x[i]);
            }
            if resize {
                co.set_contact_skin(self.half_skin);
            }
        }
        let cl = &s.clumps;
        for (c, &b) in self.clump_bodies.iter().enumerate() {
            if s.present(cl.first[c] as usize) {
                let pose = Pose::from_parts(cl.x[c], cl.q[c]);
                self.bodies[b].set_position(pose, false);
            }
            if resize {
                self.colliders[self.grain_colliders[n + c]].set_contact_skin(self.half_skin);
            }
        }
        if !self.clump_bodies.is_empty() {
            self.bodies
                .propagate_modified_body_positions_to_colliders(&mut self.colliders);
        }
        // the change flags are never cleared here (that is the pipeline's job), so the
        // set's own list would stop growing: name the moved colliders ourselves
        drop(self.colliders.take_modified());
        let mut modified: Vec<ColliderHandle> = self
            .grain_colliders
            .iter()
            .copied()
            .filter(|h| *h != ColliderHandle::invalid())
            .collect();
        if self.first_update {
            modified.extend(self.mesh_colliders.iter().flatten());
            self.first_update = false;
        } else {
            // moving meshes have been placed anew
            let moving = self.mesh_colliders.iter().zip(&self.wall_bodies);
            modified.extend(moving.filter(|(_, b)| b.is_some()).filter_map(|(c, _)| *c));
        }
        self.events.clear();
        self.broad_phase.update(
            &self.params,
            &self.colliders,
            &self.bodies,
            &modified,
            &[],
            &mut self.events,
        );
        let events = std::mem::take(&mut self.events);
        for ev in &events {
            let (pair, add) = match ev {
                BroadPhasePairEvent::AddPair(p) => (p, true),
                BroadPhasePairEvent::DeletePair(p) => (p, false),
            };
            let key = match (self.owner(pair.collider1), self.owner(pair.collider2)) {
                (Owner::Grain(a), Owner::Grain(b)) => {
                    let (i, j) = (a.min(b) as u64, a.max(b) as u64);
                    Some((true, i << 32 | j))
                }
                (Owner::Grain(a), Owner::Wall(w)) | (Owner::Wall(w), Owner::Grain(a)) => {
                    Some((false, (w as u64) << 32 | a as u64))
                }
                (Owner::Wall(_), Owner::Wall(_)) => None,
            };
            if let Some((grains, key)) = key {
                let set = if grains {
                    &mut self.grain_pairs
                } else {
                    &mut self.mesh_pairs
                };
                if add {
                    set.insert(key);
                } else {
                    set.remove(&key);
                }
            }
        }
        self.events = events;
    }
}

impl Search for RapierSearch {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn grain_pairs(&mut self, s: &GrainState, skin: f64, out: &mut Vec<[u32; 2]>) {
        self.update(s, skin);
        // a pair of keys stands for every pair of their grains (a clump's are several)
        for &k in &self.grain_pairs {
            let (a, b) = ((k >> 32) as usize, (k & 0xFFFF_FFFF) as usize);
            for i in self.key_grains[a].clone() {
                out.extend(self.key_grains[b].clone().map(|j| [i, j]));
            }
        }
    }

    /// Only grains whose box (a clump's: the clump's) the broad phase pairs with the
    /// mesh's.
    fn may_touch_mesh(&self, w: usize, i: usize) -> bool {
        self.mesh_pairs
            .contains(&((w as u64) << 32 | self.key[i] as u64))
    }

    fn place_walls(&mut self, poses: &[crate::model::Pose]) {
        for (body, pose) in self.wall_bodies.iter().zip(poses) {
            if let Some(h) = body {
                let p = Pose::from_parts(pose.shift, pose.rot);
                self.bodies[*h].set_position(p, false);
            }
        }
        self.bodies
            .propagate_modified_body_positions_to_colliders(&mut self.colliders);
    }

    /// Free spheres are keyed by slot: their colliders, keys and the pairs kept from
    /// the broad phase's events move with them; a clump keeps its key, and its spheres
    /// (together in the new order too) start at their first sphere's new slot.
    fn reorder(&mut self, from: &[u32], to: &[u32]) {
        let n = from.len();
        let free = |key: u32| (key as usize) < n;
        let rename = |key: u32| if free(key) { to[key as usize] } else { key };
        let colliders: Vec<ColliderHandle> = from
            .iter()
            .map(|&o| self.grain_colliders[o as usize])
            .collect();
        self.grain_colliders[..n].copy_from_slice(&colliders);
        self.key = from.iter().map(|&o| rename(self.key[o as usize])).collect();
        for (k, &h) in colliders.iter().enumerate() {
            if h != ColliderHandle::invalid() {
                self.owners[h.into_raw_parts().0 as usize] = Owner::Grain(k as u32);
            }
        }
        for (k, r) in self.key_grains.iter_mut().enumerate() {
            *r = if k < n {
                k as u32..k as u32 + 1
            } else {
                let start = to[r.start as usize];
                start..start + r.len() as u32
            };
        }
        let pair = |k: u64| {
            let (a, b) = (rename((k >> 32) as u32), rename(k as u32));
            (a.min(b) as u64) << 32 | a.max(b) as u64
        };
        self.grain_pairs = self.grain_pairs.iter().map(|&k| pair(k)).collect();
        let mesh = |k: u64| (k >> 32) << 32 | rename(k as u32) as u64;
        self.mesh_pairs = self.mesh_pairs.iter().map(|&k| mesh(k)).collect();
    }

    /// `c` in the mesh's own frame: its BVH is in the collider's local coordinates.
    fn triangles(&self, w: usize, c: Vec3, r: f64, out: &mut Vec<u32>) {
        out.clear();
        let Some(h) = self.mesh_colliders[w] else {
            return;
        };
        let Some(tri) = self.colliders[h].shape().as_trimesh() else {
            return;
        };
        let aabb = Aabb::new(c - Vec3::splat(r), c + Vec3::splat(r));
        out.extend(tri.bvh().intersect_aabb(&aabb));
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rng;

    /// Rapier's broad phase reports every pair closer than r_i + r_j + skin, through
    /// pairs appearing and disappearing as the grains move (the events kept in the pair
    /// set must stay a superset of the truth).
    #[test]
    fn reports_every_pair_within_the_skin() {
        let m = crate::experiments::build::small_bed(8, 4, 0.01, 0.0, 3);
        let mut s = GrainState::new(&m);
        let skin = 0.002;
        let mut search = RapierSearch::new(&m, skin);
        let mut rng = Rng::new(11);
        let mut out = Vec::new();
        let mut seen_pairs = 0;
        for round in 0..20 {
            out.clear();
            search.grain_pairs(&s, skin, &mut out);
            let got: FxHashSet<[u32; 2]> = out.iter().copied().collect();
            for i in 0..s.len() {
                for j in i + 1..s.len() {
                    let cut = s.radius[i] + s.radius[j] + skin;
                    if (s.x[j] - s.x[i]).length() < cut {
                        seen_pairs += 1;
                        assert!(
                            got.contains(&[i as u32, j as u32]),
                            "round {round}: pair ({i}, {j}) missed"
                        );
                    }
                }
            }
            // move every grain by up to 4 mm per axis: pairs come and go
            for x in &mut s.x {
                *x += Vec3::new(
                    rng.range(-0.004, 0.004),
                    rng.range(-0.004, 0.004),
                    rng.range(-0.004, 0.004),
                );
            }
        }
        assert!(
            seen_pairs > 2000,
            "too few close pairs to test: {seen_pairs}"
        );
    }
}
