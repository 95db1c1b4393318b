//! Drum regimes against the Froude number Fr = ω² R / g (validation.md §8): rolling about
//! 1e-4 < Fr < 1e-2, cascading to ~0.1, cataracting to 1, centrifuging at Fr ≥ 1.
//!
//! The drum of [`drum_model`] is run at the ω of a given Fr and its bed is described, over
//! the second half of the run, by three numbers a regime is read from:
//! - the fraction of grains above the axis (rolling: none; cataracting: grains thrown over
//!   it; centrifuging: about half, a ring on the wall);
//! - the distance of the bed's centre of mass from the axis over R (a bed at the bottom:
//!   ~0.7; a ring: ~0);
//! - the grains' mean angular velocity about the axis over ω (a ring turning with the drum:
//!   1);
//! - the fraction of grains touching nothing, in flight (rolling: a few bouncing on the
//!   surface; cataracting: a curtain thrown from the bed; centrifuging: few).

use crate::math::Vec3;
use crate::run::BackendKind;

use super::build::{auto_dt, sim};
use super::cases::drum_model;

/// The drum's radius (m), as in [`drum_model`].
pub const RADIUS_M: f64 = 0.06;

/// Grains in the drum: a bed that reaches just above the axis at rest.
pub const GRAINS: usize = 600;

/// Wall friction (μ_s, μ_d): a rough wall (pair mean with the grains' 0.5/0.4: 0.9/0.8),
/// so the bed is carried rather than slipping on the wall — a smooth wall (0.5/0.4) lets a
/// low bed slip at every Fr, which is the slipping regime, not these.
pub const WALL_MU: (f64, f64) = (1.3, 1.2);

/// The bed of a drum run, averaged over the second half of the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bed {
    /// Fraction of the grains whose centre is above the axis.
    pub above_axis: f64,
    /// Distance of the centre of mass from the axis, over R.
    pub com_offset_over_r: f64,
    /// Mean angular velocity of the grains about the axis, over ω.
    pub co_rotation: f64,
    /// Fraction of the grains touching nothing (no contact force): grains in flight.
    pub airborne: f64,
}

/// The drum of [`drum_model`] at Froude number `fr` for `t_s` (dt at `safety` of the
/// limit), its bed sampled every 1% of the run over the second half.
pub fn drum_at_froude(fr: f64, t_s: f64, safety: f64, backend: BackendKind) -> Bed {
    let g = 9.81;
    let omega = (fr * g / RADIUS_M).sqrt();
    let m = drum_model(omega, GRAINS, WALL_MU);
    let mut s = sim(&m, backend, auto_dt(&m, safety), None, None);
    let (mut acc, mut n) = ([0.0; 4], 0usize);
    let mut next = 0.5 * t_s;
    while s.state.time < t_s {
        s.step();
        if s.state.time >= next {
            next += 0.01 * t_s;
            let st = &s.state;
            let k = st.len() as f64;
            // the axis is y through the origin; z is up
            let above = st.x.iter().filter(|x| x.z > 0.0).count() as f64 / k;
            let mass: f64 = st.mass.iter().sum();
            let com =
                st.x.iter()
                    .zip(&st.mass)
                    .fold(Vec3::ZERO, |c, (x, m)| c + *x * *m)
                    / mass;
            let spin =
                st.x.iter()
                    .zip(&st.v)
                    .map(|(x, v)| {
                        let r2 = x.x * x.x + x.z * x.z;
                        // ω_y of the grain's position: (r × v)_y / r²
                        if r2 > 0.0 {
                            (x.z * v.x - x.x * v.z) / r2
                        } else {
                            0.0
                        }
                    })
                    .sum::<f64>()
                    / k;
            acc[0] += above;
            acc[1] += (com.x * com.x + com.z * com.z).sqrt() / RADIUS_M;
            acc[2] += spin / omega;
            acc[3] += st.f.iter().filter(|f| **f == Vec3::ZERO).count() as f64 / k;
            n += 1;
        }
    }
    let n = n.max(1) as f64;
    Bed {
        above_axis: acc[0] / n,
        com_offset_over_r: acc[1] / n,
        co_rotation: acc[2] / n,
        airborne: acc[3] / n,
    }
}
