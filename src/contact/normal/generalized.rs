//! Generalized spring-dashpot (Bertrand, Leclaire & Levecque 2005, eq. 8).
//!
//! F_n = k δ^α + c δ̇ (N; k in N/m^α, δ in m, c in N s/m). α = 1 is the linear
//! spring-dashpot, α = 3/2 with c = 0 is Hertz; with α = 3/2 and c > 0 it is the Zhou et
//! al. (1999) form. The user gives k, α and c directly (no mapping from e).

use crate::contact::Kinematics;

use super::NormalForce;

/// Generalized spring-dashpot parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Generalized {
    /// k (N/m^α).
    pub k: f64,
    /// Exponent α (> 0).
    pub alpha: f64,
    /// Damping c (N s/m).
    pub c: f64,
}

impl Generalized {
    /// Normal force.
    ///
    /// ```
    /// use mixdem::contact::normal::Generalized;
    /// use mixdem::contact::Kinematics;
    /// use mixdem::math::Vec3;
    /// let law = Generalized { k: 2.0, alpha: 2.0, c: 0.5 };
    /// let k = Kinematics { overlap: 3.0, overlap_rate: 2.0, normal: Vec3::Z, v_t: Vec3::ZERO,
    ///     dxi_t: Vec3::ZERO, w_rel: Vec3::ZERO, dtheta: Vec3::ZERO, grain_speed_sq: 0.0 };
    /// assert_eq!(law.force(&k).total(), 2.0 * 9.0 + 0.5 * 2.0);
    /// ```
    #[inline]
    pub fn force(&self, k: &Kinematics) -> NormalForce {
        let p = k.overlap.powf(self.alpha - 1.0);
        NormalForce {
            elastic: self.k * p * k.overlap,
            viscous: self.c * k.overlap_rate,
            stiffness: self.alpha * self.k * p,
        }
    }
}
