//! Building the Rapier world from a model, and the backend's force evaluation.

use std::sync::Arc;

use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::prelude::*;

use super::DemHooks;
use crate::backend::Backend;
use crate::dynamics::{GrainState, Interactions, WallContact};
use crate::geometry::mesh::TriMeshData;
use crate::geometry::mesh_contact::{MeshContact, MeshTopology, sphere_mesh_contacts};
use crate::geometry::walls::{AnalyticContact, Cylinder, plane_contact};
use crate::math::Vec3;
use crate::model::{Model, WallShape};

/// Collider user data: the low 32 bits an index, the tag above says grain or wall.
const WALL_TAG: u128 = 1 << 64;

/// A wall as the backend evaluates it.
enum WallGeom {
    Plane {
        point: Vec3,
        normal: Vec3,
    },
    Cylinder(Cylinder),
    Mesh {
        mesh: Arc<TriMeshData>,
        topo: MeshTopology,
        collider: ColliderHandle,
    },
}

/// The Rapier-backed world (see the module documentation of `backend::rapier`).
pub struct RapierBackend {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    grain_bodies: Vec<RigidBodyHandle>,
    walls: Vec<WallGeom>,
    /// Walls not handled through Rapier pairs (cylinders), evaluated for every grain.
    analytic: Vec<usize>,
    pairs: Vec<(u32, u32)>,
    scratch_analytic: Vec<AnalyticContact>,
    scratch_mesh: Vec<MeshContact>,
    scratch_tris: Vec<u32>,
    scratch_nbrs: Vec<u32>,
}

impl RapierBackend {
    /// Build the world: one dynamic body with a ball collider per grain, walls on one
    /// fixed body (half-spaces, triangle meshes).
    pub fn new(model: &Model) -> Self {
        let g = &model.grains;
        let mean_d = if g.is_empty() {
            1.0
        } else {
            2.0 * g.radius.iter().sum::<f64>() / g.len() as f64
        };
        let params = IntegrationParameters {
            dt: 0.0,
            length_unit: mean_d,
            ..Default::default()
        };
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut grain_bodies = Vec::with_capacity(g.len());
        for i in 0..g.len() {
            let body = RigidBodyBuilder::dynamic()
                .translation(g.position[i])
                .can_sleep(false)
                .build();
            let h = bodies.insert(body);
            let co = ColliderBuilder::ball(g.radius[i])
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .user_data(i as u128)
                .build();
            colliders.insert_with_parent(co, h, &mut bodies);
            grain_bodies.push(h);
        }
        let ground = bodies.insert(RigidBodyBuilder::fixed().build());
        let mut walls = Vec::new();
        let mut analytic = Vec::new();
        for (w, wall) in model.walls.iter().enumerate() {
            let tag = WALL_TAG | w as u128;
            let with_hooks = |b: ColliderBuilder| {
                b.active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                    .user_data(tag)
                    .build()
            };
            match &wall.shape {
                WallShape::Plane { point, normal } => {
                    let co = with_hooks(
                        ColliderBuilder::halfspace(rapier3d_f64::na::Unit::new_unchecked(*normal))
                            .translation(*point),
                    );
                    colliders.insert_with_parent(co, ground, &mut bodies);
                    walls.push(WallGeom::Plane {
                        point: *point,
                        normal: *normal,
                    });
                }
                WallShape::Cylinder { .. } => {
                    analytic.push(w);
                    walls.push(WallGeom::Cylinder(
                        Cylinder::from_shape(&wall.shape).expect("a cylinder"),
                    ));
                }
                WallShape::Mesh { mesh, .. } => {
                    // the validated mesh is non-empty with indices in range, so parry accepts it;
                    // no flags: parry must keep our triangle order (contact keys use it)
                    let builder = ColliderBuilder::trimesh_with_flags(
                        mesh.vertices.clone(),
                        mesh.triangles.clone(),
                        TriMeshFlags::empty(),
                    )
                    .expect("validated mesh");
                    let h = colliders.insert_with_parent(with_hooks(builder), ground, &mut bodies);
                    walls.push(WallGeom::Mesh {
                        mesh: mesh.clone(),
                        topo: MeshTopology::new(mesh),
                        collider: h,
                    });
                }
            }
        }
        RapierBackend {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            grain_bodies,
            walls,
            analytic,
            pairs: Vec::new(),
            scratch_analytic: Vec::new(),
            scratch_mesh: Vec::new(),
            scratch_tris: Vec::new(),
            scratch_nbrs: Vec::new(),
        }
    }

    /// Number of candidate pairs the broad phase reported in the last evaluation.
    pub fn candidate_pairs(&self) -> usize {
        self.pairs.len()
    }

    /// Write positions and run the zero-length pipeline step (broad phase only).
    fn detect(&mut self, s: &GrainState) {
        for (i, h) in self.grain_bodies.iter().enumerate() {
            self.bodies[*h].set_translation(s.x[i], false);
        }
        self.pipeline.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &DemHooks,
            &(),
        );
        self.pairs.clear();
        for pair in self.narrow_phase.contact_pairs() {
            let a = self.colliders[pair.collider1].user_data;
            let b = self.colliders[pair.collider2].user_data;
            // grains carry their index; walls WALL_TAG | index. Encode walls as u32::MAX - w.
            let enc = |u: u128| {
                if u & WALL_TAG != 0 {
                    u32::MAX - (u as u32)
                } else {
                    u as u32
                }
            };
            self.pairs.push((enc(a), enc(b)));
        }
    }
}

impl Backend for RapierBackend {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn compute_forces(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        self.detect(s);
        ia.begin(s);
        let n = s.len() as u32;
        let pairs = std::mem::take(&mut self.pairs);
        for &(a, b) in &pairs {
            match (a < n, b < n) {
                (true, true) => ia.grain_grain(s, a as usize, b as usize),
                (true, false) => self.grain_wall(s, ia, a as usize, (u32::MAX - b) as usize),
                (false, true) => self.grain_wall(s, ia, b as usize, (u32::MAX - a) as usize),
                (false, false) => {}
            }
        }
        self.pairs = pairs;
        for k in 0..self.analytic.len() {
            let w = self.analytic[k];
            if let WallGeom::Cylinder(cyl) = &self.walls[w] {
                for i in 0..s.len() {
                    self.scratch_analytic.clear();
                    cyl.contacts(s.x[i], s.radius[i], &mut self.scratch_analytic);
                    for c in &self.scratch_analytic {
                        let at = s.x[i] + (s.radius[i] - c.overlap) * c.normal;
                        let wall_velocity = cyl.velocity_at(at);
                        let wc = WallContact {
                            wall: w,
                            sub: c.feature,
                            normal: c.normal,
                            overlap: c.overlap,
                            wall_velocity,
                        };
                        ia.grain_wall(s, i, &wc);
                    }
                }
            }
        }
        ia.end();
    }
}

impl RapierBackend {
    fn grain_wall(&mut self, s: &mut GrainState, ia: &mut Interactions, i: usize, w: usize) {
        let (c, r) = (s.x[i], s.radius[i]);
        match &self.walls[w] {
            WallGeom::Plane { point, normal } => {
                if let Some(pc) = plane_contact(c, r, *point, *normal) {
                    let wc = WallContact {
                        wall: w,
                        sub: 0,
                        normal: pc.normal,
                        overlap: pc.overlap,
                        wall_velocity: Vec3::ZERO,
                    };
                    ia.grain_wall(s, i, &wc);
                }
            }
            WallGeom::Cylinder(_) => {}
            WallGeom::Mesh {
                mesh,
                topo,
                collider,
            } => {
                let Some(tri) = self.colliders[*collider].shape().as_trimesh() else {
                    return;
                };
                let aabb = Aabb::new(c - Vec3::splat(r), c + Vec3::splat(r));
                self.scratch_tris.clear();
                self.scratch_tris.extend(tri.bvh().intersect_aabb(&aabb));
                self.scratch_mesh.clear();
                sphere_mesh_contacts(c, r, mesh, topo, &self.scratch_tris, &mut self.scratch_mesh);
                for mc in &self.scratch_mesh {
                    self.scratch_nbrs.clear();
                    for v in mesh.triangles[mc.triangle as usize] {
                        self.scratch_nbrs
                            .extend_from_slice(topo.vertex_triangles(v));
                    }
                    let wc = WallContact {
                        wall: w,
                        sub: mc.triangle,
                        normal: -mc.normal,
                        overlap: mc.overlap,
                        wall_velocity: Vec3::ZERO,
                    };
                    ia.grain_wall_inherit(s, i, &wc, &self.scratch_nbrs);
                }
            }
        }
    }
}
