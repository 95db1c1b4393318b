//! Walls of a scenario: shape checks, box expansion into inward-facing planes, and loading and
//! placing mesh files (relative to the scenario file's folder).

use std::sync::Arc;

use crate::geometry::mesh_io::{Placement, load_mesh, place};
use crate::math::Vec3;
use crate::model::{Material, Wall, WallShape};

use super::ScenarioError;
use super::file::{BoxWallSpec, CylinderWallSpec, MeshWallSpec, WallSpec};
use super::validate::{Ctx, quoted_list, unique_names, vec};

type Result<T> = std::result::Result<T, ScenarioError>;

/// Face suffixes of a box wall, in output order, with their inward normals.
const BOX_FACES: [(&str, usize, bool); 6] = [
    ("xmin", 0, false),
    ("xmax", 0, true),
    ("ymin", 1, false),
    ("ymax", 1, true),
    ("zmin", 2, false),
    ("zmax", 2, true),
];

/// Check every wall and build the model's walls (a box becomes 5 or 6 planes).
pub(crate) fn build(cx: &Ctx, specs: &[WallSpec], materials: &[Material]) -> Result<Vec<Wall>> {
    let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    let mut out: Vec<Wall> = Vec::new();
    // For each built wall, the index of the spec it came from (for duplicate-name messages).
    let mut from: Vec<usize> = Vec::new();
    for (i, w) in specs.iter().enumerate() {
        let base = format!("walls[{i}]");
        if w.name.trim().is_empty() {
            return Err(cx.invalid(format!("{base}.name"), "is empty", "give the wall a name"));
        }
        let material = cx.lookup(&format!("{base}.material"), &w.material, &known, "material")?;
        let removed_at_s = match w.removed_at_s {
            Some(t) => Some(cx.non_negative(
                &format!("{base}.removed_at_s"),
                t,
                "the time the wall is taken away",
            )?),
            None => None,
        };
        let given: Vec<&str> = [
            ("plane", w.plane.is_some()),
            ("box", w.cuboid.is_some()),
            ("cylinder", w.cylinder.is_some()),
            ("mesh", w.mesh.is_some()),
        ]
        .iter()
        .filter(|(_, on)| *on)
        .map(|(k, _)| *k)
        .collect();
        if given.len() != 1 {
            let problem = if given.is_empty() {
                "has no shape".to_string()
            } else {
                format!("has several shapes ({})", quoted_list(&given))
            };
            return Err(cx.invalid(
                base,
                problem,
                "give exactly one of \"plane\", \"box\", \"cylinder\" or \"mesh\" (use one \
                 wall per shape)",
            ));
        }
        let mut add = |name: String, shape: WallShape| {
            out.push(Wall {
                removed_at_s,
                name,
                material,
                shape,
            });
            from.push(i);
        };
        if let Some(p) = &w.plane {
            let normal = cx.direction(&format!("{base}.plane.normal"), p.normal)?;
            add(
                w.name.clone(),
                WallShape::Plane {
                    point: Vec3::from_array(p.point_m),
                    normal,
                },
            );
        } else if let Some(b) = &w.cuboid {
            for (name, shape) in box_planes(cx, &format!("{base}.box"), b)? {
                add(format!("{}.{name}", w.name), shape);
            }
        } else if let Some(c) = &w.cylinder {
            add(
                w.name.clone(),
                cylinder(cx, &format!("{base}.cylinder"), c)?,
            );
        } else if let Some(m) = &w.mesh {
            add(w.name.clone(), mesh(cx, &format!("{base}.mesh"), m)?);
        }
    }
    let names: Vec<&str> = out.iter().map(|w| w.name.as_str()).collect();
    unique_names(cx, &names, |k| format!("walls[{}].name", from[k]), "wall")?;
    Ok(out)
}

/// The inward-facing planes of a box wall, named by their face suffix.
fn box_planes(cx: &Ctx, field: &str, b: &BoxWallSpec) -> Result<Vec<(&'static str, WallShape)>> {
    let (min, max) = (Vec3::from_array(b.min_m), Vec3::from_array(b.max_m));
    if !(max - min).cmpgt(Vec3::ZERO).all() {
        return Err(cx.invalid(
            format!("{field}.max_m"),
            format!(
                "= {} is not above min_m = {} on every axis",
                vec(b.max_m),
                vec(b.min_m)
            ),
            "make every component of max_m larger than the same component of min_m",
        ));
    }
    Ok(BOX_FACES
        .iter()
        .filter(|(name, _, _)| !(b.open_top && *name == "zmax"))
        .map(|&(name, axis, upper)| {
            let mut normal = Vec3::ZERO;
            normal[axis] = if upper { -1.0 } else { 1.0 };
            let point = if upper { max } else { min };
            (name, WallShape::Plane { point, normal })
        })
        .collect())
}

fn cylinder(cx: &Ctx, field: &str, c: &CylinderWallSpec) -> Result<WallShape> {
    let axis = cx.direction(&format!("{field}.axis"), c.axis)?;
    let radius_m = cx.positive(&format!("{field}.radius_m"), c.radius_m, "the radius")?;
    let height_m = cx.positive(&format!("{field}.height_m"), c.height_m, "the height")?;
    let orifice_field = format!("{field}.orifice_radius_m");
    let orifice_radius_m =
        cx.non_negative(&orifice_field, c.orifice_radius_m, "the orifice radius")?;
    if orifice_radius_m >= radius_m {
        return Err(cx.invalid(
            orifice_field,
            format!(
                "= {} is not smaller than the cylinder's radius_m = {}",
                super::validate::num(orifice_radius_m),
                super::validate::num(radius_m)
            ),
            "make it smaller than radius_m (or remove the bottom for an open tube)",
        ));
    }
    if orifice_radius_m > 0.0 && !c.bottom {
        return Err(cx.invalid(
            orifice_field,
            "needs a bottom to be cut into",
            "set \"bottom\": true, or remove orifice_radius_m",
        ));
    }
    let opens_field = format!("{field}.orifice_opens_at_s");
    let orifice_opens_at_s =
        cx.non_negative(&opens_field, c.orifice_opens_at_s, "the opening time")?;
    if orifice_opens_at_s > 0.0 && orifice_radius_m == 0.0 {
        return Err(cx.invalid(
            opens_field,
            "has no orifice to open",
            "give orifice_radius_m, or remove orifice_opens_at_s",
        ));
    }
    Ok(WallShape::Cylinder {
        base: Vec3::from_array(c.base_m),
        axis,
        radius_m,
        height_m,
        bottom: c.bottom,
        orifice_radius_m,
        orifice_opens_at_s,
        angular_velocity_rad_s: c.angular_velocity_rad_s,
    })
}

fn mesh(cx: &Ctx, field: &str, m: &MeshWallSpec) -> Result<WallShape> {
    let scale = cx.positive(&format!("{field}.scale"), m.scale, "the scale")?;
    let rotation_axis_angle = match &m.rotate {
        Some(r) => {
            let axis = cx.direction(&format!("{field}.rotate.axis"), r.axis)?;
            Some((axis, r.angle_deg.to_radians()))
        }
        None => None,
    };
    let file_field = format!("{field}.file");
    if m.file.trim().is_empty() {
        return Err(cx.invalid(
            file_field,
            "is empty",
            "give the path of an STL or OBJ file",
        ));
    }
    let folder = cx.path.parent().unwrap_or(std::path::Path::new(""));
    let resolved = folder.join(&m.file);
    let mut data = load_mesh(&resolved).map_err(|source| ScenarioError::Mesh {
        path: cx.path.to_path_buf(),
        field_path: file_field.clone(),
        source,
    })?;
    if data.triangles.is_empty() {
        return Err(cx.invalid(
            file_field,
            format!("= \"{}\" contains no triangles", m.file),
            "export the mesh again, or remove the wall",
        ));
    }
    let placement = Placement {
        scale,
        rotation_axis_angle,
        translation: Vec3::from_array(m.translate_m),
    };
    place(&mut data, &placement);
    Ok(WallShape::Mesh {
        mesh: Arc::new(data),
        source: resolved.display().to_string(),
    })
}
