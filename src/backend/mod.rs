//! Backends: how contacts are found. The force loop (`engine`), the integrator and the
//! contact laws are the same code for every backend, so comparing backends isolates
//! contact detection.

pub mod engine;
pub mod kernel;
pub mod rapier;

use std::sync::Arc;

use crate::dynamics::{GrainState, Interactions};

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
}
