//! Tangential force laws, one per file, capped by Coulomb friction (`coulomb.rs`).
//!
//! Every law keeps the tangential spring ξ in the contact state. Each step ξ is first
//! rotated into the current tangent plane (its normal component removed and its length
//! kept), then the step's tangential displacement is added; the trial force
//! F_t = −(spring) − c_t v_t is then capped by [`Coulomb`]; |F_t| ≤ μ F_n always holds. A
//! capped (sliding) contact keeps the spring at the cap, −k_t ξ = F_t, with no dashpot in
//! the history (as LIGGGHTS `tangential history`, which also leaves the dashpot out of the
//! stick/slip test: there a sticking force may exceed μ F_n by c_t |v_t|). Keeping the
//! dashpot in the history (−k_t ξ = F_t + c_t v_t, LAMMPS' granular history styles) lets a
//! decelerating slide stick early and falls short of the rigid-body sliding impulse
//! μ ∫F_n dt (Chung & Ooi tests 6–8, e = 0.5: 4–19% short).

mod coulomb;
mod generalized;
mod mindlin;
mod spring;

pub use coulomb::Coulomb;
pub use generalized::GeneralizedTangential;
pub use mindlin::Mindlin;
pub use spring::LinearSpring;

use super::{ContactScale, ContactState, Kinematics, PairGeometry};
use crate::math::Vec3;

/// The tangential law of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentialLaw {
    /// No tangential force.
    None,
    /// Linear spring with dashpot.
    Spring(LinearSpring),
    /// Mindlin no-slip stiffness with Tsuji damping.
    Mindlin(Mindlin),
    /// Generalized power-law spring with dashpot.
    Generalized(GeneralizedTangential),
}

/// Rotate ξ into the plane normal to `n`, keeping its length (LIGGGHTS convention).
#[inline]
pub fn rotate_into_plane(xi: Vec3, n: Vec3) -> Vec3 {
    let len2 = xi.length_squared();
    if len2 == 0.0 {
        return xi;
    }
    let p = xi - n * n.dot(xi);
    let plen2 = p.length_squared();
    if plen2 == 0.0 {
        Vec3::ZERO
    } else {
        p * (len2 / plen2).sqrt()
    }
}

impl TangentialLaw {
    /// Tangential force on grain i; updates ξ and the sliding flag.
    #[inline]
    pub fn force(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        fn_n: f64,
        friction: &Coulomb,
        s: &mut ContactState,
    ) -> Vec3 {
        let c = ContactScale::new(g, k.overlap);
        self.force_scaled(g, k, &c, fn_n, friction, s)
    }

    /// Whether [`Self::force_scaled`] reads the contact's Hertzian scale.
    #[inline]
    pub fn uses_scale(&self) -> bool {
        matches!(self, TangentialLaw::Mindlin(_))
    }

    /// [`Self::force`] with the contact's Hertzian scale already taken (`PairLaw` shares it
    /// with the normal law).
    #[inline]
    pub fn force_scaled(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        c: &ContactScale,
        fn_n: f64,
        friction: &Coulomb,
        s: &mut ContactState,
    ) -> Vec3 {
        let spring = match self {
            TangentialLaw::None => return Vec3::ZERO,
            TangentialLaw::Spring(l) => l.stiffness(g),
            TangentialLaw::Mindlin(l) => l.stiffness(c),
            TangentialLaw::Generalized(_) => (0.0, 0.0),
        };
        s.xi = rotate_into_plane(s.xi, k.normal) + k.dxi_t;
        match self {
            TangentialLaw::Generalized(l) => l.force(k, fn_n, friction, s),
            _ => {
                let (kt, ct) = spring;
                let trial = -kt * s.xi - ct * k.v_t;
                match friction.cap(trial, fn_n, k, s) {
                    None => trial,
                    Some(capped) => {
                        // while sliding the spring alone carries the capped force, −k ξ = F
                        // (LIGGGHTS `tangential history`): the dashpot is kept out of the
                        // history, so a decelerating slip stays at μ F_n instead of dropping
                        // below it for c |v_t| (the LAMMPS rule −k ξ = F + c v_t does)
                        s.xi = if kt > 0.0 { -capped / kt } else { Vec3::ZERO };
                        capped
                    }
                }
            }
        }
    }
}
