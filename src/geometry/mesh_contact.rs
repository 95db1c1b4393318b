//! Sphere–triangle-mesh contacts, counted once on edges and vertices shared by several triangles.
//!
//! Each candidate triangle gives at most one closest point (on its face, an edge or a vertex).
//! A sphere over the shared edge of two coplanar triangles would then touch "both" triangles at
//! the same point; [`sphere_mesh_contacts`] keeps one contact per real touching point:
//!
//! 1. An edge or vertex contact is dropped when a triangle that also owns that edge or vertex
//!    has a strictly closer point: the edge/vertex point is then not a local minimum of the
//!    distance to the mesh, so it is not a real contact (the neighbour, or one of its own
//!    neighbours, carries it).
//! 2. The rest is processed face contacts first, then edge, then vertex contacts (ties: smaller
//!    distance first). An edge contact is dropped when a triangle sharing that edge (the
//!    neighbour across it, or any triangle with the same two vertices) was already accepted; a
//!    vertex contact when any triangle using the vertex was. Any contact is also dropped when
//!    its point coincides (to 1e-6 radius) with an accepted one, which covers points that
//!    rounding puts in the face region of two triangles at once.
//!
//! Vertices at exactly the same position count as one vertex, so meshes whose triangles do
//! not share vertex indices (e.g. raw STL soups) behave like merged ones. Contacts are
//! two-sided: a sphere behind a face touches it too, with the normal pointing backwards.

use super::mesh::TriMeshData;
use super::triangle::{Feature, closest_point};
use crate::math::Vec3;
use std::collections::HashMap;

/// Marks "no neighbour" / "invalid" in the index tables.
const NONE: u32 = u32::MAX;
/// Two contact points closer than this fraction of the radius are the same contact.
const SAME_POINT_REL: f64 = 1e-6;
/// Below this fraction of the radius, the centre-to-point direction is replaced by the face normal.
const NORMAL_REL: f64 = 1e-9;

/// Adjacency of a triangle mesh, built once, used to tell whether two triangles share an edge
/// or a vertex. Vertices at the same position (same f64 bits) are identified.
#[derive(Clone, Debug, Default)]
pub struct MeshTopology {
    /// Vertex index → smallest vertex index at the same position.
    canonical: Vec<u32>,
    /// Triangles in canonical vertex indices (`[NONE; 3]` for a triangle with a bad index).
    tris: Vec<[u32; 3]>,
    /// Per triangle and local edge `k` (from vertex `k` to `(k+1)%3`): the triangle across it.
    neighbours: Vec<[u32; 3]>,
    /// CSR offsets into `vertex_tris`, indexed by canonical vertex index (`len = vertices + 1`).
    vertex_offsets: Vec<u32>,
    /// Triangles using each canonical vertex, sorted.
    vertex_tris: Vec<u32>,
}

impl MeshTopology {
    /// Builds the adjacency of `mesh`. Triangles with out-of-range indices get no neighbours.
    pub fn new(mesh: &TriMeshData) -> Self {
        let nv = mesh.vertices.len();
        let mut first_at: HashMap<[u64; 3], u32> = HashMap::with_capacity(nv);
        let canonical: Vec<u32> = mesh
            .vertices
            .iter()
            .enumerate()
            .map(|(i, v)| {
                // `+ 0.0` turns -0.0 into 0.0 so that both spellings of zero match.
                let key = [
                    (v.x + 0.0).to_bits(),
                    (v.y + 0.0).to_bits(),
                    (v.z + 0.0).to_bits(),
                ];
                *first_at.entry(key).or_insert(i as u32)
            })
            .collect();
        let tris: Vec<[u32; 3]> = mesh
            .triangles
            .iter()
            .map(|t| {
                let c = t.map(|i| canonical.get(i as usize).copied().unwrap_or(NONE));
                if c.contains(&NONE) { [NONE; 3] } else { c }
            })
            .collect();

        let mut neighbours = vec![[NONE; 3]; tris.len()];
        let mut first_edge: HashMap<(u32, u32), (u32, u8)> = HashMap::with_capacity(tris.len() * 2);
        for (t, tri) in tris.iter().enumerate() {
            if tri[0] == NONE {
                continue;
            }
            for k in 0..3u8 {
                let (a, b) = (tri[k as usize], tri[(k as usize + 1) % 3]);
                if a == b {
                    continue;
                }
                let key = (a.min(b), a.max(b));
                match first_edge.get(&key) {
                    None => {
                        first_edge.insert(key, (t as u32, k));
                    }
                    Some(&(u, ku)) => {
                        // For a non-manifold edge, later triangles all point at the first one.
                        if neighbours[u as usize][ku as usize] == NONE {
                            neighbours[u as usize][ku as usize] = t as u32;
                        }
                        neighbours[t][k as usize] = u;
                    }
                }
            }
        }

        let mut counts = vec![0u32; nv + 1];
        for tri in tris.iter().filter(|t| t[0] != NONE) {
            for (k, &v) in tri.iter().enumerate() {
                if !tri[..k].contains(&v) {
                    counts[v as usize + 1] += 1;
                }
            }
        }
        for i in 0..nv {
            counts[i + 1] += counts[i];
        }
        let vertex_offsets = counts;
        let mut fill = vertex_offsets.clone();
        let mut vertex_tris = vec![0u32; vertex_offsets[nv] as usize];
        for (t, tri) in tris.iter().enumerate().filter(|(_, t)| t[0] != NONE) {
            for (k, &v) in tri.iter().enumerate() {
                if !tri[..k].contains(&v) {
                    vertex_tris[fill[v as usize] as usize] = t as u32;
                    fill[v as usize] += 1;
                }
            }
        }
        MeshTopology {
            canonical,
            tris,
            neighbours,
            vertex_offsets,
            vertex_tris,
        }
    }

    /// Number of triangles of the mesh this was built from.
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// The smallest vertex index at the same position as vertex `v` (`None` if out of range).
    pub fn canonical_vertex(&self, v: u32) -> Option<u32> {
        self.canonical.get(v as usize).copied()
    }

    /// The triangle across local edge `k` (vertex `k` to `(k+1)%3`) of triangle `t`, if any.
    pub fn neighbour(&self, t: u32, k: u8) -> Option<u32> {
        let n = *self.neighbours.get(t as usize)?.get(k as usize)?;
        (n != NONE).then_some(n)
    }

    /// The triangles using vertex `v` (or any vertex at the same position), in increasing order.
    pub fn vertex_triangles(&self, v: u32) -> &[u32] {
        let Some(c) = self.canonical_vertex(v) else {
            return &[];
        };
        let (s, e) = (
            self.vertex_offsets[c as usize],
            self.vertex_offsets[c as usize + 1],
        );
        &self.vertex_tris[s as usize..e as usize]
    }

    /// Whether triangle `u` also has local edge `k` of triangle `t` (true for `u == t`).
    pub fn shares_edge(&self, t: u32, k: u8, u: u32) -> bool {
        self.feature_key(t, Feature::Edge(k))
            .is_some_and(|key| self.owns(u, key))
    }

    /// Whether triangle `u` also uses local vertex `k` of triangle `t` (true for `u == t`).
    pub fn shares_vertex(&self, t: u32, k: u8, u: u32) -> bool {
        self.feature_key(t, Feature::Vertex(k))
            .is_some_and(|key| self.owns(u, key))
    }

    /// Canonical vertices of an edge or vertex feature of `t` (`(v, v)` for a vertex); `None`
    /// for a face or a bad index.
    fn feature_key(&self, t: u32, f: Feature) -> Option<(u32, u32)> {
        let tri = self.tris.get(t as usize).filter(|tri| tri[0] != NONE)?;
        match f {
            Feature::Face => None,
            Feature::Edge(k) => Some((*tri.get(k as usize)?, tri[(k as usize + 1) % 3])),
            Feature::Vertex(k) => tri.get(k as usize).map(|&v| (v, v)),
        }
    }

    /// Whether triangle `u` uses both canonical vertices of `key`.
    fn owns(&self, u: u32, key: (u32, u32)) -> bool {
        self.tris
            .get(u as usize)
            .is_some_and(|t| t[0] != NONE && t.contains(&key.0) && t.contains(&key.1))
    }
}

/// One sphere–mesh contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshContact {
    /// Index of the triangle in the mesh.
    pub triangle: u32,
    /// Feature of that triangle the closest point lies on.
    pub feature: Feature,
    /// Closest point on the mesh (m).
    pub point: Vec3,
    /// Unit normal from the mesh point towards the sphere centre (the face normal, oriented to
    /// the centre's side, for a face contact; the face normal when the centre is on the mesh).
    pub normal: Vec3,
    /// Overlap `radius - distance` (m), > 0.
    pub overlap: f64,
}

/// Appends to `out` the contacts of the sphere (`centre`, `radius`) with the `candidates`
/// triangles of `mesh` (e.g. from a broad phase), one per touching point: see the module docs.
///
/// `topo` must be built from `mesh`. Candidates with out-of-range indices are skipped. Apart
/// from growing `out`, nothing is allocated. Contacts already in `out` are left untouched.
pub fn sphere_mesh_contacts(
    centre: Vec3,
    radius: f64,
    mesh: &TriMeshData,
    topo: &MeshTopology,
    candidates: &[u32],
    out: &mut Vec<MeshContact>,
) {
    let start = out.len();
    for &t in candidates {
        if let Some(c) = triangle_contact(centre, radius, mesh, t) {
            out.push(c);
        }
    }
    let end = out.len();

    // 1. Drop edge/vertex contacts that a triangle owning the same feature beats (in-place
    //    partition; swaps keep the set `out[start..end]` the same while it is scanned).
    let mut keep = start;
    for i in start..end {
        let ci = out[i];
        let dominated = topo
            .feature_key(ci.triangle, ci.feature)
            .is_some_and(|key| {
                out[start..end]
                    .iter()
                    .any(|cj| cj.overlap > ci.overlap && topo.owns(cj.triangle, key))
            });
        if !dominated {
            out.swap(keep, i);
            keep += 1;
        }
    }
    out.truncate(keep);

    // 2. Faces, then edges, then vertices; deeper first; triangle index for determinism.
    let rank = |f: Feature| match f {
        Feature::Face => 0u8,
        Feature::Edge(_) => 1,
        Feature::Vertex(_) => 2,
    };
    out[start..].sort_unstable_by(|x, y| {
        (rank(x.feature), y.overlap, x.triangle)
            .partial_cmp(&(rank(y.feature), x.overlap, y.triangle))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let same_point2 = (SAME_POINT_REL * radius).powi(2);
    let mut accepted = start;
    for i in start..out.len() {
        let ci = out[i];
        let key = topo.feature_key(ci.triangle, ci.feature);
        let duplicate = out[start..accepted].iter().any(|a| {
            a.triangle == ci.triangle
                || (a.point - ci.point).length_squared() <= same_point2
                || key.is_some_and(|key| topo.owns(a.triangle, key))
        });
        if !duplicate {
            out[accepted] = ci;
            accepted += 1;
        }
    }
    out.truncate(accepted);
}

/// The contact of the sphere with triangle `t` alone, if it touches it.
fn triangle_contact(centre: Vec3, radius: f64, mesh: &TriMeshData, t: u32) -> Option<MeshContact> {
    let tri = mesh.triangles.get(t as usize)?;
    let a = *mesh.vertices.get(tri[0] as usize)?;
    let b = *mesh.vertices.get(tri[1] as usize)?;
    let c = *mesh.vertices.get(tri[2] as usize)?;
    let (point, feature) = closest_point(centre, a, b, c);
    let face_normal = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Z);
    let (distance, normal) = if feature == Feature::Face {
        // Exact plane distance: no noise from the reconstructed point, and no 0/0 on the plane.
        let s = (centre - a).dot(face_normal);
        (s.abs(), if s >= 0.0 { face_normal } else { -face_normal })
    } else {
        let d = centre - point;
        let distance = d.length();
        if distance > NORMAL_REL * radius {
            (distance, d / distance)
        } else {
            (distance, face_normal)
        }
    };
    (distance < radius).then_some(MeshContact {
        triangle: t,
        feature,
        point,
        normal,
        overlap: radius - distance,
    })
}

#[cfg(test)]
#[path = "mesh_contact_tests.rs"]
mod tests;
