//! Walton & Braun (1986) partially latched spring (Bertrand et al. 2005, eq. 9).
//!
//! Loading: F = k₁ δ. Unloading from δ_max along F = k₂ (δ − δ₀), δ₀ = δ_max (1 − k₁/k₂),
//! F ≥ 0; reloading follows the k₂ line until it meets k₁, then k₁ with δ_max updated.
//! e = √(k₁/k₂), t_c = (π/2)(√(m*/k₁) + √(m*/k₂)) (N, N/m, m). The state is δ_max.

use crate::contact::{ContactState, Kinematics};

use super::NormalForce;

/// Walton–Braun parameters of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaltonBraun {
    /// Loading stiffness k₁ (N/m).
    pub k_load: f64,
    /// Unloading stiffness k₂ = k₁/e² (N/m).
    pub k_unload: f64,
}

impl WaltonBraun {
    /// Normal force; updates δ_max.
    ///
    /// ```
    /// use mixdem::contact::normal::WaltonBraun;
    /// use mixdem::contact::{ContactState, Kinematics};
    /// use mixdem::math::Vec3;
    /// let law = WaltonBraun { k_load: 1.0, k_unload: 4.0 };
    /// let mut s = ContactState::default();
    /// let mut k = Kinematics { overlap: 1.0, overlap_rate: 1.0, normal: Vec3::Z, v_t: Vec3::ZERO,
    ///     dxi_t: Vec3::ZERO, w_rel: Vec3::ZERO, dtheta: Vec3::ZERO, grain_speed_sq: 0.0 };
    /// assert_eq!(law.force(&k, &mut s).total(), 1.0); // loading: k1 δ
    /// k.overlap = 0.875;
    /// // unloading: δ0 = 1 · (1 − 1/4) = 0.75, F = 4 (0.875 − 0.75) = 0.5
    /// assert!((law.force(&k, &mut s).total() - 0.5).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn force(&self, k: &Kinematics, s: &mut ContactState) -> NormalForce {
        if k.overlap >= s.delta_max {
            s.delta_max = k.overlap;
            return NormalForce {
                elastic: self.k_load * k.overlap,
                viscous: 0.0,
                stiffness: self.k_load,
            };
        }
        let delta0 = s.delta_max * (1.0 - self.k_load / self.k_unload);
        let f = self.k_unload * (k.overlap - delta0);
        NormalForce {
            elastic: f.max(0.0),
            viscous: 0.0,
            stiffness: self.k_unload,
        }
    }
}
