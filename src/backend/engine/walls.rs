//! Walls in the engine: planes, cylinders and triangle meshes (whose candidate triangles
//! come from the backend's search), fixed or moving (`moving.rs`), each near grain's wall
//! contacts with their histories.

use std::sync::Arc;

use super::chunked::Eval;
use super::moving::{Driven, Moving, wall_velocity};
use super::near::Entries;
use crate::contact::ContactState;
use crate::dynamics::interact::WALL;
use crate::dynamics::ledger::{WallFrame, WallLoad};
use crate::dynamics::{
    GrainForces, GrainState, StepStats, WallContact, evaluate_wall_with, wall_contact,
};
use crate::geometry::mesh::TriMeshData;
use crate::geometry::mesh_contact::{MeshContact, MeshTopology, sphere_mesh_contacts};
use crate::geometry::walls::{AnalyticContact, Cylinder, plane_contact};
use crate::math::Vec3;
use crate::model::{Model, Pose, WallShape};

/// A wall as the engine evaluates it.
pub struct EngineWall {
    /// Its shape, in its own frame.
    pub geom: WallGeom,
    /// Its motion, if it moves as prescribed.
    pub moving: Option<Moving>,
    /// Its kinematics, if it is a body (moved by the grains).
    pub driven: Option<Driven>,
    /// Its removal time (s): from then on it has no contacts (infinite: it stays).
    pub until: f64,
    /// The fixed point its torque is taken about (m): a rotation's point, a cylinder's
    /// base, else the origin.
    pub reference: Vec3,
}

impl EngineWall {
    /// The wall's angular velocity (rad/s) at `t`, at pose `pose`: its motion's and a
    /// cylinder's own spin.
    #[inline]
    pub fn spin(&self, pose: &Pose, t: f64) -> Vec3 {
        let own = match &self.geom {
            WallGeom::Cylinder(c) if c.omega != 0.0 => pose.dir_to_world(c.omega * c.axis),
            _ => Vec3::ZERO,
        };
        own + self
            .moving
            .as_ref()
            .map_or(Vec3::ZERO, |m| m.motion.angular_velocity(t))
            + self.driven.as_ref().map_or(Vec3::ZERO, |d| d.spin)
    }

    /// Whether the wall moves (as prescribed, or as a body).
    #[inline]
    pub fn moves(&self) -> bool {
        self.moving.is_some() || self.driven.is_some()
    }

    /// The pose of a moving wall at `t` (the identity for a fixed one).
    #[inline]
    pub fn pose(&self, t: f64) -> Pose {
        match (&self.moving, &self.driven) {
            (Some(m), _) => m.pose(t),
            (None, Some(d)) => d.pose,
            (None, None) => Pose::IDENTITY,
        }
    }

    /// A moving wall's velocity (m/s) at world point `p` at `t`, at pose `pose`, with a
    /// cylinder's own surface velocity `own_spin` there (in the wall's frame).
    #[inline]
    fn velocity_at(&self, pose: &Pose, t: f64, p: Vec3, own_spin: Vec3) -> Vec3 {
        match (&self.moving, &self.driven) {
            (Some(m), _) => wall_velocity(m, pose, t, p, own_spin),
            (None, Some(d)) => pose.dir_to_world(own_spin) + d.velocity_at(p),
            (None, None) => own_spin,
        }
    }
}

/// A wall's shape as the engine evaluates it.
pub enum WallGeom {
    /// Plane through `point` with unit `normal` to the grains' side.
    Plane {
        /// A point of the plane.
        point: Vec3,
        /// Unit normal.
        normal: Vec3,
    },
    /// Analytic cylinder.
    Cylinder(Cylinder),
    /// Triangle mesh with its topology; its candidate triangles come from the search.
    Mesh {
        /// Triangles.
        mesh: Arc<TriMeshData>,
        /// Adjacency.
        topo: MeshTopology,
    },
}

/// The walls of a model as the engine evaluates them.
pub fn engine_walls(model: &Model) -> Vec<EngineWall> {
    model
        .walls
        .iter()
        .map(|w| EngineWall {
            geom: match &w.shape {
                WallShape::Plane { point, normal } => WallGeom::Plane {
                    point: *point,
                    normal: *normal,
                },
                WallShape::Cylinder { .. } => {
                    WallGeom::Cylinder(Cylinder::from_shape(&w.shape).expect("a cylinder"))
                }
                WallShape::Mesh { mesh, .. } => WallGeom::Mesh {
                    mesh: mesh.clone(),
                    topo: MeshTopology::new(mesh),
                },
            },
            moving: Moving::of(w),
            driven: w.dynamics.as_ref().map(|d| {
                let com = d.mass.com_m;
                let reach = match &w.shape {
                    WallShape::Mesh { mesh, .. } => mesh
                        .vertices
                        .iter()
                        .map(|v| (*v - com).length())
                        .fold(0.0, f64::max),
                    _ => f64::INFINITY,
                };
                Driven::start(com, reach, d.velocity, d.spin)
            }),
            until: w.removed_at_s.unwrap_or(f64::INFINITY),
            reference: w.reference_point(),
        })
        .collect()
}

/// The pose of every wall at `t` into `out` (the identity for fixed walls); left empty
/// when no wall moves.
pub fn poses_at(walls: &[EngineWall], t: f64, out: &mut Vec<Pose>) {
    out.clear();
    if walls.iter().any(EngineWall::moves) {
        out.extend(walls.iter().map(|w| w.pose(t)));
    }
}

/// Whether some wall has moved half the skin between `t0` and `t1`.
pub fn walls_moved(walls: &[EngineWall], t0: f64, t1: f64, skin: f64) -> bool {
    walls.iter().any(|w| {
        w.moving
            .as_ref()
            .is_some_and(|m| m.moved(t0, t1) >= 0.5 * skin)
            || w.driven.as_ref().is_some_and(|d| d.moved() >= 0.5 * skin)
    })
}

/// The pose of wall `w` in `poses` (from [`poses_at`]).
#[inline]
pub(super) fn pose_of(poses: &[Pose], w: usize) -> Pose {
    poses.get(w).copied().unwrap_or(Pose::IDENTITY)
}

/// A wall contact history of one grain.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallSlot {
    pub(super) wall: u32,
    pub(super) sub: u32,
    step: u64,
    state: ContactState,
}

/// Scratch buffers of one worker.
#[derive(Default)]
pub struct Scratch {
    mesh: Vec<MeshContact>,
    analytic: Vec<AnalyticContact>,
    nbrs: Vec<u32>,
}

/// One contact of a grain with a wall, in world terms.
struct Touch<'a> {
    /// The wall.
    wall: usize,
    /// Its feature, normal and overlap.
    contact: AnalyticContact,
    /// The wall's velocity at the contact point (m/s).
    velocity: Vec3,
    /// A mesh contact's neighbouring triangles (its history may come from one of them).
    neighbours: &'a [u32],
}

impl<'a> Touch<'a> {
    /// Wall `wall`'s contact with its velocity there, and its neighbouring triangles.
    fn at(
        wall: usize,
        (contact, velocity): (AnalyticContact, Vec3),
        neighbours: &'a [u32],
    ) -> Self {
        Touch {
            wall,
            contact,
            velocity,
            neighbours,
        }
    }
}

/// Settings of a wall evaluation.
pub struct WallPass<'a> {
    /// Walls.
    pub walls: &'a [EngineWall],
    /// Each wall's pose at `time` (from [`poses_at`]; empty when no wall moves).
    pub poses: &'a [Pose],
    /// The time of the positions evaluated (s).
    pub time: f64,
    /// Wall materials.
    pub wall_material: &'a [u16],
    /// Laws, time step and what to compute.
    pub eval: Eval<'a>,
    /// Evaluation counter (for the slots' liveness).
    pub step: u64,
}

impl WallPass<'_> {
    /// All wall contacts of grain `i`; updates its slots and drops the ended ones.
    pub fn grain(
        &self,
        s: &GrainState,
        i: usize,
        near: Entries<'_>,
        slots: &mut Vec<WallSlot>,
        loads: &mut [WallLoad],
        scr: &mut Scratch,
    ) -> (GrainForces, StepStats) {
        let (c, r) = (s.x[i], s.radius[i]);
        // contacts are sought out to a cohesive bond's reach (0 without one: r exactly)
        let reach = self.eval.reach;
        let r_seek = r + reach;
        let real = |pc: &AnalyticContact| AnalyticContact {
            overlap: pc.overlap - reach,
            ..*pc
        };
        let mut acc = GrainForces::default();
        let mut stats = StepStats::default();
        if near.walls.is_empty() {
            slots.clear();
            return (acc, stats);
        }
        for (e, (&w, load)) in near.walls.iter().zip(loads).enumerate() {
            let (w, wall) = (w as usize, &self.walls[w as usize]);
            if self.time >= wall.until {
                continue;
            }
            // the grain in the wall's own frame; normals and velocities back in the world
            let pose = pose_of(self.poses, w);
            let frame = WallFrame {
                reference: wall.reference,
                spin: wall.spin(&pose, self.time),
            };
            let mut out = Out {
                acc: &mut acc,
                stats: &mut stats,
                load,
                frame: &frame,
            };
            let moves = wall.moves();
            let x = if moves { pose.to_own(c) } else { c };
            let world = |pc: &AnalyticContact, own_spin: Vec3| {
                if !moves {
                    return (*pc, own_spin);
                }
                let normal = pose.dir_to_world(pc.normal);
                let p = c + (r - pc.overlap) * normal;
                let v = wall.velocity_at(&pose, self.time, p, own_spin);
                (AnalyticContact { normal, ..*pc }, v)
            };
            match &wall.geom {
                WallGeom::Plane { point, normal } => {
                    if let Some(pc) = plane_contact(x, r_seek, *point, *normal) {
                        let t = Touch::at(w, world(&real(&pc), Vec3::ZERO), &[]);
                        self.one(s, i, t, slots, &mut out);
                    }
                }
                WallGeom::Cylinder(cyl) => {
                    scr.analytic.clear();
                    cyl.at(self.time).contacts(x, r_seek, &mut scr.analytic);
                    for pc in &scr.analytic {
                        let pc = &real(pc);
                        let spin = cyl.velocity_at(x + (r - pc.overlap) * pc.normal);
                        let t = Touch::at(w, world(pc, spin), &[]);
                        self.one(s, i, t, slots, &mut out);
                    }
                }
                WallGeom::Mesh { mesh, topo } => {
                    let cand = near.triangles(e);
                    scr.mesh.clear();
                    sphere_mesh_contacts(x, r_seek, mesh, topo, cand, &mut scr.mesh);
                    for mc in &scr.mesh {
                        scr.nbrs.clear();
                        for v in mesh.triangles[mc.triangle as usize] {
                            scr.nbrs.extend_from_slice(topo.vertex_triangles(v));
                        }
                        let own = AnalyticContact {
                            feature: mc.triangle,
                            normal: -mc.normal,
                            overlap: mc.overlap - reach,
                        };
                        let t = Touch::at(w, world(&own, Vec3::ZERO), &scr.nbrs);
                        self.one(s, i, t, slots, &mut out);
                    }
                }
            }
        }
        slots.retain(|sl| sl.step == self.step);
        (acc, stats)
    }

    /// Grain `i`'s contact `t`: its history found (or begun) in `slots`, its forces
    /// added to `out`.
    fn one(
        &self,
        s: &GrainState,
        i: usize,
        t: Touch<'_>,
        slots: &mut Vec<WallSlot>,
        out: &mut Out<'_>,
    ) {
        let Touch {
            wall: w,
            contact: pc,
            velocity: wall_velocity,
            neighbours,
        } = t;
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
        // apart (sought out to a bond's reach), only a bonded contact acts
        if pc.overlap <= 0.0 && !idx.is_some_and(|k| slots[k].state.bonded) {
            return;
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
            wall_spin: out.frame.spin,
        };
        let (dt, correct) = (self.eval.dt, self.eval.correct);
        let pair = wall_contact(s, i, &wc, dt);
        let law = self.eval.laws.get(s.material[i], self.wall_material[w]);
        let st = &mut slots[k].state;
        let g = if self.eval.cohesive {
            evaluate_wall_with::<true>(&pair, law, st, new, dt, correct)
        } else {
            evaluate_wall_with::<false>(&pair, law, st, new, dt, correct)
        };
        if pc.overlap <= 0.0 && !slots[k].state.bonded {
            // the bond broke: the contact ends with no force
            slots.remove(k);
            return;
        }
        out.acc.force += g.force;
        out.acc.torque += g.torque;
        out.acc.impulse += g.impulse;
        out.stats.wall_contacts += 1;
        out.stats
            .overlap(pc.overlap / (2.0 * r_of(s, i)), [i as u32, WALL]);
        // the initial evaluation (no edge correction) is not integrated across a step
        if correct {
            out.stats.loss.add(&g.loss, dt);
            let parts = (g.force, g.torque, g.impulse);
            out.load.add(s.x[i], pair.arm, &wc, out.frame, parts, dt);
        }
    }
}

/// Where one grain's wall contacts with one wall go: the grain's forces, the step's
/// counters and the wall's load.
struct Out<'a> {
    acc: &'a mut GrainForces,
    stats: &'a mut StepStats,
    load: &'a mut WallLoad,
    frame: &'a WallFrame,
}

#[inline]
fn r_of(s: &GrainState, i: usize) -> f64 {
    s.radius[i]
}
