//! Measures of a rotating drum: the Froude number and the bed's dynamic angle of repose.
//!
//! Fr = ω² R / g: rolling and cascading below ~0.1, cataracting towards 1, centrifuging
//! above (Mellmann 2001). The angle is read from the bed's centre of mass in the plane
//! normal to the axis: for a bed with a flat free surface (rolling), the centroid of the
//! circular segment lies on the perpendicular from the axis to the surface, so the angle
//! between the axis-to-centroid direction and the downward vertical is the surface's
//! inclination. For an S-shaped surface (cascading, cataracting) it is the mean
//! inclination of the bed, not the slope at the middle.

use crate::math::Vec3;
use crate::model::VesselAxis;

/// Drum measures at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrumState {
    /// Froude number ω² R / g at the current ω.
    pub froude: f64,
    /// Dynamic angle of repose (degrees, ≥ 0).
    pub angle_deg: f64,
    /// Distance of the bed's centre of mass from the axis (m).
    pub com_offset_m: f64,
}

/// The drum measures of the grains `present` (masses `mass`, positions `x`) about `axis`
/// turning at `omega` (rad/s) under gravity `g`; None without grains or when the axis is
/// not horizontal.
pub fn drum_state(
    axis: &VesselAxis,
    omega: f64,
    g: Vec3,
    x: &[Vec3],
    mass: &[f64],
    present: &[bool],
) -> Option<DrumState> {
    let gl = g.length();
    if gl == 0.0 || axis.direction.dot(g).abs() > 1e-6 * gl {
        return None;
    }
    let (mut m, mut c) = (0.0, Vec3::ZERO);
    for i in 0..x.len() {
        if present[i] {
            m += mass[i];
            c += mass[i] * x[i];
        }
    }
    if m == 0.0 {
        return None;
    }
    let d = c / m - axis.point;
    let off = d - d.dot(axis.direction) * axis.direction;
    let down = g / gl;
    let angle = if off.length() > 0.0 {
        off.angle_between(down).to_degrees()
    } else {
        0.0
    };
    Some(DrumState {
        froude: omega * omega * axis.radius_m / gl,
        angle_deg: angle,
        com_offset_m: off.length(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_half_full_drum_gives_its_tilt() {
        // grains filling the half-disc below a surface tilted by 30° (a fine lattice)
        let axis = VesselAxis {
            point: Vec3::ZERO,
            direction: Vec3::Y,
            omega_rad_s: 1.0,
            radius_m: 0.1,
        };
        let tilt = 30f64.to_radians();
        let n_up = Vec3::new(-tilt.sin(), 0.0, tilt.cos());
        let mut x = Vec::new();
        for i in -100..=100 {
            for k in -100..=100 {
                let p = Vec3::new(i as f64 * 1e-3, 0.0, k as f64 * 1e-3);
                if p.length() < 0.1 && p.dot(n_up) < 0.0 {
                    x.push(p);
                }
            }
        }
        let n = x.len();
        let s = drum_state(
            &axis,
            2.0,
            Vec3::new(0.0, 0.0, -9.81),
            &x,
            &vec![1.0; n],
            &vec![true; n],
        )
        .unwrap();
        assert!((s.angle_deg - 30.0).abs() < 0.2, "{}", s.angle_deg);
        assert!((s.froude - 4.0 * 0.1 / 9.81).abs() < 1e-12);
        // the centroid of a half disc sits 4R/3π from the axis
        assert!((s.com_offset_m - 0.4 / (3.0 * std::f64::consts::PI)).abs() < 5e-4);
    }
}
