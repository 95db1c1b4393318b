//! Scenario-file types of grain sources: fill regions, arrangements, size distributions and
//! explicit grains.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::file::{RotationSpec, SpeciesChoice, Vec3Spec};

/// One source of grains: either a `fill` of a region or an `explicit` list. Exactly one of
/// the two must be given. Each source draws its random numbers from its own stream derived
/// from `run.seed` and the source's index, so editing one source leaves the others as they were.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GrainSourceSpec {
    /// Region to fill with grains. Every grain lies entirely inside it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill: Option<RegionSpec>,
    /// Grains given one by one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explicit: Option<Vec<ExplicitGrainSpec>>,
    /// Material name of the grains.
    pub material: String,
    /// Make clumps of this template (a name from `clumps`) instead of spheres. A fill then
    /// places them with uniformly random orientations and takes no `size`: each clump
    /// fills the place of its bounding sphere (the smallest about its centre of mass that
    /// holds it), so no two overlap; explicit grains give the centre of mass as
    /// `position_m`, an optional `orientation` and no `diameter_m`. Default: spheres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clump: Option<String>,
    /// Fill only: how grains are placed. Default `"lattice"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arrangement: Option<Arrangement>,
    /// Fill only: number of grains. Required for `"random"`; for `"lattice"` it takes the
    /// first `count` lattice points (bottom z layers first, then y, then x; along the axis
    /// first for a cylinder) and it is an error if fewer fit. Default (lattice): every
    /// lattice point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    /// Fill, lattice only: lattice spacing (m), ≥ the largest diameter. Default 1.01 × the
    /// largest diameter of `size`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_m: Option<f64>,
    /// Fill only (required there): grain size distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<SizeSpec>,
    /// Species of the grains. Default: the first species. For `explicit` only a species
    /// name is allowed here; it is the default of the grains that name none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<SpeciesChoice>,
    /// Initial velocity (m/s) of every grain (default for explicit grains). Default zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<Vec3Spec>,
    /// Initial angular velocity (rad/s) of every grain (default for explicit grains).
    /// Default zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity_rad_s: Option<Vec3Spec>,
    /// Hold the grains' rotation fixed (default for explicit grains). Default false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_locked: Option<bool>,
}

/// How a fill places its grains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    /// Simple cubic lattice with spacing `spacing_m`, one radius (of the largest grain)
    /// away from the region's boundary.
    #[default]
    Lattice,
    /// Non-overlapping random sequential insertion of `count` grains, uniform in the region,
    /// largest grains first (so grain ids of a random fill are ordered by decreasing size).
    /// It gives up after 1000 × `count` attempts, or earlier once its acceptance rate shows
    /// that the remaining grains cannot fit within that budget. Random insertion reaches a
    /// solid fraction of about 0.35 for equal spheres; use the lattice (and settle) for
    /// denser packings. No grain is placed overlapping a mesh wall (as it is at t = 0),
    /// so a vessel can be filled around its impeller.
    Random,
}

/// A region to fill: `{"box": {...}}` or `{"cylinder": {...}}`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RegionSpec {
    /// Axis-aligned box.
    #[serde(rename = "box")]
    Cuboid(BoxRegionSpec),
    /// Solid cylinder.
    Cylinder(CylinderRegionSpec),
}

/// An axis-aligned box region.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxRegionSpec {
    /// Lower corner (m).
    pub min_m: Vec3Spec,
    /// Upper corner (m), > `min_m` on every axis.
    pub max_m: Vec3Spec,
}

/// A solid cylinder region from `base_m` along `axis` for `height_m`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderRegionSpec {
    /// Centre of the bottom disc (m).
    pub base_m: Vec3Spec,
    /// Axis direction (normalised; non-zero). Default `[0, 0, 1]`.
    #[serde(default = "default_axis")]
    pub axis: Vec3Spec,
    /// Radius (m), > 0.
    pub radius_m: f64,
    /// Height along the axis (m), > 0.
    pub height_m: f64,
}

pub(super) fn default_axis() -> Vec3Spec {
    [0.0, 0.0, 1.0]
}

/// Grain size distribution (diameters).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SizeSpec {
    /// Every grain has the same diameter.
    Mono {
        /// Diameter (m), > 0.
        diameter_m: f64,
    },
    /// Diameters uniformly distributed (by number) between `min_m` and `max_m`.
    Uniform {
        /// Smallest diameter (m), > 0.
        min_m: f64,
        /// Largest diameter (m), ≥ `min_m`.
        max_m: f64,
    },
    /// A list of diameters with their fractions. The realised counts match the fractions
    /// exactly (largest-remainder rounding), shuffled among the grains.
    Discrete {
        /// Diameters (m), each > 0.
        diameters_m: Vec<f64>,
        /// Fractions, one per diameter, ≥ 0, summing to 1.
        fractions: Vec<f64>,
        /// Whether `fractions` count grains (`"number"`) or mass (`"mass"`). Default
        /// `"number"`. Mass fractions become number fractions by dividing by d³.
        #[serde(default)]
        by: FractionBasis,
    },
}

/// What the fractions of a discrete size distribution measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FractionBasis {
    /// Fractions of the number of grains.
    #[default]
    Number,
    /// Fractions of the total mass (equal densities within a source).
    Mass,
}

/// One explicitly placed grain.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExplicitGrainSpec {
    /// Centre position (m); a clump's centre of mass.
    pub position_m: Vec3Spec,
    /// Diameter (m), > 0. Required for a sphere; not given for a clump.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// A clump's orientation: the rotation of its template's frame. Default: none (the
    /// template as written).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<RotationSpec>,
    /// Initial velocity (m/s). Default: the source's `velocity_m_s`, else zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<Vec3Spec>,
    /// Initial angular velocity (rad/s). Default: the source's value, else zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity_rad_s: Option<Vec3Spec>,
    /// Hold the rotation fixed. Default: the source's value, else false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_locked: Option<bool>,
    /// Species name. Default: the source's species, else the first species.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<String>,
}
