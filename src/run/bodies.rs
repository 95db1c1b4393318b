//! Grains and bodies stepped together: the coupling of the grains' velocity Verlet with
//! the body world's Rapier step (`dynamics::bodies`).
//!
//! Each step, from t_n to t_{n+1}:
//! 1. the body world steps with each body's load from the grains at t_n (force, and
//!    torque about its centre of mass), summed by the wall pass into the energy ledger:
//!    the exact difference of the ledger's fixed-point sums over the step, so the body
//!    gets to the bit what the grains gave away;
//! 2. each body's wall is placed at its pose of t_{n+1}, with its velocity there
//!    predicted as v_{n+½} + ½ dt a_n;
//! 3. the grains step (kick, drift, forces at t_{n+1} against the placed walls, kick).
//!
//! One Rapier substep is symplectic Euler: v_{n+½} = v_{n−½} + dt a_n, x_{n+1} = x_n +
//! dt v_{n+½}, the leapfrog form of velocity Verlet, second order. A free body's velocity
//! at t_n is v_{n−½} + ½ dt a_n, so grains and body exchange momentum exactly (the body
//! starts half a step back, v_{−½} = v_0 − ½ dt a_0). Joints and rigid contacts are
//! Rapier's (four substeps where a body has a joint).

use crate::backend::{Backend, BodyKinematics};
use crate::dynamics::bodies::{BodyId, BodyShape, BodyWorld, PairCoefficients};
use crate::dynamics::ledger::{Ledger, WallLoad};
use crate::geometry::mesh::TriMeshData;
use crate::math::{Quat, Vec3};
use crate::model::{Dynamics, JointSpec, Model, Motion, Pose, WallShape};

/// One body and the wall it moves.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Link {
    /// The wall's index.
    wall: usize,
    /// Its id in the body world.
    id: usize,
    /// Its centre of mass at t = 0 (m).
    com0: Vec3,
    /// The wall's reference point, which its ledger's angular impulse is about (m).
    reference: Vec3,
    /// Mass (kg).
    mass: f64,
    /// Inertia about the centre of mass in the body's frame (kg m², rows).
    inertia: [[f64; 3]; 3],
    /// Gravity acts on it.
    gravity: bool,
    /// Free (six degrees of freedom): its velocity at t_n is taken half a step on.
    free: bool,
    /// When its motor starts (s).
    motor_start_s: f64,
}

/// What a body is doing at the last step's end.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyNow {
    /// Centre of mass (m).
    pub com: Vec3,
    /// Orientation from the start.
    pub rotation: Quat,
    /// Velocity (m/s) and angular velocity (rad/s) at the step's end (a free body's) or
    /// Rapier's over the step (a jointed one's).
    pub velocity: Vec3,
    /// Angular velocity (rad/s).
    pub spin: Vec3,
    /// The grains' force on it (N) at the step's end.
    pub force: Vec3,
    /// The grains' torque on it about its centre of mass (N m).
    pub torque: Vec3,
    /// The motor's (or spring's) torque or force along the joint's axis over the last
    /// step (N m or N); 0 without a driven joint.
    pub motor: f64,
    /// Its power (W): motor times the joint's speed over the step.
    pub motor_power: f64,
    /// The work the joint's motor and spring-damper have done on the body (J).
    pub joint_work: f64,
}

/// The bodies of a run.
pub struct Bodies {
    world: BodyWorld,
    links: Vec<Link>,
    /// The walls moved as prescribed, on kinematic bodies: id, motion.
    kinematic: Vec<(usize, Motion)>,
    /// Each body's ledger load at the last step.
    last: Vec<WallLoad>,
    /// Where each body is.
    now: Vec<BodyNow>,
    dt: f64,
    gravity: Vec3,
}

/// What a checkpoint keeps of the bodies.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    world: Vec<u8>,
    last: Vec<WallLoad>,
    now: Vec<BodyNow>,
}

/// A saved body state could not be read back.
#[derive(Debug, thiserror::Error)]
#[error("the checkpoint's bodies do not match the scenario's ({0})")]
pub struct BodiesMismatch(String);

impl Bodies {
    /// The bodies of `model` (None without any), stepped by `dt` (s).
    pub fn of(model: &Model, dt: f64) -> Option<Bodies> {
        let bodies: Vec<(usize, &Dynamics)> = model
            .walls
            .iter()
            .enumerate()
            .filter_map(|(k, w)| w.dynamics.as_deref().map(|d| (k, d)))
            .collect();
        if bodies.is_empty() {
            return None;
        }
        let jointed = bodies.iter().any(|(_, d)| d.joint != JointSpec::Free);
        let mut world = BodyWorld::with_substeps(model.gravity, dt, if jointed { 4 } else { 1 });
        let n = model.materials.len();
        let table = (0..n * n)
            .map(|k| {
                let p = model.pair((k / n) as u16, (k % n) as u16);
                PairCoefficients {
                    restitution: p.restitution,
                    mu_static: p.mu_static,
                    mu_dynamic: p.mu_dynamic,
                }
            })
            .collect();
        world.set_pairs(n, table);
        let mut links = Vec::new();
        let mut kinematic = Vec::new();
        for (k, w) in model.walls.iter().enumerate() {
            if let (Some(m), Some(shape)) = (w.motion, rigid_shape(&w.shape)) {
                // a moving wall, in its own frame, placed each step
                if let Some(id) = world.add_kinematic(&shape, u32::from(w.material)) {
                    kinematic.push((id, m));
                }
                continue;
            }
            let material = u32::from(w.material);
            match (&w.shape, w.dynamics.as_deref()) {
                (WallShape::Mesh { mesh, .. }, Some(d)) => {
                    let free = d.joint == JointSpec::Free;
                    let a0 = if free && d.gravity {
                        model.gravity
                    } else {
                        Vec3::ZERO
                    };
                    let parent = d.joint_to.and_then(|to| {
                        links
                            .iter()
                            .find(|l: &&Link| l.wall == to)
                            .map(|l| BodyId(l.id))
                    });
                    let id = world.add_to(
                        &d.mass,
                        Quat::IDENTITY,
                        (d.velocity - 0.5 * dt * a0, d.spin),
                        d.gravity,
                        d.joint,
                        parent,
                    );
                    let own = TriMeshData {
                        vertices: mesh.vertices.iter().map(|v| *v - d.mass.com_m).collect(),
                        triangles: mesh.triangles.clone(),
                    };
                    // a body needs a volume for the rigid solver; a flat one has none
                    let _ = world.add_collider(Some(id), &BodyShape::Hull(own), material);
                    links.push(Link {
                        wall: k,
                        id: id.0,
                        com0: d.mass.com_m,
                        reference: w.reference_point(),
                        mass: d.mass.mass_kg,
                        inertia: d.mass.inertia_kg_m2,
                        gravity: d.gravity,
                        free,
                        motor_start_s: d.motor_start_s,
                    });
                    if d.motor_start_s > 0.0 {
                        world.set_motor_on(id, false);
                    }
                }
                // fixed walls stop bodies
                (shape, None) => {
                    if let Some(s) = rigid_shape(shape) {
                        let _ = world.add_collider(None, &s, material);
                    }
                }
                _ => {}
            }
        }
        let now = bodies
            .iter()
            .map(|(_, d)| BodyNow {
                com: d.mass.com_m,
                rotation: Quat::IDENTITY,
                velocity: d.velocity,
                spin: d.spin,
                ..Default::default()
            })
            .collect();
        Some(Bodies {
            world,
            kinematic,
            last: vec![WallLoad::default(); links.len()],
            links,
            now,
            dt,
            gravity: model.gravity,
        })
    }

    /// Each body's wall index and state.
    pub fn bodies(&self) -> impl Iterator<Item = (usize, &BodyNow)> {
        self.links.iter().map(|l| l.wall).zip(&self.now)
    }

    /// The pose of each body's wall (its shape as given at t = 0 to the world now).
    pub fn poses(&self) -> Vec<(usize, Pose)> {
        self.links
            .iter()
            .zip(&self.now)
            .map(|(l, b)| (l.wall, pose(b.com, b.rotation, l.com0)))
            .collect()
    }

    /// The body's inertia tensor in the world (kg m²) at rotation `q`.
    fn world_inertia(l: &Link, q: Quat) -> glam::DMat3 {
        let i = glam::DMat3::from_cols_array_2d(&l.inertia).transpose();
        let r = glam::DMat3::from_quat(q);
        r * i * r.transpose()
    }

    /// A body's acceleration and angular acceleration under its grains' load and gravity
    /// (joint reactions aside).
    fn accelerations(&self, l: &Link, b: &BodyNow) -> (Vec3, Vec3) {
        let g = if l.gravity { self.gravity } else { Vec3::ZERO };
        let i = Self::world_inertia(l, b.rotation);
        (b.force / l.mass + g, i.inverse() * b.torque)
    }

    /// Steps 1 and 2 of the module doc: step the bodies over the step from `time` (s) and
    /// place their walls at its end.
    pub fn before_step(&mut self, backend: &mut dyn Backend, time: f64) {
        for l in &self.links {
            // the step from `time` on is the first with the motor on
            if l.motor_start_s > 0.0 && time <= l.motor_start_s && l.motor_start_s < time + self.dt
            {
                self.world.set_motor_on(BodyId(l.id), true);
            }
        }
        for &(id, m) in &self.kinematic {
            let p = m.pose(time + self.dt);
            self.world.place_kinematic(id, p.rot, p.shift);
        }
        let loads: Vec<(Vec3, Vec3)> = self.now.iter().map(|b| (b.force, b.torque)).collect();
        self.world.step(&loads);
        let dt = self.dt;
        for k in 0..self.links.len() {
            let id = BodyId(self.links[k].id);
            let (com, rotation) = self.world.pose(id);
            let (v, w) = self.world.velocity(id);
            let b = &mut self.now[k];
            b.com = com;
            b.rotation = rotation;
            // the motor's work over the step, at the step's velocity
            b.motor = self.world.motor_torque(id).unwrap_or(0.0);
            b.motor_power = b.motor * self.world.joint_rate(id).unwrap_or(0.0);
            b.joint_work += b.motor_power * dt;
            // the grains see the body's velocity at the end of the step, predicted with
            // the last load (the load of the step's end is not known yet)
            let (b, l) = (self.now[k], &self.links[k]);
            let (a, alpha) = self.accelerations(l, &b);
            let (vp, wp) = (v + 0.5 * dt * a, w + 0.5 * dt * alpha);
            self.now[k].velocity = if l.free { vp } else { v };
            self.now[k].spin = if l.free { wp } else { w };
            backend.drive_wall(
                l.wall,
                BodyKinematics {
                    pose: pose(com, rotation, l.com0),
                    com,
                    velocity: vp,
                    spin: wp,
                },
            );
        }
    }

    /// After step 3 of the module doc: the grains' load on each body at the step's end,
    /// from the ledger's sums over the step; a free body's velocity taken to the step's
    /// end with it.
    pub fn after_step(&mut self, ledger: &Ledger) {
        let zero = WallLoad::default();
        let dt = self.dt;
        for k in 0..self.links.len() {
            let l = &self.links[k];
            let load = *ledger.walls.get(l.wall).unwrap_or(&zero);
            let (j, ang) = load.since(&self.last[k]);
            self.last[k] = load;
            let b = &mut self.now[k];
            // the wall gave the grains j and ang (about its reference): the body takes
            // the opposite, its torque moved to its centre of mass
            b.force = -j / dt;
            b.torque = -(ang - (b.com - l.reference).cross(j)) / dt;
            if l.free {
                let (v, w) = self.world.velocity(BodyId(l.id));
                let (a, alpha) = self.accelerations(&self.links[k], &self.now[k]);
                self.now[k].velocity = v + 0.5 * dt * a;
                self.now[k].spin = w + 0.5 * dt * alpha;
            }
        }
    }

    /// The bodies' kinetic energy (J) and potential energy in gravity (J, from the
    /// origin), and the joints' work (J).
    pub fn energy(&self) -> (f64, f64, f64) {
        let mut ke = 0.0;
        let mut pe = 0.0;
        let mut work = 0.0;
        for (l, b) in self.links.iter().zip(&self.now) {
            let i = Self::world_inertia(l, b.rotation);
            ke += 0.5 * l.mass * b.velocity.length_squared() + 0.5 * b.spin.dot(i * b.spin);
            if l.gravity {
                pe -= l.mass * self.gravity.dot(b.com);
            }
            work += b.joint_work;
        }
        (ke, pe, work)
    }

    /// The bodies' linear and angular momentum about the origin (N s, N m s).
    pub fn momentum(&self) -> (Vec3, Vec3) {
        let (mut p, mut h) = (Vec3::ZERO, Vec3::ZERO);
        for (l, b) in self.links.iter().zip(&self.now) {
            let i = Self::world_inertia(l, b.rotation);
            p += l.mass * b.velocity;
            h += b.com.cross(l.mass * b.velocity) + i * b.spin;
        }
        (p, h)
    }

    /// Everything a checkpoint needs to go on bit-identically.
    pub fn save(&self) -> Vec<u8> {
        postcard::to_stdvec(&Saved {
            world: self.world.save(),
            last: self.last.clone(),
            now: self.now.clone(),
        })
        .expect("bodies serialize")
    }

    /// Take up a saved state and place the walls of `backend` where it had them.
    pub fn restore(
        &mut self,
        bytes: &[u8],
        backend: &mut dyn Backend,
    ) -> Result<(), BodiesMismatch> {
        let s: Saved = postcard::from_bytes(bytes).map_err(|e| BodiesMismatch(e.to_string()))?;
        if s.now.len() != self.links.len() {
            return Err(BodiesMismatch(format!(
                "{} saved, {} in the scenario",
                s.now.len(),
                self.links.len()
            )));
        }
        self.world = BodyWorld::restore(&s.world).map_err(|e| BodiesMismatch(e.to_string()))?;
        self.last = s.last;
        self.now = s.now;
        // the lists are rebuilt around these poses; the next step places the walls anew
        for (l, b) in self.links.iter().zip(&self.now) {
            backend.drive_wall(
                l.wall,
                BodyKinematics {
                    pose: pose(b.com, b.rotation, l.com0),
                    com: b.com,
                    velocity: b.velocity,
                    spin: b.spin,
                },
            );
        }
        Ok(())
    }
}

/// A wall's shape as the rigid solver's collider: a plane's half-space, a mesh as is, a
/// cylinder's shell (and its bottom, closed, where it has one and no orifice).
fn rigid_shape(shape: &WallShape) -> Option<BodyShape> {
    match shape {
        WallShape::Plane { point, normal } => Some(BodyShape::HalfSpace {
            point: *point,
            normal: *normal,
        }),
        WallShape::Mesh { mesh, .. } => Some(BodyShape::Mesh((**mesh).clone())),
        WallShape::Cylinder {
            base,
            axis,
            radius_m,
            height_m,
            bottom,
            orifice_radius_m,
            ..
        } => Some(BodyShape::Mesh(crate::geometry::generate::cylinder_wall(
            *base,
            *axis,
            *radius_m,
            *height_m,
            48,
            *bottom && *orifice_radius_m == 0.0,
        ))),
    }
}

/// The pose mapping a shape given at t = 0 about `com0` to a body at `com`, turned by
/// `rotation`: world = q (p − c₀) + c.
fn pose(com: Vec3, rotation: Quat, com0: Vec3) -> Pose {
    Pose {
        rot: rotation,
        shift: com - rotation * com0,
    }
}
