//! Elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011, model C; LIGGGHTS
//! `rolling_friction epsd2`-like).
//!
//! Spring: M_k ← M_k − k_r Δθ_r, k_r = 2.25 k_n μ_r² R*², capped at |M_k| ≤ μ_r R* |F_n|.
//! Dashpot: M_d = −η_r 2√(I_r k_r) ω_r, switched off while the spring is at its cap (full
//! mobilisation). N m, rad, rad/s; k_n the current normal stiffness (N/m).

use crate::contact::tangential::rotate_into_plane;
use crate::contact::{ContactState, Kinematics, PairGeometry};
use crate::math::Vec3;

use super::rolling_part;

/// Spring-dashpot rolling parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringDashpot {
    /// Rolling friction coefficient μ_r.
    pub mu_r: f64,
    /// Damping ratio η_r of the rolling dashpot.
    pub damping: f64,
}

impl SpringDashpot {
    /// Torque on i; updates the rolling spring in the state.
    #[inline]
    pub fn torque(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        fn_n: f64,
        kn: f64,
        s: &mut ContactState,
    ) -> Vec3 {
        let kr = 2.25 * kn * self.mu_r * self.mu_r * g.r_eff * g.r_eff;
        let cap = self.mu_r * g.r_eff * fn_n.abs();
        let mut m = rotate_into_plane(s.m_roll, k.normal) - kr * rolling_part(k.dtheta, k.normal);
        let len = m.length();
        let at_cap = len > cap;
        if at_cap {
            m *= cap / len;
        }
        s.m_roll = m;
        if at_cap {
            m
        } else {
            let cr = self.damping * 2.0 * (g.i_roll * kr).sqrt();
            m - cr * rolling_part(k.w_rel, k.normal)
        }
    }
}
