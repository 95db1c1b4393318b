//! Hertz normal force with viscous damping in the Tsuji et al. (1992) form, as used by
//! LIGGGHTS and EDEM for Hertz–Mindlin.
//!
//! F_n = (4/3) E* √R* δ^{3/2} + 2 √(5/6) ζ √(S_n m*) δ̇, S_n = 2 E* √(R* δ) (N; SI).
//! Tsuji's β = ln e/√(ln²e + π²) is −ζ; here ζ is solved at setup so the requested e
//! comes out exactly for the chosen clamp convention (`contact::damping`).

use crate::contact::{Kinematics, PairGeometry};

use super::NormalForce;

/// Hertz–Mindlin normal parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzMindlin {
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Damping ratio ζ = −β (dimensionless).
    pub zeta: f64,
}

/// 2 √(5/6), the Tsuji damping prefactor.
pub const TSUJI: f64 = 1.825_741_858_350_553_7;

impl HertzMindlin {
    /// Normal force.
    #[inline]
    pub fn force(&self, g: &PairGeometry, k: &Kinematics) -> NormalForce {
        let a = (g.r_eff * k.overlap).sqrt();
        let s_n = 2.0 * self.e_star * a;
        let c = TSUJI * self.zeta * (s_n * g.m_eff).sqrt();
        NormalForce {
            elastic: 4.0 / 3.0 * self.e_star * a * k.overlap,
            viscous: c * k.overlap_rate,
            stiffness: s_n,
        }
    }
}
