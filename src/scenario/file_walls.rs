//! Scenario-file types of walls: planes, boxes, cylinders and meshes.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::file::Vec3Spec;
use super::file_grains::default_axis;

/// A wall: a name, a material and exactly one shape key (`plane`, `box`, `cylinder` or
/// `mesh`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Unique name used in outputs (a box's faces are named `NAME.xmin`, `NAME.xmax`, ...).
    pub name: String,
    /// Material name.
    pub material: String,
    /// Infinite plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<PlaneWallSpec>,
    /// Axis-aligned box made of inward-facing infinite planes.
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<BoxWallSpec>,
    /// Finite cylinder with the grains inside, optionally with a flat bottom and an orifice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<CylinderWallSpec>,
    /// Static triangle mesh read from an STL or OBJ file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshWallSpec>,
    /// Take the wall away at this time (s, ≥ 0): a gate, such as the plate under a silo's
    /// orifice that opens it. Default: the wall stays for the whole run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub removed_at_s: Option<f64>,
    /// Prescribed motion of the whole wall. Default: none (the wall stays put).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
    /// Make a mesh wall a body, moved by the grains, gravity and a joint (instead of
    /// `motion`). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<super::file_bodies::DynamicsSpec>,
}

/// A wall's prescribed motion: exactly one of `rotation`, `translation` or `oscillation`.
/// The wall's shape is given where it is at t = 0 and moves rigidly from there.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// Rotation about an axis through a point (impellers, tumbling vessels, drums).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<RotationMotionSpec>,
    /// Translation at constant velocity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation: Option<TranslationMotionSpec>,
    /// Sinusoidal oscillation d(t) = A (sin(2π f τ + φ) − sin φ), τ = t − start_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oscillation: Option<OscillationMotionSpec>,
}

/// Rotation about the axis through `point_m` along `axis`, right-handed; at rest until
/// `start_s`, then ω rises linearly to its full value over `ramp_s`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RotationMotionSpec {
    /// A point of the axis (m).
    pub point_m: Vec3Spec,
    /// Axis direction (normalised; non-zero).
    pub axis: Vec3Spec,
    /// Angular velocity (rad/s, signed). Give this or `rpm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_rad_s: Option<f64>,
    /// Revolutions per minute (signed). Give this or `omega_rad_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm: Option<f64>,
    /// Ramp-up time (s, ≥ 0). Default 0 (full speed at the start).
    #[serde(default)]
    pub ramp_s: f64,
    /// Start time (s, ≥ 0). Default 0.
    #[serde(default)]
    pub start_s: f64,
}

/// Translation at `velocity_m_s` from `start_s` on.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TranslationMotionSpec {
    /// Velocity (m/s).
    pub velocity_m_s: Vec3Spec,
    /// Start time (s, ≥ 0). Default 0.
    #[serde(default)]
    pub start_s: f64,
}

/// Oscillation with amplitude vector `amplitude_m` at `frequency_hz`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OscillationMotionSpec {
    /// Amplitude vector A (m).
    pub amplitude_m: Vec3Spec,
    /// Frequency f (Hz), > 0.
    pub frequency_hz: f64,
    /// Phase φ (degrees). Default 0.
    #[serde(default)]
    pub phase_deg: f64,
    /// Start time (s, ≥ 0). Default 0.
    #[serde(default)]
    pub start_s: f64,
}

/// An infinite plane; grains live on the side its normal points to.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaneWallSpec {
    /// A point of the plane (m).
    pub point_m: Vec3Spec,
    /// Normal pointing into the grains' side (normalised; non-zero).
    pub normal: Vec3Spec,
}

/// An axis-aligned box wall: 6 inward-facing infinite planes `NAME.xmin`, `NAME.xmax`,
/// `NAME.ymin`, `NAME.ymax`, `NAME.zmin`, `NAME.zmax` (5 without `zmax` when `open_top`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxWallSpec {
    /// Lower corner (m).
    pub min_m: Vec3Spec,
    /// Upper corner (m), > `min_m` on every axis.
    pub max_m: Vec3Spec,
    /// Leave out the top face (the plane at `max_m` z). Default false (closed box).
    #[serde(default)]
    pub open_top: bool,
}

/// A finite cylinder wall with the grains inside.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderWallSpec {
    /// Centre of the bottom end (m).
    pub base_m: Vec3Spec,
    /// Axis direction from the bottom up (normalised; non-zero). Default `[0, 0, 1]`.
    #[serde(default = "default_axis")]
    pub axis: Vec3Spec,
    /// Inner radius (m), > 0.
    pub radius_m: f64,
    /// Height (m), > 0.
    pub height_m: f64,
    /// Flat bottom at `base_m`. Default false (an open tube).
    #[serde(default)]
    pub bottom: bool,
    /// Radius of a central circular orifice in the bottom (m), in [0, `radius_m`).
    /// Default 0 (closed). Needs `bottom`.
    #[serde(default)]
    pub orifice_radius_m: f64,
    /// Keep the orifice shut (the bottom a full disc) until this time (s): the silo is
    /// filled and settles with its gate closed, then opens. Default 0 (open from the start).
    #[serde(default)]
    pub orifice_opens_at_s: f64,
    /// Rotation of the cylinder about its own axis (rad/s, right-handed about `axis`): a
    /// rotating drum. The shape does not change; grains feel the wall's velocity. Default 0.
    #[serde(default)]
    pub angular_velocity_rad_s: f64,
}

/// A mesh wall: the file's vertices are scaled, then rotated, then translated.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshWallSpec {
    /// STL or OBJ file, relative to the scenario file's folder (or absolute). Give this
    /// or `generate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// A mesh built by one of mixdem's generators instead of a file (`mixdem mesh`
    /// lists them), placed like a file's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generate: Option<GenerateSpec>,
    /// Uniform scale factor applied first (e.g. 0.001 for a file in millimetres), > 0.
    /// Default 1.
    #[serde(default = "default_scale")]
    pub scale: f64,
    /// Rotation applied after scaling. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotate: Option<RotationSpec>,
    /// Translation applied last (m). Default zero.
    #[serde(default)]
    pub translate_m: Vec3Spec,
}

/// A generated mesh: the generator, the part and parameters over its defaults.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GenerateSpec {
    /// drum, mill, double_cone, v_blender, tote, flat_blade, ribbon or silo.
    pub kind: String,
    /// The part: "vessel" (the mixers), "impeller" (flat_blade, ribbon) or "body" (ball,
    /// block, rod). Default: the kind's first part ("vessel" for a mixer).
    #[serde(default = "default_part")]
    pub part: String,
    /// Parameters by name (`mixdem mesh` lists them with their defaults and units).
    #[serde(default)]
    pub params: std::collections::BTreeMap<String, f64>,
}

fn default_part() -> String {
    String::new()
}

fn default_scale() -> f64 {
    1.0
}

/// A rotation about an axis through the origin, right-handed.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// Rotation axis (normalised; non-zero).
    pub axis: Vec3Spec,
    /// Angle (degrees).
    pub angle_deg: f64,
}
