//! Triangle meshes: the in-memory type shared by both backends.

use crate::math::Vec3;

/// A triangle mesh in world coordinates (m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMeshData {
    /// Vertex positions (m).
    pub vertices: Vec<Vec3>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from the grains' side.
    pub triangles: Vec<[u32; 3]>,
}
