//! The Rapier backend: Rapier owns the bodies, colliders and the broad phase; our hook
//! removes its impulse response and its narrow phase for every pair, and our laws give
//! the forces.
//!
//! One step (see `dynamics::integrator` for the integration around it):
//! 1. the grains' new positions are written to their rigid bodies;
//! 2. `PhysicsPipeline::step` with dt = 0 applies them and runs the broad phase on the
//!    current poses (a zero-length step returns before any solve or integration);
//! 3. the hook [`DemHooks`] answers `None` for every candidate pair, so Rapier builds no
//!    manifold and no solver contact — the pair stays in the contact graph as a candidate;
//! 4. we walk the candidate pairs and evaluate each with the exact sphere geometry
//!    (sphere–sphere, sphere–plane, sphere–triangle via the mesh's own BVH);
//! 5. analytic cylinders, which Rapier has no inside-out shape for, are evaluated directly.
//!
//! Forces thus come from positions at t_{n+1} and reach the velocities in the same step:
//! no one-step lag. `length_unit` is set to the mean grain diameter, so the broad phase's
//! AABB margin (0.04 × length_unit) is a fraction of a grain (rapier-notes.md).

mod hooks;
mod world;

pub use hooks::DemHooks;
pub use world::RapierBackend;
