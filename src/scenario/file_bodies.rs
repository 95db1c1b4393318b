//! Scenario-file types of bodies: a mesh wall's `dynamics`, moved by the grains, gravity
//! and a joint to the world instead of a prescribed motion.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::file::Vec3Spec;

/// A body: the wall (a mesh; `mesh.generate` makes a ball, block or rod) moves as the
/// grains, gravity and its joint push it. Its mass properties come from its closed mesh
/// and a density, or are given.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSpec {
    /// "free" (six degrees of freedom) or "joint" (held by `joint`).
    pub kind: String,
    /// Density of the solid the closed mesh bounds (kg/m³): mass, centre of mass and
    /// inertia from the mesh. Default: the wall material's density, unless `mass_kg` is
    /// given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Mass (kg), instead of a density: give `inertia_kg_m2` with it (and
    /// `centre_of_mass_m` for an open mesh).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Principal moments of inertia about the centre of mass along x, y and z at t = 0
    /// (kg m²), with `mass_kg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<Vec3Spec>,
    /// Centre of mass at t = 0 (m), with `mass_kg`. Default: the closed mesh's centroid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_of_mass_m: Option<Vec3Spec>,
    /// Velocity of the centre of mass at t = 0 (m/s). Default zero.
    #[serde(default)]
    pub velocity_m_s: Vec3Spec,
    /// Angular velocity at t = 0 (rad/s). Default zero.
    #[serde(default)]
    pub angular_velocity_rad_s: Vec3Spec,
    /// Whether gravity acts on the body. Default true.
    #[serde(default = "yes")]
    pub gravity: bool,
    /// The joint to the world, with kind "joint": exactly one of `revolute`,
    /// `prismatic` or `fixed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<JointFileSpec>,
}

fn yes() -> bool {
    true
}

/// A joint to the world: exactly one key.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointFileSpec {
    /// A hinge about an axis through a point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub revolute: Option<RevoluteSpec>,
    /// A slider along an axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prismatic: Option<PrismaticSpec>,
    /// Welded to the world where it starts (`{}`): it does not move, but its load is
    /// that of a body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed: Option<FixedSpec>,
}

/// A weld, to the world or to another body.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FixedSpec {
    /// The body this joint holds it to: the name of a wall with `dynamics` that comes
    /// before this one in `walls`. Default: the world.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
}

/// A hinge to the world.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RevoluteSpec {
    /// A point of the axis (m).
    pub point_m: Vec3Spec,
    /// The axis (non-zero; normalised); angles are right-handed about it.
    pub axis: Vec3Spec,
    /// Lower and upper angle from the start (degrees). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits_deg: Option<[f64; 2]>,
    /// A torsion spring-damper about the axis. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<TorsionSpringSpec>,
    /// A motor on the axis. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorSpec>,
    /// The body this joint holds it to: the name of a wall with `dynamics` that comes
    /// before this one in `walls`. Default: the world.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
}

/// A slider to the world.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PrismaticSpec {
    /// The axis (non-zero; normalised).
    pub axis: Vec3Spec,
    /// Lower and upper travel from the start (m). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits_m: Option<[f64; 2]>,
    /// A linear spring-damper along the axis. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<LinearSpringSpec>,
    /// A motor along the axis (`speed_m_s` with `max_force_n`, or `force_n`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorSpec>,
    /// The body this joint holds it to: the name of a wall with `dynamics` that comes
    /// before this one in `walls`. Default: the world.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
}

/// A torsion spring-damper: torque −k (θ − θ₀) − c θ̇.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TorsionSpringSpec {
    /// k (N m/rad), ≥ 0.
    pub stiffness_n_m_rad: f64,
    /// c (N m s/rad), ≥ 0. Default 0.
    #[serde(default)]
    pub damping_n_m_s_rad: f64,
    /// θ₀, the angle from the start where the spring is relaxed (degrees). Default 0.
    #[serde(default)]
    pub rest_deg: f64,
}

/// A linear spring-damper: force −k (x − x₀) − c ẋ.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LinearSpringSpec {
    /// k (N/m), ≥ 0.
    pub stiffness_n_m: f64,
    /// c (N s/m), ≥ 0. Default 0.
    #[serde(default)]
    pub damping_n_s_m: f64,
    /// x₀, the travel from the start where the spring is relaxed (m). Default 0.
    #[serde(default)]
    pub rest_m: f64,
}

/// A motor: a target speed with the largest torque (force) it may give, or a prescribed
/// torque (force). On a revolute joint: `rpm` or `omega_rad_s` with `max_torque_n_m`, or
/// `torque_n_m`; on a prismatic one: `speed_m_s` with `max_force_n`, or `force_n`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Target speed (revolutions per minute, signed about the axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm: Option<f64>,
    /// Target angular speed (rad/s, signed about the axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_rad_s: Option<f64>,
    /// The largest torque the motor gives to hold its target speed (N m), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_n_m: Option<f64>,
    /// A prescribed torque about the axis (N m, signed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_n_m: Option<f64>,
    /// Target speed along the axis (m/s, signed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_s: Option<f64>,
    /// The largest force the motor gives to hold its target speed (N), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force_n: Option<f64>,
    /// A prescribed force along the axis (N, signed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_n: Option<f64>,
    /// Until this time (s, ≥ 0) a speed motor holds the joint at rest (target 0, the same
    /// bound), a prescribed load is off: the bed settles round a still impeller. Default 0.
    #[serde(default)]
    pub start_s: f64,
}
