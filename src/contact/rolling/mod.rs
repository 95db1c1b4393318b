//! Rolling resistance laws, one per file.
//!
//! Both act on the rolling part of the relative rotation, ω_r = (ω_i − ω_j) minus its
//! component along the normal (twisting is not resisted), and cap the torque at
//! μ_r R* |F_n|.

mod constant_torque;
mod spring_dashpot;

pub use constant_torque::ConstantTorque;
pub use spring_dashpot::SpringDashpot;

use super::{ContactState, Kinematics, PairGeometry};
use crate::math::Vec3;

/// The rolling law of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RollingLaw {
    /// No rolling resistance.
    None,
    /// Constant directional torque.
    ConstantTorque(ConstantTorque),
    /// Elastic-plastic spring-dashpot.
    SpringDashpot(SpringDashpot),
}

impl RollingLaw {
    /// Whether the law reads the rolling inertia [`PairGeometry::i_roll`] (only the
    /// dashpot of the spring-dashpot law does), so it is computed only where it is.
    #[inline]
    pub fn uses_inertia(&self) -> bool {
        matches!(self, RollingLaw::SpringDashpot(_))
    }

    /// Rolling torque on grain i (N m); `fn_n` the normal force, `kn` the normal stiffness.
    #[inline]
    pub fn torque(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        fn_n: f64,
        kn: f64,
        s: &mut ContactState,
    ) -> Vec3 {
        match self {
            RollingLaw::None => Vec3::ZERO,
            RollingLaw::ConstantTorque(l) => l.torque(g, k, fn_n),
            RollingLaw::SpringDashpot(l) => l.torque(g, k, fn_n, kn, s),
        }
    }
}

/// The rolling part of a relative rotation vector (its component along n removed).
#[inline]
pub fn rolling_part(w: Vec3, n: Vec3) -> Vec3 {
    w - n * n.dot(w)
}
