//! Generalized tangential spring-dashpot (Bertrand et al. 2005, eq. 8).
//!
//! F_t = −k |ξ|^β ξ̂ − c v_t (N; k in N/m^β, ξ in m, c in N s/m), capped by Coulomb
//! friction; at the cap ξ is set so the spring alone gives the capped force plus damping.

use crate::contact::{ContactState, Kinematics};
use crate::math::Vec3;

use super::Coulomb;

/// Generalized tangential parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneralizedTangential {
    /// k (N/m^β).
    pub k: f64,
    /// Exponent β (> 0).
    pub beta: f64,
    /// Damping c (N s/m).
    pub c: f64,
}

impl GeneralizedTangential {
    /// Tangential force on i with ξ already updated; caps and updates the state.
    #[inline]
    pub fn force(
        &self,
        k: &Kinematics,
        fn_n: f64,
        friction: &Coulomb,
        s: &mut ContactState,
    ) -> Vec3 {
        let len = s.xi.length();
        let spring = if len > 0.0 {
            s.xi * (self.k * len.powf(self.beta - 1.0))
        } else {
            Vec3::ZERO
        };
        let trial = -spring - self.c * k.v_t;
        match friction.cap(trial, fn_n, k, s) {
            None => trial,
            Some(capped) => {
                let target = -(capped + self.c * k.v_t); // the spring force wanted
                let t = target.length();
                s.xi = if t > 0.0 && self.k > 0.0 {
                    target * ((t / self.k).powf(1.0 / self.beta) / t)
                } else {
                    Vec3::ZERO
                };
                capped
            }
        }
    }
}
