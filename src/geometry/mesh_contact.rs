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
mod tests {
    use super::*;

    fn mesh(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> TriMeshData {
        TriMeshData {
            vertices: vertices.iter().map(|&v| Vec3::from_array(v)).collect(),
            triangles: triangles.to_vec(),
        }
    }

    /// The 1 m × 1 m floor of `assets/floor_2tri.obj`: two triangles sharing the diagonal.
    fn floor() -> TriMeshData {
        mesh(
            &[
                [-0.5, -0.5, 0.0],
                [0.5, -0.5, 0.0],
                [0.5, 0.5, 0.0],
                [-0.5, 0.5, 0.0],
            ],
            &[[0, 1, 2], [0, 2, 3]],
        )
    }

    fn contacts(centre: Vec3, radius: f64, m: &TriMeshData) -> Vec<MeshContact> {
        let topo = MeshTopology::new(m);
        let all: Vec<u32> = (0..m.triangles.len() as u32).collect();
        let mut out = Vec::new();
        sphere_mesh_contacts(centre, radius, m, &topo, &all, &mut out);
        out
    }

    fn assert_one_plane_contact(c: &[MeshContact], overlap: f64, at: Vec3) {
        assert_eq!(c.len(), 1, "at {at}: {c:?}");
        assert!((c[0].overlap - overlap).abs() < 1e-12, "at {at}: {c:?}");
        assert!((c[0].normal - Vec3::Z).length() < 1e-12, "at {at}: {c:?}");
    }

    #[test]
    fn topology_of_the_floor() {
        let topo = MeshTopology::new(&floor());
        // Triangle 0 = (0,1,2): edge 2 is 2→0, the diagonal, shared with triangle 1's edge 0.
        assert_eq!(topo.neighbour(0, 2), Some(1));
        assert_eq!(topo.neighbour(1, 0), Some(0));
        assert_eq!(topo.neighbour(0, 0), None);
        assert_eq!(topo.vertex_triangles(0), &[0, 1]);
        assert_eq!(topo.vertex_triangles(1), &[0]);
        assert!(topo.shares_edge(0, 2, 1));
        assert!(!topo.shares_edge(0, 0, 1));
        assert!(topo.shares_vertex(0, 0, 1));
        assert!(!topo.shares_vertex(0, 1, 1));
        assert_eq!(topo.neighbour(7, 0), None);
        assert!(topo.vertex_triangles(99).is_empty());
    }

    #[test]
    fn coplanar_pair_gives_one_contact_everywhere() {
        let m = floor();
        let r = 0.1;
        for at in [
            Vec3::new(0.2, -0.2, 0.08),   // face of triangle 0
            Vec3::new(-0.2, 0.2, 0.08),   // face of triangle 1
            Vec3::new(0.1, 0.1, 0.08),    // exactly over the shared edge
            Vec3::new(0.1, 0.1001, 0.08), // just beside it
            Vec3::new(-0.5, -0.5, 0.08),  // over a shared vertex
            Vec3::new(0.5, 0.5, 0.08),    // over the other shared vertex
        ] {
            assert_one_plane_contact(&contacts(at, r, &m), r - at.z, at);
        }
    }

    #[test]
    fn centre_on_the_plane_has_the_face_normal() {
        let c = contacts(Vec3::new(0.2, -0.1, 0.0), 0.05, &floor());
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].normal, Vec3::Z);
        assert_eq!(c[0].overlap, 0.05);
        // Also exactly on the shared edge and on a shared vertex.
        for at in [Vec3::new(0.1, 0.1, 0.0), Vec3::new(0.5, 0.5, 0.0)] {
            let c = contacts(at, 0.05, &floor());
            assert_eq!(c.len(), 1, "{c:?}");
            assert!(c[0].normal.is_finite() && (c[0].normal.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn sphere_below_the_floor_is_pushed_down() {
        let c = contacts(Vec3::new(0.2, -0.1, -0.03), 0.05, &floor());
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].normal, -Vec3::Z);
    }

    #[test]
    fn rolling_across_the_shared_edge() {
        let m = floor();
        let topo = MeshTopology::new(&m);
        let (r, h) = (0.1, 0.093);
        let mut out = Vec::new();
        for (from, to) in [
            (Vec3::new(-0.3, 0.2, h), Vec3::new(0.2, -0.3, h)), // across the diagonal
            (Vec3::new(-0.45, -0.45, h), Vec3::new(0.45, 0.45, h)), // along the diagonal
            (Vec3::new(0.3, 0.5, h), Vec3::new(0.5, 0.3, h)),   // across a shared corner
        ] {
            for i in 0..=200 {
                let at = from + (to - from) * (i as f64 / 200.0);
                out.clear();
                sphere_mesh_contacts(at, r, &m, &topo, &[0, 1], &mut out);
                assert_one_plane_contact(&out, r - h, at);
            }
        }
    }

    #[test]
    fn concave_valley_gives_two_face_contacts() {
        // Two planes z = -x and z = x, each a quad of two triangles, valley along the y axis.
        let m = mesh(
            &[
                [-1.0, -1.0, 1.0],
                [0.0, -1.0, 0.0],
                [0.0, 1.0, 0.0],
                [-1.0, 1.0, 1.0],
                [1.0, -1.0, 1.0],
                [1.0, 1.0, 1.0],
            ],
            &[[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]],
        );
        // Centre 1 above the valley: distance 1/√2 to each plane; at y = 0 the touching
        // points are on the quads' diagonals (edge contacts of two coplanar triangles).
        let s = 1.0 / 2f64.sqrt();
        for y in [0.0, 0.3, -0.2] {
            let c = contacts(Vec3::new(0.0, y, 1.0), 0.8, &m);
            assert_eq!(c.len(), 2, "{c:?}");
            assert!(c[0].normal.x * c[1].normal.x < 0.0);
            for x in c {
                assert!(y == 0.0 || x.feature == Feature::Face);
                assert!((x.overlap - (0.8 - s)).abs() < 1e-12);
                assert!((x.normal.z - s).abs() < 1e-12 && (x.normal.x.abs() - s).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn convex_ridge_gives_one_edge_contact() {
        // Roof z = 1 - |x| with the ridge along the y axis.
        let m = mesh(
            &[
                [-1.0, -1.0, 0.0],
                [0.0, -1.0, 1.0],
                [0.0, 1.0, 1.0],
                [-1.0, 1.0, 0.0],
                [1.0, -1.0, 0.0],
                [1.0, 1.0, 0.0],
            ],
            &[[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]],
        );
        for y in [-0.3, 0.0, 0.25] {
            let c = contacts(Vec3::new(0.0, y, 1.5), 0.6, &m);
            assert_eq!(c.len(), 1, "{c:?}");
            assert!(matches!(c[0].feature, Feature::Edge(_)));
            assert!((c[0].overlap - 0.1).abs() < 1e-12);
            assert!((c[0].normal - Vec3::Z).length() < 1e-12);
        }
    }

    /// Six triangles around the origin; the shared vertex is in a different local slot in each.
    fn fan() -> TriMeshData {
        let mut vertices = vec![[0.0, 0.0, 0.0]];
        for k in 0..6 {
            let a = k as f64 * std::f64::consts::PI / 3.0;
            vertices.push([a.cos(), a.sin(), 0.0]);
        }
        let triangles: Vec<[u32; 3]> = (0..6u32)
            .map(|k| {
                let t = [0, 1 + k, 1 + (k + 1) % 6];
                [
                    t[(k % 3) as usize],
                    t[((k + 1) % 3) as usize],
                    t[((k + 2) % 3) as usize],
                ]
            })
            .collect();
        mesh(&vertices, &triangles)
    }

    #[test]
    fn fan_vertex_gives_one_contact() {
        let m = fan();
        let c = contacts(Vec3::new(0.0, 0.0, 0.05), 0.1, &m);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!(matches!(c[0].feature, Feature::Vertex(_)));
        assert_one_plane_contact(&c, 0.05, Vec3::ZERO);
        // Near the vertex, at all scales and angles, still one contact.
        for rho in [1e-14, 1e-11, 1e-9, 1e-8, 1e-7, 1e-6, 1e-4, 1e-3, 1e-2, 0.05] {
            for j in 0..24 {
                let a = j as f64 * std::f64::consts::PI / 12.0 + 0.1;
                let at = Vec3::new(rho * a.cos(), rho * a.sin(), 0.09);
                assert_one_plane_contact(&contacts(at, 0.1, &m), 0.01, at);
            }
        }
    }

    #[test]
    fn unmerged_vertices_are_identified() {
        // The floor with each triangle owning its own vertex copies.
        let m = mesh(
            &[
                [-0.5, -0.5, 0.0],
                [0.5, -0.5, 0.0],
                [0.5, 0.5, 0.0],
                [-0.5, -0.5, 0.0],
                [0.5, 0.5, 0.0],
                [-0.5, 0.5, 0.0],
            ],
            &[[0, 1, 2], [3, 4, 5]],
        );
        assert_eq!(MeshTopology::new(&m).neighbour(0, 2), Some(1));
        for at in [
            Vec3::new(0.1, 0.1, 0.05),
            Vec3::new(0.1, 0.12, 0.05),
            Vec3::new(0.5, 0.5, 0.05),
        ] {
            assert_one_plane_contact(&contacts(at, 0.1, &m), 0.05, at);
        }
    }

    #[test]
    fn bad_input_does_not_panic() {
        let m = mesh(
            &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            &[[0, 1, 5], [0, 0, 1], [0, 1, 1]],
        );
        let topo = MeshTopology::new(&m);
        let mut out = Vec::new();
        sphere_mesh_contacts(
            Vec3::new(0.5, 0.0, 0.01),
            0.1,
            &m,
            &topo,
            &[0, 1, 2, 9, u32::MAX],
            &mut out,
        );
        assert_eq!(out.len(), 1, "{out:?}");
        out.clear();
        sphere_mesh_contacts(Vec3::NAN, 0.1, &m, &topo, &[1, 2], &mut out);
        sphere_mesh_contacts(Vec3::ZERO, f64::NAN, &m, &topo, &[1, 2], &mut out);
        sphere_mesh_contacts(Vec3::ZERO, -1.0, &m, &topo, &[1, 2], &mut out);
        assert!(out.is_empty());
        // A topology from another mesh: no panic either.
        let other = MeshTopology::new(&TriMeshData::default());
        sphere_mesh_contacts(
            Vec3::new(0.2, -0.2, 0.05),
            0.1,
            &floor(),
            &other,
            &[0, 1],
            &mut out,
        );
        assert_eq!(out.len(), 1);
    }

    #[test]
    fn existing_contacts_in_out_are_kept() {
        let m = floor();
        let topo = MeshTopology::new(&m);
        let mut out = contacts(Vec3::new(0.2, -0.2, 0.05), 0.1, &m);
        sphere_mesh_contacts(
            Vec3::new(0.1, 0.1, 0.05),
            0.1,
            &m,
            &topo,
            &[1, 0, 1],
            &mut out,
        );
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].triangle, 0);
    }

    #[test]
    fn cube_faces_edges_and_corners_give_one_contact() {
        // Unit cube, two triangles per face, outward normals.
        let v: Vec<[f64; 3]> = (0..8)
            .map(|i| [i & 1, (i >> 1) & 1, i >> 2].map(f64::from))
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let t: Vec<[u32; 3]> = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        let m = mesh(&v, &t);
        let d = 0.05; // distance of the centre to the cube
        for (at, normal) in [
            (Vec3::new(0.5, 0.5, 1.0 + d), Vec3::Z), // on a face diagonal
            (Vec3::new(0.99, 0.5, 1.0 + d), Vec3::Z), // face, near an edge
            (
                Vec3::new(1.0, 0.5, 1.0) + Vec3::new(1.0, 0.0, 1.0) * d / 2f64.sqrt(),
                Vec3::new(1.0, 0.0, 1.0) / 2f64.sqrt(),
            ), // edge
            (
                Vec3::ONE + Vec3::ONE * d / 3f64.sqrt(),
                Vec3::ONE / 3f64.sqrt(),
            ), // corner
        ] {
            let c = contacts(at, 0.1, &m);
            assert_eq!(c.len(), 1, "at {at}: {c:?}");
            assert!((c[0].overlap - (0.1 - d)).abs() < 1e-12, "at {at}: {c:?}");
            assert!((c[0].normal - normal).length() < 1e-12, "at {at}: {c:?}");
        }
    }

    #[test]
    fn jittered_planar_grid_gives_one_contact_everywhere() {
        // A 5 × 5 grid in z = 0 with jittered interior vertices and mixed diagonals.
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 5usize;
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let inner = i > 0 && i < n && j > 0 && j < n;
                let (dx, dy) = if inner {
                    (rnd() - 0.5, rnd() - 0.5)
                } else {
                    (0.0, 0.0)
                };
                v.push([
                    (i as f64 + 0.4 * dx) / n as f64,
                    (j as f64 + 0.4 * dy) / n as f64,
                    0.0,
                ]);
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    t.extend([[a, b, c], [a, c, d]]);
                } else {
                    t.extend([[a, b, d], [b, c, d]]);
                }
            }
        }
        let m = mesh(&v, &t);
        let (r, h) = (0.15, 0.12);
        let mut points: Vec<Vec3> = m.vertices.iter().map(|p| Vec3::new(p.x, p.y, h)).collect();
        points.extend((0..2000).map(|_| Vec3::new(0.2 + 0.6 * rnd(), 0.2 + 0.6 * rnd(), h)));
        for at in points
            .into_iter()
            .filter(|p| (0.15..=0.85).contains(&p.x) && (0.15..=0.85).contains(&p.y))
        {
            assert_one_plane_contact(&contacts(at, r, &m), r - h, at);
        }
    }
}
