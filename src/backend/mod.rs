//! Backends: how contacts are found. The force loop (`engine`), the integrator and the
//! contact laws are the same code for every backend, so comparing backends isolates
//! contact detection.

pub mod engine;
pub mod kernel;
pub mod rapier;

use std::sync::Arc;

use crate::dynamics::ledger::Ledger;
use crate::dynamics::{GrainState, Interactions, VelocityVerlet};
pub use engine::{Histories, StopTest};

/// Where a body wall is for the next evaluation ([`Backend::drive_wall`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyKinematics {
    /// The frame its shape (as given at t = 0) is evaluated in.
    pub pose: crate::model::Pose,
    /// Its centre of mass (m).
    pub com: crate::math::Vec3,
    /// The centre of mass's velocity (m/s).
    pub velocity: crate::math::Vec3,
    /// Angular velocity (rad/s).
    pub spin: crate::math::Vec3,
}

/// A way of finding every contact of the current positions and evaluating it.
pub trait Backend: Send {
    /// Short name used in outputs (`rapier`, `kernel`).
    fn name(&self) -> &'static str;

    /// Evaluate all contact forces at the current positions `s.x` into `s.f` / `s.t`,
    /// through `ia` (which holds the laws).
    fn compute_forces(&mut self, s: &mut GrainState, ia: &mut Interactions);

    /// The backend's worker threads: whole steps (the integrator's per-grain loops too)
    /// and whole runs go there, so `--threads` holds for everything, and a run entered
    /// once (`Simulation::in_pool`) hands no work between threads per step. None: the
    /// caller's pool.
    fn pool(&self) -> Option<Arc<rayon::ThreadPool>> {
        None
    }

    /// The (wall, feature) keys of grain `i`'s wall contacts at the last evaluation
    /// (feature: the triangle of a mesh, the part of a cylinder; 0 for a plane).
    fn wall_features(&self, i: usize) -> Vec<(u32, u32)>;

    /// Every contact history and the evaluation counter, for a checkpoint.
    fn histories(&self) -> Histories;

    /// The energy ledger since the start of the run: the energy contacts took from the
    /// grains' motion, and each wall's impulse, angular impulse and work.
    fn ledger(&self) -> Ledger;

    /// Take up `h` (from [`Self::histories`]) at the state `s` it was saved with, so the
    /// run goes on as if it had not stopped.
    fn restore(&mut self, h: Histories, s: &GrainState);

    /// Place body wall `wall` (a wall with `dynamics`) for the next evaluation: its pose
    /// at the positions' time, its centre of mass, velocity and spin. Ignored for a wall
    /// that is not a body.
    fn drive_wall(&mut self, wall: usize, k: BodyKinematics);

    /// Up to `n` whole steps of `integ` in one go on the backend's threads (which then
    /// enter the work once, not once per step and phase); with a `stop` test, stops after
    /// the first step it flags or that leaves a non-finite position or velocity. Returns
    /// the steps taken; None where the backend steps only one at a time (the caller then
    /// calls the integrator and [`Self::compute_forces`] itself). The results must be
    /// bit-identical to stepping one at a time.
    fn advance(
        &mut self,
        s: &mut GrainState,
        ia: &mut Interactions,
        integ: &VelocityVerlet,
        n: u64,
        stop: Option<StopTest<'_>>,
    ) -> Option<u64> {
        let _ = (s, ia, integ, n, stop);
        None
    }
}
