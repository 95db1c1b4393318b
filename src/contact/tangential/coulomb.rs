//! Coulomb friction with static and dynamic coefficients.
//!
//! |F_t| ≤ μ F_n with F_n the (compressive part of the) normal force. μ = μ_s while the
//! contact sticks and μ = μ_d once it slides:
//! - slip-speed mode (default): a sticking contact starts to slide when the trial force
//!   exceeds μ_s F_n; a sliding one sticks again once its slip speed |v_t| ≤ ε;
//! - grain-speed mode (Bertrand et al. 2005, eq. 15): μ_s when both grains move at ε or
//!   less, μ_d otherwise.
//!
//! Default ε = 1e-4 m/s (see `scenario`): far below the slip speeds of flowing grains
//! (1e-2…1 m/s), so a sliding contact is not re-stuck while it slides, and far above the
//! elastic creep speed of a sticking contact, so a stuck contact is recognised as such.

use crate::contact::{ContactState, Kinematics};
use crate::math::Vec3;
use crate::model::FrictionMode;

/// Friction coefficients and mode of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coulomb {
    /// Static coefficient μ_s.
    pub mu_static: f64,
    /// Dynamic coefficient μ_d ≤ μ_s.
    pub mu_dynamic: f64,
    /// Threshold speed ε (m/s).
    pub epsilon: f64,
    /// Select μ by grain speed (paper) instead of slip speed.
    pub by_grain_speed: bool,
}

impl Coulomb {
    /// Coefficients for a pair with the run's friction mode.
    pub fn new(mu_static: f64, mu_dynamic: f64, mode: &FrictionMode) -> Self {
        let (epsilon, by_grain_speed) = match *mode {
            FrictionMode::SlipSpeed { epsilon_m_s } => (epsilon_m_s, false),
            FrictionMode::GrainSpeed { epsilon_m_s } => (epsilon_m_s, true),
        };
        Coulomb {
            mu_static,
            mu_dynamic,
            epsilon,
            by_grain_speed,
        }
    }

    /// The capped force if `trial` exceeds the friction limit, `None` if it holds.
    /// Updates the sliding flag of the contact.
    #[inline]
    pub fn cap(
        &self,
        trial: Vec3,
        fn_n: f64,
        k: &Kinematics,
        s: &mut ContactState,
    ) -> Option<Vec3> {
        let fn_c = fn_n.max(0.0);
        let mu = if self.by_grain_speed {
            if k.grain_speed_sq <= self.epsilon * self.epsilon {
                self.mu_static
            } else {
                self.mu_dynamic
            }
        } else {
            if s.sliding && k.v_t.length() <= self.epsilon {
                s.sliding = false;
            }
            if s.sliding {
                self.mu_dynamic
            } else {
                self.mu_static
            }
        };
        let limit = mu * fn_c;
        let t2 = trial.length_squared();
        if t2 <= limit * limit {
            return None;
        }
        // the limit is exceeded: the contact slides, at the dynamic coefficient
        let mu_slide = if self.by_grain_speed {
            mu
        } else {
            self.mu_dynamic
        };
        s.sliding = true;
        let t = t2.sqrt();
        Some(trial * (mu_slide * fn_c / t))
    }
}
