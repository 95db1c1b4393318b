//! Mindlin no-slip tangential stiffness (Mindlin 1949; Di Renzo & Di Maio 2004), damped in
//! the Tsuji form, as in LIGGGHTS `tangential history` with Hertz.
//!
//! k_t = 8 G* √(R* δ), F_t = −k_t ξ − 2√(5/6) ζ √(k_t m*) v_t (N; G* in Pa, R*, δ, ξ in m),
//! 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂; capped by Coulomb friction.

use crate::contact::PairGeometry;
use crate::contact::normal::TSUJI;

/// Mindlin parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mindlin {
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// Damping ratio ζ (the normal law's).
    pub zeta: f64,
}

impl Mindlin {
    /// (k_t, c_t) for the contact at overlap δ.
    #[inline]
    pub fn stiffness(&self, g: &PairGeometry, overlap: f64) -> (f64, f64) {
        let kt = 8.0 * self.g_star * (g.r_eff * overlap).sqrt();
        (kt, TSUJI * self.zeta * (kt * g.m_eff).sqrt())
    }
}
