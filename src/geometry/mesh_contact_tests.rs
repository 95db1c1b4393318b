//! Tests of `mesh_contact`.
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
