//! Walls moved by the grains: a body's mass properties, how it is held (free, or a joint
//! to the world with its limits, spring and motor) and how it starts. The dynamics that
//! move it are `dynamics::bodies`'.

use crate::math::Vec3;

/// Mass properties (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMass {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass (m), in the mesh's frame.
    pub com_m: Vec3,
    /// Inertia tensor about the centre of mass (kg m²), rows.
    pub inertia_kg_m2: [[f64; 3]; 3],
}

/// A joint's drive: a target speed with a bound on its torque (force), or a prescribed
/// torque (force).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motor {
    /// Hold `target` (rad/s, or m/s on a prismatic joint) with at most `max` (N m, or N).
    Speed {
        /// Target speed.
        target: f64,
        /// Largest torque (force) the motor gives.
        max: f64,
    },
    /// A constant torque (N m) or force (N) along the joint's axis.
    Torque(f64),
}

/// How a body is held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointSpec {
    /// Free in all six directions.
    Free,
    /// A hinge to the world about `axis` through `point_m`; `spring`: (k in N m/rad,
    /// c in N m s/rad, rest angle in rad).
    Revolute {
        /// A point of the axis (m, world).
        point_m: Vec3,
        /// The axis (world, any length).
        axis: Vec3,
        /// Angle limits (rad).
        limits: Option<[f64; 2]>,
        /// Torsion spring-damper.
        spring: Option<(f64, f64, f64)>,
        /// Motor.
        motor: Option<Motor>,
    },
    /// A slider to the world along `axis`; `spring`: (k in N/m, c in N s/m, rest in m).
    Prismatic {
        /// The axis (world, any length).
        axis: Vec3,
        /// Travel limits (m).
        limits: Option<[f64; 2]>,
        /// Spring-damper.
        spring: Option<(f64, f64, f64)>,
        /// Motor.
        motor: Option<Motor>,
    },
    /// Welded to the world where it starts.
    Fixed,
}

/// What makes a wall a body: it moves as the grains, gravity and its joint push it,
/// instead of as a prescribed motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Mass, centre of mass (world, at t = 0) and inertia about it (world axes at t = 0).
    pub mass: BodyMass,
    /// Velocity of the centre of mass at t = 0 (m/s).
    pub velocity: Vec3,
    /// Angular velocity at t = 0 (rad/s).
    pub spin: Vec3,
    /// Whether gravity acts on it.
    pub gravity: bool,
    /// How it is held.
    pub joint: JointSpec,
    /// When the joint's motor starts (s): before, a speed motor holds the joint at rest
    /// and a prescribed load is off.
    pub motor_start_s: f64,
    /// The wall of the body the joint holds it to (an earlier wall); None: the world.
    pub joint_to: Option<usize>,
}
