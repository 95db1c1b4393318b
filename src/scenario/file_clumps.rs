//! Scenario-file types of clump templates: rigid clumps of overlapping spheres.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::file::Vec3Spec;

/// A clump template: a name and exactly one shape, a built-in (`dimer`, `linear_trimer`,
/// `triangular_trimer`, `tetrahedron`, `rod`) or a list of `spheres`. A grain source with
/// `"clump": NAME` makes clumps of it. Its mass properties are those of the union of the
/// spheres (overlaps counted once).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ClumpSpec {
    /// Unique name, referred to by grain sources.
    pub name: String,
    /// Two spheres along x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimer: Option<BuiltinClumpSpec>,
    /// Three spheres along x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_trimer: Option<BuiltinClumpSpec>,
    /// Three spheres at the corners of an equilateral triangle in the xy plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangular_trimer: Option<BuiltinClumpSpec>,
    /// Four spheres at the vertices of a regular tetrahedron (edge = the centre spacing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tetrahedron: Option<BuiltinClumpSpec>,
    /// `count` spheres along x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rod: Option<RodClumpSpec>,
    /// Spheres given one by one, in the template's own frame (at most 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spheres: Option<Vec<ClumpSphereSpec>>,
}

/// A built-in template of equal spheres: their diameter, and either the distance between
/// neighbouring centres (`spacing_m`) or the overlap as a fraction of the diameter
/// (`overlap`: spacing = diameter × (1 − overlap)). Exactly one of the two.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BuiltinClumpSpec {
    /// Sphere diameter (m), > 0.
    pub diameter_m: f64,
    /// Distance between neighbouring centres (m), in (0, diameter].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_m: Option<f64>,
    /// Overlap of neighbouring spheres over the diameter, in [0, 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overlap: Option<f64>,
}

/// A rod of `count` equal spheres (see [`BuiltinClumpSpec`] for the other fields).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RodClumpSpec {
    /// Number of spheres, 2 to 100.
    pub count: u32,
    /// Sphere diameter (m), > 0.
    pub diameter_m: f64,
    /// Distance between neighbouring centres (m), in (0, diameter].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_m: Option<f64>,
    /// Overlap of neighbouring spheres over the diameter, in [0, 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overlap: Option<f64>,
}

/// One sphere of a listed template.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ClumpSphereSpec {
    /// Centre in the template's frame (m).
    pub offset_m: Vec3Spec,
    /// Diameter (m), > 0.
    pub diameter_m: f64,
}
