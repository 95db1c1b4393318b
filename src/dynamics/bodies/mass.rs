//! A rigid body's mass properties from a closed triangle mesh and a density: mass, centre
//! of mass and inertia tensor about it, by parry's signed-tetrahedron integration
//! (`MassProperties::from_trimesh`: each triangle with the centre of mass spans a
//! tetrahedron; exact for the polyhedron). The mesh must be closed (every edge shared by
//! exactly two triangles): an open mesh bounds no volume.

use std::collections::HashMap;

use rapier3d_f64::parry::mass_properties::MassProperties;

use crate::geometry::mesh::TriMeshData;
use crate::model::BodyMass;

/// Why a mesh gives no body.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MassError {
    /// Some edge is not shared by exactly two triangles.
    #[error(
        "the mesh is not closed: {open} of its edges border {how} (a free body's mass needs a closed surface; give mass_kg and inertia instead, or close the mesh)"
    )]
    Open {
        /// Edges not shared by exactly two triangles.
        open: usize,
        /// "one triangle" or "more than two".
        how: &'static str,
    },
    /// The density is not a positive number.
    #[error("density {0} kg/m³ is not a positive number")]
    Density(f64),
    /// The mesh encloses no volume.
    #[error("the mesh encloses no volume")]
    Flat,
}

/// Edges (unordered) not shared by exactly two triangles, and whether some are shared by
/// more.
fn open_edges(m: &TriMeshData) -> (usize, bool) {
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &m.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let bad = count.values().filter(|&&c| c != 2).count();
    (bad, count.values().any(|&c| c > 2))
}

/// The mass properties of the solid bounded by `mesh` at `density_kg_m3` (either
/// orientation of the triangles: the volume's sign is taken off).
pub fn mesh_mass(mesh: &TriMeshData, density_kg_m3: f64) -> Result<BodyMass, MassError> {
    if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
        return Err(MassError::Density(density_kg_m3));
    }
    let (open, more) = open_edges(mesh);
    if open > 0 {
        return Err(MassError::Open {
            open,
            how: if more {
                "more than two triangles"
            } else {
                "one triangle"
            },
        });
    }
    let mp = MassProperties::from_trimesh(density_kg_m3, &mesh.vertices, &mesh.triangles);
    let mass = mp.mass();
    if !(mass.is_finite() && mass > 0.0) {
        return Err(MassError::Flat);
    }
    let i = mp.reconstruct_inertia_matrix();
    let cols = [i.x_axis, i.y_axis, i.z_axis];
    Ok(BodyMass {
        mass_kg: mass,
        com_m: mp.local_com,
        inertia_kg_m2: std::array::from_fn(|r| std::array::from_fn(|c| cols[c][r])),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::generate::cuboid;
    use crate::math::Vec3;

    /// A closed prism of `n` sides about z: radius r (to the corners), height h.
    fn prism(r: f64, h: f64, n: u32) -> TriMeshData {
        let mut vertices = Vec::new();
        for z in [0.0, h] {
            for k in 0..n {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                vertices.push(Vec3::new(r * a.cos(), r * a.sin(), z));
            }
        }
        vertices.push(Vec3::new(0.0, 0.0, 0.0));
        vertices.push(Vec3::new(0.0, 0.0, h));
        let (bot, top) = (2 * n, 2 * n + 1);
        let mut triangles = Vec::new();
        for k in 0..n {
            let j = (k + 1) % n;
            triangles.push([bot, j, k]);
            triangles.push([top, n + k, n + j]);
            triangles.push([k, j, n + j]);
            triangles.push([k, n + j, n + k]);
        }
        TriMeshData {
            vertices,
            triangles,
        }
    }

    #[test]
    fn a_cube_and_a_cylinder_have_their_closed_form_mass_and_inertia() {
        // a 0.1 × 0.2 × 0.3 m box of steel: m = ρabc, I_xx = m(b² + c²)/12
        let rho = 7800.0;
        let b = mesh_mass(
            &cuboid(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.1, 2.2, 3.3)),
            rho,
        )
        .unwrap();
        let m = rho * 0.1 * 0.2 * 0.3;
        let close = |a: f64, b: f64| ((a - b) / b).abs() < 1e-9;
        assert!(close(b.mass_kg, m), "{b:?}");
        assert!((b.com_m - Vec3::new(1.05, 2.1, 3.15)).length() < 1e-12);
        let want = [
            m * (0.04 + 0.09) / 12.0,
            m * (0.01 + 0.09) / 12.0,
            m * (0.01 + 0.04) / 12.0,
        ];
        for (k, w) in want.iter().enumerate() {
            assert!(close(b.inertia_kg_m2[k][k], *w), "{k}: {b:?}");
            assert!(b.inertia_kg_m2[k][(k + 1) % 3].abs() < 1e-12 * m);
        }
        // a cylinder of 256 sides (its area (n/2π) sin(2π/n) of the circle's: 1e-4 short):
        // m = ρπr²h, I_zz = m r²/2, I_xx = m(3r² + h²)/12 about the centre; within 0.1%
        let (r, h) = (0.05, 0.12);
        let c = mesh_mass(&prism(r, h, 256), 1000.0).unwrap();
        let m = 1000.0 * std::f64::consts::PI * r * r * h;
        let near = |a: f64, b: f64| ((a - b) / b).abs() < 1e-3;
        assert!(near(c.mass_kg, m), "{c:?}");
        assert!((c.com_m.z - h / 2.0).abs() < 1e-12);
        assert!(near(c.inertia_kg_m2[2][2], m * r * r / 2.0), "{c:?}");
        assert!(
            near(c.inertia_kg_m2[0][0], m * (3.0 * r * r + h * h) / 12.0),
            "{c:?}"
        );
        // the other orientation (a vessel's, grains inside) gives the same solid, to the
        // rounding of parry's principal-axes decomposition (a few 1e-9)
        let mut inward = prism(r, h, 256);
        inward.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        let ci = mesh_mass(&inward, 1000.0).unwrap();
        let same = |a: f64, b: f64| ((a - b) / b).abs() < 1e-7;
        assert!(
            same(ci.mass_kg, c.mass_kg) && same(ci.inertia_kg_m2[0][0], c.inertia_kg_m2[0][0]),
            "{ci:?} against {c:?}"
        );
    }

    #[test]
    fn an_open_mesh_is_refused_with_the_reason() {
        let mut open = cuboid(Vec3::ZERO, Vec3::ONE);
        open.triangles.pop();
        let e = mesh_mass(&open, 1000.0).unwrap_err();
        assert_eq!(
            e,
            MassError::Open {
                open: 3,
                how: "one triangle"
            }
        );
        assert!(e.to_string().contains("not closed"));
        assert!(matches!(
            mesh_mass(&cuboid(Vec3::ZERO, Vec3::ONE), -1.0),
            Err(MassError::Density(_))
        ));
    }
}
