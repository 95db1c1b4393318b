//! Building blocks of the mixer generators: surfaces of revolution, swept sections
//! (closed prisms along a path: a helical ribbon, a box, a shaft), clipping by a plane
//! and welding of coincident vertices.
//!
//! Orientation: a surface of revolution faces the side its profile's left normal points
//! to (a vessel's inside, when the profile runs from the bottom centre out and up); a
//! swept section faces away from its path (a solid, grains outside).

use std::collections::HashMap;

use super::mesh::TriMeshData;
use crate::math::Vec3;

/// A mesh under construction.
#[derive(Default)]
pub struct Builder {
    /// Vertices (m).
    pub vertices: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

impl Builder {
    /// Add a vertex; its index.
    pub fn vertex(&mut self, p: Vec3) -> u32 {
        self.vertices.push(p);
        (self.vertices.len() - 1) as u32
    }

    /// Add triangle `t` turned so that its normal points along `towards` (a triangle of
    /// zero area is left out).
    pub fn triangle(&mut self, t: [u32; 3], towards: Vec3) {
        let [a, b, c] = t.map(|k| self.vertices[k as usize]);
        let n = (b - a).cross(c - a);
        if n.length_squared() <= 1e-30 * (b - a).length_squared().max(1e-300) {
            return;
        }
        if n.dot(towards) >= 0.0 {
            self.triangles.push(t);
        } else {
            self.triangles.push([t[0], t[2], t[1]]);
        }
    }

    /// Add quad `q` (in order around it) as two triangles facing `towards`.
    pub fn quad(&mut self, q: [u32; 4], towards: Vec3) {
        self.triangle([q[0], q[1], q[2]], towards);
        self.triangle([q[0], q[2], q[3]], towards);
    }

    /// Append another mesh.
    pub fn append(&mut self, m: &TriMeshData) {
        let first = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&m.vertices);
        self.triangles
            .extend(m.triangles.iter().map(|t| t.map(|v| v + first)));
    }

    /// The finished mesh.
    pub fn finish(self) -> TriMeshData {
        TriMeshData {
            vertices: self.vertices,
            triangles: self.triangles,
        }
    }
}

/// An orthonormal frame: `axis` and two unit vectors normal to it.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Origin (m).
    pub origin: Vec3,
    /// Axis (unit).
    pub axis: Vec3,
    /// First radial direction.
    pub e1: Vec3,
    /// Second radial direction, axis × e1.
    pub e2: Vec3,
}

impl Frame {
    /// The frame at `origin` about `axis` (normalised), e1 chosen from the coordinate
    /// axes (x for an axis along y or z, z for an axis along x).
    pub fn new(origin: Vec3, axis: Vec3) -> Frame {
        let axis = axis.normalize();
        let pick = if axis.x.abs() > 0.9 { Vec3::Z } else { Vec3::X };
        let e1 = (pick - pick.dot(axis) * axis).normalize();
        Frame {
            origin,
            axis,
            e1,
            e2: axis.cross(e1),
        }
    }

    /// The point at radius `r`, angle `phi` (from e1 towards e2) and height `h`.
    pub fn at(&self, r: f64, phi: f64, h: f64) -> Vec3 {
        self.origin + h * self.axis + r * (phi.cos() * self.e1 + phi.sin() * self.e2)
    }
}

/// The surface of revolution of `profile` ((radius, height) points, in order) about
/// `frame`'s axis in `segments` facets starting at angle `phase`; it faces the left
/// normal of the profile (rotate its direction by +90° in the (r, h) plane), or the
/// other side if `flip`. A profile point of radius 0 becomes one vertex on the axis.
pub fn revolve(
    frame: &Frame,
    profile: &[(f64, f64)],
    segments: u32,
    phase: f64,
    flip: bool,
) -> TriMeshData {
    let n = segments.max(3) as usize;
    let mut b = Builder::default();
    let angle = |j: usize| phase + std::f64::consts::TAU * j as f64 / n as f64;
    let rings: Vec<Vec<u32>> = profile
        .iter()
        .map(|&(r, h)| {
            if r == 0.0 {
                vec![b.vertex(frame.at(0.0, 0.0, h)); n]
            } else {
                (0..n).map(|j| b.vertex(frame.at(r, angle(j), h))).collect()
            }
        })
        .collect();
    for k in 0..profile.len().saturating_sub(1) {
        let (dr, dh) = (
            profile[k + 1].0 - profile[k].0,
            profile[k + 1].1 - profile[k].1,
        );
        let (nr, nh) = if flip { (dh, -dr) } else { (-dh, dr) };
        for j in 0..n {
            let jn = (j + 1) % n;
            let mid = angle(j) + 0.5 * std::f64::consts::TAU / n as f64;
            let radial = mid.cos() * frame.e1 + mid.sin() * frame.e2;
            let towards = nr * radial + nh * frame.axis;
            b.quad(
                [rings[k][j], rings[k + 1][j], rings[k + 1][jn], rings[k][jn]],
                towards,
            );
        }
    }
    weld(&b.finish(), 0.0)
}

/// A closed solid swept through `sections` (each a convex polygon, corners in the same
/// order in every section), capped at both ends, facing outwards.
pub fn sweep(sections: &[Vec<Vec3>]) -> TriMeshData {
    let mut b = Builder::default();
    let centre = |s: &[Vec3]| s.iter().copied().sum::<Vec3>() / s.len() as f64;
    let ids: Vec<Vec<u32>> = sections
        .iter()
        .map(|s| s.iter().map(|&p| b.vertex(p)).collect())
        .collect();
    for k in 0..sections.len().saturating_sub(1) {
        let m = sections[k].len();
        let c = 0.5 * (centre(&sections[k]) + centre(&sections[k + 1]));
        for j in 0..m {
            let jn = (j + 1) % m;
            let q = [ids[k][j], ids[k + 1][j], ids[k + 1][jn], ids[k][jn]];
            let mid = q.iter().map(|&v| b.vertices[v as usize]).sum::<Vec3>() / 4.0;
            b.quad(q, mid - c);
        }
    }
    for (end, next) in [(0, 1), (sections.len() - 1, sections.len() - 2)] {
        let s = &sections[end];
        let out = centre(s) - centre(&sections[next]);
        for j in 1..s.len() - 1 {
            b.triangle([ids[end][0], ids[end][j], ids[end][j + 1]], out);
        }
    }
    b.finish()
}

/// A box centred at `c` with unit edge directions `u`, `v`, `w` and half-sizes `h`,
/// facing outwards.
pub fn oriented_box(c: Vec3, [u, v, w]: [Vec3; 3], h: [f64; 3]) -> TriMeshData {
    let rect = |s: f64| {
        vec![
            c + s * h[2] * w - h[0] * u - h[1] * v,
            c + s * h[2] * w + h[0] * u - h[1] * v,
            c + s * h[2] * w + h[0] * u + h[1] * v,
            c + s * h[2] * w - h[0] * u + h[1] * v,
        ]
    };
    sweep(&[rect(-1.0), rect(1.0)])
}

/// The part of `m` on the side n·x ≤ d, triangles cut exactly along the plane.
pub fn clip(m: &TriMeshData, n: Vec3, d: f64) -> TriMeshData {
    let mut b = Builder::default();
    for t in &m.triangles {
        let p = t.map(|k| m.vertices[k as usize]);
        let face = (p[1] - p[0]).cross(p[2] - p[0]);
        let s = p.map(|q| n.dot(q) - d);
        let mut poly = Vec::new();
        for k in 0..3 {
            let (a, bb) = (k, (k + 1) % 3);
            if s[a] <= 0.0 {
                poly.push(p[a]);
            }
            if (s[a] < 0.0 && s[bb] > 0.0) || (s[a] > 0.0 && s[bb] < 0.0) {
                let f = s[a] / (s[a] - s[bb]);
                poly.push(p[a] + f * (p[bb] - p[a]));
            }
        }
        if poly.len() >= 3 {
            let ids: Vec<u32> = poly.iter().map(|&q| b.vertex(q)).collect();
            for j in 1..ids.len() - 1 {
                b.triangle([ids[0], ids[j], ids[j + 1]], face);
            }
        }
    }
    weld(&b.finish(), 1e-9)
}

/// `m` with vertices closer than `tol` (m; 0: equal) merged, so that neighbouring
/// triangles share their edges; triangles that collapse are dropped.
pub fn weld(m: &TriMeshData, tol: f64) -> TriMeshData {
    let cell = if tol > 0.0 { tol } else { 1e-12 };
    let key = |p: Vec3| (p / cell).round().to_array().map(|c| c as i64);
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let map: Vec<u32> = m
        .vertices
        .iter()
        .map(|&p| {
            *index.entry(key(p)).or_insert_with(|| {
                vertices.push(p);
                (vertices.len() - 1) as u32
            })
        })
        .collect();
    let triangles = m
        .triangles
        .iter()
        .map(|t| t.map(|v| map[v as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    TriMeshData {
        vertices,
        triangles,
    }
}
