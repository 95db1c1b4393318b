//! Start-up overlap checks of all grains: between grains (any sources) and against plane and
//! cylinder walls, reported with the field path of the grains' source.

use crate::geometry::mesh::TriMeshData;
use crate::geometry::triangle::closest_point;
use crate::math::Vec3;
use crate::model::{GrainSet, Wall, WallShape};

use super::ScenarioError;
use super::fill::TOUCH_TOL;
use super::grid;
use super::validate::{Ctx, num, vec};

type Result<T> = std::result::Result<T, ScenarioError>;

/// Where a grain came from, for messages.
#[derive(Clone, Copy)]
pub(crate) struct Origin {
    /// Index of the source in `grains`.
    pub source: usize,
    /// Index of the grain within its source.
    pub index: usize,
    /// Whether the source is an explicit list.
    pub explicit: bool,
}

impl Origin {
    fn field(self) -> String {
        if self.explicit {
            format!("grains[{}].explicit[{}]", self.source, self.index)
        } else {
            format!("grains[{}].fill", self.source)
        }
    }

    /// "the grain" (explicit) or "grain K" (fill), for the start of a message.
    fn who(self) -> String {
        if self.explicit {
            "the grain".to_string()
        } else {
            format!("grain {}", self.index)
        }
    }

    fn describe(self) -> String {
        if self.explicit {
            self.field()
        } else {
            format!("grain {} of {}", self.index, self.field())
        }
    }
}

/// No two grains may overlap (touching is fine); the first overlapping pair is reported.
pub(crate) fn check_grains(cx: &Ctx, set: &GrainSet, origins: &[Origin]) -> Result<()> {
    if let Some((i, j)) = grid::first_overlap_apart(&set.position, &set.radius, &set.clump) {
        let (a, b) = (origins[i], origins[j]);
        let fix = if a.source == b.source {
            "move the grains apart or make them smaller"
        } else {
            "keep the sources apart (grains may touch but not overlap)"
        };
        return Err(cx.invalid(
            b.field(),
            format!(
                "{} at {} overlaps {} at {}: their centres are {} m apart, less than the sum of \
                 their radii {} m",
                b.who(),
                vec(set.position[j].to_array()),
                a.describe(),
                vec(set.position[i].to_array()),
                num(set.position[i].distance(set.position[j])),
                num(set.radius[i] + set.radius[j]),
            ),
            fix,
        ));
    }
    Ok(())
}

/// Grains must not start overlapping (or behind) plane and cylinder walls (nor under a
/// cylinder's bottom); explicit grains must not start overlapping a mesh wall (fills keep
/// clear of meshes or are lattices through them, which the run resolves).
pub(crate) fn check_walls(
    cx: &Ctx,
    set: &GrainSet,
    origins: &[Origin],
    walls: &[Wall],
) -> Result<()> {
    for w in walls {
        for (g, (&p, &r)) in set.position.iter().zip(&set.radius).enumerate() {
            let slack = TOUCH_TOL * r;
            let bad = match &w.shape {
                WallShape::Plane { point, normal } => {
                    let gap = (p - *point).dot(*normal);
                    (gap < r - slack).then(|| {
                        format!(
                            "its centre is {} m from the plane, less than its radius {} m",
                            num(gap),
                            num(r)
                        )
                    })
                }
                WallShape::Cylinder {
                    base,
                    axis,
                    radius_m,
                    height_m,
                    bottom,
                    orifice_radius_m,
                    ..
                } => {
                    let rel = p - *base;
                    let t = rel.dot(*axis);
                    let rho = (rel - *axis * t).length();
                    if (0.0..=*height_m).contains(&t) && rho > radius_m - r + slack {
                        Some(format!(
                            "its centre is {} m from the axis: more than radius_m minus its radius",
                            num(rho)
                        ))
                    } else if *bottom
                        && t.abs() < r - slack
                        && rho < *radius_m
                        && rho >= *orifice_radius_m
                    {
                        Some(format!(
                            "its centre is {} m from the bottom, less than its radius {} m",
                            num(t),
                            num(r)
                        ))
                    } else if *bottom && t < 0.0 && rho < *radius_m {
                        // under the bottom, as a grain behind a plane: outside the vessel
                        Some(format!(
                            "its centre is {} m below the bottom (the grains belong above it)",
                            num(-t)
                        ))
                    } else {
                        None
                    }
                }
                WallShape::Mesh { mesh, .. } if origins[g].explicit => {
                    mesh_overlap(mesh, p, r - slack).map(|(t, d)| {
                        format!(
                            "its centre is {} m from triangle {t} of the mesh, less than its \
                             radius {} m",
                            num(d),
                            num(r)
                        )
                    })
                }
                WallShape::Mesh { .. } => None,
            };
            if let Some(why) = bad {
                let o = origins[g];
                return Err(cx.invalid(
                    o.field(),
                    format!(
                        "{} at {} overlaps or lies outside wall \"{}\": {why}",
                        o.who(),
                        vec(p.to_array()),
                        w.name
                    ),
                    "move the grains (or the fill region) inside the walls, at least one radius \
                     away",
                ));
            }
        }
    }
    Ok(())
}

/// The first triangle of `mesh` closer than `r` to `p`, with the distance (m).
fn mesh_overlap(mesh: &TriMeshData, p: Vec3, r: f64) -> Option<(usize, f64)> {
    mesh.triangles.iter().enumerate().find_map(|(k, t)| {
        let [a, b, c] = t.map(|i| mesh.vertices.get(i as usize).copied());
        let (a, b, c) = (a?, b?, c?);
        let (lo, hi) = (a.min(b).min(c) - r, a.max(b).max(c) + r);
        if !(p.cmpge(lo).all() && p.cmple(hi).all()) {
            return None;
        }
        let d = closest_point(p, a, b, c).0.distance(p);
        (d < r).then_some((k, d))
    })
}
