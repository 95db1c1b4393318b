//! DMT adhesion (Derjaguin, Muller & Toporov 1975): the Hertz force less a constant pull
//! while in contact,
//!
//! F = (4/3)E*√R* δ^{3/2} − 2π w R*  (N, > 0 repulsive; w the work of adhesion in J/m²,
//! R* in m), for δ > 0.
//!
//! The law returns the −2π w R* on top of the normal law; the pull-off force is 2π w R*,
//! reached at δ = 0 where the contact ends. Without a neck there is no hysteresis and no
//! range beyond contact. The Coulomb limit sees the net force plus the pull, the Hertz
//! force that presses the surfaces together (DMT's counterpart of Thornton & Yin's rule
//! for JKR).

use crate::contact::PairGeometry;

use super::Cohesion;

/// DMT constant of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dmt {
    /// Work of adhesion w (J/m²).
    pub w: f64,
}

impl Dmt {
    /// The adhesion of a touching contact.
    ///
    /// ```
    /// use mixdem::contact::cohesion::Dmt;
    /// use mixdem::contact::PairGeometry;
    /// let g = PairGeometry { r_eff: 1e-3, m_eff: 1.0, i_roll: 0.0, radii: (2e-3, 2e-3) };
    /// // 2π · 0.05 · 1e-3 = 3.1416e-4 N
    /// let f = Dmt { w: 0.05 }.force(&g, 1e-7).adhesive;
    /// assert!((f + 2.0 * std::f64::consts::PI * 0.05 * 1e-3).abs() < 1e-18);
    /// ```
    #[inline]
    pub fn force(&self, g: &PairGeometry, overlap: f64) -> Cohesion {
        if overlap <= 0.0 {
            return Cohesion::default();
        }
        let pull = 2.0 * std::f64::consts::PI * self.w * g.r_eff;
        Cohesion {
            adhesive: -pull,
            viscous: 0.0,
            friction_offset: pull,
        }
    }
}
