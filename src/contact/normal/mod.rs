//! Normal force laws, one per file; [`NormalLaw`] selects one statically for the hot loop.

mod generalized;
pub mod hertz;
mod hertz_mindlin;
mod linear;
mod walton_braun;

pub use generalized::Generalized;
pub use hertz::Hertz;
pub use hertz_mindlin::{HertzMindlin, TSUJI};
pub use linear::LinearSpringDashpot;
pub use walton_braun::WaltonBraun;

use super::{ContactScale, ContactState, Kinematics, PairGeometry};

/// What a normal law returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForce {
    /// Elastic part of the normal force (N), > 0 repulsive.
    pub elastic: f64,
    /// Viscous (dashpot) part (N), > 0 while approaching.
    pub viscous: f64,
    /// Current normal contact stiffness dF/dδ of the elastic part (N/m), used by the
    /// rolling spring.
    pub stiffness: f64,
}

impl NormalForce {
    /// Total normal force (N), > 0 repulsive, before any clamp.
    #[inline]
    pub fn total(&self) -> f64 {
        self.elastic + self.viscous
    }
}

/// The normal law of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalLaw {
    /// Linear spring-dashpot.
    Linear(LinearSpringDashpot),
    /// Hertz elastic.
    Hertz(Hertz),
    /// Hertz with Tsuji damping.
    HertzMindlin(HertzMindlin),
    /// Walton–Braun latched spring.
    WaltonBraun(WaltonBraun),
    /// Generalized spring-dashpot.
    Generalized(Generalized),
}

impl NormalLaw {
    /// Normal force for the contact.
    #[inline]
    pub fn force(&self, g: &PairGeometry, k: &Kinematics, s: &mut ContactState) -> NormalForce {
        self.force_scaled(g, k, &ContactScale::new(g, k.overlap), s)
    }

    /// [`Self::force`] with the contact's Hertzian scale already taken (`PairLaw` shares it
    /// with the tangential law).
    #[inline]
    pub fn force_scaled(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        c: &ContactScale,
        s: &mut ContactState,
    ) -> NormalForce {
        match self {
            NormalLaw::Linear(l) => l.force(g, k),
            NormalLaw::Hertz(l) => l.force(g, k),
            NormalLaw::HertzMindlin(l) => l.force(k, c),
            NormalLaw::WaltonBraun(l) => l.force(k, s),
            NormalLaw::Generalized(l) => l.force(k),
        }
    }

    /// Largest normal stiffness (N/m) reached in a head-on impact at `speed` (m/s), for
    /// the time-step limit.
    pub fn max_stiffness(&self, g: &PairGeometry, speed: f64) -> f64 {
        match self {
            NormalLaw::Linear(l) => l.k,
            NormalLaw::Hertz(Hertz { e_star })
            | NormalLaw::HertzMindlin(HertzMindlin { e_star, .. }) => {
                let d = hertz::max_overlap(*e_star, g, speed);
                2.0 * e_star * (g.r_eff * d).sqrt()
            }
            NormalLaw::WaltonBraun(l) => l.k_unload,
            NormalLaw::Generalized(l) => {
                // δ_max from energy: k δ^{α+1}/(α+1) = m v²/2
                let d = ((l.alpha + 1.0) * g.m_eff * speed * speed / (2.0 * l.k))
                    .powf(1.0 / (l.alpha + 1.0));
                l.alpha * l.k * d.powf(l.alpha - 1.0)
            }
        }
    }

    /// How the elastic and viscous parts grow with time at the start of a contact at
    /// constant approach speed, F ∝ (t − t₀)^p: (p_elastic, p_viscous). Used to correct
    /// the impulse of a contact that starts or ends inside a step.
    pub fn onset_exponents(&self) -> (f64, f64) {
        match self {
            NormalLaw::Linear(_) | NormalLaw::WaltonBraun(_) => (1.0, 0.0),
            NormalLaw::Hertz(_) | NormalLaw::HertzMindlin(_) => (1.5, 0.25),
            NormalLaw::Generalized(l) => (l.alpha, 0.0),
        }
    }

    /// Whether [`Self::force_scaled`] reads the contact's Hertzian scale.
    #[inline]
    pub fn uses_scale(&self) -> bool {
        matches!(self, NormalLaw::HertzMindlin(_))
    }

    /// Damping ratio of the law's dashpot, 0 if none (for the time-step limit).
    pub fn damping_ratio(&self) -> f64 {
        match self {
            NormalLaw::Linear(l) => l.zeta,
            NormalLaw::HertzMindlin(l) => l.zeta,
            _ => 0.0,
        }
    }
}
