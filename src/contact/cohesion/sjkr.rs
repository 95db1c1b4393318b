//! Simplified JKR cohesion as LIGGGHTS 3.8 defines it (`cohesion sjkr`): a pull in
//! proportion to the contact area while in contact,
//!
//! F = −k A  (N; k the cohesion energy density in J/m³, A the contact-circle area in m²),
//!
//! where A is the area of the circle in which the two spheres' surfaces intersect, for
//! centres at distance r = R_i + R_j − δ:
//! A = (π/4)[(R_i+R_j)² − r²][r² − (R_i−R_j)²]/r², and against a wall A = π[R² − (R−δ)²].
//! LIGGGHTS multiplies a mesh wall's area by the share of the contact its triangle takes
//! (`area_ratio`); a mesh contact here is one contact, so its area is the plane's. The
//! Coulomb limit sees the normal law's force alone, the net force plus k A, as LIGGGHTS
//! 3.8 (its `tangential_reduce off` default) gives its tangential model: the tangential
//! forces of a sliding pair agree with LIGGGHTS 3.8's to 16 digits
//! (`compare/settle_sjkr/README.md`).

use crate::contact::PairGeometry;

use super::Cohesion;

/// SJKR constant of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sjkr {
    /// Cohesion energy density k (J/m³).
    pub k: f64,
}

/// Area of the contact circle (m²) of two spheres of radii `radii` (m; the second infinite
/// for a wall) at overlap `overlap` > 0 (m).
#[inline]
pub fn contact_area(radii: (f64, f64), overlap: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let (ri, rj) = radii;
    if rj.is_infinite() {
        let h = ri - overlap;
        return pi * (ri * ri - h * h);
    }
    let (s, d) = (ri + rj, ri - rj);
    let r = s - overlap;
    let r2 = r * r;
    0.25 * pi * (s * s - r2) * (r2 - d * d) / r2
}

impl Sjkr {
    /// The cohesion of a touching contact.
    #[inline]
    pub fn force(&self, g: &PairGeometry, overlap: f64) -> Cohesion {
        if overlap <= 0.0 {
            return Cohesion::default();
        }
        let pull = self.k * contact_area(g.radii, overlap);
        Cohesion {
            adhesive: -pull,
            viscous: 0.0,
            friction_offset: pull,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contact_circle_is_that_of_the_two_spheres() {
        // radius a of the intersection circle from the cap heights: for spheres of radii
        // 2 and 3 mm at centre distance r, a² = R_i² − x² with x = (r² + R_i² − R_j²)/(2r)
        let (ri, rj, overlap) = (2e-3, 3e-3, 1e-4);
        let r = ri + rj - overlap;
        let x = (r * r + ri * ri - rj * rj) / (2.0 * r);
        let a2 = ri * ri - x * x;
        let pi = std::f64::consts::PI;
        assert!((contact_area((ri, rj), overlap) / (pi * a2) - 1.0).abs() < 1e-9);
        // a sphere on a plane: a² = 2Rδ − δ²
        let wall = contact_area((ri, f64::INFINITY), overlap);
        assert!((wall / (pi * (2.0 * ri * overlap - overlap * overlap)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_pull_is_the_energy_density_times_the_area() {
        let g = PairGeometry {
            r_eff: 1e-3,
            m_eff: 1.0,
            i_roll: 0.0,
            radii: (2e-3, 2e-3),
        };
        let c = Sjkr { k: 3e5 }.force(&g, 2e-5);
        assert!((c.adhesive + 3e5 * contact_area((2e-3, 2e-3), 2e-5)).abs() < 1e-15);
        assert_eq!(Sjkr { k: 3e5 }.force(&g, -1e-9), Cohesion::default());
    }
}
