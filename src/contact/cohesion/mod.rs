//! Cohesion: the attraction of touching or nearly touching grains, added to the normal law,
//! one law per file; [`CohesionLaw`] selects one statically for the hot loop.
//!
//! A cohesion law returns an adhesive force (N, in the normal force's convention: < 0
//! pulls the grains together), an optional viscous force and the offset the Coulomb limit
//! adds to the net normal force. JKR and liquid bridges act beyond contact, down to a
//! negative overlap (the neck's or the bridge's rupture), on pairs that are *bonded*: they
//! touched since the bond last broke ([`crate::contact::ContactState::bonded`]). DMT and
//! SJKR act only in contact.

mod dmt;
mod jkr;
mod liquid_bridge;
mod sjkr;

pub use dmt::Dmt;
pub use jkr::{Jkr, JkrScales, branch_root};
pub use liquid_bridge::{BRIDGE_SHARE, BridgeVolume, LiquidBridge, MIN_GAP_OVER_R};
pub use sjkr::{Sjkr, contact_area};

use super::{ContactState, PairGeometry};

/// What a cohesion law adds to a contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cohesion {
    /// Adhesive force (N), < 0 attractive, added to the normal force.
    pub adhesive: f64,
    /// Viscous force of the law (N), > 0 while the grains approach.
    pub viscous: f64,
    /// Added to the net normal force for the Coulomb limit (N): JKR's 2F_c.
    pub friction_offset: f64,
}

/// The cohesion law of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CohesionLaw {
    /// No cohesion.
    None,
    /// JKR with the hysteresis of contact.
    Jkr(Jkr),
    /// DMT.
    Dmt(Dmt),
    /// LIGGGHTS' simplified JKR.
    Sjkr(Sjkr),
    /// Liquid bridge.
    Bridge(LiquidBridge),
}

impl CohesionLaw {
    /// The law's force at overlap `overlap` (m, < 0 beyond contact) and approach rate `rate`
    /// (m/s); makes and breaks the bond in `s`.
    #[inline]
    pub fn force(
        &self,
        g: &PairGeometry,
        overlap: f64,
        rate: f64,
        s: &mut ContactState,
    ) -> Cohesion {
        match self {
            CohesionLaw::None => Cohesion::default(),
            CohesionLaw::Jkr(l) => l.force(g, overlap, s),
            CohesionLaw::Dmt(l) => l.force(g, overlap),
            CohesionLaw::Sjkr(l) => l.force(g, overlap),
            CohesionLaw::Bridge(l) => l.force(g, overlap, rate, s),
        }
    }

    /// Whether the law is absent.
    #[inline]
    pub fn is_none(&self) -> bool {
        matches!(self, CohesionLaw::None)
    }

    /// The largest gap (m, ≥ 0) at which a bond of a contact between grains of radii up to
    /// `r_max` (m) can still hold: JKR's |δ_c| at the largest R* (that of a grain on a
    /// wall), a bridge's rupture distance at its largest volume; 0 for laws that act only
    /// in contact.
    pub fn reach(&self, r_max: f64) -> f64 {
        match self {
            CohesionLaw::Jkr(l) => -l.separation(r_max),
            CohesionLaw::Bridge(l) => l.rupture(
                l.bridge_volume((r_max, r_max))
                    .max(l.bridge_volume((r_max, f64::INFINITY))),
            ),
            _ => 0.0,
        }
    }
}
