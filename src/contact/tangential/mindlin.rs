//! Mindlin no-slip tangential stiffness (Mindlin 1949; Di Renzo & Di Maio 2004), damped in
//! the Tsuji form, as in LIGGGHTS `tangential history` with Hertz.
//!
//! k_t = 8 G* √(R* δ), F_t = −k_t ξ − 2√(5/6) ζ √(k_t m*) v_t (N; G* in Pa, R*, δ, ξ in m),
//! 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂; capped by Coulomb friction.

use crate::contact::ContactScale;
use crate::contact::normal::TSUJI;

/// Mindlin parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mindlin {
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// Damping ratio ζ (the normal law's).
    pub zeta: f64,
    /// 2 √(5/6) ζ √(8 G*): c_t is this times √(a m*) (√Pa).
    pub damping: f64,
}

impl Mindlin {
    /// The parameters for G* (Pa) and ζ.
    pub fn new(g_star: f64, zeta: f64) -> Self {
        Mindlin {
            g_star,
            zeta,
            damping: TSUJI * zeta * (8.0 * g_star).sqrt(),
        }
    }

    /// (k_t, c_t) at the contact's Hertzian scale `c` (a = √(R* δ)):
    /// √(k_t m*) = √(8 G*) √(a m*).
    #[inline]
    pub fn stiffness(&self, c: &ContactScale) -> (f64, f64) {
        (8.0 * self.g_star * c.a, self.damping * c.q)
    }
}
