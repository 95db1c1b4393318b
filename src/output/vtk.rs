//! ParaView files: grains as VTK PolyData points (`vtk/particles_NNNNNN.vtp`, with
//! radius, velocity, species and id arrays, and the clump of each where the scene has
//! clumps: one point, hence one glyph, per sphere of a clump; show them with the Point Gaussian
//! representation or a sphere glyph scaled by `radius_m`), the walls' triangles at their
//! pose of the same time (`vtk/walls_NNNNNN.vtp`), and `.pvd` time series that open as
//! one animation. ASCII XML (format 0.1), readable by ParaView and by VTK's
//! `vtkXMLPolyDataReader`.

use std::fmt::Write as _;

use crate::math::Vec3;

/// The grains of one frame.
pub struct Points<'a> {
    /// Centres (m).
    pub x: &'a [Vec3],
    /// Radii (m).
    pub radius: &'a [f64],
    /// Velocities (m/s).
    pub v: &'a [Vec3],
    /// Species ids.
    pub species: &'a [u16],
    /// Grain ids.
    pub id: &'a [u32],
    /// The clump of each grain (−1 for a free sphere); None: a scene without clumps, and
    /// no `clump` array.
    pub clump: Option<&'a [i64]>,
}

fn vectors(out: &mut String, name: &str, v: &[Vec3]) {
    let _ = writeln!(
        out,
        "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for p in v {
        let _ = writeln!(out, "{:e} {:e} {:e}", p.x, p.y, p.z);
    }
    out.push_str("</DataArray>\n");
}

fn scalars<T: std::fmt::Display>(out: &mut String, ty: &str, name: &str, v: &[T]) {
    let _ = writeln!(
        out,
        "<DataArray type=\"{ty}\" Name=\"{name}\" format=\"ascii\">"
    );
    for (k, s) in v.iter().enumerate() {
        let _ = write!(out, "{s}{}", if k % 8 == 7 { '\n' } else { ' ' });
    }
    out.push_str("\n</DataArray>\n");
}

/// The grains as a `.vtp` document: one vertex cell per grain.
pub fn particles_vtp(p: &Points<'_>) -> String {
    let n = p.x.len();
    let mut out = String::with_capacity(120 * n + 1024);
    out.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
    let _ = writeln!(
        out,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    out.push_str("<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_s\">\n");
    scalars(&mut out, "Float64", "radius_m", p.radius);
    vectors(&mut out, "velocity_m_s", p.v);
    scalars(&mut out, "Int32", "species", p.species);
    scalars(&mut out, "Int32", "id", p.id);
    if let Some(c) = p.clump {
        scalars(&mut out, "Int64", "clump", c);
    }
    out.push_str("</PointData>\n<Points>\n");
    vectors(&mut out, "Points", p.x);
    out.push_str("</Points>\n<Verts>\n");
    let idx: Vec<usize> = (0..n).collect();
    scalars(&mut out, "Int64", "connectivity", &idx);
    let offsets: Vec<usize> = (1..=n).collect();
    scalars(&mut out, "Int64", "offsets", &offsets);
    out.push_str("</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    out
}

/// Triangles (world coordinates) as a `.vtp` document, each with the index of its wall.
pub fn triangles_vtp(vertices: &[Vec3], triangles: &[[u32; 3]], wall: &[u32]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
    let _ = writeln!(
        out,
        "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">",
        vertices.len(),
        triangles.len()
    );
    out.push_str("<CellData Scalars=\"wall\">\n");
    scalars(&mut out, "Int32", "wall", wall);
    out.push_str("</CellData>\n<Points>\n");
    vectors(&mut out, "Points", vertices);
    out.push_str("</Points>\n<Polys>\n");
    let conn: Vec<u32> = triangles.iter().flatten().copied().collect();
    scalars(&mut out, "Int64", "connectivity", &conn);
    let offsets: Vec<usize> = (1..=triangles.len()).map(|k| 3 * k).collect();
    scalars(&mut out, "Int64", "offsets", &offsets);
    out.push_str("</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    out
}

/// A `.pvd` collection of `files` (names relative to the `.pvd`) at `times` (s).
pub fn pvd(files: &[String], times: &[f64]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (f, t) in files.iter().zip(times) {
        let _ = writeln!(
            out,
            "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>"
        );
    }
    out.push_str("</Collection>\n</VTKFile>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_lists_every_grain_once_with_its_arrays() {
        let x = [Vec3::ZERO, Vec3::X];
        let doc = particles_vtp(&Points {
            x: &x,
            radius: &[0.001, 0.002],
            v: &[Vec3::Z, Vec3::ZERO],
            species: &[0, 1],
            id: &[0, 1],
            clump: Some(&[-1, 4]),
        });
        for name in [
            "radius_m",
            "velocity_m_s",
            "species",
            "id",
            "clump",
            "connectivity",
            "offsets",
        ] {
            assert_eq!(
                doc.matches(&format!("Name=\"{name}\"")).count(),
                1,
                "{name}"
            );
        }
        assert!(doc.contains("NumberOfPoints=\"2\""));
        let p = pvd(&["a.vtp".into()], &[0.5]);
        assert!(p.contains("timestep=\"5e-1\"") && p.contains("file=\"a.vtp\""));
    }
}
