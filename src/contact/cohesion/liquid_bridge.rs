//! Capillary liquid bridges: Willett et al.'s closed form for the force (Willett, Adams,
//! Johnson & Seville 2000, Langmuir 16, 9396, eq. 16), Lian et al.'s rupture distance (Lian,
//! Thornton & Adams 1993, J. Colloid Interface Sci. 161, 138) and a lubrication force.
//!
//! With R = 2R_iR_j/(R_i + R_j) (= 2R*; 2R for a grain on a wall), γ the surface tension
//! (N/m), θ the contact angle, V the bridge volume (m³) and S ≥ 0 the gap (m):
//!
//! F_cap = −2π R γ cos θ / (1 + 2.1 S⁺ + 10 S⁺²),  S⁺ = (S/2)√(R/V)  (N, attractive),
//!
//! the bridge formed when the grains first touch and ruptured once S exceeds
//! S_c = (1 + θ/2) V^{1/3} (θ in rad); it forms again only on a new touch. In contact
//! (S = 0) the pull is 2π R γ cos θ.
//!
//! The volume is fixed per bridge, or taken from the grains' liquid content as LIGGGHTS'
//! `easo/capillary/viscous` takes it: V = 0.05 (φ_i V_i + φ_j V_j), φ the liquid volume over
//! the grain volume V_k = (4/3)π R_k³ (a wall holds none); the liquid stays with its grain
//! (no migration when a bridge breaks).
//!
//! The optional viscous force is Reynolds' lubrication between spheres,
//! F_visc = 6π η R*² δ̇ / max(S, S_min)  (N, against the relative normal motion; η the
//! viscosity in Pa s), capped at the gap S_min = 0.01 R* (surface roughness; LIGGGHTS' easo
//! model cuts at the same 1% of the radius), acting while the bridge stands. The Coulomb
//! limit sees the net force plus the capillary pull, which presses the grains together
//! (LIGGGHTS' easo model with its default `tangential_reduce off`).

use crate::contact::{ContactState, PairGeometry};

use super::Cohesion;

/// The gap below which the lubrication force stops growing, over R* (dimensionless).
pub const MIN_GAP_OVER_R: f64 = 0.01;

/// The share of the two grains' liquid a bridge holds (LIGGGHTS `easo/capillary/viscous`).
pub const BRIDGE_SHARE: f64 = 0.05;

/// How a bridge's volume is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BridgeVolume {
    /// Every bridge holds this volume (m³).
    Fixed(f64),
    /// From the liquid fractions (liquid volume over grain volume) of grain i and grain j.
    Content(f64, f64),
}

/// Liquid-bridge constants of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiquidBridge {
    /// 2π γ cos θ (N/m).
    pub tension: f64,
    /// Contact angle θ (rad).
    pub theta: f64,
    /// Bridge volume.
    pub volume: BridgeVolume,
    /// Liquid viscosity η (Pa s); 0: no lubrication force.
    pub viscosity: f64,
}

impl LiquidBridge {
    /// A bridge of liquid with surface tension γ (N/m), contact angle θ (rad), volume and
    /// viscosity η (Pa s).
    pub fn new(gamma: f64, theta: f64, volume: BridgeVolume, viscosity: f64) -> Self {
        LiquidBridge {
            tension: 2.0 * std::f64::consts::PI * gamma * theta.cos(),
            theta,
            volume,
            viscosity,
        }
    }

    /// The volume of a bridge between grains of radii `radii` (m; the second infinite for
    /// a wall), m³.
    #[inline]
    pub fn bridge_volume(&self, radii: (f64, f64)) -> f64 {
        match self.volume {
            BridgeVolume::Fixed(v) => v,
            BridgeVolume::Content(fi, fj) => {
                let ball = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
                let vj = if radii.1.is_finite() {
                    fj * ball(radii.1)
                } else {
                    0.0
                };
                BRIDGE_SHARE * (fi * ball(radii.0) + vj)
            }
        }
    }

    /// Rupture distance S_c = (1 + θ/2) V^{1/3} (m) of a bridge of volume `v` (m³).
    #[inline]
    pub fn rupture(&self, v: f64) -> f64 {
        (1.0 + 0.5 * self.theta) * v.cbrt()
    }

    /// Willett's capillary force (N, < 0 attractive) at gap `gap` ≥ 0 (m) for a bridge of
    /// volume `v` between grains of effective radius `r_eff`.
    #[inline]
    pub fn capillary(&self, r_eff: f64, v: f64, gap: f64) -> f64 {
        let r = 2.0 * r_eff;
        let s = 0.5 * gap * (r / v).sqrt();
        -self.tension * r / (1.0 + 2.1 * s + 10.0 * s * s)
    }

    /// The bridge's force at overlap `overlap` (m; −gap beyond contact) and approach rate
    /// `rate` (m/s); forms and ruptures the bridge (`s.bonded`).
    #[inline]
    pub fn force(
        &self,
        g: &PairGeometry,
        overlap: f64,
        rate: f64,
        s: &mut ContactState,
    ) -> Cohesion {
        if overlap > 0.0 {
            s.bonded = true;
        }
        if !s.bonded {
            return Cohesion::default();
        }
        let v = self.bridge_volume(g.radii);
        let gap = (-overlap).max(0.0);
        if v <= 0.0 || gap > self.rupture(v) {
            s.bonded = false;
            return Cohesion::default();
        }
        let viscous = if self.viscosity > 0.0 {
            let r = g.r_eff;
            6.0 * std::f64::consts::PI * self.viscosity * r * r * rate / gap.max(MIN_GAP_OVER_R * r)
        } else {
            0.0
        };
        let capillary = self.capillary(g.r_eff, v, gap);
        Cohesion {
            adhesive: capillary,
            viscous,
            friction_offset: -capillary,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn water(volume: BridgeVolume, viscosity: f64) -> LiquidBridge {
        LiquidBridge::new(0.072, 20f64.to_radians(), volume, viscosity)
    }

    fn geo(r: f64) -> PairGeometry {
        PairGeometry {
            r_eff: 0.5 * r,
            m_eff: 1e-5,
            i_roll: 0.0,
            radii: (r, r),
        }
    }

    #[test]
    fn the_pull_follows_willett_and_breaks_at_lians_distance() {
        let (r, v) = (1e-3, 1e-11);
        let l = water(BridgeVolume::Fixed(v), 0.0);
        let g = geo(r);
        let mut s = ContactState::default();
        // no bridge before the first touch
        assert_eq!(l.force(&g, -1e-6, 0.0, &mut s), Cohesion::default());
        let in_contact = l.force(&g, 1e-7, 0.0, &mut s).adhesive;
        let pi = std::f64::consts::PI;
        let big_r = 2.0 * r * r / (r + r);
        let f0 = 2.0 * pi * big_r * 0.072 * 20f64.to_radians().cos();
        assert!((in_contact + f0).abs() < 1e-12 * f0);
        let sc = (1.0 + 0.5 * 20f64.to_radians()) * v.powf(1.0 / 3.0);
        for k in 1..=20 {
            let gap = sc * k as f64 / 20.0 * (1.0 - 1e-12);
            let sp = gap / 2.0 * (big_r / v).sqrt();
            let expect = -f0 / (1.0 + 2.1 * sp + 10.0 * sp * sp);
            let got = l.force(&g, -gap, 0.0, &mut s).adhesive;
            assert!(
                (got / expect - 1.0).abs() < 1e-12,
                "S = {gap}: {got} against {expect}"
            );
        }
        assert_eq!(
            l.force(&g, -sc * 1.000_001, 0.0, &mut s),
            Cohesion::default()
        );
        assert!(!s.bonded);
        assert_eq!(l.force(&g, -0.5 * sc, 0.0, &mut s), Cohesion::default());
    }

    #[test]
    fn the_volume_comes_from_the_liquid_content_as_easo_takes_it() {
        let l = water(BridgeVolume::Content(0.01, 0.03), 0.0);
        let ball = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let v = l.bridge_volume((1e-3, 2e-3));
        assert!((v / (0.05 * (0.01 * ball(1e-3) + 0.03 * ball(2e-3))) - 1.0).abs() < 1e-14);
        let wall = l.bridge_volume((1e-3, f64::INFINITY));
        assert!((wall / (0.05 * 0.01 * ball(1e-3)) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn the_lubrication_force_is_reynolds_capped_at_the_minimum_gap() {
        let (r, v, eta) = (1e-3, 1e-11, 0.05);
        let l = water(BridgeVolume::Fixed(v), eta);
        let g = geo(r);
        let mut s = ContactState {
            bonded: true,
            ..Default::default()
        };
        let rs = g.r_eff;
        let pi = std::f64::consts::PI;
        let gap = 2e-5;
        let f = l.force(&g, -gap, -0.1, &mut s).viscous;
        assert!((f / (6.0 * pi * eta * rs * rs * -0.1 / gap) - 1.0).abs() < 1e-12);
        let near = l.force(&g, -1e-9, 0.1, &mut s).viscous;
        assert!((near / (6.0 * pi * eta * rs * rs * 0.1 / (0.01 * rs)) - 1.0).abs() < 1e-12);
    }
}
