//! Hertz elastic contact (Hertz 1882; Johnson, Contact Mechanics, §4.2).
//!
//! F_n = (4/3) E* √R* δ^{3/2} (N; E* in Pa, R* and δ in m), no damping, so e = 1.
//! Normal stiffness S_n = dF/dδ = 2 E* √(R* δ) (N/m).

use crate::contact::{Kinematics, PairGeometry};

use super::NormalForce;

/// Hertz parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hertz {
    /// Effective Young's modulus E* (Pa): 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂.
    pub e_star: f64,
}

impl Hertz {
    /// Normal force.
    ///
    /// ```
    /// use mixdem::contact::normal::Hertz;
    /// use mixdem::contact::{Kinematics, PairGeometry};
    /// use mixdem::math::Vec3;
    /// let g = PairGeometry { r_eff: 0.01, m_eff: 1.0, i_roll: 0.0, radii: (0.02, 0.02) };
    /// let k = Kinematics { overlap: 1e-4, overlap_rate: 0.0, normal: Vec3::Z, v_t: Vec3::ZERO,
    ///     dxi_t: Vec3::ZERO, w_rel: Vec3::ZERO, dtheta: Vec3::ZERO, grain_speed_sq: 0.0 };
    /// // 4/3 · 1e9 · 0.1 · 1e-6 = 133.33 N
    /// let f = Hertz { e_star: 1e9 }.force(&g, &k).total();
    /// assert!((f - 133.333_333_333).abs() < 1e-6);
    /// ```
    #[inline]
    pub fn force(&self, g: &PairGeometry, k: &Kinematics) -> NormalForce {
        let a = (g.r_eff * k.overlap).sqrt();
        NormalForce {
            elastic: 4.0 / 3.0 * self.e_star * a * k.overlap,
            viscous: 0.0,
            stiffness: 2.0 * self.e_star * a,
        }
    }
}

/// Largest overlap of an elastic Hertz impact at `speed` (m/s):
/// δ_max = (15 m* v² / (16 E* √R*))^{2/5} (validation.md §2).
pub fn max_overlap(e_star: f64, g: &PairGeometry, speed: f64) -> f64 {
    (15.0 * g.m_eff * speed * speed / (16.0 * e_star * g.r_eff.sqrt())).powf(0.4)
}

/// Duration of an elastic Hertz impact at `speed`: t_c = 2.8683 (m*²/(R* E*² v))^{1/5}.
pub fn contact_time(e_star: f64, g: &PairGeometry, speed: f64) -> f64 {
    2.8683 * (g.m_eff * g.m_eff / (g.r_eff * e_star * e_star * speed)).powf(0.2)
}
