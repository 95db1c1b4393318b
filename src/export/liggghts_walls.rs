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
    /// Lines to run between two `run` commands at a time (s): walls taken away, gates
    /// opened.
    pub events: Vec<(f64, Vec<String>)>,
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
    let mut gates: Vec<(f64, String)> = Vec::new();
    for (i, w) in model.walls.iter().enumerate() {
        let ty = w.material as usize + 1;
        let err = |what: String, fix: &'static str| ExportError::Wall {
            wall: w.name.clone(),
            index: i,
            what,
            fix,
        };
        if w.dynamics.is_some() {
            return Err(err(
                "is a body (dynamics), which LIGGGHTS 3.8 has no joints or motors for".into(),
                "export the scene without the body's dynamics (a fixed wall), or run it in mixdem",
            ));
        }
        if w.motion.is_some() {
            return Err(err(
                "has a prescribed motion, which the export does not translate yet".into(),
                "export the scene with the wall fixed (remove its motion), or run it in mixdem; a drum can spin with the cylinder's angular_velocity_rad_s, which the export turns into fix move/mesh",
            ));
        }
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
                if let Some(t) = w.removed_at_s {
                    out.events.push((t, vec![format!("unfix wall{i}")]));
                }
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
                orifice_opens_at_s,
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
                if orifice > 0.0 && *orifice_opens_at_s > 0.0 {
                    // LIGGGHTS takes one mesh wall/gran fix: the gate is one of its meshes,
                    // and opening it redefines that fix without it
                    let n = gates.len();
                    let gate = gate_mesh(*base, *radius_m, orifice, r_min);
                    let name = format!("{} gate", w.name);
                    let file = write_stl(&gate, &name, &format!("gate_{n}.stl"), out_dir)?;
                    out.meshes.push(out_dir.join(&file));
                    mesh_lines.push(format!(
                        "fix gate{n} all mesh/surface file {file} type {ty}"
                    ));
                    mesh_ids.push(format!("gate{n}"));
                    gates.push((*orifice_opens_at_s, format!("gate{n}")));
                    out.notes.push(format!(
                        "wall {:?}: its orifice is shut by the disc {file} until t = {orifice_opens_at_s} s; \
                         then the mesh wall fix is made again without it, which restarts the \
                         tangential history of every grain–mesh contact (mixdem keeps it)",
                        w.name
                    ));
                }
                if w.removed_at_s.is_some() && (*omega != 0.0 || orifice > 0.0) {
                    return Err(err(
                        "a cylinder written as a mesh cannot be taken away".into(),
                        "remove removed_at_s (an orifice can open with orifice_opens_at_s)",
                    ));
                }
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
                    if let Some(t) = w.removed_at_s {
                        let mut unfix = vec![format!("unfix wall{i}")];
                        if *bottom {
                            unfix.push(format!("unfix wall{i}b"));
                        }
                        out.events.push((t, unfix));
                    }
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
                if w.removed_at_s.is_some() {
                    return Err(err(
                        "a mesh wall cannot be taken away in the export".into(),
                        "remove removed_at_s from the wall",
                    ));
                }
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
    let mesh_fix = |ids: &[&String]| {
        let list: Vec<&str> = ids.iter().map(|s| s.as_str()).collect();
        format!(
            "fix meshwalls all wall/gran {gran} mesh n_meshes {} meshes {}{set}",
            ids.len(),
            list.join(" ")
        )
    };
    if !mesh_ids.is_empty() {
        out.lines.extend(mesh_lines);
        out.lines
            .push(mesh_fix(&mesh_ids.iter().collect::<Vec<_>>()));
        out.lines.extend(mesh_moves);
    }
    gates.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (k, (t, id)) in gates.iter().enumerate() {
        let open: Vec<&String> = gates[..=k].iter().map(|g| &g.1).collect();
        let rest: Vec<&String> = mesh_ids.iter().filter(|m| !open.contains(m)).collect();
        let mut lines = vec!["unfix meshwalls".to_string(), format!("unfix {id}")];
        if !rest.is_empty() {
            lines.push(mesh_fix(&rest));
        }
        out.events.push((*t, lines));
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
    write_stl(mesh, &wall.name, &format!("mesh_{n}.stl"), out_dir)
}

/// Write `mesh` as the ascii STL `file` (solid `name`) in `out_dir`; returns `file`.
fn write_stl(
    mesh: &TriMeshData,
    name: &str,
    file: &str,
    out_dir: &Path,
) -> Result<String, ExportError> {
    let path = out_dir.join(file);
    let mut text = Vec::new();
    write_ascii_stl(mesh, name, &mut text).map_err(|e| ExportError::io("write", &path, e))?;
    std::fs::write(&path, text).map_err(|e| ExportError::io("write", &path, e))?;
    Ok(file.to_string())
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

/// Polygon rings about +z through `base` and the triangle bands between them: `n` sides,
/// vertices at `scale` × the radius so the edge midpoints lie on the circle.
struct Rings {
    m: TriMeshData,
    base: Vec3,
    n: usize,
    scale: f64,
}

impl Rings {
    fn new(base: Vec3, radius: f64, r_min: f64) -> Self {
        let n = segments(radius, 0.05 * r_min.max(1e-6));
        Rings {
            m: TriMeshData::default(),
            base,
            n,
            scale: 1.0 / (PI / n as f64).cos(),
        }
    }

    fn ring(&mut self, r: f64, z: f64) -> u32 {
        let first = self.m.vertices.len() as u32;
        for k in 0..self.n {
            let a = 2.0 * PI * k as f64 / self.n as f64;
            let p = Vec3::new(r * self.scale * a.cos(), r * self.scale * a.sin(), z);
            self.m.vertices.push(self.base + p);
        }
        first
    }

    /// The band between two rings (or a fan from a centre vertex); seen from +z the rings
    /// run counter-clockwise, so with `hi` above (side) or outside (bottom) this winding
    /// faces the axis or +z.
    fn band(&mut self, lo: Result<u32, u32>, hi: u32) {
        let n = self.n as u32;
        for k in 0..n {
            let k1 = (k + 1) % n;
            match lo {
                Ok(lo) => {
                    let (a, b, c, d) = (lo + k, lo + k1, hi + k1, hi + k);
                    self.m.triangles.extend([[a, c, b], [a, d, c]]);
                }
                Err(centre) => self.m.triangles.push([centre, hi + k, hi + k1]),
            }
        }
    }

    /// A flat ring (a disc for `inner` = 0) at z = 0 from `inner` out to the ring `outer`
    /// (already made, of radius `r_out`), rings about `edge` apart.
    fn flat(&mut self, inner: f64, r_out: f64, outer: u32, edge: f64) {
        let rings = (((r_out - inner) / edge).ceil() as usize).clamp(1, 4096);
        let mut lo = if inner > 0.0 {
            Ok(self.ring(inner, 0.0))
        } else {
            self.m.vertices.push(self.base);
            Err(self.m.vertices.len() as u32 - 1)
        };
        for j in 1..=rings {
            let r = inner + (r_out - inner) * j as f64 / rings as f64;
            let hi = if j == rings { outer } else { self.ring(r, 0.0) };
            self.band(lo, hi);
            lo = Ok(hi);
        }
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
    let mut g = Rings::new(base, radius, r_min);
    let edge = 2.0 * PI * radius / g.n as f64;
    let layers = ((height / edge).ceil() as usize).clamp(1, 4096);
    // side: ring 0 at the bottom up to the top; normals point inwards
    let mut below = g.ring(radius, 0.0);
    for l in 1..=layers {
        let above = g.ring(radius, height * l as f64 / layers as f64);
        g.band(Ok(below), above);
        below = above;
    }
    // bottom from the orifice (or the centre) out to the side's bottom ring (index 0)
    if let Some(orifice) = bottom {
        g.flat(orifice, radius, 0, edge);
    }
    g.m
}

/// The gate of a [`cylinder_mesh`] with an orifice: a disc at its bottom whose rim is the
/// annulus' inner ring (the same polygon), facing +z.
pub(crate) fn gate_mesh(base: Vec3, radius: f64, orifice: f64, r_min: f64) -> TriMeshData {
    let mut g = Rings::new(base, radius, r_min);
    let edge = 2.0 * PI * radius / g.n as f64;
    let rim = g.ring(orifice, 0.0);
    g.flat(0.0, orifice, rim, edge);
    g.m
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
