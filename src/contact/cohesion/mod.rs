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
///
/// The tangential Coulomb limit (and the rolling one) takes μ |F_n + offset|, the total
/// normal load with the adhesion as each law's source counts it: JKR 2F_c (Thornton & Yin
/// 1991); DMT, SJKR and a bridge their pull, so that the limit sees the force pressing the
/// surfaces together (LIGGGHTS 3.8's default for its cohesion models, `tangential_reduce
/// off`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cohesion {
    /// Adhesive force (N), < 0 attractive, added to the normal force.
    pub adhesive: f64,
    /// Viscous force of the law (N), > 0 while the grains approach.
    pub viscous: f64,
    /// Added to the net normal force for the Coulomb limit (N).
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::normal::{Hertz, NormalLaw};
    use crate::contact::rolling::RollingLaw;
    use crate::contact::tangential::{Coulomb, LinearSpring, TangentialLaw};
    use crate::contact::{Kinematics, PairLaw};
    use crate::math::Vec3;
    use crate::model::FrictionMode;

    fn law(cohesion: CohesionLaw) -> PairLaw {
        PairLaw {
            normal: NormalLaw::Hertz(Hertz { e_star: 1e7 }),
            tangential: TangentialLaw::Spring(LinearSpring { k: 1e6, zeta: 0.0 }),
            rolling: RollingLaw::None,
            friction: Coulomb::new(0.5, 0.5, &FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 }),
            clamp: true,
            cohesion,
        }
    }

    fn sliding(overlap: f64) -> Kinematics {
        Kinematics {
            overlap,
            overlap_rate: 0.0,
            normal: Vec3::Z,
            v_t: Vec3::new(0.1, 0.0, 0.0),
            dxi_t: Vec3::new(1e-3, 0.0, 0.0),
            w_rel: Vec3::ZERO,
            dtheta: Vec3::ZERO,
            grain_speed_sq: 0.01,
        }
    }

    /// A sliding contact's friction is μ |F_n + offset| with each law's offset (the module
    /// doc), and the normal force is the normal law's plus the cohesion.
    #[test]
    fn the_coulomb_limit_sees_the_total_normal_load_with_the_adhesion() {
        let g = PairGeometry {
            r_eff: 1e-3,
            m_eff: 1e-5,
            i_roll: 0.0,
            radii: (2e-3, 2e-3),
        };
        let d: f64 = 1e-5;
        let hertz = 4.0 / 3.0 * 1e7 * (1e-3 * d).sqrt() * d;
        let pi = std::f64::consts::PI;
        let jkr = Jkr {
            w: 0.05,
            e_star: 1e7,
        };
        let f_c = jkr.scales(1e-3).f_c;
        let bridge = LiquidBridge::new(0.072, 0.0, BridgeVolume::Fixed(1e-11), 0.0);
        let cases = [
            (CohesionLaw::None, 0.0),
            (CohesionLaw::Dmt(Dmt { w: 0.05 }), 2.0 * pi * 0.05 * 1e-3),
            (
                CohesionLaw::Sjkr(Sjkr { k: 1e5 }),
                1e5 * contact_area((2e-3, 2e-3), 1e-5),
            ),
            (CohesionLaw::Jkr(jkr), 2.0 * f_c),
            (CohesionLaw::Bridge(bridge), 2.0 * pi * 2e-3 * 0.072),
        ];
        for (c, offset) in cases {
            let mut s = crate::contact::ContactState::default();
            let out = law(c).evaluate(&g, &sliding(d), &mut s);
            let adhesive = c.force(&g, d, 0.0, &mut Default::default()).adhesive;
            assert!(
                (out.fn_n - (hertz + adhesive)).abs() < 1e-12 * hertz,
                "{c:?}"
            );
            let load = (out.fn_n + offset).abs();
            assert!(
                (out.ft.length() - 0.5 * load).abs() < 1e-12 * load,
                "{c:?}: {} against {}",
                out.ft.length(),
                0.5 * load
            );
        }
    }
}
