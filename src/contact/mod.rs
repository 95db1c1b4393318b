//! Contact laws shared by both backends.
//!
//! A contact is described by its geometry and kinematics ([`Kinematics`]) and by the pair
//! constants ([`PairLaw`], computed once per material pair at setup); the law returns the
//! forces and updates the per-contact state ([`ContactState`]). Nothing here knows about
//! Rapier, cells or meshes: the backends only differ in how they find contacts.
//!
//! Sign conventions: `normal` is the unit vector from grain *i* to grain *j* (or from grain
//! *i* towards the wall); the overlap δ > 0 in contact; δ̇ > 0 while the grains approach.
//! Every returned force and torque acts on grain *i*; grain *j* gets the opposite force.

pub mod cohesion;
pub mod damping;
pub mod history;
pub mod normal;
pub mod pair;
pub mod rolling;
pub mod tangential;

pub use history::ContactState;
pub use pair::{PairLaw, PairTable};

use crate::math::Vec3;

/// Per-contact effective quantities of the two bodies.
#[derive(Clone, Copy, Debug)]
pub struct PairGeometry {
    /// Effective radius R* = R_i R_j / (R_i + R_j) (m); R for a wall.
    pub r_eff: f64,
    /// Effective mass m* = m_i m_j / (m_i + m_j) (kg); m for a wall.
    pub m_eff: f64,
    /// Effective rolling inertia I_r = [(I_i + m_i R_i²)⁻¹ + (I_j + m_j R_j²)⁻¹]⁻¹ (kg m²)
    /// (Ai et al. 2011); I + m R² for a wall. Only a rolling law that
    /// [uses it](rolling::RollingLaw::uses_inertia) reads it; for a grain pair whose law does
    /// not, it is left at 0 (see `dynamics::evaluate_pair`).
    pub i_roll: f64,
    /// The radii of grain i and of grain j (m); the second is infinite for a wall. Read
    /// only by the cohesion laws that need them (SJKR's contact circle, a bridge's volume).
    pub radii: (f64, f64),
}

/// The Hertzian scale of a contact, taken once and shared by the laws that need it (the
/// Hertz–Mindlin normal law and the Mindlin tangential law): two square roots per contact
/// instead of four.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactScale {
    /// Contact radius a = √(R* δ) (m).
    pub a: f64,
    /// √(a m*) (√(kg m)), the velocity-independent part of √(S m*) for S ∝ a.
    pub q: f64,
}

impl ContactScale {
    /// The scale of a contact with effective quantities `g` at overlap `overlap` (m).
    #[inline]
    pub fn new(g: &PairGeometry, overlap: f64) -> Self {
        let a = (g.r_eff * overlap).sqrt();
        ContactScale {
            a,
            q: (a * g.m_eff).sqrt(),
        }
    }
}

/// Kinematics of a contact at the time the force is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// Overlap δ (m), > 0.
    pub overlap: f64,
    /// Overlap rate δ̇ (m/s), > 0 approaching (velocity at the force time).
    pub overlap_rate: f64,
    /// Unit normal from i to j.
    pub normal: Vec3,
    /// Tangential relative velocity of i with respect to j at the contact point (m/s),
    /// at the force time; drives the dashpots and the stick/slip choice.
    pub v_t: Vec3,
    /// Tangential displacement of i relative to j at the contact point during the last
    /// step (m): what the tangential spring accumulates.
    pub dxi_t: Vec3,
    /// Relative angular velocity ω_i − ω_j (rad/s) at the force time.
    pub w_rel: Vec3,
    /// Relative rotation increment during the last step (rad), for the rolling spring.
    pub dtheta: Vec3,
    /// Square of the larger speed of the two grains (m²/s²), for the grain-speed friction
    /// variant.
    pub grain_speed_sq: f64,
}

/// Forces and torques on grain i from one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOutput {
    /// Normal force magnitude (N), > 0 repulsive (may be < 0 if attraction is not clamped).
    pub fn_n: f64,
    /// Elastic part of `fn_n` (N); 0 when the force is clamped.
    pub fn_elastic: f64,
    /// Viscous part of `fn_n` (N); 0 when the force is clamped.
    pub fn_viscous: f64,
    /// Adhesive part of `fn_n` from the cohesion law (N, < 0 attractive).
    pub fn_adhesive: f64,
    /// Viscous part of `fn_n` from the cohesion law (a bridge's lubrication, N).
    pub fn_cohesive_viscous: f64,
    /// Tangential force on i (N), in the tangent plane.
    pub ft: Vec3,
    /// Rolling resistance torque on i (N m).
    pub m_roll: Vec3,
}

impl ContactOutput {
    /// Total contact force on grain i (N): −F_n n + F_t.
    #[inline]
    pub fn force_on_i(&self, normal: Vec3) -> Vec3 {
        -self.fn_n * normal + self.ft
    }
}
