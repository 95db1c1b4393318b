//! Meshes built in code: the shapes mixers are made of. Each comes with its triangles
//! counter-clockwise seen from the side the grains are on.

use crate::math::Vec3;

use super::mesh::TriMeshData;

/// The side of a cylinder of `radius` about the y axis from y = 0 to `length`, as
/// `segments` flat facets (vertices on the circle), facing inwards: a drum's shell. Open
/// at both ends.
pub fn cylinder_shell(radius: f64, length: f64, segments: u32) -> TriMeshData {
    let n = segments.max(3);
    let mut vertices = Vec::with_capacity(2 * n as usize);
    for k in 0..n {
        let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
        let (x, z) = (radius * a.cos(), radius * a.sin());
        vertices.push(Vec3::new(x, 0.0, z));
        vertices.push(Vec3::new(x, length, z));
    }
    let mut triangles = Vec::with_capacity(2 * n as usize);
    for k in 0..n {
        let (b0, t0) = (2 * k, 2 * k + 1);
        let (b1, t1) = (2 * ((k + 1) % n), 2 * ((k + 1) % n) + 1);
        triangles.push([b0, b1, t0]);
        triangles.push([b1, t1, t0]);
    }
    TriMeshData {
        vertices,
        triangles,
    }
}

/// The side of a cylinder wall standing on `base` along the unit `axis` (a
/// [`cylinder_shell`] turned from y onto `axis`), with its bottom disc as a fan about the
/// base where `bottom`: the wall as triangles, for pictures and the rigid solver.
pub fn cylinder_wall(
    base: Vec3,
    axis: Vec3,
    radius: f64,
    height: f64,
    segments: u32,
    bottom: bool,
) -> TriMeshData {
    let shell = cylinder_shell(radius, height, segments);
    let rot = glam::DQuat::from_rotation_arc(Vec3::Y, axis);
    let mut vertices: Vec<Vec3> = shell.vertices.iter().map(|&p| base + rot * p).collect();
    let mut triangles = shell.triangles;
    if bottom {
        // the shell's even vertices are its bottom ring, in order round the axis
        let c = vertices.len() as u32;
        vertices.push(base);
        let n = c / 2;
        triangles.extend((0..n).map(|k| [c, 2 * ((k + 1) % n), 2 * k]));
    }
    TriMeshData {
        vertices,
        triangles,
    }
}

/// A closed box from `lo` to `hi` facing outwards (grains outside): a blade or a baffle.
pub fn cuboid(lo: Vec3, hi: Vec3) -> TriMeshData {
    let corner = |k: u32| {
        Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let vertices = (0..8).map(corner).collect();
    // two triangles per face, counter-clockwise seen from outside
    let triangles = vec![
        [0, 2, 1],
        [1, 2, 3], // z = lo
        [4, 5, 6],
        [5, 7, 6], // z = hi
        [0, 1, 4],
        [1, 5, 4], // y = lo
        [2, 6, 3],
        [3, 6, 7], // y = hi
        [0, 4, 2],
        [2, 4, 6], // x = lo
        [1, 3, 5],
        [3, 7, 5], // x = hi
    ];
    TriMeshData {
        vertices,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mesh_io::check_mesh;

    /// Each triangle's normal points to the given side of `centre` (inwards: towards it).
    fn faces(m: &TriMeshData, centre: Vec3, inwards: bool) {
        for t in &m.triangles {
            let [a, b, c] = t.map(|k| m.vertices[k as usize]);
            let n = (b - a).cross(c - a);
            let mid = (a + b + c) / 3.0;
            let towards = n.dot(centre - mid) > 0.0;
            assert_eq!(towards, inwards, "triangle {t:?}");
        }
    }

    #[test]
    fn a_shell_faces_its_axis_and_a_cuboid_faces_out_and_is_closed() {
        let shell = cylinder_shell(0.1, 0.05, 64);
        for t in &shell.triangles {
            let [a, b, c] = t.map(|k| shell.vertices[k as usize]);
            let n = (b - a).cross(c - a);
            let mid = (a + b + c) / 3.0;
            // towards the axis (y): the radial part of the facet's centre
            assert!(n.dot(Vec3::new(-mid.x, 0.0, -mid.z)) > 0.0);
        }
        let blade = cuboid(Vec3::new(0.0, -0.0005, 0.0), Vec3::new(0.04, 0.0005, 0.02));
        faces(&blade, Vec3::new(0.02, 0.0, 0.01), false);
        let report = check_mesh(&blade);
        assert!(report.degenerate.is_empty());
        assert_eq!(report.open_edges, 0);
        assert_eq!(report.non_manifold_edges, 0);
        assert_eq!(report.inconsistent_orientation_edges, 0);
    }
}
