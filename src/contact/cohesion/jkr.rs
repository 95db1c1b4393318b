//! JKR adhesion (Johnson, Kendall & Roberts 1971), the full theory, with the hysteresis of
//! contact.
//!
//! Parametric in the contact radius a (m), with w the work of adhesion (J/m², w = 2γ_s for
//! two like solids of surface energy γ_s: the field is `work_of_adhesion_j_m2`, not γ),
//! E* the effective modulus (Pa) and R* the effective radius (m):
//!
//! δ(a) = a²/R* − √(2π w a / E*),  F(a) = 4E* a³/(3R*) − √(8π w E* a³)  (N, > 0 repulsive).
//!
//! With the pull-off force F_c = (3/2)π w R*, the contact radius at pull-off
//! a_c = (π w R*²/(8E*))^{1/3} and the length δ* = (π² w² R*/E*²)^{1/3}, set y = √(a/a_c):
//! δ/δ* = y⁴/4 − y and F/F_c = y⁶/9 − 2y³/3. Under displacement control the contact
//! follows the branch y ≥ 1 and separates at y = 1: δ_c = −(3/4)δ*, F = −(5/9)F_c. Two
//! grains approaching feel no attraction before they touch (δ = 0, where the neck forms at
//! once: y³ = 4, F = −(8/9)F_c), and stay bonded while δ ≥ δ_c (Thornton & Ning 1998,
//! Powder Technol. 99, 154).
//!
//! The law returns F_JKR − F_Hertz(max(δ, 0)), the adhesion on top of the Hertz force, so
//! with a Hertz normal law the total is the JKR force (the normal law adds its damping); the
//! Coulomb limit of the tangential law sees F + 2F_c, the load that presses the surfaces
//! together (Thornton & Yin 1991, Powder Technol. 65, 153).

use crate::contact::{ContactState, PairGeometry};

use super::Cohesion;

/// JKR constants of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jkr {
    /// Work of adhesion w (J/m²).
    pub w: f64,
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
}

/// The scales of a JKR contact of effective radius `r` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JkrScales {
    /// Pull-off force F_c = (3/2)π w R* (N).
    pub f_c: f64,
    /// Contact radius at pull-off a_c (m).
    pub a_c: f64,
    /// Length δ* = (π² w² R*/E*²)^{1/3} (m); the bond breaks at δ = −(3/4)δ*.
    pub delta_star: f64,
}

impl Jkr {
    /// The pull-off force, contact radius and length of a contact of effective radius `r`.
    pub fn scales(&self, r: f64) -> JkrScales {
        let pi = std::f64::consts::PI;
        JkrScales {
            f_c: 1.5 * pi * self.w * r,
            a_c: (pi * self.w * r * r / (8.0 * self.e_star)).cbrt(),
            delta_star: (pi * pi * self.w * self.w * r / (self.e_star * self.e_star)).cbrt(),
        }
    }

    /// Overlap at which a bonded contact of effective radius `r` separates (m, < 0).
    pub fn separation(&self, r: f64) -> f64 {
        -0.75 * self.scales(r).delta_star
    }

    /// The total JKR force (N, > 0 repulsive) of a bonded contact at overlap δ ≥ δ_c (m),
    /// on the stable branch, and y = √(a/a_c).
    pub fn jkr_force(&self, r: f64, overlap: f64) -> (f64, f64) {
        on_branch(&self.scales(r), overlap)
    }

    /// Adhesion on top of the Hertz force; makes and breaks the bond (`s.bonded`).
    #[inline]
    pub fn force(&self, g: &PairGeometry, overlap: f64, s: &mut ContactState) -> Cohesion {
        if overlap > 0.0 {
            s.bonded = true;
        }
        // the scales once per contact: two cube roots
        let sc = self.scales(g.r_eff);
        if !s.bonded || overlap < -0.75 * sc.delta_star {
            s.bonded = false;
            return Cohesion::default();
        }
        let (f, _) = on_branch(&sc, overlap);
        let hertz = if overlap > 0.0 {
            4.0 / 3.0 * self.e_star * (g.r_eff * overlap).sqrt() * overlap
        } else {
            0.0
        };
        Cohesion {
            adhesive: f - hertz,
            viscous: 0.0,
            friction_offset: 2.0 * sc.f_c,
        }
    }

    /// Stiffness dF/dδ (N/m) of the JKR force at overlap `overlap` > 0 (for the time step).
    pub fn stiffness(&self, r: f64, overlap: f64) -> f64 {
        let sc = self.scales(r);
        let (_, y) = self.jkr_force(r, overlap);
        let df_dy = sc.f_c * (2.0 * y.powi(5) / 3.0 - 2.0 * y * y);
        let dd_dy = sc.delta_star * (y * y * y - 1.0);
        df_dy / dd_dy
    }
}

/// The JKR force (N) at overlap `overlap` (m) of a contact with scales `sc`, and y.
#[inline]
fn on_branch(sc: &JkrScales, overlap: f64) -> (f64, f64) {
    let y = branch_root(overlap / sc.delta_star);
    let y3 = y * y * y;
    (sc.f_c * (y3 * y3 / 9.0 - 2.0 * y3 / 3.0), y)
}

/// The root y ≥ 1 of y⁴/4 − y = d (d ≥ −3/4), the stable branch of δ/δ* = d.
///
/// Newton on g(y) = y⁴ − 4y − 4d, convex and increasing for y ≥ 1, from an upper bound of
/// the root (Y = max(2, (8d)^{1/4}): g(Y) ≥ 0), so the iterates fall monotonically onto
/// it; d at or below −3/4 (the pull-off point, a double root) gives 1.
pub fn branch_root(d: f64) -> f64 {
    if d <= -0.75 {
        return 1.0;
    }
    let mut y = if d > 2.0 {
        (8.0 * d).sqrt().sqrt()
    } else {
        2.0
    };
    for _ in 0..100 {
        let g = y * y * y * y - 4.0 * y - 4.0 * d;
        let dg = 4.0 * (y * y * y - 1.0);
        if g <= 0.0 || dg <= 0.0 {
            break;
        }
        let next = (y - g / dg).max(1.0);
        if next >= y {
            break;
        }
        y = next;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass() -> (Jkr, f64) {
        // glass beads of 1 mm radius, w = 0.1 J/m² (R* = 0.5 mm for two of them)
        (
            Jkr {
                w: 0.1,
                e_star: 3.0e10,
            },
            0.5e-3,
        )
    }

    /// Two like grains of effective radius `r`.
    fn pair(r: f64) -> PairGeometry {
        PairGeometry {
            r_eff: r,
            m_eff: 1.0,
            i_roll: 0.0,
            radii: (2.0 * r, 2.0 * r),
        }
    }

    /// δ(a) and F(a) from the parametric closed form itself (not the scaled one).
    fn parametric(l: &Jkr, r: f64, a: f64) -> (f64, f64) {
        let pi = std::f64::consts::PI;
        let delta = a * a / r - (2.0 * pi * l.w * a / l.e_star).sqrt();
        let f =
            4.0 * l.e_star * a * a * a / (3.0 * r) - (8.0 * pi * l.w * l.e_star * a.powi(3)).sqrt();
        (delta, f)
    }

    #[test]
    fn the_force_follows_the_parametric_closed_form_on_loading_and_unloading() {
        // 20 contact radii from just above pull-off to ten times a_c; the force at each δ(a)
        // against F(a). Tolerance 0.5%: the bound (the root is exact to rounding,
        // except next to pull-off where δ is flat in a)
        let (l, r) = glass();
        let sc = l.scales(r);
        for k in 0..20 {
            let a = sc.a_c * (1.02 + 9.0 * k as f64 / 19.0);
            let (delta, f) = parametric(&l, r, a);
            let (got, _) = l.jkr_force(r, delta);
            let err = (got - f).abs() / sc.f_c;
            assert!(err < 5e-3, "a/a_c = {}: F = {got} against {f}", a / sc.a_c);
            // and through the law, bonded, on top of Hertz
            let g = pair(r);
            let mut s = ContactState {
                bonded: true,
                ..Default::default()
            };
            let hertz = if delta > 0.0 {
                4.0 / 3.0 * l.e_star * (r * delta).sqrt() * delta
            } else {
                0.0
            };
            let c = l.force(&g, delta, &mut s);
            assert!((c.adhesive + hertz - f).abs() / sc.f_c < 5e-3);
            assert!(s.bonded);
        }
    }

    #[test]
    fn pull_off_is_at_delta_c_with_five_ninths_of_f_c() {
        let (l, r) = glass();
        let sc = l.scales(r);
        let dc = l.separation(r);
        // δ_c = −(3/4)(π² w² R*/E*²)^{1/3}, from its own formula
        let pi = std::f64::consts::PI;
        let expect = -0.75 * (pi * pi * l.w * l.w * r / (l.e_star * l.e_star)).powf(1.0 / 3.0);
        assert!((dc - expect).abs() < 1e-12 * expect.abs());
        let (f, _) = l.jkr_force(r, dc * (1.0 - 1e-9));
        assert!(
            (f / sc.f_c + 5.0 / 9.0).abs() < 5e-3,
            "F/F_c = {}",
            f / sc.f_c
        );
        // past it the bond breaks, and stays broken until the grains touch again
        let g = pair(r);
        let mut s = ContactState {
            bonded: true,
            ..Default::default()
        };
        assert_eq!(l.force(&g, dc * 1.001, &mut s), Cohesion::default());
        assert!(!s.bonded);
        assert_eq!(l.force(&g, 0.5 * dc, &mut s), Cohesion::default());
        assert!(l.force(&g, 1e-9, &mut s).adhesive < 0.0);
        assert!(s.bonded);
    }

    #[test]
    fn at_first_touch_the_force_is_eight_ninths_of_f_c() {
        let (l, r) = glass();
        let (f, y) = l.jkr_force(r, 0.0);
        assert!((y.powi(3) - 4.0).abs() < 1e-12);
        assert!((f / l.scales(r).f_c + 8.0 / 9.0).abs() < 1e-12);
    }

    #[test]
    fn the_stiffness_is_the_slope_of_the_force() {
        let (l, r) = glass();
        let d = 5.0 * l.scales(r).delta_star;
        let h = 1e-6 * d;
        let slope = (l.jkr_force(r, d + h).0 - l.jkr_force(r, d - h).0) / (2.0 * h);
        assert!((l.stiffness(r, d) / slope - 1.0).abs() < 1e-6);
    }
}
