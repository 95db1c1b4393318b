//! A world of rigid bodies and joints stepped by Rapier's dynamics, with external loads.
//!
//! Each body's frame is its centre of mass (its mass properties are given there), so a
//! load given as a force and a torque about the centre of mass is applied as is. Joints
//! connect a body to the world (a fixed ground body at the origin): revolute (an axis
//! through a point), prismatic (an axis) or fixed, with optional limits, a spring-damper
//! on the joint's axis (Rapier's position motor: force = −k (q − rest) − c q̇) and a motor
//! (a target speed with a maximum torque or force, or a prescribed torque or force).
//!
//! The motor's torque is read from the joint's motor impulse over Rapier's substep,
//! dt / `num_solver_iterations` (the impulse Rapier keeps is the last substep's:
//! `staged_island_solver/init.rs` of 0.36).

use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::*;

use super::contacts::{MaterialHook, PairCoefficients};
use crate::geometry::mesh::TriMeshData;
use crate::math::{Quat, Vec3};
use crate::model::{BodyMass, JointSpec, Motor};

/// A body of a [`BodyWorld`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BodyId(pub usize);

#[derive(serde::Serialize, serde::Deserialize)]
struct Body {
    handle: RigidBodyHandle,
    /// The joint, its driven axis and that axis (unit) in the frame of the joint's first
    /// body, the world or another body (None for a fixed joint, which drives nothing).
    joint: Option<(ImpulseJointHandle, Option<(JointAxis, Vec3)>)>,
    prescribed: Option<f64>,
    /// A speed motor's target (rad/s or m/s).
    target: Option<f64>,
    /// Whether the motor is on ([`BodyWorld::set_motor_on`]).
    on: bool,
}

/// What a checkpoint keeps of a world: all of Rapier's state (bodies, colliders, joints
/// with their motors' impulses, islands, broad and narrow phases with their contacts), the
/// bodies' joints and the pair table.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    world: PhysicsWorld,
    ground: RigidBodyHandle,
    bodies: Vec<Body>,
    kinematic: Vec<RigidBodyHandle>,
    table: Vec<(f64, f64, f64)>,
    n: usize,
}

/// A saved world could not be read back.
#[derive(Debug, thiserror::Error)]
#[error("the saved body world is damaged or of another version: {0}")]
pub struct RestoreError(String);

/// A collider's shape, in its body's frame (centred on the centre of mass) or, fixed to
/// the world, in the world's.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyShape {
    /// A sphere of this radius (m) about the origin.
    Ball(f64),
    /// A box of these half-sides (m) about the origin.
    Cuboid(Vec3),
    /// The convex hull of a mesh's vertices (m) (a moving body's mesh: a rigid solver
    /// needs a volume to push against).
    Hull(TriMeshData),
    /// A triangle mesh (m) as is (a wall fixed to the world).
    Mesh(TriMeshData),
    /// The half-space behind a plane through `point` (m) with unit `normal` out of it
    /// (a plane wall, fixed to the world).
    HalfSpace {
        /// A point of the plane.
        point: Vec3,
        /// Unit normal, towards the side bodies live on.
        normal: Vec3,
    },
}

/// Bodies and their joints.
pub struct BodyWorld {
    world: PhysicsWorld,
    ground: RigidBodyHandle,
    bodies: Vec<Body>,
    /// Walls moved as prescribed, each on a kinematic body.
    kinematic: Vec<RigidBodyHandle>,
    hook: MaterialHook,
}

/// The velocity motor's stiffness factor (1/s, Rapier's acceleration-based model, whose
/// velocity constraint is implicit: its softness is 1/(substep × factor)). Large, so that
/// the speed held under a load is the target: the error under a load T on an inertia I
/// is about T/(I × factor), 0.5% for the small motor-driven blade at 1e4, below 1e-5 here.
const SPEED_FACTOR: f64 = 1e7;

impl BodyWorld {
    /// An empty world with `gravity` (m/s²), stepped by `dt_s` in Rapier's default
    /// substeps (four).
    pub fn new(gravity: Vec3, dt_s: f64) -> Self {
        Self::with_substeps(gravity, dt_s, 4)
    }

    /// [`Self::new`] with `substeps` solver substeps per step. One substep is the
    /// symplectic Euler step v += dt a, x += dt v: with the load of the positions' time,
    /// the leapfrog of the grains' velocity Verlet, so a free body exchanges momentum
    /// and angular momentum with the grains exactly; joints and rigid contacts are held
    /// better with more.
    pub fn with_substeps(gravity: Vec3, dt_s: f64, substeps: usize) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = gravity;
        world.integration_parameters.dt = dt_s;
        world.integration_parameters.num_solver_iterations = substeps.max(1);
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        BodyWorld {
            world,
            ground,
            bodies: Vec::new(),
            kinematic: Vec::new(),
            hook: MaterialHook {
                table: Vec::new(),
                n: 0,
            },
        }
    }

    /// The contact coefficients of each pair of materials, `n` × `n` row by row (a
    /// collider's material indexes it).
    pub fn set_pairs(&mut self, n: usize, table: Vec<PairCoefficients>) {
        assert_eq!(table.len(), n * n, "an n × n pair table");
        self.hook = MaterialHook { table, n };
    }

    /// Give body `id` (None: the world, fixed) a collider of `shape` and `material`. Its
    /// mass stays the body's own (a collider adds none). None when a hull of the mesh
    /// cannot be built (fewer than four points not in a plane).
    pub fn add_collider(
        &mut self,
        id: Option<BodyId>,
        shape: &BodyShape,
        material: u32,
    ) -> Option<()> {
        let points = |m: &TriMeshData| m.vertices.clone();
        let builder = match shape {
            BodyShape::Ball(r) => ColliderBuilder::ball(*r),
            BodyShape::Cuboid(h) => ColliderBuilder::cuboid(h.x, h.y, h.z),
            BodyShape::Hull(m) => ColliderBuilder::convex_hull(&points(m))?,
            BodyShape::Mesh(m) => ColliderBuilder::trimesh(points(m), m.triangles.clone()).ok()?,
            BodyShape::HalfSpace { point, normal } => {
                ColliderBuilder::new(SharedShape::halfspace(normal.normalize())).translation(*point)
            }
        }
        .density(0.0)
        .user_data(u128::from(material))
        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS);
        let parent = id.map_or(self.ground, |b| self.bodies[b.0].handle);
        self.world.insert_collider(builder, Some(parent));
        Some(())
    }

    /// A wall moved as prescribed: `shape` (in the wall's own frame) of `material` on a
    /// kinematic body, which [`Self::place_kinematic`] moves; bodies bounce off it and
    /// feel its velocity. None as for [`Self::add_collider`].
    pub fn add_kinematic(&mut self, shape: &BodyShape, material: u32) -> Option<usize> {
        let h = self
            .world
            .insert_body(RigidBodyBuilder::kinematic_position_based());
        self.kinematic.push(h);
        let ground = self.ground;
        self.ground = h;
        let added = self.add_collider(None, shape, material);
        self.ground = ground;
        added.map(|()| self.kinematic.len() - 1)
    }

    /// Where kinematic wall `k` is at the end of the next step: world = `rot` · own +
    /// `shift`.
    pub fn place_kinematic(&mut self, k: usize, rot: Quat, shift: Vec3) {
        let rb = &mut self.world.bodies[self.kinematic[k]];
        rb.set_next_kinematic_position(Pose::from_parts(shift, rot));
    }

    /// Add a body: its mass properties (`com_m` is where it starts), orientation,
    /// velocity and spin, whether gravity acts on it, and how it is held (to the world).
    pub fn add(
        &mut self,
        m: &BodyMass,
        rotation: Quat,
        motion: (Vec3, Vec3),
        gravity: bool,
        joint: JointSpec,
    ) -> BodyId {
        self.add_to(m, rotation, motion, gravity, joint, None)
    }

    /// [`Self::add`] with the joint to body `parent` (added before; None: the world).
    /// The joint's point and axis are given in the world where both bodies start; the
    /// pair does not collide (the joint holds it).
    pub fn add_to(
        &mut self,
        m: &BodyMass,
        rotation: Quat,
        (velocity, spin): (Vec3, Vec3),
        gravity: bool,
        joint: JointSpec,
        parent: Option<BodyId>,
    ) -> BodyId {
        let ph = parent.map_or(self.ground, |p| self.bodies[p.0].handle);
        let p0 = *self.world.bodies[ph].position();
        let inertia = rapier3d_f64::math::Matrix::from_cols_array_2d(&m.inertia_kg_m2);
        let props = MassProperties::with_inertia_matrix(Vec3::ZERO, m.mass_kg, inertia);
        let rb = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(m.com_m, rotation))
            .linvel(velocity)
            .angvel(spin)
            .gravity_scale(if gravity { 1.0 } else { 0.0 })
            .additional_mass_properties(props)
            .can_sleep(false)
            .linear_damping(0.0)
            .angular_damping(0.0);
        let handle = self.world.insert_body(rb);
        let local = |p: Vec3| rotation.inverse() * (p - m.com_m);
        let dir = |a: Vec3| a.normalize();
        let drive = |j: &mut GenericJoint,
                     axis: JointAxis,
                     spring: Option<(f64, f64, f64)>,
                     motor: Option<Motor>| {
            if let Some((k, c, rest)) = spring {
                j.set_motor_model(axis, MotorModel::ForceBased);
                j.set_motor_position(axis, rest, k, c);
            }
            if let Some(Motor::Speed { target, max }) = motor {
                j.set_motor_model(axis, MotorModel::AccelerationBased);
                j.set_motor_velocity(axis, target, SPEED_FACTOR);
                j.set_motor_max_force(axis, max);
            }
        };
        let target = match joint {
            JointSpec::Revolute {
                motor: Some(Motor::Speed { target, .. }),
                ..
            }
            | JointSpec::Prismatic {
                motor: Some(Motor::Speed { target, .. }),
                ..
            } => Some(target),
            _ => None,
        };
        let (joint, prescribed) = match joint {
            JointSpec::Free => (None, None),
            JointSpec::Fixed => {
                let j = FixedJointBuilder::new()
                    .local_frame1(p0.inverse() * Pose::from_parts(m.com_m, rotation))
                    .contacts_enabled(false)
                    .build();
                let h = self.world.insert_impulse_joint(ph, handle, j);
                (Some((h, None)), None)
            }
            JointSpec::Revolute {
                point_m,
                axis,
                limits,
                spring,
                motor,
            } => {
                let mut j = RevoluteJointBuilder::new(dir(axis))
                    .local_anchor1(p0.inverse_transform_point(point_m))
                    .local_anchor2(local(point_m))
                    .contacts_enabled(false)
                    .build();
                // both bodies' axes are the world's at the start
                j.data
                    .set_local_axis1(p0.inverse_transform_vector(dir(axis)));
                j.data.set_local_axis2(rotation.inverse() * dir(axis));
                if let Some(l) = limits {
                    j.data.set_limits(JointAxis::AngX, l);
                }
                drive(&mut j.data, JointAxis::AngX, spring, motor);
                let h = self.world.insert_impulse_joint(ph, handle, j);
                let torque = match motor {
                    Some(Motor::Torque(t)) => Some(t),
                    _ => None,
                };
                let own = p0.inverse_transform_vector(dir(axis));
                (Some((h, Some((JointAxis::AngX, own)))), torque)
            }
            JointSpec::Prismatic {
                axis,
                limits,
                spring,
                motor,
            } => {
                let mut j = PrismaticJointBuilder::new(dir(axis))
                    .local_anchor1(p0.inverse_transform_point(m.com_m))
                    .local_anchor2(Vec3::ZERO)
                    .contacts_enabled(false)
                    .build();
                j.data
                    .set_local_axis1(p0.inverse_transform_vector(dir(axis)));
                j.data.set_local_axis2(rotation.inverse() * dir(axis));
                if let Some(l) = limits {
                    j.data.set_limits(JointAxis::LinX, l);
                }
                drive(&mut j.data, JointAxis::LinX, spring, motor);
                let h = self.world.insert_impulse_joint(ph, handle, j);
                let force = match motor {
                    Some(Motor::Torque(t)) => Some(t),
                    _ => None,
                };
                let own = p0.inverse_transform_vector(dir(axis));
                (Some((h, Some((JointAxis::LinX, own)))), force)
            }
        };
        self.bodies.push(Body {
            handle,
            joint,
            prescribed,
            target,
            on: true,
        });
        BodyId(self.bodies.len() - 1)
    }

    /// One step of `dt_s` with each body's external load (force in N, torque about its
    /// centre of mass in N m; missing entries: none). The loads last this step only.
    pub fn step(&mut self, loads: &[(Vec3, Vec3)]) {
        for (k, b) in self.bodies.iter().enumerate() {
            let (f, t) = loads.get(k).copied().unwrap_or((Vec3::ZERO, Vec3::ZERO));
            let rb = &mut self.world.bodies[b.handle];
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(f, true);
            rb.add_torque(t, true);
        }
        // a prescribed joint load: on the body along the joint's axis as it is now, and
        // its opposite on the joint's other body (the world takes its own)
        for b in &self.bodies {
            let (Some(p), Some((h, Some((axis, own)))), true) = (b.prescribed, b.joint, b.on)
            else {
                continue;
            };
            let Some(j) = self.world.impulse_joints.get(h) else {
                continue;
            };
            let parent = j.body1();
            let along = self.world.bodies[parent].position().transform_vector(own) * p;
            for (handle, sign) in [(b.handle, 1.0), (parent, -1.0)] {
                if handle == self.ground {
                    continue;
                }
                let rb = &mut self.world.bodies[handle];
                match axis {
                    JointAxis::AngX => rb.add_torque(sign * along, true),
                    _ => rb.add_force(sign * along, true),
                }
            }
        }
        self.world.step_with_events(&self.hook, &());
    }

    /// The whole world as bytes, for a checkpoint.
    pub fn save(&self) -> Vec<u8> {
        #[derive(serde::Serialize)]
        struct SavedRef<'a> {
            world: &'a PhysicsWorld,
            ground: RigidBodyHandle,
            bodies: &'a [Body],
            kinematic: &'a [RigidBodyHandle],
            table: Vec<(f64, f64, f64)>,
            n: usize,
        }
        let table = self
            .hook
            .table
            .iter()
            .map(|k| (k.restitution, k.mu_static, k.mu_dynamic))
            .collect();
        postcard::to_stdvec(&SavedRef {
            world: &self.world,
            ground: self.ground,
            bodies: &self.bodies,
            kinematic: &self.kinematic,
            table,
            n: self.hook.n,
        })
        .expect("a body world serializes")
    }

    /// The world saved by [`Self::save`]: stepping it goes on as the saved one would have.
    pub fn restore(bytes: &[u8]) -> Result<BodyWorld, RestoreError> {
        let s: Saved = postcard::from_bytes(bytes).map_err(|e| RestoreError(e.to_string()))?;
        Ok(BodyWorld {
            world: s.world,
            ground: s.ground,
            bodies: s.bodies,
            kinematic: s.kinematic,
            hook: MaterialHook {
                table: s
                    .table
                    .into_iter()
                    .map(|(restitution, mu_static, mu_dynamic)| PairCoefficients {
                        restitution,
                        mu_static,
                        mu_dynamic,
                    })
                    .collect(),
                n: s.n,
            },
        })
    }

    /// A body's centre of mass (m) and orientation.
    pub fn pose(&self, id: BodyId) -> (Vec3, Quat) {
        let rb = &self.world.bodies[self.bodies[id.0].handle];
        (rb.translation(), *rb.rotation())
    }

    /// A body's velocity (m/s) and spin (rad/s).
    pub fn velocity(&self, id: BodyId) -> (Vec3, Vec3) {
        let rb = &self.world.bodies[self.bodies[id.0].handle];
        (rb.linvel(), rb.angvel())
    }

    /// The speed of a body's joint along its driven axis (rad/s or m/s): the body's
    /// spin (velocity) relative to the joint's other body (the world's, zero) along the
    /// axis as it is now; None for a free or fixed body.
    pub fn joint_rate(&self, id: BodyId) -> Option<f64> {
        let b = &self.bodies[id.0];
        let (h, Some((axis, own))) = b.joint? else {
            return None;
        };
        let j = self.world.impulse_joints.get(h)?;
        let (p, c) = (&self.world.bodies[j.body1()], &self.world.bodies[b.handle]);
        let world_axis = p.position().transform_vector(own);
        Some(if axis == JointAxis::AngX {
            (c.angvel() - p.angvel()).dot(world_axis)
        } else {
            (c.linvel() - p.linvel()).dot(world_axis)
        })
    }

    /// Switch a body's joint motor on (its target speed, or its prescribed load) or off
    /// (a speed motor then holds the joint at rest with the same bound; a prescribed load
    /// gives none).
    pub fn set_motor_on(&mut self, id: BodyId, on: bool) {
        let b = &mut self.bodies[id.0];
        let Some((h, Some((axis, _)))) = b.joint else {
            return;
        };
        b.on = on;
        if let (Some(j), Some(target)) = (self.world.impulse_joints.get_mut(h, true), b.target) {
            j.data
                .set_motor_velocity(axis, if on { target } else { 0.0 }, SPEED_FACTOR);
        }
    }

    /// Set a body's velocity (m/s) and spin (rad/s).
    pub fn set_velocity(&mut self, id: BodyId, velocity: Vec3, spin: Vec3) {
        let rb = &mut self.world.bodies[self.bodies[id.0].handle];
        rb.set_linvel(velocity, true);
        rb.set_angvel(spin, true);
    }

    /// The torque (N m) or force (N) the joint's motor gave the body over the last step,
    /// along the joint's axis: its impulse over Rapier's substep; a prescribed one as
    /// given; None without a driven joint.
    pub fn motor_torque(&self, id: BodyId) -> Option<f64> {
        let b = &self.bodies[id.0];
        if let Some(p) = b.prescribed {
            return Some(if b.on { p } else { 0.0 });
        }
        let (h, Some((axis, _))) = b.joint? else {
            return None;
        };
        let j = self.world.impulse_joints.get(h)?;
        let motor = j.data.motors[axis as usize];
        let p = &self.world.integration_parameters;
        let substep = p.dt / p.num_solver_iterations.max(1) as f64;
        // the impulse is the one on the ground (the joint's first body): the body gets
        // its opposite
        Some(-motor.impulse / substep)
    }
}

#[cfg(test)]
#[path = "world_tests.rs"]
mod tests;
