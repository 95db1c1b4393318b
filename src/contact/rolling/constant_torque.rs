//! Constant directional rolling torque (Zhou et al. 1999, model A of Ai et al. 2011).
//!
//! M_r = −μ_r R* |F_n| ω̂_r on grain i (N m; R* in m, F_n in N), ω̂_r the unit rolling
//! relative angular velocity. It does not vanish at rest, so a grain at rest may
//! oscillate with a small amplitude; use the spring-dashpot law for static piles.

use crate::contact::{Kinematics, PairGeometry};
use crate::math::Vec3;

use super::rolling_part;

/// Constant-torque parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantTorque {
    /// Rolling friction coefficient μ_r.
    pub mu_r: f64,
}

impl ConstantTorque {
    /// Torque on i.
    #[inline]
    pub fn torque(&self, g: &PairGeometry, k: &Kinematics, fn_n: f64) -> Vec3 {
        let wr = rolling_part(k.w_rel, k.normal);
        let len = wr.length();
        if len <= 1e-12 {
            return Vec3::ZERO;
        }
        -wr * (self.mu_r * g.r_eff * fn_n.abs() / len)
    }
}
