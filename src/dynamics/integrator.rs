//! Velocity Verlet (kick–drift–kick) for translation and rotation, without force lag.
//!
//! One step from t_n to t_{n+1} = t_n + dt, with a_n = F(x_n)/m + g already known:
//! 1. kick: v(n+½) = v_n + ½ dt a_n; ω(n+½) likewise with τ/I;
//! 2. drift: x_{n+1} = x_n + dt v(n+½); q_{n+1} = exp(½ dt ω(n+½)) q_n;
//! 3. forces at x_{n+1} (the backend), with the predicted velocity
//!    v*_{n+1} = v(n+½) + ½ dt a_n (second-order accurate) for dashpots and stick/slip,
//!    and the displacement dt v(n+½) for the tangential spring (midpoint rule);
//! 4. kick: v_{n+1} = v(n+½) + ½ dt a_{n+1} (+ the impulse correction of contacts that
//!    start or end inside the step, `Interactions::edge_impulse`).
//!
//! The forces reach the velocities in the same step they are computed (no one-step lag):
//! the scheme is second order, symplectic for conservative forces.

use super::GrainState;
use crate::math::{Quat, Vec3};

/// The velocity Verlet integrator.
#[derive(Clone, Copy, Debug)]
pub struct VelocityVerlet {
    /// Time step (s).
    pub dt: f64,
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// Integrate orientations. A sphere's orientation enters no force, so it is skipped
    /// unless something reads it (clumps, orientation outputs).
    pub track_orientation: bool,
}

impl VelocityVerlet {
    /// Steps 1–2: half kick and drift; prepares the predicted velocities.
    pub fn kick_drift(&self, s: &mut GrainState) {
        let (dt, h) = (self.dt, 0.5 * self.dt);
        for i in 0..s.len() {
            let a = s.f[i] / s.mass[i] + self.gravity;
            let v_half = s.v[i] + h * a;
            s.v[i] = v_half;
            s.v_pred[i] = v_half + h * a;
            s.x[i] += dt * v_half;
            if !s.rotation_locked[i] {
                let alpha = s.t[i] / s.inertia[i];
                let w_half = s.w[i] + h * alpha;
                s.w[i] = w_half;
                s.w_pred[i] = w_half + h * alpha;
                let angle = w_half.length() * dt;
                if self.track_orientation && angle > 0.0 {
                    let dq = Quat::from_axis_angle(w_half / w_half.length(), angle);
                    s.q[i] = (dq * s.q[i]).normalize();
                }
            } else {
                s.w_pred[i] = s.w[i];
            }
        }
    }

    /// Step 4: the second half kick with the new forces; advances the clock.
    pub fn kick(&self, s: &mut GrainState) {
        let h = 0.5 * self.dt;
        for i in 0..s.len() {
            s.v[i] += h * (s.f[i] / s.mass[i] + self.gravity) + s.impulse[i] / s.mass[i];
            if !s.rotation_locked[i] {
                s.w[i] += h * (s.t[i] / s.inertia[i]);
            }
        }
        s.step += 1;
        s.time = s.step as f64 * self.dt;
    }
}
