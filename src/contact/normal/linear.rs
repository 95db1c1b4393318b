//! Linear spring-dashpot (Cundall & Strack 1979).
//!
//! F_n = k δ + c δ̇, c = 2ζ √(m* k) (N; δ in m, δ̇ in m/s, k in N/m, c in N s/m).
//! ζ is chosen at setup so that the requested restitution e comes out
//! (`contact::damping`): without a clamp ζ = −ln e/√(π² + ln² e); with the clamp of
//! attractive force a larger e would result, so ζ is solved for (validation.md §1).
//! Contact time π/√(k/m* − (c/2m*)²).

use crate::contact::{Kinematics, PairGeometry};

use super::NormalForce;

/// Linear spring-dashpot parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSpringDashpot {
    /// Spring stiffness k (N/m).
    pub k: f64,
    /// Damping ratio ζ (dimensionless).
    pub zeta: f64,
}

impl LinearSpringDashpot {
    /// Normal force.
    ///
    /// ```
    /// use mixdem::contact::normal::LinearSpringDashpot;
    /// use mixdem::contact::{Kinematics, PairGeometry};
    /// use mixdem::math::Vec3;
    /// let law = LinearSpringDashpot { k: 1e4, zeta: 0.0 };
    /// let g = PairGeometry { r_eff: 0.005, m_eff: 1e-3, i_roll: 0.0, radii: (0.01, 0.01) };
    /// let k = Kinematics { overlap: 1e-4, overlap_rate: 0.0, normal: Vec3::Z, v_t: Vec3::ZERO,
    ///     dxi_t: Vec3::ZERO, w_rel: Vec3::ZERO, dtheta: Vec3::ZERO, grain_speed_sq: 0.0 };
    /// assert!((law.force(&g, &k).total() - 1.0).abs() < 1e-12); // 1e4 N/m × 1e-4 m
    /// ```
    #[inline]
    pub fn force(&self, g: &PairGeometry, k: &Kinematics) -> NormalForce {
        let c = 2.0 * self.zeta * (g.m_eff * self.k).sqrt();
        NormalForce {
            elastic: self.k * k.overlap,
            viscous: c * k.overlap_rate,
            stiffness: self.k,
        }
    }
}
