//! Per-contact state. It lives with the engine's contact lists (a grain pair's entry in
//! the neighbour list, a grain's wall-contact slot) as long as the contact touches, and is
//! reset when it stops touching.

use crate::math::Vec3;

/// History of one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactState {
    /// Tangential spring displacement ξ (m), kept in the current tangent plane.
    pub xi: Vec3,
    /// Rolling spring torque (N m) of the elastic-plastic rolling law.
    pub m_roll: Vec3,
    /// Largest overlap reached (m), for hysteretic normal laws.
    pub delta_max: f64,
    /// The contact slides (dynamic friction applies).
    pub sliding: bool,
    /// The pair is bonded by a cohesion law that acts beyond contact (a JKR neck, a liquid
    /// bridge): it touched since the bond last broke. Kept while the grains are apart.
    pub bonded: bool,
}

impl ContactState {
    /// The same contact's history seen from its other grain (the pair (j, i) for (i, j)):
    /// the tangential spring ξ and the rolling torque are each grain's opposite, so they
    /// change sign; the largest overlap and the sliding and bond flags are the pair's.
    pub fn swapped(self) -> ContactState {
        ContactState {
            xi: -self.xi,
            m_roll: -self.m_roll,
            ..self
        }
    }
}
