//! Hertz normal force with viscous damping in the Tsuji et al. (1992) form, as used by
//! LIGGGHTS and EDEM for Hertz–Mindlin.
//!
//! F_n = (4/3) E* √R* δ^{3/2} + 2 √(5/6) ζ √(S_n m*) δ̇, S_n = 2 E* √(R* δ) (N; SI).
//! Tsuji's β = ln e/√(ln²e + π²) is −ζ; here ζ is solved at setup so the requested e
//! comes out exactly for the chosen clamp convention (`contact::damping`).

use crate::contact::{ContactScale, Kinematics};

use super::NormalForce;

/// Hertz–Mindlin normal parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzMindlin {
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Damping ratio ζ = −β (dimensionless).
    pub zeta: f64,
    /// 2 √(5/6) ζ √(2 E*): the damping coefficient is this times √(a m*) (√Pa).
    pub damping: f64,
}

/// 2 √(5/6), the Tsuji damping prefactor.
pub const TSUJI: f64 = 1.825_741_858_350_553_7;

impl HertzMindlin {
    /// The parameters for E* (Pa) and ζ.
    pub fn new(e_star: f64, zeta: f64) -> Self {
        HertzMindlin {
            e_star,
            zeta,
            damping: TSUJI * zeta * (2.0 * e_star).sqrt(),
        }
    }

    /// Normal force at the contact's Hertzian scale `c` (a = √(R* δ)):
    /// √(S_n m*) = √(2 E*) √(a m*).
    #[inline]
    pub fn force(&self, k: &Kinematics, c: &ContactScale) -> NormalForce {
        NormalForce {
            elastic: 4.0 / 3.0 * self.e_star * c.a * k.overlap,
            viscous: self.damping * c.q * k.overlap_rate,
            stiffness: 2.0 * self.e_star * c.a,
        }
    }
}
