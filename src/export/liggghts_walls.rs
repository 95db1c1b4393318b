//! mixdem walls as LIGGGHTS `fix wall/gran` commands: axis-aligned planes and z-cylinders as
//! primitives, meshes (and cylinders with an orifice) as ascii STL files for `fix mesh/surface`.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use super::ExportError;
use crate::geometry::mesh::TriMeshData;
use crate::geometry::mesh_io::write_ascii_stl;
use crate::math::Vec3;
use crate::model::{Model, Wall, WallShape};

/// Tolerance on a unit vector's components when deciding it is axis-aligned.
const AXIS_TOL: f64 = 1e-9;

/// An axis-aligned bounding box being grown.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
        }
    }
}

impl Bounds {
    /// Include coordinate `v` on axis `k`.
    pub fn coord(&mut self, k: usize, v: f64) {
        self.lo[k] = self.lo[k].min(v);
        self.hi[k] = self.hi[k].max(v);
    }

    /// Include a point, grown by `r` on every side.
    pub fn point(&mut self, p: Vec3, r: f64) {
        for (k, v) in p.to_array().into_iter().enumerate() {
            self.coord(k, v - r);
            self.coord(k, v + r);
        }
    }
}

/// What the walls became: input lines, STL files and notes on approximations.
#[derive(Debug, Default)]
pub(crate) struct WallExport {
    /// `fix` lines, primitives first, then the meshes and their one wall/gran fix.
    pub lines: Vec<String>,
    /// STL files written.
    pub meshes: Vec<PathBuf>,
    /// Approximations made.
    pub notes: Vec<String>,
}

/// The axis (0, 1, 2) a unit normal is aligned with, if it is.
fn aligned_axis(n: Vec3) -> Option<usize> {
    let n = n.normalize_or_zero();
    let a = n.to_array();
    (0..3).find(|&k| {
        (a[k].abs() - 1.0).abs() < AXIS_TOL && (0..3).all(|j| j == k || a[j].abs() < AXIS_TOL)
    })
}

/// Convert every wall of `model` (grains' minimum radius `r_min`), writing STL files into
/// `out_dir`; `gran` is the `model hertz tangential history ...` part of `fix wall/gran` and
/// the settings (`limitForce on`, with a leading space) that go after the wall's geometry.
/// Walls' extents are added to `bounds`.
pub(crate) fn export_walls(
    model: &Model,
    (gran, set): (&str, &str),
    r_min: f64,
    out_dir: &Path,
    bounds: &mut Bounds,
) -> Result<WallExport, ExportError> {
    let mut out = WallExport::default();
    let mut mesh_ids = Vec::new();
    let mut mesh_lines = Vec::new();
    let mut mesh_moves = Vec::new();
    for (i, w) in model.walls.iter().enumerate() {
        let ty = w.material as usize + 1;
        let err = |what: String, fix: &'static str| ExportError::Wall {
            wall: w.name.clone(),
            index: i,
            what,
            fix,
        };
        match &w.shape {
            WallShape::Plane { point, normal } => {
                let k = aligned_axis(*normal).ok_or_else(|| {
                    err(
                        format!("plane normal ({}, {}, {}) is not along x, y or z", normal.x, normal.y, normal.z),
                        "LIGGGHTS primitive planes are xplane/yplane/zplane only; make the plane axis-aligned or give it as a mesh wall",
                    )
                })?;
                let c = point.to_array()[k];
                bounds.coord(k, c);
                let axis = ["x", "y", "z"][k];
                out.lines.push(format!(
                    "fix wall{i} all wall/gran {gran} primitive type {ty} {axis}plane {c:e}{set}"
                ));
                out.notes.push(format!(
                    "wall {:?}: {axis}plane {c:e}; a LIGGGHTS primitive plane acts on both sides (mixdem's is a half-space)",
                    w.name
                ));
            }
            WallShape::Cylinder {
                base,
                axis,
                radius_m,
                height_m,
                bottom,
                orifice_radius_m,
                angular_velocity_rad_s: omega,
            } => {
                if aligned_axis(*axis) != Some(2) || axis.z < 0.0 {
                    return Err(err(
                        format!(
                            "cylinder axis ({}, {}, {}) is not +z",
                            axis.x, axis.y, axis.z
                        ),
                        "only cylinders with axis (0, 0, 1) are exported (LIGGGHTS zcylinder); rotate the scene so the axis is +z",
                    ));
                }
                bounds.point(*base, *radius_m);
                bounds.point(*base + Vec3::Z * *height_m, *radius_m);
                let orifice = if *bottom { *orifice_radius_m } else { 0.0 };
                if *omega != 0.0 || orifice > 0.0 {
                    let n = mesh_ids.len();
                    let bottom_from = bottom.then_some(orifice);
                    let mesh = cylinder_mesh(*base, *radius_m, *height_m, bottom_from, r_min);
                    let file = write_mesh(&mesh, w, n, out_dir)?;
                    mesh_lines.push(format!(
                        "fix mesh{n} all mesh/surface file {file} type {ty}"
                    ));
                    mesh_ids.push(format!("mesh{n}"));
                    out.meshes.push(out_dir.join(&file));
                    let what = match (bottom_from, *omega != 0.0) {
                        (Some(o), _) if o > 0.0 => "side and bottom annulus",
                        (Some(_), _) => "side and bottom disc",
                        (None, _) => "side",
                    };
                    out.notes.push(format!(
                        "wall {:?}: cylinder written as the mesh {file} ({} triangles: {what}; polygons \
                         circumscribing the circles, finite height)",
                        w.name,
                        mesh.triangles.len()
                    ));
                    if *omega != 0.0 {
                        let period = 2.0 * PI / omega.abs();
                        let az = omega.signum();
                        mesh_moves.push(format!(
                            "fix move{n} all move/mesh mesh mesh{n} rotate origin {:e} {:e} {:e} axis 0 0 {az} period {period:e}",
                            base.x, base.y, base.z
                        ));
                        out.notes.push(format!(
                            "wall {:?}: rotation {omega} rad/s about +z → fix move/mesh rotate, period {period:e} s \
                             (the faceted mesh turns; mixdem's cylinder only moves its surface)",
                            w.name
                        ));
                    }
                } else {
                    out.lines.push(format!(
                        "fix wall{i} all wall/gran {gran} primitive type {ty} zcylinder {:e} {:e} {:e}{set}",
                        radius_m, base.x, base.y
                    ));
                    out.notes.push(format!(
                        "wall {:?}: zcylinder, infinite along z in LIGGGHTS (mixdem's is {height_m} m high)",
                        w.name
                    ));
                    if *bottom {
                        out.lines.push(format!("fix wall{i}b all wall/gran {gran} primitive type {ty} zplane {:e}{set}", base.z));
                        out.notes.push(format!(
                            "wall {:?}: its flat bottom is an infinite zplane {:e}",
                            w.name, base.z
                        ));
                    }
                }
            }
            WallShape::Mesh { mesh, source } => {
                let n = mesh_ids.len();
                for v in &mesh.vertices {
                    bounds.point(*v, 0.0);
                }
                let file = write_mesh(mesh, w, n, out_dir)?;
                mesh_lines.push(format!(
                    "fix mesh{n} all mesh/surface file {file} type {ty}"
                ));
                mesh_ids.push(format!("mesh{n}"));
                out.meshes.push(out_dir.join(&file));
                out.notes.push(format!(
                    "wall {:?}: mesh from {source} written as {file}",
                    w.name
                ));
            }
        }
    }
    if !mesh_ids.is_empty() {
        out.lines.extend(mesh_lines);
        out.lines.push(format!(
            "fix meshwalls all wall/gran {gran} mesh n_meshes {} meshes {}{set}",
            mesh_ids.len(),
            mesh_ids.join(" ")
        ));
        out.lines.extend(mesh_moves);
    }
    Ok(out)
}

/// Write `mesh` as `mesh_N.stl` in `out_dir`; returns the file name.
fn write_mesh(
    mesh: &TriMeshData,
    wall: &Wall,
    n: usize,
    out_dir: &Path,
) -> Result<String, ExportError> {
    let file = format!("mesh_{n}.stl");
    let path = out_dir.join(&file);
    let mut text = Vec::new();
    write_ascii_stl(mesh, &wall.name, &mut text).map_err(|e| ExportError::io("write", &path, e))?;
    std::fs::write(&path, text).map_err(|e| ExportError::io("write", &path, e))?;
    Ok(file)
}

/// Number of segments of a polygon circumscribing a circle of radius `r` that stays within
/// `tol` of it (at its vertices).
fn segments(r: f64, tol: f64) -> usize {
    let n = PI / (1.0 / (1.0 + tol / r)).acos();
    if n.is_finite() {
        (n.ceil() as usize).clamp(24, 1024)
    } else {
        1024
    }
}

/// A cylinder, axis +z from `base`, seen from inside: the side, and with
/// `bottom = Some(orifice)` a flat bottom (an annulus out from the orifice radius, or a disc
/// for 0), triangles counter-clockwise seen from the grains. The polygons circumscribe the
/// circles (edge midpoints on them), within 5% of the smallest grain radius `r_min` at the
/// vertices; rings are spaced about one edge length so triangles stay compact.
pub(crate) fn cylinder_mesh(
    base: Vec3,
    radius: f64,
    height: f64,
    bottom: Option<f64>,
    r_min: f64,
) -> TriMeshData {
    let n = segments(radius, 0.05 * r_min.max(1e-6));
    let scale = 1.0 / (PI / n as f64).cos();
    let edge = 2.0 * PI * radius / n as f64;
    let layers = ((height / edge).ceil() as usize).clamp(1, 4096);
    let mut m = TriMeshData::default();
    let ring = |m: &mut TriMeshData, r: f64, z: f64| -> u32 {
        let first = m.vertices.len() as u32;
        for k in 0..n {
            let a = 2.0 * PI * k as f64 / n as f64;
            m.vertices
                .push(base + Vec3::new(r * scale * a.cos(), r * scale * a.sin(), z));
        }
        first
    };
    // the band between two rings (or a fan from a centre vertex); seen from +z the rings
    // run counter-clockwise, so with `hi` above (side) or outside (bottom) this winding
    // faces the axis or +z
    let band = |m: &mut TriMeshData, lo: Result<u32, u32>, hi: u32| {
        for k in 0..n as u32 {
            let k1 = (k + 1) % n as u32;
            match lo {
                Ok(lo) => {
                    let (a, b, c, d) = (lo + k, lo + k1, hi + k1, hi + k);
                    m.triangles.extend([[a, c, b], [a, d, c]]);
                }
                Err(centre) => m.triangles.push([centre, hi + k, hi + k1]),
            }
        }
    };
    // side: ring 0 at the bottom up to the top; normals point inwards
    let mut below = ring(&mut m, radius, 0.0);
    for l in 1..=layers {
        let above = ring(&mut m, radius, height * l as f64 / layers as f64);
        band(&mut m, Ok(below), above);
        below = above;
    }
    // bottom from the orifice (or the centre) out to the side's bottom ring (index 0)
    if let Some(orifice) = bottom {
        let rings = (((radius - orifice) / edge).ceil() as usize).clamp(1, 4096);
        let mut inner = if orifice > 0.0 {
            Ok(ring(&mut m, orifice, 0.0))
        } else {
            m.vertices.push(base);
            Err(m.vertices.len() as u32 - 1)
        };
        for j in 1..=rings {
            let r = orifice + (radius - orifice) * j as f64 / rings as f64;
            let outer = if j == rings { 0 } else { ring(&mut m, r, 0.0) };
            band(&mut m, inner, outer);
            inner = Ok(outer);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mesh_io::check_mesh;

    #[test]
    fn axes() {
        assert_eq!(aligned_axis(Vec3::Z), Some(2));
        assert_eq!(aligned_axis(-Vec3::X), Some(0));
        assert_eq!(aligned_axis(Vec3::new(0.0, 2.0, 0.0)), Some(1));
        assert_eq!(aligned_axis(Vec3::new(0.1, 1.0, 0.0)), None);
    }

    #[test]
    fn orifice_mesh_is_a_clean_open_surface() {
        let m = cylinder_mesh(Vec3::new(0.1, 0.1, 0.0), 0.1, 0.3, Some(0.02), 0.004);
        let r = check_mesh(&m);
        assert!(r.degenerate.is_empty() && r.non_manifold_edges == 0, "{r}");
        assert_eq!(r.inconsistent_orientation_edges, 0, "{r}");
        // open only at the top rim and at the orifice
        let n = segments(0.1, 0.05 * 0.004);
        assert_eq!(r.open_edges, 2 * n, "{r}");
        for v in &m.vertices {
            let d = (v.truncate() - glam::DVec2::new(0.1, 0.1)).length();
            assert!(
                d >= 0.02 - 1e-12 && d <= 0.1 / (PI / n as f64).cos() + 1e-12,
                "{d}"
            );
            assert!((-1e-12..=0.3 + 1e-12).contains(&v.z));
        }
        // bottom triangles face +z, side triangles face the axis
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            let nrm = (b - a).cross(c - a);
            let mid = (a + b + c) / 3.0;
            if nrm.z.abs() > 1e-14 {
                assert!(nrm.z > 0.0);
            } else {
                let out = (mid - Vec3::new(0.1, 0.1, mid.z)).normalize();
                assert!(nrm.dot(out) < 0.0);
            }
        }
    }

    #[test]
    fn closed_and_open_cylinder_meshes() {
        let n = segments(0.1, 0.05 * 0.004);
        for (bottom, open) in [(Some(0.0), n), (None, 2 * n)] {
            let m = cylinder_mesh(Vec3::ZERO, 0.1, 0.05, bottom, 0.004);
            let r = check_mesh(&m);
            assert!(r.degenerate.is_empty() && r.non_manifold_edges == 0, "{r}");
            assert_eq!(
                (r.inconsistent_orientation_edges, r.open_edges),
                (0, open),
                "{r}"
            );
        }
    }
}
