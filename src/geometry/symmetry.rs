//! Whether a mesh turns into itself about an axis: the test that decides the default
//! frame of the Markov mixing model (a drum's cells can stay in the lab; a V-blender's
//! must turn with it).

use super::mesh::TriMeshData;
use super::triangle::closest_point;
use crate::math::{Quat, Vec3};

/// Vertices tested (evenly picked from the mesh's): enough to catch a blender's arms,
/// few enough that the test costs milliseconds on a mesh of thousands of triangles.
const SAMPLES: usize = 400;

/// A turn that is no symmetry of a regular polygon of fewer than some hundred sides
/// (0.137 of a full turn; 2π · 0.137 is not a multiple of 2π/N for small N).
const TURN: f64 = 2.0 * std::f64::consts::PI * 0.137;

/// The folds tested by [`looks_the_same_in_turn`]: a mill with 4 to 16 lifters, a
/// four-bladed impeller.
const FOLDS: [u32; 7] = [4, 5, 6, 8, 10, 12, 16];

/// Whether every tested vertex of `mesh`, turned about the axis through `point` along
/// unit `axis` by a generic angle, lies within `tol` (m) of the mesh: a body of
/// revolution. A polygonal drum of N sides passes for `tol` ≥ r (1 − cos(π/N)) (0.5% of
/// the radius at N = 32).
pub fn turns_into_itself(mesh: &TriMeshData, point: Vec3, axis: Vec3, tol: f64) -> bool {
    same_after(mesh, point, axis, TURN, tol)
}

/// Whether the mesh is a body of revolution or has an N-fold symmetry about the axis,
/// N ≥ 4 (see [`FOLDS`]): a turning vessel whose flow is steady in the lab, or periodic
/// with a short period (a mill's lifters), as opposed to a V-blender or a double cone
/// (two-fold at most), whose flow only repeats with the vessel's own turn.
pub fn looks_the_same_in_turn(mesh: &TriMeshData, point: Vec3, axis: Vec3, tol: f64) -> bool {
    turns_into_itself(mesh, point, axis, tol)
        || FOLDS.iter().any(|&n| {
            same_after(
                mesh,
                point,
                axis,
                2.0 * std::f64::consts::PI / f64::from(n),
                tol,
            )
        })
}

/// Whether the tested vertices turned by `angle` lie within `tol` of the mesh.
fn same_after(mesh: &TriMeshData, point: Vec3, axis: Vec3, angle: f64, tol: f64) -> bool {
    let rot = Quat::from_axis_angle(axis, angle);
    let stride = mesh.vertices.len().div_ceil(SAMPLES).max(1);
    mesh.vertices.iter().step_by(stride).all(|&v| {
        let p = point + rot * (v - point);
        distance(mesh, p) <= tol
    })
}

/// Distance (m) from `p` to the nearest triangle of `mesh`.
fn distance(mesh: &TriMeshData, p: Vec3) -> f64 {
    let v = &mesh.vertices;
    mesh.triangles
        .iter()
        .map(|t| {
            let (c, _) = closest_point(p, v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            (c - p).length_squared()
        })
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed polygonal tube of `sides` sides, radius 1, along y, offset along x by
    /// `bulge` on one side (a vessel not symmetric about its axis when bulge ≠ 0).
    fn tube(sides: usize, bulge: f64) -> TriMeshData {
        let mut m = TriMeshData::default();
        for k in 0..sides {
            let th = 2.0 * std::f64::consts::PI * k as f64 / sides as f64;
            let r = 1.0 + if th.cos() > 0.5 { bulge } else { 0.0 };
            for y in [0.0, 1.0] {
                m.vertices.push(Vec3::new(r * th.cos(), y, r * th.sin()));
            }
        }
        for k in 0..sides as u32 {
            let n = (k + 1) % sides as u32;
            m.triangles.push([2 * k, 2 * n, 2 * k + 1]);
            m.triangles.push([2 * n, 2 * n + 1, 2 * k + 1]);
        }
        m
    }

    #[test]
    fn a_drum_turns_into_itself_and_a_lopsided_vessel_does_not() {
        let tol = 0.02;
        assert!(turns_into_itself(&tube(64, 0.0), Vec3::ZERO, Vec3::Y, tol));
        assert!(!turns_into_itself(&tube(64, 0.3), Vec3::ZERO, Vec3::Y, tol));
        // about another axis the drum is no longer symmetric
        assert!(!turns_into_itself(
            &tube(64, 0.0),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::Y,
            tol
        ));
    }
}
