//! Linear tangential spring with dashpot (Cundall & Strack 1979).
//!
//! F_t = −k_t ξ − c_t v_t, c_t = 2 ζ √(m* k_t) (N; k_t in N/m, ξ in m, v_t in m/s),
//! with ζ the damping ratio of the normal law; capped by Coulomb friction.

use crate::contact::PairGeometry;

/// Linear tangential spring parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSpring {
    /// Stiffness k_t (N/m).
    pub k: f64,
    /// Damping ratio ζ_t.
    pub zeta: f64,
}

impl LinearSpring {
    /// (k_t, c_t) for the contact.
    #[inline]
    pub fn stiffness(&self, g: &PairGeometry) -> (f64, f64) {
        (self.k, 2.0 * self.zeta * (g.m_eff * self.k).sqrt())
    }
}
