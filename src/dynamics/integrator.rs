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
use rayon::prelude::*;

use crate::math::{Quat, Vec3};

/// Fewer grains than this run their per-grain loops on one thread: waking another
/// worker costs more than it saves (settle.json, 1,500 grains: 8.3 s on two threads with
/// 1,024-grain pieces, 4.7 s on one). The same threshold decides the engine's force loop.
pub const PARALLEL_MIN_GRAINS: usize = 4096;

/// Grains per rayon piece: 1024, or all of them on a one-thread pool or a small scene (no
/// splitting, no joins: the loop runs as a plain loop on the caller's thread).
fn piece(n: usize) -> usize {
    if rayon::current_num_threads() == 1 || n < PARALLEL_MIN_GRAINS {
        usize::MAX
    } else {
        1024
    }
}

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
    /// Integrate angular velocities. Off only when no torque can arise (`run::needs`):
    /// every torque is then ±0, so ω + ½ dt τ/I = ω exactly and the rotational loops are
    /// skipped; ω and the predicted ω stay as they started (equal, as `GrainState::new`
    /// sets them). Orientations are still integrated if tracked.
    pub rotation: bool,
}

impl VelocityVerlet {
    /// Steps 1–2: half kick and drift; prepares the predicted velocities. Per grain, so it
    /// runs on the current rayon pool with the same result for any number of threads.
    pub fn kick_drift(&self, s: &mut GrainState) {
        // the forces that follow are those of the drifted positions, at the step's end
        s.time = (s.step + 1) as f64 * self.dt;
        let piece = piece(s.len());
        s.x.par_iter_mut()
            .zip(s.v.par_iter_mut())
            .zip(s.v_pred.par_iter_mut())
            .zip(s.f.par_iter().zip(s.mass.par_iter()))
            .with_min_len(piece)
            .for_each(|(((x, v), vp), (f, m))| self.drift(x, v, vp, *f, *m));
        if !self.spins() {
            self.clumps_kick_drift(s);
            return;
        }
        s.w.par_iter_mut()
            .zip(s.w_pred.par_iter_mut())
            .zip(s.q.par_iter_mut())
            .zip(
                s.t.par_iter()
                    .zip(s.inertia.par_iter())
                    .zip(s.rotation_locked.par_iter()),
            )
            .with_min_len(piece)
            .for_each(|(((w, wp), q), ((t, inertia), locked))| {
                self.drift_spin(w, wp, q, *t, *inertia, *locked)
            });
        self.clumps_kick_drift(s);
    }

    /// Whether the rotational loops run (`rotation` or `track_orientation`).
    #[inline]
    pub fn spins(&self) -> bool {
        self.rotation || self.track_orientation
    }

    /// Steps 1–2 for one grain's translation: v(n+½), the predicted v and the new x.
    #[inline(always)]
    pub fn drift(&self, x: &mut Vec3, v: &mut Vec3, vp: &mut Vec3, f: Vec3, m: f64) {
        let (h, a) = (0.5 * self.dt, f * m.recip() + self.gravity);
        let v_half = *v + h * a;
        *v = v_half;
        *vp = v_half + h * a;
        *x += self.dt * v_half;
    }

    /// Steps 1–2 for one grain's rotation: ω(n+½), the predicted ω and, if tracked, the
    /// new orientation.
    #[inline(always)]
    pub fn drift_spin(
        &self,
        w: &mut Vec3,
        wp: &mut Vec3,
        q: &mut Quat,
        t: Vec3,
        inertia: f64,
        locked: bool,
    ) {
        if locked {
            *wp = *w;
            return;
        }
        let (h, alpha) = (0.5 * self.dt, t * inertia.recip());
        let w_half = *w + h * alpha;
        *w = w_half;
        *wp = w_half + h * alpha;
        if self.track_orientation {
            self.turn(q, w_half);
        }
    }

    /// The orientation's step with ω(n+½) (out of line: most runs do not track it).
    #[inline(never)]
    fn turn(&self, q: &mut Quat, w_half: Vec3) {
        let len = w_half.length();
        if len > 0.0 {
            let dq = Quat::from_axis_angle(w_half / len, len * self.dt);
            *q = (dq * *q).normalize();
        }
    }

    /// Step 4 of one step and steps 1–2 of the next for one grain's translation: exactly
    /// [`Self::kick_one`] then [`Self::drift`] (inlined, the two share the computation of
    /// the acceleration from the same force).
    #[inline(always)]
    pub fn kick_then_drift(
        &self,
        x: &mut Vec3,
        v: &mut Vec3,
        vp: &mut Vec3,
        f: Vec3,
        impulse: Vec3,
        m: f64,
    ) {
        self.kick_one(v, f, impulse, m);
        self.drift(x, v, vp, f, m);
    }

    /// [`Self::kick_spin`] then [`Self::drift_spin`] for one grain.
    #[inline(always)]
    pub fn kick_then_drift_spin(
        &self,
        w: &mut Vec3,
        wp: &mut Vec3,
        q: &mut Quat,
        t: Vec3,
        inertia: f64,
        locked: bool,
    ) {
        self.kick_spin(w, t, inertia, locked);
        self.drift_spin(w, wp, q, t, inertia, locked);
    }

    /// Step 4 for one grain's translation.
    #[inline(always)]
    pub fn kick_one(&self, v: &mut Vec3, f: Vec3, impulse: Vec3, m: f64) {
        let inv_m = m.recip();
        *v += 0.5 * self.dt * (f * inv_m + self.gravity) + impulse * inv_m;
    }

    /// Step 4 for one grain's rotation.
    #[inline(always)]
    pub fn kick_spin(&self, w: &mut Vec3, t: Vec3, inertia: f64, locked: bool) {
        if !locked {
            *w += 0.5 * self.dt * (t * inertia.recip());
        }
    }

    /// Step 4: the second half kick with the new forces; advances the clock.
    pub fn kick(&self, s: &mut GrainState) {
        let piece = piece(s.len());
        s.v.par_iter_mut()
            .zip(
                s.f.par_iter()
                    .zip(s.impulse.par_iter())
                    .zip(s.mass.par_iter()),
            )
            .with_min_len(piece)
            .for_each(|(v, ((f, j), m))| self.kick_one(v, *f, *j, *m));
        s.step += 1;
        s.time = s.step as f64 * self.dt;
        if !self.spins() {
            self.clumps_kick(s);
            return;
        }
        s.w.par_iter_mut()
            .zip(
                s.t.par_iter()
                    .zip(s.inertia.par_iter())
                    .zip(s.rotation_locked.par_iter()),
            )
            .with_min_len(piece)
            .for_each(|(w, ((t, inertia), locked))| self.kick_spin(w, *t, *inertia, *locked));
        self.clumps_kick(s);
    }
}
