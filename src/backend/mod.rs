//! Backends: how contacts are found. The force loop (`engine`), the integrator and the
//! contact laws are the same code for every backend, so comparing backends isolates
//! contact detection.

pub mod engine;
pub mod kernel;
pub mod rapier;

use crate::dynamics::{GrainState, Interactions};

/// A way of finding every contact of the current positions and evaluating it.
pub trait Backend {
    /// Short name used in outputs (`rapier`, `kernel`).
    fn name(&self) -> &'static str;

    /// Evaluate all contact forces at the current positions `s.x` into `s.f` / `s.t`,
    /// through `ia` (which holds the laws).
    fn compute_forces(&mut self, s: &mut GrainState, ia: &mut Interactions);

    /// Run `f` on the backend's worker threads (the integrator's per-grain loops go
    /// there, so `--threads` holds for the whole step). Default: the caller's pool.
    fn install(&self, f: &mut (dyn FnMut() + Send)) {
        f()
    }

    /// The (wall, feature) keys of grain `i`'s wall contacts at the last evaluation
    /// (feature: the triangle of a mesh, the part of a cylinder; 0 for a plane).
    fn wall_features(&self, i: usize) -> Vec<(u32, u32)>;
}
