//! Exact sphere contacts with analytic walls: planes and finite cylinders with a flat
//! bottom and a central orifice. Shared by both backends.

use crate::math::Vec3;

/// One sphere–wall contact found by the analytic geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalyticContact {
    /// Feature id: plane 0; cylinder side 0, bottom face 1, orifice rim 2.
    pub feature: u32,
    /// Unit vector from the sphere centre towards the wall.
    pub normal: Vec3,
    /// Overlap (m), > 0.
    pub overlap: f64,
}

/// Contact of a sphere (centre `c`, radius `r`) with the plane through `p` whose unit
/// normal `n` points to the grains' side.
#[inline]
pub fn plane_contact(c: Vec3, r: f64, p: Vec3, n: Vec3) -> Option<AnalyticContact> {
    let overlap = r - (c - p).dot(n);
    (overlap > 0.0).then_some(AnalyticContact {
        feature: 0,
        normal: -n,
        overlap,
    })
}

/// A finite cylinder seen from inside (see `model::WallShape::Cylinder`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Centre of the bottom end (m).
    pub base: Vec3,
    /// Unit axis.
    pub axis: Vec3,
    /// Inner radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
    /// Flat bottom present.
    pub bottom: bool,
    /// Orifice radius (m), 0 for closed.
    pub orifice: f64,
    /// Time the orifice opens (s); shut (a full bottom) before.
    pub opens_at: f64,
    /// Rotation about the axis (rad/s).
    pub omega: f64,
}

impl Cylinder {
    /// Velocity of the wall at point `p` (m/s): ω a × (p − base).
    #[inline]
    pub fn velocity_at(&self, p: Vec3) -> Vec3 {
        if self.omega == 0.0 {
            Vec3::ZERO
        } else {
            (self.omega * self.axis).cross(p - self.base)
        }
    }

    /// The cylinder as it is at time `t_s`: the orifice shut before it opens.
    #[inline]
    pub fn at(&self, t_s: f64) -> Cylinder {
        if t_s < self.opens_at {
            Cylinder {
                orifice: 0.0,
                ..*self
            }
        } else {
            *self
        }
    }

    /// The cylinder of a model wall shape, if it is one.
    pub fn from_shape(shape: &crate::model::WallShape) -> Option<Self> {
        match *shape {
            crate::model::WallShape::Cylinder {
                base,
                axis,
                radius_m,
                height_m,
                bottom,
                orifice_radius_m,
                orifice_opens_at_s,
                angular_velocity_rad_s,
            } => Some(Cylinder {
                base,
                axis,
                radius: radius_m,
                height: height_m,
                bottom,
                orifice: orifice_radius_m,
                opens_at: orifice_opens_at_s,
                omega: angular_velocity_rad_s,
            }),
            _ => None,
        }
    }

    /// Contacts of a sphere with the side, the bottom face and the orifice rim, at most
    /// two (side + bottom in the corner; rim alone inside the orifice).
    pub fn contacts(&self, c: Vec3, r: f64, out: &mut Vec<AnalyticContact>) {
        let rel = c - self.base;
        let h = rel.dot(self.axis);
        let radial = rel - h * self.axis;
        let rho = radial.length();
        let e_r = if rho > 0.0 {
            radial / rho
        } else {
            self.axis.any_orthonormal_vector()
        };
        // side: from the bottom plane to the rim
        if (0.0..=self.height).contains(&h) {
            let overlap = r - (self.radius - rho);
            if overlap > 0.0 {
                out.push(AnalyticContact {
                    feature: 0,
                    normal: e_r,
                    overlap,
                });
            }
        }
        if !self.bottom || h.abs() >= r || rho - r >= self.radius {
            return;
        }
        if rho >= self.orifice {
            // the flat annulus, from above (h > 0) or below
            let overlap = r - h.abs();
            let normal = if h >= 0.0 { -self.axis } else { self.axis };
            out.push(AnalyticContact {
                feature: 1,
                normal,
                overlap,
            });
        } else if self.orifice > 0.0 {
            // over the hole: the rim circle's closest point
            let p = self.orifice * e_r;
            let d = rel - p;
            let dist = d.length();
            let overlap = r - dist;
            if overlap > 0.0 && dist > 0.0 {
                out.push(AnalyticContact {
                    feature: 2,
                    normal: -d / dist,
                    overlap,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn silo() -> Cylinder {
        Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Z,
            radius: 0.15,
            height: 0.5,
            bottom: true,
            orifice: 0.05,
            opens_at: 0.0,
            omega: 0.0,
        }
    }

    #[test]
    fn plane_overlap_and_normal() {
        let c = plane_contact(Vec3::new(0.3, -2.0, 0.004), 0.005, Vec3::ZERO, Vec3::Z).unwrap();
        assert!((c.overlap - 0.001).abs() < 1e-15);
        assert_eq!(c.normal, -Vec3::Z);
        assert!(plane_contact(Vec3::new(0.0, 0.0, 0.006), 0.005, Vec3::ZERO, Vec3::Z).is_none());
    }

    #[test]
    fn cylinder_side_corner_and_rim() {
        let mut out = Vec::new();
        // against the side, mid-height
        silo().contacts(Vec3::new(0.146, 0.0, 0.2), 0.005, &mut out);
        assert_eq!(out.len(), 1);
        assert!((out[0].overlap - 0.001).abs() < 1e-12 && out[0].normal == Vec3::X);
        // in the corner: side and bottom
        out.clear();
        silo().contacts(Vec3::new(0.0, 0.146, 0.004), 0.005, &mut out);
        assert_eq!(out.len(), 2);
        // on the annulus
        out.clear();
        silo().contacts(Vec3::new(0.1, 0.0, 0.004), 0.005, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].feature, 1);
        // over the hole's centre: no contact
        out.clear();
        silo().contacts(Vec3::new(0.0, 0.0, 0.0), 0.005, &mut out);
        assert!(out.is_empty());
        // at the rim, inside the hole, in the plane: touches the rim edge
        out.clear();
        silo().contacts(Vec3::new(0.046, 0.0, 0.0), 0.005, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].feature, 2);
        assert!((out[0].overlap - 0.001).abs() < 1e-12);
        assert!((out[0].normal - Vec3::X).length() < 1e-12);
    }
}
